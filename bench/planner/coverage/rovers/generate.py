#!/usr/bin/env python3
"""Writes the rovers coverage family (issue 25, section 4): the shape of the IPC 2002 rovers
domain (simple time), written for Sextant, nothing copied, at the sizes of its hand-coded
track. Rovers navigate between waypoints (each rover on its own traversable edges), sample
soil and rock into their one store (dropping it to sample again), calibrate a camera on a
target objective, image objectives in a mode the camera supports, and send each datum to the
lander from a waypoint it is visible from, one transmission on the lander's channel at a time.
p01 is small; p05 has 14 rovers, 40 waypoints, 20 objectives and 60 goals.
Deterministic (a fixed linear congruential generator, not Python's random): the files are the
same on every run.

Usage: generate.py [OUTDIR]   (default: the folder of this script)
"""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from family import Lcg, problem_text, write_family  # noqa: E402  (bench/planner/coverage/family.py)

DOMAIN = """\
; rovers: rovers sample soil and rock, image objectives, and send what they found to a lander.
(define (domain rovers)
  (:requirements :strips :typing :durative-actions)
  (:types rover waypoint store camera mode lander objective - object)
  (:predicates (at ?r - rover ?w - waypoint) (at-lander ?l - lander ?w - waypoint)
               (can-traverse ?r - rover ?a ?b - waypoint) (visible ?a ?b - waypoint)
               (available ?r - rover) (channel-free ?l - lander)
               (equipped-soil ?r - rover) (equipped-rock ?r - rover)
               (equipped-imaging ?r - rover)
               (store-of ?s - store ?r - rover) (empty ?s - store) (full ?s - store)
               (soil-sample ?w - waypoint) (rock-sample ?w - waypoint)
               (have-soil ?r - rover ?w - waypoint) (have-rock ?r - rover ?w - waypoint)
               (on-board ?i - camera ?r - rover) (supports ?i - camera ?m - mode)
               (calibration-target ?i - camera ?o - objective) (calibrated ?i - camera ?r - rover)
               (visible-from ?o - objective ?w - waypoint)
               (have-image ?r - rover ?o - objective ?m - mode)
               (sent-soil ?w - waypoint) (sent-rock ?w - waypoint)
               (sent-image ?o - objective ?m - mode))
  (:functions (travel-time ?a ?b - waypoint))
  (:durative-action navigate
    :parameters (?r - rover ?a ?b - waypoint)
    :duration (= ?duration (travel-time ?a ?b))
    :condition (and (at start (at ?r ?a)) (at start (available ?r))
                    (over all (can-traverse ?r ?a ?b)) (over all (visible ?a ?b)))
    :effect (and (at start (not (at ?r ?a))) (at end (at ?r ?b))))
  (:durative-action sample-soil
    :parameters (?r - rover ?s - store ?w - waypoint)
    :duration (= ?duration 10)
    :condition (and (over all (at ?r ?w)) (at start (soil-sample ?w)) (at start (empty ?s))
                    (over all (equipped-soil ?r)) (over all (store-of ?s ?r)))
    :effect (and (at start (not (empty ?s))) (at start (not (soil-sample ?w)))
                 (at end (full ?s)) (at end (have-soil ?r ?w))))
  (:durative-action sample-rock
    :parameters (?r - rover ?s - store ?w - waypoint)
    :duration (= ?duration 8)
    :condition (and (over all (at ?r ?w)) (at start (rock-sample ?w)) (at start (empty ?s))
                    (over all (equipped-rock ?r)) (over all (store-of ?s ?r)))
    :effect (and (at start (not (empty ?s))) (at start (not (rock-sample ?w)))
                 (at end (full ?s)) (at end (have-rock ?r ?w))))
  (:durative-action drop
    :parameters (?r - rover ?s - store)
    :duration (= ?duration 1)
    :condition (and (over all (store-of ?s ?r)) (at start (full ?s)))
    :effect (and (at start (not (full ?s))) (at end (empty ?s))))
  (:durative-action calibrate
    :parameters (?r - rover ?i - camera ?o - objective ?w - waypoint)
    :duration (= ?duration 5)
    :condition (and (over all (equipped-imaging ?r)) (over all (calibration-target ?i ?o))
                    (over all (at ?r ?w)) (over all (visible-from ?o ?w))
                    (over all (on-board ?i ?r)))
    :effect (at end (calibrated ?i ?r)))
  (:durative-action take-image
    :parameters (?r - rover ?w - waypoint ?o - objective ?i - camera ?m - mode)
    :duration (= ?duration 7)
    :condition (and (at start (calibrated ?i ?r)) (over all (on-board ?i ?r))
                    (over all (equipped-imaging ?r)) (over all (supports ?i ?m))
                    (over all (visible-from ?o ?w)) (over all (at ?r ?w)))
    :effect (and (at start (not (calibrated ?i ?r))) (at end (have-image ?r ?o ?m))))
  (:durative-action send-soil
    :parameters (?r - rover ?l - lander ?s ?w ?x - waypoint)
    :duration (= ?duration 10)
    :condition (and (over all (at ?r ?w)) (over all (at-lander ?l ?x)) (over all (visible ?w ?x))
                    (at start (have-soil ?r ?s)) (at start (available ?r))
                    (at start (channel-free ?l)))
    :effect (and (at start (not (available ?r))) (at start (not (channel-free ?l)))
                 (at end (available ?r)) (at end (channel-free ?l)) (at end (sent-soil ?s))))
  (:durative-action send-rock
    :parameters (?r - rover ?l - lander ?s ?w ?x - waypoint)
    :duration (= ?duration 10)
    :condition (and (over all (at ?r ?w)) (over all (at-lander ?l ?x)) (over all (visible ?w ?x))
                    (at start (have-rock ?r ?s)) (at start (available ?r))
                    (at start (channel-free ?l)))
    :effect (and (at start (not (available ?r))) (at start (not (channel-free ?l)))
                 (at end (available ?r)) (at end (channel-free ?l)) (at end (sent-rock ?s))))
  (:durative-action send-image
    :parameters (?r - rover ?l - lander ?o - objective ?m - mode ?w ?x - waypoint)
    :duration (= ?duration 15)
    :condition (and (over all (at ?r ?w)) (over all (at-lander ?l ?x)) (over all (visible ?w ?x))
                    (at start (have-image ?r ?o ?m)) (at start (available ?r))
                    (at start (channel-free ?l)))
    :effect (and (at start (not (available ?r))) (at start (not (channel-free ?l)))
                 (at end (available ?r)) (at end (channel-free ?l))
                 (at end (sent-image ?o ?m)))))
"""

