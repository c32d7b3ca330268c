"""What ``bag replay --check`` compares: the live arm's states with the recorded ones.

A :class:`ReplayCheck` follows a replay: :meth:`~ReplayCheck.initial` before the first
command (the live arm must be in the recorded state then, or in the state the first
command expects), :meth:`~ReplayCheck.command` after each answer (a command the live arm
carried out must have been carried out by the recorded arm too, into the same state;
one it rejected must not have been) and :meth:`~ReplayCheck.rest` after the last (no
state out of turn, the same final state).  Each raises :class:`Divergence` at the first
difference.  The live states are those the replay's node collects (:class:`LiveStates`).
"""
from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any, Protocol

from ..models.base import format_vertical
from ..rosbag.session import RecordedCommand, RecordedState, Session
from ..text import excerpt

__all__ = ["STATE_WAIT", "Divergence", "LiveStates", "ReplayCheck"]

#: Seconds to wait for the live arm's state after it carried out a command.
STATE_WAIT = 5.0

#: Seconds to wait after the last command for a state published out of turn.
SETTLE = 0.05


class Divergence(Exception):
    """The live arm differs from the recording (the message says how)."""


class LiveStates(Protocol):
    """The states the live arm reported, in order, appended under ``lock``."""

    states: list[RecordedState]
    lock: threading.Lock

    def wait(self, predicate: Callable[[], Any], timeout: float) -> bool: ...


class ReplayCheck:
    """The check of one replay of ``session`` into the arm whose states ``live`` holds;
    :attr:`seen` counts the live states compared so far."""

    def __init__(self, session: Session, live: LiveStates) -> None:
        self.session, self.live = session, live
        self.seen = 0

    def initial(self) -> None:
        """Compare the live arm's first state with the recorded one before the first command."""
        rec = self.session.initial_state
        live = self.live.states[0]
        self.seen = 1
        if rec is None:
            first = self.session.commands[0].expected_state
            if live.word != first:
                raise Divergence(f"the live arm is in {live.describe()}, the first recorded command "
                                 f"expects {excerpt(first)}")
            return
        if live.config() != rec.config():
            raise Divergence(f"before the first command the live arm is a {_what(live)}, "
                             f"the recorded one a {_what(rec)}")

    def command(self, cmd: RecordedCommand, accepted: bool, message: str) -> None:
        """Compare what the live arm did with ``cmd`` (``accepted``, or rejected with
        ``message``) with what the recorded arm did."""
        seq = cmd.sequence
        rec = self.session.state_after(cmd)
        if not accepted:
            if rec is not None:
                raise Divergence(f"command {seq} was rejected by the live arm ({message}); the "
                                 f"recorded arm accepted it and reported {rec.describe()}")
            return
        live = self.live
        got = live.wait(lambda: any(x.last_command == seq for x in live.states[self.seen:]), STATE_WAIT)
        if not got:
            raise Divergence(f"command {seq}: accepted, but the live arm reported no state for it")
        if rec is None:
            raise Divergence(f"command {seq} was accepted by the live arm; the recorded arm did not "
                             "report a state for it")
        self._compare_new_state(upto=seq, expect=rec)

    def _compare_new_state(self, *, upto: int, expect: RecordedState) -> None:
        with self.live.lock:
            state = self.live.states[self.seen]
        self.seen += 1
        if state.last_command != upto:
            raise Divergence(f"the live arm reported {state.describe()} after command "
                             f"{state.last_command}, which this replay did not send at that point")
        if state.config() != expect.config():
            raise Divergence(f"after command {upto} the live arm is a {_what(state)}, "
                             f"the recorded one a {_what(expect)}")

    def rest(self) -> None:
        """After the last command: no further live state, and the recorded final state."""
        time.sleep(SETTLE)  # a state published out of turn would show now
        with self.live.lock:
            extra = self.live.states[self.seen:]
        if extra:
            raise Divergence(f"the live arm reported {extra[0].describe()} (last command "
                             f"{extra[0].last_command}) after the replay's last command")
        live_final = self.live.states[-1]
        rec_final = self.session.final_state
        if rec_final is not None and live_final.config() != rec_final.config():
            raise Divergence(f"the live arm ends as a {_what(live_final)}, the recorded one as "
                             f"a {_what(rec_final)}")


def _what(s: RecordedState) -> str:
    return f"{s.arm} arm with {s.links} links in {s.word} {format_vertical(s.vertical)}"
