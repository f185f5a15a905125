#!/usr/bin/env python3
"""Writes the sokoban coverage family (issue 25, section 4): the shape of the IPC 2008/2011
temporal sokoban (written for Sextant, nothing copied). A player walks a grid of cells with
walls and pushes stones, one at a time, into the cell beyond; a stone counts once it stands on
a goal cell (any one), so the goal "every stone on a goal cell" moves in and out as stones
are pushed. Walking a cell takes 1, a push 2. A stone pushed into a corner that is no goal,
or along a wall that holds no goal, can never be brought back: the relaxed plan sees these
(no push leaves a corner, none leaves the wall), but not that two stones cannot both take the
one goal cell nearest to each (relaxed, a goal cell taken stays clear), nor that a stone on a
goal cell must first move on to make room. 1 stone on a 4x3 floor to 6 stones on 8x8.

The levels are drawn below (# wall, @ player, $ stone, . goal cell, * stone on a goal cell);
every level is checked solvable by a breadth-first search over the pushes (the player walks
freely between them), which also writes a witness plan (`witness-pNN.plan`, a fewest-pushes
solution walked out move by move; valid under `sextant validate`). Deterministic.

Usage: generate.py [OUTDIR]   (default: the folder of this script)
"""

import collections
import os
import sys

DOMAIN = """\
; sokoban: a player pushes stones onto goal cells; a stone in a corner stays there.
(define (domain sokoban)
  (:requirements :strips :typing :durative-actions)
  (:types player stone - thing cell direction)
  (:predicates (at ?t - thing ?c - cell) (clear ?c - cell) (goal-cell ?c - cell)
               (plain-cell ?c - cell) (next ?from ?to - cell ?d - direction)
               (at-goal ?s - stone))
  (:durative-action walk
    :parameters (?p - player ?from ?to - cell ?d - direction)
    :duration (= ?duration 1)
    :condition (and (at start (at ?p ?from)) (at start (clear ?to)) (at start (next ?from ?to ?d)))
    :effect (and (at start (not (at ?p ?from))) (at start (not (clear ?to)))
                 (at end (at ?p ?to)) (at end (clear ?from))))
{pushes})
"""

# A push onto a goal cell makes its stone count, onto a plain cell no longer.
PUSH = """\
  (:durative-action push-onto-{kind}
    :parameters (?p - player ?s - stone ?ppos ?from ?to - cell ?d - direction)
    :duration (= ?duration 2)
    :condition (and (at start (at ?p ?ppos)) (at start (at ?s ?from)) (at start (clear ?to))
                    (at start (next ?ppos ?from ?d)) (at start (next ?from ?to ?d))
                    (at start ({kind}-cell ?to)))
    :effect (and (at start (not (at ?p ?ppos))) (at start (not (at ?s ?from)))
                 (at start (not (clear ?to))) (at start (not (at-goal ?s)))
                 (at end (at ?p ?from)) (at end (at ?s ?to)) (at end (clear ?ppos)){counts}))"""

# name: the level, rows of cells
LEVELS = {
    "p01": ["######",
            "#@   #",
            "# $  #",
            "#   .#",
            "######"],
    "p02": ["#######",
            "#@    #",
            "# $#  #",
            "#   $ #",
            "#.   .#",
            "#######"],
    "p03": ["########",
            "#   #  #",
            "# $  $ #",
            "#  ##  #",
            "#@  .  #",
            "#  .   #",
            "########"],
    "p04": ["#########",
            "#@  #   #",
            "# $   $ #",
            "#   # # #",
            "#   $   #",
            "# # ##  #",
            "#  ...  #",
            "#########"],
    "p05": ["##########",
            "# @  #   #",
            "# $.   . #",
            "## ##$## #",
            "#   .    #",
            "# #$$##$##",
            "#  .   . #",
            "#  ## #$ #",
            "#      . #",
            "##########"],
}

DIRS = {"up": (-1, 0), "down": (1, 0), "left": (0, -1), "right": (0, 1)}


def cell(r, c):
    return f"c{r}-{c}"


def parse(level):
    cells, stones, goals, player = set(), [], set(), None
    for r, row in enumerate(level):
        for c, ch in enumerate(row):
            if ch == "#":
                continue
            cells.add((r, c))
            if ch in "$*":
                stones.append((r, c))
            if ch in ".*":
                goals.add((r, c))
            if ch == "@":
                player = (r, c)
    assert player is not None and len(goals) >= len(stones) > 0
    return cells, stones, goals, player


def walk_path(cells, blocked, start, target):
    """Shortest walk of the player from start to target avoiding `blocked`, or None."""
    if start == target:
        return []
    prev = {start: None}
    queue = collections.deque([start])
    while queue:
        here = queue.popleft()
        for name, (dr, dc) in DIRS.items():
            there = (here[0] + dr, here[1] + dc)
            if there in cells and there not in blocked and there not in prev:
                prev[there] = (here, name)
                if there == target:
                    path = []
                    while prev[there] is not None:
                        back, d = prev[there]
                        path.append((back, there, d))
                        there = back
                    return path[::-1]
                queue.append(there)
    return None


