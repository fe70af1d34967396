"""Compiled blocks of steps (solver/step_kernels.py) against the Python step loops of solver/integrator.py.

Reference: the same analysis stepped in Python with SuperLU's solve twice a step (the loops the
kernels replace), to round-off as :func:`tests.solver.round_off.assert_round_off` measures it. The
closed-form and independent-ODE checks of tests/solver/test_integrator.py run through the kernels as
well (their ``compiled_steps`` parameter).
"""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import solver.compiled as compiled
import solver.step_kernels as step_kernels
from solver.analysis import Analysis
from solver.assembly import assemble
from solver.bridge import ModalModel
from solver.errors import SolverError
from solver.integrator import run, solve
from solver.irregularity import Irregularity
from solver.track import Track
from solver.vehicles import Train, ice3_coach, moving_forces, sprung_mass

from .beam_models import line_beam
from .round_off import assert_round_off

FIELDS = ["lam", "joint_u", "joint_v", "joint_a", "vehicle_u", "vehicle_v", "vehicle_a", "reactions",
          "member_forces", "envelope_u_min", "envelope_u_max", "envelope_a_max"]


@pytest.fixture
def kernel_calls(monkeypatch) -> list:
    """The names of the step kernels called in this test, one entry per block."""
    calls = []
    for name in ("alpha_steps", "energy_steps"):
        real = getattr(step_kernels, name)
        monkeypatch.setattr(step_kernels, name, lambda *a, real=real, name=name: calls.append(name) or real(*a))
    return calls


def _beam(n: int = 120, span: float = 60.0):
    """A 3-D simply supported steel beam (A = 1 m², Iy = 3 m⁴, Iz = 10 m⁴, J = 4 m⁴, 7.85 t/m, self weight)."""
    b, joints, members = line_beam(n, span, supports={0: "xyzX", n: "yzX"}, A=1.0, Iy=3.0, Iz=10.0, J=4.0)
    b.self_weight()
    return assemble(b.build()), joints, members


def _analysis(case: str, scheme: str) -> Analysis:
    """``wheels``: a sprung mass (5 t on 2 MN/m, 0.8 t wheel) and 12 m behind it a moving-force axle
    pair 2 × 150 kN, at 60 m/s, Δt = 1 ms, over a C² dip of 5 mm; ``forces``: the axle pair alone
    (no wheels); ``coaches``: two ICE 3 coaches (8 wheels) at 250 km/h. Over the 60 m beam of
    :func:`_beam` (120 members; ``fine``: the wheels over 480 members, a fine mesh whose K x is formed
    from the members' deformations), outputs at the quarter and mid span and members 30 and 60."""
    fine = case == "fine"
    asm, joints, members = _beam(480 if fine else 120)
    assert asm.fine_mesh == fine
    out = (joints[120], joints[240]) if fine else (joints[30], joints[60])
    kw = dict(scheme=scheme, output_joints=out, output_members=(30, 60))
    axles = moving_forces([150e3, 150e3], [0.0, 2.5])
    if case in ("wheels", "fine"):
        s = np.linspace(10.0, 14.0, 81)
        dip = -0.0025 * (1.0 - np.cos(2.0 * np.pi * (s - 10.0) / 4.0))
        return Analysis(asm, Train([sprung_mass(m_s=5000.0, k=2e6, c=2e4, m_w=800.0), axles], [0.0, 12.0]),
                        Track(tuple(members)), speed=60.0, dt=1e-3, duration=1.2,
                        irregularity=Irregularity.from_points(s, dip), **kw)
    if case == "forces":
        return Analysis(asm, Train([axles], [0.0]), Track(tuple(members)), speed=60.0, dt=1e-3, duration=1.2, **kw)
    return Analysis(asm, Train([ice3_coach(), ice3_coach()], [0.0, 25.9]), Track(tuple(members)),
                    speed=250 / 3.6, dt=2e-3, duration=1.3, **kw)


