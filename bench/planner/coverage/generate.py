#!/usr/bin/env python3
"""Writes the coverage benchmark's PDDL domains and problems (issue 15, section 3).

Original domains written for Sextant, each reproducing one class of task the search used to
lose: (a) many goals with deadlines from timed initial literals, (b) the same windows compiled
into a clock of actions clipped by an envelope, (c) required concurrency (matches and fuses;
doors held open while a robot passes; matches shared by many fuses with one hand (cellar),
knobs held turned by the opening robot's own gripper (latch), pieces baked inside firing
kilns of two kinds (kilnworks)), (d) a large ground task (a fleet of trucks and drivers), (e) deliveries each before its own
deadline, a timed literal that only closes (courier, trucks-like; issue 25 section 4), and
the same deadlines compiled into a clock of actions (courier-compiled).
Deterministic: no randomness, so the files are the same on every run.

Usage: generate.py [OUTDIR]   (default: the folder of this script)
"""

import os
import re
import sys

SKYWATCH_DOMAIN = """\
; skywatch: satellites image targets that are only visible inside time windows (timed initial
; literals). Many goals, each with its own deadline: the window's close.
(define (domain skywatch)
  (:requirements :strips :typing :durative-actions :timed-initial-literals :equality)
  (:types satellite direction)
  (:predicates (pointing ?s - satellite ?d - direction) (ready ?s - satellite)
               (visible ?d - direction) (imaged ?d - direction))
  (:functions (slew-time ?a ?b - direction))
  (:durative-action turn
    :parameters (?s - satellite ?from ?to - direction)
    :duration (= ?duration (slew-time ?from ?to))
    :condition (and (at start (pointing ?s ?from)) (at start (ready ?s))
                    (at start (not (= ?from ?to))))
    :effect (and (at start (not (pointing ?s ?from))) (at start (not (ready ?s)))
                 (at end (pointing ?s ?to)) (at end (ready ?s))))
  (:durative-action take-image
    :parameters (?s - satellite ?d - direction)
    :duration (= ?duration 2)
    :condition (and (over all (pointing ?s ?d)) (at start (ready ?s)) (over all (visible ?d)))
    :effect (and (at start (not (ready ?s))) (at end (ready ?s)) (at end (imaged ?d)))))
"""

SKYWATCH_COMPILED_DOMAIN = """\
; skywatch-compiled: skywatch with its time windows compiled into actions, as in the IPC's
; "compiled" variants: a clock of tick actions (fixed durations, one per phase) runs inside a
; day envelope whose length leaves one time unit of slack, so each phase, and the targets
; visible in it, happens at an almost fixed time. An image needs its phase to hold throughout.
(define (domain skywatch-compiled)
  (:requirements :strips :typing :durative-actions :equality)
  (:types satellite direction phase)
  (:predicates (pointing ?s - satellite ?d - direction) (ready ?s - satellite)
               (imaged ?d - direction) (now ?p - phase) (follows ?p ?q - phase)
               (visible-in ?d - direction ?p - phase) (clock-on) (dawn))
  (:functions (slew-time ?a ?b - direction) (phase-length ?p - phase) (day-length))
  (:durative-action day
    :parameters ()
    :duration (= ?duration (day-length))
    :condition (at start (dawn))
    :effect (and (at start (not (dawn))) (at start (clock-on)) (at end (not (clock-on)))))
  (:durative-action tick
    :parameters (?p ?q - phase)
    :duration (= ?duration (phase-length ?p))
    :condition (and (at start (now ?p)) (at start (follows ?p ?q)) (over all (clock-on)))
    :effect (and (at start (not (now ?p))) (at end (now ?q))))
  (:durative-action turn
    :parameters (?s - satellite ?from ?to - direction)
    :duration (= ?duration (slew-time ?from ?to))
    :condition (and (at start (pointing ?s ?from)) (at start (ready ?s))
                    (at start (not (= ?from ?to))))
    :effect (and (at start (not (pointing ?s ?from))) (at start (not (ready ?s)))
                 (at end (pointing ?s ?to)) (at end (ready ?s))))
  (:durative-action take-image
    :parameters (?s - satellite ?d - direction ?p - phase)
    :duration (= ?duration 2)
    :condition (and (over all (pointing ?s ?d)) (at start (ready ?s))
                    (at start (visible-in ?d ?p)) (over all (now ?p)))
    :effect (and (at start (not (ready ?s))) (at end (ready ?s)) (at end (imaged ?d)))))
"""

FUSEBOX_DOMAIN = """\
; fusebox: required concurrency, several times over. A fuse can only be mended while a match
; burns (the match's light holds from its start to its end); one hand, so one fuse at a time.
(define (domain fusebox)
  (:requirements :strips :typing :durative-actions)
  (:types match fuse)
  (:predicates (unused ?m - match) (light ?m - match) (handfree) (mended ?f - fuse))
  (:durative-action light-match
    :parameters (?m - match)
    :duration (= ?duration 8)
    :condition (at start (unused ?m))
    :effect (and (at start (not (unused ?m))) (at start (light ?m)) (at end (not (light ?m)))))
  (:durative-action mend-fuse
    :parameters (?f - fuse ?m - match)
    :duration (= ?duration 5)
    :condition (and (at start (handfree)) (over all (light ?m)))
    :effect (and (at start (not (handfree))) (at end (handfree)) (at end (mended ?f)))))
"""

