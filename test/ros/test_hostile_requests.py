"""Hostile requests to the planner node: huge and malformed strings, numbers of thousands
of digits, requests before any arm reported, a second goal while one runs.  Every
answer is ``success: false`` with a short message, and both nodes keep serving."""
from __future__ import annotations

import random

import pytest

from robot_pip_planner.text import EXCERPT_CHARS, MESSAGE_CHARS
from ros_support import Execution, first_execution, plan_request

HUGE = 100_000


def _longest_quote(message: str, text: str) -> int:
    """Length of the longest piece of ``text`` that ``message`` contains."""
    best = 0
    for i in range(len(message)):
        lo, hi = best, len(message) - i
        while lo < hi:  # binary search on the length of a match starting at i
            mid = (lo + hi + 1) // 2
            if message[i:i + mid] in text:
                lo = mid
            else:
                hi = mid - 1
        best = max(best, lo)
    return best


def _get_pip(ros, pair, root: str):
    from robot_pip_planner_interfaces.srv import GetPip

    return ros.call(GetPip, pair.planner_name("get_pip"), GetPip.Request(root=root))


@pytest.mark.parametrize("root", ["9" * 5000, "{" + "9" * 5000 + "}", "1," * 3000 + "1",
                                  "{" + "1" * 90 + "}"])
def test_numbers_of_thousands_of_digits_answer_success_false(ros, strip_pair, root):
    """Audit item 1: such a GetPip root ended the planner."""
    pip = _get_pip(ros, strip_pair, root)
    assert not pip.success and pip.message, pip.message
    planned = plan_request(ros, strip_pair, root)
    assert not planned.success and planned.message
    assert "internal error" not in pip.message + planned.message
    strip_pair.check_alive()
    assert _get_pip(ros, strip_pair, "home").success


@pytest.mark.parametrize("field", ["start", "goal", "metric", "root", "execute"])
def test_a_100_kB_input_gives_a_short_message(ros, strip_pair, field):
    """Audit item 8: a 100 kB goal gave a 150 kB error."""
    rng = random.Random(field)
    text = "".join(rng.choice("ENS{},0123456789 ") for _ in range(HUGE))
    if field == "root":
        message = _get_pip(ros, strip_pair, text).message
    elif field == "execute":
        message = Execution(ros, strip_pair, text).result()[1].message
    else:
        request = {"start": "", "goal": "home", "metric": ""} | {field: text}
        response = plan_request(ros, strip_pair, **request)
        assert not response.success
        message = response.message
    assert "too long" in message, message
    assert len(message) <= MESSAGE_CHARS
    assert _longest_quote(message, text) <= EXCERPT_CHARS
    strip_pair.check_alive()


def test_plan_before_any_arm_says_the_start_is_assumed(ros, node_processes):
    """Audit item 9: a planner with no arm planned from home and did not say so."""
    from robot_pip_planner_interfaces.srv import PlanPath

    planner = node_processes("planner_node", "--ros-args", "-r", "__ns:=/alone",
                             "-p", "initial_state:='{2,5}'")
    response = ros.call(PlanPath, "/alone/robot_pip_planner/plan",
                        PlanPath.Request(goal="home"), timeout=5, attempts=6)
    assert response.success, planner.output()
    assert response.start == "ENEESEEEE"
    assert "start ENEESEEEE assumed: no state from the arm on /alone/arm/state yet" in response.message
    given = ros.call(PlanPath, "/alone/robot_pip_planner/plan",
                     PlanPath.Request(start="home", goal="{2,5}"))
    assert given.success and "assumed" not in given.message


def test_a_goal_with_no_arm_alive_fails_at_once_with_the_reason(ros, node_processes):
    from action_msgs.msg import GoalStatus
    from ros_support import Pair

    planner = node_processes("planner_node", "--ros-args", "-r", "__ns:=/armless")
    pair = Pair("/armless", planner, planner)
    # a goal without an arm changes nothing: it may be sent again
    status, result = first_execution(ros, pair, "{2,5}").result(timeout=5)
    assert status == GoalStatus.STATUS_ABORTED and not result.success
    assert result.message == "no arm is alive on /armless/arm/state"
