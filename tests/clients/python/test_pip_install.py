"""`pip install clients/python` into a venv on Debian's Python (grpcio and protobuf from
python3-grpcio / python3-protobuf through --system-site-packages): the stubs are generated at
install time, and `import sextant_client` works from outside the source tree."""

import os
import shutil
import subprocess
import tempfile
import unittest

import support

PYTHON = os.environ.get("SEXTANT_PYTHON", "/usr/bin/python3")


def copy_sources(dest):
    """clients/python and proto/ as a fresh clone has them (nothing generated or built)."""
    ignore = shutil.ignore_patterns("build", "*.egg-info", "__pycache__", "v1")
    shutil.copytree(os.path.join(support.SOURCE_DIR, "clients", "python"),
                    os.path.join(dest, "clients", "python"), ignore=ignore)
    shutil.copytree(os.path.join(support.SOURCE_DIR, "proto"), os.path.join(dest, "proto"))
    return os.path.join(dest, "clients", "python")


class PipInstallTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sextant-pip-")
        cls.env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
        cls.env["PIP_NO_INDEX"] = "1"  # nothing may come from the network
        cls.env["PIP_DISABLE_PIP_VERSION_CHECK"] = "1"
        cls.venv = os.path.join(cls.tmp, "venv")
        cls.python = os.path.join(cls.venv, "bin", "python")
        subprocess.run([PYTHON, "-m", "venv", "--system-site-packages", cls.venv], check=True,
                       env=cls.env, timeout=300)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def run_ok(self, *cmd, **kw):
        run = subprocess.run(cmd, capture_output=True, text=True, env=kw.pop("env", self.env),
                             timeout=300, **kw)
        self.assertEqual(run.returncode, 0, f"{cmd}:\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}")
        return run

    def test_pip_install_into_a_venv_then_import_from_elsewhere(self):
        package = copy_sources(os.path.join(self.tmp, "src"))
        self.run_ok(self.python, "-m", "pip", "install", "--no-build-isolation", "--no-deps", package)
        elsewhere = os.path.join(self.tmp, "elsewhere")
        os.mkdir(elsewhere)
        run = self.run_ok(self.python, "-c", (
            "import sextant_client as sc, datetime\n"
            "print(sc.__file__)\n"
            "print(sc.pb.MissionInfo.DESCRIPTOR.full_name, sc.pb_grpc.SextantStub.__name__)\n"
            "print(sc.to_duration(datetime.timedelta(minutes=1)).seconds)\n"), cwd=elsewhere)
        file, names, seconds = run.stdout.split("\n")[:3]
        self.assertTrue(file.startswith(self.venv), file)
        self.assertEqual(names, "sextant.v1.MissionInfo SextantStub")
        self.assertEqual(seconds, "60")
        self.assertFalse(os.path.exists(os.path.join(package, "sextant_client", "v1")),
                         "the stubs must go to the build, not the sources")

    def test_a_missing_protoc_is_a_clear_error(self):
        package = copy_sources(os.path.join(self.tmp, "src-no-protoc"))
        run = subprocess.run([self.python, "-m", "pip", "wheel", "--no-build-isolation", "--no-deps",
                              "-w", os.path.join(self.tmp, "wheels"), package],
                             capture_output=True, text=True, timeout=300,
                             env=dict(self.env, PROTOC="/nonexistent/protoc"))
        self.assertNotEqual(run.returncode, 0)
        self.assertIn("protoc not found", run.stdout + run.stderr)
        self.assertIn("protobuf-compiler", run.stdout + run.stderr)


if __name__ == "__main__":
    unittest.main()
