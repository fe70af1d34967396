"""Forward and backward substitution over SuperLU's factor, compiled with numba.

``scipy.sparse.linalg.splu`` factorises Pr A Pc = L U (L unit lower, U upper; ``lu.L``, ``lu.U``,
``lu.perm_r``, ``lu.perm_c`` as scipy documents them: (Pr A)[perm_r[i]] = A[i], (A Pc)[:, perm_c[j]]
= A[:, j]). Its own ``solve`` runs the substitutions over its supernodal storage; on the 10⁵-DOF
girder's effective mass (minimum-degree order, 4.4 M factor non-zeros, columns of equal structure
1.2 wide on average, so hardly any dense blocks) that takes 7.7–9.7 ms, against 4.2 ms for one
streaming pass over the arrays of L and U (12 bytes a non-zero at 12.4 GB/s, measured on the
2-core test machine). :class:`TriangularFactor` copies the two triangles out
once and substitutes column by column, each pass one forward stream through its arrays: L by
columns in CSC, U by its columns from last to first (a backward pass over U's CSC arrays as stored
runs each short column forwards but jumps back between columns, which the hardware prefetcher does
not follow: 6–7 ms against 2.6 ms for the same non-zeros on the 10⁵ girder).

There it takes 5.2–6.4 ms (1.3–1.6×), a block of 8 right-hand sides 16–26 ms against 36–52 ms;
the forward half alone 2.5 ms, the backward half 2.9 ms (it multiplies by U's reciprocal
diagonal: a division in its chain cost ≈ 5 % more).

:class:`ConstraintColumns` splits a step's solve at its middle: the sparse columns of L⁻¹ P Gᵀ and
U⁻ᵀ P Gᵀ for the track basis rows G (non-zero on elimination-tree paths only) let the integrator
read the wheels' values after the forward substitution and subtract the contact forces' response
before the backward one — one solve per step instead of two (docs/solver.md, "One bridge solve
per step").

The kernels are compiled when this module is imported (≈ 0.4 s each, once) and cached on disk in
the user's cache directory (:func:`solver.compiled.cache_dir`; a ``NUMBA_CACHE_DIR`` of the user's
own wins), never next to this module; later imports load them (≈ 0.8 s in all with numba's own
import). Without a writable cache directory they are compiled in each process.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .compiled import compiled


#: perm, L's indptr, indices, data, U's indptr, indices, data, 1 / U's diagonal (int32 indices, float64)
_FACTOR = "int32[::1], int32[::1], int32[::1], float64[::1], int32[::1], int32[::1], float64[::1], float64[::1]"


#: L's (or U's) indptr, indices, data (int32, float64)
_TRIANGLE = "int32[::1], int32[::1], float64[::1]"


@compiled(f"void(int32[::1], {_TRIANGLE}, float64[::1], float64[::1])")
def forward_substitute(perm, lp, li, lx, b, y):  # pragma: no cover - compiled
    """y = L⁻¹ Pr b for one vector b (n,): the forward half of a solve (zeros of y are skipped)."""
    n = b.shape[0]
    for i in range(n):
        y[perm[i]] = b[i]
    for j in range(n):
        yj = y[j]
        if yj != 0.0:
            for p in range(lp[j], lp[j + 1]):
                y[li[p]] -= lx[p] * yj


@compiled(f"void(int32[::1], {_TRIANGLE}, float64[::1], float64[::1], float64[::1])")
def backward_substitute(perm, up, ui, ux, d_inv, y, x):  # pragma: no cover - compiled
    """x = Pc U⁻¹ y for one vector y (n,), which is overwritten: the backward half of a solve."""
    n = y.shape[0]
    for c in range(n):
        j = n - 1 - c
        yj = y[j] * d_inv[j]
        y[j] = yj
        for p in range(up[c], up[c + 1]):
            y[ui[p]] -= ux[p] * yj
    for i in range(n):
        x[i] = y[perm[i]]


@compiled(f"void({_FACTOR}, float64[:, ::1], float64[:, ::1])")
def _solve_block(perm, lp, li, lx, up, ui, ux, d_inv, b, x):  # pragma: no cover - compiled
    """X = A⁻¹ B for a block B (n, k), C order, as :func:`forward_substitute` then
    :func:`backward_substitute`, all columns in one pass."""
    n, k = b.shape
    y = np.empty((n, k))
    for i in range(n):
        for c in range(k):
            y[perm[i], c] = b[i, c]
    for j in range(n):
        nonzero = False
        for c in range(k):
            nonzero = nonzero or y[j, c] != 0.0
        if nonzero:
            for p in range(lp[j], lp[j + 1]):
                i, v = li[p], lx[p]
                for c in range(k):
                    y[i, c] -= v * y[j, c]
    for q in range(n):
        j = n - 1 - q
        for c in range(k):
            y[j, c] *= d_inv[j]
        for p in range(up[q], up[q + 1]):
            i, v = ui[p], ux[p]
            for c in range(k):
                y[i, c] -= v * y[j, c]
    for i in range(n):
        for c in range(k):
            x[i, c] = y[perm[i], c]


@compiled("void(int32[::1], int32[::1], int32[::1])")
def _etree(ap, ai, parent):  # pragma: no cover - compiled
    """The elimination tree of a symmetric matrix from its CSC pattern (ap, ai) (both triangles or
    the upper one): ``parent[j]`` the parent of node j, −1 for a root: Liu's algorithm with path
    compression, as CSparse's ``cs_etree`` (T. A. Davis, Direct Methods for Sparse Linear Systems,
    SIAM 2006; chapter to verify). The non-zeros of the Cholesky (or symmetric LU) factor's column j lie on the
    path from j to its root, and so do those of L⁻¹ b for b = e_j."""
    n = ap.shape[0] - 1
    ancestor = np.full(n, -1, dtype=np.int32)
    for k in range(n):
        parent[k] = -1
        for p in range(ap[k], ap[k + 1]):
            i = ai[p]
            while i != -1 and i < k:
                nxt = ancestor[i]
                ancestor[i] = k
                if nxt == -1:
                    parent[i] = k
                i = nxt


@compiled("int64(int32[::1], int32[::1], int64, int64, int64[::1], int64, int32[::1], int64)")
def _reach(parent, bi, b0, b1, mark, stamp, out, o0):  # pragma: no cover - compiled
    """The union of the elimination-tree paths from the nodes ``bi[b0:b1]`` to their roots, written
    unsorted into ``out[o0:]``; returns its size: the rows where L⁻¹ b (and U⁻ᵀ b) can be non-zero for
    b with non-zeros there (J. R. Gilbert, "Predicting structure in sparse matrix computations",
    SIAM J. Matrix Anal. Appl., 1994; volume and pages to verify). ``mark`` (n,)
    holds ``stamp`` for nodes already found (a new stamp per call). (Offsets, not slices: numba
    passes a slice to a function typed for contiguous arrays as a copy.)"""
    count = 0
    for q in range(b0, b1):
        i = bi[q]
        while i != -1 and mark[i] != stamp:
            mark[i] = stamp
            out[o0 + count] = i
            count += 1
            i = parent[i]
    return count


@compiled("int64(int32[::1], int64[::1], int32[::1], int64[::1], int64)")
def _reach_sizes(parent, bp, bi, sizes, cap):  # pragma: no cover - compiled
    """``sizes[k]`` = the size of :func:`_reach` of column k of the right-hand sides' pattern (bp, bi)
    (CSC); returns their sum, or −1 as soon as it exceeds ``cap`` (a banded factor's reaches run to
    the last row: counting them all would cost n_b·N/2 steps)."""
    n = parent.shape[0]
    mark = np.full(n, -1, dtype=np.int64)
    out = np.empty(n, dtype=np.int32)
    total = 0
    for k in range(bp.shape[0] - 1):
        sizes[k] = _reach(parent, bi, bp[k], bp[k + 1], mark, k, out, 0)
        total += sizes[k]
        if total > cap:
            return -1
    return total


@compiled(f"void(int32[::1], {_TRIANGLE}, {_TRIANGLE}, float64[::1], int64[::1], int32[::1], float64[::1], "
          "int64[::1], int32[::1], float64[::1], float64[::1])")
def _sparse_columns(parent, lp, li, lx, tp, ti, tx, d_inv, bp, bi, bx, op, oi, wx, vx):  # pragma: no cover - compiled
    """Column k of W = L⁻¹ B and of V = U⁻ᵀ B, on the same rows, into CSC (op, oi, wx) and (op, oi, vx)
    (op from :func:`_reach_sizes`; rows sorted): L's strictly lower part (lp, li, lx) (unit diagonal),
    Uᵀ's strictly lower part (tp, ti, tx) and the reciprocals ``d_inv`` of U's diagonal; B in CSC (bp, bi, bx). Each column
    substitutes over its reach only, in increasing order (a topological order of a lower-triangular
    graph)."""
    n = d_inv.shape[0]
    mark = np.full(n, -1, dtype=np.int64)
    work = np.zeros(n)
    for k in range(bp.shape[0] - 1):
        o0 = op[k]
        count = _reach(parent, bi, bp[k], bp[k + 1], mark, k, oi, o0)
        rows = oi[o0:o0 + count]
        rows.sort()
        for triangle in range(2):
            for q in range(bp[k], bp[k + 1]):
                work[bi[q]] += bx[q]
            for q in range(count):
                j = rows[q]
                if triangle == 0:
                    yj = work[j]
                    for p in range(lp[j], lp[j + 1]):
                        work[li[p]] -= lx[p] * yj
                    wx[o0 + q] = yj
                else:
                    yj = work[j] * d_inv[j]
                    for p in range(tp[j], tp[j + 1]):
                        work[ti[p]] -= tx[p] * yj
                    vx[o0 + q] = yj
                work[j] = 0.0


@compiled("void(int64[::1], int32[::1], float64[::1], int64[::1], float64[::1], float64[::1])")
def _column_dots(cp, ci, cx, cols, y, out):  # pragma: no cover - compiled
    """out[k] = C[:, cols[k]]ᵀ y for a CSC matrix C (cp, ci, cx)."""
    for k in range(cols.shape[0]):
        c = cols[k]
        acc = 0.0
        for p in range(cp[c], cp[c + 1]):
            acc += cx[p] * y[ci[p]]
        out[k] = acc


@compiled("void(int64[::1], int32[::1], float64[::1], int64[::1], float64[::1], float64[::1])")
def _column_updates(cp, ci, cx, cols, coef, y):  # pragma: no cover - compiled
    """y −= Σ_k coef[k] C[:, cols[k]] for a CSC matrix C (cp, ci, cx), in place."""
    for k in range(cols.shape[0]):
        c, f = cols[k], coef[k]
        if f != 0.0:
            for p in range(cp[c], cp[c + 1]):
                y[ci[p]] -= f * cx[p]


@compiled("void(int64[::1], int32[::1], float64[::1], int64[::1], int32[::1], float64[::1], int64[::1], int64[::1], "
          "float64[::1], float64[:, ::1])")
def _column_products(vp, vi, vx, wp, wi, wx, rows, cols, work, out):  # pragma: no cover - compiled
    """out[a, b] = V[:, rows[a]]ᵀ W[:, cols[b]] for CSC matrices V, W of n rows; ``work`` (n,) zeros
    (left zero)."""
    for a in range(rows.shape[0]):
        r = rows[a]
        for p in range(vp[r], vp[r + 1]):
            work[vi[p]] = vx[p]
        for b in range(cols.shape[0]):
            c = cols[b]
            acc = 0.0
            for p in range(wp[c], wp[c + 1]):
                acc += wx[p] * work[wi[p]]
            out[a, b] = acc
        for p in range(vp[r], vp[r + 1]):
            work[vi[p]] = 0.0


class TriangularFactor:
    """``solve(b)`` (b (n,) or (n, k)) by substitution over the triangles of a SuperLU factor.

    ``lu``: ``scipy.sparse.linalg.splu`` of A with its row order equal to its column order
    (symmetric mode without pivoting: ``lu.perm_r == lu.perm_c``; else ValueError). Stored: L's
    strictly lower part in CSC, U's strictly upper part in CSC with its columns last to first, U's
    diagonal, the permutation — about the non-zeros of the factor, 12 bytes each; ``lu`` itself is
    not kept. The result agrees with ``lu.solve(b)`` to round-off (the same operations, in another
    order of the updates).
    """

    def __init__(self, lu, A=None):
        if not np.array_equal(lu.perm_r, lu.perm_c):
            raise ValueError("the factor's row and column permutations differ (pivoting)")
        self.perm = np.ascontiguousarray(lu.perm_c, dtype=np.int32)
        L = sp.tril(lu.L, -1, format="csc")
        U = sp.csc_matrix(lu.U)
        self.d_inv = 1.0 / U.diagonal()  # multiplied, not divided by: a division's latency in the backward pass's chain
        U = sp.triu(U, 1, format="csc")[:, ::-1].tocsc()
        for T in (L, U):
            T.eliminate_zeros()
        self.l, self.u = ((T.indptr.astype(np.int32), T.indices.astype(np.int32),
                           np.ascontiguousarray(T.data, dtype=float)) for T in (L, U))
        self.parent = None if A is None else self._elimination_tree(A)

    def _elimination_tree(self, A) -> np.ndarray:
        """The elimination tree of P A Pᵀ (:func:`_etree`): (n,) int32 parents, −1 at roots."""
        A = sp.csc_matrix(A)
        inverse = np.empty_like(self.perm)
        inverse[self.perm] = np.arange(self.perm.size, dtype=np.int32)
        Ap = sp.csc_matrix(A[inverse][:, inverse])
        parent = np.empty(self.perm.size, dtype=np.int32)
        _etree(Ap.indptr.astype(np.int32), Ap.indices.astype(np.int32), parent)
        return parent

    def solve(self, b: np.ndarray) -> np.ndarray:
        """A⁻¹ b, b (n,) or (n, k), as a new float array of b's shape."""
        b = np.ascontiguousarray(b, dtype=float)
        if b.ndim == 1:
            return self.backward(self.forward(b))
        x = np.empty_like(b)
        _solve_block(self.perm, *self.l, *self.u, self.d_inv, b, x)
        return x

    def forward(self, b: np.ndarray) -> np.ndarray:
        """y = L⁻¹ Pr b (b (n,)), a new array: the first half of :meth:`solve`."""
        y = np.empty(b.shape[0])
        forward_substitute(self.perm, *self.l, np.ascontiguousarray(b, dtype=float), y)
        return y

    def backward(self, y: np.ndarray) -> np.ndarray:
        """A⁻¹ b = Pc U⁻¹ y from y = :meth:`forward` (b), as a new array; ``y`` is overwritten."""
        x = np.empty(y.shape[0])
        backward_substitute(self.perm, *self.u, self.d_inv, y, x)
        return x


