# SPDX-License-Identifier: Apache-2.0
# The C API test (kdtrav/kdtrav.h from C99): test_c_api.c is held to strict C99,
# fixture.cpp is the C++ side it compares with.
enable_language(C)
add_executable(test_c_api test_c_api.c fixture.cpp)
target_link_libraries(test_c_api PRIVATE kdtrav kdtrav_testkit)
set_target_properties(test_c_api PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(test_c_api PRIVATE -Wall -Wextra -Werror $<$<COMPILE_LANGUAGE:C>:-pedantic>)
add_test(NAME c_api COMMAND test_c_api)
