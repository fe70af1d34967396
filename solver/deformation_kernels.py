"""K·u from member deformations, the members' part compiled: for large models.

:meth:`solver.assembly.AssembledStructure.internal_force_operator` forms the elastic force K·u
from the members' deformations (docs/solver.md, "Internal forces"); from
:data:`solver.compiled.COMPILED_FROM` free DOFs on it returns :func:`deformation_force`: per vector
u_full = T·u (one sparse product), then one kernel over the members into f_full, then Tᵀ·f_full (one
more). The kernel takes each frame member's ends' relative motion d in global axes, exactly as
:func:`solver.assembly.element_deformation_forces` forms it, turns d into the member's axes, applies
the member's local stiffness at its 14 non-zeros (end i's force and torque by equilibrium) and
adds the end forces, turned back into global axes, into f_full; then the trusses and springs from
their ends' differences. Nothing of size N × 12 is made, and per member it reads two joint indices
and 26 numbers (direction cosines, x_j − x_i, stiffness entries: 208 bytes, against 600 for the
12 × 6 global block B and x_j − x_i of the numpy path). Scattering f_full through T's rows in the
kernel and gathering T·u there too measured slower than scipy's two products (1.6–1.8 against
1.3–1.45 ms a call, interleaved).

Measured on the 10⁵-DOF girder (``benchmarks.models.girder(100_000)``: 25 550 frame members, 256
springs; the 2-core test machine, shared and noisy), numpy path → this: force(u) for one vector
4.2–8.6 → 0.7–1.4 ms (medians of interleaved rounds, caches flushed between calls; the kernel itself
0.39–0.41 ms, the two sparse products ≈ 0.1 ms each); a generalised-α step 17.6–32.3 → 13.8–26.1 ms
(medians per step, in 4 runs whose steps used either path at random), 3.8–7.8 ms less a step.

Rounding: the rigid part of u never meets the large stiffness entries: d is formed first, as in
the numpy path, and turning it into member axes multiplies by direction cosines (≤ 1) only. The
result agrees with the numpy path to round-off (other products in another order; bit for bit on
members along the global axes).
"""
from __future__ import annotations

from typing import Callable

import numpy as np
import scipy.sparse as sp

from .compiled import compiled

#: Rows and columns of the local block k_loc[:, :, 6:] (end forces of a unit motion of end j, end i
#: held) that the kernel reads, in its order: N_j, M_x,j, V_y,j (2), V_z,j (2), M_y,j (2), M_z,j (2),
#: M_y,i (2), M_z,i (2). End i's force and torque are minus end j's (equilibrium of the member).
_ROWS = (6, 9, 7, 7, 8, 8, 10, 10, 11, 11, 4, 4, 5, 5)
_COLS = (0, 3, 1, 5, 2, 4, 2, 4, 1, 5, 2, 4, 1, 5)


@compiled("void(float64[::1], int32[:, ::1], float64[:, ::1], int32[:, ::1], float64[:, ::1], float64[::1], "
          "int32[:, ::1], float64[:, ::1], float64[::1])")
def member_forces(uf, frame_ends, frames, truss_ends, truss_dir, truss_k, spring_joints, spring_k,
                  ff):  # pragma: no cover - compiled
    """ff (6·nj,) ← the end forces of all members (N, N·m) summed on the full DOFs, from the full
    displacements uf (6·nj,; m, rad). frames: :func:`frame_coefficients`; the others as
    :func:`deformation_force` takes them (int32, float64, C order)."""
    ff[:] = 0.0
    for e in range(frame_ends.shape[0]):
        i, j = 6 * frame_ends[e, 0], 6 * frame_ends[e, 1]
        c = frames[e]
        t0, t1, t2 = uf[i + 3], uf[i + 4], uf[i + 5]
        x0, x1, x2 = c[9], c[10], c[11]
        # d = [u_j − u_i − θ_i × dx, θ_j − θ_i] (global), then in member axes (rows of c[0:9])
        g0 = uf[j] - uf[i] - (t1 * x2 - t2 * x1)
        g1 = uf[j + 1] - uf[i + 1] - (t2 * x0 - t0 * x2)
        g2 = uf[j + 2] - uf[i + 2] - (t0 * x1 - t1 * x0)
        h0, h1, h2 = uf[j + 3] - t0, uf[j + 4] - t1, uf[j + 5] - t2
        d0 = c[0] * g0 + c[1] * g1 + c[2] * g2
        d1 = c[3] * g0 + c[4] * g1 + c[5] * g2
        d2 = c[6] * g0 + c[7] * g1 + c[8] * g2
        d3 = c[0] * h0 + c[1] * h1 + c[2] * h2
        d4 = c[3] * h0 + c[4] * h1 + c[5] * h2
        d5 = c[6] * h0 + c[7] * h1 + c[8] * h2
        n, mx = c[12] * d0, c[13] * d3
        vy, vz = c[14] * d1 + c[15] * d5, c[16] * d2 + c[17] * d4
        myj, mzj = c[18] * d2 + c[19] * d4, c[20] * d1 + c[21] * d5
        myi, mzi = c[22] * d2 + c[23] * d4, c[24] * d1 + c[25] * d5
        for a in range(3):  # back to global axes: column a of the rotation
            ra, rb, rc = c[a], c[3 + a], c[6 + a]
            f = ra * n + rb * vy + rc * vz
            ff[i + a] -= f
            ff[j + a] += f
            ff[i + 3 + a] += -ra * mx + rb * myi + rc * mzi
            ff[j + 3 + a] += ra * mx + rb * myj + rc * mzj
    for e in range(truss_ends.shape[0]):
        i, j = 6 * truss_ends[e, 0], 6 * truss_ends[e, 1]
        n = truss_k[e] * ((uf[j] - uf[i]) * truss_dir[e, 0] + (uf[j + 1] - uf[i + 1]) * truss_dir[e, 1]
                          + (uf[j + 2] - uf[i + 2]) * truss_dir[e, 2])
        for a in range(3):
            ff[i + a] -= n * truss_dir[e, a]
            ff[j + a] += n * truss_dir[e, a]
    for e in range(spring_joints.shape[0]):
        i, j = 6 * spring_joints[e, 0], 6 * spring_joints[e, 1]
        for a in range(6):
            f = spring_k[e, a] * (uf[i + a] - uf[j + a] if j >= 0 else uf[i + a])
            ff[i + a] += f
            if j >= 0:
                ff[j + a] -= f


