# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.25)
include(lib/version.cmake)  # KDTRAV_VERSION, the one place the version is written
project(kdtrav VERSION ${KDTRAV_VERSION} LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release)
  endif()
endif()

# Everything but the library is for working on kdtrav itself: on when this is the
# top-level project, off when a consumer adds it with add_subdirectory(), which then
# builds the library and nothing else (no GoogleTest, CGAL or RapidCheck needed).
option(KDTRAV_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(KDTRAV_TOOLS "Build the kdtrav command-line tool and the bench" ${PROJECT_IS_TOP_LEVEL})
option(KDTRAV_VERIFY "Build the exact oracle (CGAL, Boost) for `kdtrav verify`, and with KDTRAV_TESTS its property tests (RapidCheck)" ${PROJECT_IS_TOP_LEVEL})
option(KDTRAV_FUZZ "Build libFuzzer harnesses (clang only); replay drivers are always built with tests" OFF)
option(KDTRAV_INSTALL "Install rules: headers, library, CMake package kdtrav::kdtrav, kdtrav.pc" ${PROJECT_IS_TOP_LEVEL})

# The library: freestanding-minded, no exceptions, no RTTI, no FMA contraction, so
# results are the same bits on every target (docs/contract.md, determinism).
add_subdirectory(lib)
if(KDTRAV_INSTALL)
  include(cmake/install.cmake)
endif()

# Dependencies run one way, and each directory is added after what it uses, so every
# target exists when it is linked: lib <- support <- verify <- tools <- bench, tests, fuzz.
if(KDTRAV_TESTS)
  enable_testing()
endif()
if(KDTRAV_TOOLS OR KDTRAV_TESTS OR KDTRAV_FUZZ)
  add_subdirectory(support)
  if(KDTRAV_VERIFY)
    add_subdirectory(verify)  # kdtrav_verify, if CGAL and Boost are found
  endif()
endif()
if(KDTRAV_TOOLS)
  add_subdirectory(tools)
  add_subdirectory(bench)   # drives the tool; the tool never uses bench/
endif()
if(KDTRAV_TESTS)
  add_subdirectory(tests)
  add_subdirectory(examples)
endif()
if(KDTRAV_TESTS OR KDTRAV_FUZZ)
  add_subdirectory(fuzz)
endif()
