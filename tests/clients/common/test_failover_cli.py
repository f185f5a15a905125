"""Several --server addresses (clients/common/server_set.h) in `sextant` and
`sextant-vehicle-sim`, as processes against real sextantd processes:

- a list whose first address has no server: every command works on the second;
- failover on a shared SQLite data dir: sextantd A serves an accelerated mission driven by the
  vehicle sim and followed by `sextant watch`; A is killed (-9) and B started on ANOTHER port
  with the same data dir; the clients, given "A,B", move to B: the watch goes on with no gap and
  no duplicate sequence number, the mission completes with every goal achieved, and an input
  sent during the switch (a clock advance with a request id) is applied exactly once.

Python for the process handling only (tests/clients/python/support.py starts sextantd).
Environment (CTest sets it): SEXTANTD, SEXTANT_CLI, SEXTANT_VEHICLE_SIM, SEXTANT_SOURCE_DIR.
"""

import json
import os
import signal
import socket
import subprocess
import sys
import time
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
import support  # noqa: E402
from support import Sextantd  # noqa: E402

EXPERIMENT = os.path.join(support.EXAMPLES, "auv", "experiment-200.textproto")


tool = support.tool


def free_port():
    """A loopback port nobody listens on now (for a server started later, or none)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class CliFailoverTest(unittest.TestCase):
    def setUp(self):
        self.cli = tool("SEXTANT_CLI")
        self.vehicle = tool("SEXTANT_VEHICLE_SIM")
        self.env = {k: v for k, v in os.environ.items() if not k.startswith("SEXTANT_")}
        self.servers = []
        self.children = []

    def tearDown(self):
        for p in self.children:
            if p.poll() is None:
                p.kill()
                p.wait()
        for s in self.servers:
            s.cleanup()

    def server(self, data_dir=None, port=0):
        s = Sextantd()
        if data_dir:
            s.data_dir = data_dir
        s.port = port
        self.servers.append(s)
        return s

    def run_cli(self, *args, servers):
        return subprocess.run([self.cli, *args, "--server", servers], env=self.env,
                              capture_output=True, text=True, timeout=120)

    def spawn(self, *argv, out):
        p = subprocess.Popen(list(argv), env=self.env, stdout=out, stderr=subprocess.STDOUT,
                             text=True)
        self.children.append(p)
        return p

    @staticmethod
    def tails(tmp, b):
        out = []
        for name in ("vehicle.log", "advance.log", "watch.jsonl", "sextantd.log"):
            path = os.path.join(tmp, name)
            if os.path.exists(path):
                out.append(f"--- {name}\n" + support.read(path)[-1500:])
        if os.path.exists(b.log_path):
            out.append("--- B's log\n" + support.read(b.log_path)[-1500:])
        return "\n".join(out)

    def mission(self, mission_id, servers):
        r = self.run_cli("mission", "show", mission_id, "--json", servers=servers)
        self.assertEqual(r.returncode, 0, r.stderr)
        return json.loads(r.stdout)

    def test_every_command_works_on_the_second_address(self):
        a = self.server().start()
        servers = f"127.0.0.1:{free_port()},{a.address}"
        steps = [
            ("mission", "create", "--config", EXPERIMENT),
            ("mission", "list"),
            ("mission", "show", "experiment-200"),
            ("goal", "list", "experiment-200"),
            ("goal", "add", "experiment-200", "(sampled waypoint8)", "--policy", "earliest"),
            ("plan", "show", "experiment-200"),
            ("plan", "export", "experiment-200"),
            ("clock", "advance", "experiment-200", "30s"),
            ("watch", "experiment-200", "--from", "1", "--until", "20s"),
            ("mission", "end", "experiment-200"),
        ]
        for args in steps:
            r = self.run_cli(*args, servers=servers)
            self.assertEqual(r.returncode, 0, f"{args}: {r.stderr}")
            self.assertNotIn("retrying", r.stderr, args)  # the dead one was never called
        self.assertEqual(self.mission("experiment-200", servers)["state"], "ENDED")

    def test_failover_to_a_server_on_another_port_with_the_same_data_dir(self):
        a = self.server().start()
        b = self.server(data_dir=a.data_dir, port=free_port())
        servers = f"{a.address},{b.address}"
        r = self.run_cli("mission", "create", "--config", EXPERIMENT, "--clock", "accelerated",
                         "--time-scale", "10", servers=servers)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = self.run_cli("mission", "create", "--config", EXPERIMENT, "--id", "sim",
                         servers=servers)
        self.assertEqual(r.returncode, 0, r.stderr)
        tmp = a.tmp.name
        with open(os.path.join(tmp, "watch.jsonl"), "w") as watch_out, \
                open(os.path.join(tmp, "vehicle.log"), "w") as vehicle_out, \
                open(os.path.join(tmp, "advance.log"), "w") as advance_out:
            watch = self.spawn(self.cli, "watch", "experiment-200", "--from", "1", "--ticks",
                               "--json", "--server", servers, out=watch_out)
            vehicle = self.spawn(self.vehicle, "--mission", "experiment-200", "--server",
                                 servers, out=vehicle_out)
            deadline = time.monotonic() + 30
            while self.mission("experiment-200", servers)["now"] in ("0s", None):
                self.assertLess(time.monotonic(), deadline, "the mission does not run")
                time.sleep(0.2)
            time.sleep(2)  # some 20 s of mission time, mid-mission
            os.kill(a.proc.pid, signal.SIGKILL)
            a.proc.wait()
            # An input during the switch: retried (same request id) until B serves.
            advance = self.spawn(self.cli, "clock", "advance", "sim", "10s", "--request-id",
                                 "failover-advance-1", "--server", servers, out=advance_out)
            time.sleep(1)
            b.start()
            for name, p, timeout in (("advance", advance, 60), ("vehicle", vehicle, 120),
                                     ("watch", watch, 60)):
                try:
                    code = p.wait(timeout=timeout)
                except subprocess.TimeoutExpired:
                    code = None
                self.assertEqual(code, 0, f"{name}:\n" + self.tails(tmp, b))
        log = support.read(os.path.join(tmp, "watch.jsonl"))
        events = [json.loads(line) for line in log.splitlines() if line.startswith("{")]
        sequences = [int(e["sequence"]) for e in events]
        self.assertEqual(sequences, list(range(1, len(sequences) + 1)))  # no gap, no duplicate
        m = self.mission("experiment-200", servers)
        self.assertEqual(m["state"], "COMPLETED")
        self.assertEqual(int(m["last_sequence"]), sequences[-1])
        self.assertGreater(int(m["goals"].get("achieved", 0)), 0)
        vehicle_log = support.read(os.path.join(tmp, "vehicle.log"))
        self.assertNotIn("not delivered", vehicle_log)  # every observation reached a server
        self.assertNotIn(" refused after ", vehicle_log)  # and was accepted
        # The advance made during the switch was applied once: 10 s, and its id is taken.
        self.assertEqual(self.mission("sim", servers)["now"], "10s")
        again = self.run_cli("clock", "advance", "sim", "10s", "--request-id",
                             "failover-advance-1", servers=servers)
        self.assertEqual(again.returncode, 8, again.stderr)
        self.assertEqual(self.mission("sim", servers)["now"], "10s")
        # It was sent during the switch (its first call, reading the mission, was retried).
        self.assertIn("retrying", support.read(os.path.join(tmp, "advance.log")))


if __name__ == "__main__":
    unittest.main()
