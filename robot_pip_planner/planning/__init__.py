"""Optimal plans from a PIP: fewest moves, fewest steps, least time, Euclidean length.

``planner``    :func:`plan` and :class:`Plan`
``euclidean``  the CAT(0) geodesic of a plan (scipy, loaded only when asked for)
``geodesic``   the geodesic of a poset: the convex program, its solver, its certificate
``durations``  how long each move takes (per link, per kind, per element or generator)
``duration_forms``  the text and JSON forms of a duration model
``schedule``   least time with durations: the earliest-start schedule of ``B``
``timed``      a least-time plan of a model, tied back to its moves
"""
