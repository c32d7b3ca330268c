"""The PIP engine: posets with inconsistent pairs and their cube complexes, with no
knowledge of robots.

``pip``           :class:`PIP`, the Hasse diagram plus minimal inconsistent pairs, and
                  the :class:`PIPView` protocol
``axioms``        the PIP axioms (section ``sec:combo``): checks and reduction to covers
``order``         each order algorithm once: Kahn (rounds, queue), transitive
                  reduction, union-find
``csr``           compressed adjacency arrays
``ideals``        order ideals, consistency, longest chains
``reroot``        rerooting a PIP at a vertex (Corollary ``cor:reroot``)
``intervals``     the interval poset B between two vertices, the normal cube path,
                  linear extensions (section ``sec:optimization``)
``cube_complex``  the cube complex X(P): vertices, cubes, f-vector
"""
from .pip import PIP, PIPView

__all__ = ["PIP", "PIPView"]
