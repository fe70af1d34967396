"""Track geometry and the wheel–track influence matrix L_b(t).

A track is an ordered chain of collinear, connected frame members (chained and
checked by :mod:`solver.track_chain`, which the project layer uses too). The track
coordinate s (m) is measured along the chain from its first joint (s = 0) to
its last joint (s = L); the approach is s < 0 and the exit s > L, both rigid
ground. Wheel i is at sᵢ(t) = s₀ᵢ + v·t.

The vertical track displacement w(s) is written as

    w(s) = B(s) · G · u_b

with ``G`` (n_basis × n_bridge, sparse, constant) mapping bridge DOFs to the
basis coefficients and ``B(s)`` (one row per wheel, four non-zeros per row)
the basis values at the wheel. Two bases are offered:

``"bspline"`` (default)
    A cubic B-spline in s — C² across joints, so v²·∂²L_b/∂s² does not jump
    when a wheel crosses a joint and λ does not kick. Knots at the track
    joints and at m − 1 equally spaced points inside each member, extended by
    ``EXTRA_KNOTS`` knots beyond each end at the end member's spacing. The
    control value of each B-spline is the bridge deflection at its Greville
    abscissa (Schoenberg's variation-diminishing approximation), taken from the
    member's cubic Hermite interpolation of its end displacements and slopes;
    controls beyond the ends are zero (rigid ground). The weights are
    non-negative and sum to 1; linear fields are reproduced exactly and the
    error is O(h²) in the knot spacing h (docs/design.md §3).

``"hermite"``
    The members' own cubic Hermite shape functions: C¹ only; kept so users can
    see the difference.

Sign convention: w is the global-z (up) displacement of the track axis, and
the slope used by the Hermite interpolation is dw/ds = (θ × d)_z for the
joint rotation vector θ and the track's unit direction d.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from .errors import Fault, SolverError
from .track_chain import ChainProblem, trace

#: Zero-displacement knots added beyond each rigid end of the track.
EXTRA_KNOTS = 5

INTERPOLATIONS = ("bspline", "hermite")


@dataclass(frozen=True)
class Track:
    """A track as the user defines it.

    Attributes
    ----------
    elements : ordered frame-element indices of the assembled structure; the
        track runs from the first to the last (each element may point either way).
    approach, exit : lengths (m) of rigid ground before the first and after the
        last track joint (for the drawing and the default start position).
    name : how messages name the track: ``"track"`` (the default) or ``"track 'T1'"`` for the
        user's track T1 (:func:`solver.errors.describe`); see :attr:`label`.
    """

    elements: tuple[int, ...]
    approach: float = 0.0
    exit: float = 0.0
    name: str = "track"

    @property
    def label(self) -> str | None:
        """The user's label of the track in its faults: ``"T1"`` from the name ``"track 'T1'"``,
        None for the default name ``"track"``, else the name itself."""
        if self.name == "track":
            return None
        if self.name.startswith("track '") and self.name.endswith("'") and len(self.name) > len("track ''"):
            return self.name[len("track '"):-1]
        return self.name


@dataclass(frozen=True)
class TrackGeometry:
    """A track resolved against an assembled structure.

    Attributes
    ----------
    joints : (nj,) structure joint indices in track order.
    elements : (ne,) frame element indices in track order.
    s_joint : (nj,) track coordinate of each joint (m), s_joint[0] = 0.
    direction : (3,) unit vector from the first to the last joint.
    length : total track length L (m).
    Gt : sparse (2·nj × n) rows giving [w of each joint; dw/ds of each joint]
        as combinations of the bridge's free DOFs.
    Gt_r : sparse (2·nj × nr) the same rows on the restrained DOFs (``asm.T_r``):
        their transpose sends track loads to the supports, for the reactions.
    warnings : messages about the geometry that do not stop a run.
    """

    name: str
    joints: np.ndarray
    elements: np.ndarray
    s_joint: np.ndarray
    direction: np.ndarray
    length: float
    approach: float
    exit: float
    Gt: sp.csr_matrix
    Gt_r: sp.csr_matrix
    warnings: tuple[str, ...]

    def member_at(self, s: np.ndarray) -> np.ndarray:
        """Structure frame-element index under each s, −1 off the track."""
        s = np.asarray(s, dtype=float)
        k = np.clip(np.searchsorted(self.s_joint, s, side="right") - 1, 0, len(self.elements) - 1)
        return np.where((s >= 0.0) & (s <= self.length), self.elements[k], -1)


def _label(asm, kind: str, index: int) -> str:
    labels = getattr(asm, "labels", None) or {}
    names = labels.get(kind) if isinstance(labels, dict) else None
    if names is not None and index < len(names) and names[index]:
        return f"{kind} '{names[index]}'"
    return f"{kind} {index}"


def _fault(asm, track: Track, problem: ChainProblem) -> Fault:
    """The fault on ``track``'s ``elements`` for one problem :func:`trace` found (item: its position)."""
    member = None if problem.member is None else int(problem.member)
    joint = None if problem.joint is None else _label(asm, "joint", int(problem.joint))
    value = member
    if problem.kind == "repeated":
        message = "a member is listed twice"
    elif problem.kind == "gap":
        message = (f"{_label(asm, 'member', member)} (position {problem.item + 1}) is not connected to the "
                   f"previous member at {joint}; members must be picked in order along the track")
    elif problem.kind == "coincide":
        message = "first and last joints coincide"
    elif problem.kind == "off line":
        value = problem.distance
        message = (f"{joint} is {problem.distance:.4g} m off the line through the first and last track joints; "
                   "track members must be collinear")
    else:  # "doubles back"
        message = "members double back; the chain must run one way"
    return Fault("track", None, "elements", message, value=value, label=track.label, item=problem.item)