DOORWAY_DOMAIN = """\
; doorway: required concurrency with resources. A door opens only while a gripper keeps its
; knob turned; the robot then carries balls through open doors between rooms.
(define (domain doorway)
  (:requirements :strips :typing :durative-actions)
  (:types room door robot gripper ball)
  (:predicates (at-robot ?r - robot ?x - room) (at ?b - ball ?x - room)
               (connects ?d - door ?x ?y - room) (open ?d - door) (closed ?d - door)
               (turned ?d - door) (free ?g - gripper) (has ?r - robot ?g - gripper)
               (carry ?g - gripper ?b - ball))
  (:durative-action turn-knob
    :parameters (?r - robot ?x ?y - room ?d - door ?g - gripper)
    :duration (= ?duration 3)
    :condition (and (at start (free ?g)) (at start (has ?r ?g)) (over all (at-robot ?r ?x))
                    (at start (connects ?d ?x ?y)) (at start (closed ?d)))
    :effect (and (at start (not (free ?g))) (at start (turned ?d))
                 (at end (not (turned ?d))) (at end (free ?g))))
  (:durative-action open-door
    :parameters (?r - robot ?x ?y - room ?d - door)
    :duration (= ?duration 2)
    :condition (and (over all (turned ?d)) (over all (at-robot ?r ?x))
                    (at start (connects ?d ?x ?y)) (at start (closed ?d)))
    :effect (and (at start (not (closed ?d))) (at end (open ?d))))
  (:durative-action move
    :parameters (?r - robot ?x ?y - room ?d - door)
    :duration (= ?duration 1)
    :condition (and (at start (at-robot ?r ?x)) (at start (connects ?d ?x ?y))
                    (over all (open ?d)))
    :effect (and (at start (not (at-robot ?r ?x))) (at end (at-robot ?r ?y))))
  (:durative-action pick
    :parameters (?r - robot ?b - ball ?x - room ?g - gripper)
    :duration (= ?duration 1)
    :condition (and (at start (at ?b ?x)) (over all (at-robot ?r ?x)) (at start (free ?g))
                    (at start (has ?r ?g)))
    :effect (and (at start (not (at ?b ?x))) (at start (not (free ?g))) (at end (carry ?g ?b))))
  (:durative-action drop
    :parameters (?r - robot ?b - ball ?x - room ?g - gripper)
    :duration (= ?duration 1)
    :condition (and (at start (carry ?g ?b)) (over all (at-robot ?r ?x)) (at start (has ?r ?g)))
    :effect (and (at start (not (carry ?g ?b))) (at end (free ?g)) (at end (at ?b ?x)))))
"""

FLEET_DOMAIN = """\
; fleet: a driverlog-like temporal domain, written to be large once ground (every truck can be
; driven by every driver on every road). Drivers walk footpaths, board and drive trucks;
; packages are loaded and unloaded.
(define (domain fleet)
  (:requirements :strips :typing :durative-actions)
  (:types place locatable - object
          driver truck package - locatable)
  (:predicates (at ?x - locatable ?p - place) (in ?k - package ?t - truck)
               (driving ?d - driver ?t - truck) (empty ?t - truck)
               (road ?a ?b - place) (path ?a ?b - place))
  (:functions (drive-time ?a ?b - place) (walk-time ?a ?b - place))
  (:durative-action load
    :parameters (?k - package ?t - truck ?p - place)
    :duration (= ?duration 2)
    :condition (and (over all (at ?t ?p)) (at start (at ?k ?p)))
    :effect (and (at start (not (at ?k ?p))) (at end (in ?k ?t))))
  (:durative-action unload
    :parameters (?k - package ?t - truck ?p - place)
    :duration (= ?duration 2)
    :condition (and (over all (at ?t ?p)) (at start (in ?k ?t)))
    :effect (and (at start (not (in ?k ?t))) (at end (at ?k ?p))))
  (:durative-action board
    :parameters (?d - driver ?t - truck ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?t ?p)) (at start (at ?d ?p)) (at start (empty ?t)))
    :effect (and (at start (not (at ?d ?p))) (at start (not (empty ?t)))
                 (at end (driving ?d ?t))))
  (:durative-action disembark
    :parameters (?d - driver ?t - truck ?p - place)
    :duration (= ?duration 1)
    :condition (and (over all (at ?t ?p)) (at start (driving ?d ?t)))
    :effect (and (at start (not (driving ?d ?t))) (at end (empty ?t)) (at end (at ?d ?p))))
  (:durative-action drive
    :parameters (?t - truck ?a ?b - place ?d - driver)
    :duration (= ?duration (drive-time ?a ?b))
    :condition (and (at start (at ?t ?a)) (at start (road ?a ?b)) (over all (driving ?d ?t)))
    :effect (and (at start (not (at ?t ?a))) (at end (at ?t ?b))))
  (:durative-action walk
    :parameters (?d - driver ?a ?b - place)
    :duration (= ?duration (walk-time ?a ?b))
    :condition (and (at start (at ?d ?a)) (at start (path ?a ?b)))
    :effect (and (at start (not (at ?d ?a))) (at end (at ?d ?b)))))
"""

CELLAR_DOMAIN = """\
; cellar: required concurrency, many times over, with a scarce resource. A fuse is mended only
; while a match burns (light holds from the match's start to its end); one free hand, taken
; by a mend at its start and given back at its end; each match burns once, some long enough
; for several mends in a row.
(define (domain cellar)
  (:requirements :strips :typing :durative-actions)
  (:types match fuse)
  (:predicates (unused ?m - match) (light ?m - match) (handfree) (mended ?f - fuse))
  (:functions (burn-time ?m - match) (mend-time ?f - fuse))
  (:durative-action light-match
    :parameters (?m - match)
    :duration (= ?duration (burn-time ?m))
    :condition (at start (unused ?m))
    :effect (and (at start (not (unused ?m))) (at start (light ?m)) (at end (not (light ?m)))))
  (:durative-action mend-fuse
    :parameters (?f - fuse ?m - match)
    :duration (= ?duration (mend-time ?f))
    :condition (and (at start (handfree)) (over all (light ?m)))
    :effect (and (at start (not (handfree))) (at end (handfree)) (at end (mended ?f)))))
"""

