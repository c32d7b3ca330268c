"""Solves with grounded weighted graph Laplacians, the matrices of every Newton system
of the geodesic program.

A *grounded Laplacian* on nodes ``0 .. k-1`` has, for every edge ``(u, v)`` of weight
``c``, ``c`` added at ``(u, u)`` and ``(v, v)`` and ``-c`` at ``(u, v)`` and ``(v, u)``;
an edge to the ground (``v = -1``) adds only ``c`` at ``(u, u)``.  With every connected
component touching the ground and positive weights it is symmetric positive definite.
:class:`GroundedLaplacian` factorises it with SuperLU in symmetric mode (no pivoting,
which a positive definite matrix does not need) after a fill-reducing ordering
(multiple minimum degree on ``A + A^T``) computed once for the sparsity pattern and
reused for every new set of weights.  Nodes of an independent set (no edge between
two of them) can be eliminated first: they leave the Schur complement on the other
nodes, a smaller matrix with the same solution.

Examples
--------
A path ``ground - 0 - 1`` with weights 1 and 2: the matrix ``[[3, -2], [-2, 2]]``.

>>> lap = GroundedLaplacian(2, np.array([0, 0]), np.array([-1, 1]))
>>> lap.factor(np.array([1.0, 2.0]))
>>> lap.solve(np.array([1.0, 0.0])).round(12).tolist()
[1.0, 1.0]
"""
from __future__ import annotations

import numpy as np
import scipy.linalg
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .limits import Budget

__all__ = ["DENSE_FILL", "MAX_DENSE_NODES", "MIN_DENSE_NODES", "GroundedLaplacian"]

#: When a sparse factorisation fills in more than this fraction of the dense triangle,
#: later ones are dense Cholesky factorisations (LAPACK) ...
DENSE_FILL = 0.4
#: ... of matrices of order at least this (below, SuperLU is as fast) ...
MIN_DENSE_NODES = 3000
#: ... and at most this (8 bytes per entry: 6000 is 288 MB).
MAX_DENSE_NODES = 6000

_SYMMETRIC = {"diag_pivot_thresh": 0.0, "options": {"SymmetricMode": True}}


