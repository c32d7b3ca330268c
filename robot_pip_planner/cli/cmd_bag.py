"""``robot-pip-planner bag``: record, inspect and replay rosbag2 bags of a session.

``bag record OUTPUT``  record the package's topics (or ``--topics``) into a bag
``bag info BAG``       topics, types, counts and duration, like ``ros2 bag info``
``bag replay BAG``     send the recorded move commands into a live (or started) arm

The bags are standard rosbag2 bags (metadata version 9), written with ``rosbags``; rclpy
is imported only by ``record`` and ``replay``.  On a terminal, ``record`` and ``replay``
keep a progress line on stderr (messages recorded; commands sent); ``--quiet`` turns it off.
"""
from __future__ import annotations

import argparse
import datetime
import signal
import sys
import threading
import time
from collections.abc import Iterable
from typing import TYPE_CHECKING

from ..errors import InvalidInputError
from .common import print_json
from .progress import Progress, add_quiet_argument, progress_for

if TYPE_CHECKING:
    from rosbags.interfaces import Qos

    from ..ros.bag_recorder import Recording

__all__ = ["register"]

#: Seconds between looks at the recording while it runs.
POLL = 0.05
#: Slowest and fastest ``bag replay --rate``.
MIN_RATE, MAX_RATE = 1e-3, 1e3
#: Longest ``bag replay --arm-wait`` and ``bag record --duration``, in seconds.
MAX_ARM_WAIT = 3600.0
MAX_DURATION = 7 * 24 * 3600.0
#: Largest ``bag replay --max-gap``, in seconds (the default is the replay's
#: ``DEFAULT_MAX_GAP``, 10 s).
MAX_GAP_LIMIT = 3600.0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = sub.add_parser("bag", help="record, inspect and replay rosbag2 bags of the planner and the arm")
    bag = p.add_subparsers(dest="bag_command", required=True, metavar="{record,info,replay}",
                           parser_class=type(p))

    rec = bag.add_parser("record", help="record topics into a bag (Ctrl-C or --duration stops)")
    rec.add_argument("output", metavar="OUTPUT", help="the bag directory to create (must not exist)")
    rec.add_argument("--topics", nargs="+", metavar="TOPIC", default=None,
                     help="topics to record; relative names are taken in --namespace (default: "
                          "arm/move_command arm/state arm/command_status joint_states "
                          "robot_pip_planner/state arm/markers)")
    rec.add_argument("--namespace", default="", help="namespace of the planner and arm (default: none)")
    rec.add_argument("--duration", type=float, default=None, metavar="S",
                     help=f"stop after S seconds, at most {MAX_DURATION:g} (default: at Ctrl-C)")
    rec.add_argument("--storage", choices=("mcap", "sqlite3"), default="mcap",
                     help="storage of the bag (default: mcap)")
    add_quiet_argument(rec)
    rec.set_defaults(func=run_record)

    info = bag.add_parser("info", help="print a bag's topics, types, message counts and duration")
    info.add_argument("bag", metavar="BAG", help="a bag directory")
    info.add_argument("--json", action="store_true", help="print one JSON object")
    info.set_defaults(func=run_info)

    rep = bag.add_parser("replay", help="replay a bag's move commands into a live simulated arm")
    rep.add_argument("bag", metavar="BAG", help="a bag directory")
    rep.add_argument("--rate", type=float, default=1.0, metavar="R",
                     help=f"replay R times as fast as recorded, {MIN_RATE:g}..{MAX_RATE:g} (default: 1)")
    rep.add_argument("--check", action="store_true",
                     help="compare every state of the live arm with the recorded ones; exit 1 at "
                          "the first divergence")
    rep.add_argument("--namespace", default=None,
                     help="replay into this namespace (default: the recorded one)")
    rep.add_argument("--arm-wait", type=float, default=None, metavar="S",
                     help="seconds to look for a running arm before starting a simulated one "
                          f"(default: 3; at most {MAX_ARM_WAIT:g})")
    rep.add_argument("--max-gap", type=float, default=None, metavar="S",
                     help="cut every longer pause between two commands (after --rate) to S seconds "
                          f"(default: 10; at most {MAX_GAP_LIMIT:g})")
    rep.add_argument("--arm", default=None,
                     help="arm model of a started arm when the bag records no state (default: strip)")
    rep.add_argument("--width", type=int, default=None,
                     help="grid height of a started arm when the bag records no state")
    add_quiet_argument(rep)
    rep.set_defaults(func=run_replay)


