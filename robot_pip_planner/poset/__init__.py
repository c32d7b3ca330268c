"""The PIP engine: posets with inconsistent pairs and their cube complexes, with no
knowledge of robots.

``pip``           :class:`PIP`, the Hasse diagram plus minimal inconsistent pairs
``ideals``        order ideals, consistency, longest chains
``reroot``        rerooting a PIP at a vertex (Corollary ``cor:reroot``)
``intervals``     the interval poset B between two vertices, the normal cube path,
                  linear extensions (section ``sec:algorithms``)
``cube_complex``  the cube complex X(P): vertices, cubes, f-vector
"""
from .pip import PIP

__all__ = ["PIP"]
