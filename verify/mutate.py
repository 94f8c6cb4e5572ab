#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Mutation testing: how many plausible bugs does the test suite catch?

Each mutant of verify/mutants.tsv replaces one piece of text in one source file of lib/
(a comparison turned, a check dropped, a bound cut). The script copies the committed
sources (git archive HEAD) to a scratch directory, builds them once with the tests, the
verifier and the tool, checks that the unmutated suite passes, then for each mutant:
applies it, rebuilds, runs ctest (stopping at the first failure), and restores the file.
A mutant is caught when a test fails (or times out), survives when the suite passes.
Mutants marked "equivalent:" carry a one-line argument that they cannot change an
answer; they are run too, and one that is caught was not equivalent after all.

  verify/mutate.py --check            every mutant applies (its text occurs exactly once)
  verify/mutate.py [--only ID,...] [--jobs N] [--work DIR] [--markdown FILE]

The suite runs in stages (STAGES: unit tests, then the verifier's tests, then the rest
but package_consumers, an install round trip no mutant can affect); a mutant stops at the
first stage that catches it. Most mutants touch a header every variant includes, so each
takes minutes on 2 cores.
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MUTANTS = os.path.join(REPO, "verify", "mutants.tsv")
EQUIVALENT = "equivalent:"


@dataclass
class Mutant:
    id: str
    area: str
    path: str
    find: str
    replace: str
    note: str
    line: int  # of verify/mutants.tsv, for messages

    @property
    def argued_equivalent(self):
        return self.note.startswith(EQUIVALENT)


def unescape(text):
    return text.replace("\\n", "\n").replace("\\t", "\t")


def load_mutants(path=MUTANTS):
    mutants, seen = [], set()
    with open(path, encoding="utf-8") as f:
        for number, raw in enumerate(f, 1):
            line = raw.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            cols = line.split("\t")
            if len(cols) != 6:
                sys.exit(f"{path}:{number}: expected 6 tab-separated columns, found {len(cols)}")
            m = Mutant(cols[0], cols[1], cols[2], unescape(cols[3]), unescape(cols[4]), cols[5], number)
            if m.id in seen:
                sys.exit(f"{path}:{number}: mutant id '{m.id}' used twice")
            if not m.find or m.find == m.replace:
                sys.exit(f"{path}:{number}: mutant '{m.id}' changes nothing")
            seen.add(m.id)
            mutants.append(m)
    return mutants


def apply_problem(mutant, source_root):
    """Why the mutant cannot be applied to the tree at source_root, or None."""
    path = os.path.join(source_root, mutant.path)
    if not os.path.isfile(path):
        return f"{mutant.path} does not exist"
    count = open(path, encoding="utf-8").read().count(mutant.find)
    if count != 1:
        return f"its text occurs {count} times in {mutant.path} (must be exactly once)"
    return None


def check(mutants, source_root):
    stale = [(m, apply_problem(m, source_root)) for m in mutants]
    stale = [(m, why) for m, why in stale if why]
    for m, why in stale:
        print(f"verify/mutants.tsv:{m.line}: mutant '{m.id}' is stale: {why}", file=sys.stderr)
    print(f"{len(mutants) - len(stale)} of {len(mutants)} mutants apply")
    return 1 if stale else 0


