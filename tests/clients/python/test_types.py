"""The type check: `mypy --strict` (clients/python/pyproject.toml's [tool.mypy]) is clean on
sextant_client and examples/python, and a script written against the package gets its
mistakes reported (results, enums and calls are typed, not Any).

mypy is Debian's package `mypy` (scripts/setup.sh installs it): required, like every other
tool of the tests, so that CI always runs the check."""

import os
import subprocess
import tempfile
import textwrap
import unittest

import support

PYTHON = os.environ.get("SEXTANT_PYTHON", "/usr/bin/python3")
PACKAGE_DIR = os.path.join(support.SOURCE_DIR, "clients", "python")
CONFIG = os.path.join(PACKAGE_DIR, "pyproject.toml")


def mypy(*args, cwd, env=None):
    """mypy with the package's configuration, its cache out of the source tree."""
    with tempfile.TemporaryDirectory(prefix="sextant-mypy-") as cache:
        return subprocess.run([PYTHON, "-m", "mypy", "--config-file", CONFIG, "--cache-dir",
                               cache, *args], cwd=cwd, env=env, capture_output=True, text=True,
                              timeout=600)


class TypesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        probe = subprocess.run([PYTHON, "-m", "mypy", "--version"], capture_output=True,
                               text=True)
        if probe.returncode != 0:
            raise AssertionError(f"{PYTHON} -m mypy does not run ({probe.stderr.strip()}): "
                                 "install Debian's mypy (scripts/setup.sh does)")

    def test_the_package_and_the_examples_are_strict_clean(self):
        run = mypy(cwd=PACKAGE_DIR)  # the files of [tool.mypy]
        self.assertEqual(run.returncode, 0, run.stdout + run.stderr)
        self.assertIn("Success: no issues found", run.stdout)
        self.assertRegex(run.stdout, r"in 1\d source files")  # the package and bridge.py

    def test_a_user_script_gets_its_mistakes_reported(self):
        script = textwrap.dedent('''\
            from datetime import timedelta
            import sextant_client as sc

            def deadline(client: sc.Client, mission: sc.MissionRef) -> str:
                goal = client.get_goal(mission, 2, timeout=5.0)
                late: timedelta = goal.window.latest  # may be None: unbounded
                if goal.stauts == sc.GoalStatus.ACHIEVED:  # misspelt field
                    return "done"
                client.get_goal(mission, "2")  # a goal id is an int
                return sc.format_time(goal.window.latest if goal.window else None)

            def fine(client: sc.Client, mission: sc.MissionRef) -> sc.GoalResult:
                r = client.add_goal(mission, "(sampled vent1)", window=("11:30", None),
                                    dry_run=True, metadata=[("x-trace", "1")])
                if r.status is sc.GoalStatus.REFUSED:
                    print(r.reason)
                return r
            ''')
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "user.py")
            with open(path, "w") as f:
                f.write(script)
            env = dict(os.environ, MYPYPATH=PACKAGE_DIR)
            run = mypy(path, cwd=tmp, env=env)
        out = run.stdout
        self.assertEqual(run.returncode, 1, out + run.stderr)
        self.assertIn('"Goal" has no attribute "stauts"', out)
        self.assertIn('Argument 2 to "get_goal" of "Client" has incompatible type "str"', out)
        self.assertRegex(out, r'user.py:6: error: .*"Optional\[Window\]".*latest')  # window None
        self.assertEqual(out.count(": error:"), 4, out)  # and nothing in `fine`


if __name__ == "__main__":
    unittest.main()