def reachable(cells, stones, player):
    seen = {player}
    queue = collections.deque([player])
    while queue:
        here = queue.popleft()
        for dr, dc in DIRS.values():
            there = (here[0] + dr, here[1] + dc)
            if there in cells and there not in stones and there not in seen:
                seen.add(there)
                queue.append(there)
    return seen


def live_cells(cells, goals):
    """The cells from which a lone stone can still be pushed onto some goal cell (pulled back
    from the goals): a push onto any other cell is a dead end, left out of the search."""
    live, queue = set(goals), collections.deque(goals)
    while queue:
        here = queue.popleft()
        for dr, dc in DIRS.values():
            there, player = (here[0] - dr, here[1] - dc), (here[0] - 2 * dr, here[1] - 2 * dc)
            if there in cells and player in cells and there not in live:
                live.add(there)
                queue.append(there)
    return live


def solve(cells, stones, goals, player):
    """Fewest pushes to put every stone on a goal cell: a list of (stone cell, direction)."""
    live = live_cells(cells, goals)
    start = frozenset(stones)
    first = (start, min(reachable(cells, start, player)))
    prev = {first: None}
    queue = collections.deque([(start, player)])
    while queue:
        st, pl = queue.popleft()
        region = reachable(cells, st, pl)
        here = (st, min(region))
        if st <= goals:
            pushes, k = [], here
            while prev[k] is not None:
                k, push = prev[k]
                pushes.append(push)
            return pushes[::-1]
        for s in sorted(st):
            for name, (dr, dc) in DIRS.items():
                behind, beyond = (s[0] - dr, s[1] - dc), (s[0] + dr, s[1] + dc)
                if behind in region and beyond in live and beyond not in st:
                    nst = (st - {s}) | {beyond}
                    k = (nst, min(reachable(cells, nst, s)))
                    if k not in prev:
                        prev[k] = (here, (s, name))
                        queue.append((nst, s))
    return None


def witness(cells, stones, goals, player, pushes):
    """The pushes walked out, one action after another, each 0.01 after the one before."""
    names = {s: f"s{i + 1}" for i, s in enumerate(stones)}
    at = dict(names)  # cell -> stone
    plan, t, pl = [], 0.0, player
    for s, d in pushes:
        dr, dc = DIRS[d]
        behind, beyond = (s[0] - dr, s[1] - dc), (s[0] + dr, s[1] + dc)
        for a, b, step in walk_path(cells, set(at), pl, behind):
            plan.append(f"{t:.3f}: (walk player {cell(*a)} {cell(*b)} {step}) [1]")
            t += 1.01
        kind = "push-onto-goal" if beyond in goals else "push-onto-plain"
        stone = at.pop(s)
        plan.append(f"{t:.3f}: ({kind} player {stone} {cell(*behind)} {cell(*s)} {cell(*beyond)} {d}) [2]")
        t += 2.01
        at[beyond] = stone
        pl = s
    return "\n".join(plan) + "\n"


def problem(name, level):
    cells, stones, goals, player = parse(level)
    init = [f"(at player {cell(*player)})"]
    for i, s in enumerate(stones):
        init.append(f"(at s{i + 1} {cell(*s)})")
        if s in goals:
            init.append(f"(at-goal s{i + 1})")
    for r, c in sorted(cells):
        if (r, c) != player and (r, c) not in stones:
            init.append(f"(clear {cell(r, c)})")
        init.append(f"({'goal-cell' if (r, c) in goals else 'plain-cell'} {cell(r, c)})")
        for d, (dr, dc) in DIRS.items():
            if (r + dr, c + dc) in cells:
                init.append(f"(next {cell(r, c)} {cell(r + dr, c + dc)} {d})")
    names = " ".join(f"s{i + 1}" for i in range(len(stones)))
    lines = [f"; sokoban {name}: {len(stones)} stone(s), {len(cells)} cells, drawn as"]
    lines += [f";   {row}" for row in level]
    lines += [f"(define (problem sokoban-{name})",
              "  (:domain sokoban)",
              "  (:objects player - player",
              f"            {names} - stone",
              f"            {' '.join(cell(*x) for x in sorted(cells))} - cell",
              "            up down left right - direction)",
              "  (:init " + "\n         ".join(init) + ")",
              "  (:goal (and " + " ".join(f"(at-goal s{i + 1})" for i in range(len(stones))) +
              ")))"]
    return "\n".join(lines) + "\n"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    pushes = "\n".join([PUSH.format(kind="goal", counts="\n                 (at end (at-goal ?s))"),
                        PUSH.format(kind="plain", counts="")])
    with open(os.path.join(out, "domain.pddl"), "w") as f:
        f.write(DOMAIN.format(pushes=pushes))
    for name, level in LEVELS.items():
        cells, stones, goals, player = parse(level)
        pushes = solve(cells, stones, goals, player)
        if pushes is None:
            sys.exit(f"generate.py: level {name} has no solution")
        with open(os.path.join(out, f"{name}.pddl"), "w") as f:
            f.write(problem(name, level))
        with open(os.path.join(out, f"witness-{name}.plan"), "w") as f:
            f.write(witness(cells, stones, goals, player, pushes))


if __name__ == "__main__":
    main()
