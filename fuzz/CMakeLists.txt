# SPDX-License-Identifier: Apache-2.0
# Fuzz harnesses (docs/verification.md, "Fuzzing"). Harness fuzz_NAME is NAME.cpp; its seed
# corpus is corpus/fuzz_NAME/, its dictionary dict/fuzz_NAME.dict, its libFuzzer options
# options/fuzz_NAME.options:
#   differential  bytes -> scene + rays -> build -> every variant -> every property (exact oracle)
#   tree          bytes -> TreeView -> validate_tree -> trace every variant (SC, T, BR)
#   image         bytes -> open_image -> trace every variant (the oracle's properties)
#   builder       bytes -> scene, hostile BuildConfig, arena size -> build -> arena bound, tree, RC
#   c_api         bytes -> scene -> image -> the C API (kdtrav.h) with hostile arguments
#   ply obj stl   bytes -> one mesh parser (support/mesh_io.cpp)
# Every compiler builds a replay driver per harness (replay_main.cpp) that ctest runs on
# the harness's corpus. With KDTRAV_FUZZ (clang) the libFuzzer targets are built too, and
# `cmake --install BUILD --component fuzzers --prefix OUT` puts each one into OUT with its
# seed corpus zip, dictionary and options, as OSS-Fuzz and ClusterFuzzLite expect them
# (fuzz/build.sh). This file is the one list of harnesses.

# ply, obj, stl and c_api need the library and support/ only, so they build wherever those
# do (MemorySanitizer included); the others judge with the exact oracle (CGAL and GMP).
set(KDTRAV_FUZZ_HARNESSES ply obj stl c_api)
if(TARGET kdtrav_verify)
  list(APPEND KDTRAV_FUZZ_HARNESSES tree differential image builder)
endif()

function(kdtrav_fuzz_link target harness)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(harness MATCHES "^(ply|obj|stl|c_api)$")
    target_link_libraries(${target} PRIVATE kdtrav_support)
  else()
    target_link_libraries(${target} PRIVATE kdtrav_verify)
  endif()
endfunction()

if(KDTRAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "KDTRAV_FUZZ needs clang (libFuzzer): CXX=clang++-14 cmake -DKDTRAV_FUZZ=ON ...")
  endif()
  # The defaults make a local libFuzzer build with ASan and UBSan. Under OSS-Fuzz the
  # environment brings the sanitizer and the coverage instrumentation in $CXXFLAGS (so
  # CMAKE_CXX_FLAGS) and the engine in $LIB_FUZZING_ENGINE: fuzz/build.sh empties the first
  # two and passes the engine, so that nothing here contradicts the environment.
  set(KDTRAV_FUZZ_SANITIZERS "-fsanitize=address,undefined -fno-sanitize-recover=all" CACHE STRING
      "Sanitizers of the harnesses and the code under test, compile and link (empty: CMAKE_CXX_FLAGS has them)")
  set(KDTRAV_FUZZ_INSTRUMENT "-fsanitize=fuzzer-no-link" CACHE STRING
      "Coverage instrumentation for the fuzzing engine, compile only (empty: CMAKE_CXX_FLAGS has it)")
  set(KDTRAV_FUZZ_ENGINE "-fsanitize=fuzzer" CACHE STRING
      "Link flags of the fuzzing engine ($LIB_FUZZING_ENGINE under OSS-Fuzz)")
  separate_arguments(_kdtrav_sanitize UNIX_COMMAND "${KDTRAV_FUZZ_SANITIZERS}")
  separate_arguments(_kdtrav_instrument UNIX_COMMAND "${KDTRAV_FUZZ_INSTRUMENT}")
  separate_arguments(_kdtrav_engine UNIX_COMMAND "${KDTRAV_FUZZ_ENGINE}")
  # Instrumentation and sanitizers for the code under test, not just the harness; every
  # consumer then links the sanitizer runtimes.
  foreach(lib kdtrav kdtrav_support kdtrav_testkit kdtrav_oracle kdtrav_verify)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE -g ${_kdtrav_instrument} ${_kdtrav_sanitize})
    endif()
  endforeach()
  target_link_options(kdtrav INTERFACE ${_kdtrav_sanitize})
  # The judge (the oracle, the property checks, the test kit) is sanitized but gives the
  # engine no coverage features: CGAL's and the checks' branches would drown the code under
  # test's (about 33,000 features per input, most of an execution spent in libFuzzer's
  # feature bookkeeping: docs/verification.md, "Fuzzing"). The ignorelist, not a missing
  # -fsanitize=fuzzer-no-link, so that it holds under OSS-Fuzz's global CXXFLAGS too; it is
  # unused where the environment instruments nothing (a coverage build).
  foreach(lib kdtrav_testkit kdtrav_oracle kdtrav_verify)
    if(TARGET ${lib})
      target_compile_options(${lib} PRIVATE -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/judge.ignorelist
                                            -Wno-unused-command-line-argument)
    endif()
  endforeach()
  add_custom_target(fuzzers)
