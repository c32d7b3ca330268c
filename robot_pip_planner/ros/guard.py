"""No callback takes a node down: wrappers for service, subscription and timer callbacks,
and short messages that quote little of their input.

rclpy re-raises an exception escaping a callback from the executor's ``spin``, which
ends the node.  :func:`service` turns any exception of a service callback (plain or
``async``) into ``success: false`` with a short message: a
:class:`~robot_pip_planner.errors.PipPlannerError` (bad input) gives its own message, any
other exception ``internal error: ...`` and one log line.  :func:`callback` does the same
for subscriptions, timers and events (log, drop).  Messages never grow with the input:
every message passes through :func:`~robot_pip_planner.text.bounded_message`.

>>> bounded("goal", "home", 8)
'home'
"""
from __future__ import annotations

import functools
import inspect
from collections.abc import Callable
from typing import Any, Protocol, TypeVar, cast

from ..errors import InvalidInputError, PipPlannerError
from ..text import bounded_message, excerpt

__all__ = ["bounded", "service", "callback"]

#: A decorated method (the decorators keep its signature).
_F = TypeVar("_F", bound=Callable[..., Any])

def bounded(field: str, text: str, limit: int) -> str:
    """``text`` if it has at most ``limit`` characters, else an
    :class:`~robot_pip_planner.errors.InvalidInputError` naming ``field``."""
    if len(text) > limit:
        raise InvalidInputError(f"{field} {excerpt(text)} is too long (at most {limit} characters)")
    return text


class _Logging(Protocol):
    """What the decorated methods' ``self`` is: a node, or something with its logger."""

    def get_logger(self) -> Any: ...


def _report(node: _Logging, what: str, exc: BaseException) -> str:
    """Log an unexpected exception once; return the short message for the client."""
    text = bounded_message(f"{type(exc).__name__}: {exc}")
    node.get_logger().error(f"{what} failed: {text}")
    return f"internal error: {text}"


def _failed(node: _Logging, what: str, response: Any, exc: Exception) -> Any:
    """``response`` answering ``success: false`` for ``exc``."""
    response.success = False
    if isinstance(exc, PipPlannerError):
        response.message = bounded_message(str(exc))
    else:
        response.message = _report(node, what, exc)
    return response


def _passed(result: Any) -> Any:
    result.message = bounded_message(result.message)
    return result


def service(what: str) -> Callable[[_F], _F]:
    """Decorator of a node method ``(self, request, response)`` serving ``what``:
    an escaping exception becomes ``success: false`` with a short message; every
    message is passed through :func:`short`."""

    def wrap(method: _F) -> _F:
        if inspect.iscoroutinefunction(method):
            @functools.wraps(method)
            async def guarded_async(self: _Logging, request: Any, response: Any) -> Any:
                try:
                    return _passed(await method(self, request, response))
                except Exception as exc:  # noqa: BLE001 - the node must keep serving
                    return _failed(self, what, response, exc)
            return cast(_F, guarded_async)

        @functools.wraps(method)
        def guarded(self: _Logging, request: Any, response: Any) -> Any:
            try:
                return _passed(method(self, request, response))
            except Exception as exc:  # noqa: BLE001 - the node must keep serving
                return _failed(self, what, response, exc)
        return cast(_F, guarded)

    return wrap


def callback(what: str) -> Callable[[_F], _F]:
    """Decorator of a node method called by a subscription, timer or event: an
    escaping exception is logged once and the message dropped."""

    def wrap(method: _F) -> _F:
        @functools.wraps(method)
        def guarded(self: _Logging, *args: Any) -> Any:
            try:
                return method(self, *args)
            except Exception as exc:  # noqa: BLE001 - the node must keep running
                _report(self, what, exc)
                return None
        return cast(_F, guarded)

    return wrap
