# SPDX-License-Identifier: Apache-2.0
# A consumer that builds kdtrav as part of itself:
#   cmake -S tests/consumers/add_subdirectory -B B [-DKDTRAV_SOURCE_DIR=<kdtrav checkout>]
# Not being the top-level project, kdtrav then builds the library only: no tests, tools,
# verifier or fuzzers, so GoogleTest, CGAL and RapidCheck are not needed.
cmake_minimum_required(VERSION 3.25)
project(kdtrav_consumer_add_subdirectory LANGUAGES CXX)

set(KDTRAV_CONSUMER_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/../main.cpp CACHE FILEPATH "The consumer's one source file")
set(KDTRAV_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../.. CACHE PATH "The kdtrav source tree")

add_subdirectory(${KDTRAV_SOURCE_DIR} kdtrav)

include(${CMAKE_CURRENT_SOURCE_DIR}/../consumer.cmake)