endif()

foreach(harness ${KDTRAV_FUZZ_HARNESSES})
  set(name fuzz_${harness})
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  add_executable(${name}_replay ${harness}.cpp replay_main.cpp)
  kdtrav_fuzz_link(${name}_replay ${harness})
  target_compile_options(${name}_replay PRIVATE -Wall -Wextra)
  add_test(NAME ${name}_replay COMMAND ${name}_replay ${corpus})
  if(KDTRAV_FUZZ)
    add_executable(${name} ${harness}.cpp)
    kdtrav_fuzz_link(${name} ${harness})
    target_compile_options(${name} PRIVATE -g -O1 ${_kdtrav_instrument} ${_kdtrav_sanitize})
    # A harness that judges with verify/ instantiates the judge's templates and the
    # standard library's in its own translation unit: no coverage features from those
    # either (harness.ignorelist; the library's code and the harness's stay instrumented).
    if(NOT harness MATCHES "^(ply|obj|stl|c_api)$")
      target_compile_options(${name} PRIVATE -fsanitize-coverage-ignorelist=${CMAKE_CURRENT_SOURCE_DIR}/harness.ignorelist
                                             -Wno-unused-command-line-argument)
    endif()
    target_link_options(${name} PRIVATE ${_kdtrav_engine} ${_kdtrav_sanitize})
    # New inputs go to the first directory, so the committed corpus stays as it is.
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/smoke/${name})
    add_test(NAME ${name}_smoke COMMAND ${name} -runs=500 -seed=1 -rss_limit_mb=4096
                                        ${CMAKE_CURRENT_BINARY_DIR}/smoke/${name} ${corpus})
    # The seed corpus as OSS-Fuzz wants it: a flat zip named after the fuzzer.
    file(GLOB seeds RELATIVE ${corpus} CONFIGURE_DEPENDS ${corpus}/*)
    list(TRANSFORM seeds PREPEND ${corpus}/ OUTPUT_VARIABLE seed_paths)
    set(zip ${CMAKE_CURRENT_BINARY_DIR}/${name}_seed_corpus.zip)
    add_custom_command(OUTPUT ${zip}
                       COMMAND ${CMAKE_COMMAND} -E rm -f ${zip}
                       COMMAND ${CMAKE_COMMAND} -E tar cf ${zip} --format=zip -- ${seeds}
                       WORKING_DIRECTORY ${corpus} DEPENDS ${seed_paths} VERBATIM)
    add_custom_target(${name}_seed_corpus DEPENDS ${zip})
    add_dependencies(fuzzers ${name} ${name}_seed_corpus)
    install(TARGETS ${name} DESTINATION . COMPONENT fuzzers EXCLUDE_FROM_ALL)
    install(FILES ${zip} dict/${name}.dict options/${name}.options DESTINATION . COMPONENT fuzzers
            EXCLUDE_FROM_ALL)
  endif()
endforeach()
