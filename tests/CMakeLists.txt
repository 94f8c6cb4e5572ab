# SPDX-License-Identifier: Apache-2.0
# One GoogleTest executable per tests/test_*.cpp file, so that a file that fails to
# compile breaks only its own target. Scenes, rays, references and test trees come from
# the test kit (support/testkit/, kdtrav_testkit and its GoogleTest piece); tests/support/
# holds the heap-allocation counter, which only tests may link: it replaces the global
# allocation functions of the program it is linked into.
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(kdtrav_alloc_counter STATIC support/alloc_counter.cpp)
target_include_directories(kdtrav_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})  # "support/alloc_counter.hpp"

file(GLOB KDTRAV_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${KDTRAV_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE kdtrav kdtrav_support kdtrav_testkit_gtest kdtrav_alloc_counter GTest::gtest_main)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Werror)
  target_compile_definitions(${name} PRIVATE KDTRAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # A looping traversal fails its test in minutes, not at ctest's 25-minute default.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)
endforeach()

# test_leaf_lanes_isa: the leaf lanes of every instruction set of cmake/isas.cmake,
# compiled once per ISA (tests/leaf_lanes_isa.cpp with its -m flag, as tools/ does); the
# test skips a set this CPU lacks. Elsewhere than on x86-64 it has nothing to test.
include(${PROJECT_SOURCE_DIR}/cmake/isas.cmake)
if(KDTRAV_WIDE_ISAS)
  kdtrav_add_isa_objects(test_lanes leaf_lanes_isa.cpp test_leaf_lanes_isa KDTRAV_TEST)
endif()

# The C API from C99 (tests/c_api/): not a GoogleTest program.
add_subdirectory(c_api)

# test_builder decides reference completeness exactly with CGAL's EPECK kernel; without
# CGAL that one check is skipped.
if(TARGET test_builder)
  find_package(CGAL 5.5 QUIET)
  if(CGAL_FOUND)
    target_link_libraries(test_builder PRIVATE CGAL::CGAL)
    target_compile_definitions(test_builder PRIVATE KDTRAV_TEST_HAVE_CGAL)
  endif()
endif()

# tests/test_tool.cpp runs the binary; tools/ is added before tests/ (top-level
# CMakeLists.txt), so the tool target exists here when it is built.
if(TARGET test_tool AND TARGET kdtrav_tool)
  add_dependencies(test_tool kdtrav_tool)
  target_compile_definitions(test_tool PRIVATE KDTRAV_TOOL_PATH="$<TARGET_FILE:kdtrav_tool>")
endif()

# Tree images through the tool: hits from an exported image equal hits from its mesh,
# and damaged images are refused with their status and byte (tests/tool_image.sh).
if(TARGET kdtrav_tool)
  find_program(KDTRAV_BASH bash REQUIRED)
  foreach(mode trace corrupt commands)
    add_test(NAME tool_image_${mode}
             COMMAND ${KDTRAV_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool_image.sh $<TARGET_FILE:kdtrav_tool>
                     ${CMAKE_CURRENT_BINARY_DIR}/tool_image_${mode} ${mode})
  endforeach()
endif()

# Instruction-set dispatch (tools/isa.hpp): every ISA copy of leafblock-direction's leaf
# loop gives recursive-direction's hit files, and no AVX code is linked outside the ISA
# copies (tests/tool_isa.sh).
if(TARGET kdtrav_tool)
  foreach(mode hits symbols)
    add_test(NAME tool_isa_${mode}
             COMMAND ${KDTRAV_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/tool_isa.sh $<TARGET_FILE:kdtrav_tool>
                     ${CMAKE_CURRENT_BINARY_DIR}/tool_isa_${mode} ${mode})
  endforeach()
endif()

# The package as a consumer sees it: install this build to a temporary prefix, then build
# and run programs against it with find_package, add_subdirectory and pkg-config
# (scripts/check_consumers.sh). Not with KDTRAV_FUZZ: a sanitizer-instrumented library is
# not a package.
if(KDTRAV_INSTALL AND NOT KDTRAV_FUZZ)
  find_program(KDTRAV_BASH bash REQUIRED)
  add_test(NAME package_consumers
           COMMAND ${KDTRAV_BASH} ${PROJECT_SOURCE_DIR}/scripts/check_consumers.sh ${PROJECT_BINARY_DIR})
  set_tests_properties(package_consumers PROPERTIES TIMEOUT 600)
endif()

# test_bounded_work measures node counts on the firmware target scene (firmware/target_cases.hpp).
if(TARGET test_bounded_work)
  target_include_directories(test_bounded_work PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
endif()
if(TARGET test_budget)
  target_include_directories(test_budget PRIVATE ${PROJECT_SOURCE_DIR}/firmware)
endif()
# test_self_check calls self_check() from a TU that contracts multiply-adds, as a caller
# without -ffp-contract=off would (these options come after the library's own).
if(TARGET test_self_check AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(test_self_check PRIVATE self_check_fma.cpp)
  set_source_files_properties(self_check_fma.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast;-mfma")
  target_compile_definitions(test_self_check PRIVATE KDTRAV_TEST_FMA_TU)
endif()
# test_exact_predicates checks the triangle test's exact arithmetic against GMP rationals.
if(TARGET test_exact_predicates)
  find_package(Boost 1.74 REQUIRED)
  target_link_libraries(test_exact_predicates PRIVATE Boost::headers gmp)
endif()
