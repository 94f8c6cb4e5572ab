#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Executions per second of two builds of one harness, side by side on the same corpus
# (docs/verification.md, "Fuzzing"): a replay of the corpus (-runs=0, libFuzzer's INITED
# line), one after the other, then a live campaign of SECONDS from a copy of the corpus,
# both at once so that they share the machine alike. Each is one process (one core at
# most). Prints, per build, the executions, wall and CPU seconds, and executions per
# wall second and per CPU second (the machine is shared: compare the two, not runs).
# A build in an OUT directory of fuzz/build.sh (or `cmake --install BUILD --component
# fuzzers`) runs as OSS-Fuzz and ClusterFuzzLite run it: the [libfuzzer] options of its
# BINARY.options become flags, from the binary's directory (dict = NAME.dict is found
# there); the flags below come after them. A bare binary runs with these flags alone.
#
#   fuzz/compare_speed.sh BEFORE AFTER CORPUS [SECONDS [DICT]]
set -euo pipefail
[[ $# -ge 3 ]] || { echo "usage: $0 BEFORE AFTER CORPUS [SECONDS [DICT]]" >&2; exit 2; }
before="$(realpath "$1")" after="$(realpath "$2")" corpus="$(realpath "$3")" seconds="${4:-60}"
dict=()
[[ -n "${5:-}" ]] && dict=(-dict="$(realpath "$5")")
for bin in "$before" "$after"; do [[ -x "$bin" ]] || { echo "$0: $bin is not an executable" >&2; exit 2; }; done
[[ -d "$corpus" ]] || { echo "$0: $corpus is not a directory" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# name mode executions wall user sys -> one table row
row() { awk -v n="$1" -v m="$2" -v e="$3" -v w="$4" -v u="$5" -v s="$6" \
  'BEGIN { printf "%-8s %-7s %9d %8.1f %8.1f %10.0f %10.0f\n", n, m, e, w, u + s, e / w, e / (u + s) }'; }
# The flags of BINARY.options, one per line (fuzz/check_build.sh reads them alike).
options() { [[ -f "$1.options" ]] && sed -n 's/^[[:space:]]*\([a-z_]*\)[[:space:]]*=[[:space:]]*\(.*\)$/-\1=\2/p' "$1.options"; true; }
run() {  # name binary log args...
  local name="$1" bin="$2" log="$3"
  shift 3
  local flags
  mapfile -t flags < <(options "$bin")
  (cd "$(dirname "$bin")" &&
    /usr/bin/time -f "%e %U %S" -o "$log.time" "$bin" "${flags[@]}" -rss_limit_mb=4096 "$@" >"$log" 2>&1)
}
echo "corpus $corpus: $(ls "$corpus" | wc -l) inputs; live campaign ${seconds}s; $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
for name in before after; do
  bin=$before && [[ $name == after ]] && bin=$after
  echo "$name: $bin $(options "$bin" | tr '\n' ' ')"
done
printf "%-8s %-7s %9s %8s %8s %10s %10s\n" build mode execs wall_s cpu_s exec/s exec/cpu_s
for name in before after; do
  bin=$before && [[ $name == after ]] && bin=$after
  run $name "$bin" "$work/$name.replay" -runs=0 "$corpus"
  execs=$(sed -n 's/^#\([0-9]*\)[[:space:]]*INITED.*/\1/p' "$work/$name.replay")
  row $name replay "$execs" $(cat "$work/$name.replay.time")
done
for name in before after; do
  bin=$before && [[ $name == after ]] && bin=$after
  mkdir "$work/$name.corpus" && cp "$corpus"/* "$work/$name.corpus/"
  run $name "$bin" "$work/$name.live" -max_total_time="$seconds" -seed=5 -max_len=1024 "${dict[@]}" \
    "$work/$name.corpus" &
done
wait
for name in before after; do
  execs=$(sed -n 's/^Done \([0-9]*\) runs.*/\1/p' "$work/$name.live")
  row $name live "$execs" $(cat "$work/$name.live.time")
done
