#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs a libFuzzer campaign for one harness (or all) for N seconds with -fork workers,
# then merges the new inputs into a work corpus (not the committed seed corpus: copy
# small, interesting ones into fuzz/corpus/<harness>/ by hand, and every crash into
# verify/regressions/ as a named case).
#
#   fuzz/run_campaign.sh [HARNESS|all] [SECONDS] [WORKERS]
#   HARNESS: differential | tree | mesh | image (default all), SECONDS default 60, WORKERS default 2
#
# Needs the clang build:  CXX=clang++-14 cmake -S . -B build-fuzz -G Ninja -DKDTRAV_FUZZ=ON
#                         ninja -C build-fuzz fuzz_differential fuzz_tree fuzz_mesh fuzz_image
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${KDTRAV_FUZZ_BUILD:-$root/build-fuzz}"
which="${1:-all}"
seconds="${2:-60}"
workers="${3:-2}"
harnesses=(differential tree mesh image)
[[ "$which" != all ]] && harnesses=("$which")

for h in "${harnesses[@]}"; do
  bin="$build/fuzz/fuzz_$h"
  [[ -x "$bin" ]] || { echo "missing $bin: build it first (see the header of this script)" >&2; exit 2; }
  work="$build/fuzz-work/$h"
  artifacts="$build/fuzz-artifacts/$h/"
  mkdir -p "$work" "$artifacts"
  dict=()
  [[ -f "$root/fuzz/$h.dict" ]] && dict=(-dict="$root/fuzz/$h.dict")
  echo "== $h: ${seconds}s, $workers workers; artifacts in $artifacts"
  # -fork keeps going in fresh processes; -ignore_crashes=1 collects every crash.
  "$bin" -fork="$workers" -ignore_crashes=1 -max_total_time="$seconds" -rss_limit_mb=4096 -timeout=10 \
    -artifact_prefix="$artifacts" "${dict[@]}" "$work" "$root/fuzz/corpus/$h" 2>&1 | tee "$build/fuzz-$h.log" |
    grep -E '^#[0-9]+.*(pulse|DONE)|INFO: fuzzed for|==ERROR|SUMMARY|crash-|timeout-|oom-' || true
  # Throughput: the last status line's executions, exec/s and time (-fork prints
  # "#N: cov: ... exec/s R ... time: Ts", without the colon after exec/s).
  grep -E '^#[0-9]+' "$build/fuzz-$h.log" | tail -1 |
    sed -E "s/^#([0-9]+).*exec\/s:? ([0-9]+).*time: ([0-9]+)s.*/$h: \1 executions, exec\/s \2 (last pulse), \3 s/" || true
  n=$(find "$artifacts" -type f | wc -l)
  echo "$h: $n artifact(s)"
done
