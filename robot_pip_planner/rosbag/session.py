"""What a bag recorded of one planner / arm session: commands, states and statuses.

:func:`load_session` finds the bag's ``MoveCommand`` topic (``<ns>/arm/move_command``)
and, in the same namespace, the arm's ``arm/state`` and ``arm/command_status``; the
replay works from the :class:`Session` it returns.  No rclpy here.
"""
from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple

from ..models.base import format_vertical
from ..text import bounded_message, excerpt
from .bagfile import BagError, BagMessage, read_bag
from .fields import FieldError, flag, optional_text, optional_uint, real, text, uint, uints
from .typestore import INTERFACES

__all__ = [
    "ARM_STATE",
    "COMMAND_STATUS",
    "MOVES_TEXT_CHARS",
    "MOVE_COMMAND",
    "STATUS_ACCEPTED",
    "RecordedCommand",
    "RecordedState",
    "RecordedStatus",
    "Session",
    "is_progress",
    "load_session",
    "moves_text",
    "state_from_msg",
]

MOVE_COMMAND = f"{INTERFACES}/msg/MoveCommand"
ARM_STATE = f"{INTERFACES}/msg/ArmState"
COMMAND_STATUS = f"{INTERFACES}/msg/CommandStatus"

#: Command topic relative to the namespace.
COMMAND_SUFFIX = "/arm/move_command"

#: Characters of a command's moves that :attr:`RecordedCommand.moves` spells out at
#: most (the rest is counted: a command of a million moves is not one 14 MB line).
MOVES_TEXT_CHARS = 160


class RecordedCommand(NamedTuple):
    """A recorded ``MoveCommand``; ``rawdata`` holds the exact bytes received,
    ``move_list`` the moves as ``(links, from_directions, to_directions)``, ``moves``
    them as text for people (at most :data:`MOVES_TEXT_CHARS` of it), and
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
    and ``commander`` empty in bags recorded before statuses had them)."""

    timestamp: int
    sequence: int
    accepted: bool
    message: str
    state: str
    code: int = 0
    commander: str = ""


def state_from_msg(timestamp: int, msg: Any) -> RecordedState:
    """A :class:`RecordedState` of a decoded ``ArmState`` (rosbags or rclpy message);
    :class:`~robot_pip_planner.rosbag.fields.FieldError` if a field is not as the
    package defines it."""
    return RecordedState(int(timestamp), text(msg, "arm"), uint(msg, "links", 32), uint(msg, "width", 32),
                         text(msg, "word"), uints(msg, "vertical", 32), uint(msg, "last_command", 64))


def moves_text(moves: Sequence[tuple[tuple[int, ...], str, str]], limit: int = MOVES_TEXT_CHARS) -> str:
    """The moves ``(links, from, to)`` for people, at most about ``limit`` characters:
    the first ones and how many there are.

    >>> moves_text([((3,), "E", "N"), ((1, 2), "EN", "NE")])
    'links 3 E->N; links 1,2 EN->NE'
    >>> moves_text([((3,), "E", "N")] * 1000, limit=30)
    'links 3 E->N; links 3 E->N; ... (1000 moves)'
    """
    shown: list[str] = []
    length = 0
    for k, (links, before, after) in enumerate(moves):
        piece = bounded_message(f"links {','.join(map(str, links[:8]))}{',...' if len(links) > 8 else ''} "
                                f"{before[:limit]}->{after[:limit]}", limit)
        if k and length + len(piece) > limit:
            shown.append(f"... ({len(moves)} moves)")
            break
        shown.append(piece)
        length += len(piece) + 2
    return "; ".join(shown)


class Session(NamedTuple):
    """The commands of one namespace in a bag, and what the arm answered."""

    path: Path
    namespace: str
    commands: tuple[RecordedCommand, ...]
    states: tuple[RecordedState, ...]
    #: The first final answer recorded for each sequence number.
    statuses: dict[int, RecordedStatus]
    #: Every final answer recorded, in order.
    answers: tuple[RecordedStatus, ...] = ()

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

    def state_after(self, command: RecordedCommand) -> RecordedState | None:
        """The state the recorded arm reported after carrying out ``command``: the first
        one naming its sequence number recorded after it (``None``: the arm did not
        carry it out, or the bag has no such state)."""
        for s in self.states:
            if s.last_command == command.sequence and s.timestamp > command.timestamp:
                return s
        return None

    def answer_to(self, command: RecordedCommand) -> RecordedStatus | None:
        """The recorded arm's final answer to ``command``: the first final status of its
        commander and sequence number recorded after it."""
        for a in self.answers:
            if (a.commander, a.sequence) == (command.commander, command.sequence) and a.timestamp >= command.timestamp:
                return a
        return None


