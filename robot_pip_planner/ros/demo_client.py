"""The demo's client node: asks the planner for a plan and executes it, spun in a
background thread (what ``robot-pip-planner demo`` drives).

Examples
--------
>>> issubclass(DemoFailed, PipPlannerError)
True
"""
from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from ..errors import PipPlannerError

if TYPE_CHECKING:  # rclpy is imported when a client starts
    from rclpy.task import Future

__all__ = ["DemoClient", "DemoFailed"]


def start_assumed(message: str) -> bool:
    """Whether a ``~/plan`` message says its start is not a live arm's report.

    >>> start_assumed("19 moves in 10 steps, 10 s (steps); start EEEEEEEEE assumed: no state yet")
    True
    """
    return " assumed: " in message or " stale: " in message


class DemoFailed(PipPlannerError):
    """The demo cannot go on: a node died, refused, or did not answer in time."""


class DemoClient:
    """An rclpy node of the demo, spun in a background thread."""

    def __init__(self, ns: str) -> None:
        from robot_pip_planner_interfaces.action import ExecutePlan
        from robot_pip_planner_interfaces.srv import PlanPath

        from .action_client import SafeActionClient
        from .runtime import BackgroundNode

        self.ros = BackgroundNode("pip_demo", namespace=ns, threads=2)
        self.node = self.ros.node
        self.plan_client = self.node.create_client(PlanPath, "robot_pip_planner/plan")
        self.action = SafeActionClient(self.node, ExecutePlan, "robot_pip_planner/execute")

    def close(self) -> None:
        self.ros.close()

    @staticmethod
    def _wait(future: Future, seconds: float, what: str, check: Callable[[], None]) -> Any:
        """``future``'s result (a response: the message classes are untyped), or a
        :class:`TimeoutError` naming ``what`` after ``seconds``; ``check()`` meanwhile."""
        done = threading.Event()
        future.add_done_callback(lambda _f: done.set())
        end = time.monotonic() + seconds
        while not done.wait(0.1):
            check()
            if time.monotonic() > end:
                raise TimeoutError(what)
        return future.result()

    def plan(self, goal: str, metric: str, deadline: float, check: Callable[[], None]) -> Any:
        """The planner's PlanPath response for ``goal`` from the arm's state."""
        from robot_pip_planner_interfaces.srv import PlanPath

        while not self.plan_client.wait_for_service(timeout_sec=0.2):
            check()
            if time.monotonic() > deadline:
                raise DemoFailed("the planner's plan service did not appear")
        # A server we can see may not see us yet, and then its answer is lost: retry; and
        # until the planner hears the arm, its plan starts from an assumed state: retry.
        while True:
            try:
                response = self._wait(self.plan_client.call_async(
                    PlanPath.Request(goal=goal, metric=metric)), 2.0, "plan", check)
            except TimeoutError:
                response = None
            if response is not None and (not response.success or not start_assumed(response.message)):
                return response
            if time.monotonic() > deadline:
                if response is None:
                    raise DemoFailed("no answer from the planner's plan service") from None
                raise DemoFailed(f"the planner does not hear the arm: {response.message}")
            time.sleep(0.05)

    def execute(self, goal: str, metric: str, on_feedback: Callable[[Any], None], deadline: float,
                check: Callable[[], None]) -> Any:
        """Execute ``goal``: the ExecutePlan result (``on_feedback`` gets each step's feedback)."""
        from robot_pip_planner_interfaces.action import ExecutePlan

        while not self.action.wait_for_server(timeout_sec=0.2):
            check()
            if time.monotonic() > deadline:
                raise DemoFailed("the planner's execute action did not appear")
        try:
            handle = self._wait(
                self.action.send_goal_async(ExecutePlan.Goal(goal=goal, metric=metric),
                                            feedback_callback=lambda m: on_feedback(m.feedback)),
                max(1.0, deadline - time.monotonic()), "goal", check)
            if not handle.accepted:
                raise DemoFailed("the planner rejected the goal")
            return self._wait(handle.get_result_async(), max(1.0, deadline - time.monotonic()),
                              "result", check).result
        except TimeoutError as exc:
            raise DemoFailed(f"timed out waiting for the {exc}") from None
