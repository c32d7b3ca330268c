"""A seeded fuzz of the simulated arm: thousands of MoveCommands, random and hostile.

A real ``sim_arm_node`` process gets legal steps, mutated ones, hostile strings and
sizes, durations such as inf, nan, 1e300 and negative ones, repeated and decreasing
sequence numbers and many commanders.  Commands go out one at a time, each answer
predicted by the test's own rules (the independent geometric arm of
``oracles.reference`` for the moves) and compared by code, plus bursts sent without
waiting (busy arm, duplicates of the running command) whose answers are only checked
for shape.  Every state the arm publishes must be legal and every change a cube of
the reference arm; the node is alive at the end and every status is short.
"""
from __future__ import annotations

import itertools
import math
import random
import time

from oracles.reference import reference_arm
from ros_support import wait_until

from robot_pip_planner.app.arm_rules import MAX_COMMANDER_CHARS
from robot_pip_planner.models.notation import max_state_chars
from robot_pip_planner.text import EXCERPT_CHARS

N = 7
NS = "/armfuzz"
REF = reference_arm("strip", N)
STATES = REF.states()
SEED = 20261216
#: Commands sent one at a time (each answer predicted), and in bursts.
SEQUENTIAL = 2_000
BURSTS, BURST_SIZE = 25, 12
TIME_SCALE = 0.002  # a duration of 1 s moves for 2 ms
MAX_STATUS = 240
DURATIONS = [math.inf, -math.inf, math.nan, 1e300, -1e300, 1e10, -1.0, -1e-12, 60.0000001, 5e-324, 60.0]
HOSTILE = ["", "{,}", "NNNN", "\x00" * 20, "é" * 40, "E" * 89, "N" * 100_000, "{1,2}" * 30, "ᴇɴs"]


class Model:
    """What the test expects of the arm: its state and each commander's last number."""

    def __init__(self) -> None:
        self.word = "E" * N
        self.last: dict[str, int] = {}

    def predict(self, cmd) -> str:
        """The code name the arm must answer ``cmd`` with, the arm being idle."""
        if (len(cmd.commander) > MAX_COMMANDER_CHARS or len(cmd.expected_state) > max_state_chars(N)
                or len(cmd.moves) > N
                or any(len(m.links) > 2 or len(m.from_directions) > 2 or len(m.to_directions) > 2
                       for m in cmd.moves)):
            return "REJECTED_MALFORMED"
        last = self.last.get(cmd.commander)
        if last is not None and cmd.sequence <= last:
            return "REJECTED_STALE"
        if cmd.expected_state != self.word:
            return "REJECTED_WRONG_STATE"
        if not (math.isfinite(cmd.duration) and 0 <= cmd.duration <= 60.0):
            return "REJECTED_BAD_DURATION"
        if self.target(cmd) is None:
            return "REJECTED_ILLEGAL_MOVE"
        self.last[cmd.commander] = cmd.sequence  # only an accepted command counts
        return "DONE"

    def target(self, cmd) -> str | None:
        """The reference arm's state after the command's moves, or None if illegal."""
        if not cmd.moves:
            return None
        singles = {frozenset(links): new for links, new in REF.single_moves(self.word)}
        chosen = []
        for m in cmd.moves:
            links = tuple(m.links)
            new = singles.get(frozenset(links))
            if new is None or list(links) != sorted(links) or len(set(links)) != len(links):
                return None
            if m.from_directions != "".join(self.word[i - 1] for i in links) or \
                    m.to_directions != "".join(new[i - 1] for i in links):
                return None
            chosen.append((frozenset(links), new))
        flat = [i for links, _ in chosen for i in links]
        if len(flat) != len(set(flat)):
            return None
        return REF.apply_set(self.word, chosen)


def _commander(rng: random.Random) -> str:
    r = rng.random()
    if r < 0.9:
        return rng.choice(["planner", "", "c" + str(rng.randrange(100)), "c" + str(rng.randrange(100))])
    return rng.choice(["x" * MAX_COMMANDER_CHARS, "x" * (MAX_COMMANDER_CHARS + 1), "ünï", "\x00x", "a\x00b"])


def _sequence(rng: random.Random, model: Model, commander: str) -> int:
    last = model.last.get(commander, 0)
    r = rng.random()
    if r < 0.85:
        return min(last + rng.randrange(1, 4), 2**64 - 1)
    if r < 0.97:
        return max(0, last - rng.randrange(0, 3))  # equal or smaller: stale
    return rng.choice([0, 1, 2**63, 2**64 - 1, rng.randrange(2**64)])


