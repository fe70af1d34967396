"""Compile a ``Structure`` into sparse matrices on independent DOFs: ``assemble``.

Units SI (N, m, kg, s, rad). Full DOF vector: 6 per joint, joint-major, index 6·j + c
with c = 0..5 ↔ ux, uy, uz, rx, ry, rz in global axes. The independent (free) DOFs u
(n,) map to it through ``T`` (6·nj × n): u_full = T · u. Columns of T exclude

* restrained DOFs (rows of T zero: zero displacement);
* rigid-link slave components (their rows combine the master's DOFs exactly:
  u_s = u_m + θ_m × r, θ_s = θ_m, r = x_s − x_m);
* free DOFs with nothing attached — no stiffness, mass, damping or load — which
  are reported in ``removed`` (e.g. the rotations of joints that only trusses meet).

K, M, C on the free DOFs are Tᵀ K_full T etc. The element matrices are built for all
members at once (``solver.elements``) and summed through COO triplets.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.sparse as sp

from . import compiled
from .constants import G_ACCEL
from .elements import (
    frame_mass_consistent,
    frame_mass_lumped,
    frame_stiffness,
    frame_uniform_load,
    local_axes,
    rotation_12,
    to_global,
    truss_mass,
    truss_stiffness,
)
from .structure import COMPONENTS, Labels, Structure

_SIX = np.arange(6)

#: Round-off estimate ε·(extent / shortest frame member)⁴ of the assembled product K·u (relative to
#: the nodal forces of a smooth deflection) above which K·u is formed from member deformations
#: (``internal_force_operator``) and static solutions are refined (docs/solver.md, "Internal forces").
FINE_MESH_ROUNDOFF = 1e-5


@dataclass(frozen=True)
class RemovedDof:
    """A free DOF dropped because nothing acts on it (joint index, component 0..5)."""

    joint: int
    component: int
    reason: str

    def __str__(self) -> str:
        return f"joint {self.joint} {COMPONENTS[self.component]}: {self.reason}"


def rayleigh_coefficients(f1_hz: float, f2_hz: float, zeta: float) -> tuple[float, float]:
    """(α 1/s, β s) of C = αM + βK giving damping ratio ζ at f1 and f2 (Hz).

    Modal damping ratio ζ(ω) = α/(2ω) + βω/2; equal to ζ at ω1 = 2πf1 and ω2 = 2πf2
    when α = 2ζω1ω2/(ω1 + ω2), β = 2ζ/(ω1 + ω2) (Chopra, *Dynamics of Structures*, §11.4).
    """
    w1, w2 = 2 * np.pi * f1_hz, 2 * np.pi * f2_hz
    return 2 * zeta * w1 * w2 / (w1 + w2), 2 * zeta / (w1 + w2)


@dataclass(frozen=True, eq=False)
class AssembledStructure:
    """The compiled structure (immutable; sparse matrices on the n free DOFs).

    Attributes
    ----------
    n : number of free DOFs.
    K, M, C : (n × n) CSC stiffness (N/m, …), mass (kg, …), damping (N·s/m, …);
        C = αM + βK + dashpots, (α, β) = ``rayleigh_coefficients`` (0 without Rayleigh).
    P : (n,) dead load: self-weight, joint loads and member loads (N, N·m).
    T : (6·nj × n) CSR map free DOFs → full joint DOFs (module docstring).
    removed : DOFs dropped because nothing acts on them (``RemovedDof``).
    dof_joint, dof_component : (n,) joint and component (0..5) of each free DOF.
    restrained_dofs : (nr,) full index 6·j + c of each restrained DOF.
    K_r, C_r, M_r : (nr × n) restrained rows Tᵣᵀ·(K, C, M)_full·T, where Tᵣ maps a unit
        displacement of each restrained DOF to the full vector (including slaves that
        follow a restrained master), so reactions include what rigid links carry.
    P_restrained : (nr,) dead load acting directly on the restrained DOFs.
    T_r : (6·nj × nr) CSR map restrained-DOF displacements → full joint DOFs (its transpose
        gathers loads given on full DOFs onto the supports, e.g. wheel loads over a support).
    joint_coords : (nj, 3) m. frame_ends (nf, 2), frame_length (nf,) m, frame_axes
        (nf, 3, 3) rows = unit local x, y, z; frame_dofs (nf, 12) full DOF indices of
        the member's ends; frame_load_local (nf, 12) work-equivalent end loads of the
        member's uniform loads and self-weight in local axes (minus fixed-end forces).
    truss_ends (nt, 2), truss_length (nt,), truss_direction (nt, 3).
    labels : user labels (``solver.structure.Labels``); structure : the input.
    """

    n: int
    K: sp.csc_matrix
    M: sp.csc_matrix
    C: sp.csc_matrix
    P: np.ndarray
    T: sp.csr_matrix
    removed: tuple[RemovedDof, ...]
    dof_joint: np.ndarray
    dof_component: np.ndarray
    restrained_dofs: np.ndarray
    K_r: sp.csr_matrix
    C_r: sp.csr_matrix
    M_r: sp.csr_matrix
    P_restrained: np.ndarray
    T_r: sp.csr_matrix
    alpha: float
    beta: float
    joint_coords: np.ndarray
    frame_ends: np.ndarray
    frame_length: np.ndarray
    frame_axes: np.ndarray
    frame_dofs: np.ndarray
    frame_load_local: np.ndarray
    truss_ends: np.ndarray
    truss_length: np.ndarray
    truss_direction: np.ndarray
    labels: Labels
    structure: Structure = field(repr=False)

    def __post_init__(self):
        for value in vars(self).values():
            if isinstance(value, np.ndarray):
                value.setflags(write=False)

    # ---- naming ---------------------------------------------------------------------------
    def dof_name(self, i: int) -> str:
        """``"joint 'A' (index 3) uz"`` for free DOF i."""
        return self.labels.dof(int(self.dof_joint[i]), int(self.dof_component[i]))

    @property
    def reaction_joints(self) -> np.ndarray:
        """Joints with at least one restrained DOF, ascending."""
        return np.unique(self.restrained_dofs // 6)

    # ---- results on joints and members ---------------------------------------------------
    def joint_displacements(self, u: np.ndarray) -> np.ndarray:
        """(nj, 6) joint displacements and rotations (m, rad; global axes) from u (n,)."""
        return (self.T @ np.asarray(u, dtype=float)).reshape(-1, 6)

    def dof_rows(self, joint_indices, component: int) -> sp.csr_matrix:
        """Rows of T (len × n) for one component (0..5) of several joints: the free-DOF
        combination giving that component of each joint's displacement."""
        joints = np.asarray(joint_indices, dtype=np.int64).reshape(-1)
        return self.T[6 * joints + int(component)]

    def reaction_operator(self, Phi: np.ndarray | None = None) -> Callable:
        """``react(x, v=None, a=None, P_restrained=None)`` → (len(reaction_joints), 6).

        Support reactions at the restrained DOFs, force exerted by the support on the
        structure, global axes (N, N·m), zero at unrestrained components:
        R = K_r·u + C_r·v + M_r·a − P_restrained with u = Φ·x (Φ None: x = u, free DOFs).
        ``P_restrained`` defaults to the dead load on the restrained DOFs; pass zeros
        for a load case of your own (loads given on free DOFs only).
        """
        ops = [(A if Phi is None else np.asarray(A @ Phi)) for A in (self.K_r, self.C_r, self.M_r)]
        rj = self.reaction_joints
        row = np.searchsorted(rj, self.restrained_dofs // 6)
        comp = self.restrained_dofs % 6

        def react(x, v=None, a=None, P_restrained=None):
            r = ops[0] @ x - (self.P_restrained if P_restrained is None else P_restrained)
            for op, y in zip(ops[1:], (v, a)):
                if y is not None:
                    r = r + op @ y
            out = np.zeros((len(rj), 6))
            out[row, comp] = r
            return out

        return react

    def reactions(self, u, v=None, a=None, P_restrained=None) -> np.ndarray:
        """(nj, 6) support reactions (see ``reaction_operator``); zero where not restrained."""
        out = np.zeros((self.joint_coords.shape[0], 6))
        out[self.reaction_joints] = self.reaction_operator()(u, v, a, P_restrained)
        return out

    @property
    def mesh_roundoff(self) -> float:
        """ε·(extent / h_min)⁴: the relative round-off to expect from the assembled product K·u on
        a smooth deflection (extent: largest side of the joints' bounding box, h_min: shortest
        frame member, m). 0 without frame members."""
        if not len(self.frame_length):
            return 0.0
        extent = float(np.ptp(self.joint_coords, axis=0).max())
        return float(np.finfo(float).eps * (extent / self.frame_length.min()) ** 4)

    @property
    def fine_mesh(self) -> bool:
        """True when :attr:`mesh_roundoff` exceeds ``FINE_MESH_ROUNDOFF``: then the time integrator
        forms K·u from member deformations and static solutions are refined."""
        return self.mesh_roundoff > FINE_MESH_ROUNDOFF

    def _deformation_inputs(self, order):
        """(T with columns in ``order``, frame ends, x_j − x_i, local stiffnesses, truss ends, directions,
        EA/L, spring joints) of :meth:`internal_force_operator`."""
        s = self.structure
        k_loc = frame_stiffness(self.frame_length, s.frame_E, s.frame_G, s.frame_A, s.frame_Iy, s.frame_Iz,
                                s.frame_J)
        ends = self.frame_ends
        dx = self.joint_coords[ends[:, 1]] - self.joint_coords[ends[:, 0]]
        T = self.T if order is None else sp.csr_matrix(self.T)[:, np.asarray(order)]
        return (T, ends, dx, k_loc, self.truss_ends, self.truss_direction, s.truss_E * s.truss_A / self.truss_length,
                s.spring_joints)

    def internal_force_operands(self, order: np.ndarray | None = None) -> tuple:
        """The compiled K·u's operands (T, Tᵀ, members) of :func:`solver.deformation_kernels.deformation_operands`
        for :meth:`internal_force_operator` (``order`` as there): what the step kernels
        (:mod:`solver.step_kernels`) form K·u from on a fine mesh. Imports numba."""
        from .deformation_kernels import deformation_operands

        T, ends, dx, k_loc, t_ends, t_dir, t_k, sj = self._deformation_inputs(order)
        return deformation_operands(T, ends, dx, self.frame_axes, k_loc, t_ends, t_dir, t_k, sj,
                                    self.structure.spring_k)

    def internal_force_operator(self, order: np.ndarray | None = None) -> Callable[[np.ndarray], np.ndarray]:
        """``force(u)`` → K·u (n,) on the free DOFs (N, N·m), formed member by member from
        member *deformations* (see :func:`element_deformation_forces`), not by the assembled
        product ``K @ u``.

        The same vector in exact arithmetic; in floating point the assembled product of a
        finely meshed beam loses its accuracy: the entries of K are ≈ 12EI/h³ and the
        displacement's rigid part w (not its deformation, of order h²·w'') is what they
        multiply, so the rounding of the entries (ε·12EI/h³·w) swamps the nodal force
        (≈ q·h) once 12ε(L/h)⁴/π⁴ approaches 1 (L span, h member length). Subtracting each
        member's rigid motion first (exactly annihilated by k_e) leaves an error of order
        ε(L/h)² of the nodal force. u may be (n,) or (n, k). Springs and trusses act on
        differences of their ends' displacements too. ``order`` (n,): the operator acts on
        x = u[order] and returns (K·u)[order] instead (a full :class:`~solver.bridge.BridgeSystem`'s
        generalised coordinates; the reordering is folded into T's columns).

        From :data:`solver.compiled.COMPILED_FROM` free DOFs on (read when the operator is made) one
        compiled pass per vector, :func:`solver.deformation_kernels.deformation_force`; below it numpy,
        vectorised over members. Both agree to round-off.
        """
        T, ends, dx, k_loc, t_ends, t_dir, t_k, sj = self._deformation_inputs(order)
        s = self.structure
        if self.n >= compiled.COMPILED_FROM:
            from .deformation_kernels import deformation_force

            return deformation_force(T, ends, dx, self.frame_axes, k_loc, t_ends, t_dir, t_k, sj, s.spring_k)
        B = deformation_stiffness(k_loc, self.frame_axes)
        paired = sj[:, 1] >= 0
        Tt = T.T.tocsr()
        nfull = T.shape[0]
        t_dofs = (6 * t_ends[:, [0, 0, 0, 1, 1, 1]] + np.tile(_SIX[:3], 2)).ravel()
        dofs = np.concatenate([self.frame_dofs.ravel(), t_dofs, (6 * sj[:, [0]] + _SIX).ravel(),
                               (6 * sj[paired, 1:] + _SIX).ravel()])

        def force(u: np.ndarray) -> np.ndarray:
            u = np.asarray(u, dtype=float)
            cols = u.reshape(u.shape[0], -1).shape[1]
            uf = np.moveaxis((T @ u.reshape(u.shape[0], cols)).reshape(-1, 6, cols), 2, 0)  # (k, nj, 6)
            parts = [element_deformation_forces(uf[:, ends[:, 0]], uf[:, ends[:, 1]], dx, B).reshape(cols, -1)]
            if len(t_ends):
                n_force = t_k * np.einsum("kni,ni->kn", uf[:, t_ends[:, 1], :3] - uf[:, t_ends[:, 0], :3], t_dir)
                fj = n_force[..., None] * t_dir
                parts.append(np.concatenate([-fj, fj], axis=2).reshape(cols, -1))
            if len(sj):
                rel = uf[:, sj[:, 0]].copy()
                rel[:, paired] -= uf[:, sj[paired, 1]]
                fs = s.spring_k * rel
                parts.append(np.concatenate([fs.reshape(cols, -1), -fs[:, paired].reshape(cols, -1)], axis=1))
            vals = np.concatenate(parts, axis=1)
            if cols == 1:
                f_full = np.bincount(dofs, weights=vals[0], minlength=nfull)[:, None]
            else:
                f_full = sp.csr_matrix((vals.T.ravel(), (np.repeat(dofs, cols), np.tile(np.arange(cols), dofs.size))),
                                       shape=(nfull, cols)).toarray()
            return (Tt @ f_full).reshape(u.shape)

        return force

    def member_end_forces(self, u: np.ndarray, elements=None) -> np.ndarray:
        """Local end forces (len, 12) of frame members (default all) from free DOFs u.

        f = k_local · T_rot · u_e − ``frame_load_local``: the forces and moments the
        joints exert on the member ends, in the member's local axes, order
        [N_i, V_y,i, V_z,i, M_x,i, M_y,i, M_z,i, N_j, …, M_z,j] (N, N·m). E.g. a member
        in tension has f[0] < 0 and f[6] > 0; the dead member loads' fixed-end
        forces are included (inertia forces are not). The product of
        :meth:`member_end_force_rows` with the joints' displacements.
        """
        rows, load = self.member_end_force_rows(elements)
        return (rows @ (self.T @ np.asarray(u, dtype=float))).reshape(-1, 12) - load

    def member_end_force_rows(self, elements=None) -> tuple[sp.csr_matrix, np.ndarray]:
        """(R, f₀) with :meth:`member_end_forces` = (R · u_full).reshape(len, 12) − f₀: R (12·len × 6·nj)
        sparse, the rows k_local · T_rot of each member's 12 end forces on its ends' global DOFs
        (N/m, N/rad, …), f₀ (len, 12) its ``frame_load_local`` (N, N·m). Built once, R applies to a
        block of states at once (the recorder's member forces)."""
        e = np.arange(len(self.frame_ends)) if elements is None else np.asarray(elements, dtype=np.int64).reshape(-1)
        s = self.structure
        props = (s.frame_E, s.frame_G, s.frame_A, s.frame_Iy, s.frame_Iz, s.frame_J)
        kR = frame_stiffness(self.frame_length[e], *(p[e] for p in props)) @ rotation_12(self.frame_axes[e])
        rows = np.repeat(np.arange(12 * e.size), 12)
        cols = np.repeat(self.frame_dofs[e][:, None, :], 12, axis=1).ravel()
        R = sp.csr_matrix((kR.ravel(), (rows, cols)), shape=(12 * e.size, 6 * len(self.joint_coords)))
        return R, self.frame_load_local[e]

    def truss_axial_forces(self, u: np.ndarray) -> np.ndarray:
        """(nt,) axial force of each truss member, N, tension positive."""
        s = self.structure
        d = self.joint_displacements(u)[:, :3]
        elong = np.einsum("ni,ni->n", d[self.truss_ends[:, 1]] - d[self.truss_ends[:, 0]], self.truss_direction)
        return s.truss_E * s.truss_A / self.truss_length * elong


# ---- assembly --------------------------------------------------------------------------------


def element_deformation_forces(u_i, u_j, dx, B) -> np.ndarray:
    """Global end forces (…, N, 12) of frame members, k_e·u_e formed from the members' deformations.

    u_i, u_j (…, N, 6): global displacements and rotations of the ends; dx (N, 3): x_j − x_i (m);
    B (N, 12, 6) = R₁₂ᵀ·k_e[:, 6:]·R₆ (local stiffness's last six columns between the rotations to
    and from local axes, :func:`deformation_stiffness`). End j's motion relative to the rigid
    motion of end i, d = [u_j − u_i − θ_i × dx, θ_j − θ_i], is formed in global axes (differences of
    nearly equal numbers: exact or nearly so) and multiplied by B: k_e annihilates rigid motions,
    so this is k_e·u_e, without rounding the large entries of k_e against the rigid part of u_e.
    """
    t = u_i[..., 3:]
    d = np.empty(np.broadcast_shapes(u_i.shape, u_j.shape))
    d[..., :3] = u_j[..., :3] - u_i[..., :3]
    d[..., 0] -= t[..., 1] * dx[:, 2] - t[..., 2] * dx[:, 1]
    d[..., 1] -= t[..., 2] * dx[:, 0] - t[..., 0] * dx[:, 2]
    d[..., 2] -= t[..., 0] * dx[:, 1] - t[..., 1] * dx[:, 0]
    d[..., 3:] = u_j[..., 3:] - t
    return np.matmul(B, d[..., None])[..., 0]


def deformation_stiffness(k_loc, axes) -> np.ndarray:
    """B (N, 12, 6) = R₁₂ᵀ·k_loc[:, :, 6:]·R₆ of :func:`element_deformation_forces`, axes (N, 3, 3)."""
    R = rotation_12(axes)
    return np.transpose(R, (0, 2, 1)) @ k_loc[:, :, 6:] @ R[:, 6:, 6:]


def _element_triplets(dofs: np.ndarray, mats: np.ndarray):
    """COO (rows, cols, vals) of element matrices mats (N, d, d) on DOFs (N, d)."""
    d = dofs.shape[1]
    rows = np.broadcast_to(dofs[:, :, None], (len(dofs), d, d))
    cols = np.broadcast_to(dofs[:, None, :], (len(dofs), d, d))
    return rows.ravel(), cols.ravel(), mats.ravel()


def _link_triplets(joints: np.ndarray, values: np.ndarray):
    """COO triplets of uncoupled 6-component springs/dashpots; joints (N, 2), −1 = ground."""
    a = 6 * joints[:, [0]] + _SIX
    b = 6 * joints[:, [1]] + _SIX
    pair = joints[:, 1] >= 0
    rows = [a, b[pair], a[pair], b[pair]]
    cols = [a, b[pair], b[pair], a[pair]]
    vals = [values, values[pair], -values[pair], -values[pair]]
    return tuple(np.concatenate([x.ravel() for x in group]) for group in (rows, cols, vals))


def _sparse(n: int, parts) -> sp.csr_matrix:
    """Sum COO triplet groups [(rows, cols, vals), …] into an n × n CSR matrix."""
    rows, cols, vals = (np.concatenate(x) for x in zip(*parts))
    return sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsr()


def _constraint_map(s: Structure):
    """T_all (6·nj × n_primary) and the full index of each primary DOF.

    Primary DOFs are all full DOFs except tied slave components; restrained ones
    are still primary here (they are split off by the caller).
    """
    nfull = 6 * s.n_joints
    slave_dof = np.zeros(nfull, dtype=bool)
    slave_rows = 6 * s.link_slave[:, None] + _SIX
    slave_dof[slave_rows[s.link_dofs]] = True
    primary = np.flatnonzero(~slave_dof)
    pidx = np.full(nfull, -1)
    pidx[primary] = np.arange(primary.size)
    # slave = G · master, G = [[I, −skew(r)], [0, I]]  (θ × r = −r × θ)
    r = s.joint_coords[s.link_slave] - s.joint_coords[s.link_master]
    G = np.tile(np.eye(6), (len(r), 1, 1))
    G[:, 0, 4], G[:, 0, 5] = r[:, 2], -r[:, 1]
    G[:, 1, 3], G[:, 1, 5] = -r[:, 2], r[:, 0]
    G[:, 2, 3], G[:, 2, 4] = r[:, 1], -r[:, 0]
    keep = s.link_dofs[:, :, None] & (G != 0)
    rows = np.broadcast_to(slave_rows[:, :, None], G.shape)[keep]
    cols = pidx[np.broadcast_to((6 * s.link_master[:, None] + _SIX)[:, None, :], G.shape)[keep]]
    vals = np.concatenate([np.ones(primary.size), G[keep]])
    ij = (np.concatenate([primary, rows]), np.concatenate([pidx[primary], cols]))
    T_all = sp.coo_matrix((vals, ij), shape=(nfull, primary.size)).tocsc()
    return T_all, primary


def assemble(s: Structure) -> AssembledStructure:
    """Assemble K, M, C, P on the free DOFs of a validated structure (see module docstring)."""
    nfull = 6 * s.n_joints
    xyz = s.joint_coords

    # frames
    dx = xyz[s.frame_ends[:, 1]] - xyz[s.frame_ends[:, 0]]
    L = np.linalg.norm(dx, axis=1)
    axes = local_axes(dx, s.frame_orientation) if len(L) else np.zeros((0, 3, 3))
    R12 = rotation_12(axes)
    k_loc = frame_stiffness(L, s.frame_E, s.frame_G, s.frame_A, s.frame_Iy, s.frame_Iz, s.frame_J)
    # member mass ρA plus superimposed line mass μ_sdl (translational only: A = 1, ρ = μ, no Ip/rotary)
    ones, zeros = np.ones_like(L), np.zeros_like(L)
    m_loc = np.where(
        s.frame_lumped[:, None, None],
        frame_mass_lumped(L, s.frame_rho, s.frame_A, s.frame_Ip) + frame_mass_lumped(L, s.frame_added_mass, ones, zeros),
        frame_mass_consistent(L, s.frame_rho, s.frame_A, s.frame_Ip, s.frame_Iy, s.frame_Iz, s.frame_rotary)
        + frame_mass_consistent(L, s.frame_added_mass, ones, zeros, zeros, zeros),
    )
    frame_dofs = (6 * s.frame_ends[:, [0] * 6 + [1] * 6] + np.tile(_SIX, 2)).reshape(-1, 12)

    # trusses
    tdx = xyz[s.truss_ends[:, 1]] - xyz[s.truss_ends[:, 0]]
    tL = np.linalg.norm(tdx, axis=1)
    tdir = tdx / tL[:, None] if len(tL) else np.zeros((0, 3))
    truss_dofs = (6 * s.truss_ends[:, [0, 0, 0, 1, 1, 1]] + np.tile(_SIX[:3], 2)).reshape(-1, 6)

    mass_dofs = 6 * s.mass_joint[:, None] + _SIX
    mass_vals = s.mass_values[:, [0, 0, 0, 1, 2, 3]]
    K_full = _sparse(nfull, [
        _element_triplets(frame_dofs, to_global(k_loc, R12)),
        _element_triplets(truss_dofs, truss_stiffness(tL, s.truss_E, s.truss_A, tdir)),
        _link_triplets(s.spring_joints, s.spring_k),
    ])  # fmt: skip
    M_full = _sparse(nfull, [
        _element_triplets(frame_dofs, to_global(m_loc, R12)),
        _element_triplets(truss_dofs, truss_mass(tL, s.truss_rho, s.truss_A, s.truss_lumped)),
        (mass_dofs.ravel(), mass_dofs.ravel(), mass_vals.ravel()),
    ])  # fmt: skip
    D_full = _sparse(nfull, [_link_triplets(s.dashpot_joints, s.dashpot_c)])

    # loads: member loads and self-weight as uniform loads per frame (global N/m)
    g = s.gravity_factor * G_ACCEL
    w = np.zeros((len(L), 3))
    w[:, 2] = -g * s.frame_rho * s.frame_A
    np.add.at(w, s.member_load_member, s.member_load_w)
    frame_load_local = frame_uniform_load(L, np.einsum("nij,nj->ni", axes, w))
    P_full = np.zeros(nfull)
    np.add.at(P_full, frame_dofs, np.einsum("nji,nj->ni", R12, frame_load_local))
    np.add.at(P_full, 6 * s.truss_ends + 2, np.repeat((-0.5 * g * s.truss_rho * s.truss_A * tL)[:, None], 2, axis=1))
    np.add.at(P_full, 6 * s.mass_joint + 2, -g * s.mass_values[:, 0])
    np.add.at(P_full, 6 * s.joint_load_joint[:, None] + _SIX, s.joint_load_F)

    # constraints: restrained split off, inert free DOFs removed
    T_all, primary = _constraint_map(s)
    restrained = s.joint_restraint.ravel()[primary]
    T_free, T_r = T_all[:, ~restrained], T_all[:, restrained].tocsr()
    free_full = primary[~restrained]
    K0, M0, D0 = (T_free.T @ A @ T_free for A in (K_full, M_full, D_full))
    P0 = T_free.T @ P_full
    inert = (K0.diagonal() == 0) & (M0.diagonal() == 0) & (D0.diagonal() == 0) & (P0 == 0)
    removed = tuple(
        RemovedDof(int(d // 6), int(d % 6), "no stiffness, mass, damping or load acts on it") for d in free_full[inert]
    )
    keep = np.flatnonzero(~inert)
    T = T_free[:, keep].tocsr()
    K, M, D = (_symmetric(A[keep][:, keep]) for A in (K0, M0, D0))
    alpha, beta = rayleigh_coefficients(*s.rayleigh) if s.rayleigh else (0.0, 0.0)
    K_r, M_r, D_r = ((T_r.T @ A @ T).tocsr() for A in (K_full, M_full, D_full))
    return AssembledStructure(
        n=keep.size, K=K, M=M, C=(alpha * M + beta * K + D).tocsc(), P=P0[keep], T=T, removed=removed,
        dof_joint=free_full[keep] // 6, dof_component=free_full[keep] % 6,
        restrained_dofs=primary[restrained], K_r=K_r, C_r=(alpha * M_r + beta * K_r + D_r).tocsr(), M_r=M_r,
        P_restrained=T_r.T @ P_full, T_r=T_r, alpha=alpha, beta=beta,
        joint_coords=xyz, frame_ends=s.frame_ends, frame_length=L, frame_axes=axes, frame_dofs=frame_dofs,
        frame_load_local=frame_load_local, truss_ends=s.truss_ends, truss_length=tL, truss_direction=tdir,
        labels=s.labels, structure=s,
    )  # fmt: skip


def _symmetric(A) -> sp.csc_matrix:
    """(A + Aᵀ)/2 as CSC: removes round-off asymmetry of Tᵀ A T."""
    return ((A + A.T) * 0.5).tocsc()