def resolve_track(asm, track: Track) -> TrackGeometry:
    """Order, check and measure a track on an assembled structure (chained by :func:`.track_chain.trace`).

    Raises ``SolverError`` with one :class:`~solver.errors.Fault` per problem, all on the track's
    field ``"elements"`` (``item``: the 0-based position of the member at fault in
    ``track.elements``, None for the chain as a whole; ``label``: :attr:`Track.label`): no members,
    unknown or repeated members, members not connected end to end (``value``: the member), a joint
    off the line (``value``: its distance, m), first and last joints coinciding, members doubling
    back. A track end joint that is not vertically restrained is reported as a warning (the rail
    then follows the bearing; the B-spline still ramps it in smoothly from the rigid approach).
    """
    elems = np.asarray(track.elements, dtype=int)
    ne_total = len(asm.frame_ends)
    if elems.size == 0:
        raise SolverError("no members; pick at least one frame member", entity="track", field="elements",
                          value=(), label=track.label)
    unknown = [Fault("track", None, "elements", f"member {e} does not exist (structure has {ne_total} frame members)",
                     value=e, label=track.label, item=k)
               for k, e in enumerate(elems.tolist()) if not 0 <= e < ne_total]
    if unknown:
        raise SolverError.of(unknown)
    chain = trace(elems.tolist(), asm.frame_ends, asm.joint_coords)
    if chain.problems:
        raise SolverError.of(_fault(asm, track, p) for p in chain.problems)
    joints = np.asarray(chain.joints, dtype=int)
    d = chain.direction
    s_joint = chain.s_joint

    def track_rows(T):
        T = T.tocsr()  # dw/ds = (θ × d)_z = θx·dy − θy·dx
        return sp.vstack([T[6 * joints + 2], T[6 * joints + 3] * d[1] - T[6 * joints + 4] * d[0]]).tocsr()

    Gt = track_rows(asm.T)
    uz = Gt[: len(joints)]

    warnings = []
    for k in (0, len(joints) - 1):
        if uz[k].nnz:
            warnings.append(
                f"{track.name}: end {_label(asm, 'joint', int(joints[k]))} is not vertically restrained; "
                "the rail follows its displacement from the rigid approach"
            )
    return TrackGeometry(
        name=track.name,
        joints=joints,
        elements=elems,
        s_joint=s_joint,
        direction=d,
        length=float(s_joint[-1]),
        approach=float(track.approach),
        exit=float(track.exit),
        Gt=Gt,
        Gt_r=track_rows(asm.T_r),
        warnings=tuple(warnings),
    )


def _hermite(xi: np.ndarray, L: np.ndarray) -> np.ndarray:
    """Cubic Hermite weights (…, 4) for [w_i, slope_i, w_j, slope_j] at local ξ ∈ [0, 1]."""
    xi2, xi3 = xi * xi, xi * xi * xi
    return np.stack(
        [1 - 3 * xi2 + 2 * xi3, L * (xi - 2 * xi2 + xi3), 3 * xi2 - 2 * xi3, L * (xi3 - xi2)], axis=-1
    )


