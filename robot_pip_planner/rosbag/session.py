"""What a bag recorded of one planner / arm session: commands, states and statuses.

:func:`load_session` finds the bag's ``MoveCommand`` topic (``<ns>/arm/move_command``)
and, in the same namespace, the arm's ``arm/state`` and ``arm/command_status``; the
replay works from the :class:`Session` it returns.  No rclpy here.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any, NamedTuple

from ..models.base import format_vertical
from .bagfile import BagError, BagMessage, read_bag
from .typestore import INTERFACES

__all__ = [
    "ARM_STATE",
    "COMMAND_STATUS",
    "MOVE_COMMAND",
    "RecordedCommand",
    "RecordedState",
    "RecordedStatus",
    "Session",
    "is_progress",
    "load_session",
]

MOVE_COMMAND = f"{INTERFACES}/msg/MoveCommand"
ARM_STATE = f"{INTERFACES}/msg/ArmState"
COMMAND_STATUS = f"{INTERFACES}/msg/CommandStatus"

#: Command topic relative to the namespace.
COMMAND_SUFFIX = "/arm/move_command"




class RecordedCommand(NamedTuple):
    """A recorded ``MoveCommand``; ``rawdata`` holds the exact bytes received,
    ``move_list`` the moves as ``(links, from_directions, to_directions)`` and
    ``commander`` is empty in bags recorded before commands named one."""

    timestamp: int
    sequence: int
    expected_state: str
    duration: float
    moves: str
    rawdata: bytes
    commander: str = ""
    move_list: tuple[tuple[tuple[int, ...], str, str], ...] = ()


class RecordedState(NamedTuple):
    """A recorded ``ArmState`` (header left out: it is not compared)."""

    timestamp: int
    arm: str
    links: int
    width: int
    word: str
    vertical: tuple[int, ...]
    last_command: int

    def config(self) -> tuple[str, int, int, str, tuple[int, ...]]:
        """What must match between a recorded and a live state, apart from the command."""
        return (self.arm, self.links, self.width, self.word, self.vertical)

    def describe(self) -> str:
        return f"{self.word} {format_vertical(self.vertical)}"


class RecordedStatus(NamedTuple):
    """A recorded ``CommandStatus``: the arm's final answer to a command (``code`` is 0
    in bags recorded before statuses had codes)."""

    timestamp: int
    sequence: int
    accepted: bool
    message: str
    state: str
    code: int = 0


def state_from_msg(timestamp: int, msg: Any) -> RecordedState:
    """A :class:`RecordedState` of a decoded ``ArmState`` (rosbags or rclpy message)."""
    return RecordedState(int(timestamp), str(msg.arm), int(msg.links), int(msg.width), str(msg.word),
                         tuple(int(v) for v in msg.vertical), int(msg.last_command))


def _moves_text(msg: Any) -> str:
    return "; ".join(f"links {','.join(str(int(i)) for i in m.links)} "
                     f"{m.from_directions}->{m.to_directions}" for m in msg.moves)


class Session(NamedTuple):
    """The commands of one namespace in a bag, and what the arm answered."""

    path: Path
    namespace: str
    commands: tuple[RecordedCommand, ...]
    states: tuple[RecordedState, ...]
    statuses: dict[int, RecordedStatus]

    @property
    def command_topic(self) -> str:
        return f"{self.namespace}{COMMAND_SUFFIX}"

    @property
    def state_topic(self) -> str:
        return f"{self.namespace}/arm/state"

    @property
    def status_topic(self) -> str:
        return f"{self.namespace}/arm/command_status"

    @property
    def initial_state(self) -> RecordedState | None:
        """The arm's state when the first command was sent: the last state recorded
        before it (``None`` if the bag has none)."""
        first = self.commands[0].timestamp
        before = [s for s in self.states if s.timestamp <= first]
        return before[-1] if before else None

    @property
    def later_states(self) -> tuple[RecordedState, ...]:
        """The states recorded after the first command, in order."""
        first = self.commands[0].timestamp
        return tuple(s for s in self.states if s.timestamp > first)

    @property
    def final_state(self) -> RecordedState | None:
        return self.states[-1] if self.states else None

    def state_after(self, sequence: int) -> RecordedState | None:
        """The state the recorded arm reported after applying command ``sequence``."""
        for s in self.states:
            if s.last_command == sequence and s.timestamp > self.commands[0].timestamp:
                return s
        return None


def load_session(path: str | Path) -> Session:
    """Read the session in the bag at ``path``.

    Raises :class:`~robot_pip_planner.rosbag.bagfile.BagError` if the bag cannot be read
    or has no move commands, or has them in more than one namespace.
    """
    path = Path(path)
    messages = read_bag(path)
    command_topics = sorted({m.topic for m in messages if m.msgtype == MOVE_COMMAND})
    if not command_topics:
        topics = sorted({m.topic for m in messages})
        raise BagError(f"bag {path}: no {MOVE_COMMAND} messages to replay "
                       f"(its topics with messages: {', '.join(topics) or 'none'})")
    if len(command_topics) > 1:
        raise BagError(f"bag {path}: move commands on several topics ({', '.join(command_topics)}); "
                       "replay takes a bag of one arm")
    topic = command_topics[0]
    if not topic.endswith(COMMAND_SUFFIX):
        raise BagError(f"bag {path}: the command topic {topic} is not <namespace>{COMMAND_SUFFIX}")
    ns = topic[: -len(COMMAND_SUFFIX)]
    commands: list[RecordedCommand] = []
    states: list[RecordedState] = []
    statuses: dict[int, RecordedStatus] = {}
    for m in messages:
        if m.topic == topic:
            commands.append(_command(m))
        elif m.topic == f"{ns}/arm/state" and m.msgtype == ARM_STATE:
            states.append(state_from_msg(m.timestamp, m.msg))
        elif m.topic == f"{ns}/arm/command_status" and m.msgtype == COMMAND_STATUS:
            if is_progress(m.msg):
                continue  # the final answer (done or rejected) follows
            statuses.setdefault(int(m.msg.sequence), RecordedStatus(
                m.timestamp, int(m.msg.sequence), bool(m.msg.accepted), str(m.msg.message),
                str(m.msg.state), int(getattr(m.msg, "code", 0))))
    return Session(path, ns, tuple(commands), tuple(states), statuses)


def is_progress(status: Any) -> bool:
    """Whether a ``CommandStatus`` (rosbags or rclpy message) only says a motion started
    (code ``ACCEPTED``; statuses of old bags have no code and are all final)."""
    accepted = getattr(type(status), "ACCEPTED", None)
    return accepted is not None and int(getattr(status, "code", -1)) == int(accepted)


def _command(m: BagMessage) -> RecordedCommand:
    msg = m.msg
    moves = tuple((tuple(int(i) for i in mv.links), str(mv.from_directions), str(mv.to_directions))
                  for mv in msg.moves)
    return RecordedCommand(m.timestamp, int(msg.sequence), str(msg.expected_state), float(msg.duration),
                           _moves_text(msg), m.rawdata, str(getattr(msg, "commander", "")), moves)
