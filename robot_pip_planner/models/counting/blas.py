"""One BLAS thread while the counts multiply their many matrices.

numpy's OpenBLAS runs a large product on every core, and its worker threads then spin
for a while, waiting for the next one.  The counts (:mod:`.crt`) do dozens of products
with numpy work in between, so the spinning threads cost more CPU time than the
products save (on two cores, 5.4 s of CPU instead of 1.5 s for the products of the
tunnel at 2000 links, width 64) and take the other cores from other programs.
:func:`one_blas_thread` sets OpenBLAS to one thread and back, through the library's
own ``set_num_threads`` (as ``threadpoolctl`` does); with another BLAS, or where the
library cannot be found, it changes nothing.

>>> import numpy as np
>>> with one_blas_thread():
...     float((np.ones((300, 300)) @ np.ones((300, 300)))[0, 0]), set(openblas_threads()) <= {1}
(300.0, True)
"""
from __future__ import annotations

import ctypes
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from functools import cache

__all__ = ["one_blas_thread", "openblas_threads"]

#: ``(set, get)`` names of the thread count functions of OpenBLAS builds.
_FUNCTIONS = (("scipy_openblas_set_num_threads64_", "scipy_openblas_get_num_threads64_"),
              ("scipy_openblas_set_num_threads", "scipy_openblas_get_num_threads"),
              ("openblas_set_num_threads64_", "openblas_get_num_threads64_"),
              ("openblas_set_num_threads", "openblas_get_num_threads"))

_Counter = tuple[Callable[[int], None], Callable[[], int]]

class _Blocks:
    """The open :func:`one_blas_thread` blocks: how many, and the thread counts the first
    one found (behind a lock: blocks may open and close in several threads)."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.open = 0
        self.saved: list[int] = []


_BLOCKS = _Blocks()


@contextmanager
def one_blas_thread() -> Iterator[None]:
    """Run the block with OpenBLAS on one thread (see the module docstring).  Blocks may
    overlap, in threads or nested: the count is set back when the last one ends."""
    counters = _openblas_counters()
    with _BLOCKS.lock:
        if _BLOCKS.open == 0:
            _BLOCKS.saved = [get() for _, get in counters]
            for put, _ in counters:
                put(1)
        _BLOCKS.open += 1
    try:
        yield
    finally:
        with _BLOCKS.lock:
            _BLOCKS.open -= 1
            if _BLOCKS.open == 0:
                for (put, _), n in zip(counters, _BLOCKS.saved, strict=True):
                    put(n)


def openblas_threads() -> tuple[int, ...]:
    """The thread counts of the OpenBLAS libraries loaded in this process (none found:
    empty)."""
    return tuple(get() for _, get in _openblas_counters())


@cache
def _openblas_counters() -> tuple[_Counter, ...]:
    """The thread count functions of the OpenBLAS libraries loaded in this process
    (found in ``/proc/self/maps``; none elsewhere)."""
    try:
        with open("/proc/self/maps", encoding="utf-8") as maps:
            paths = sorted({line.split()[-1] for line in maps if "openblas" in line.rsplit("/", 1)[-1].lower()})
    except OSError:
        return ()
    found: list[_Counter] = []
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for put, get in _FUNCTIONS:
            if hasattr(lib, put) and hasattr(lib, get):
                getattr(lib, put).argtypes, getattr(lib, get).restype = [ctypes.c_int], ctypes.c_int
                found.append((getattr(lib, put), getattr(lib, get)))
                break
    return tuple(found)
