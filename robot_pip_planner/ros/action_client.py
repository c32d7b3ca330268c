"""An action client whose requests cannot lose their responses.

rclpy 7.1's :class:`rclpy.action.ActionClient` sends a goal (or cancel, or result)
request and only then records the future waiting for its response.  When another thread
spins the executor, the response can be taken in between and is dropped with "Ignoring
unexpected goal response", and the caller waits forever.  :class:`SafeActionClient`
holds one lock while sending and recording, and while the executor takes responses, so a
response is always taken after its future is recorded.  Use it wherever a client is
spun by a background or multi-threaded executor.
"""
from __future__ import annotations

import threading
from typing import Any

from rclpy.action import ActionClient
from rclpy.task import Future

__all__ = ["SafeActionClient"]


class SafeActionClient(ActionClient):
    """:class:`rclpy.action.ActionClient` with the send/receive race closed.  (Its
    methods are unannotated; mypy lets typed code call rclpy's, but not through
    ``super()``, hence the ``type: ignore`` below.)"""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._request_lock = threading.RLock()
        super().__init__(*args, **kwargs)  # type: ignore[no-untyped-call]  # rclpy's, unannotated

    def take_data(self) -> Any:
        with self._request_lock:
            return super().take_data()  # type: ignore[no-untyped-call]  # rclpy's, unannotated

    def send_goal_async(self, *args: Any, **kwargs: Any) -> Future:
        with self._request_lock:
            future: Future = super().send_goal_async(*args, **kwargs)  # type: ignore[no-untyped-call]  # rclpy's
        return future

    def _cancel_goal_async(self, goal_handle: Any) -> Future:
        with self._request_lock:
            future: Future = super()._cancel_goal_async(goal_handle)  # type: ignore[no-untyped-call]  # rclpy's
        return future

    def _get_result_async(self, goal_handle: Any) -> Future:
        with self._request_lock:
            future: Future = super()._get_result_async(goal_handle)  # type: ignore[no-untyped-call]  # rclpy's
        return future
