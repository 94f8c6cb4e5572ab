# SPDX-License-Identifier: Apache-2.0
# Exact verification (docs/verification.md): the exact oracle, the property checks of
# the robustness contract (docs/robustness.md), RapidCheck properties, the bounded
# exhaustive check, the teeth (deliberately broken variants) and regressions.
#
# The two libraries (kdtrav_oracle, kdtrav_verify) are built whenever KDTRAV_VERIFY is on
# and CGAL and Boost are found: `kdtrav verify` links them (tools/CMakeLists.txt) with or
# without the tests. The tests are built with KDTRAV_TESTS, which makes CGAL and Boost
# required and adds GoogleTest and RapidCheck.
if(KDTRAV_TESTS)
  set(_kdtrav_verify_find REQUIRED)
else()
  set(_kdtrav_verify_find QUIET)
endif()
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 ${_kdtrav_verify_find})
find_package(Boost 1.74 ${_kdtrav_verify_find})
if(NOT CGAL_FOUND OR NOT Boost_FOUND)
  message(STATUS "kdtrav verify: CGAL 5.5 or Boost 1.74 not found, the exact oracle is not built "
                 "(scripts/install_deps.sh verify, then configure again)")
  return()
endif()

# The oracle: CGAL stays private to its one translation unit.
add_library(kdtrav_oracle STATIC oracle/oracle.cpp oracle/filter.cpp oracle/parameters.cpp)
target_include_directories(kdtrav_oracle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kdtrav_oracle PUBLIC kdtrav Boost::headers gmp PRIVATE CGAL::CGAL)
target_compile_options(kdtrav_oracle PRIVATE -Wall -Wextra)

# The property checks shared by the tests, the fuzzers and `kdtrav verify`.
add_library(kdtrav_verify STATIC properties.cpp scenes.cpp hit_accuracy.cpp candidates.cpp check.cpp)
target_include_directories(kdtrav_verify PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(kdtrav_verify PUBLIC kdtrav_oracle kdtrav_testkit kdtrav_support kdtrav)
target_compile_options(kdtrav_verify PRIVATE -Wall -Wextra)

if(NOT KDTRAV_TESTS)
  return()
endif()
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)
# The adversarial generators and check_variant<V>() / check_intersector() of check.hpp,
# for users' checks (examples/check_intersector.cpp) as for ours.
target_link_libraries(kdtrav_verify PUBLIC rapidcheck)

add_executable(test_oracle oracle/test_oracle.cpp)
target_link_libraries(test_oracle PRIVATE kdtrav_oracle GTest::gtest_main)
gtest_discover_tests(test_oracle DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS verify)

# The filters against the exact arithmetic (KDTRAV_FILTER_CASES sets the size).
add_executable(test_filter oracle/test_filter.cpp)
target_link_libraries(test_filter PRIVATE kdtrav_oracle kdtrav_testkit GTest::gtest_main)
target_compile_options(test_filter PRIVATE -Wall -Wextra)
gtest_discover_tests(test_filter DISCOVERY_TIMEOUT 60)

# RC_PARAMS for ctest: deterministic in CI; raise max_success for a nightly run.
set(KDTRAV_RC_PARAMS "max_success=3000 seed=20261213" CACHE STRING "RC_PARAMS for the RapidCheck properties")

function(kdtrav_verify_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE kdtrav_verify kdtrav_testkit_gtest rapidcheck_gtest rapidcheck GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE KDTRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS verify ENVIRONMENT "RC_PARAMS=${KDTRAV_RC_PARAMS}")
endfunction()

kdtrav_verify_test(test_properties test_properties.cpp)
kdtrav_verify_test(test_teeth teeth/test_teeth.cpp)

# The bounded exhaustive check: one process, the whole domain.
add_executable(exhaustive exhaustive.cpp)
target_link_libraries(exhaustive PRIVATE kdtrav_verify)
target_compile_options(exhaustive PRIVATE -Wall -Wextra)
add_test(NAME verify_exhaustive COMMAND exhaustive)
set_tests_properties(verify_exhaustive PROPERTIES TIMEOUT 900 LABELS verify)

kdtrav_verify_test(test_regressions regressions/test_regressions.cpp)
kdtrav_verify_test(test_hit_accuracy test_hit_accuracy.cpp)

# Every mutant of verify/mutants.tsv still applies to the sources (verify/mutate.py runs them).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME mutants_apply COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mutate.py --check
                                    --source ${PROJECT_SOURCE_DIR})

kdtrav_verify_test(test_candidates test_candidates.cpp)
