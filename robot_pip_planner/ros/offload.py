"""Slow work off the executor: a node's coroutines await functions run in worker threads.

A plan can take seconds (a tunnel arm of a thousand links); run in an executor's
thread, it would hold up other clients, cancel requests and the arm's state.
:class:`Offload` runs such a function in one of its worker threads and resumes the
awaiting coroutine in the executor when it is done (a guard condition wakes it), so no
callback waits for a plan, and the computation runs at a lower priority
(:data:`WORKER_NICE`) than the threads that answer quick requests.

    result = await self._offload.run(plan, arm, start, goal)
"""
from __future__ import annotations

import contextlib
import os
import threading
from collections import deque
from collections.abc import Callable
from concurrent.futures import Future as ThreadFuture
from concurrent.futures import ThreadPoolExecutor
from typing import Any, TypeVar

from rclpy.node import Node
from rclpy.task import Future

__all__ = ["WORKER_NICE", "Offload"]

_T = TypeVar("_T")

#: Niceness added to the worker threads (Linux schedules threads separately): the
#: executor's threads, which answer quick requests, go first when the CPU is short.
WORKER_NICE = 10


def _lower_priority(nice: int) -> None:
    with contextlib.suppress(AttributeError, OSError):  # not Linux, or not allowed: same priority
        os.setpriority(os.PRIO_PROCESS, threading.get_native_id(),
                       os.getpriority(os.PRIO_PROCESS, 0) + nice)


class Offload:
    """Worker threads for the coroutines of ``node`` (``workers`` run at once; more
    calls queue)."""

    def __init__(self, node: Node, workers: int, callback_group: Any = None,
                 nice: int = WORKER_NICE) -> None:
        self._pool = ThreadPoolExecutor(max_workers=workers, initializer=_lower_priority,
                                        initargs=(nice,),
                                        thread_name_prefix=f"{node.get_name()}-worker")
        self._finished: deque[tuple[Future, ThreadFuture[Any]]] = deque()
        self._lock = threading.Lock()
        self._guard = node.create_guard_condition(self._deliver, callback_group=callback_group)
        self.running = 0  #: calls submitted and not yet delivered

    async def run(self, function: Callable[..., _T], *args: Any) -> _T:
        """``function(*args)`` in a worker thread; its result, or its exception raised."""
        future = Future()
        self.running += 1
        self._pool.submit(function, *args).add_done_callback(
            lambda done: self._finish(future, done))
        result: _T = await future  # what _deliver set: function's result
        return result

    def _finish(self, future: Future, done: ThreadFuture[Any]) -> None:
        # worker thread: hand over to the executor thread
        with self._lock:
            self._finished.append((future, done))
        self._guard.trigger()

    def _deliver(self) -> None:
        # executor thread
        while True:
            with self._lock:
                if not self._finished:
                    return
                future, done = self._finished.popleft()
            self.running -= 1
            if done.cancelled():
                future.set_exception(RuntimeError("the node is shutting down"))
                continue
            exc = done.exception()
            if exc is not None:
                future.set_exception(exc)
            else:
                future.set_result(done.result())

    def close(self) -> None:
        """Stop taking work; running calls finish in the background."""
        self._pool.shutdown(wait=False, cancel_futures=True)
