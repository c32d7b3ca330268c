"""Two hosts: the planner and the arm in two network namespaces joined by a veth pair,
with default DDS discovery (multicast on the link).  The link goes down for 8 s in the
middle of an execution; the goal still succeeds and the arm ends at the goal.

The namespaces, the link and its addresses (10.231.x.1/2) are made by the test, as
root, and removed after it; nothing inside them can reach any other address.  Without
the rights to make namespaces the test is skipped with the reason.  Fast DDS is kept to
UDP (its shared-memory transport would bypass the link between namespaces of one
machine), and the planner waits up to ``arm_lost_timeout`` = 30 s for an arm it lost.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from ros_support import BIN_DIR, wait_until

from robot_pip_planner.models.arms import make_arm

ARM = make_arm("strip", links=9)
GOAL = "{1,4,7,9}"
OUTAGE = 8.0
NS = "/two_hosts"


def _ip(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(["ip", *args], capture_output=True, text=True, timeout=10)


class Link:
    """Two network namespaces A and B joined by a veth pair (10.231.N.1 - 10.231.N.2)."""

    def __init__(self) -> None:
        tag = os.getpid() % 10000
        self.a, self.b = f"pipA{tag}", f"pipB{tag}"
        self.veth_a, self.veth_b = f"pipva{tag}", f"pipvb{tag}"
        net = f"10.231.{tag % 250}"
        self.made: list[str] = []
        steps = [
            ("netns", "add", self.a), ("netns", "add", self.b),
            ("link", "add", self.veth_a, "type", "veth", "peer", "name", self.veth_b),
            ("link", "set", self.veth_a, "netns", self.a), ("link", "set", self.veth_b, "netns", self.b),
            ("-n", self.a, "addr", "add", f"{net}.1/24", "dev", self.veth_a),
            ("-n", self.b, "addr", "add", f"{net}.2/24", "dev", self.veth_b),
        ]
        for ns, dev in ((self.a, self.veth_a), (self.b, self.veth_b)):
            steps += [("-n", ns, "link", "set", "lo", "up"), ("-n", ns, "link", "set", dev, "up"),
                      # DDS discovery is multicast: route it onto the link, nothing else
                      ("-n", ns, "route", "add", "224.0.0.0/4", "dev", dev)]
        for step in steps:
            done = _ip(*step)
            if done.returncode != 0:
                self.remove()
                raise RuntimeError(f"ip {' '.join(step)}: {done.stderr.strip()}")
            if step[:2] == ("netns", "add"):
                self.made.append(step[2])

    def set(self, up: bool) -> None:
        done = _ip("-n", self.a, "link", "set", self.veth_a, "up" if up else "down")
        assert done.returncode == 0, done.stderr

    def remove(self) -> None:
        for ns in self.made:  # deleting a namespace deletes its end of the veth pair
            _ip("netns", "del", ns)
        self.made.clear()


@pytest.fixture
def link():
    if os.geteuid() != 0:
        pytest.skip("network namespaces need root")
    try:
        made = Link()
    except (RuntimeError, FileNotFoundError, subprocess.TimeoutExpired) as exc:
        pytest.skip(f"cannot make network namespaces: {exc}")
    yield made
    made.remove()


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SUBNET"  # the default: discovery on the link
    env["FASTDDS_BUILTIN_TRANSPORTS"] = "UDPv4"
    env["PYTHONPATH"] = os.pathsep.join([str(Path(__file__).resolve().parents[1]),
                                         env.get("PYTHONPATH", "")])
    return env


def test_a_link_down_for_8_s_mid_execution(link, node_processes, tmp_path):
    env = _env()
    args = ["--ros-args", "-r", f"__ns:={NS}"]
    arm = node_processes(["ip", "netns", "exec", link.b, str(BIN_DIR / "sim_arm_node")], *args,
                         env=env)
    planner = node_processes(["ip", "netns", "exec", link.a, str(BIN_DIR / "planner_node")], *args,
                             "-p", "move_duration:=1.0", "-p", "arm_lost_timeout:=30.0",
                             "-p", "step_timeout:=30.0", env=env)
    driver = node_processes(["ip", "netns", "exec", link.a, sys.executable,
                             str(Path(__file__).with_name("netns_driver.py"))], NS, GOAL, "90",
                            env=env)

    def logs() -> str:
        return (f"--- planner ---\n{planner.output()}\n--- arm ---\n{arm.output()}\n"
                f"--- driver ---\n{driver.output()}")

    def lines(prefix: str) -> list[str]:
        return [line for line in driver.output().splitlines() if line.startswith(prefix)]

    wait_until(lambda: "step 2" in driver.output() or not driver.alive(), 60,
               what=f"two steps\n{logs()}")
    assert driver.alive(), logs()
    link.set(up=False)
    time.sleep(OUTAGE)
    link.set(up=True)
    wait_until(lambda: lines("arm ") or not driver.alive(), 90, what=f"the result\n{logs()}")
    result = json.loads(lines("result ")[0][len("result "):])
    assert result["success"], logs()
    assert result["final_state"] == ARM.parse_state(GOAL)
    assert lines("arm ")[0] == f"arm {ARM.parse_state(GOAL)}", logs()
    # The link really carried the traffic: the planner lost the arm while it was down.
    assert f"the arm on {NS}/arm/state is not alive" in planner.output(), logs()
    assert arm.alive() and planner.alive()
