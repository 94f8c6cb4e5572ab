# SPDX-License-Identifier: Apache-2.0
# The examples the README quotes, compiled and run by ctest; a test keeps the README's
# "Using the library" block identical to first_trace.cpp.
foreach(example first_trace variants_and_meshes)
  add_executable(example_${example} ${example}.cpp)
  target_link_libraries(example_${example} PRIVATE kdtrav::kdtrav)
  target_compile_options(example_${example} PRIVATE -Wall -Wextra -Werror)
  add_test(NAME example_${example} COMMAND example_${example})
endforeach()
set_tests_properties(example_first_trace PROPERTIES PASS_REGULAR_EXPRESSION "hit triangle 0 at t = 5")

add_test(NAME readme_quotes_first_trace
         COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
                 -DEXAMPLE=${CMAKE_CURRENT_SOURCE_DIR}/first_trace.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_check.cmake)