LATCH_DOMAIN = """\
; latch: required concurrency with two grippers. A door opens only while the same robot's
; gripper keeps its knob turned (open-door needs (turned ?d ?g) over all, with ?g one of the
; robot's grippers), so a robot opening a door has one gripper left for balls; robots carry
; balls through the open doors between rooms.
(define (domain latch)
  (:requirements :strips :typing :durative-actions)
  (:types room door robot gripper ball)
  (:predicates (at-robot ?r - robot ?x - room) (at ?b - ball ?x - room)
               (connects ?d - door ?x ?y - room) (open ?d - door) (closed ?d - door)
               (turned ?d - door ?g - gripper) (free ?g - gripper) (has ?r - robot ?g - gripper)
               (carry ?g - gripper ?b - ball))
  (:durative-action turn-knob
    :parameters (?r - robot ?x ?y - room ?d - door ?g - gripper)
    :duration (= ?duration 3)
    :condition (and (at start (free ?g)) (over all (has ?r ?g)) (over all (at-robot ?r ?x))
                    (over all (connects ?d ?x ?y)) (at start (closed ?d)))
    :effect (and (at start (not (free ?g))) (at start (turned ?d ?g))
                 (at end (not (turned ?d ?g))) (at end (free ?g))))
  (:durative-action open-door
    :parameters (?r - robot ?x ?y - room ?d - door ?g - gripper)
    :duration (= ?duration 2)
    :condition (and (over all (turned ?d ?g)) (over all (has ?r ?g)) (over all (at-robot ?r ?x))
                    (over all (connects ?d ?x ?y)) (at start (closed ?d)))
    :effect (and (at start (not (closed ?d))) (at end (open ?d))))
  (:durative-action move
    :parameters (?r - robot ?x ?y - room ?d - door)
    :duration (= ?duration 1)
    :condition (and (at start (at-robot ?r ?x)) (over all (connects ?d ?x ?y))
                    (over all (open ?d)))
    :effect (and (at start (not (at-robot ?r ?x))) (at end (at-robot ?r ?y))))
  (:durative-action pick
    :parameters (?r - robot ?b - ball ?x - room ?g - gripper)
    :duration (= ?duration 1)
    :condition (and (at start (at ?b ?x)) (over all (at-robot ?r ?x)) (at start (free ?g))
                    (over all (has ?r ?g)))
    :effect (and (at start (not (at ?b ?x))) (at start (not (free ?g))) (at end (carry ?g ?b))))
  (:durative-action drop
    :parameters (?r - robot ?b - ball ?x - room ?g - gripper)
    :duration (= ?duration 1)
    :condition (and (at start (carry ?g ?b)) (over all (at-robot ?r ?x)) (over all (has ?r ?g)))
    :effect (and (at start (not (carry ?g ?b))) (at end (free ?g)) (at end (at ?b ?x)))))
"""

KILNWORKS_DOMAIN = """\
; kilnworks: kilns fire for a fixed time and are hot only while they fire; a piece is baked
; inside a firing kiln (over all (hot ?k)), then treated, then assembled with its partner.
; Small kilns (kiln8) fire 8, large ones (kiln20) 20; a kiln may be both (an object with two
; types). Small pieces bake 5 (any kiln), large ones 12 (only a large kiln fits their time).
; A kiln holds one piece at a time (its slot) and fires once (as each kind, for a dual one).
(define (domain kilnworks)
  (:requirements :strips :typing :durative-actions)
  (:types kiln8 kiln20 piece)
  (:predicates (cold8 ?k - kiln8) (cold20 ?k - kiln20) (hot8 ?k - kiln8) (hot20 ?k - kiln20)
               (slot8 ?k - kiln8) (slot20 ?k - kiln20)
               (small ?p - piece) (large ?p - piece) (raw ?p - piece) (baked ?p - piece)
               (treated ?p - piece) (partner ?p ?q - piece) (assembled ?p - piece)
               (bench-free))
  (:durative-action fire-kiln8
    :parameters (?k - kiln8)
    :duration (= ?duration 8)
    :condition (at start (cold8 ?k))
    :effect (and (at start (not (cold8 ?k))) (at start (hot8 ?k)) (at end (not (hot8 ?k)))))
  (:durative-action fire-kiln20
    :parameters (?k - kiln20)
    :duration (= ?duration 20)
    :condition (at start (cold20 ?k))
    :effect (and (at start (not (cold20 ?k))) (at start (hot20 ?k)) (at end (not (hot20 ?k)))))
  (:durative-action bake-small8
    :parameters (?p - piece ?k - kiln8)
    :duration (= ?duration 5)
    :condition (and (at start (small ?p)) (at start (raw ?p)) (at start (slot8 ?k))
                    (over all (hot8 ?k)))
    :effect (and (at start (not (raw ?p))) (at start (not (slot8 ?k))) (at end (slot8 ?k))
                 (at end (baked ?p))))
  (:durative-action bake-small20
    :parameters (?p - piece ?k - kiln20)
    :duration (= ?duration 5)
    :condition (and (at start (small ?p)) (at start (raw ?p)) (at start (slot20 ?k))
                    (over all (hot20 ?k)))
    :effect (and (at start (not (raw ?p))) (at start (not (slot20 ?k))) (at end (slot20 ?k))
                 (at end (baked ?p))))
  (:durative-action bake-large
    :parameters (?p - piece ?k - kiln20)
    :duration (= ?duration 12)
    :condition (and (at start (large ?p)) (at start (raw ?p)) (at start (slot20 ?k))
                    (over all (hot20 ?k)))
    :effect (and (at start (not (raw ?p))) (at start (not (slot20 ?k))) (at end (slot20 ?k))
                 (at end (baked ?p))))
  (:durative-action treat
    :parameters (?p - piece)
    :duration (= ?duration 3)
    :condition (and (at start (baked ?p)) (at start (bench-free)))
    :effect (and (at start (not (baked ?p))) (at start (not (bench-free))) (at end (bench-free))
                 (at end (treated ?p))))
  (:durative-action assemble
    :parameters (?p ?q - piece)
    :duration (= ?duration 2)
    :condition (and (at start (partner ?p ?q)) (at start (treated ?p)) (at start (treated ?q)))
    :effect (and (at start (not (treated ?p))) (at start (not (treated ?q)))
                 (at end (assembled ?p)) (at end (assembled ?q)))))
"""


