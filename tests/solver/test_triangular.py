"""The compiled substitutions over SuperLU's factor (solver/triangular.py) and Factorised's choice.

References: scipy.sparse.linalg.spsolve and numpy.linalg.solve (dense LAPACK) of the same systems;
for whole runs, the same analysis solved with SuperLU's own ``solve`` (twice a step: the path that
one solve a step, solver.triangular.ConstraintColumns, replaces on compiled models).
"""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import solver.bridge as bridge
import solver.compiled as compiled
import solver.integrator as integrator
import solver.triangular as triangular
from solver.analysis import Analysis
from solver.assembly import assemble
from solver.bridge import Factorised, bridge_system, effective_mass
from solver.integrator import solve
from solver.track import Track
from solver.compiled import cache_dir
from solver.triangular import TriangularFactor
from solver.step_solves import TwoSolves, step_solves
from solver.vehicles import Train, ice3_coach, moving_forces, sprung_mass

from .beam_models import line_beam
from .round_off import assert_round_off, rel


def _spd(n: int, density: float, seed: int) -> sp.csc_matrix:
    """A random sparse symmetric positive definite matrix: B Bᵀ plus a diagonal of n."""
    B = sp.random(n, n, density, random_state=seed, format="csr")
    return sp.csc_matrix(B @ B.T + n * sp.eye(n))


def _beam_effective_mass() -> sp.csc_matrix:
    """M + (Δt/2) C + (Δt²/4) K of a 3-D 40-member beam (Δt = 0.01 s), in the bridge's DOF order."""
    b, _, _ = line_beam(40, 40.0, supports={0: "xyzX", 40: "yzX"})
    return sp.csc_matrix(effective_mass(bridge_system(assemble(b.build())), 0.01))


@pytest.mark.parametrize("permc", ["NATURAL", "MMD_AT_PLUS_A"])
@pytest.mark.parametrize("make", [lambda: _spd(300, 0.01, 1), lambda: _spd(800, 0.003, 2), _beam_effective_mass],
                         ids=["spd300", "spd800", "beam"])