# ------------------------------------------------------------------------- record
def run_record(args: argparse.Namespace) -> int:
    if args.duration is not None and not 0 < args.duration <= MAX_DURATION:
        raise InvalidInputError(f"--duration must be a positive number of seconds up to "
                                f"MAX_DURATION = {MAX_DURATION:g}, got {args.duration}")
    stop = threading.Event()
    previous = {sig: signal.signal(sig, lambda *_: stop.set()) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        from ..ros.bag_recorder import Recording  # rclpy takes a while to import

        recording = Recording(args.output, topics=args.topics, namespace=args.namespace,
                              storage=args.storage)
        try:
            until = f"for {args.duration:g} s" if args.duration else "until Ctrl-C"
            print(f"bag: recording {', '.join(recording.topics)} to {args.output} "
                  f"({args.storage}) {until}", flush=True)
            with progress_for(args, "bag") as progress:
                _record_until(recording, stop, args.duration, progress)
        except BaseException:
            recording.abort()
            raise
        summary = recording.stop()
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    counts = ", ".join(f"{topic} {n}" for topic, n in summary.counts.items())
    print(f"bag: recorded {summary.message_count} messages in {summary.seconds:.1f} s to "
          f"{summary.path} ({counts})")
    for topic, why in recording.failed.items():
        print(f"bag: not recorded: {topic}: {why}", file=sys.stderr)
    return 0


def _record_until(recording: Recording, stop: threading.Event, duration: float | None, progress: Progress) -> None:
    """Let ``recording`` run until ``stop`` is set or ``duration`` seconds pass, saying
    once when every topic has a publisher; ``progress`` shows the messages recorded."""
    t0 = time.monotonic()
    end = None if duration is None else t0 + duration
    connected = False
    while not stop.wait(POLL if end is None else max(0.0, min(POLL, end - time.monotonic()))):
        if end is not None and time.monotonic() >= end:
            break
        if not connected and recording.wait_for_publishers(0.0):
            connected = True
            progress.line("bag: every topic has a publisher")
        progress.show(f"{recording.message_count} messages recorded in {time.monotonic() - t0:.0f} s")


# --------------------------------------------------------------------------- info
def _size(n: int) -> str:
    """Bytes for people.

    >>> _size(512), _size(1536), _size(3 * 1024**4)
    ('512 B', '1.5 KiB', '3072.0 GiB')
    """
    x = float(n)
    for unit in ("B", "KiB", "MiB", "GiB"):
        if x < 1024 or unit == "GiB":
            return f"{n} {unit}" if unit == "B" else f"{x:.1f} {unit}"
        x /= 1024
    raise AssertionError  # pragma: no cover


def _stamp(ns: int) -> str:
    exact = f"{ns // 10**9}.{ns % 10**9:09d}"
    try:
        t = datetime.datetime.fromtimestamp(ns // 10**9, tz=datetime.UTC)
    except (OverflowError, OSError, ValueError):  # not a date (before year 1 or after 9999)
        return f"({exact})"
    return f"{t:%b %d %Y %H:%M:%S}.{(ns // 1_000_000) % 1000:03d} UTC ({exact})"


def _qos_text(qos: Iterable[Qos]) -> str:
    return "/".join(sorted({f"{q.reliability.name.lower()}, {q.durability.name.lower()}" for q in qos})) or "-"


def run_info(args: argparse.Namespace) -> int:
    from ..rosbag.bagfile import bag_info

    info = bag_info(args.bag)
    if args.json:
        print_json({
            "path": str(info.path), "storage": info.storage,
            "files": [{"path": name, "size": size} for name, size in info.files],
            "size": info.size, "start_ns": info.start_ns, "end_ns": info.end_ns,
            "duration_ns": info.duration_ns, "message_count": info.message_count,
            "ros_distro": info.ros_distro, "metadata_disagrees": list(info.disagreements),
            "topics": [{"name": t.name, "type": t.msgtype, "count": t.count,
                        "serialization_format": t.serialization_format,
                        "offered_qos_profiles": [{"reliability": q.reliability.name.lower(),
                                                  "durability": q.durability.name.lower(),
                                                  "history": q.history.name.lower(),
                                                  "depth": q.depth} for q in t.offered_qos_profiles]}
                       for t in info.topics],
        })
        return 0
    rows = [
        ("Files:", ", ".join(name for name, _size_ in info.files)),
        ("Bag size:", _size(info.size)),
        ("Storage id:", info.storage),
        ("ROS Distro:", info.ros_distro or "-"),
        ("Duration:", f"{info.duration_ns / 1e9:.3f}s"),
    ]
    if info.message_count:
        rows += [("Start:", _stamp(info.start_ns)), ("End:", _stamp(info.end_ns))]
    rows += [("Messages:", str(info.message_count))]
    rows += [("Metadata differs:", why) for why in info.disagreements]
    for key, value in rows:
        print(f"{key:<19}{value}")
    print(f"{'Topic information:':<19}", end="")
    if not info.topics:
        print()
    name_w = max((len(t.name) for t in info.topics), default=0)
    type_w = max((len(t.msgtype) for t in info.topics), default=0)
    count_w = max((len(str(t.count)) for t in info.topics), default=0)
    for i, t in enumerate(info.topics):
        indent = "" if i == 0 else " " * 19
        print(f"{indent}Topic: {t.name:<{name_w}} | Type: {t.msgtype:<{type_w}} | "
              f"Count: {t.count:>{count_w}} | Serialization Format: {t.serialization_format} | "
              f"QoS: {_qos_text(t.offered_qos_profiles)}")
    return 0


# ------------------------------------------------------------------------- replay
def run_replay(args: argparse.Namespace) -> int:
    if not MIN_RATE <= args.rate <= MAX_RATE:
        raise InvalidInputError(f"--rate must be between MIN_RATE = {MIN_RATE:g} and MAX_RATE = {MAX_RATE:g}, "
                                f"got {args.rate:g}")
    if args.arm_wait is not None and not 0 <= args.arm_wait <= MAX_ARM_WAIT:
        raise InvalidInputError(f"--arm-wait must be between 0 and MAX_ARM_WAIT = {MAX_ARM_WAIT:g} s, "
                                f"got {args.arm_wait:g}")
    if args.max_gap is not None and not 0 <= args.max_gap <= MAX_GAP_LIMIT:
        raise InvalidInputError(f"--max-gap must be between 0 and MAX_GAP_LIMIT = {MAX_GAP_LIMIT:g} s, "
                                f"got {args.max_gap:g}")
    # (the help of --arm-wait says 3, that of --max-gap 10)
    from ..ros.bag_replay import DEFAULT_ARM_WAIT, DEFAULT_MAX_GAP, replay

    with progress_for(args, "replay") as progress:
        result = replay(args.bag, rate=args.rate, check=args.check, namespace=args.namespace,
                        arm_wait=DEFAULT_ARM_WAIT if args.arm_wait is None else args.arm_wait,
                        max_gap=DEFAULT_MAX_GAP if args.max_gap is None else args.max_gap,
                        arm=args.arm, width=args.width, report=progress.line,
                        progress=lambda k, n: progress.count(k, n, "commands sent", now=True))
    return result.status