STACKS_DOMAIN = """\
; stacks: orders and products in the manner of openstacks (written for Sextant). One machine
; makes products one at a time; a product is made only once every order that includes it is
; started, and an order started takes a stack until it ships, which it does once all its
; products are made. Few stacks are open at first; opening another takes time. The makespan
; is the machine's busy time plus what the orders in between cost it.
(define (domain stacks)
  (:requirements :typing :durative-actions :adl)
  (:types order product stack)
  (:predicates (includes ?o - order ?p - product) (waiting ?o - order) (started ?o - order)
               (shipped ?o - order) (made ?p - product) (free ?s - stack) (closed ?s - stack)
               (holds ?s - stack ?o - order) (machine-idle))
  (:functions (make-time ?p - product) - number)
  (:durative-action open-stack
    :parameters (?s - stack)
    :duration (= ?duration 2)
    :condition (at start (closed ?s))
    :effect (and (at start (not (closed ?s))) (at end (free ?s))))
  (:durative-action start-order
    :parameters (?o - order ?s - stack)
    :duration (= ?duration 1)
    :condition (and (at start (free ?s)) (at start (waiting ?o)))
    :effect (and (at start (not (free ?s))) (at start (not (waiting ?o)))
                 (at end (holds ?s ?o)) (at end (started ?o))))
  (:durative-action make-product
    :parameters (?p - product)
    :duration (= ?duration (make-time ?p))
    :condition (and (at start (machine-idle)) (at start (not (made ?p)))
                    (at start (forall (?o - order) (imply (includes ?o ?p) (started ?o)))))
    :effect (and (at start (not (machine-idle))) (at end (machine-idle)) (at end (made ?p))))
  (:durative-action ship-order
    :parameters (?o - order ?s - stack)
    :duration (= ?duration 1)
    :condition (and (at start (started ?o)) (at start (holds ?s ?o))
                    (at start (forall (?p - product) (imply (includes ?o ?p) (made ?p)))))
    :effect (and (at start (not (holds ?s ?o))) (at end (shipped ?o)) (at end (free ?s)))))
"""


COURIER_DOMAIN = """\
; courier: trucks-like deliveries with deadlines. A truck's cargo areas are stacked (an area
; is loaded and unloaded only while every area closer to the door is free); a package counts
; as delivered only if its delivery ends before its deadline, a timed literal that deletes
; (deliverable ?p ?l). Deadlines only close: nothing opens a window.
(define (domain courier)
  (:requirements :typing :adl :durative-actions :timed-initial-literals)
  (:types truck package place area)
  (:predicates (at ?t - truck ?l - place) (waiting ?p - package ?l - place)
               (in ?p - package ?t - truck ?a - area) (free ?a - area ?t - truck)
               (closer ?a ?b - area) (road ?a ?b - place) (dropped ?p - package ?l - place)
               (deliverable ?p - package ?l - place) (delivered ?p - package ?l - place))
  (:functions (drive-time ?a ?b - place))
  (:durative-action load
    :parameters (?p - package ?t - truck ?a - area ?l - place)
    :duration (= ?duration 1)
    :condition (and (at start (waiting ?p ?l)) (over all (at ?t ?l)) (at start (free ?a ?t))
                    (at start (forall (?b - area) (imply (closer ?b ?a) (free ?b ?t)))))
    :effect (and (at start (not (waiting ?p ?l))) (at start (not (free ?a ?t)))
                 (at end (in ?p ?t ?a))))
  (:durative-action unload
    :parameters (?p - package ?t - truck ?a - area ?l - place)
    :duration (= ?duration 1)
    :condition (and (at start (in ?p ?t ?a)) (over all (at ?t ?l))
                    (at start (forall (?b - area) (imply (closer ?b ?a) (free ?b ?t)))))
    :effect (and (at start (not (in ?p ?t ?a))) (at end (free ?a ?t)) (at end (dropped ?p ?l))))
  (:durative-action drive
    :parameters (?t - truck ?from ?to - place)
    :duration (= ?duration (drive-time ?from ?to))
    :condition (and (at start (at ?t ?from)) (at start (road ?from ?to)))
    :effect (and (at start (not (at ?t ?from))) (at end (at ?t ?to))))
  (:durative-action deliver
    :parameters (?p - package ?l - place)
    :duration (= ?duration 1)
    :condition (and (at start (dropped ?p ?l)) (at end (deliverable ?p ?l)))
    :effect (and (at start (not (dropped ?p ?l))) (at end (delivered ?p ?l)))))
"""

def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def skywatch_windows(n):
    """Target i: (open, close). Windows are staggered and overlap, so the satellites must
    visit the targets roughly in window order."""
    return [(5 + 6 * i, 5 + 6 * i + 14 + (i % 3) * 4) for i in range(n)]


def slew(a, b):
    return 2 + (a * 7 + b * 3) % 5


def skywatch_problem(n, sats):
    dirs = [f"d{i}" for i in range(n + 1)]  # d0: where the satellites start
    lines = [f"; {n} targets, {sats} satellites, each target visible in its own window.",
             f"(define (problem skywatch-{n})", "  (:domain skywatch)",
             "  (:objects " + " ".join(f"s{i}" for i in range(sats)) + " - satellite",
             "            " + " ".join(dirs) + " - direction)", "  (:init"]
    for s in range(sats):
        lines.append(f"    (pointing s{s} d0) (ready s{s})")
    for a in range(n + 1):
        for b in range(n + 1):
            if a != b:
                lines.append(f"    (= (slew-time d{a} d{b}) {slew(a, b)})")
    for i, (o, c) in enumerate(skywatch_windows(n)):
        lines.append(f"    (at {o} (visible d{i + 1})) (at {c} (not (visible d{i + 1})))")
    lines.append("  )")
    lines.append("  (:goal (and " + " ".join(f"(imaged d{i + 1})" for i in range(n)) + "))")
    lines.append("  (:metric minimize (total-time)))")
    return "\n".join(lines) + "\n"


def skywatch_compiled_problem(n, sats):
    """Phases every 6 time units; target i is visible in phases i+1 .. i+3 (about the same
    windows as skywatch's), the last phase is night (nothing visible)."""
    phases = n + 4
    lengths = [5] + [6] * (phases - 2)  # the last phase (night) has no tick
    dirs = [f"d{i}" for i in range(n + 1)]
    lines = [f"; {n} targets, {sats} satellites; the windows are phases of a clock of actions.",
             f"(define (problem skywatch-compiled-{n})", "  (:domain skywatch-compiled)",
             "  (:objects " + " ".join(f"s{i}" for i in range(sats)) + " - satellite",
             "            " + " ".join(dirs) + " - direction",
             "            " + " ".join(f"p{i}" for i in range(phases)) + " - phase)",
             "  (:init (dawn) (now p0)"]
    for s in range(sats):
        lines.append(f"    (pointing s{s} d0) (ready s{s})")
    for a in range(n + 1):
        for b in range(n + 1):
            if a != b:
                lines.append(f"    (= (slew-time d{a} d{b}) {slew(a, b)})")
    for p in range(phases - 1):
        lines.append(f"    (follows p{p} p{p + 1}) (= (phase-length p{p}) {lengths[p]})")
    lines.append(f"    (= (day-length) {sum(lengths) + 1})")
    for i in range(n):
        for p in range(i + 1, min(i + 4, phases - 1)):
            lines.append(f"    (visible-in d{i + 1} p{p})")
    lines.append("  )")
    lines.append("  (:goal (and " + " ".join(f"(imaged d{i + 1})" for i in range(n)) + "))")
    lines.append("  (:metric minimize (total-time)))")
    return "\n".join(lines) + "\n"


