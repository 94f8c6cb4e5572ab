#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The test of fuzz/build.sh: runs it in an OSS-Fuzz-like environment (clang-14, libFuzzer,
# ASan + UBSan in CXXFLAGS, the engine in LIB_FUZZING_ENGINE, an empty OUT) and checks
# what it leaves in OUT, as OSS-Fuzz's bad-build check would and a little more:
#   - one fuzzer per harness source (a fuzz/*.cpp defining LLVMFuzzerTestOneInput), and
#     per seed corpus directory fuzz/corpus/fuzz_*/, and nothing else executable;
#   - for each, <fuzzer>_seed_corpus.zip holding exactly its corpus files, a non-empty
#     <fuzzer>.dict of valid entries, and <fuzzer>.options naming that dictionary;
#   - each fuzzer needs no shared library a fuzzing machine lacks (only libc, libm,
#     libstdc++, libgcc_s and the loader: GMP, MPFR and zlib are linked in);
#   - each one runs SECONDS (default 5) on its unzipped seed corpus, with its options, from
#     inside OUT as ClusterFuzz runs it, and exits 0 with no artifact.
#
#   fuzz/check_build.sh [OUT [SECONDS]]     (OUT default build-oss-fuzz/out; emptied first)
# Set SANITIZER=memory for a MemorySanitizer build of the harnesses that support it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$(realpath -m "${1:-$root/build-oss-fuzz/out}")"
seconds="${2:-5}"
rm -rf "$out" && mkdir -p "$out"

export CXX="${CXX:-clang++-14}" OUT="$out" WORK="$(dirname "$out")"
export SANITIZER="${SANITIZER:-address}" FUZZING_ENGINE=libfuzzer LIB_FUZZING_ENGINE=-fsanitize=fuzzer
case "$SANITIZER" in
  memory) sanitize="-fsanitize=memory -fsanitize-memory-track-origins" ;;
  *) sanitize="-fsanitize=address,undefined -fno-sanitize-recover=all" ;;
esac
export CXXFLAGS="-O1 -fno-omit-frame-pointer -gline-tables-only $sanitize -fsanitize=fuzzer-no-link"
echo "== fuzz/build.sh: CXX=$CXX CXXFLAGS=$CXXFLAGS LIB_FUZZING_ENGINE=$LIB_FUZZING_ENGINE OUT=$OUT"
"$root/fuzz/build.sh" >"$WORK/build.log" 2>&1 || { tail -30 "$WORK/build.log"; echo "fuzz/build.sh failed" >&2; exit 1; }

failures=0
problem() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# The harnesses expected: every harness source and every corpus directory.
expected=$( (grep -l LLVMFuzzerTestOneInput "$root"/fuzz/*.cpp | grep -v replay_main.cpp | xargs -n1 basename |
  sed 's/\.cpp$//; s/^/fuzz_/'
  ls "$root/fuzz/corpus") | sort -u)
if [[ "$SANITIZER" == memory ]]; then
  # The harnesses that link the exact oracle are not built under MSan (fuzz/build.sh).
  expected=$(echo "$expected" | grep -E '^fuzz_(ply|obj|stl|c_api)$')
fi
built=$(find "$out" -maxdepth 1 -type f -executable -printf '%f\n' | sort)
[[ "$built" == "$expected" ]] || problem "fuzzers in OUT: $(echo $built) ; expected: $(echo $expected)"

for f in $expected; do
  bin="$out/$f"
  [[ -x "$bin" ]] || { problem "$f: no fuzzer"; continue; }
  corpus="$root/fuzz/corpus/$f"
  [[ -d "$corpus" ]] || problem "$f: no seed corpus directory fuzz/corpus/$f"
  zip="$out/${f}_seed_corpus.zip"
  if [[ ! -f "$zip" ]]; then
    problem "$f: no ${f}_seed_corpus.zip"
  else
    in_zip=$(cmake -E tar tf "$zip" | sort)
    in_dir=$(ls "$corpus" 2>/dev/null | sort)
    [[ -n "$in_zip" && "$in_zip" == "$in_dir" ]] || problem "$f: the zip does not hold exactly fuzz/corpus/$f"
  fi
  dict="$out/$f.dict"
  entries=$(grep -cE '^"' "$dict" 2>/dev/null || true)
  [[ "${entries:-0}" -gt 0 ]] || problem "$f: no $f.dict with entries"
  bad=$(grep -vE '^(#.*|"([^"\\]|\\.)*"|[[:space:]]*)$' "$dict" 2>/dev/null | head -1 || true)
  [[ -z "$bad" ]] || problem "$f: $f.dict has an invalid line: $bad"
  options="$out/$f.options"
  grep -qE "^dict = $f\.dict$" "$options" 2>/dev/null || problem "$f: $f.options does not name $f.dict"
  libs=$(readelf -d "$bin" | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p' |
    grep -vE '^(libc|libm|libstdc\+\+|libgcc_s|libpthread|libdl|librt|ld-linux-x86-64)\.so' || true)
  [[ -z "$libs" ]] || problem "$f: needs shared libraries a fuzzing machine lacks: $(echo $libs)"

  # The options as command-line flags, then a short run on the unzipped seed corpus.
  flags=$(sed -n 's/^[[:space:]]*\([a-z_]*\)[[:space:]]*=[[:space:]]*\(.*\)$/-\1=\2/p' "$options" 2>/dev/null || true)
  seeds="$WORK/seeds/$f" artifacts="$WORK/artifacts/$f/"
  rm -rf "$seeds" "$artifacts" && mkdir -p "$seeds" "$artifacts"
  [[ -f "$zip" ]] && (cd "$seeds" && cmake -E tar xf "$zip")
  if ! (cd "$out" && ./"$f" $flags -max_total_time="$seconds" -timeout=10 -artifact_prefix="$artifacts" \
    "$seeds" >"$WORK/$f.log" 2>&1); then
    problem "$f: the run failed (log $WORK/$f.log)"
    grep -E '==ERROR|SUMMARY|runtime error|^[A-Za-z ]+: ' "$WORK/$f.log" | head -5 >&2 || true
  fi
  [[ -z "$(ls -A "$artifacts")" ]] || problem "$f: left artifacts in $artifacts"
  echo "$f: $(grep -E '^#[0-9]+' "$WORK/$f.log" | tail -1 | sed -E 's/^#([0-9]+).*exec\/s: ([0-9]+).*/\1 executions, \2 exec\/s/')"
done

if [[ $failures -ne 0 ]]; then
  echo "fuzz/check_build.sh: $failures problem(s) with the OSS-Fuzz build in $out" >&2
  exit 1
fi
echo "fuzz/check_build.sh: $(echo "$expected" | wc -w) fuzzers in $out, each with its corpus zip, dictionary and options, each ran ${seconds}s clean"
