cmake_minimum_required(VERSION 3.25)
project(kdtrav VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(KDTRAV_TESTS "Build the GoogleTest suite" ON)
option(KDTRAV_TOOLS "Build the kdtrav command-line tool and the bench" ON)
option(KDTRAV_VERIFY "Build the exact oracle (CGAL, Boost) for `kdtrav verify`, and with KDTRAV_TESTS its property tests (RapidCheck)" ON)
option(KDTRAV_FUZZ "Build libFuzzer harnesses (clang only); replay drivers are always built with tests" OFF)

# The library: freestanding-minded, no exceptions, no RTTI, no FMA contraction, so
# results are the same bits on every target (docs/firmware.md, docs/robustness.md).
add_subdirectory(lib)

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
endif()
if(KDTRAV_TESTS OR KDTRAV_FUZZ)
  add_subdirectory(fuzz)
endif()