def fusebox_problem(n):
    ms = " ".join(f"m{i}" for i in range(n))
    fs = " ".join(f"f{i}" for i in range(n))
    return (f"; {n} fuses, {n} matches, one hand.\n"
            f"(define (problem fusebox-{n})\n  (:domain fusebox)\n"
            f"  (:objects {ms} - match {fs} - fuse)\n"
            f"  (:init (handfree) " + " ".join(f"(unused m{i})" for i in range(n)) + ")\n"
            f"  (:goal (and " + " ".join(f"(mended f{i})" for i in range(n)) + "))\n"
            f"  (:metric minimize (total-time)))\n")


def doorway_problem(rooms, balls, robots):
    """Rooms in a corridor r0 - r1 - ... ; balls start in the last room and go to r0."""
    lines = [f"; {rooms} rooms in a row, {balls} balls to bring back, {robots} robots.",
             f"(define (problem doorway-{rooms}-{balls}-{robots})", "  (:domain doorway)",
             "  (:objects " + " ".join(f"r{i}" for i in range(rooms)) + " - room",
             "            " + " ".join(f"door{i}" for i in range(rooms - 1)) + " - door",
             "            " + " ".join(f"bot{i}" for i in range(robots)) + " - robot",
             "            " + " ".join(f"g{i}" for i in range(2 * robots)) + " - gripper",
             "            " + " ".join(f"b{i}" for i in range(balls)) + " - ball)", "  (:init"]
    for r in range(robots):
        lines.append(f"    (at-robot bot{r} r0) (has bot{r} g{2 * r}) (has bot{r} g{2 * r + 1})"
                     f" (free g{2 * r}) (free g{2 * r + 1})")
    for d in range(rooms - 1):
        lines.append(f"    (closed door{d}) (connects door{d} r{d} r{d + 1})"
                     f" (connects door{d} r{d + 1} r{d})")
    for b in range(balls):
        lines.append(f"    (at b{b} r{rooms - 1 - (b % 2)})")
    lines.append("  )")
    lines.append("  (:goal (and " + " ".join(f"(at b{b} r0)" for b in range(balls)) + "))")
    lines.append("  (:metric minimize (total-time)))")
    return "\n".join(lines) + "\n"


def cellar_problem(fuses, matches, burn):
    """Mend times 3, 4, 5, 3, ...; with fewer matches than fuses, each burns long enough for
    two or three mends in a row."""
    ms = " ".join(f"m{i}" for i in range(matches))
    fs = " ".join(f"f{i}" for i in range(fuses))
    init = ["(handfree)"] + [f"(unused m{i}) (= (burn-time m{i}) {burn})" for i in range(matches)]
    init += [f"(= (mend-time f{i}) {3 + i % 3})" for i in range(fuses)]
    return (f"; {fuses} fuses, {matches} matches burning {burn} each, one hand.\n"
            f"(define (problem cellar-{fuses}-{matches})\n  (:domain cellar)\n"
            f"  (:objects {ms} - match {fs} - fuse)\n  (:init " + "\n    ".join(init) + ")\n"
            "  (:goal (and " + " ".join(f"(mended f{i})" for i in range(fuses)) + "))\n"
            "  (:metric minimize (total-time)))\n")


def latch_problem(rooms, balls, robots):
    """Rooms in a row r0 - r1 - ..., every door closed; the robots start spread along the row;
    ball b starts in room (3b + 1) mod rooms and goes to the mirror room."""
    lines = [f"; {rooms} rooms in a row, every door closed, {balls} balls to move, {robots} robots"
             " with two grippers each.",
             f"(define (problem latch-{rooms}-{balls}-{robots})", "  (:domain latch)",
             "  (:objects " + " ".join(f"r{i}" for i in range(rooms)) + " - room",
             "            " + " ".join(f"door{i}" for i in range(rooms - 1)) + " - door",
             "            " + " ".join(f"bot{i}" for i in range(robots)) + " - robot",
             "            " + " ".join(f"g{i}" for i in range(2 * robots)) + " - gripper",
             "            " + " ".join(f"b{i}" for i in range(balls)) + " - ball)", "  (:init"]
    for r in range(robots):
        room = r * (rooms - 1) // (robots - 1) if robots > 1 else 0
        g0, g1 = 2 * r, 2 * r + 1
        lines.append(f"    (at-robot bot{r} r{room}) (has bot{r} g{g0}) (has bot{r} g{g1})"
                     f" (free g{g0}) (free g{g1})")
    for d in range(rooms - 1):
        lines.append(f"    (closed door{d}) (connects door{d} r{d} r{d + 1})"
                     f" (connects door{d} r{d + 1} r{d})")
    goals = []
    for b in range(balls):
        start = (3 * b + 1) % rooms
        goal = rooms - 1 - start if rooms - 1 - start != start else (start + 1) % rooms
        lines.append(f"    (at b{b} r{start})")
        goals.append(f"(at b{b} r{goal})")
    lines.append("  )")
    lines.append("  (:goal (and " + " ".join(goals) + "))")
    lines.append("  (:metric minimize (total-time)))")
    return "\n".join(lines) + "\n"