def load_session(path: str | Path) -> Session:
    """Read the session in the bag at ``path``.

    Raises :class:`~robot_pip_planner.rosbag.bagfile.BagError` if the bag cannot be read,
    has no move commands, has them in more than one namespace, or has a command, state
    or status that is not as the package defines it (:mod:`.fields`).
    """
    path = Path(path)
    messages = read_bag(path, msgtypes=(MOVE_COMMAND, ARM_STATE, COMMAND_STATUS))
    command_topics = sorted({m.topic for m in messages if m.msgtype == MOVE_COMMAND})
    if not command_topics:
        raise BagError(f"bag {path}: no {MOVE_COMMAND} messages to replay "
                       f"(its topics with messages: {', '.join(_topics_with_messages(path)) or 'none'})")
    if len(command_topics) > 1:
        raise BagError(f"bag {path}: move commands on several topics ({', '.join(command_topics)}); "
                       "replay takes a bag of one arm")
    topic = command_topics[0]
    if not topic.endswith(COMMAND_SUFFIX):
        raise BagError(f"bag {path}: the command topic {topic} is not <namespace>{COMMAND_SUFFIX}")
    ns = topic[: -len(COMMAND_SUFFIX)]
    readers = {topic: _command, f"{ns}/arm/state": _state, f"{ns}/arm/command_status": _status}
    read: dict[str, list[Any]] = {name: [] for name in readers}
    for m in messages:
        if m.topic in readers:
            try:
                read[m.topic].append(readers[m.topic](m))
            except FieldError as exc:
                raise BagError(f"bag {path}: message {len(read[m.topic]) + 1} on {m.topic} is not a "
                               f"{m.msgtype} as this package defines it: {exc}") from None
    states = tuple(s for s in read[f"{ns}/arm/state"] if s is not None)
    answers = tuple(a for a in read[f"{ns}/arm/command_status"] if a is not None)
    statuses: dict[int, RecordedStatus] = {}
    for a in answers:
        statuses.setdefault(a.sequence, a)
    return Session(path, ns, tuple(read[topic]), states, statuses, answers)


def _topics_with_messages(path: Path) -> list[str]:
    """The topics of the bag at ``path`` that hold messages (for an error message)."""
    from .bagfile import bag_info

    return [t.name for t in bag_info(path).topics if t.count]


#: ``CommandStatus.ACCEPTED``: the motion of the command starts, its final answer follows.
STATUS_ACCEPTED = 1


def is_progress(status: Any) -> bool:
    """Whether a ``CommandStatus`` (rosbags or rclpy message) only says a motion started
    (code :data:`STATUS_ACCEPTED`; statuses of old bags have no code and are all final)."""
    return optional_uint(status, "code", 8) == STATUS_ACCEPTED


def _state(m: BagMessage) -> RecordedState | None:
    return state_from_msg(m.timestamp, m.msg) if m.msgtype == ARM_STATE else None


def _status(m: BagMessage) -> RecordedStatus | None:
    """The final status ``m`` (``None``: a status that only says a motion started, or
    another type on the topic)."""
    msg = m.msg
    if m.msgtype != COMMAND_STATUS or is_progress(msg):
        return None
    return RecordedStatus(m.timestamp, uint(msg, "sequence", 64), flag(msg, "accepted"), text(msg, "message"),
                          text(msg, "state"), optional_uint(msg, "code", 8), optional_text(msg, "commander"))


def _command(m: BagMessage) -> RecordedCommand:
    msg = m.msg
    sequence, commander = uint(msg, "sequence", 64), optional_text(msg, "commander")
    expected, duration, moves = text(msg, "expected_state"), real(msg, "duration"), _get_moves(msg)
    return RecordedCommand(m.timestamp, sequence, expected, duration, moves_text(moves), m.rawdata, commander, moves)


def _get_moves(msg: Any) -> tuple[tuple[tuple[int, ...], str, str], ...]:
    """The moves of a ``MoveCommand`` as ``(links, from_directions, to_directions)``."""
    moves = getattr(msg, "moves", None)
    if not isinstance(moves, (list, tuple)):
        raise FieldError("no field 'moves'" if moves is None else
                         f"field 'moves' is not an array of Move: {excerpt(moves)}")
    out = []
    for k, mv in enumerate(moves, 1):
        try:
            out.append((uints(mv, "links", 32), text(mv, "from_directions"), text(mv, "to_directions")))
        except FieldError as exc:
            raise FieldError(f"move {k}: {exc}") from None
    return tuple(out)
