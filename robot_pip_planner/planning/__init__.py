"""Optimal plans from a PIP: fewest moves, fewest steps, least time, Euclidean length.

``planner``    :func:`plan` and :class:`Plan`
``euclidean``  the CAT(0) geodesic of a plan (scipy, loaded only when asked for)
``geodesic``   the geodesic of a poset: the convex program, its solver, its certificate
"""
