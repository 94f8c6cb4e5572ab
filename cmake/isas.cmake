# SPDX-License-Identifier: Apache-2.0
# The instruction sets with code of their own (tools/isa.hpp): one place for the list that
# tools/ (the tool's per-ISA copies, tools/trace_isa.cpp) and tests/ (test_leaf_lanes_isa)
# compile. Each entry is "name|lane type|compiler flag"; never -mfma (-ffp-contract=off
# comes with kdtrav). Elsewhere than on x86-64 only the baseline entry is listed, and
# KDTRAV_WIDE_ISAS is off. The baseline entry comes first: the triangle test's exact
# fallback is noinline, so every copy also emits it as a shared (weak) function, and the
# linker keeps the first one, which must not use AVX (tests/tool_isa.sh symbols fails when
# it does: with the baseline copy last it did).
#
#   kdtrav_add_isa_objects(PREFIX SOURCE TARGET DEFINE)
# builds SOURCE once per instruction set as the object library PREFIX_<name>, with
# DEFINE_ISA=<name> and DEFINE_LANES=<lane type>, and adds the objects to TARGET.
set(KDTRAV_ISAS "sse2|kdtrav::detail::BaselineLanes|")
set(KDTRAV_WIDE_ISAS OFF)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  list(APPEND KDTRAV_ISAS "avx2|kdtrav::detail::avx2::Lanes|-mavx2" "avx512|kdtrav::detail::avx512::Lanes|-mavx512f")
  set(KDTRAV_WIDE_ISAS ON)
endif()

function(kdtrav_add_isa_objects prefix source target define)
  foreach(entry IN LISTS KDTRAV_ISAS)
    string(REPLACE "|" ";" fields "${entry}")
    list(GET fields 0 isa)
    list(GET fields 1 lanes)
    list(GET fields 2 flag)
    add_library(${prefix}_${isa} OBJECT ${source})
    target_link_libraries(${prefix}_${isa} PRIVATE kdtrav)
    target_compile_definitions(${prefix}_${isa} PRIVATE ${define}_ISA=${isa} ${define}_LANES=${lanes})
    target_compile_options(${prefix}_${isa} PRIVATE -Wall -Wextra -Werror ${flag})
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${prefix}_${isa}>)
  endforeach()
  if(KDTRAV_WIDE_ISAS)
    target_compile_definitions(${target} PRIVATE ${define}_WIDE_ISAS=1)
  endif()
endfunction()