def _cubic_basis(t: np.ndarray, span: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The four non-zero cubic B-spline values (n, 4) at x in knot span ``span``.

    Cox–de Boor recursion (Piegl & Tiller, *The NURBS Book*, A2.2), vectorised
    over points; column r is the basis function ``span − 3 + r``.
    """
    n = x.size
    N = np.zeros((n, 4))
    N[:, 0] = 1.0
    left = np.zeros((n, 4))
    right = np.zeros((n, 4))
    for j in range(1, 4):
        left[:, j] = x - t[span + 1 - j]
        right[:, j] = t[span + j] - x
        saved = np.zeros(n)
        for r in range(j):
            temp = N[:, r] / (right[:, r + 1] + left[:, j - r])
            N[:, r] = saved + right[:, r + 1] * temp
            saved = left[:, j - r] * temp
        N[:, j] = saved
    return N


def _hermite_columns(k: np.ndarray, nj: int) -> np.ndarray:
    """Columns of Gt (w rows 0..nj−1, slope rows nj..2nj−1) used by element k."""
    return np.stack([k, nj + k, k + 1, nj + k + 1], axis=-1)


#: Local sample points used to convert each span's basis functions to power form.
_XI4 = np.array([0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0])
_VANDER_INV = np.linalg.inv(np.vander(_XI4, 4, increasing=True))


@dataclass(frozen=True)
class TrackBasis:
    """w(s) = B(s)·G·u_b for one track, with B(s) evaluated by :meth:`weights`.

    Both bases are piecewise cubic: on span k (breaks[k] ≤ s < breaks[k+1]),
    with ξ = (s − breaks[k]) / (breaks[k+1] − breaks[k]), basis function
    ``span_index[k, r]`` has the value Σ_p span_coef[k, r, p]·ξᵖ.

    Attributes
    ----------
    kind : "bspline" or "hermite".
    G : sparse (n_basis × n_bridge).
    G_r : sparse (n_basis × n_restrained), the same on the restrained DOFs (``H·Gt_r``).
    H : sparse (n_basis × 2·nj) basis coefficients from [w; dw/ds] at the track joints
        (G = H·Gt); identity for Hermite.
    breaks : (n_span + 1,) span boundaries (m); reach = (breaks[0], breaks[-1]),
        outside which B(s) is zero.
    span_index : (n_span, 4) basis functions non-zero on each span.
    span_coef : (n_span, 4, 4) power-form coefficients in ξ.
    """

    kind: str
    geometry: TrackGeometry
    G: sp.csr_matrix
    G_r: sp.csr_matrix
    H: sp.csr_matrix
    breaks: np.ndarray
    span_index: np.ndarray
    span_coef: np.ndarray

    @property
    def n_basis(self) -> int:
        return self.H.shape[0]

    @property
    def reach(self) -> tuple[float, float]:
        return float(self.breaks[0]), float(self.breaks[-1])

    def weights(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Basis indices and values at each s: two (len(s), 4) arrays.

        Points outside the reach get zero values (on basis function 0).
        """
        s = np.asarray(s, dtype=float)
        br = self.breaks
        k = np.searchsorted(br, s, side="right") - 1
        np.minimum(k, len(br) - 2, out=k)
        np.maximum(k, 0, out=k)
        xi = ((s - br[k]) / (br[k + 1] - br[k]))[:, None]
        c = self.span_coef[k]
        val = ((c[:, :, 3] * xi + c[:, :, 2]) * xi + c[:, :, 1]) * xi + c[:, :, 0]
        val *= ((s >= br[0]) & (s <= br[-1]))[:, None]
        return self.span_index[k], val

    def matrix(self, s: np.ndarray) -> sp.csr_matrix:
        """L_b rows for wheels at s: sparse (len(s) × n_bridge)."""
        idx, val = self.weights(s)
        W = sp.csr_matrix((val.ravel(), idx.ravel(), np.arange(0, 4 * len(idx) + 1, 4)), shape=(len(idx), self.n_basis))
        return (W @ self.G).tocsr()


def _power_form(breaks: np.ndarray, values) -> np.ndarray:
    """Power-form coefficients (n_span, 4, 4) of cubics given by ``values(span, s) → (n_span, 4)``."""
    k = np.arange(len(breaks) - 1)
    h = np.diff(breaks)
    samples = np.stack([values(k, breaks[:-1] + x * h) for x in _XI4], axis=-1)  # (n_span, 4 basis, 4 ξ)
    return samples @ _VANDER_INV.T


def track_basis(geometry: TrackGeometry, kind: str = "bspline", knots_per_element: int = 2) -> TrackBasis:
    """Build the influence basis of a resolved track (see the module docstring)."""
    if kind not in INTERPOLATIONS:
        raise SolverError(f"interpolation '{kind}' is not known; use one of {', '.join(INTERPOLATIONS)}")
    nj = len(geometry.joints)
    sj = geometry.s_joint
    if kind == "hermite":
        H = sp.identity(2 * nj, format="csr")
        k = np.arange(len(sj) - 1)
        Le = np.diff(sj)
        coef = _power_form(sj, lambda k, x: _hermite((x - sj[k]) / Le[k], Le[k]))
        return TrackBasis(kind, geometry, geometry.Gt, geometry.Gt_r, H, sj.copy(), _hermite_columns(k, nj), coef)

    m = int(knots_per_element)
    if m < 1:
        raise SolverError(f"knots per element must be a whole number ≥ 1, got {knots_per_element}")
    Le = np.diff(sj)
    inner = (sj[:-1, None] + Le[:, None] * (np.arange(m) / m)[None, :]).ravel()
    inner = np.append(inner, sj[-1])
    h0, h1 = Le[0] / m, Le[-1] / m
    t = np.concatenate(
        [sj[0] - h0 * np.arange(EXTRA_KNOTS, 0, -1), inner, sj[-1] + h1 * np.arange(1, EXTRA_KNOTS + 1)]
    )
    n_ctrl = len(t) - 4
    greville = (t[1:n_ctrl + 1] + t[2:n_ctrl + 2] + t[3:n_ctrl + 3]) / 3.0
    tol = 1e-9 * geometry.length
    on = (greville >= -tol) & (greville <= sj[-1] + tol)
    g = np.clip(greville[on], 0.0, sj[-1])
    k = np.clip(np.searchsorted(sj, g, side="right") - 1, 0, len(Le) - 1)
    w = _hermite((g - sj[k]) / Le[k], Le[k])
    rows = np.repeat(np.nonzero(on)[0], 4)
    H = sp.csr_matrix((w.ravel(), (rows, _hermite_columns(k, nj).ravel())), shape=(n_ctrl, 2 * nj))
    breaks = t[3:n_ctrl + 1]
    first = np.arange(len(breaks) - 1)  # span k of the base interval carries B-splines k … k+3
    coef = _power_form(breaks, lambda k, x: _cubic_basis(t, k + 3, x))
    return TrackBasis("bspline", geometry, (H @ geometry.Gt).tocsr(), (H @ geometry.Gt_r).tocsr(), H, breaks, first[:, None] + np.arange(4), coef)


@dataclass(frozen=True)
class TrackSet:
    """The bases of a scenario's tracks as one basis: track k's functions are numbered
    ``offsets[k]`` … ``offsets[k + 1] − 1``, so one coefficient vector c = G·u_b holds every track's
    and the track flexibility G M̄⁻¹ Gᵀ couples the tracks through the bridge. With one track every
    array is that track's own.

    Attributes
    ----------
    bases : one :class:`TrackBasis` per distinct track, in the order the runs first use them.
    offsets : (n_tracks + 1,) first basis function of each track.
    G, G_r : the bases' G and G_r stacked (n_basis × n_bridge, n_basis × n_restrained).
    Gt, H : the tracks' joint rows [w; dw/ds] stacked, and the block-diagonal map from them to
        the basis coefficients (G = H·Gt).
    """

    bases: tuple[TrackBasis, ...]
    offsets: np.ndarray
    G: sp.csr_matrix
    G_r: sp.csr_matrix
    Gt: sp.csr_matrix
    H: sp.csr_matrix

    @classmethod
    def of(cls, bases) -> "TrackSet":
        bases = tuple(bases)
        offsets = np.concatenate([[0], np.cumsum([b.n_basis for b in bases])]).astype(int)
        if len(bases) == 1:
            b = bases[0]
            return cls(bases, offsets, b.G, b.G_r, b.geometry.Gt, b.H)
        return cls(bases, offsets, sp.vstack([b.G for b in bases]).tocsr(), sp.vstack([b.G_r for b in bases]).tocsr(),
                   sp.vstack([b.geometry.Gt for b in bases]).tocsr(), sp.block_diag([b.H for b in bases]).tocsr())

    @property
    def n_basis(self) -> int:
        return int(self.offsets[-1])

    @property
    def knot_spacing(self) -> float:
        """The shortest knot interval of any track (m)."""
        return float(min(np.diff(b.breaks).min() for b in self.bases))

    def weights(self, track: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Basis indices (into the stacked basis) and values at points s on tracks ``track`` (per
        point, an index into :attr:`bases`): two (len(s), 4) arrays, as :meth:`TrackBasis.weights`."""
        if len(self.bases) == 1:
            return self.bases[0].weights(s)
        s = np.asarray(s, dtype=float)
        idx, val = np.zeros((s.size, 4), dtype=int), np.zeros((s.size, 4))
        for k, b in enumerate(self.bases):
            on = track == k
            if on.any():
                i, v = b.weights(s[on])
                idx[on], val[on] = i + self.offsets[k], v
        return idx, val

    def member_at(self, track: np.ndarray, s: np.ndarray) -> np.ndarray:
        """Structure frame-element index under each point (``s`` (…, n) with ``track`` (n,)), −1 off
        its track."""
        s = np.asarray(s, dtype=float)
        out = np.full(s.shape, -1, dtype=int)
        for k, b in enumerate(self.bases):
            on = np.asarray(track) == k
            if on.any():
                out[..., on] = b.geometry.member_at(s[..., on])
        return out