#: :class:`ConstraintColumns` are kept when W and V together hold at most this many times the
#: factor's non-zeros (their memory, and the flops of building them, then stay of the factor's order).
#: Minimum-degree factors of decks and grillages stay far below it (0.34 on the 10⁵-DOF girder); the
#: banded factor of a long, thin beam, whose columns of L⁻¹ reach the last row, is refused.
COLUMNS_MAX_RATIO = 1.0


class ConstraintColumns:
    """One solve of A per step for a step that corrects its predictor with a few columns of A⁻¹ Gᵀ.

    A = Prᵀ L U Pcᵀ (:class:`TriangularFactor`, Pr = Pc = P); G (n_b × N) the track basis rows. With
    y = L⁻¹ P b (:meth:`TriangularFactor.forward`),

    * (G A⁻¹ b)[j] = g_jᵀ Pᵀ U⁻¹ y = V[:, j]ᵀ y, V = U⁻ᵀ P Gᵀ (:meth:`values`);
    * A⁻¹ (b − Gᵀ r) = Pᵀ U⁻¹ (y − W r), W = L⁻¹ P Gᵀ (:meth:`subtract`, then :meth:`backward`).

    So a step that needs the predicted track values at the wheels and then subtracts the contact
    forces' response runs one forward and one backward substitution instead of two full solves;
    the few columns of W, V under the wheels cost ~10⁴ flops. W and V are sparse: a column is
    non-zero only on the paths from g_j's non-zeros up the elimination tree — ~1.3·10³ of 1.04·10⁵
    rows on the 10⁵-DOF girder's minimum-degree factor (1.44 M non-zeros each, 29 MB in all, for
    1 095 basis functions). A banded factor (natural order of a long
    thin viaduct) has reaches to the last row: :meth:`build` then refuses (None) rather than
    store more than the factor itself. Results agree with the two solves to round-off (the same
    products, summed in another order).
    """

    def __init__(self, factor: TriangularFactor, W: tuple, V: tuple):
        self.factor, self.W, self.V = factor, W, V

    @property
    def nbytes(self) -> int:
        """Bytes held by W and V (which share their row indices)."""
        return sum(a.nbytes for a in (*self.W, self.V[2]))

    @classmethod
    def build(cls, factor: TriangularFactor, G, max_entries: int | None = None) -> "ConstraintColumns | None":
        """W and V for the rows of ``G`` (n_b × N, sparse or dense); None when together they would hold
        more than ``max_entries`` non-zeros (default: :data:`COLUMNS_MAX_RATIO` times the factor's), or when
        the factor has no elimination tree (made without A)."""
        if factor.parent is None:
            return None
        if max_entries is None:
            max_entries = COLUMNS_MAX_RATIO * (factor.l[2].size + factor.u[2].size + 2 * factor.d_inv.size)
        B = sp.csc_matrix(sp.csr_matrix(G).T)  # Gᵀ (N × n_b), a view of G's arrays
        B = sp.csc_matrix((B.data.copy(), factor.perm[B.indices], B.indptr.copy()), shape=B.shape)  # P Gᵀ
        bp, bi, bx = B.indptr.astype(np.int64), B.indices.astype(np.int32), np.ascontiguousarray(B.data, dtype=float)
        sizes = np.empty(B.shape[1], dtype=np.int64)
        total = _reach_sizes(factor.parent, bp, bi, sizes, int(max_entries // 2))
        if total < 0:
            return None
        n = factor.d_inv.size
        Ut = sp.csc_matrix((factor.u[2], factor.u[1], factor.u[0]), shape=(n, n))[:, ::-1].T.tocsc()  # strict Uᵀ
        op = np.zeros(B.shape[1] + 1, dtype=np.int64)
        np.cumsum(sizes, out=op[1:])
        oi, wx, vx = np.empty(total, dtype=np.int32), np.empty(total), np.empty(total)
        _sparse_columns(factor.parent, *factor.l, Ut.indptr.astype(np.int32), Ut.indices.astype(np.int32),
                        np.ascontiguousarray(Ut.data), factor.d_inv, bp, bi, bx, op, oi, wx, vx)
        return cls(factor, (op, oi, wx), (op, oi, vx))

    def forward(self, b: np.ndarray) -> np.ndarray:
        """y = L⁻¹ P b: the state :meth:`values`, :meth:`subtract` and :meth:`backward` work on."""
        return self.factor.forward(b)

    def values(self, y: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """(G A⁻¹ b)[cols] for y = :meth:`forward` (b); ``cols`` (k,) basis indices."""
        cols = np.ascontiguousarray(cols, dtype=np.int64).ravel()
        out = np.empty(cols.size)
        _column_dots(*self.V, cols, y, out)
        return out

    def subtract(self, y: np.ndarray, cols: np.ndarray, coef: np.ndarray) -> None:
        """y ← y − W r with r = Σ_k coef[k] e_{cols[k]} (basis space): y becomes L⁻¹ P (b − Gᵀ r)."""
        _column_updates(*self.W, np.ascontiguousarray(cols, dtype=np.int64).ravel(),
                        np.ascontiguousarray(coef, dtype=float).ravel(), y)

    def backward(self, y: np.ndarray) -> np.ndarray:
        """A⁻¹ b from y = L⁻¹ P b (``y`` is overwritten)."""
        return self.factor.backward(y)

    def flexibility(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """F[rows][:, cols] of the track flexibility F = G A⁻¹ Gᵀ: F[i, j] = g_iᵀ Pᵀ U⁻¹ L⁻¹ P g_j =
        V[:, i]ᵀ W[:, j], ~10³ flops an entry, where a column of F by a solve costs a pass over
        the factor (:class:`solver.flexibility.TrackFlexibility` computes the entries it reads)."""
        rows = np.ascontiguousarray(rows, dtype=np.int64)
        cols = np.ascontiguousarray(cols, dtype=np.int64)
        out = np.empty((rows.size, cols.size))
        _column_products(*self.V, *self.W, rows, cols, np.zeros(self.factor.d_inv.size), out)
        return out
