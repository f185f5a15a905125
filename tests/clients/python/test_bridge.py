"""examples/python/bridge.py, as a user runs it, completes the paper mission against sextantd."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import sextant_client as sc

import support
from support import Sextantd

BRIDGE = os.path.join(support.EXAMPLES, "python", "bridge.py")
# The built package (the build tree's site folder, on PYTHONPATH under CTest).
CLIENT_SITE = os.path.dirname(os.path.dirname(os.path.abspath(sc.__file__)))
PYTHON = os.environ.get("SEXTANT_PYTHON", "/usr/bin/python3")


class UserMachine:
    """What a user who followed clients/python/README.md has: a venv at ~/sextant-venv with
    sextant_client in it (here the built package, put on the venv's path by a .pth file
    rather than by pip, which test_pip_install covers), no PYTHONPATH, and first on PATH a
    `python3` that has neither grpc nor the package (pyenv's or conda's, as on this machine)."""

    def __init__(self, *, venv: bool = True) -> None:
        self.tmp = tempfile.TemporaryDirectory(prefix="sextant-bridge-")
        self.home = os.path.join(self.tmp.name, "home")
        bin_dir = os.path.join(self.tmp.name, "bin")
        os.makedirs(self.home)
        os.makedirs(bin_dir)
        with open(os.path.join(bin_dir, "python3"), "w") as f:  # no site-packages: no grpc
            f.write("#!/bin/sh\nexec /usr/bin/python3 -S \"$@\"\n")
        os.chmod(os.path.join(bin_dir, "python3"), 0o755)
        if venv:
            path = os.path.join(self.home, "sextant-venv")
            subprocess.run([PYTHON, "-m", "venv", "--system-site-packages", "--without-pip", path],
                           check=True, timeout=120)
            purelib = subprocess.run(
                [os.path.join(path, "bin", "python"), "-c",
                 "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                check=True, capture_output=True, text=True).stdout.strip()
            with open(os.path.join(purelib, "sextant-client.pth"), "w") as f:
                f.write(CLIENT_SITE + "\n")
        self.env = {k: v for k, v in os.environ.items()
                    if k not in ("PYTHONPATH", "PYTHONHOME") and not k.startswith("SEXTANT_")}
        self.env.update(HOME=self.home, PATH=bin_dir + os.pathsep + os.environ.get("PATH", ""))

    def cleanup(self) -> None:
        self.tmp.cleanup()


class BridgeTest(unittest.TestCase):
    def run_bridge(self, server, *args, env=None, command=None):
        env = dict(env if env is not None else os.environ, SEXTANT_SERVER=server.address)
        run = subprocess.run((command or [sys.executable, BRIDGE]) + list(args), env=env,
                             capture_output=True, text=True, timeout=300)
        return run, run.stdout.strip().splitlines()[-1] if run.stdout.strip() else ""

    def test_the_documented_command_completes_the_paper_mission_with_the_1130_goal(self):
        # Issue 27: `examples/python/bridge.py ...` as the docs show it failed: its
        # `#!/usr/bin/env python3` found a python3 without the venv's packages.
        user = UserMachine()
        self.addCleanup(user.cleanup)
        with Sextantd(journal=False) as server:
            run, last = self.run_bridge(server, "--create", "--advance", "--until", "21:00",
                                        "--add-goal", "11:30", "(sampled vent1)",
                                        env=user.env, command=[BRIDGE])
            self.assertEqual(run.returncode, 0, run.stdout[-4000:] + run.stderr[-2000:])
            self.assertEqual(last, "3/3 goals achieved, 0 observations refused")
            self.assertNotIn("REFUSED", run.stdout)
            with sc.connect(server.address, environ={}) as client:
                m = client.get_mission("auv-12h")
                self.assertEqual(m.state, "COMPLETED")
                self.assertEqual(m.goals.achieved, 3)
                self.assertEqual({g.status for g in client.list_goals(m)}, {"ACHIEVED"})

    def test_without_any_python_that_has_the_package_it_says_how_to_install_it(self):
        user = UserMachine(venv=False)
        self.addCleanup(user.cleanup)
        # A copy outside any source tree with a build (and no ~/sextant-venv): nothing to use.
        copy = os.path.join(user.tmp.name, "examples", "python", "bridge.py")
        os.makedirs(os.path.dirname(copy))
        shutil.copy(BRIDGE, copy)
        run = subprocess.run([copy, "--mission", "m1"], env=user.env, capture_output=True,
                             text=True, timeout=60)
        self.assertEqual(run.returncode, 2, run.stdout + run.stderr)
        self.assertIn("cannot import sextant_client", run.stderr)
        self.assertIn("pip install --no-build-isolation clients/python", run.stderr)
        self.assertNotIn("Traceback", run.stderr)

    def test_durations_drawn_within_their_bounds_on_the_contingent_paper_mission(self):
        contingent = os.path.join(support.EXAMPLES, "auv", "mission-12h-contingent.textproto")
        with Sextantd(journal=False) as server:
            run, last = self.run_bridge(server, "--create", contingent, "--advance", "--until",
                                        "21:00", "--durations", "uniform", "--seed", "3", "--quiet")
            self.assertEqual(run.returncode, 0, run.stdout[-4000:] + run.stderr[-2000:])
            self.assertEqual(last, "2/2 goals achieved, 0 observations refused")


class BridgeTokensTest(unittest.TestCase):
    """A server with tokens: --create --advance needs an operator's token for the mission and
    the clock and the vehicle's for the reports (issue 27: it took one token)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="sextant-bridge-tokens-")
        cls.tokens = {"operator": "operator-token-0123456789", "vehicle": "vehicle-token-0123456789"}
        tokens = os.path.join(cls.tmp.name, "tokens")
        with open(tokens, "w") as f:
            f.writelines(f"{role} {token}\n" for role, token in cls.tokens.items())
        os.chmod(tokens, 0o600)
        for role, token in cls.tokens.items():
            with open(cls.path(role), "w") as f:
                f.write(token + "\n")
        cls.server = Sextantd("--token-file", tokens, journal=False).start()

    @classmethod
    def tearDownClass(cls):
        cls.server.cleanup()
        cls.tmp.cleanup()

    @classmethod
    def path(cls, role):
        return os.path.join(cls.tmp.name, f"{role}.token")

    def bridge(self, *args, **env):
        environ = {k: v for k, v in os.environ.items() if not k.startswith("SEXTANT_TOKEN")}
        environ.update(env, SEXTANT_SERVER=self.server.address)
        return subprocess.run([sys.executable, BRIDGE, *args], env=environ, capture_output=True,
                              text=True, timeout=300)

    def missions(self):
        with sc.connect(self.server.address, token_file=self.path("operator"), environ={}) as c:
            return [m.id for m in c.list_missions()]

    def test_one_token_is_refused_before_anything_is_created(self):
        run = self.bridge("--create", "--advance", "--mission", "one-token",
                          SEXTANT_TOKEN_FILE=self.path("operator"))
        self.assertEqual(run.returncode, 2, run.stdout + run.stderr)
        self.assertIn("--operator-token-file", run.stderr)
        self.assertIn("the role operator", run.stderr)
        self.assertNotIn("Traceback", run.stderr)
        self.assertNotIn("one-token", self.missions())

    def test_tokens_swapped_are_refused_by_the_server_before_anything_is_created(self):
        run = self.bridge("--create", "--advance", "--mission", "swapped", "--token-file",
                          self.path("operator"), "--operator-token-file", self.path("vehicle"))
        self.assertEqual(run.returncode, 2, run.stdout + run.stderr)
        self.assertIn("CreateMission needs the role operator", run.stderr)
        self.assertNotIn("swapped", self.missions())

    def test_both_tokens_complete_the_paper_mission(self):
        run = self.bridge("--create", "--advance", "--mission", "two-tokens", "--until", "21:00",
                          "--quiet", "--token-file", self.path("vehicle"),
                          SEXTANT_OPERATOR_TOKEN_FILE=self.path("operator"))
        self.assertEqual(run.returncode, 0, run.stdout[-4000:] + run.stderr[-2000:])
        self.assertEqual(run.stdout.strip().splitlines()[-1],
                         "2/2 goals achieved, 0 observations refused")


if __name__ == "__main__":
    unittest.main()
