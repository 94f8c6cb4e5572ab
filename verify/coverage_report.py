#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Line and branch coverage of lib/ by the verification suite (docs/verification.md).

Usage:
  cmake -S . -B build-cov -G Ninja -DKDTRAV_TOOLS=OFF -DCMAKE_BUILD_TYPE=Release \
        -DCMAKE_CXX_FLAGS_RELEASE="-O1 -DNDEBUG" -DCMAKE_CXX_FLAGS=--coverage -DCMAKE_EXE_LINKER_FLAGS=--coverage
  ninja -C build-cov test_properties test_teeth test_regressions exhaustive test_oracle \
        fuzz_tree_replay fuzz_ply_replay fuzz_obj_replay fuzz_stl_replay fuzz_differential_replay
  (cd build-cov && ctest -j2 -R "Contract|Builder|Oracle|Teeth|Regression|verify_|fuzz_")
  verify/coverage_report.py build-cov

Runs gcov (JSON output) on every .gcda file and merges the results per source file
under lib/: header code (the traversal variants) is compiled into many test
translation units, so a line counts as covered when any of them executed it, and a
branch (line, index) when any of them took it.
"""
import gzip, json, os, subprocess, sys, tempfile
from collections import defaultdict

build = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "build-cov")
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
lib = os.path.join(root, "lib") + os.sep
lines = defaultdict(dict)     # file -> line -> executed?
branches = defaultdict(dict)  # file -> (line, i) -> taken?
gcdas = [os.path.join(d, f) for d, _, fs in os.walk(build) for f in fs if f.endswith(".gcda")]
with tempfile.TemporaryDirectory() as tmp:
    for g in gcdas:
        subprocess.run(["gcov", "--json-format", "--branch-probabilities", "-o", os.path.dirname(g), g],
                       cwd=tmp, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for out in os.listdir(tmp):
            if not out.endswith(".gcov.json.gz"):
                continue
            with gzip.open(os.path.join(tmp, out)) as f:
                data = json.load(f)
            os.remove(os.path.join(tmp, out))
            for fi in data["files"]:
                path = os.path.normpath(os.path.join(data.get("current_working_directory", ""), fi["file"]))
                if not path.startswith(lib):
                    continue
                for ln in fi["lines"]:
                    n = ln["line_number"]
                    lines[path][n] = lines[path].get(n, False) or ln["count"] > 0
                    for i, b in enumerate(ln.get("branches", [])):
                        key = (n, i)
                        branches[path][key] = branches[path].get(key, False) or b["count"] > 0

tl = tc = tb = tbc = 0
print(f"{'file':58} {'lines':>14} {'branches':>14}")
for path in sorted(lines):
    l = lines[path]; b = branches[path]
    lc, bc = sum(l.values()), sum(b.values())
    tl += len(l); tc += lc; tb += len(b); tbc += bc
    lp = 100.0 * lc / len(l) if l else 100.0
    bp = 100.0 * bc / len(b) if b else 100.0
    print(f"{os.path.relpath(path, root):58} {lc:5}/{len(l):<5}{lp:5.1f}% {bc:5}/{len(b):<5}{bp:5.1f}%")
print(f"{'total lib/':58} {tc:5}/{tl:<5}{100.0*tc/max(tl,1):5.1f}% {tbc:5}/{tb:<5}{100.0*tbc/max(tb,1):5.1f}%")
