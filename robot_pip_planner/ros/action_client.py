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

from rclpy.action import ActionClient

__all__ = ["SafeActionClient"]


class SafeActionClient(ActionClient):
    """:class:`rclpy.action.ActionClient` with the send/receive race closed."""

    def __init__(self, *args, **kwargs) -> None:
        self._request_lock = threading.RLock()
        super().__init__(*args, **kwargs)

    def take_data(self):
        with self._request_lock:
            return super().take_data()

    def send_goal_async(self, *args, **kwargs):
        with self._request_lock:
            return super().send_goal_async(*args, **kwargs)

    def _cancel_goal_async(self, goal_handle):
        with self._request_lock:
            return super()._cancel_goal_async(goal_handle)

    def _get_result_async(self, goal_handle):
        with self._request_lock:
            return super()._get_result_async(goal_handle)
