#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs a libFuzzer campaign for one harness (or all) for N seconds with -fork workers,
# then merges the new inputs into a work corpus (not the committed seed corpus: merge that
# into fuzz/corpus/<fuzzer>/ with -merge=1 -use_counters=0, docs/verification.md, and keep
# every crash as a named regression input).
#
#   fuzz/run_campaign.sh [FUZZER|all] [SECONDS] [WORKERS]
#   FUZZER: a directory name of fuzz/corpus/ (fuzz_differential, fuzz_tree, ...; default
#   all of them), SECONDS default 60, WORKERS default 2
#
# The fuzzers are taken from KDTRAV_FUZZ_BIN: an OUT directory of fuzz/build.sh (the CI
# uses fuzz/check_build.sh's, build-oss-fuzz/out), or by default the local clang build:
#   cmake --preset fuzz && cmake --build --preset fuzz --target fuzzers    (build-fuzz/fuzz)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bindir="${KDTRAV_FUZZ_BIN:-$root/build-fuzz/fuzz}"
logs="${KDTRAV_FUZZ_WORK:-$(dirname "$bindir")}"
which="${1:-all}"
seconds="${2:-60}"
workers="${3:-2}"
harnesses=($(ls "$root/fuzz/corpus"))
[[ "$which" != all ]] && harnesses=("$which")

for h in "${harnesses[@]}"; do
  bin="$bindir/$h"
  [[ -x "$bin" ]] || { echo "missing $bin: build it first (see the header of this script)" >&2; exit 2; }
  work="$logs/fuzz-work/$h"
  artifacts="$logs/fuzz-artifacts/$h/"
  mkdir -p "$work" "$artifacts"
  max_len=$(sed -n 's/^max_len = //p' "$root/fuzz/options/$h.options")
  echo "== $h: ${seconds}s, $workers workers; artifacts in $artifacts"
  # -fork keeps going in fresh processes; -ignore_crashes=1 collects every crash.
  "$bin" -fork="$workers" -ignore_crashes=1 -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=10 \
    -max_len="$max_len" -dict="$root/fuzz/dict/$h.dict" -artifact_prefix="$artifacts" \
    "$work" "$root/fuzz/corpus/$h" 2>&1 | tee "$logs/campaign-$h.log" |
    grep -E '^#[0-9]+.*(pulse|DONE)|INFO: fuzzed for|==ERROR|SUMMARY|crash-|timeout-|oom-' || true
  # Throughput: the last status line's executions, exec/s and time (-fork prints
  # "#N: cov: ... exec/s R ... time: Ts", without the colon after exec/s).
  grep -E '^#[0-9]+' "$logs/campaign-$h.log" | tail -1 |
    sed -E "s/^#([0-9]+).*exec\/s:? ([0-9]+).*time: ([0-9]+)s.*/$h: \1 executions, exec\/s \2 (last pulse), \3 s/" || true
  n=$(find "$artifacts" -type f | wc -l)
  echo "$h: $n artifact(s)"
done