@pytest.mark.parametrize("scheme", ["energy-conserving", "generalized-alpha"])
@pytest.mark.parametrize("case", ["wheels", "forces", "coaches", "fine"])
def test_compiled_steps_equal_python_steps(monkeypatch, kernel_calls, case, scheme):
    """Every recorded output (λ, joint u, v, a, vehicle u, v, a, reactions, member end forces, the
    envelopes) of the compiled blocks equals the Python loop's to round-off, for wheels with a
    moving-force axle pair over a dip, moving forces alone (no wheels), two multibody coaches, and
    the wheels on a fine mesh; the kernel of the scheme ran, in blocks of at most 256 steps."""
    an = _analysis(case, scheme)
    ours = solve(an, compiled_steps=True)
    want = "energy_steps" if scheme == "energy-conserving" else "alpha_steps"
    assert kernel_calls and set(kernel_calls) == {want}
    assert len(kernel_calls) >= -(-(len(ours.t) - 1) // 256)
    fields = [f for f in FIELDS if getattr(ours, f).size]
    assert_round_off(monkeypatch, an, ours, fields)


def test_compiled_steps_record_the_same_contact_tension(kernel_calls):
    """A light wheel (1 t under a 50 kg body) driven at 50 m/s into a dip twice as deep as the one that
    lifts it (tests/solver/test_integrator.py's closed form) loses contact: the compiled run records
    the same wheel, first time (to the step) and count of tension steps as the Python loop, and its
    first tension λ to round-off."""
    v, Lw, s_a, m_w, m_s = 50.0, 4.0, -30.0, 1000.0, 50.0
    a = 2.0 * 9.81 * Lw**2 * (m_w + m_s) / (2.25 * np.pi**2 * v**2 * m_w)
    s = np.arange(s_a - 5.0, s_a + Lw + 5.0, 0.02)
    theta = 2 * np.pi * np.clip(s - s_a, 0.0, Lw) / Lw
    asm, _, members = _beam(20, 25.0)
    an = Analysis(asm, Train([sprung_mass(m_s=m_s, k=2e4, m_w=m_w)], [0.0]), Track(tuple(members)), speed=v,
                  dt=2e-4, start=-40.0, duration=0.4,
                  irregularity=Irregularity.from_points(s, -0.25 * a * (1 - np.cos(theta)) ** 2))
    ref, ours = solve(an, compiled_steps=False), solve(an, compiled_steps=True)
    assert kernel_calls
    assert len(ref.contact_tension) == 1 and len(ours.contact_tension) == 1
    (r,), (o,) = ref.contact_tension, ours.contact_tension
    assert (o.wheel, o.time, o.n_steps) == (r.wheel, r.time, r.n_steps) and o.n_steps > 1
    assert o.lam == pytest.approx(r.lam, rel=1e-6, abs=1e-3)
    assert ours.warnings == ref.warnings


def test_a_diverging_run_stops_with_the_same_message(kernel_calls):
    """An irregularity that is NaN from s = 30 m on makes the contact forces non-finite at the step the
    wheel reaches it: the compiled run raises the same SolverError (step and time) as the Python loop."""
    asm, _, members = _beam(40, 60.0)
    s = np.linspace(-100.0, 200.0, 3001)
    rho = Irregularity.from_points(s, np.zeros_like(s))
    bad = lambda x: np.where(np.asarray(x) >= 30.0, np.nan, rho(x))  # noqa: E731
    an = Analysis(asm, Train([sprung_mass()], [0.0]), Track(tuple(members)), speed=50.0, dt=1e-3, duration=1.5,
                  irregularity=bad)
    messages = []
    for compiled_steps in (False, True):
        with pytest.raises(SolverError) as err:
            solve(an, compiled_steps=compiled_steps)
        messages.append(str(err.value))
    assert kernel_calls and "contact forces are not finite" in messages[0]
    assert messages[1] == messages[0]


def test_progress_is_every_step_in_order(kernel_calls):
    """The generator yields step 0 after the set-up, then every step 1 … N once and in order (the GUI's
    progress bar and cancel rely on it), with t = n Δt."""
    an = _analysis("forces", "generalized-alpha")
    steps = [(p.step, p.t) for p in run(an, compiled_steps=True)]
    n = len(steps) - 1
    assert kernel_calls and [k for k, _ in steps] == list(range(n + 1))
    assert np.allclose([t for _, t in steps], an.dt * np.arange(n + 1), rtol=0, atol=1e-12)


def test_runs_the_kernels_do_not_cover_step_in_python(monkeypatch, kernel_calls):
    """Unilateral contact, a modal bridge, and runs shorter than COMPILED_STEPS_FROM steps when the
    caller does not ask, step in Python; with the threshold at 0 the same short run is compiled."""
    an = _analysis("wheels", "generalized-alpha")
    from dataclasses import replace

    solve(replace(an, contact="unilateral"), compiled_steps=True)
    solve(replace(an, representation=ModalModel(n_modes=6)), compiled_steps=True)
    assert an.duration / an.dt < compiled.COMPILED_STEPS_FROM
    solve(an)
    assert kernel_calls == []
    monkeypatch.setattr(compiled, "COMPILED_STEPS_FROM", 0)
    solve(an)
    assert kernel_calls


@pytest.mark.parametrize("scheme", ["energy-conserving", "generalized-alpha"])
def test_a_singular_contact_system_is_a_solver_error(monkeypatch, scheme):
    """A contact system that LAPACK finds singular (numpy.linalg.solve made to raise LinAlgError, as it
    does for an exactly singular S) stops the run with a SolverError on the analysis naming the step,
    not a traceback: in the Python loop at step 1, in compiled blocks (the kernel made to raise) as
    the block's steps 1 … 256."""
    an = _analysis("wheels", scheme)

    def singular(*args, **kwargs):
        raise np.linalg.LinAlgError("Singular matrix")

    with monkeypatch.context() as m:
        m.setattr(np.linalg, "solve", singular)
        with pytest.raises(SolverError) as err:
            solve(an, compiled_steps=False)
    assert [f.entity for f in err.value.faults] == ["analysis"]
    assert "at step 1 (t = 0.0010 s): the wheels' contact system is singular" in str(err.value)
    monkeypatch.setattr(step_kernels, "alpha_steps" if scheme == "generalized-alpha" else "energy_steps", singular)
    with pytest.raises(SolverError) as err:
        solve(an, compiled_steps=True)
    assert "between steps 1 and 256 (t = 0.0010 … 0.2560 s): the wheels' contact system is singular" in str(err.value)


def test_pair_arrays_hold_both_matrices_exactly():
    """solver.compiled_steps.pair_arrays puts two sparse matrices on the union of their patterns: rebuilt
    from the shared indices, each equals its input exactly (random 30 × 30 matrices, CSR and CSC, with
    every third stored value of the first set to a stored zero), and the kernel's product
    base − (A a + B b) equals scipy's to 1e-14 relative."""
    from solver.compiled_steps import pair_arrays

    rng = np.random.default_rng(7)
    for trial in range(10):
        A = sp.random(30, 30, 0.1, random_state=trial, format="csr")
        B = sp.random(30, 30, 0.15, random_state=100 + trial, format="csc")
        A.data[::3] = 0.0
        p, i, a, b = pair_arrays(A, B)
        for data, M in ((a, A), (b, B)):
            assert abs(sp.csr_matrix((data, i, p), shape=M.shape) - M).max() == 0.0
        base, u, w, out = rng.standard_normal(30), rng.standard_normal(30), rng.standard_normal(30), np.empty(30)
        step_kernels._rhs(p, i, a, b, base, u, w, out)
        want = base - (A @ u + B @ w)
        assert np.abs(out - want).max() <= 1e-14 * np.abs(want).max()
