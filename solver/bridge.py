"""The bridge as the time integrator sees it: full FE or modal superposition.

Both representations are a linear system in generalised coordinates x,

    M ẍ + C ẋ + K x = P,      bridge DOFs u = Φ x,

with Φ = I for the full model and Φ = mass-normalised mode shapes (n × N)
for the modal one (then M = I, K = diag(ω²), and C = Φᵀ C_FE Φ — or, with a
modal damping ratio ζ, C = diag(2ζω_k) + Φᵀ C_dashpot Φ: see :class:`ModalModel`).
The integrator only ever needs products with M, C, K, one factorisation of
M̄ = M + (Δt/2) C + (Δt²/4) K, and Φ to return to bridge DOFs. The elastic force K x of the
full model is formed from the members' deformations (:meth:`BridgeSystem.internal_force`),
not by the assembled product, which loses its accuracy on fine meshes (docs/solver.md,
"Internal forces").
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import reverse_cuthill_mckee

from . import compiled
from .errors import SolverError
from .modal import modal


def damping_ratio(zeta, **at) -> float:
    """``zeta`` as a float when it is a damping ratio (fraction of critical damping): a finite number
    ≥ 0; else a SolverError on the field ``zeta`` (``at``: entity, prefix, … of the fault)."""
    ok = isinstance(zeta, (int, float, np.floating)) and not isinstance(zeta, bool) and math.isfinite(zeta)
    if not (ok and zeta >= 0):
        raise SolverError(f"damping ratio must be a finite number ≥ 0, got {zeta!r}", field="zeta", value=zeta,
                          accepted="a finite number ≥ 0 (fraction of critical damping)", **at)
    return float(zeta)


@dataclass(frozen=True)
class FullModel:
    """Integrate the assembled FE model as it is (the default)."""


@dataclass(frozen=True)
class ModalModel:
    """Integrate N modes: give ``n_modes``, or ``f_max`` (Hz) to keep every mode up to it.

    ``zeta`` (fraction of critical damping, ≥ 0; None: the structure's own damping): the same
    damping ratio in every kept mode, as EN 1991-2 Table 6.6 gives it for a modal analysis
    (clause 6.4.6.3.1: the clause number is to verify). The modal damping matrix is then diag(2ζω_k) + Φᵀ C_dashpot Φ: the structure's
    Rayleigh damping αM + βK is replaced (its modal image αI + β diag(ω²) gives mode k the
    ratio α/(2ω_k) + βω_k/2, not ζ), its discrete dashpots are kept — they are devices at given
    joints (bearings, dampers) with their own coupling of the modes, not a stand-in for the
    structural damping the ratio describes. Without ``zeta``: Φᵀ C Φ of the whole damping matrix.
    """

    n_modes: int | None = None
    f_max: float | None = None
    zeta: float | None = None

    def __post_init__(self):
        at = dict(entity="modal", prefix="modal bridge")
        if self.n_modes is None and self.f_max is None:
            raise SolverError("give the number of modes or a cut-off frequency", field="n_modes",
                              accepted="n_modes or f_max", **at)
        if self.n_modes is not None and not (isinstance(self.n_modes, int) and self.n_modes >= 1):
            raise SolverError(f"number of modes must be a whole number ≥ 1, got {self.n_modes!r}", field="n_modes",
                              value=self.n_modes, accepted="a whole number ≥ 1", **at)
        if self.f_max is not None and not (isinstance(self.f_max, (int, float)) and self.f_max > 0):
            raise SolverError(f"cut-off frequency must be a number > 0 Hz, got {self.f_max!r}", field="f_max",
                              value=self.f_max, accepted="a number > 0 (Hz)", **at)
        if self.zeta is not None:
            damping_ratio(self.zeta, **at)


Representation = FullModel | ModalModel


def block_ordering(A: sp.spmatrix, dof_block: np.ndarray) -> np.ndarray:
    """A fill-reducing DOF order that keeps each joint's DOFs together.

    Reverse Cuthill–McKee on the joint graph, the DOFs of a joint kept in their
    order. Factorised in this order (see :class:`Factorised`), the contiguous
    joint blocks form supernodes: on a 1800-DOF girder the back-substitution
    takes 46 µs against 220 µs with SuperLU's own ordering at the same fill.
    """
    coo = A.tocoo()
    nb = int(dof_block.max()) + 1
    graph = sp.csr_matrix((np.ones(coo.nnz), (dof_block[coo.row], dof_block[coo.col])), shape=(nb, nb))
    rank = np.empty(nb, dtype=np.intp)
    rank[reverse_cuthill_mckee(graph, symmetric_mode=True)] = np.arange(nb)
    return np.lexsort((np.arange(len(dof_block)), rank[dof_block]))


#: From this size on, SuperLU's own minimum-degree ordering is tried as well.
MMD_TRY_FROM = 5000
#: ... and kept when its factor has at most this fraction of the banded factor's non-zeros.
MMD_FILL_RATIO = 0.67


class Factorised:
    """A factorised symmetric positive definite matrix with ``solve(b)`` for b (n,) or (n, k).

    Sparse input comes in :func:`block_ordering` and is factorised by SuperLU
    in symmetric mode without a column permutation of its own: for long, thin
    bridge models the profile is small and the joint blocks form supernodes.
    For large models SuperLU's minimum-degree ordering is tried too and kept
    when it needs clearly less fill (wide decks, grillages: measured on a
    10⁵-DOF 16-girder deck, 3.8 M against 10.4 M factor non-zeros and 12 ms
    against 41 ms per solve). From :data:`solver.compiled.COMPILED_FROM` DOFs on, the solves run over the factor's
    triangles copied out of SuperLU (:class:`~solver.triangular.TriangularFactor`, compiled kernels;
    8.3 → 5.9 ms per solve on that deck), below it SuperLU's own ``solve``. Dense input: Cholesky.
    """

    #: The factor's triangles (:class:`~solver.triangular.TriangularFactor`) when the solves run over them, else None.
    triangles = None
    _lu = _copied = None  # the sparse factor; its triangles copied for the step kernels

    def __init__(self, A, what: str):
        try:
            if sp.issparse(A):
                A = sp.csc_matrix(A)
                lu = self._splu(A, "NATURAL")
                if A.shape[0] >= MMD_TRY_FROM:
                    mmd = self._splu(A, "MMD_AT_PLUS_A")
                    if mmd.L.nnz + mmd.U.nnz < MMD_FILL_RATIO * (lu.L.nnz + lu.U.nnz):
                        lu = mmd
                self.triangles = self._triangular(lu, A) if A.shape[0] >= compiled.COMPILED_FROM else None
                self.solve = lu.solve if self.triangles is None else self.triangles.solve
                self._lu = lu if self.triangles is None else None  # else not kept: the triangles hold it
            else:
                cho = la.cho_factor(np.asarray(A))
                self.solve = lambda b: la.cho_solve(cho, b)
        except (RuntimeError, la.LinAlgError) as exc:
            raise SolverError(f"{what} is singular or not positive definite: {exc}") from exc

    def triangular(self):
        """The factor's triangles (:class:`~solver.triangular.TriangularFactor`, without the elimination
        tree; made on first call, then kept) for the compiled step kernels (:mod:`solver.step_kernels`);
        None for a dense (modal) matrix or a pivoted factor."""
        if self.triangles is not None:
            return self.triangles
        if self._copied is None and self._lu is not None:
            self._copied = self._triangular(self._lu)
        return self._copied

    @staticmethod
    def _triangular(lu, A=None):
        """The factor's triangles for the compiled substitutions (:class:`~solver.triangular.TriangularFactor`,
        with the elimination tree of ``A`` when given); None if its rows were pivoted. numba is
        imported here, not with this module: small models never pay its import."""
        from .triangular import TriangularFactor

        try:
            return TriangularFactor(lu, A)
        except ValueError:
            return None

    @staticmethod
    def _splu(A, permc_spec: str):
        return spla.splu(A, permc_spec=permc_spec, diag_pivot_thresh=0.0, options={"SymmetricMode": True})


@dataclass(frozen=True)
class BridgeSystem:
    """Generalised-coordinate bridge system (see module docstring).

    Attributes
    ----------
    M, C, K : (N × N) sparse (full model) or dense (modal).
    P : (N,) dead load in generalised coordinates (N).
    Phi : None for the full model, else (n × N) dense mode shapes.
    order : full model: the bridge DOF held by each generalised coordinate
        (x = u[order], the :func:`block_ordering`); None for the modal model.
    freq_hz : natural frequencies kept (modal only; empty for full).
    stiffness_force : ``force(x)`` → K x in the generalised coordinates, from member deformations
        (:meth:`~solver.assembly.AssembledStructure.internal_force_operator` with ``order``), for a
        full model on a fine mesh (``AssembledStructure.fine_mesh``); None: the product K x.
    """

    M: object
    C: object
    K: object
    P: np.ndarray
    Phi: np.ndarray | None
    order: np.ndarray | None
    freq_hz: np.ndarray
    stiffness_force: Callable[[np.ndarray], np.ndarray] | None = field(default=None, repr=False, compare=False)
    _pairs: dict = field(default_factory=dict, repr=False, compare=False)

    def internal_force(self, x: np.ndarray) -> np.ndarray:
        """Elastic force K x (N) in generalised coordinates, x (N,) or (N, k).

        Full model on a fine mesh: summed from the members' end forces, each formed from the
        member's deformation (its ends' motion less its rigid motion), so that the rigid part of
        x — which the large entries of K (≈ 12EI/h³) multiply in the assembled product — never
        enters the rounding (docs/solver.md, "Internal forces"). Otherwise (and modal): K x.
        """
        if self.stiffness_force is None:
            return self.K @ x
        return self.stiffness_force(x)

    def pair_product(self, name: str, a: np.ndarray, x: np.ndarray, scale: float) -> np.ndarray:
        """A a + scale · K x with A the system's matrix ``name`` ("M" or "C"), K x as
        :meth:`internal_force` forms it. Without a deformation-based K x, one product with the
        stacked [A, scale·K] (built on first use, kept per (name, scale)): a step's loop calls this
        once, and one sparse product over both is faster than two (44 → 32 µs on the paper example)."""
        if self.stiffness_force is not None:
            return getattr(self, name) @ a + scale * self.internal_force(x)
        op = self._pairs.get((name, scale))
        if op is None:
            A, K = getattr(self, name), scale * self.K
            op = sp.hstack([A, K]).tocsr() if sp.issparse(A) else np.hstack([A, K])
            self._pairs[(name, scale)] = op
        return op @ np.concatenate([a, x])

    def momentum_predictor(self, v: np.ndarray, x: np.ndarray, h: float) -> np.ndarray:
        """M v − h K x, the bridge predictor's right-hand side without loads (h = Δt/2)."""
        return self.pair_product("M", v, x, -h)

    @property
    def n(self) -> int:
        return self.P.shape[0]

    def project(self, A):
        """A bridge-DOF operator A (… × n) in generalised coordinates (A Φ, or A's columns reordered)."""
        if self.Phi is None:
            return A[:, self.order]
        return np.asarray(A @ self.Phi)

    def to_dofs(self, x: np.ndarray) -> np.ndarray:
        """Bridge DOFs u (n,) or (n, k) from generalised coordinates x."""
        if self.Phi is not None:
            return self.Phi @ x
        u = np.empty_like(x)
        u[self.order] = x
        return u

    def to_generalised(self, u: np.ndarray) -> np.ndarray:
        """Generalised coordinates of bridge DOFs u (full model only)."""
        return u[self.order]


