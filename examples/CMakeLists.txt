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

# A user's own intersector checked with kdtrav_verify (verify/check.hpp), clean and with a
# planted bug that the check must catch. Only where the oracle and RapidCheck are built
# (KDTRAV_TESTS links RapidCheck into kdtrav_verify).
if(TARGET kdtrav_verify AND KDTRAV_TESTS)
  foreach(kind clean planted)
    add_executable(example_check_intersector_${kind} check_intersector.cpp)
    target_link_libraries(example_check_intersector_${kind} PRIVATE kdtrav_verify)
    target_compile_options(example_check_intersector_${kind} PRIVATE -Wall -Wextra -Werror)
    add_test(NAME example_check_intersector_${kind} COMMAND example_check_intersector_${kind})
    set_tests_properties(example_check_intersector_${kind} PROPERTIES ENVIRONMENT "RC_PARAMS=max_success=300 seed=1")
  endforeach()
  target_compile_definitions(example_check_intersector_planted PRIVATE PLANTED_BUG)
  set_tests_properties(example_check_intersector_clean PROPERTIES PASS_REGULAR_EXPRESSION "keeps the contract")
  set_tests_properties(example_check_intersector_planted PROPERTIES PASS_REGULAR_EXPRESSION "breaks the contract")
endif()