def frame_coefficients(axes: np.ndarray, dx: np.ndarray, k_loc: np.ndarray) -> np.ndarray:
    """(N, 26) per frame member: its axes' rows (local x, y, z in global components; 9), x_j − x_i (3, m)
    and the 14 entries ``_ROWS``, ``_COLS`` of its local block k_loc[:, :, 6:] (N/m, N, N·m).

    ValueError if k_loc[:, :, 6:] has other non-zeros, or end i's force and torque rows are not
    exactly minus end j's: then the kernel's member would not be k_loc's."""
    k6 = k_loc[:, :, 6:]
    rebuilt = np.zeros_like(k6)
    rebuilt[:, _ROWS, _COLS] = k6[:, _ROWS, _COLS]
    rebuilt[:, :4] = -rebuilt[:, 6:10]
    if not np.array_equal(rebuilt, k6):
        raise ValueError("the frame stiffness is not a 3D frame member's: the compiled K·u would differ")
    return np.concatenate([axes.reshape(-1, 9), dx, k6[:, _ROWS, _COLS]], axis=1)


def deformation_operands(T: sp.csr_matrix, frame_ends, dx, axes, k_loc, truss_ends, truss_dir, truss_k, spring_joints,
                         spring_k) -> tuple:
    """(T, Tᵀ, members): T and Tᵀ as CSR and the arrays :func:`member_forces` takes after u_full
    (``members``: frame ends, :func:`frame_coefficients`, truss ends, directions, EA/L, spring joints
    and stiffnesses; int32 and float64, C order). Arguments as :func:`deformation_force`."""
    T = sp.csr_matrix(T)
    ints = {"dtype": np.int32, "order": "C"}
    members = (np.array(frame_ends, **ints).reshape(-1, 2), frame_coefficients(axes, dx, k_loc),
               np.array(truss_ends, **ints).reshape(-1, 2), np.array(truss_dir, dtype=float).reshape(-1, 3),
               np.array(truss_k, dtype=float), np.array(spring_joints, **ints).reshape(-1, 2),
               np.array(spring_k, dtype=float).reshape(-1, 6))
    return T, T.T.tocsr(), members


def deformation_force(T: sp.csr_matrix, frame_ends, dx, axes, k_loc, truss_ends, truss_dir, truss_k, spring_joints,
                      spring_k) -> Callable[[np.ndarray], np.ndarray]:
    """``force(u)`` → K·u (N, N·m) on the free DOFs, u (n,) or (n, k) (m, rad; by columns), as the
    numpy path of :meth:`~solver.assembly.AssembledStructure.internal_force_operator` forms it.

    T (6·nj × n) CSR free → full DOFs; frame_ends (nf, 2) joints i, j; dx (nf, 3) x_j − x_i (m);
    axes (nf, 3, 3) rows = local x, y, z; k_loc (nf, 12, 12) local stiffness; truss_ends (nt, 2),
    truss_dir (nt, 3) unit i → j, truss_k (nt,) EA/L (N/m); spring_joints (ns, 2) (−1: ground),
    spring_k (ns, 6) (N/m, N·m/rad). K·u is the sum of the members' end forces k_e·u_e (what the
    joints exert on the members), springs' k·(u_a − u_b) at their first joint and minus it at their
    second.
    """
    T, Tt, members = deformation_operands(T, frame_ends, dx, axes, k_loc, truss_ends, truss_dir, truss_k,
                                          spring_joints, spring_k)
    n = T.shape[1]

    def one(u: np.ndarray) -> np.ndarray:
        f_full = np.empty(T.shape[0])
        member_forces(T @ u, *members, f_full)
        return Tt @ f_full

    def force(u: np.ndarray) -> np.ndarray:
        u = np.asarray(u, dtype=float)
        if u.ndim == 1:
            return one(u)
        return np.stack([one(column) for column in u.reshape(n, -1).T], axis=1).reshape(u.shape)

    return force
