"""Shared by the depots and rovers generators (their own generate.py): a fixed pseudo-random
sequence (not Python's random, whose algorithms may change between versions), and the writing
of a family's folder. Not a generator itself."""

import os
import sys


class Lcg:
    """A fixed linear congruential generator (the constants of Numerical Recipes)."""

    def __init__(self, seed):
        self.state = seed

    def below(self, n):
        self.state = (self.state * 1664525 + 1013904223) % (1 << 32)
        return (self.state >> 8) % n


def write_family(script, domain, problems):
    """Writes domain.pddl and NAME.pddl for each (name, text) of `problems` into the folder
    given as the first argument, else the folder of `script` (the generator's __file__)."""
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(script))
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "domain.pddl"), "w") as f:
        f.write(domain)
    for name, text in problems:
        with open(os.path.join(out, name + ".pddl"), "w") as f:
            f.write(text)


def problem_text(lines, init, goal):
    """A problem's text: `lines` (its header and objects, the last one closing them), then the
    init and goal facts one per line, and the makespan as its metric."""
    lines = list(lines) + ["  (:init"] + ["    " + x for x in init] + ["  )", "  (:goal (and"]
    lines += ["    " + g for g in goal] + ["  ))", "  (:metric minimize (total-time)))"]
    return "\n".join(lines) + "\n"