def bridge_system(asm, representation: Representation = FullModel()) -> BridgeSystem:
    """Build the integrator's view of an assembled structure."""
    if isinstance(representation, FullModel):
        p = block_ordering(asm.K + asm.M, asm.dof_joint)

        def reorder(A):
            return A.tocsr()[p][:, p].tocsc()

        return BridgeSystem(reorder(asm.M), reorder(asm.C), reorder(asm.K), np.asarray(asm.P, float)[p], None, p,
                            np.empty(0), asm.internal_force_operator(p) if asm.fine_mesh else None)
    modes = modal(asm, n_modes=representation.n_modes, f_max=representation.f_max)
    Phi = np.asarray(modes.phi)
    if representation.zeta is None:
        C = Phi.T @ (asm.C @ Phi)
    else:
        dashpots = asm.C - asm.alpha * asm.M - asm.beta * asm.K
        C = np.diag(2.0 * representation.zeta * np.asarray(modes.omega)) + Phi.T @ (dashpots @ Phi)
    return BridgeSystem(np.eye(Phi.shape[1]), C, np.diag(modes.omega**2), Phi.T @ asm.P, Phi, None,
                        np.asarray(modes.freq_hz))


def effective_mass(system: BridgeSystem, dt: float):
    """M̄ = M + (Δt/2) C + (Δt²/4) K, same storage as the system's matrices."""
    return system.M + (0.5 * dt) * system.C + (0.25 * dt * dt) * system.K
