#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Coverage of lib/ by fuzzing alone: builds every harness with clang's source-based
# coverage through fuzz/build.sh, as OSS-Fuzz's coverage build does (SANITIZER=coverage,
# -fprofile-instr-generate -fcoverage-mapping, libFuzzer), replays each fuzzer's seed
# corpus (fuzz/corpus/<fuzzer>/, plus DIR/<fuzzer>/ of every DIR in KDTRAV_FUZZ_CORPORA,
# colon-separated, such as build-fuzz/fuzz-work of a campaign), merges the profiles with
# llvm-profdata-14 and prints llvm-cov-14's line and branch coverage per file of lib/.
#
#   fuzz/coverage.sh [BUILD_DIR]              (default build-fuzz-cov)
#   fuzz/coverage.sh [BUILD_DIR] --update-docs
# --update-docs also writes the table into docs/verification.md, between the
# fuzz-coverage markers of its "Fuzzing" section.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
dir="$(realpath -m "${1:-$root/build-fuzz-cov}")"
update_docs="${2:-}"
out="$dir/out"
rm -rf "$out" "$dir/profiles" && mkdir -p "$out" "$dir/profiles"

export CXX="${CXX:-clang++-14}" OUT="$out" WORK="$dir" SANITIZER=coverage FUZZING_ENGINE=libfuzzer
export LIB_FUZZING_ENGINE=-fsanitize=fuzzer
export CXXFLAGS="-O1 -fno-omit-frame-pointer -gline-tables-only -fprofile-instr-generate -fcoverage-mapping"
"$root/fuzz/build.sh" >"$dir/build.log" 2>&1 || { tail -30 "$dir/build.log"; exit 1; }

bins=()
for bin in $(find "$out" -maxdepth 1 -type f -executable | sort); do
  f=$(basename "$bin")
  inputs=("$root/fuzz/corpus/$f")
  IFS=: read -r -a extra <<<"${KDTRAV_FUZZ_CORPORA:-}"
  for d in "${extra[@]}"; do [[ -d "$d/$f" ]] && inputs+=("$d/$f"); done
  # -runs=0: each input once, no mutation; the profile is written at exit.
  LLVM_PROFILE_FILE="$dir/profiles/$f.profraw" "$bin" -runs=0 -rss_limit_mb=4096 "${inputs[@]}" \
    >"$dir/$f.log" 2>&1 || { tail -5 "$dir/$f.log"; echo "$f failed on its corpus" >&2; exit 1; }
  bins+=("$bin")
done
llvm-profdata-14 merge -sparse "$dir"/profiles/*.profraw -o "$dir/fuzz.profdata"
objects=("${bins[0]}")  # llvm-cov: the first binary, then -object for each further one
for bin in "${bins[@]:1}"; do objects+=(-object "$bin"); done
llvm-cov-14 export -summary-only -instr-profile "$dir/fuzz.profdata" "${objects[@]}" "$root/lib" >"$dir/summary.json"

table=$(python3 - "$dir/summary.json" "$root" <<'EOF'
import json, sys
data = json.load(open(sys.argv[1]))["data"][0]
root = sys.argv[2].rstrip("/") + "/"
def cell(s):
    return f'{s["covered"]:>5}/{s["count"]:<5} {s["percent"] if s["count"] else 100.0:6.1f}%'
print(f'{"file":<52}{"lines":>18}{"branches":>20}')
for f in sorted(data["files"], key=lambda f: f["filename"]):
    name = f["filename"].replace(root, "")
    print(f'{name:<52}{cell(f["summary"]["lines"]):>18}{cell(f["summary"]["branches"]):>20}')
t = data["totals"]
print(f'{"total lib/":<52}{cell(t["lines"]):>18}{cell(t["branches"]):>20}')
EOF
)
echo "$table"
commit=$(git -C "$root" rev-parse --short HEAD)
fuzzers=$(find "$out" -maxdepth 1 -type f -executable -printf '%f\n' | sort | tr '\n' ' ')
echo "fuzzers: $fuzzers(commit $commit)"

if [[ "$update_docs" == --update-docs ]]; then
  doc="$root/docs/verification.md"
  python3 - "$doc" "$commit" "$fuzzers" <<EOF
import re, sys
doc, commit, fuzzers = sys.argv[1], sys.argv[2], sys.argv[3].split()
table = """$table"""
text = open(doc).read()
block = ("<!-- fuzz-coverage:begin (written by fuzz/coverage.sh --update-docs) -->\n"
         "\`\`\`\n" + table + "\n\`\`\`\n\n"
         f"Measured at commit {commit} on the committed seed corpora of {len(fuzzers)} fuzzers "
         f"({', '.join('\`' + f + '\`' for f in fuzzers)}).\n"
         "<!-- fuzz-coverage:end -->")
new, n = re.subn(r"<!-- fuzz-coverage:begin.*?<!-- fuzz-coverage:end -->", lambda m: block, text, flags=re.S)
if n != 1: sys.exit("docs/verification.md: no fuzz-coverage markers")
open(doc, "w").write(new)
EOF
  echo "docs/verification.md updated"
fi