def kilnworks_problem(pieces, small_kilns, large_kilns, dual_kilns):
    """Pieces pair up (p0 with p1, ...); every third piece is large. Dual kilns are declared
    with both types (`k - kiln8 k - kiln20`) and can fire as either, once each. Each instance
    has just enough kiln time: every large kiln bakes one large piece and one small one."""
    objs = [f"k{i} - kiln8" for i in range(small_kilns)]
    objs += [f"k{small_kilns + i} - kiln20" for i in range(large_kilns)]
    objs += [f"k{k} - kiln8 k{k} - kiln20"
             for k in range(small_kilns + large_kilns, small_kilns + large_kilns + dual_kilns)]
    init = ["(bench-free)"]
    for i in range(small_kilns):
        init.append(f"(cold8 k{i}) (slot8 k{i})")
    for i in range(small_kilns, small_kilns + large_kilns):
        init.append(f"(cold20 k{i}) (slot20 k{i})")
    for k in range(small_kilns + large_kilns, small_kilns + large_kilns + dual_kilns):
        init.append(f"(cold8 k{k}) (slot8 k{k}) (cold20 k{k}) (slot20 k{k})")
    for p in range(pieces):
        init.append(f"(raw p{p}) ({'large' if p % 3 == 2 else 'small'} p{p})")
    for p in range(0, pieces - 1, 2):
        init.append(f"(partner p{p} p{p + 1})")
    return (f"; {pieces} pieces (every third one large), {small_kilns} small kilns,"
            f" {large_kilns} large, {dual_kilns} of both types.\n"
            f"(define (problem kilnworks-{pieces})\n  (:domain kilnworks)\n"
            "  (:objects " + " ".join(f"p{i}" for i in range(pieces)) + " - piece\n            "
            + "\n            ".join(objs) + ")\n"
            "  (:init " + "\n    ".join(init) + ")\n"
            "  (:goal (and " + " ".join(f"(assembled p{p})" for p in range(pieces - pieces % 2))
            + "))\n  (:metric minimize (total-time)))\n")


def stacks_problem(orders, products, stacks):
    """Order i includes products i, i + 1 and 3i (mod products); product p takes 1 + 7p mod 5.
    One stack is open at first. A lower bound of every plan's makespan: the machine's busy
    time, plus the start of some order before the first product and a shipping after the
    last (1 each), written into the problem's first line."""
    includes = sorted({(o, p) for o in range(orders)
                       for p in (o % products, (o + 1) % products, (3 * o) % products)})
    times = [1 + (7 * p) % 5 for p in range(products)]
    bound = sum(times) + 2
    lines = [f"; {orders} orders, {products} products, {stacks} stacks (one open); "
             f"lower bound of the makespan: {bound} (machine busy time + 2)",
             f"(define (problem stacks-{orders}-{products}-{stacks})", "  (:domain stacks)",
             "  (:objects " + " ".join(f"o{i}" for i in range(orders)) + " - order",
             "            " + " ".join(f"p{i}" for i in range(products)) + " - product",
             "            " + " ".join(f"s{i}" for i in range(stacks)) + " - stack)",
             "  (:init (machine-idle) (free s0)"]
    lines.append("    " + " ".join(f"(closed s{i})" for i in range(1, stacks)))
    lines.append("    " + " ".join(f"(waiting o{i})" for i in range(orders)))
    for o, p in includes:
        lines.append(f"    (includes o{o} p{p})")
    lines.append("    " + " ".join(f"(= (make-time p{p}) {t})" for p, t in enumerate(times)))
    lines.append("  )")
    lines.append("  (:goal (and " + " ".join(f"(shipped o{i})" for i in range(orders)) + "))")
    lines.append("  (:metric minimize (total-time)))")
    return "\n".join(lines) + "\n"


