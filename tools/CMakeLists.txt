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

# Instruction-set dispatch (isa.hpp): leafblock-direction's leaf loop (trace_isa.cpp)
# compiled once per instruction set, each an object library of its own with its -m flag
# (never -mfma; -ffp-contract=off comes with kdtrav), chosen at run time. Elsewhere than on
# x86-64 only the baseline copy is built. The baseline copy comes first: the triangle
# test's exact fallback is noinline, so every copy also emits it as a shared (weak)
# function, and the linker keeps the first one, which must not use AVX
# (tests/tool_isa.sh symbols fails when it does: with the baseline copy last it did).
set(KDTRAV_TOOL_ISAS "sse2|kdtrav::detail::BaselineLanes|")
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND KDTRAV_TOOL_ISAS "avx2|kdtrav::detail::avx2::Lanes|-mavx2" "avx512|kdtrav::detail::avx512::Lanes|-mavx512f")
  target_compile_definitions(kdtrav_tool PRIVATE KDTRAV_TOOL_WIDE_ISAS=1)
endif()
foreach(entry IN LISTS KDTRAV_TOOL_ISAS)
  string(REPLACE "|" ";" fields "${entry}")
  list(GET fields 0 isa)
  list(GET fields 1 lanes)
  list(GET fields 2 flag)
  add_library(kdtrav_isa_${isa} OBJECT trace_isa.cpp)
  target_link_libraries(kdtrav_isa_${isa} PRIVATE kdtrav)
  target_compile_definitions(kdtrav_isa_${isa} PRIVATE KDTRAV_TOOL_ISA=${isa} KDTRAV_TOOL_LANES=${lanes})
  target_compile_options(kdtrav_isa_${isa} PRIVATE -Wall -Wextra -Werror ${flag})
  target_sources(kdtrav_tool PRIVATE $<TARGET_OBJECTS:kdtrav_isa_${isa}>)
endforeach()

# `kdtrav verify` (cmd_verify.cpp) links the exact oracle when verify/ built it
# (KDTRAV_VERIFY on, CGAL and Boost found); otherwise the command says how to get it.
if(TARGET kdtrav_verify)
  target_link_libraries(kdtrav_tool PRIVATE kdtrav_verify)
  # The result files of `kdtrav verify -o` and --merge (sharded campaigns).
  target_sources(kdtrav_tool PRIVATE json_reader.cpp verify_result.cpp)
  target_compile_definitions(kdtrav_tool PRIVATE KDTRAV_HAVE_VERIFY=1)
endif()
