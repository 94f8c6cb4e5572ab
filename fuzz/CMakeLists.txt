# SPDX-License-Identifier: Apache-2.0
# Fuzz harnesses (docs/verification.md, "Fuzzing"):
#   differential  bytes -> scene + rays -> every variant -> every property (exact oracle)
#   tree          bytes -> TreeView -> validate_tree -> trace every variant (SC, T, BR)
#   mesh          bytes -> the PLY and OBJ parsers
#   image         bytes -> open_image -> trace every variant (the oracle's properties)
# Every compiler builds a replay driver per harness (replay_main.cpp) that ctest runs on
# the committed corpus fuzz/corpus/<harness>/. With KDTRAV_FUZZ (clang), the real
# libFuzzer targets are built too, with ASan and UBSan, and the libraries they use are
# instrumented for coverage (fuzz/run_campaign.sh runs a campaign).

# tree, differential and image judge with the exact oracle (kdtrav_verify), so they need it.
set(KDTRAV_FUZZ_HARNESSES mesh)
if(TARGET kdtrav_verify)
  list(APPEND KDTRAV_FUZZ_HARNESSES tree differential image)
endif()

function(kdtrav_fuzz_link target harness)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(harness STREQUAL "mesh")
    target_link_libraries(${target} PRIVATE kdtrav_support)
  else()
    target_link_libraries(${target} PRIVATE kdtrav_verify)
  endif()
endfunction()

if(KDTRAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KDTRAV_FUZZ needs clang (libFuzzer): CXX=clang++-14 cmake -DKDTRAV_FUZZ=ON ...")
  endif()
  set(KDTRAV_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all)
  # Coverage instrumentation and sanitizers for the code under test, not just the
  # harness; every consumer then links the sanitizer runtimes.
  foreach(lib kdtrav kdtrav_support kdtrav_testkit kdtrav_oracle kdtrav_verify)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE -g -fsanitize=fuzzer-no-link ${KDTRAV_SANITIZE})
    endif()
  endforeach()
  target_link_options(kdtrav INTERFACE ${KDTRAV_SANITIZE})
endif()

foreach(harness ${KDTRAV_FUZZ_HARNESSES})
  add_executable(fuzz_${harness}_replay ${harness}.cpp replay_main.cpp)
  kdtrav_fuzz_link(fuzz_${harness}_replay ${harness})
  target_compile_options(fuzz_${harness}_replay PRIVATE -Wall -Wextra)
  add_test(NAME fuzz_${harness}_replay COMMAND fuzz_${harness}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
  if(KDTRAV_FUZZ)
    add_executable(fuzz_${harness} ${harness}.cpp)
    kdtrav_fuzz_link(fuzz_${harness} ${harness})
    target_compile_options(fuzz_${harness} PRIVATE -g -O1 -fsanitize=fuzzer ${KDTRAV_SANITIZE})
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer ${KDTRAV_SANITIZE})
    add_test(NAME fuzz_${harness}_smoke
             COMMAND fuzz_${harness} -runs=500 -seed=1 -rss_limit_mb=4096 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${harness})
  endif()
endforeach()
