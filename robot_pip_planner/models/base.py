"""Physical moves of an arm: a corner switch or an end flip.

A :class:`Move` names the links it changes (1-based, consecutive) and their
directions before and after, e.g. the corner switch ``NE -> EN`` of links 3, 4 or
the end flip ``E -> N`` of link 9.

Examples
--------
>>> m = Move((3, 4), "NE", "EN")
>>> m.inverse()
Move(links=(3, 4), from_dirs='EN', to_dirs='NE')
>>> m.to_json()
{'links': [3, 4], 'from': 'NE', 'to': 'EN'}
>>> str(m)
'links 3,4 NE->EN'
"""
from __future__ import annotations

from typing import NamedTuple

__all__ = ["Move"]


class Move(NamedTuple):
    """One move: the links it changes and their directions before and after."""

    links: tuple[int, ...]
    from_dirs: str
    to_dirs: str

    def inverse(self) -> "Move":
        """The move that undoes this one."""
        return Move(self.links, self.to_dirs, self.from_dirs)

    def to_json(self) -> dict:
        """The move as ``{"links": [...], "from": ..., "to": ...}``."""
        return {"links": list(self.links), "from": self.from_dirs, "to": self.to_dirs}

    @classmethod
    def from_json(cls, data: dict) -> "Move":
        """Inverse of :meth:`to_json`."""
        return cls(tuple(int(i) for i in data["links"]), str(data["from"]), str(data["to"]))

    def __str__(self) -> str:
        return f"links {','.join(map(str, self.links))} {self.from_dirs}->{self.to_dirs}"
