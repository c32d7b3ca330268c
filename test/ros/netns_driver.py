"""A client run inside a network namespace by test_two_hosts: waits until the planner
hears a live arm, sends one ExecutePlan goal and prints, one line each and flushed:
``step K`` per feedback, ``result {json}`` at the end, then ``arm WORD`` (the arm's own
last state as received here).

    python netns_driver.py NAMESPACE GOAL TIMEOUT
"""
from __future__ import annotations

import json
import sys
import time


def main(ns: str, goal: str, timeout: float) -> int:
    from robot_pip_planner_interfaces.action import ExecutePlan
    from robot_pip_planner_interfaces.msg import ArmState
    from robot_pip_planner_interfaces.srv import PlanPath
    from ros_support import RosClient, wait_future, wait_planner_follows

    from robot_pip_planner.ros.action_client import SafeActionClient
    from robot_pip_planner.ros.qos import STATE_QOS

    ros = RosClient("netns_driver")
    states: list = []
    ros.node.create_subscription(ArmState, f"{ns}/arm/state", states.append, STATE_QOS)
    plan = ros._client(PlanPath, f"{ns}/robot_pip_planner/plan")
    if not plan.wait_for_service(timeout_sec=timeout):
        print("error no plan service", flush=True)
        return 1
    wait_planner_follows(plan, lambda: None, timeout)
    action = SafeActionClient(ros.node, ExecutePlan, f"{ns}/robot_pip_planner/execute")
    if not action.wait_for_server(timeout_sec=timeout):
        print("error no action server", flush=True)
        return 1
    handle = wait_future(action.send_goal_async(
        ExecutePlan.Goal(goal=goal),
        feedback_callback=lambda m: print(f"step {m.feedback.step}", flush=True)), timeout)
    answer = wait_future(handle.get_result_async(), timeout)
    result = answer.result
    print("result " + json.dumps({"status": answer.status, "success": result.success,
                                  "message": result.message, "final_state": result.final_state}),
          flush=True)
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and (not states or states[-1].word != result.final_state):
        time.sleep(0.05)
    print(f"arm {states[-1].word if states else ''}", flush=True)
    ros.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1], sys.argv[2], float(sys.argv[3])))