class GroundedLaplacian:
    """The grounded Laplacian of edges ``tails[k] - heads[k]`` (``-1``: the ground) on
    ``num_nodes`` nodes, refactorised for each weight vector by :meth:`factor`.

    ``eliminate``: a mask of nodes, no two joined by an edge, solved for last from the
    Schur complement on the others (their diagonal entries must stay positive).
    """

    def __init__(self, num_nodes: int, tails: np.ndarray, heads: np.ndarray,
                 eliminate: np.ndarray | None = None, budget: Budget | None = None) -> None:
        k = int(num_nodes)
        self.k = k
        self.budget = budget
        tails = np.asarray(tails, dtype=np.int64)
        heads = np.asarray(heads, dtype=np.int64)
        self.valid = (tails >= 0) | (heads >= 0)  # an edge from the ground to itself adds nothing
        tails, heads = tails[self.valid], heads[self.valid]
        inner = (tails >= 0) & (heads >= 0)
        self.tails, self.heads = tails, heads
        self.inner = inner
        self.u, self.v = tails[inner], heads[inner]
        self.ends = np.where(tails >= 0, tails, heads)  # every edge's diagonal entries
        elim = np.zeros(k, bool) if eliminate is None else np.asarray(eliminate, bool)
        self.keep = np.flatnonzero(~elim)
        self.gone = np.flatnonzero(elim)
        pos = np.full(k, -1, dtype=np.int64)
        pos[self.keep] = np.arange(len(self.keep))
        pos[self.gone] = np.arange(len(self.gone))
        self.pos = pos
        self.elim = elim
        self._perm: np.ndarray | None = None
        self._lu: spla.SuperLU | None = None
        self._bridge: sp.csr_matrix | None = None
        self._gone_diag = np.zeros(0)
        self._permuted = False
        self._dense: tuple[np.ndarray, bool] | None = None

    @property
    def fill(self) -> int:
        """Nonzeros of the last factorisation (0 before the first)."""
        return 0 if self._lu is None else int(self._lu.L.nnz + self._lu.U.nnz)

    def factor(self, weights: np.ndarray) -> None:
        """Factorise the Laplacian of the edges with these weights (one per edge)."""
        weights = np.asarray(weights, dtype=float)[self.valid]
        k, pos, elim = self.k, self.pos, self.elim
        diag = np.bincount(self.ends, weights, k)
        both = self.inner & (self.tails >= 0)
        diag += np.bincount(self.heads[both], weights[both], k)
        wi = weights[self.inner]
        u, v = self.u, self.v
        kk = ~elim[u] & ~elim[v]
        nk = len(self.keep)
        S = sp.csr_matrix((-wi[kk], (pos[u[kk]], pos[v[kk]])), shape=(nk, nk))
        S = S + S.T + sp.diags(diag[self.keep])
        if len(self.gone):
            S = S - self._schur_term(diag, wi, u, v)
        self._factorise(S.tocsc())

    def _schur_term(self, diag: np.ndarray, wi: np.ndarray, u: np.ndarray, v: np.ndarray) -> sp.csr_matrix:
        """``A_ke A_ee^{-1} A_ek`` for the eliminated nodes ``e`` (a diagonal ``A_ee``)."""
        pos, elim = self.pos, self.elim
        ue = elim[u]
        ve = elim[v]
        cross = ue ^ ve
        gone_node = np.where(ue, u, v)[cross]
        kept_node = np.where(ue, v, u)[cross]
        B = sp.csr_matrix((-wi[cross], (pos[gone_node], pos[kept_node])), shape=(len(self.gone), len(self.keep)))
        self._gone_diag = diag[self.gone]
        self._bridge = B
        result: sp.csr_matrix = (B.T @ sp.diags(1.0 / self._gone_diag) @ B).tocsr()
        return result

    def _factorise(self, S: sp.csc_matrix) -> None:
        if self._dense is not None or self._go_dense():
            if self.budget is not None:
                self.budget.check_fill(S.shape[0] ** 2)
            self._dense = scipy.linalg.cho_factor(S.toarray(), check_finite=False)
            return
        if self._perm is None:  # the first time: SuperLU orders (and permutes) itself
            lu = spla.splu(S, permc_spec="MMD_AT_PLUS_A", **_SYMMETRIC)
            self._perm = np.argsort(lu.perm_c)
            self._permuted = False
        else:  # then the same ordering, applied here, is not computed again
            p = self._perm
            lu = spla.splu(S[p][:, p].tocsc(), permc_spec="NATURAL", **_SYMMETRIC)
            self._permuted = True
        self._lu = lu
        if self.budget is not None:
            self.budget.check_fill(self.fill)

    def solve(self, b: np.ndarray) -> np.ndarray:
        """The solution ``x`` of ``A x = b`` for the last factorisation."""
        if self._lu is None:  # pragma: no cover - factor() always comes first
            raise AssertionError("solve() before factor()")
        b = np.asarray(b, dtype=float)
        bk = b[self.keep]
        bridge = self._bridge
        if bridge is not None:
            bk = bk - bridge.T @ (b[self.gone] / self._gone_diag)
        xk = self._lu_solve(bk)
        x = np.empty(self.k)
        x[self.keep] = xk
        if bridge is not None:
            x[self.gone] = (b[self.gone] - bridge @ xk) / self._gone_diag
        return x

    def _go_dense(self) -> bool:
        """After a first sparse factorisation, whether the next ones should be dense."""
        k = len(self.keep)
        return (self._lu is not None and MIN_DENSE_NODES <= k <= MAX_DENSE_NODES
                and self.fill / 2 > DENSE_FILL * k * k / 2)

    def _lu_solve(self, b: np.ndarray) -> np.ndarray:
        if self._dense is not None:
            out: np.ndarray = scipy.linalg.cho_solve(self._dense, b, check_finite=False)
            return out
        lu, p = self._lu, self._perm
        assert lu is not None and p is not None
        if not self._permuted:
            return np.asarray(lu.solve(b))
        out = np.empty(len(b))
        out[p] = lu.solve(b[p])
        return out