def run(cmd, cwd, log, timeout=None):
    with open(log, "w") as out:
        try:
            return subprocess.run(cmd, cwd=cwd, stdout=out, stderr=subprocess.STDOUT, timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            return -1


def first_failure(log):
    text = open(log, errors="replace").read()
    m = re.search(r"The following tests FAILED:\s*\n\s*\d+ - (\S+)", text)
    if m:
        return m.group(1)
    m = re.search(r"\d+/\d+ Test\s+#\d+: (\S+) \.+\*+(Failed|Timeout|Exception)", text)
    return m.group(1) if m else "ctest (see log)"


# The suite in stages, cheapest first, as SQLite's veryquick/quick/full: a mutant is
# built and tested stage by stage and stops at the first stage that catches it, so most
# mutants rebuild only the unit tests. A stage is a ctest label selection; what it builds
# is read from ctest itself (the executables its tests run).
STAGES = [("unit", ["-L", "^unit$"]), ("verify", ["-L", "^verify$"]),
          ("rest", ["-LE", "^(unit|verify)$", "-E", "^package_consumers$"])]


class Suite:
    def __init__(self, work, jobs):
        self.src = os.path.join(work, "src")
        self.build = os.path.join(work, "build")
        self.logs = os.path.join(work, "logs")
        self.jobs = str(jobs)
        self.targets = {}
        os.makedirs(self.logs, exist_ok=True)

    def export_head(self):
        """The committed tree in src/. Over an earlier export only the files whose
        content changed are written (git archive stamps every file with the commit's
        time), so that the scratch build rebuilds only what a new commit changed."""
        stage = os.path.join(os.path.dirname(self.src), "stage")
        shutil.rmtree(stage, ignore_errors=True)
        os.makedirs(stage)
        archive = subprocess.run(["git", "-C", REPO, "archive", "HEAD"], check=True, capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", stage], input=archive, check=True)
        wanted = set()
        for root, _, files in os.walk(stage):
            for name in files:
                rel = os.path.relpath(os.path.join(root, name), stage)
                wanted.add(rel)
                old, new = os.path.join(self.src, rel), os.path.join(stage, rel)
                if not os.path.isfile(old) or open(old, "rb").read() != open(new, "rb").read():
                    os.makedirs(os.path.dirname(old), exist_ok=True)
                    shutil.copyfile(new, old)  # mtime now: newer than any object built from the old content
        for root, _, files in os.walk(self.src):
            for name in files:
                path = os.path.join(root, name)
                if os.path.relpath(path, self.src) not in wanted:
                    os.remove(path)
        shutil.rmtree(stage)

    def configure(self):
        return run(["cmake", "-S", self.src, "-B", self.build, "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release",
                    "-DKDTRAV_TESTS=ON", "-DKDTRAV_TOOLS=ON", "-DKDTRAV_VERIFY=ON", "-DKDTRAV_INSTALL=OFF"],
                   self.src, os.path.join(self.logs, "configure.log"))

    def stage_targets(self, selection):
        """The build targets a stage's tests run: every argument of a test's command that
        is an executable file of the build tree (not a directory a test writes to)."""
        listing = subprocess.run(["ctest", "--test-dir", self.build, "--show-only=json-v1", *selection],
                                 capture_output=True, text=True, check=True).stdout
        targets = set()
        for test in json.loads(listing).get("tests", []):
            for arg in test.get("command", []):
                if arg.startswith(self.build + os.sep) and os.path.isfile(arg) and os.access(arg, os.X_OK):
                    targets.add(os.path.basename(arg))
        return sorted(targets)

    def build_and_test(self, name):
        """'passed', or the stage and the first failing test, or 'build failed'."""
        for stage, selection in STAGES:
            if stage not in self.targets:
                # ctest knows a gtest executable's tests only after it was built once.
                run(["cmake", "--build", self.build, "-j", self.jobs], self.src, os.path.join(self.logs, "all.log"))
                self.targets[stage] = self.stage_targets(selection)
            build_log = os.path.join(self.logs, f"{name}.{stage}.build.log")
            if run(["cmake", "--build", self.build, "-j", self.jobs, "--target", *self.targets[stage]], self.src,
                   build_log) != 0:
                return "build failed", build_log
            test_log = os.path.join(self.logs, f"{name}.{stage}.ctest.log")
            rc = run(["ctest", "--test-dir", self.build, "-j", self.jobs, "--stop-on-failure", "--timeout", "600",
                      "--output-on-failure", *selection], self.src, test_log)
            if rc != 0:
                return f"{stage}: {first_failure(test_log)}", test_log
        return "passed", None


def mutate_all(mutants, args):
    work = args.work or tempfile.mkdtemp(prefix="kdtrav-mutate-")
    suite = Suite(work, args.jobs)
    head = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"], capture_output=True,
                          text=True).stdout.strip()
    print(f"mutation testing at {head}, {len(mutants)} mutants, scratch tree {work}", flush=True)
    suite.export_head()
    stale = [m for m in mutants if apply_problem(m, suite.src)]
    if stale:
        sys.exit("stale mutants (run verify/mutate.py --check): " + ", ".join(m.id for m in stale))
    if suite.configure() != 0:
        sys.exit(f"configure failed: {suite.logs}/configure.log")
    start = time.monotonic()
    outcome, log = suite.build_and_test("baseline")
    if outcome != "passed":
        sys.exit(f"the unmutated suite does not pass ({outcome}): {log}")
    print(f"baseline: suite passes ({time.monotonic() - start:.0f} s)", flush=True)

    results = []
    for i, m in enumerate(mutants, 1):
        path = os.path.join(suite.src, m.path)
        original = open(path, encoding="utf-8").read()
        with open(path, "w", encoding="utf-8") as f:
            f.write(original.replace(m.find, m.replace, 1))
        start = time.monotonic()
        try:
            outcome, log = suite.build_and_test(m.id)
        finally:
            with open(path, "w", encoding="utf-8") as f:
                f.write(original)
        verdict = ("survived" if outcome == "passed" else
                   "did not build" if outcome == "build failed" else "caught")
        results.append((m, verdict, outcome))
        print(f"[{i}/{len(mutants)}] {m.id:18} {verdict:9} {'' if verdict != 'caught' else 'by ' + outcome}"
              f" ({time.monotonic() - start:.0f} s)", flush=True)
    report(results, head, args.markdown)
    return 0 if all(v != "survived" or m.argued_equivalent for m, v, _ in results) else 1


def report(results, head, markdown):
    caught = sum(v == "caught" for _, v, _ in results)
    equivalent = [m for m, v, _ in results if v == "survived" and m.argued_equivalent]
    survived = [m for m, v, _ in results if v == "survived" and not m.argued_equivalent]
    unbuilt = [m for m, v, _ in results if v == "did not build"]
    scored = caught + len(survived)
    print(f"score: {caught} of {scored} non-equivalent mutants caught; {len(equivalent)} equivalent (argued), "
          f"{len(unbuilt)} did not build")
    for m in survived:
        print(f"  SURVIVED {m.id} ({m.path}): {m.note}")
    if not markdown:
        return
    with open(markdown, "w", encoding="utf-8") as f:
        f.write(f"Produced by `verify/mutate.py --markdown` at {head}: {caught} of {scored} non-equivalent "
                f"mutants caught, {len(equivalent)} argued equivalent.\n\n")
        f.write("| mutant | area | file | what it breaks | verdict |\n|---|---|---|---|---|\n")
        for m, v, outcome in results:
            verdict = f"caught by `{outcome}`" if v == "caught" else v
            f.write(f"| `{m.id}` | {m.area} | `{m.path}` | {m.note} | {verdict} |\n")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--check", action="store_true", help="only check that every mutant applies")
    p.add_argument("--source", default=REPO, help="tree --check looks at (default: this repository)")
    p.add_argument("--only", help="comma-separated mutant ids, run in this order")
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    p.add_argument("--work", help="scratch directory (default: a new temporary one)")
    p.add_argument("--markdown", help="write the result table to this file")
    args = p.parse_args()
    mutants = load_mutants()
    if args.only:
        wanted = args.only.split(",")
        unknown = [w for w in wanted if w not in {m.id for m in mutants}]
        if unknown:
            sys.exit("unknown mutant id(s): " + ", ".join(unknown))
        by_id = {m.id: m for m in mutants}
        mutants = [by_id[w] for w in wanted]  # in the order given
    if args.check:
        return check(mutants, args.source)
    if shutil.which("ninja") is None:
        sys.exit("ninja is needed (scripts/install_deps.sh test)")
    return mutate_all(mutants, args)


if __name__ == "__main__":
    sys.exit(main())
