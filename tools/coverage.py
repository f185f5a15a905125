#!/usr/bin/env python3
"""Coverage benchmark of `sextant solve` (issue 15, section 3): solved or not (and why), time,
makespan and metric value per instance, as a markdown table on stdout.

Instances: the coverage domains of bench/planner/coverage/ (deadlines from timed literals,
compiled timed literals, required concurrency, dead ends the relaxed plan misses, a large
ground task), the examples of
examples/domains/, the AUV missions of examples/auv/ and the numeric examples of
examples/features/numeric-*/. Every plan found is checked with
`sextant validate`, which must print the same metric value as `sextant solve` (issue 23).
Not part of the CI tests: the whole run takes a few minutes.

Usage: tools/coverage.py [--sextant BUILD/bin/sextant] [--time-limit 30] [--filter SUBSTR]
  e.g. nice -n 10 tools/coverage.py --sextant build-temporal/bin/sextant
"""

import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# (class, folder) in the order of the table.
SUITES = [
    ("deadlines (TILs)", "bench/planner/coverage/skywatch"),
    ("compiled TILs", "bench/planner/coverage/skywatch-compiled"),
    ("required concurrency", "bench/planner/coverage/fusebox"),
    ("required concurrency", "bench/planner/coverage/doorway"),
    ("required concurrency", "bench/planner/coverage/cellar"),
    ("required concurrency", "bench/planner/coverage/latch"),
    ("required concurrency", "bench/planner/coverage/kilnworks"),
    ("required concurrency", "bench/planner/coverage/machineshop"),
    ("dead ends (floor-tile)", "bench/planner/coverage/floortile"),
    ("openstacks-like", "bench/planner/coverage/stacks"),
    ("large ground task", "bench/planner/coverage/fleet"),
    ("deadlines (closing TILs)", "bench/planner/coverage/courier"),
    ("compiled deadlines", "bench/planner/coverage/courier-compiled"),
    ("store areas, hoists (storage-like)", "bench/planner/coverage/storage"),
    ("pushed stones (sokoban-like)", "bench/planner/coverage/sokoban"),
    ("many objects (depots hand-coded)", "bench/planner/coverage/depots"),
    ("many objects (rovers hand-coded)", "bench/planner/coverage/rovers"),
]


def instances():
    for cls, folder in SUITES:
        domain = os.path.join(ROOT, folder, "domain.pddl")
        for problem in sorted(glob.glob(os.path.join(ROOT, folder, "p*.pddl"))):
            yield cls, domain, problem
    for folder in sorted(glob.glob(os.path.join(ROOT, "examples/domains/*/"))):
        domain = os.path.join(folder, "domain.pddl")
        for problem in sorted(glob.glob(os.path.join(folder, "p*.pddl"))):
            yield "example", domain, problem
    auv = os.path.join(ROOT, "examples/auv")
    for problem in sorted(glob.glob(os.path.join(auv, "mission-*.pddl"))):
        yield "AUV mission", os.path.join(auv, "domain.pddl"), problem
    # Numeric fluents (issue 23): the hand-written p* and the generated g* instances.
    for folder in sorted(glob.glob(os.path.join(ROOT, "examples/features/numeric-*/"))):
        domain = os.path.join(folder, "domain.pddl")
        problems = glob.glob(os.path.join(folder, "p*.pddl")) + glob.glob(os.path.join(folder, "g*.pddl"))
        for problem in sorted(problems):
            yield "numeric", domain, problem


def last_line(text, prefix):
    lines = [l for l in text.splitlines() if l.startswith(prefix)]
    return lines[-1] if lines else ""


def run(sextant, cls, domain, problem, limit):
    name = os.path.relpath(problem, ROOT)
    begin = time.monotonic()
    try:
        p = subprocess.run([sextant, "solve", "--time-limit", str(limit), domain, problem],
                           capture_output=True, text=True, timeout=limit + 60)
    except subprocess.TimeoutExpired:
        return [cls, name, "no", f"killed after {limit + 60} s", "-", "-", "-", "-"]
    wall = time.monotonic() - begin
    ground = re.search(r"(\d+) ground actions", p.stderr)
    actions = ground.group(1) if ground else "-"
    if p.returncode == 0:
        m = re.search(r"makespan (\S+)", last_line(p.stderr, "plan:"))
        with tempfile.NamedTemporaryFile("w", suffix=".plan", delete=False) as f:
            f.write(p.stdout)
        v = subprocess.run([sextant, "validate", domain, problem, f.name],
                           capture_output=True, text=True)
        os.unlink(f.name)
        verdict = "yes" if v.returncode == 0 else "INVALID PLAN"
        # The metric's value (issue 23), as solve prints it; validate must print the same.
        metric = re.search(r"= (\S+)$", last_line(p.stderr, "metric:"))
        checked = re.search(r"= (\S+)$", last_line(v.stdout, "metric:"))
        if metric and (not checked or checked.group(1) != metric.group(1)):
            verdict = "METRIC MISMATCH"
        return [cls, name, verdict, "", f"{wall:.2f}", m.group(1) if m else "?",
                metric.group(1) if metric else "-", actions]
    why = last_line(p.stderr, "sextant:").replace("sextant: ", "")
    verdict = {3: "no (unsolvable)", 4: "no (gave up)"}.get(p.returncode, f"error {p.returncode}")
    return [cls, name, verdict, why[:110], f"{wall:.2f}", "-", "-", actions]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sextant", default=os.path.join(ROOT, "build/bin/sextant"))
    ap.add_argument("--time-limit", type=float, default=30)
    ap.add_argument("--filter", default="")
    args = ap.parse_args()
    rows = [run(args.sextant, *inst, args.time_limit) for inst in instances()
            if args.filter in os.path.relpath(inst[2], ROOT)]  # not the checkout's own path
    print(f"`sextant solve --time-limit {args.time_limit:g}`; time: wall seconds of the whole "
          "run (parsing and grounding included); plans checked with `sextant validate`.\n")
    print("| class | instance | solved | why not | time (s) | makespan | metric | ground actions |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
        sys.stdout.flush()
    solved = sum(1 for r in rows if r[2] == "yes")
    print(f"\n{solved} of {len(rows)} solved.")
    return 0 if all(r[2] not in ("INVALID PLAN", "METRIC MISMATCH") for r in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
