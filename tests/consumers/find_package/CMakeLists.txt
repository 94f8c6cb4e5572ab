# SPDX-License-Identifier: Apache-2.0
# A consumer of an installed kdtrav:
#   cmake -S tests/consumers/find_package -B B -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.25)
project(kdtrav_consumer_find_package LANGUAGES CXX)

set(KDTRAV_CONSUMER_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/../main.cpp CACHE FILEPATH "The consumer's one source file")
# The version asked for; scripts/check_consumers.sh also asks for ones that must be refused.
set(KDTRAV_CONSUMER_REQUIRE 0.2 CACHE STRING "Version passed to find_package(kdtrav)")

find_package(kdtrav ${KDTRAV_CONSUMER_REQUIRE} CONFIG REQUIRED)
message(STATUS "kdtrav ${kdtrav_VERSION} from ${kdtrav_DIR}")

include(${CMAKE_CURRENT_SOURCE_DIR}/../consumer.cmake)
