#!/usr/bin/env python3
"""A vehicle bridge for sextantd in Python, over sextant_client (clients/python).

It follows a mission's event stream, "runs" every action dispatched to it, and reports back:
the start at the decision's `at`, the end at `at` + the duration it draws (--durations: exactly
the planned one, or uniformly within the decision's [min_duration, max_duration], from --seed).
Ends are stamped with their true times and reported as soon as they fall before the next round,
so that the server applies them on time (docs/bridge-guide.md). With --advance it also drives a
SIMULATED mission's clock, one tick period per round. It stops when the mission completes,
prints the goals and any refused observation, and exits 1 unless every goal was achieved and
no observation was refused (2: an error, e.g. a refused call or missing tokens).

    # the paper's 12-hour mission on a simulated clock, with the 11:30 goal of the paper
    examples/python/bridge.py --create --advance --add-goal 11:30 "(sampled vent1)"
    # the bridge of a mission that runs on its own clock (e.g. sextantd --mission FILE)
    SEXTANT_TOKEN_FILE=vehicle.token examples/python/bridge.py --mission auv-12h
    # a server with tokens: reports need the vehicle's, --create/--advance/--add-goal an
    # operator's (a token has one role)
    examples/python/bridge.py --token-file vehicle.token --operator-token-file operator.token \
        --create --advance

Connection settings are the CLI's (SEXTANT_SERVER, SEXTANT_TOKEN_FILE, SEXTANT_CA_CERT, ...).
Run as above, it needs a Python that can import sextant_client: the `python3` on PATH if it
can (an activated venv, PYTHONPATH); else it runs itself again with ~/sextant-venv/bin/python
(the venv of clients/python/README.md) or with Debian's /usr/bin/python3 and this source
tree's CMake build (build/clients/python/site), the first that imports it; else it says how
to install it.
"""

from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
from datetime import timedelta
from pathlib import Path
from typing import Callable, Dict, List, NoReturn, Optional, Set, Tuple

REPO = Path(__file__).resolve().parents[2]
PAPER_MISSION = REPO / "examples" / "auv" / "mission-12h.textproto"
_REEXEC = "SEXTANT_BRIDGE_REEXEC"  # set in the environment of the run started by _reexec()


def _reexec(error: ImportError) -> None:
    """`import sextant_client` failed with this Python (e.g. a pyenv or conda `python3` first on
    PATH, which has neither Debian's grpcio nor the package): runs this script again with the
    first Python that imports it, or exits 2 saying how to install it."""
    candidates: List[Tuple[str, Optional[Path]]] = [
        (str(Path.home() / "sextant-venv" / "bin" / "python"), None),
        ("/usr/bin/python3", REPO / "build" / "clients" / "python" / "site"),
    ]
    if not os.environ.get(_REEXEC):
        for python, site in candidates:
            if not os.access(python, os.X_OK) or (site is not None and not site.is_dir()):
                continue
            env = dict(os.environ, **{_REEXEC: "1"})
            if site is not None:
                env["PYTHONPATH"] = os.pathsep.join(
                    p for p in (str(site), env.get("PYTHONPATH", "")) if p)
            probe = subprocess.run([python, "-c", "import sextant_client"], env=env,
                                   capture_output=True)
            if probe.returncode == 0:
                os.execve(python, [python, str(Path(__file__).resolve()), *sys.argv[1:]], env)
    print(f"bridge.py: {sys.executable} cannot import sextant_client ({error}). Install it "
          "into a venv (clients/python/README.md):\n"
          "  /usr/bin/python3 -m venv --system-site-packages ~/sextant-venv\n"
          "  ~/sextant-venv/bin/pip install --no-build-isolation clients/python\n"
          "or build this tree (scripts/build.sh: build/clients/python/site), or run it with a "
          "Python that has it (~/sextant-venv/bin/python examples/python/bridge.py ...)",
          file=sys.stderr)
    sys.exit(2)


try:
    import sextant_client
    from sextant_client import (Client, DecisionAction, Happening, MissionState, StepKind,
                                StepStatus)
except ImportError as e:  # noqa: F841 - handed on
    _reexec(e)
    raise  # not reached: _reexec runs the script again or exits

