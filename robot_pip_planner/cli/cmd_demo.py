"""``robot-pip-planner demo``: the planner node and a simulated arm, end to end.

Starts ``sim_arm_node`` and ``planner_node`` as processes in a namespace of their own,
asks the planner for the plan, executes it through the ``~/execute`` action, prints
each step as the arm reports it and a summary, and stops both nodes.  ROS 2 (rclpy
and robot_pip_planner_interfaces) is imported only when the demo runs.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any

from ..models.arms import ARMS
from ..models.base import AnyModel, Feature
from ..text import excerpt
from ..errors import InvalidInputError
from ..outputs import check_new_file, write_new_file
from ..planning.planner import METRICS, check_metric
from .common import add_model_arguments, model_from_args

if TYPE_CHECKING:
    from ..ros.bag_recorder import Recording
    from ..ros.demo_client import DemoClient

__all__ = ["register", "run", "DEFAULT_GOAL"]

#: The paper's example state of the strip arm (its Figure of SR_9).
DEFAULT_GOAL = "{1,4,7,9}"

EXIT_FAILED = 1


#: Where the demo draws its plan unless told otherwise.
DEFAULT_PICTURE = "demo_plan.png"


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("demo", help="run the planner node and a simulated arm and execute a plan")
    add_model_arguments(p)
    p.add_argument("--start", default="home", help="the simulated arm's initial state (default: home)")
    p.add_argument("--goal", default=DEFAULT_GOAL, help=f"goal state (default: {DEFAULT_GOAL})")
    p.add_argument("--metric", default="steps", help=f"what to minimise: {' | '.join(METRICS)} (default: steps)")
    p.add_argument("--move-duration", type=float, default=0.25,
                   help="seconds per move (default: 0.25)")
    p.add_argument("--time-scale", type=float, default=1.0,
                   help="the simulated arm takes duration x time-scale per step (default: 1.0)")
    p.add_argument("--namespace", default=None,
                   help="namespace of the two nodes (default: /pip_demo_<pid>, so that the demo "
                        "never meets another robot)")
    p.add_argument("--timeout", type=float, default=60.0, help="give up after this many seconds (default: 60)")
    p.add_argument("--picture", metavar="FILE", default=None,
                   help=f"draw the plan into FILE (.png, .svg, .pdf or .gif; '' for none; an existing "
                        f"FILE only with --force; default: {DEFAULT_PICTURE}, which each demo replaces)")
    p.add_argument("--force", action="store_true", help="replace an existing --picture file")
    p.add_argument("--record", metavar="DIR", default=None,
                   help="also record the session into a rosbag2 bag (mcap) at DIR (must not exist)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    # Check everything with the core first: bad input fails fast, before any ROS.
    arm = model_from_args(args)
    start = arm.parse_state(args.start)
    goal = arm.parse_state(args.goal)
    check_metric(args.metric)
    if Feature.JOINTS not in arm.features:  # the demo drives a simulated arm with joints
        raise InvalidInputError(f"the demo drives a simulated arm ({', '.join(ARMS)}), not the system "
                                f"{excerpt(arm.name)}")
    if not args.move_duration > 0:
        raise InvalidInputError(f"--move-duration must be positive, got {args.move_duration}")
    if not args.time_scale >= 0:
        raise InvalidInputError(f"--time-scale must not be negative, got {args.time_scale}")
    if args.picture is None:  # the demo's own picture: replaced run after run (never through a symlink)
        args.picture, args.force = DEFAULT_PICTURE, True
    if args.picture:
        from ..draw.style import FIGURE_FORMATS, check_suffix  # matplotlib only for a picture

        check_suffix(args.picture, FIGURE_FORMATS + (".gif",))
        check_new_file(args.picture, force=args.force)
    ns = args.namespace or f"/pip_demo_{os.getpid()}"
    if not ns.startswith("/"):
        ns = "/" + ns
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    # SIGTERM unwinds like Ctrl-C, so that the node processes are always stopped.
    previous = signal.signal(signal.SIGTERM, _interrupt)
    try:
        with tempfile.TemporaryDirectory(prefix="pip_demo_") as logs:
            demo = _Demo(arm, start, goal, args, ns, Path(logs))
            try:
                return demo.run()
            finally:
                demo.close()
    finally:
        signal.signal(signal.SIGTERM, previous)


def _interrupt(_signum: int, _frame: FrameType | None) -> None:
    raise KeyboardInterrupt


def _described(arm: AnyModel, word: str) -> str:
    return arm.describe_state(word)


class _Demo:
    def __init__(self, arm: AnyModel, start: str, goal: str, args: argparse.Namespace, ns: str,
                 logs: Path) -> None:
        self.arm, self.start, self.goal, self.args, self.ns, self.logs = arm, start, goal, args, ns, logs
        self.procs: list[tuple[str, subprocess.Popen[bytes], Path]] = []
        self.client: DemoClient | None = None
        self.recording: Recording | None = None

    # ---------------------------------------------------------------- processes
    def _spawn(self, module: str, *params: str) -> None:
        log = self.logs / f"{module.rsplit('.', 1)[-1]}.log"
        argv = [sys.executable, "-m", module, "--ros-args", "-r", f"__ns:={self.ns}", *params]
        with open(log, "wb") as out:
            proc = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL)
        self.procs.append((module, proc, log))

    def _check_alive(self) -> None:
        from ..ros.demo_client import DemoFailed

        for module, proc, log in self.procs:
            if proc.poll() is not None:
                raise DemoFailed(f"{module} exited with status {proc.returncode}:\n{log.read_text()}")

    def close(self) -> None:
        if self.recording is not None:
            done = self.recording.stop(settle=0.25)
            print(f"recorded {done.message_count} messages in {done.seconds:.1f} s to {done.path}")
        if self.client is not None:
            self.client.close()
        for _module, proc, _log in reversed(self.procs):
            if proc.poll() is None:
                proc.terminate()
        for _module, proc, _log in reversed(self.procs):
            try:
                proc.wait(5)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(5)

    # ---------------------------------------------------------------------- run
    def run(self) -> int:
        from ..ros.demo_client import DemoClient, DemoFailed  # ROS only when the demo runs

        a, arm = self.args, self.arm
        self._start_nodes()
        deadline = time.monotonic() + a.timeout
        try:
            self.client = client = DemoClient(self.ns)
            response = self._plan(client, deadline)
            t0 = time.monotonic()
            result = client.execute(self.goal, a.metric, _feedback_printer(arm, list(response.steps)),
                                    deadline, self._check_alive)
            wall = time.monotonic() - t0
        except DemoFailed as exc:
            print(f"error: {exc}", file=sys.stderr)
            return EXIT_FAILED
        if not result.success:
            print(f"error: execution failed: {result.message}", file=sys.stderr)
            return EXIT_FAILED
        print(f"done: the arm reports {result.final_state} {_described(arm, result.final_state)}; "
              f"{response.num_moves} moves, {len(response.steps)} steps, {response.duration:g} s planned, "
              f"{wall:.2f} s taken ({result.message})")
        if a.picture:
            from ..planning.planner import plan
            from ..draw.render import render_plan  # matplotlib only here

            drawn = plan(arm, self.start, self.goal, a.metric, move_duration=a.move_duration)
            out = write_new_file(a.picture, lambda tmp: render_plan(drawn, tmp), force=a.force)
            print(f"picture of the plan: {out}")
        return 0

    def _start_nodes(self) -> None:
        """The recorder (if asked for: subscribed before the nodes start, so the bag sees
        the whole session), the simulated arm and the planner."""
        a, arm = self.args, self.arm
        if a.record:
            from ..ros.bag_recorder import Recording

            self.recording = Recording(a.record, namespace=self.ns)
        common = ["-p", f"arm:={arm.name}", "-p", f"links:={arm.size}"]
        if a.width is not None:
            common += ["-p", f"width:={a.width}"]
        self._spawn("robot_pip_planner.ros.sim_arm_node", *common,
                    "-p", f"initial_state:='{self.start}'", "-p", f"time_scale:={float(a.time_scale)}")
        self._spawn("robot_pip_planner.ros.planner_node", *common,
                    "-p", f"move_duration:={float(a.move_duration)}")
        print(f"demo: {arm.name} arm, {arm.size} links; nodes {self.ns}/sim_arm and "
              f"{self.ns}/robot_pip_planner")

    def _plan(self, client: DemoClient, deadline: float) -> Any:
        """Ask the planner for the plan (its PlanPath response: the interface's messages
        are untyped), print it, and wait for the recorder."""
        from ..ros.demo_client import DemoFailed

        arm = self.arm
        response = client.plan(self.goal, self.args.metric, deadline, self._check_alive)
        if not response.success:
            raise DemoFailed(f"the planner refused: {response.message}")
        print(f"plan ({response.metric}): {response.start} {_described(arm, response.start)} -> "
              f"{response.goal} {_described(arm, response.goal)}: {response.num_moves} moves in "
              f"{len(response.steps)} steps, {response.duration:g} s")
        if self.recording is not None and not self.recording.wait_for_publishers(
                max(0.0, deadline - time.monotonic())):
            raise DemoFailed(f"the recorder did not connect to every topic: {self.recording.matched()}")
        return response


def _feedback_printer(arm: AnyModel, planned: Sequence[Any]) -> Callable[[Any], None]:
    """The action's feedback callback: one line per step the arm reports (``planned``:
    the plan's PlanStep messages; they and the feedback are untyped interface messages)."""
    def on_feedback(fb: Any) -> None:
        moves = ""
        if fb.num_steps == len(planned) and 1 <= fb.step <= len(planned) \
                and planned[fb.step - 1].state == fb.state:
            moves = "  " + "; ".join(
                f"links {','.join(map(str, m.links))} {m.from_directions}->{m.to_directions}"
                for m in planned[fb.step - 1].moves)
        width = len(str(fb.num_steps))
        print(f"step {fb.step:>{width}}/{fb.num_steps}  {fb.state}  "
              f"{_described(arm, fb.state):<12}{moves}", flush=True)

    return on_feedback
