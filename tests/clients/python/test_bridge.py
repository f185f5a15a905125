"""examples/python/bridge.py, as a user runs it, completes the paper mission against sextantd."""

import os
import subprocess
import sys
import unittest

import sextant_client as sc

import support
from support import Sextantd

BRIDGE = os.path.join(support.EXAMPLES, "python", "bridge.py")


class BridgeTest(unittest.TestCase):
    def run_bridge(self, server, *args):
        env = dict(os.environ, SEXTANT_SERVER=server.address)
        run = subprocess.run([sys.executable, BRIDGE, *args], env=env, capture_output=True,
                             text=True, timeout=300)
        return run, run.stdout.strip().splitlines()[-1] if run.stdout.strip() else ""

    def test_the_paper_mission_with_the_1130_goal_completes_with_every_goal_achieved(self):
        with Sextantd(journal=False) as server:
            run, last = self.run_bridge(server, "--create", "--advance", "--until", "21:00",
                                        "--add-goal", "11:30", "(sampled vent1)")
            self.assertEqual(run.returncode, 0, run.stdout[-4000:] + run.stderr[-2000:])
            self.assertEqual(last, "3/3 goals achieved, 0 observations refused")
            self.assertNotIn("REFUSED", run.stdout)
            with sc.connect(server.address, environ={}) as client:
                m = client.get_mission("auv-12h")
                self.assertEqual(m.state, "COMPLETED")
                self.assertEqual(m.goals.achieved, 3)
                self.assertEqual({g.status for g in client.list_goals(m)}, {"ACHIEVED"})

    def test_durations_drawn_within_their_bounds_on_the_contingent_paper_mission(self):
        contingent = os.path.join(support.EXAMPLES, "auv", "mission-12h-contingent.textproto")
        with Sextantd(journal=False) as server:
            run, last = self.run_bridge(server, "--create", contingent, "--advance", "--until",
                                        "21:00", "--durations", "uniform", "--seed", "3", "--quiet")
            self.assertEqual(run.returncode, 0, run.stdout[-4000:] + run.stderr[-2000:])
            self.assertEqual(last, "2/2 goals achieved, 0 observations refused")


if __name__ == "__main__":
    unittest.main()