def _moves(rng: random.Random, word: str):
    from robot_pip_planner_interfaces.msg import Move

    r = rng.random()
    singles = REF.single_moves(word)
    if r < 0.55:  # a legal single move, or a random subset of them (often not a cube)
        pick = rng.sample(singles, min(len(singles), rng.choice([1, 1, 1, 2, 3])))
        out = []
        for links, new in pick:
            ls = sorted(links)
            out.append(Move(links=ls, from_directions="".join(word[i - 1] for i in ls),
                            to_directions="".join(new[i - 1] for i in ls)))
        if rng.random() < 0.15:  # mutate one field
            m = rng.choice(out)
            what = rng.randrange(4)
            if what == 0:
                m.links = list(reversed(m.links)) if len(m.links) > 1 else [rng.randrange(0, 2**32)]
            elif what == 1:
                m.from_directions = rng.choice(["", "X", "NS", "EEE", "ee"])
            elif what == 2:
                m.to_directions = rng.choice(["", "W", "SN", "NNN"])
            else:
                out.append(m)  # the same move twice
        return out
    if r < 0.8:  # random links and directions
        return [Move(links=[rng.randrange(0, N + 3) for _ in range(rng.randrange(0, 4))],
                     from_directions="".join(rng.choice("ENSXe") for _ in range(rng.randrange(0, 3))),
                     to_directions="".join(rng.choice("ENSW") for _ in range(rng.randrange(0, 3))))
                for _ in range(rng.randrange(0, 4))]
    if r < 0.9:  # sizes: too many moves, too many links, long strings
        k = rng.randrange(3)
        if k == 0:
            return [Move(links=[N], from_directions="E", to_directions="N")] * rng.choice([N + 1, 500])
        if k == 1:
            return [Move(links=list(range(1, rng.choice([3, 1000]))), from_directions="E", to_directions="N")]
        return [Move(links=[N], from_directions=rng.choice(HOSTILE), to_directions=rng.choice(HOSTILE))]
    return []


def _command(rng: random.Random, model: Model):
    from robot_pip_planner_interfaces.msg import MoveCommand

    commander = _commander(rng)
    r = rng.random()
    expected = model.word if r < 0.8 else (rng.choice(HOSTILE) if r < 0.9 else rng.choice(STATES))
    duration = rng.choice(DURATIONS) if rng.random() < 0.15 else rng.choice([0.0, 0.0, rng.random() * 0.5])
    cmd = MoveCommand(commander=commander, sequence=_sequence(rng, model, commander), expected_state=expected,
                      moves=_moves(rng, model.word), duration=duration)
    if rng.random() < 0.02:
        cmd.header.frame_id = "f" * rng.choice([10, 50_000])
    return cmd


def _wire(text: str) -> str:
    """A string as the arm receives it: DDS strings end at the first NUL."""
    return text.split("\x00", 1)[0]


def received(cmd):
    """The command as the arm receives it (what the test predicts from)."""
    from robot_pip_planner_interfaces.msg import Move, MoveCommand

    return MoveCommand(commander=_wire(cmd.commander), sequence=cmd.sequence,
                       expected_state=_wire(cmd.expected_state), duration=cmd.duration,
                       moves=[Move(links=m.links, from_directions=_wire(m.from_directions),
                                   to_directions=_wire(m.to_directions)) for m in cmd.moves])