# name: (rovers, waypoints, objectives, cameras, soil goals, rock goals, image goals)
PROBLEMS = {
    "p01": (2, 6, 2, 2, 2, 2, 2),
    "p02": (4, 12, 4, 4, 4, 4, 4),
    "p03": (6, 20, 8, 7, 8, 8, 8),
    "p04": (10, 30, 14, 12, 14, 14, 14),
    "p05": (14, 40, 20, 18, 20, 20, 20),
}
MODES = ["colour", "high-res", "low-res"]


def problem(name, rovers, waypoints, objectives, cameras, soils, rocks, images):
    rng = Lcg(sum(map(ord, name)) * 104729)
    ws = [f"waypoint{i}" for i in range(waypoints)]
    rs = [f"rover{i}" for i in range(rovers)]
    os_ = [f"objective{i}" for i in range(objectives)]
    cs = [f"camera{i}" for i in range(cameras)]
    init = []
    # Visibility: a ring, chords to the waypoint three on, and a few random pairs; symmetric.
    visible = set()
    for a in range(waypoints):
        for k in (1, 3):
            visible.add((a, (a + k) % waypoints))
    for _ in range(waypoints):
        a, b = rng.below(waypoints), rng.below(waypoints)
        if a != b:
            visible.add((a, b))
    visible |= {(b, a) for a, b in visible}
    for a, b in sorted(visible):
        t = 5 + (7 * a + 11 * b) % 16 if a < b else 5 + (7 * b + 11 * a) % 16
        init.append(f"(visible {ws[a]} {ws[b]}) (= (travel-time {ws[a]} {ws[b]}) {t})")
    # Each rover traverses the ring and its chords but a few edges of its own (so some rovers
    # take detours), never cutting the ring.
    for i, r in enumerate(rs):
        for a, b in sorted(visible):
            ring = (b - a) % waypoints in (1, waypoints - 1)
            if ring or (a + b + i) % 4 != 0:
                init.append(f"(can-traverse {r} {ws[a]} {ws[b]})")
        init.append(f"(at {r} {ws[(5 * i + 1) % waypoints]}) (available {r})")
        init.append(f"(store-of store{i} {r}) (empty store{i})")
        if i % 3 != 2:
            init.append(f"(equipped-soil {r})")
        if i % 3 != 1:
            init.append(f"(equipped-rock {r})")
    imaging = [r for i, r in enumerate(rs) if i % 2 == 0 or i == 1]
    for r in imaging:
        init.append(f"(equipped-imaging {r})")
    for k, c in enumerate(cs):
        init.append(f"(on-board {c} {imaging[k % len(imaging)]})")
        init.append(f"(calibration-target {c} {os_[k % objectives]})")
        init.append(f"(supports {c} {MODES[k % 3]}) (supports {c} {MODES[(k + 1) % 3]})")
    for k, o in enumerate(os_):
        for j in range(3):
            init.append(f"(visible-from {o} {ws[(4 * k + 7 * j + 2) % waypoints]})")
    init.append(f"(at-lander general {ws[0]}) (channel-free general)")
    soil_at = sorted({(3 * k + 2) % waypoints for k in range(soils)})
    rock_at = sorted({(5 * k + 4) % waypoints for k in range(rocks)})
    for w in soil_at:
        init.append(f"(soil-sample {ws[w]})")
    for w in rock_at:
        init.append(f"(rock-sample {ws[w]})")
    goal = [f"(sent-soil {ws[w]})" for w in soil_at]
    goal += [f"(sent-rock {ws[w]})" for w in rock_at]
    goal += [f"(sent-image {os_[k % objectives]} {MODES[(k + (k // objectives)) % 3]})"
             for k in range(images)]
    lines = [f"; {rovers} rovers, {waypoints} waypoints, {objectives} objectives, {cameras} cameras,"
             f" {len(goal)} goals.",
             f"(define (problem rovers-{name})", "  (:domain rovers)", "  (:objects"]
    lines.append("    " + " ".join(rs) + " - rover")
    lines.append("    " + " ".join(f"store{i}" for i in range(rovers)) + " - store")
    for i in range(0, waypoints, 20):
        lines.append("    " + " ".join(ws[i:i + 20]) + " - waypoint")
    lines.append("    " + " ".join(cs) + " - camera")
    lines.append("    " + " ".join(MODES) + " - mode")
    lines.append("    general - lander")
    lines.append("    " + " ".join(os_) + " - objective)")
    return problem_text(lines, init, goal)


if __name__ == "__main__":
    write_family(__file__, DOMAIN, ((n, problem(n, *args)) for n, args in PROBLEMS.items()))
