#!/usr/bin/env python3
"""Writes the storage coverage family (issue 25, section 4): the shape of the IPC 2006 storage
domain (temporal), written for Sextant, nothing copied. Hoists move crates from a container
into the store areas of depots. A store area holds one hoist or one crate (`clear` when it
holds neither); store areas of a depot are connected in a grid, one of them (the depot's
access point) to the load area, a transit area any number of hoists may stand in, which is
also connected to every store area of the container. A hoist lifts a crate from a store area
next to the one it stands in (or from the load area) and drops it into a clear one next to
it; it moves between connected areas, into a store area only when that one is clear. So a
crate dropped at a depot's access point shuts the hoists inside it in (they can lift it back
out, with a crate in hand there is nowhere to go), and a depot fills from the far end.
Deterministic: the files are the same on every run.

Usage: generate.py [OUTDIR]   (default: the folder of this script)
"""

import os
import sys

DOMAIN = """\
; storage: hoists lift crates out of a container and drop them into the store areas of depots.
; A store area holds one hoist or one crate; the load area (a transit area) any number of hoists.
(define (domain storage)
  (:requirements :strips :typing :durative-actions)
  (:types hoist crate place area - object
          container depot - place
          storearea transitarea - area)
  (:predicates (clear ?s - storearea) (area-in ?s - storearea ?p - place)
               (crate-in ?c - crate ?p - place) (on ?c - crate ?s - storearea)
               (available ?h - hoist) (lifting ?h - hoist ?c - crate)
               (at ?h - hoist ?a - area) (connected ?a ?b - area))
  (:durative-action lift
    :parameters (?h - hoist ?c - crate ?s - storearea ?a - area ?p - place)
    :duration (= ?duration 2)
    :condition (and (at start (available ?h)) (at start (on ?c ?s)) (over all (at ?h ?a))
                    (over all (connected ?s ?a)) (over all (area-in ?s ?p)))
    :effect (and (at start (not (available ?h))) (at start (not (on ?c ?s)))
                 (at start (not (crate-in ?c ?p)))
                 (at end (lifting ?h ?c)) (at end (clear ?s))))
  (:durative-action drop
    :parameters (?h - hoist ?c - crate ?s - storearea ?a - area ?p - place)
    :duration (= ?duration 2)
    :condition (and (at start (lifting ?h ?c)) (at start (clear ?s)) (over all (at ?h ?a))
                    (over all (connected ?s ?a)) (over all (area-in ?s ?p)))
    :effect (and (at start (not (lifting ?h ?c))) (at start (not (clear ?s)))
                 (at end (available ?h)) (at end (on ?c ?s)) (at end (crate-in ?c ?p))))
  (:durative-action move
    :parameters (?h - hoist ?from ?to - storearea)
    :duration (= ?duration 1)
    :condition (and (at start (at ?h ?from)) (at start (clear ?to))
                    (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?h ?from))) (at start (not (clear ?to)))
                 (at end (at ?h ?to)) (at end (clear ?from))))
  (:durative-action go-out
    :parameters (?h - hoist ?from - storearea ?to - transitarea)
    :duration (= ?duration 1)
    :condition (and (at start (at ?h ?from)) (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?h ?from))) (at end (at ?h ?to)) (at end (clear ?from))))
  (:durative-action go-in
    :parameters (?h - hoist ?from - transitarea ?to - storearea)
    :duration (= ?duration 1)
    :condition (and (at start (at ?h ?from)) (at start (clear ?to))
                    (over all (connected ?from ?to)))
    :effect (and (at start (not (at ?h ?from))) (at start (not (clear ?to)))
                 (at end (at ?h ?to)))))
"""

# name: (depots as (rows, columns), hoists per depot, crates); each depot's access point is its
# area 1-1, its hoists start at its far end; crates go to the depots in turn.
PROBLEMS = {
    "p01": ([(2, 2)], [1], 2),
    "p02": ([(2, 3)], [2], 3),
    "p03": ([(2, 2), (2, 2)], [1, 1], 4),
    "p04": ([(2, 3), (2, 3)], [1, 2], 6),
    "p05": ([(3, 3), (2, 3), (2, 2)], [2, 1, 1], 9),
}


def problem(name, depots, hoists, crates):
    areas, places, conn, init = [], [], [], []

    def link(a, b):
        conn.append(f"(connected {a} {b})")
        conn.append(f"(connected {b} {a})")

    cells = []
    hoist_names = []
    for d, (rows, cols) in enumerate(depots):
        depot = f"depot{d}"
        places.append(depot)
        grid = [[f"{depot}-{r}-{c}" for c in range(1, cols + 1)] for r in range(1, rows + 1)]
        for r in range(rows):
            for c in range(cols):
                areas.append(grid[r][c])
                init.append(f"(area-in {grid[r][c]} {depot})")
                if c + 1 < cols:
                    link(grid[r][c], grid[r][c + 1])
                if r + 1 < rows:
                    link(grid[r][c], grid[r + 1][c])
        link(grid[0][0], "loadarea")
        # Hoists start at the far end (last row, last columns first), the other areas clear.
        far = [grid[r][c] for r in reversed(range(rows)) for c in reversed(range(cols))]
        taken = far[:hoists[d]]
        for a in taken:
            h = f"hoist{len(hoist_names)}"
            hoist_names.append(h)
            init.append(f"(at {h} {a}) (available {h})")
        cells.extend((depot, a) for a in far[hoists[d]:])
        init.extend(f"(clear {a})" for a in far[hoists[d]:])
    slots = [f"container-0-{i}" for i in range(crates)]
    for i, s in enumerate(slots):
        areas.append(s)
        link(s, "loadarea")
        init.append(f"(area-in {s} container0) (on crate{i} {s}) (crate-in crate{i} container0)")
    goals = [f"(crate-in crate{i} depot{i % len(depots)})" for i in range(crates)]
    free = sum(r * c for r, c in depots) - sum(hoists)
    # A makespan no plan beats: every crate is lifted (2) and dropped (2) once at least, a hoist
    # handles one crate at a time, and no lift starts before 1 (the crates start in the
    # container, reached only from the load area, a move of 1 at least from every hoist).
    bound = 1 + 4 * crates / sum(hoists)
    head = (f"; {len(depots)} depots ({', '.join(f'{r}x{c}' for r, c in depots)}, access point "
            f"area 1-1), {sum(hoists)} hoists, {crates} crates, {free} free depot areas; "
            f"lower bound of the makespan: {bound:g}\n")
    return head + f"""\
(define (problem storage-{name})
  (:domain storage)
  (:objects {' '.join(areas)} - storearea
            loadarea - transitarea
            {' '.join(hoist_names)} - hoist
            {' '.join(f'crate{i}' for i in range(crates))} - crate
            container0 - container
            {' '.join(places)} - depot)
  (:init
    {(chr(10) + '    ').join(init)}
    {(chr(10) + '    ').join(conn)})
  (:goal (and {' '.join(goals)}))
  (:metric minimize (total-time)))
"""


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "domain.pddl"), "w") as f:
        f.write(DOMAIN)
    for name, args in PROBLEMS.items():
        with open(os.path.join(out, name + ".pddl"), "w") as f:
            f.write(problem(name, *args))


if __name__ == "__main__":
    main()