def fleet_problem(n, places, packages=None):
    """n drivers and trucks and `packages` packages (n unless given) on `places` places; each
    place has roads to the next five (a ring with chords) and a footpath to its neighbours."""
    k = n if packages is None else packages
    ps = [f"p{i}" for i in range(places)]
    what = (f"{n} drivers, {n} trucks, {k} packages, {places} places." if packages is None else
            f"{n} drivers, {n} trucks, {k} packages, {places} places (the driverlog hand-coded"
            " track's sizes).")
    lines = [f"; {what}",
             f"(define (problem fleet-{n}{'' if packages is None else f'-{k}'})",
             "  (:domain fleet)",
             "  (:objects " + " ".join(ps) + " - place",
             "            " + " ".join(f"dr{i}" for i in range(n)) + " - driver",
             "            " + " ".join(f"tr{i}" for i in range(n)) + " - truck",
             "            " + " ".join(f"pk{i}" for i in range(k)) + " - package)", "  (:init"]
    reach = min(5, (places - 1) // 2)  # each road once
    for a in range(places):
        for j in range(1, reach + 1):
            b = (a + j) % places
            t = 3 + (a * 5 + j * 7) % 9
            lines.append(f"    (road p{a} p{b}) (road p{b} p{a})"
                         f" (= (drive-time p{a} p{b}) {t}) (= (drive-time p{b} p{a}) {t})")
        b = (a + 1) % places
        lines.append(f"    (path p{a} p{b}) (path p{b} p{a})"
                     f" (= (walk-time p{a} p{b}) 10) (= (walk-time p{b} p{a}) 10)")
    for i in range(max(n, k)):
        parts = []
        if i < n:
            parts.append(f"(at dr{i} p{(3 * i) % places}) (at tr{i} p{(3 * i + 1) % places})"
                         f" (empty tr{i})")
        if i < k:
            parts.append(f"(at pk{i} p{(7 * i + 2) % places})")
        lines.append("    " + " ".join(parts))
    lines.append("  )")
    lines.append("  (:goal (and " + " ".join(f"(at pk{i} p{(5 * i + 9) % places})"
                                            for i in range(k)) + "))")
    lines.append("  (:metric minimize (total-time)))")
    return "\n".join(lines) + "\n"


def courier_roads(places):
    """A ring with chords to the place three on; each road's time from its ends."""
    roads = {}
    for a in range(places):
        for k in (1, 3):
            b = (a + k) % places
            if a != b and (a, b) not in roads:
                t = 2 + (a * 5 + k * 3) % 6
                roads[(a, b)] = roads[(b, a)] = t
    return roads


def courier_paths(places, roads):
    inf = float("inf")
    d = [[0 if a == b else roads.get((a, b), inf) for b in range(places)] for a in range(places)]
    nxt = [[b if (a, b) in roads else None for b in range(places)] for a in range(places)]
    for k in range(places):
        for a in range(places):
            for b in range(places):
                if d[a][k] + d[k][b] < d[a][b]:
                    d[a][b] = d[a][k] + d[k][b]
                    nxt[a][b] = nxt[a][k]
    return d, nxt


# (trucks, packages, places, cargo areas) of p01 .. p05.
COURIER_SIZES = ((1, 3, 4, 2), (1, 4, 5, 2), (1, 5, 6, 2), (2, 6, 8, 2), (2, 8, 10, 3))


def courier_instance(trucks, packages, places, areas):
    """The problem and a witness plan: truck j serves packages j, j + trucks, ... in order,
    carrying up to `areas` of them at once (picked up in order, dropped in reverse, as the
    stack of areas wants). Each deadline is the witness's delivery end plus a little slack,
    so the instance is solvable (the witness is valid) and the order of service matters."""
    roads = courier_roads(places)
    dist, nxt = courier_paths(places, roads)
    src = [(7 * i + 2) % places for i in range(packages)]
    dst = [(5 * i + 3 + places // 2) % places for i in range(packages)]
    for i in range(packages):
        if dst[i] == src[i]:
            dst[i] = (dst[i] + 1) % places
    plan, deadline = [], [0] * packages
    eps = 0.01

    def drive(t, frm, to, now):
        while frm != to:
            step = nxt[frm][to]
            plan.append((now, f"(drive tr{t} l{frm} l{step})", roads[(frm, step)]))
            now += roads[(frm, step)] + eps
            frm = step
        return frm, now

    for t in range(trucks):
        here, now = t % places, 0.0
        mine = list(range(t, packages, trucks))
        for b in range(0, len(mine), areas):
            batch = mine[b:b + areas]
            for k, p in enumerate(batch):  # area a(k): the farthest from the door first
                here, now = drive(t, here, src[p], now)
                plan.append((now, f"(load pk{p} tr{t} a{len(batch) - 1 - k} l{here})", 1))
                now += 1 + eps
            for k, p in enumerate(reversed(batch)):
                here, now = drive(t, here, dst[p], now)
                plan.append((now, f"(unload pk{p} tr{t} a{k} l{here})", 1))
                now += 1 + eps
                plan.append((now, f"(deliver pk{p} l{here})", 1))
                deadline[p] = (now + 1) * 1.1 + 1 + (p % 3)
                now += eps
    lines = [f"; {trucks} trucks with {areas} cargo areas, {packages} packages with deadlines,"
             f" {places} places.",
             f"(define (problem courier-{packages})", "  (:domain courier)",
             "  (:objects " + " ".join(f"l{i}" for i in range(places)) + " - place",
             "            " + " ".join(f"tr{i}" for i in range(trucks)) + " - truck",
             "            " + " ".join(f"a{i}" for i in range(areas)) + " - area",
             "            " + " ".join(f"pk{i}" for i in range(packages)) + " - package)",
             "  (:init"]
    for (a, b), t in sorted(roads.items()):
        lines.append(f"    (road l{a} l{b}) (= (drive-time l{a} l{b}) {t})")
    for a in range(areas):
        for b in range(a + 1, areas):
            lines.append(f"    (closer a{a} a{b})")
    for t in range(trucks):
        lines.append(f"    (at tr{t} l{t % places}) " +
                     " ".join(f"(free a{a} tr{t})" for a in range(areas)))
    for p in range(packages):
        lines.append(f"    (waiting pk{p} l{src[p]}) (deliverable pk{p} l{dst[p]})"
                     f" (at {round(deadline[p], 2):g} (not (deliverable pk{p} l{dst[p]})))")
    lines.append("  )")
    lines.append("  (:goal (and " + " ".join(f"(delivered pk{p} l{dst[p]})"
                                            for p in range(packages)) + "))")
    lines.append("  (:metric minimize (total-time)))")
    witness = "".join(f"{s:.3f}: {a} [{d}]\n" for s, a, d in sorted(plan))
    return "\n".join(lines) + "\n", witness


COURIER_COMPILED_DOMAIN = """\
; courier-compiled: courier with its deadlines compiled into actions, as in the IPC's
; "compiled" variants: a clock of tick actions (one per deadline, fixed durations) runs inside
; a day envelope one time unit longer than the clock; each tick's end takes away the
; deliveries due at its time. Every other action needs the day started, so the deadlines count
; from the day's start.
(define (domain courier-compiled)
  (:requirements :typing :adl :durative-actions)
  (:types truck package place area phase)
  (:predicates (at ?t - truck ?l - place) (waiting ?p - package ?l - place)
               (in ?p - package ?t - truck ?a - area) (free ?a - area ?t - truck)
               (closer ?a ?b - area) (road ?a ?b - place) (dropped ?p - package ?l - place)
               (deliverable ?p - package ?l - place) (delivered ?p - package ?l - place)
               (now ?p - phase) (follows ?p ?q - phase) (due ?p - package ?l - place ?ph - phase)
               (dawn) (day) (clock-on))
  (:functions (drive-time ?a ?b - place) (phase-length ?p - phase) (day-length))
  (:durative-action run-day
    :parameters ()
    :duration (= ?duration (day-length))
    :condition (at start (dawn))
    :effect (and (at start (not (dawn))) (at start (day)) (at start (clock-on))
                 (at end (not (clock-on)))))
  (:durative-action tick
    :parameters (?p ?q - phase)
    :duration (= ?duration (phase-length ?p))
    :condition (and (at start (now ?p)) (at start (follows ?p ?q)) (over all (clock-on)))
    :effect (and (at start (not (now ?p))) (at end (now ?q))
                 (forall (?k - package ?l - place)
                   (when (at start (due ?k ?l ?q)) (at end (not (deliverable ?k ?l)))))))
  (:durative-action load
    :parameters (?p - package ?t - truck ?a - area ?l - place)
    :duration (= ?duration 1)
    :condition (and (at start (day)) (at start (waiting ?p ?l)) (over all (at ?t ?l))
                    (at start (free ?a ?t))
                    (at start (forall (?b - area) (imply (closer ?b ?a) (free ?b ?t)))))
    :effect (and (at start (not (waiting ?p ?l))) (at start (not (free ?a ?t)))
                 (at end (in ?p ?t ?a))))
  (:durative-action unload
    :parameters (?p - package ?t - truck ?a - area ?l - place)
    :duration (= ?duration 1)
    :condition (and (at start (day)) (at start (in ?p ?t ?a)) (over all (at ?t ?l))
                    (at start (forall (?b - area) (imply (closer ?b ?a) (free ?b ?t)))))
    :effect (and (at start (not (in ?p ?t ?a))) (at end (free ?a ?t)) (at end (dropped ?p ?l))))
  (:durative-action drive
    :parameters (?t - truck ?from ?to - place)
    :duration (= ?duration (drive-time ?from ?to))
    :condition (and (at start (day)) (at start (at ?t ?from)) (at start (road ?from ?to)))
    :effect (and (at start (not (at ?t ?from))) (at end (at ?t ?to))))
  (:durative-action deliver
    :parameters (?p - package ?l - place)
    :duration (= ?duration 1)
    :condition (and (at start (day)) (at start (dropped ?p ?l)) (at end (deliverable ?p ?l)))
    :effect (and (at start (not (dropped ?p ?l))) (at end (delivered ?p ?l)))))
"""


def courier_compiled_problem(trucks, packages, places, areas):
    """courier_instance's problem with its deadlines as the ends of a clock's ticks."""
    text, _ = courier_instance(trucks, packages, places, areas)
    deadlines = {}
    for m in re.finditer(r"\(at ([0-9.]+) \(not \(deliverable (pk\d+) (l\d+)\)\)\)", text):
        deadlines.setdefault(float(m.group(1)), []).append((m.group(2), m.group(3)))
    text = re.sub(r" \(at [0-9.]+ \(not \(deliverable pk\d+ l\d+\)\)\)", "", text)
    times = sorted(deadlines)
    phases = [f"ph{i}" for i in range(len(times) + 1)]
    lines = ["    (dawn) (now ph0)"]
    last = 0.0
    for i, t in enumerate(times):
        lines.append(f"    (follows ph{i} ph{i + 1}) (= (phase-length ph{i}) {round(t - last, 2):g})")
        for p, l in deadlines[t]:
            lines.append(f"    (due {p} {l} ph{i + 1})")
        last = t
    lines.append(f"    (= (day-length) {round(times[-1] + 1, 2):g})")
    text = text.replace("(:domain courier)", "(:domain courier-compiled)")
    text = text.replace("(define (problem courier-", "(define (problem courier-compiled-")
    text = text.replace(" - package)", " - package\n            " + " ".join(phases) + " - phase)")
    text = text.replace("  (:init\n", "  (:init\n" + "\n".join(lines) + "\n")
    # The clock must run to its end (else no deadline ever passes).
    return text.replace("  (:goal (and ", f"  (:goal (and (now ph{len(times)}) ")


def courier_compiled_witness(trucks, packages, places, areas):
    """The courier witness a hundredth later, after the day's start, with the clock's ticks."""
    text, witness = courier_instance(trucks, packages, places, areas)
    times = sorted({float(m.group(1)) for m in
                    re.finditer(r"\(at ([0-9.]+) \(not \(deliverable", text)})
    plan = [f"0.000: (run-day) [{round(times[-1] + 1, 2):g}]"]
    last, at = 0.0, 0.001
    for i, t in enumerate(times):
        length = round(t - last, 2)
        plan.append(f"{at:.3f}: (tick ph{i} ph{i + 1}) [{length:g}]")
        at += length + 0.001
        last = t
    for line in witness.splitlines():
        start, rest = line.split(": ", 1)
        plan.append(f"{float(start) + 0.01:.3f}: {rest}")
    return "\n".join(plan) + "\n"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    domains = {
        "skywatch": (SKYWATCH_DOMAIN, {f"p{n:02d}": skywatch_problem(n, 2) for n in (4, 8, 16)}),
        "skywatch-compiled": (SKYWATCH_COMPILED_DOMAIN,
                              {f"p{n:02d}": skywatch_compiled_problem(n, 2) for n in (2, 4, 8)}),
        "fusebox": (FUSEBOX_DOMAIN, {f"p{n:02d}": fusebox_problem(n) for n in (2, 4, 8)}),
        "doorway": (DOORWAY_DOMAIN, {"p01": doorway_problem(3, 2, 1),
                                     "p02": doorway_problem(4, 4, 1),
                                     "p03": doorway_problem(5, 6, 2)}),
        "cellar": (CELLAR_DOMAIN, {"p05": cellar_problem(5, 5, 6), "p12": cellar_problem(12, 12, 6),
                                   "p16": cellar_problem(16, 16, 6),
                                   "p20": cellar_problem(20, 10, 11)}),
        "latch": (LATCH_DOMAIN, {"p01": latch_problem(3, 2, 1), "p02": latch_problem(7, 8, 2),
                                 "p03": latch_problem(8, 10, 2), "p04": latch_problem(9, 12, 3)}),
        "kilnworks": (KILNWORKS_DOMAIN, {f"p{n:02d}": kilnworks_problem(n, *kilns) for n, kilns in
                                         ((4, (1, 1, 1)), (6, (2, 1, 1)), (8, (2, 2, 1)),
                                          (12, (3, 3, 1)), (16, (4, 3, 2)), (20, (6, 4, 3)))}),
        "stacks": (STACKS_DOMAIN, {"p04": stacks_problem(4, 4, 4), "p08": stacks_problem(8, 6, 8),
                                   "p12": stacks_problem(12, 10, 12),
                                   "p16": stacks_problem(16, 12, 16)}),
        "fleet": (FLEET_DOMAIN, {"p03": fleet_problem(3, 8), "p08": fleet_problem(8, 14),
                                 "p20": fleet_problem(20, 30),
                                 "p40": fleet_problem(10, 60, packages=40)}),
        # (trucks, packages, places, areas)
        "courier": (COURIER_DOMAIN, {f"p{n:02d}": courier_instance(*size)[0]
                                     for n, size in enumerate(COURIER_SIZES, 1)}),
        "courier-compiled": (COURIER_COMPILED_DOMAIN,
                             {f"p{n:02d}": courier_compiled_problem(*size)
                              for n, size in enumerate(COURIER_SIZES, 1)}),
    }
    for name, (domain, problems) in domains.items():
        folder = os.path.join(out, name)
        os.makedirs(folder, exist_ok=True)
        write(os.path.join(folder, "domain.pddl"), domain)
        for pname, text in problems.items():
            write(os.path.join(folder, pname + ".pddl"), text)
    # The witness plans that prove the courier problems solvable (valid under `sextant validate`).
    for n, size in enumerate(COURIER_SIZES, 1):
        write(os.path.join(out, "courier", f"witness-p{n:02d}.plan"), courier_instance(*size)[1])
        write(os.path.join(out, "courier-compiled", f"witness-p{n:02d}.plan"),
              courier_compiled_witness(*size))


if __name__ == "__main__":
    main()