_OVER = (MissionState.COMPLETED, MissionState.ENDED)
#: Client.report_started / report_ended.
ReportCall = Callable[[sextant_client.Mission, int, timedelta], sextant_client.Receipt]


def fail(message: str) -> NoReturn:
    """Exits 2 with `message` (an error: nothing to do with the mission's outcome)."""
    print(f"bridge.py: {message}", file=sys.stderr)
    sys.exit(2)


def _need(value: Optional[timedelta], what: str) -> timedelta:
    if value is None:
        fail(f"the server's answer has no {what}")
    return value


def connect(a: argparse.Namespace) -> Tuple[Client, Client]:
    """The vehicle's client (reports) and the operator's (create, advance, add goals): the same
    one without tokens; two when the operator's token is given. Exits 2 when tokens are in use
    and the operator calls would have none of their own: nothing has been created then."""
    vehicle = sextant_client.connect(a.server, token_file=a.token_file)
    operator_token = a.operator_token_file or os.environ.get("SEXTANT_OPERATOR_TOKEN_FILE")
    if operator_token:
        return vehicle, sextant_client.connect(a.server, token_file=operator_token)
    settings = vehicle.settings
    operator_calls = [flag for flag, given in (("--create", a.create), ("--advance", a.advance),
                                               ("--add-goal", a.add_goal)) if given]
    if operator_calls and settings is not None and (settings.token or settings.token_file):
        vehicle.close()
        fail(f"{' and '.join(operator_calls)} need the role operator and reports the "
             "role vehicle, and a token has one role: give the operator's token file too, "
             "--operator-token-file FILE (or SEXTANT_OPERATOR_TOKEN_FILE), with the vehicle's "
             "in --token-file (or SEXTANT_TOKEN_FILE / SEXTANT_TOKEN). Nothing was created.")
    return vehicle, vehicle


