#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds every fuzz harness with the environment OSS-Fuzz and ClusterFuzzLite give their
# build.sh (fuzz/oss-fuzz/build.sh and .clusterfuzzlite/build.sh call this), through CMake,
# which holds the list of harnesses (fuzz/CMakeLists.txt), and installs into $OUT each
# fuzzer with its <fuzzer>_seed_corpus.zip, <fuzzer>.dict and <fuzzer>.options.
#
#   CXX, CXXFLAGS        the compiler and all compile flags: sanitizer, coverage
#                        instrumentation (-fsanitize=fuzzer-no-link), optimisation
#   LIB_FUZZING_ENGINE   link flags of the engine (-fsanitize=fuzzer, or an AFL++ or
#                        honggfuzz driver library)
#   OUT                  where the fuzzers go
#   SANITIZER            optional; "memory" builds only the harnesses without the exact
#                        oracle (GMP and the C++ library it is built with are not
#                        MemorySanitizer-instrumented: docs/verification.md, "Fuzzing")
#   SRC                  optional; CGAL or Boost unpacked there (SRC/cgal, SRC/boost) are
#                        used before the system's
#   WORK                 optional; the CMake build goes to WORK/kdtrav-fuzz (default: a
#                        directory next to OUT)
# CC and CFLAGS are not used: kdtrav is C++ only. GMP, MPFR and zlib are linked
# statically, since the machines that run OSS-Fuzz's fuzzers have only what is in $OUT.
#
# Locally, fuzz/check_build.sh sets an OSS-Fuzz-like environment, runs this and checks
# $OUT (the fuzz stage of scripts/test.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
: "${CXX:?set CXX (clang++)}" "${OUT:?set OUT}" "${LIB_FUZZING_ENGINE?set LIB_FUZZING_ENGINE}"
build="${WORK:-$(dirname "$OUT")}/kdtrav-fuzz"
mkdir -p "$OUT" "$build/static"

# GMP, MPFR and zlib as static archives: the cache variables of CGAL's and CMake's find
# modules name them, and a directory holding only libgmp.a, searched first, serves the
# oracle's bare -lgmp.
static=()
for lib in gmp gmpxx mpfr z; do
  archive=$($CXX ${CXXFLAGS:-} -print-file-name=lib$lib.a)
  [[ "$archive" == /* ]] || continue
  ln -sf "$archive" "$build/static/lib$lib.a"
  case $lib in
    gmp) static+=(-DGMP_LIBRARY_RELEASE="$archive" -DGMP_LIBRARY_DEBUG="$archive") ;;
    gmpxx) static+=(-DGMPXX_LIBRARIES="$archive") ;;
    mpfr) static+=(-DMPFR_LIBRARIES="$archive") ;;
    z) static+=(-DZLIB_LIBRARY_RELEASE="$archive" -DZLIB_LIBRARY_DEBUG="$archive") ;;
  esac
done

verify=ON
[[ "${SANITIZER:-}" == memory ]] && verify=OFF
extra=()
[[ -n "${SRC:-}" && -d "$SRC/cgal" ]] && extra+=(-DCGAL_DIR="$SRC/cgal")
[[ -n "${SRC:-}" && -d "$SRC/boost" ]] && extra+=(-DBOOST_ROOT="$SRC/boost")
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)

# The build type names no flags of its own (CMAKE_CXX_FLAGS_OSSFUZZ is empty): the
# environment's flags are the flags. KDTRAV_FUZZ_SANITIZERS and KDTRAV_FUZZ_INSTRUMENT
# are emptied because CXXFLAGS brings both.
cmake -S "$root" -B "$build" "${generator[@]}" "${extra[@]}" "${static[@]}" \
  -DCMAKE_BUILD_TYPE=OSSFuzz \
  -DCMAKE_CXX_COMPILER="$CXX" \
  -DCMAKE_CXX_FLAGS="${CXXFLAGS:-}" \
  -DCMAKE_EXE_LINKER_FLAGS="-L$build/static" \
  -DKDTRAV_FUZZ=ON -DKDTRAV_VERIFY=$verify -DKDTRAV_TESTS=OFF -DKDTRAV_TOOLS=OFF -DKDTRAV_INSTALL=OFF \
  -DKDTRAV_FUZZ_ENGINE="$LIB_FUZZING_ENGINE" -DKDTRAV_FUZZ_SANITIZERS= -DKDTRAV_FUZZ_INSTRUMENT=
cmake --build "$build" -j "$(nproc)" --target fuzzers
cmake --install "$build" --component fuzzers --prefix "$OUT"
