#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Every test: installs what is needed, checks the library's house rules (g++ and clang
# -Werror, freestanding headers, Cortex-M4F cross build and on-target run under QEMU, no
# heap), builds the fuzzers as OSS-Fuzz would and runs a short libFuzzer campaign (clang,
# ASan + UBSan), then builds in Release
# and runs the whole ctest suite: unit tests, tool tests, RapidCheck properties against
# the exact oracle, the bounded exhaustive check and the fuzz corpus replay.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install_deps.sh test
jobs=$(nproc)

scripts/check_library.sh

# Fuzzing: every harness built by fuzz/build.sh in an OSS-Fuzz-like environment (clang,
# ASan + UBSan, libFuzzer), its OUT checked and each fuzzer run on its zipped seed corpus
# (fuzz/check_build.sh), then a short campaign of FUZZ_SECONDS per fuzzer (default 20)
# with those binaries; any crash, leak, sanitizer report or timeout leaves an artifact
# and fails the run.
fuzz/check_build.sh build-oss-fuzz/out
rm -rf build-oss-fuzz/fuzz-artifacts
KDTRAV_FUZZ_BIN=build-oss-fuzz/out fuzz/run_campaign.sh all "${FUZZ_SECONDS:-20}" "$jobs"
artifacts=$(find build-oss-fuzz/fuzz-artifacts -type f | wc -l)
if [ "$artifacts" -ne 0 ]; then
  echo "fuzz campaign left $artifacts artifact(s) in build-oss-fuzz/fuzz-artifacts" >&2
  exit 1
fi

# The options are given, not left to the cache: scripts/run.sh configures the same build
# directory with the tests off, and a cached OFF would leave ctest with nothing to run.
cmake --preset release -DKDTRAV_TESTS=ON -DKDTRAV_TOOLS=ON -DKDTRAV_VERIFY=ON >/dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release
