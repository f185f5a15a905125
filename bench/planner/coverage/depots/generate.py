#!/usr/bin/env python3
"""Writes the depots coverage family (issue 25, section 4): the shape of the IPC 2002 depots
domain (simple time), written for Sextant, nothing copied, at the sizes of its hand-coded
track. Trucks drive between depots and distributors; at each place hoists lift crates off
pallets or other crates, drop them onto clear surfaces, load them into trucks and unload
them. Goals are towers of crates on given pallets. p01 is small; p05 has 10 places, 12
trucks, 20 hoists and 60 crates.
Deterministic (a fixed linear congruential generator, not Python's random): the files are the
same on every run.

Usage: generate.py [OUTDIR]   (default: the folder of this script)
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from family import Lcg, problem_text, write_family  # noqa: E402  (bench/planner/coverage/family.py)

DOMAIN = """\
; depots: trucks carry crates between depots and distributors; hoists stack and unstack them.
(define (domain depots)
  (:requirements :strips :typing :durative-actions)
  (:types place locatable - object
          depot distributor - place
          truck hoist surface - locatable
          pallet crate - surface)
  (:predicates (at ?x - locatable ?p - place) (on ?c - crate ?s - surface)
               (in ?c - crate ?t - truck) (lifting ?h - hoist ?c - crate)
               (available ?h - hoist) (clear ?s - surface))
  (:functions (drive-time ?a ?b - place))
  (:durative-action drive
    :parameters (?t - truck ?from ?to - place)
    :duration (= ?duration (drive-time ?from ?to))
    :condition (at start (at ?t ?from))
    :effect (and (at start (not (at ?t ?from))) (at end (at ?t ?to))))
  (:durative-action lift
    :parameters (?h - hoist ?c - crate ?s - surface ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?h ?p)) (at start (available ?h)) (at start (at ?c ?p))
                    (at start (on ?c ?s)) (at start (clear ?c)))
    :effect (and (at start (not (at ?c ?p))) (at start (not (clear ?c)))
                 (at start (not (available ?h))) (at start (not (on ?c ?s)))
                 (at end (lifting ?h ?c)) (at end (clear ?s))))
  (:durative-action drop
    :parameters (?h - hoist ?c - crate ?s - surface ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?h ?p)) (over all (at ?s ?p)) (at start (clear ?s))
                    (at start (lifting ?h ?c)))
    :effect (and (at start (not (clear ?s))) (at start (not (lifting ?h ?c)))
                 (at end (available ?h)) (at end (at ?c ?p)) (at end (clear ?c))
                 (at end (on ?c ?s))))
  (:durative-action load
    :parameters (?h - hoist ?c - crate ?t - truck ?p - place)
    :duration (= ?duration 3)
    :condition (and (over all (at ?h ?p)) (over all (at ?t ?p)) (at start (lifting ?h ?c)))
    :effect (and (at start (not (lifting ?h ?c))) (at end (in ?c ?t)) (at end (available ?h))))
  (:durative-action unload
    :parameters (?h - hoist ?c - crate ?t - truck ?p - place)
    :duration (= ?duration 4)
    :condition (and (over all (at ?h ?p)) (over all (at ?t ?p)) (at start (in ?c ?t))
                    (at start (available ?h)))
    :effect (and (at start (not (in ?c ?t))) (at start (not (available ?h)))
                 (at end (lifting ?h ?c)))))
"""

# name: (depots, distributors, trucks, hoists, pallets, crates, crates with a goal)
PROBLEMS = {
    "p01": (1, 2, 2, 3, 4, 6, 4),
    "p02": (2, 2, 3, 5, 6, 12, 8),
    "p03": (3, 3, 5, 8, 9, 20, 14),
    "p04": (4, 4, 8, 12, 14, 36, 24),
    "p05": (6, 4, 12, 20, 20, 60, 40),
}


def towers(rng, crates, pallets):
    """Stacks of the given crates on the given pallets: crate -> what it stands on."""
    top = {p: p for p in pallets}
    under = {}
    for c in crates:
        p = pallets[rng.below(len(pallets))]
        under[c] = top[p]
        top[p] = c
    return under, top


def problem(name, depots, distributors, trucks, hoists, pallets, crates, goals):
    rng = Lcg(sum(map(ord, name)) * 7919)
    places = [f"depot{i}" for i in range(depots)] + [f"distributor{i}" for i in range(distributors)]
    # One hoist and one pallet at every place, the rest round the places.
    hoist_at = {f"hoist{i}": places[i % len(places)] for i in range(hoists)}
    pallet_at = {f"pallet{i}": places[i % len(places)] for i in range(pallets)}
    truck_names = [f"truck{i}" for i in range(trucks)]
    crate_names = [f"crate{i}" for i in range(crates)]
    pallet_names = list(pallet_at)
    under, top = towers(rng, crate_names, pallet_names)
    place_of = {}
    for c in crate_names:
        s = under[c]
        place_of[c] = pallet_at[s] if s in pallet_at else place_of[s]
    init = []
    for a in range(len(places)):
        for b in range(len(places)):
            if a != b:
                t = 4 + (3 * a + 5 * b + 7 * a * b) % 9
                init.append(f"(= (drive-time {places[a]} {places[b]}) {t})")
    for i, t in enumerate(truck_names):
        init.append(f"(at {t} {places[(2 * i + 1) % len(places)]})")
    for h, p in hoist_at.items():
        init.append(f"(at {h} {p}) (available {h})")
    for p, at in pallet_at.items():
        init.append(f"(at {p} {at})")
    for c in crate_names:
        init.append(f"(at {c} {place_of[c]}) (on {c} {under[c]})")
    for s in top.values():
        init.append(f"(clear {s})")
    # Goals: the first `goals` crates, shuffled, stacked anew on the pallets.
    order = list(crate_names[:goals])
    for i in range(len(order) - 1, 0, -1):
        j = rng.below(i + 1)
        order[i], order[j] = order[j], order[i]
    goal_under, _ = towers(rng, order, pallet_names)
    goal = [f"(on {c} {goal_under[c]})" for c in order]
    lines = [f"; {depots} depots, {distributors} distributors, {trucks} trucks, {hoists} hoists,"
             f" {pallets} pallets, {crates} crates ({goals} with a goal).",
             f"(define (problem depots-{name})", "  (:domain depots)", "  (:objects"]
    lines.append("    " + " ".join(places[:depots]) + " - depot")
    lines.append("    " + " ".join(places[depots:]) + " - distributor")
    lines.append("    " + " ".join(truck_names) + " - truck")
    lines.append("    " + " ".join(hoist_at) + " - hoist")
    lines.append("    " + " ".join(pallet_names) + " - pallet")
    for i in range(0, crates, 20):
        lines.append("    " + " ".join(crate_names[i:i + 20]) + " - crate")
    lines[-1] += ")"
    return problem_text(lines, init, goal)


if __name__ == "__main__":
    write_family(__file__, DOMAIN, ((n, problem(n, *args)) for n, args in PROBLEMS.items()))
