#!/usr/bin/env python3
"""Generates the gRPC stubs of sextant_client from proto/sextant/v1/sextant.proto.

Nothing generated is committed: `pip install clients/python` runs this from setup.py (its
build_py step), and the CMake target `sextant_python_client` runs it into the build tree for the
tests. It uses Debian's `protoc` (package protobuf-compiler) and `grpc_python_plugin` (package
protobuf-compiler-grpc), the well-known types from /usr/include (package libprotobuf-dev), and
writes

    PACKAGE_DIR/v1/__init__.py
    PACKAGE_DIR/v1/sextant_pb2.py        the messages
    PACKAGE_DIR/v1/sextant_pb2_grpc.py   the stub, importing sextant_pb2 relatively

Usage: build_stubs.py PACKAGE_DIR [--proto-dir DIR] [--protoc PATH] [--plugin PATH]
Environment: SEXTANT_PROTO_DIR, PROTOC, GRPC_PYTHON_PLUGIN (the same as the options).
Standard library only.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from typing import Optional

HERE = os.path.dirname(os.path.abspath(__file__))
PROTO = os.path.join("sextant", "v1", "sextant.proto")


class StubError(RuntimeError):
    """The stubs cannot be generated (a tool or the proto is missing, protoc failed)."""


def find_proto_dir(proto_dir: Optional[str] = None) -> str:
    """The folder holding sextant/v1/sextant.proto: the argument, $SEXTANT_PROTO_DIR, then
    ./proto next to this file (a copied source tree) and ../../proto (the repository)."""
    candidates = [proto_dir] if proto_dir else []
    if os.environ.get("SEXTANT_PROTO_DIR"):
        candidates.append(os.environ["SEXTANT_PROTO_DIR"])
    if not candidates:
        candidates = [os.path.join(HERE, "proto"), os.path.join(HERE, "..", "..", "proto")]
    for c in candidates:
        if os.path.isfile(os.path.join(c, PROTO)):
            return os.path.abspath(c)
    raise StubError(
        f"cannot find {PROTO} (looked in {', '.join(os.path.abspath(c) for c in candidates)}); "
        "install from a Sextant source tree (pip install clients/python) or set SEXTANT_PROTO_DIR "
        "to the repository's proto/ folder")


def find_tool(given: Optional[str], env: str, name: str, package: str) -> str:
    path = given or os.environ.get(env) or shutil.which(name) or f"/usr/bin/{name}"
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise StubError(
            f"{name} not found (looked for {path}); install Debian's {package} "
            f"(apt-get install protobuf-compiler protobuf-compiler-grpc) or set {env}")
    return path


# The one import grpc_python_plugin writes for the messages, made relative so that the stubs
# live inside sextant_client instead of a top-level `sextant` package.
_ABSOLUTE_IMPORT = re.compile(r"^from sextant\.v1 import sextant_pb2 as (\w+)$", re.MULTILINE)

_INIT = '''"""Generated from proto/sextant/v1/sextant.proto by build_stubs.py; do not edit."""
from . import sextant_pb2, sextant_pb2_grpc  # noqa: F401
'''


def generate(package_dir: str, proto_dir: Optional[str] = None, protoc: Optional[str] = None,
             plugin: Optional[str] = None) -> list[str]:
    """Writes the stubs into PACKAGE_DIR/v1 (PACKAGE_DIR: a sextant_client folder). Returns
    the files written. Raises StubError."""
    proto_dir = find_proto_dir(proto_dir)
    protoc = find_tool(protoc, "PROTOC", "protoc", "protobuf-compiler")
    plugin = find_tool(plugin, "GRPC_PYTHON_PLUGIN", "grpc_python_plugin", "protobuf-compiler-grpc")
    out_dir = os.path.join(package_dir, "v1")
    os.makedirs(out_dir, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [protoc, f"-I{proto_dir}"]
        if os.path.isfile("/usr/include/google/protobuf/duration.proto"):
            cmd.append("-I/usr/include")
        cmd += [f"--plugin=protoc-gen-grpc_python={plugin}", f"--python_out={tmp}",
                f"--grpc_python_out={tmp}", os.path.join(proto_dir, PROTO)]
        run = subprocess.run(cmd, capture_output=True, text=True)
        if run.returncode != 0:
            raise StubError(f"{' '.join(cmd)} failed:\n{run.stderr.strip()}")
        generated = os.path.join(tmp, "sextant", "v1")
        with open(os.path.join(generated, "sextant_pb2_grpc.py"), encoding="utf-8") as f:
            grpc_text, n = _ABSOLUTE_IMPORT.subn(r"from . import sextant_pb2 as \1", f.read())
        if n != 1:
            raise StubError("grpc_python_plugin's output does not import sextant_pb2 as expected")
        written = []
        for name, text in [("sextant_pb2_grpc.py", grpc_text), ("__init__.py", _INIT)]:
            written.append(os.path.join(out_dir, name))
            with open(written[-1], "w", encoding="utf-8") as f:
                f.write(text)
        written.append(os.path.join(out_dir, "sextant_pb2.py"))
        shutil.copyfile(os.path.join(generated, "sextant_pb2.py"), written[-1])
    return written


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("package_dir", help="the sextant_client folder to write v1/ into")
    p.add_argument("--proto-dir")
    p.add_argument("--protoc")
    p.add_argument("--plugin")
    a = p.parse_args()
    try:
        generate(a.package_dir, a.proto_dir, a.protoc, a.plugin)
    except StubError as e:
        print(f"build_stubs.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