def test_substitutions_match_spsolve_and_dense_solve(make, permc):
    """x = A⁻¹ b from the factor's triangles: residual ‖A x − b‖/‖b‖ ≤ 1e-12, agreement with spsolve
    and numpy.linalg.solve to 1e-12 relative, for one vector and blocks of 1, 3 and 8 columns (C and
    Fortran order), and for sparse right-hand sides (unit vectors, whose zeros the forward pass skips)."""
    A = make()
    n = A.shape[0]
    tf = TriangularFactor(Factorised._splu(A, permc))
    rng = np.random.default_rng(0)
    dense = A.toarray()
    for b in (rng.standard_normal(n), rng.standard_normal((n, 1)), rng.standard_normal((n, 3)),
              np.asfortranarray(rng.standard_normal((n, 8))), np.eye(n)[:, [0, n // 2, n - 1]]):
        x = tf.solve(b)
        assert x.shape == b.shape
        assert rel(A @ x, b) <= 1e-12
        assert rel(x, np.asarray(spla.spsolve(A, b)).reshape(b.shape)) <= 1e-12
        assert rel(x, np.linalg.solve(dense, b)) <= 1e-12


def test_pivoted_factor_is_refused_and_factorised_keeps_superlu(monkeypatch):
    """A symmetric indefinite matrix with zero diagonal entries ([[0, 1], [1, 0]] blocks plus a
    coupling) needs row pivoting: TriangularFactor refuses the factor (its rows and columns are
    ordered differently) and Factorised, above the compiled threshold, falls back to SuperLU's solve (no
    ``triangles``), whose result
    numpy.linalg.solve confirms."""
    A = sp.csc_matrix(np.array([[0.0, 1.0, 0.0, 0.0], [1.0, 0.0, 0.5, 0.0], [0.0, 0.5, 0.0, 1.0],
                                [0.0, 0.0, 1.0, 0.0]]))
    lu = spla.splu(A, permc_spec="NATURAL")
    assert not np.array_equal(lu.perm_r, lu.perm_c)
    with pytest.raises(ValueError, match="permutations differ"):
        TriangularFactor(lu)
    assert Factorised._triangular(lu) is None
    monkeypatch.setattr(compiled, "COMPILED_FROM", 0)
    monkeypatch.setattr(Factorised, "_splu", staticmethod(lambda A, permc: spla.splu(A, permc_spec="NATURAL")))
    f = Factorised(A, "A")
    b = np.arange(1.0, 5.0)
    assert f.triangles is None
    np.testing.assert_allclose(f.solve(b), np.linalg.solve(A.toarray(), b), rtol=1e-14)


def test_factorised_uses_the_substitutions_from_the_threshold(monkeypatch):
    """Factorised solves with TriangularFactor from COMPILED_FROM DOFs on and with SuperLU below;
    both agree with numpy.linalg.solve to 1e-12."""
    A = _spd(200, 0.02, 3)
    b = np.random.default_rng(1).standard_normal(200)
    ref = np.linalg.solve(A.toarray(), b)
    for threshold, owner in ((0, TriangularFactor), (201, spla.SuperLU)):
        monkeypatch.setattr(compiled, "COMPILED_FROM", threshold)
        solve_ = Factorised(A, "test").solve
        assert isinstance(solve_.__self__, owner)
        assert rel(solve_(b), ref) <= 1e-12


@pytest.mark.parametrize("scheme", ["generalized-alpha", "energy-conserving"])
def test_run_with_substitutions_equals_run_with_superlu(monkeypatch, scheme):
    """A two-coach ICE 3 train (8 wheels) at 250 km/h over a 3-D 60 m beam of 120 members: the
    contact forces λ and the output joint's displacements with the compiled substitutions and two
    solves a step (threshold forced to 0; this banded factor's columns of L⁻¹ are refused, so no
    ConstraintColumns) equal those with SuperLU's solve (threshold forced above the model) to
    round-off (:func:`~tests.solver.round_off.assert_round_off`) — the same factor, the updates in another order.
    Section: A = 1 m², Iy = 3 m⁴, Iz = 10 m⁴, J = 4 m⁴, steel, 7.85 t/m (dead-load midspan
    deflection ≈ 2 cm)."""
    b, joints, members = line_beam(120, 60.0, supports={0: "xyzX", 120: "yzX"}, A=1.0, Iy=3.0, Iz=10.0, J=4.0)
    b.self_weight()
    asm = assemble(b.build())
    train = Train([ice3_coach(), ice3_coach()], [0.0, 25.9])
    an = Analysis(asm, train, Track(tuple(members)), speed=250 / 3.6, dt=2e-3, duration=0.3, scheme=scheme,
                  output_joints=(joints[60],))
    monkeypatch.setattr(compiled, "COMPILED_FROM", 0)
    made = []
    real = integrator.step_solves
    monkeypatch.setattr(integrator, "step_solves", lambda *a: made.append(real(*a)) or made[-1])
    ours = solve(an)
    assert len(made) == 1 and isinstance(made[0], TwoSolves) and made[0].solve.__self__.__class__ is TriangularFactor
    assert_round_off(monkeypatch, an, ours, ["lam", "joint_u"])


def _one_solve_columns(monkeypatch) -> list:
    """Runs in this context use the compiled substitutions and, whatever the factor's fill, one solve a
    step (solver.triangular.ConstraintColumns): the step solvers made are appended to the list."""
    monkeypatch.setattr(compiled, "COMPILED_FROM", 0)
    monkeypatch.setattr(triangular, "COLUMNS_MAX_RATIO", 1e9)
    made = []
    real = integrator.step_solves
    monkeypatch.setattr(integrator, "step_solves", lambda *a: made.append(real(*a)) or made[-1])
    return made


def _bump(s0: float, h: float, length: float):
    """ρ(s) = h sin⁴(π (s − s0)/ℓ) on s0 < s < s0 + ℓ, else 0 (m): a bump a wheel flies off at speed."""
    def rho(s):
        x = (np.asarray(s, float) - s0) / length
        return np.where((x > 0) & (x < 1), h * np.sin(np.pi * x) ** 4, 0.0)
    return rho


@pytest.mark.parametrize("case", ["energy-conserving", "generalized-alpha", "unilateral"])
def test_one_solve_a_step_equals_two_solves(monkeypatch, case):
    """Reference: the same run with SuperLU's solve twice a step (predictor, then the contact forces'
    correction) and the track flexibility's columns by solves. One forward and one backward
    substitution a step, the correction applied between them through the sparse columns of
    L⁻¹ P Gᵀ and U⁻ᵀ P Gᵀ (solver.triangular.ConstraintColumns), sums the same products in another
    order: each output (λ, joint displacements and accelerations, vehicle states, reactions, gaps)
    agrees with the reference to round-off as :func:`~tests.solver.round_off.assert_round_off` measures it.

    Model: a 3-D 60 m simply supported beam of 120 members (the section of the test above), a
    sprung mass (5 t on 2 MN/m, 0.8 t wheel) followed 12 m behind by a moving-force axle pair of
    2 × 150 kN, at 60 m/s, Δt = 1 ms; "unilateral": a 20 mm, 1.5 m bump 20 m along the track under
    the sprung mass (generalised-α, plastic landing), so that its wheel flies — checked."""
    b, joints, members = line_beam(120, 60.0, supports={0: "xyzX", 120: "yzX"}, A=1.0, Iy=3.0, Iz=10.0, J=4.0)
    b.self_weight()
    asm = assemble(b.build())
    train = Train([sprung_mass(m_s=5000.0, k=2e6, c=2e4, m_w=800.0), moving_forces([150e3, 150e3], [0.0, 2.5])],
                  [0.0, 12.0])
    kw = dict(speed=60.0, dt=1e-3, duration=1.2, output_joints=(joints[30], joints[60]))
    if case == "unilateral":
        kw.update(contact="unilateral", irregularity=_bump(20.0, 0.02, 1.5), scheme="generalized-alpha")
    else:
        kw.update(scheme=case)
    an = Analysis(asm, train, Track(tuple(members)), **kw)
    made = _one_solve_columns(monkeypatch)
    ours = solve(an)
    assert len(made) == 1 and isinstance(made[0], triangular.ConstraintColumns)
    fields = ["lam", "joint_u", "joint_a", "vehicle_u", "reactions"]
    if case == "unilateral":
        assert ours.contact_loss  # the wheel flew
        fields.append("gap")
    assert_round_off(monkeypatch, an, ours, fields)


def test_constraint_columns_against_dense_algebra():
    """Reference: numpy.linalg.solve with the dense matrix. For random SPD matrices and the 3-D beam's
    effective mass, in both orderings, and 40 random sparse rows G: values = (G A⁻¹ b)[cols], the
    corrected backward substitution = A⁻¹ (b − Gᵀ r) with r on repeated columns, and
    flexibility = G A⁻¹ Gᵀ, each to 1e-12 relative; G itself is left unchanged."""
    rng = np.random.default_rng(5)
    for A in (_spd(300, 0.01, 1), _spd(800, 0.003, 2), _beam_effective_mass()):
        n, dense = A.shape[0], A.toarray()
        G = sp.random(40, n, 0.01, random_state=3, format="csr")
        G_before = G.copy()
        for permc in ("NATURAL", "MMD_AT_PLUS_A"):
            cc = triangular.ConstraintColumns.build(TriangularFactor(Factorised._splu(A, permc), A), G,
                                                    max_entries=10**9)
            b = rng.standard_normal(n)
            y = cc.forward(b)
            cols = np.array([0, 3, 5, 39, 3, 17])
            want = G @ np.linalg.solve(dense, b)
            assert np.abs(cc.values(y, cols) - want[cols]).max() <= 1e-12 * np.abs(want).max()
            coef = rng.standard_normal(cols.size)
            cc.subtract(y, cols, coef)
            ref = np.linalg.solve(dense, b - G.T @ np.bincount(cols, coef, minlength=40))
            assert rel(cc.backward(y), ref) <= 1e-12
            F = G.toarray() @ np.linalg.solve(dense, G.toarray().T)
            rows, cols = np.array([1, 7, 39]), np.arange(40)
            assert np.abs(cc.flexibility(rows, cols) - F[rows]).max() <= 1e-12 * np.abs(F).max()
        assert (G != G_before).nnz == 0


def test_constraint_columns_refused_when_larger_than_the_factor(monkeypatch):
    """The banded factor of a long, thin beam (natural order) has columns of L⁻¹ down to its last row:
    W and V would hold ~n_b·N/2 entries, more than the factor (COLUMNS_MAX_RATIO = 1), so build
    refuses and the step keeps two solves (solver.step_solves.TwoSolves); a factor made without A
    (no elimination tree) is refused too. The 3-D beam under the first test's basis rows, 120
    members: measured against the factor's own count."""
    A = _beam_effective_mass()
    lu = Factorised._splu(A, "NATURAL")
    tf = TriangularFactor(lu, A)
    G = sp.csr_matrix(np.eye(A.shape[0])[::6])  # one row per joint: local rows all along the beam
    assert triangular.ConstraintColumns.build(tf, G) is None
    assert triangular.ConstraintColumns.build(TriangularFactor(lu), G, max_entries=10**9) is None
    assert triangular.ConstraintColumns.build(tf, G, max_entries=10**9) is not None
    monkeypatch.setattr(compiled, "COMPILED_FROM", 0)
    f = Factorised(A, "A")
    assert f.triangles is not None and isinstance(step_solves(f, G, G.shape[0]), TwoSolves)


def test_kernel_cache_is_not_written_next_to_the_package():
    """The kernels' on-disk cache lives in the user's cache directory ($XDG_CACHE_HOME or ~/.cache on
    Linux), not in solver/__pycache__ (numba's default for a writable source tree)."""
    TriangularFactor(Factorised._splu(_spd(50, 0.05, 4), "NATURAL")).solve(np.ones(50))
    package = Path(bridge.__file__).parent
    assert not list(package.rglob("*.nbi")) and not list(package.rglob("*.nbc"))
    if os.name == "posix" and os.uname().sysname == "Linux":
        base = os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache")
        assert cache_dir() == os.path.join(base, "vtsi", "numba")