class Link:
    """The test's connection to the arm: a publisher and the statuses and states received."""

    def __init__(self, ros, sim) -> None:
        from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
        from robot_pip_planner_interfaces.msg import ArmState, CommandStatus, MoveCommand

        from robot_pip_planner.ros.qos import COMMAND_QOS

        self.sim = sim
        deep = QoSProfile(depth=10_000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.states = ros.collect(ArmState, f"{NS}/arm/state", deep)
        self.statuses = ros.collect(CommandStatus, f"{NS}/arm/command_status", COMMAND_QOS)
        self.pub = ros.node.create_publisher(MoveCommand, f"{NS}/arm/move_command", COMMAND_QOS)
        self.by_key: dict[tuple[int, str], list] = {}
        self.counted = 0
        wait_until(lambda: self.alive() and self.states and self.pub.get_subscription_count()
                   and self.statuses.subscription.get_publisher_count(), 20, what="the arm")

    def alive(self) -> bool:
        assert self.sim.alive(), self.sim.output()[-3000:]
        return True

    def _index(self) -> None:
        new = self.statuses[self.counted:]
        self.counted += len(new)
        for s in new:
            self.by_key.setdefault((s.sequence, s.commander), []).append(s)

    def final_answers(self, cmd, before: int, count: int = 1) -> list:
        """The final (non-ACCEPTED) answers to ``cmd`` beyond the first ``before``."""
        key = (cmd.sequence, cmd.commander if len(cmd.commander) <= MAX_COMMANDER_CHARS else "")

        def got():
            self.alive()
            self._index()
            finals = [s for s in self.by_key.get(key, []) if s.code != s.ACCEPTED]
            return finals[before:] if len(finals) >= before + count else None

        return wait_until(got, 10, interval=0.001, what=f"the answer to command {cmd.sequence}")

    def settle(self) -> None:
        """Wait until no more statuses arrive for a moment (every motion has ended)."""
        while True:
            n = len(self.statuses)
            time.sleep(0.05)
            if len(self.statuses) == n:
                return

    def finals_so_far(self, cmd) -> int:
        self._index()
        key = (cmd.sequence, cmd.commander if len(cmd.commander) <= MAX_COMMANDER_CHARS else "")
        return len([s for s in self.by_key.get(key, []) if s.code != s.ACCEPTED])


def _check_short(status, cmd) -> None:
    assert len(status.message) <= MAX_STATUS, status.message[:300]
    for text in (cmd.commander, cmd.expected_state, *(m.from_directions for m in cmd.moves)):
        if len(text) > EXCERPT_CHARS:
            assert text[: EXCERPT_CHARS + 1] not in status.message, status.message


def _burst(rng, link: Link, model: Model, k: int) -> None:
    """Commands sent without waiting: a legal slow one, copies of it, and others."""
    from robot_pip_planner_interfaces.msg import Move, MoveCommand

    links, new = rng.choice(REF.single_moves(model.word))
    ls = sorted(links)
    slow = MoveCommand(commander=f"burst{k}", sequence=1, expected_state=model.word, duration=60.0,  # 120 ms
                       moves=[Move(links=ls, from_directions="".join(model.word[i - 1] for i in ls),
                                   to_directions="".join(new[i - 1] for i in ls))])
    cmds = [slow, slow] + [_command(rng, Model()) for _ in range(BURST_SIZE)]
    for c in cmds[2:]:
        c.commander = f"burst{k}-{rng.randrange(3)}"
    seen = [received(c) for c in cmds]
    before = [link.finals_so_far(c) for c in seen]
    for c in cmds:
        link.pub.publish(c)
    for c, b in zip(seen[2:], before[2:], strict=True):
        _check_short(link.final_answers(c, b)[0], c)
    # the copy of the running command is a duplicate (it goes on); the original is done
    finals = link.final_answers(slow, before[0], count=2)
    assert sorted(s.code for s in finals) == [finals[0].DONE, finals[0].REJECTED_DUPLICATE], \
        [s.message for s in finals]
    link.settle()
    model.word = link.statuses[-1].state  # every motion of the burst has ended


def test_fuzz_the_arm_with_thousands_of_commands(module_processes, ros):
    from robot_pip_planner_interfaces.msg import CommandStatus

    sim = module_processes("sim_arm_node", "--ros-args", "-r", f"__ns:={NS}", "-p", "arm:=strip",
                           "-p", f"links:={N}", "-p", f"time_scale:={TIME_SCALE}", "-p", "publish_rate:=100.0")
    link = Link(ros, sim)
    rng = random.Random(SEED)
    model = Model()
    seen_codes: dict[str, int] = {}
    burst_at = set(rng.sample(range(SEQUENTIAL), BURSTS))
    for i in range(SEQUENTIAL):
        if i in burst_at:
            _burst(rng, link, model, i)
        sent = _command(rng, model)
        cmd = received(sent)
        before = link.finals_so_far(cmd)
        start = model.word
        expect = model.predict(cmd)
        target = model.target(cmd) if expect == "DONE" else None
        link.pub.publish(sent)
        status = link.final_answers(cmd, before)[0]
        got = next(name for name in dir(CommandStatus) if name.isupper() and getattr(CommandStatus, name) == status.code)
        assert got == expect, (i, expect, status.message, cmd.sequence, cmd.commander[:20], cmd.duration)
        seen_codes[got] = seen_codes.get(got, 0) + 1
        _check_short(status, cmd)
        assert status.state == (target if expect == "DONE" else start), (i, status.message)
        model.word = status.state
    assert set(seen_codes) == {"DONE", "REJECTED_MALFORMED", "REJECTED_STALE", "REJECTED_WRONG_STATE",
                               "REJECTED_BAD_DURATION", "REJECTED_ILLEGAL_MOVE"}, seen_codes
    assert seen_codes["DONE"] > 200, seen_codes
    _check_states(link)
    link.alive()


def _check_states(link: Link) -> None:
    """Every published state is legal and every change a cube of the reference arm."""
    wait_until(lambda: link.states and link.states[-1].word == link.statuses[-1].state, 5, what="the last state")
    words = [s.word for s in link.states]
    assert all(REF.legal(w) for w in words)
    cubes: dict[str, set[str]] = {}
    for a, b in itertools.pairwise(words):
        if a != b:
            near = cubes.setdefault(a, {far for _, far in REF.cubes_at(a)})
            assert b in near, (a, b)
    assert len(set(words)) > 20