def main() -> int:
    p = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    p.add_argument("--server", help="host:port of sextantd (default: $SEXTANT_SERVER)")
    p.add_argument("--token-file", help="the vehicle's token, for the reports (default: "
                   "$SEXTANT_TOKEN_FILE or $SEXTANT_TOKEN)")
    p.add_argument("--operator-token-file", help="an operator's token, for --create, --advance "
                   "and --add-goal on a server with tokens (default: "
                   "$SEXTANT_OPERATOR_TOKEN_FILE)")
    p.add_argument("--mission", help="the id of the mission to attach to")
    p.add_argument("--create", nargs="?", const=str(PAPER_MISSION), metavar="CONFIG",
                   help="create the mission from CONFIG (default: the paper's mission-12h)")
    p.add_argument("--advance", action="store_true",
                   help="drive the clock: create the mission SIMULATED and advance it a tick "
                        "period per round")
    p.add_argument("--durations", choices=["exact", "uniform"], default="exact")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--add-goal", nargs=2, action="append", default=[],
                   metavar=("TIME", "LITERAL"), help="add an earliest goal at TIME, e.g. "
                   "11:30 '(sampled vent1)' (repeatable)")
    p.add_argument("--until", default="1d", help="give up past this mission time (default 1d)")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args()
    if not a.create and not a.mission:
        p.error("give --mission ID or --create [CONFIG]")
    quiet: bool = a.quiet

    def say(text: str) -> None:
        if not quiet:
            print(text)

    rng = random.Random(a.seed)

    client, operator = connect(a)
    if a.create:
        clock = "simulated" if a.advance else None
        mission = operator.create_mission_from_files(a.create, mission_id=a.mission, clock=clock)
    else:
        mission = client.get_mission(a.mission)
    say(f"mission {mission.id}: {mission.state}, now {mission.format_time(mission.now)}")
    tick = _need(mission.tick_period, "tick_period")
    resolution = _need(mission.time_resolution, "time_resolution")
    until = mission.time(a.until)
    new_goals = sorted((mission.time(t), literal) for t, literal in a.add_goal)

    running: Dict[int, Tuple[str, timedelta]] = {}  # step -> (label, end): actions under way
    done: Set[int] = set()  # steps ended (a replayed dispatch is ignored)
    refused: List[sextant_client.ObservationApplied] = []  # observation events, ok = false
    first = 1               # a new mission: every event from the first
    if not a.create:  # attached: what is under way is in the plan, the rest comes as events
        first = mission.last_sequence + 1
        for step in client.get_plan(mission).steps:
            if step.kind == StepKind.ACTION and step.status == StepStatus.STARTED:
                # As planned: its draw is lost.
                running[step.id] = (step.label, _need(step.started_at, "started_at")
                                    + (step.min_duration or timedelta(0)))
            elif step.status in (StepStatus.FINISHED, StepStatus.STEP_FAILED):
                done.add(step.id)
    target, seen = mission.last_sequence, first - 1  # advance once `target` is handled
    watch = client.watch(mission, from_sequence=first)
    while True:
        if a.advance and seen >= target and mission.state not in _OVER:
            if mission.now is not None and mission.now >= until:
                say(f"giving up at {mission.format_time(mission.now)}")
                break
            try:
                mission = operator.advance_clock(mission, tick)
            except sextant_client.FailedPrecondition:
                # The last end reported completed the mission meanwhile (its final step can
                # end at the very close): nothing more to advance, the stream says the rest.
                mission = client.get_mission(mission)
                if mission.state not in _OVER:
                    raise
            target = mission.last_sequence
        event = next(watch, None)
        if event is None:  # the stream ended: the mission completed or ended
            break
        seen, now = event.sequence, _need(event.now, "event time")
        d = event.decision
        if d and d.action == DecisionAction.DISPATCH and d.max_duration and d.step not in done:
            at = _need(d.at, "dispatch time")
            if d.happening != Happening.END and d.step not in running:
                lo, hi = d.min_duration or timedelta(0), d.max_duration
                length = lo if a.durations == "exact" else lo + (hi - lo) * rng.random()
                length = round(length / resolution) * resolution  # the mission's resolution
                running[d.step] = (d.label, at + length)
                report(client.report_started, mission, d.step, at)
                say(f"{mission.format_time(at)} start {d.label} for "
                    f"{sextant_client.format_duration(length)}")
            elif d.happening == Happening.END and d.step in running:
                running[d.step] = (running[d.step][0], at)  # the executive ends it: stop now
        elif event.observation and not event.observation.ok:
            refused.append(event.observation)
            say(f"{mission.format_time(now)} REFUSED observation: {event.observation.error}")
        elif event.overdue:
            say(f"{mission.format_time(now)} OVERDUE {event.overdue.label}")
        elif event.state:
            say(f"{mission.format_time(now)} mission {event.state.state}: {event.state.reason}")
        # Every end before the next round, in time order, with its true time.
        for step_id, (label, end) in sorted(running.items(), key=lambda kv: kv[1][1]):
            if end < now + tick:
                report(client.report_ended, mission, step_id, end)
                del running[step_id]
                done.add(step_id)
                say(f"{mission.format_time(end)} ended {label}")
        while new_goals and new_goals[0][0] <= now:
            _, literal = new_goals.pop(0)
            try:
                g = operator.add_goal(mission, literal, policy="earliest")
                say(f"{mission.format_time(now)} goal {g.id} {literal}: {g.status}")
            except sextant_client.FailedPrecondition as e:
                say(f"{mission.format_time(now)} goal {literal} refused: {e.details}")
    watch.close()

    goals = client.list_goals(mission)
    for goal in goals:
        say(f"goal {goal.id} {goal.literal}: {goal.status}"
            + (f" ({goal.reason})" if goal.reason else ""))
    achieved = sum(goal.status == sextant_client.GoalStatus.ACHIEVED for goal in goals)
    print(f"{achieved}/{len(goals)} goals achieved, {len(refused)} observations refused")
    return 0 if goals and achieved == len(goals) and not refused and not new_goals else 1


def report(call: ReportCall, mission: sextant_client.Mission, step: int,
           at: timedelta) -> None:
    """A report: the client retries it with the same request id when the link fails, and an
    AlreadyApplied answer then means an earlier attempt was taken: it is done."""
    try:
        call(mission, step, at)
    except sextant_client.AlreadyApplied:
        pass


if __name__ == "__main__":
    try:
        sys.exit(main())
    except sextant_client.SextantError as e:
        fail(str(e))
