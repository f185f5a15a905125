"""setuptools entry point: the metadata is in pyproject.toml; this adds the build step that
generates the gRPC stubs (sextant_client/v1) from ../../proto/sextant/v1/sextant.proto with
protoc and grpc_python_plugin (see build_stubs.py)."""

import os
import sys

from setuptools import setup
from setuptools.command.build_py import build_py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import build_stubs  # noqa: E402


class BuildPyWithStubs(build_py):
    """build_py, then the stubs into the built package (into the source package for an
    editable install, whose files are used in place)."""

    def run(self):
        super().run()
        if getattr(self, "editable_mode", False):
            package_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "sextant_client")
        else:
            package_dir = os.path.join(self.build_lib, "sextant_client")
        try:
            self._stubs = build_stubs.generate(package_dir)
        except build_stubs.StubError as e:
            sys.exit(f"sextant_client: cannot generate the gRPC stubs: {e}")

    def get_outputs(self, include_bytecode=True):
        return super().get_outputs(include_bytecode) + list(getattr(self, "_stubs", []))


setup(cmdclass={"build_py": BuildPyWithStubs})
