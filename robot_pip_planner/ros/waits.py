"""Coroutines waiting for a condition on a node's messages.

A :class:`Waits` holds the pending waits of a node's coroutines; the node calls
:meth:`Waits.notify` whenever something may have changed (every message, and on a
timer), which resolves the waits whose condition holds or whose time is up.  Rclpy's
futures are awaited, so a waiting goal leaves the executor free.

Examples
--------
>>> w = Waits()
>>> w.pending
0
"""
from __future__ import annotations

import threading
import time
from collections.abc import Callable

from rclpy.task import Future

__all__ = ["Waits"]


class Waits:
    """The pending waits: ``(condition, deadline, future)``."""

    def __init__(self) -> None:
        self._entries: list[tuple[Callable[[], bool], float, Future]] = []
        self._lock = threading.Lock()

    @property
    def pending(self) -> int:
        """How many waits are pending."""
        with self._lock:
            return len(self._entries)

    def notify(self, closing: bool = False) -> None:
        """Resolve the waits whose condition holds (all of them when ``closing``) with
        ``True``, and those whose deadline passed with ``False``."""
        now = time.monotonic()
        with self._lock:
            entries = list(self._entries)
        for predicate, deadline, future in entries:
            if future.done():
                continue
            if closing or predicate():
                future.set_result(True)
            elif now >= deadline:
                future.set_result(False)

    async def wait(self, predicate: Callable[[], bool], timeout: float) -> None:
        """Wait until a :meth:`notify` finds ``predicate()`` true or ``timeout`` seconds passed."""
        entry = (predicate, time.monotonic() + timeout, Future())
        with self._lock:
            self._entries.append(entry)
        try:
            await entry[2]
        finally:
            with self._lock:
                self._entries.remove(entry)
