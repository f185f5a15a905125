#!/usr/bin/env python3
"""Writes the floortile coverage family (issue 25, section 4): the shape of the IPC's floor-tile
domain (written for Sextant, nothing copied). Robots paint the tiles of a grid, each robot only
the tile straight above or below the one it stands on (it may leave once the paint has begun),
with the colour it carries; a robot may
swap its colour for another one on offer; it moves to a neighbouring tile only if that tile is
clear, and a painted tile is never clear again. So painting a tile a robot still has to cross,
or the tile it must stand on to paint another one, is a dead end the relaxed plan does not
see (delete relaxation), and the robots are interchangeable. The goal paints every tile of rows
1..R in a checkerboard of two colours; row 0 is bare floor where the robots start. Moving up
takes 3, down or sideways 1, painting 2, swapping colours 5. Deterministic.

Usage: generate.py [OUTDIR]   (default: the folder of this script)
"""

import os
import sys

DOMAIN = """\
; floortile: robots paint the tiles above and below them; a painted tile cannot be walked on.
(define (domain floortile)
  (:requirements :strips :typing :durative-actions)
  (:types robot tile colour)
  (:predicates (at ?r - robot ?t - tile) (above ?a ?b - tile) (beside ?a ?b - tile)
               (clear ?t - tile) (painted ?t - tile ?c - colour) (holding ?r - robot ?c - colour)
               (offered ?c - colour))
  (:durative-action swap-colour
    :parameters (?r - robot ?c ?d - colour)
    :duration (= ?duration 5)
    :condition (and (at start (holding ?r ?c)) (at start (offered ?d)))
    :effect (and (at start (not (holding ?r ?c))) (at end (holding ?r ?d))))
  (:durative-action paint-above
    :parameters (?r - robot ?t ?here - tile ?c - colour)
    :duration (= ?duration 2)
    :condition (and (over all (holding ?r ?c)) (at start (at ?r ?here)) (at start (above ?t ?here))
                    (at start (clear ?t)))
    :effect (and (at start (not (clear ?t))) (at end (painted ?t ?c))))
  (:durative-action paint-below
    :parameters (?r - robot ?t ?here - tile ?c - colour)
    :duration (= ?duration 2)
    :condition (and (over all (holding ?r ?c)) (at start (at ?r ?here)) (at start (above ?here ?t))
                    (at start (clear ?t)))
    :effect (and (at start (not (clear ?t))) (at end (painted ?t ?c))))
{moves})
"""

MOVE = """\
  (:durative-action move-{name}
    :parameters (?r - robot ?from ?to - tile)
    :duration (= ?duration {time})
    :condition (and (at start (at ?r ?from)) (at start ({relation} {args})) (at start (clear ?to)))
    :effect (and (at start (not (at ?r ?from))) (at start (not (clear ?to)))
                 (at end (at ?r ?to)) (at end (clear ?from))))"""

# name: (duration, relation, its arguments)
MOVES = [("up", 3, "above", "?to ?from"), ("down", 1, "above", "?from ?to"),
         ("right", 1, "beside", "?to ?from"), ("left", 1, "beside", "?from ?to")]

# instance: (rows to paint, columns, robots)
INSTANCES = {"p01": (4, 3, 2), "p02": (5, 4, 2), "p03": (6, 4, 3), "p04": (7, 5, 3),
             "p05": (8, 8, 4)}


def tile(row, col):
    return f"t{row}-{col}"


def lower_bound(rows, cols, robots):
    """A makespan no plan beats. The top row is painted only from the row below it (paint-above),
    reached from row 0 by rows - 1 moves up of 3 each; some robot stands there under
    ceil(cols / robots) distinct tiles, one move (1) or more apart; the tile it stands on last is
    clear only at the end of its move away (1), and is painted after that (2)."""
    return 3 * (rows - 1) + (-(-cols // robots) - 1) + 1 + 2


def problem(name, rows, cols, robots):
    tiles = [tile(r, c) for r in range(rows + 1) for c in range(1, cols + 1)]
    # Robots start on row 0, spread over its columns.
    starts = {f"r{i + 1}": tile(0, 1 + (i * cols) // robots) for i in range(robots)}
    init = []
    for r in range(rows + 1):
        for c in range(1, cols + 1):
            if r < rows:
                init.append(f"(above {tile(r + 1, c)} {tile(r, c)})")
            if c < cols:
                init.append(f"(beside {tile(r, c + 1)} {tile(r, c)})")
            if tile(r, c) not in starts.values():
                init.append(f"(clear {tile(r, c)})")
    for i, (robot, start) in enumerate(starts.items()):
        init.append(f"(at {robot} {start})")
        init.append(f"(holding {robot} {'white' if i % 2 == 0 else 'black'})")
    init += ["(offered white)", "(offered black)"]
    goal = [f"(painted {tile(r, c)} {'white' if (r + c) % 2 == 0 else 'black'})"
            for r in range(1, rows + 1) for c in range(1, cols + 1)]
    lines = [f"; floortile {name}: {rows} rows of {cols} tiles to paint, {robots} robot(s); "
             f"lower bound of the makespan: {lower_bound(rows, cols, robots)}",
             f"(define (problem floortile-{name})",
             "  (:domain floortile)",
             f"  (:objects {' '.join(starts)} - robot",
             f"            {' '.join(tiles)} - tile",
             "            white black - colour)",
             "  (:init " + "\n         ".join(init) + ")",
             "  (:goal (and " + "\n              ".join(goal) + ")))"]
    return "\n".join(lines) + "\n"


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    moves = "\n".join(MOVE.format(name=n, time=t, relation=rel, args=a) for n, t, rel, a in MOVES)
    with open(os.path.join(out, "domain.pddl"), "w") as f:
        f.write(DOMAIN.format(moves=moves))
    for name, (rows, cols, robots) in INSTANCES.items():
        with open(os.path.join(out, f"{name}.pddl"), "w") as f:
            f.write(problem(name, rows, cols, robots))


if __name__ == "__main__":
    main()
