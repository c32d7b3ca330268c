"""A hostile publisher, run as a process of its own: floods a command topic with
``MoveCommand`` messages the arm rejects, as fast as one Python thread can publish them.

    python flood_publisher.py TOPIC [TOPIC ...] --seconds S [--commanders K] [--wait-subscribers N]

It waits until every topic has ``--wait-subscribers`` subscribers (the arm), prints
``flooding``, then publishes round-robin over the topics for ``--seconds`` seconds,
cycling through ``--commanders`` commander names and four kinds of rejected command
(a wrong expected state, an illegal move, a non-finite duration, no moves), each with
a fresh sequence number, and prints ``published N commands in S s: R/s``.  One message
object per kind is reused (its ``commander`` and ``sequence`` set before each publish):
building a message costs more than publishing it.
"""
from __future__ import annotations

import argparse
import itertools
import math
import time


def rejected_commands():
    """The four kinds of command the arm rejects in any state of a strip arm of 9 links."""
    from robot_pip_planner_interfaces.msg import Move, MoveCommand

    wrong_state = MoveCommand(expected_state="SSSSSSSSS", moves=[Move(links=[9], from_directions="E",
                                                                       to_directions="N")], duration=0.1)
    illegal = MoveCommand(expected_state="", moves=[Move(links=[1, 2], from_directions="EE",
                                                        to_directions="SS")], duration=0.1)
    not_finite = MoveCommand(expected_state="EEEEEEEEE", moves=[Move(links=[9], from_directions="E",
                                                                     to_directions="N")], duration=math.nan)
    no_moves = MoveCommand(expected_state="", moves=[], duration=0.0)
    return [wrong_state, illegal, not_finite, no_moves]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("topics", nargs="+")
    ap.add_argument("--seconds", type=float, required=True)
    ap.add_argument("--commanders", type=int, default=50)
    ap.add_argument("--wait-subscribers", type=int, default=1)
    args = ap.parse_args()
    import rclpy
    from robot_pip_planner_interfaces.msg import MoveCommand

    from robot_pip_planner.ros.qos import COMMAND_QOS

    rclpy.init()
    node = rclpy.create_node("flood_publisher")
    pubs = [node.create_publisher(MoveCommand, topic, COMMAND_QOS) for topic in args.topics]
    deadline = time.monotonic() + 30.0
    while any(p.get_subscription_count() < args.wait_subscribers for p in pubs) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)  # let the subscribers' readers match ours
    names = [f"/flood/commander_{k}" for k in range(args.commanders)]
    kinds = rejected_commands()
    print("flooding", flush=True)
    sent, t0 = 0, time.monotonic()
    end = t0 + args.seconds
    cycle = zip(itertools.cycle(pubs), itertools.cycle(names), itertools.cycle(kinds), strict=False)
    while True:
        for pub, name, msg in itertools.islice(cycle, 1000):
            sent += 1
            msg.commander, msg.sequence = name, sent
            pub.publish(msg)
        if time.monotonic() >= end:
            break
    took = time.monotonic() - t0
    print(f"published {sent} commands in {took:.1f} s: {sent / took:.0f}/s", flush=True)
    node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
