# The hexagonal metamorphic robot of the paper (section sec:prelim, first example):
# five hexagonal cells in a tunnel of width 3, starting horizontal in the lower right
# corner.  The hexagonal lattice is drawn by its dual, the triangular lattice, in axial
# coordinates [x, y]: the six neighbours of a cell are the offsets
#   D0 = [1, 0], D1 = [0, 1], D2 = [-1, 1], D3 = [-1, 0], D4 = [0, -1], D5 = [1, -1].
# Rows y = 0, 1, 2 form the tunnel; x = 0..7 its length.  A cell at a = c + Dk pivots
# around its neighbour c (which stays, label 1) to b = c + D(k+1) when the three cells
# that could obstruct the pivot are empty: d = a + b - c, beyond the edge ab, and the
# cells e = c + 2 Dk and f = c + 2 D(k+1) flanking d.  The trace is {a, b}; the support
# is {c, a, b, d, e, f}.  A pivot whose support leaves the tunnel does not exist, so the
# robot can neither pivot into the top row nor out of the lower right corner.
name: hexagonal metamorphic robot in a tunnel of width 3
description: five hexagonal cells pivoting around a neighbour when unobstructed
labels: [0, 1]
vertices:
  grid: [[0, 7], [0, 2]]
home:
  default: 0
  where:
    1: [[3, 0], [4, 0], [5, 0], [6, 0], [7, 0]]
generators:
  - name: pivot0
    cells: [[0, 0], [1, 0], [0, 1], [1, 1], [2, 0], [0, 2]]
    from: [1, 1, 0, 0, 0, 0]
    to:   [1, 0, 1, 0, 0, 0]
  - name: pivot1
    cells: [[0, 0], [0, 1], [-1, 1], [-1, 2], [0, 2], [-2, 2]]
    from: [1, 1, 0, 0, 0, 0]
    to:   [1, 0, 1, 0, 0, 0]
  - name: pivot2
    cells: [[0, 0], [-1, 1], [-1, 0], [-2, 1], [-2, 2], [-2, 0]]
    from: [1, 1, 0, 0, 0, 0]
    to:   [1, 0, 1, 0, 0, 0]
  - name: pivot3
    cells: [[0, 0], [-1, 0], [0, -1], [-1, -1], [-2, 0], [0, -2]]
    from: [1, 1, 0, 0, 0, 0]
    to:   [1, 0, 1, 0, 0, 0]
  - name: pivot4
    cells: [[0, 0], [0, -1], [1, -1], [1, -2], [0, -2], [2, -2]]
    from: [1, 1, 0, 0, 0, 0]
    to:   [1, 0, 1, 0, 0, 0]
  - name: pivot5
    cells: [[0, 0], [1, -1], [1, 0], [2, -1], [2, -2], [2, 0]]
    from: [1, 1, 0, 0, 0, 0]
    to:   [1, 0, 1, 0, 0, 0]
