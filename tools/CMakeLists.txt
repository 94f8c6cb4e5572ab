# SPDX-License-Identifier: Apache-2.0
# The `kdtrav` command-line tool (host only; the standard library is allowed here).
#
# One file per subcommand (cmd_*.cpp, picked up by the glob, so a new command is a new
# file plus one row of the table in main.cpp), and helpers shared by several commands.
# Added after verify/ and before bench/ and tests/ (top-level CMakeLists.txt), so what
# it links exists, and what uses it can refer to kdtrav_tool.

# The Embree peer of `kdtrav bench --peer embree` (peer/): Embree 3 is optional, a
# performance baseline only (TOOLCHAIN.md section 1). Without Embree the peer still
# builds and reports "built without Embree", so the tool does not depend on it.
find_package(embree 3 QUIET)
add_library(kdtrav_embree_peer STATIC peer/embree_peer.cpp)
target_include_directories(kdtrav_embree_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})  # "peer/embree_peer.hpp", "stopwatch.hpp"
target_link_libraries(kdtrav_embree_peer PUBLIC kdtrav)
target_compile_options(kdtrav_embree_peer PRIVATE -Wall -Wextra -Werror)
if(embree_FOUND)
  message(STATUS "kdtrav bench: Embree ${embree_VERSION} found, --peer embree enabled")
  target_link_libraries(kdtrav_embree_peer PRIVATE embree)
  target_compile_definitions(kdtrav_embree_peer PRIVATE KDTRAV_HAVE_EMBREE=1)
else()
  message(STATUS "kdtrav bench: Embree 3 not found, --peer embree disabled")
endif()

# The target is kdtrav_tool because `kdtrav` is the library's target name; the binary
# is still called kdtrav.
file(GLOB KDTRAV_TOOL_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(kdtrav_tool
  main.cpp
  args.cpp
  mesh_input.cpp
  render.cpp
  report.cpp
  table.cpp
  ray_order.cpp
  tracing.cpp
  isa.cpp
  ${KDTRAV_TOOL_COMMANDS}
)
target_include_directories(kdtrav_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)  # `kdtrav verify --threads`
target_link_libraries(kdtrav_tool PRIVATE kdtrav_support kdtrav_testkit kdtrav_embree_peer Threads::Threads)
target_compile_options(kdtrav_tool PRIVATE -Wall -Wextra -Werror)
# `build/kdtrav`, not `build/tools/kdtrav`.
set_target_properties(kdtrav_tool PROPERTIES OUTPUT_NAME kdtrav RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Instruction-set dispatch (isa.hpp): leafblock-direction's leaf loop and the packet
# variants' walks (trace_isa.cpp) compiled once per instruction set of cmake/isas.cmake,
# each an object library of its own with its -m flag, chosen at run time.
include(${PROJECT_SOURCE_DIR}/cmake/isas.cmake)
kdtrav_add_isa_objects(kdtrav_isa trace_isa.cpp kdtrav_tool KDTRAV_TOOL)
# The per-ISA copies include packet_groups.hpp from here.
foreach(entry IN LISTS KDTRAV_ISAS)
  string(REGEX REPLACE "\\|.*" "" isa "${entry}")
  target_include_directories(kdtrav_isa_${isa} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

# `kdtrav verify` (cmd_verify.cpp) links the exact oracle when verify/ built it
# (KDTRAV_VERIFY on, CGAL and Boost found); otherwise the command says how to get it.
if(TARGET kdtrav_verify)
  target_link_libraries(kdtrav_tool PRIVATE kdtrav_verify)
  # The result files of `kdtrav verify -o` and --merge (sharded campaigns).
  target_sources(kdtrav_tool PRIVATE json_reader.cpp verify_result.cpp)
  target_compile_definitions(kdtrav_tool PRIVATE KDTRAV_HAVE_VERIFY=1)
endif()
