"""Test support: a real sextantd as a child process, and where things are.

Environment (CTest sets it, tests/clients/python/CMakeLists.txt):
    SEXTANTD            the sextantd binary
    SEXTANT_SOURCE_DIR  the repository (examples/, proto/, clients/python)
    PYTHONPATH          the build tree's sextant_client (target sextant_python_client)
"""

from __future__ import annotations

import os
import queue
import select
import signal
import subprocess
import tempfile
import threading
import time
import unittest
from typing import List, Optional

SOURCE_DIR = os.environ.get("SEXTANT_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", "..", ".."))
EXAMPLES = os.path.join(SOURCE_DIR, "examples")
PAPER_MISSION = os.path.join(EXAMPLES, "auv", "mission-12h.textproto")
AUV_DOMAIN = os.path.join(EXAMPLES, "auv", "domain.pddl")
AUV_PROBLEM = os.path.join(EXAMPLES, "auv", "mission-12h.pddl")


def sextantd_path() -> str:
    path = os.environ.get("SEXTANTD", "")
    if not path or not os.access(path, os.X_OK):
        raise unittest.SkipTest("set SEXTANTD to the sextantd binary (CTest does)")
    return path


def tool(name: str) -> str:
    """The program named by environment variable `name` (CTest sets it), or skip the test."""
    path = os.environ.get(name, "")
    if not path or not os.access(path, os.X_OK):
        raise unittest.SkipTest(f"set {name} (CTest does)")
    return path


def read(path: str) -> str:
    with open(path, encoding="utf-8") as f:
        return f.read()


class Sextantd:
    """sextantd on 127.0.0.1 with a journal in a temporary data dir. The first start picks a
    free port; restarts reuse it (so that clients reconnect to the same address)."""

    def __init__(self, *args: str, journal: bool = True) -> None:
        self.args = list(args)
        self.tmp = tempfile.TemporaryDirectory(prefix="sextant-py-")
        self.data_dir = os.path.join(self.tmp.name, "data") if journal else None
        self.port = 0
        self.proc: Optional[subprocess.Popen] = None
        self.log_path = os.path.join(self.tmp.name, "sextantd.log")

    @property
    def address(self) -> str:
        return f"127.0.0.1:{self.port}"

    def start(self, timeout: float = 60.0) -> "Sextantd":
        cmd = [sextantd_path(), "--listen", f"127.0.0.1:{self.port}", "--log-level", "warn"]
        if self.data_dir:
            cmd += ["--data-dir", self.data_dir]
        log = open(self.log_path, "ab")
        self.proc = subprocess.Popen(cmd + self.args, stdout=subprocess.PIPE, stderr=log)
        log.close()
        deadline = time.monotonic() + timeout
        line = b""
        while not line.endswith(b"\n"):
            left = deadline - time.monotonic()
            if left <= 0 or self.proc.poll() is not None:
                self.kill()
                raise RuntimeError(f"sextantd did not start: {read(self.log_path)[-2000:]}")
            ready, _, _ = select.select([self.proc.stdout], [], [], left)
            if ready:
                chunk = os.read(self.proc.stdout.fileno(), 1)
                if not chunk:
                    continue
                line += chunk
        # "sextantd listening on port N"
        self.port = int(line.split()[-1])
        return self

    def stop(self) -> None:
        """SIGTERM, as an operator stops it."""
        if self.proc and self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._close()

    def kill(self) -> None:
        """SIGKILL: a crash."""
        if self.proc and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self._close()

    def _close(self) -> None:
        if self.proc and self.proc.stdout:
            self.proc.stdout.close()

    def cleanup(self) -> None:
        self.stop()
        self.tmp.cleanup()

    def __enter__(self) -> "Sextantd":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.cleanup()


class Collector:
    """Reads an iterator (a Watch) in a thread, so that a test can wait with a timeout."""

    def __init__(self, iterator) -> None:
        self.iterator = iterator
        self.items: "queue.Queue" = queue.Queue()
        self.error: Optional[BaseException] = None
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self) -> None:
        try:
            for item in self.iterator:
                self.items.put(item)
        except BaseException as e:  # noqa: BLE001 - handed to the test
            self.error = e
        finally:
            self.done.set()

    def take_until(self, predicate, timeout: float = 30.0) -> List:
        """Items until one satisfies predicate (included)."""
        out = []
        deadline = time.monotonic() + timeout
        while True:
            try:
                item = self.items.get(timeout=0.1)
            except queue.Empty:
                if self.done.is_set() and self.items.empty():
                    raise AssertionError(f"the stream ended after {len(out)} items: {self.error!r}")
                if time.monotonic() > deadline:
                    raise AssertionError(f"timed out after {len(out)} items")
                continue
            out.append(item)
            if predicate(item):
                return out
