"""The coupled Bauchau integrator (solver.integrator) against independent references.

Each test names its reference in the docstring: closed forms (Newmark's period
elongation, Frýba's moving-force series, statics), an independent coupled
modal ODE solved by scipy's solve_ivp, energy conservation, convergence rates.
SI units; deflections positive up, λ compression positive.
"""
import numpy as np
import pytest

from solver.analysis import Analysis
from solver.assembly import assemble
from solver.bridge import ModalModel
from solver.constants import G_ACCEL
from solver.irregularity import Irregularity
from solver.modal import modal
from solver.integrator import run, solve
from solver.track import Track
from solver.errors import SolverError
from solver.structure import StructureBuilder
from solver.vehicles import Train, Vehicle, ice3_coach, moving_forces, sprung_mass, vehicle_from_structure

from .beam_models import line_beam
from .references import fryba_moving_force, sprung_mass_modal_ode

# Simply supported beam of Yang & Wu (2001, Eng. Struct. 23, 452–469): L = 25 m, E = 2.87 GPa,
# I = 2.9 m⁴, μ = 2303 kg/m, so ω₁ = (π/L)²√(EI/μ) = 30.02 rad/s as the source states.
SPAN, E, I, MU = 25.0, 2.87e9, 2.9, 2303.0
# A softer beam (f₁ = 5.2 Hz) for the moving-force series, so that the load's exit (smoothed by
# the B-spline over a few knots) is short against the period: EI = 2.1e10 N·m², μ = 5000 kg/m.
FRYBA_EI, FRYBA_MU = 2.1e10, 5000.0


def ss_beam(n=40, L=SPAN, planar=True, self_weight=False, EI=E * I, mu=MU, **options):
    """A simply supported beam along x: pinned at x = 0, roller at x = L, torsion held at both ends.

    Planar (default): uy, rx, rz held everywhere so only the vertical plane moves. I = A = 1 so
    that E = EI and ρ = μ (kg/m). Returns (assembled, joints, members).
    """
    props = dict(E=EI, Iy=1.0, A=1.0, rho=mu, **options)
    b, joints, members = line_beam(n, L, supports={0: "xyzX", n: "yzX"}, everywhere="yXZ" if planar else "", **props)
    if self_weight:
        b.self_weight()
    return assemble(b.build()), joints, members


def one_wheel(vehicle):
    return Train([vehicle], [0.0])


def test_newmark_period_elongation_exact():
    """Free vibration of one mode after a moving force has left: the discrete solution obeys
    x_{n+1} + x_{n−1} = 2 cos(ω_num Δt) x_n with ω_num = (2/Δt)·atan(ωΔt/2) (Newmark β = ¼, γ = ½,
    undamped; e.g. Hughes, The Finite Element Method, §9.3). Checked to 1e-8 for a coarse Δt."""
    asm, joints, members = ss_beam(n=20)
    dt = 0.02  # ω Δt ≈ 0.65: ω_num is 3.4 % below ω
    an = Analysis(asm, one_wheel(moving_forces([1e5], [0.0])), Track(tuple(members)), speed=50.0, dt=dt,
                  representation=ModalModel(n_modes=1), output_joints=(joints[10],), tail=3.0,
                  track_profile="follows", scheme="energy-conserving")
    res = solve(an)
    omega = modal(asm, n_modes=1).omega[0]
    w = res.joint_history(joints[10], "uz")
    free = res.t > res.t[-1] - 2.5
    x = w[free]
    k = np.argsort(-np.abs(x[1:-1]))[:20] + 1
    cos_num = (x[k + 1] + x[k - 1]) / (2 * x[k])
    expected = np.cos(2 * np.arctan(omega * dt / 2))
    np.testing.assert_allclose(cos_num, expected, rtol=0, atol=1e-8)


def test_second_order_convergence_in_time():
    """Self-convergence of the midspan deflection of the full FE beam under a sprung mass: the error
    ‖w_Δt − w_{Δt/2}‖∞ at common times falls as Δt² (fitted slope 2 ± 0.1)."""
    asm, joints, members = ss_beam(n=20)
    mid = joints[10]
    runs = {}
    for dt in (4e-3, 2e-3, 1e-3, 5e-4):
        an = Analysis(asm, one_wheel(sprung_mass()), Track(tuple(members)), speed=30.0, dt=dt, duration=1.0,
                      output_joints=(mid,))
        res = solve(an)
        runs[dt] = res.joint_history(mid, "uz")[:: int(round(4e-3 / dt))]
    dts = sorted(runs, reverse=True)
    errs = [np.abs(runs[a] - runs[b]).max() for a, b in zip(dts[:-1], dts[1:])]
    slope = np.polyfit(np.log(dts[:-1]), np.log(errs), 1)[0]
    assert abs(slope - 2.0) < 0.1


@pytest.mark.parametrize("compiled_steps", [False, True])
def test_energy_conserved_for_a_standing_vehicle_released_out_of_equilibrium(compiled_steps):
    """Undamped ICE3 coach standing on an undamped beam, released from the undeformed state under
    gravity: with fixed constraints Bauchau's scheme conserves E = ½vᵀMv + ½uᵀKu − Pᵀu exactly, so
    E stays at its initial value to 1e-9 of the energy exchanged, over 5000 steps — stepped in
    Python and in compiled blocks (solver/step_kernels.py)."""
    asm, joints, members = ss_beam(n=20, self_weight=True)
    car = ice3_coach(c_p=0.0, c_s=0.0)
    an = Analysis(asm, one_wheel(car), Track(tuple(members)), speed=0.0, dt=1e-3, duration=5.0, start=22.0,
                  track_profile="follows", initial_state="undeformed", record_energy=True, scheme="energy-conserving")
    res = solve(an, compiled_steps=compiled_steps)
    assert len(res.t) == 5001
    E_total = res.energy.sum(axis=1)
    scale = res.energy[:, 0].max()
    assert scale > 1.0  # it really moves
    assert np.abs(E_total - E_total[0]).max() < 1e-9 * scale


@pytest.mark.parametrize("speed, compiled_steps", [(30.0, False), (100.0, False), (100.0, True)])
def test_moving_force_matches_fryba_series(speed, compiled_steps):
    """Constant force Q crossing a simply supported beam vs Frýba's undamped modal series (60 modes):
    peak midspan deflection during the crossing and peak free vibration after it within 0.5 % (also
    stepped in compiled blocks, solver/step_kernels.py)."""
    n, m = 40, 4
    asm, joints, members = ss_beam(n=n, EI=FRYBA_EI, mu=FRYBA_MU)
    Q = 1e5
    an = Analysis(asm, one_wheel(moving_forces([Q], [0.0])), Track(tuple(members)), speed=speed, dt=5e-4,
                  knots_per_element=m, output_joints=(joints[n // 2],), tail=0.5)
    res = solve(an, compiled_steps=compiled_steps)
    w = res.joint_history(joints[n // 2], "uz")
    t = res.t - (2 * SPAN / n) / speed  # the force starts two elements before the beam
    ref = fryba_moving_force(SPAN / 2, t, Q, speed, SPAN, FRYBA_EI, FRYBA_MU)
    on, after = (t >= 0) & (t <= SPAN / speed), t > SPAN / speed
    assert w[on].min() == pytest.approx(ref[on].min(), rel=5e-3)
    assert np.abs(w[after]).max() == pytest.approx(np.abs(ref[after]).max(), rel=5e-3)


def test_modal_bridge_matches_fryba_series():
    """The modal bridge representation (10 modes) gives the same Frýba peak within 0.5 %."""
    n = 40
    asm, joints, members = ss_beam(n=n, EI=FRYBA_EI, mu=FRYBA_MU)
    an = Analysis(asm, one_wheel(moving_forces([1e5], [0.0])), Track(tuple(members)), speed=30.0, dt=5e-4,
                  knots_per_element=4, representation=ModalModel(n_modes=10), output_joints=(joints[n // 2],))
    res = solve(an)
    assert len(res.modes_hz) == 10
    t = res.t - (2 * SPAN / n) / 30.0
    ref = fryba_moving_force(SPAN / 2, t, 1e5, 30.0, SPAN, FRYBA_EI, FRYBA_MU)
    assert res.joint_history(joints[n // 2], "uz").min() == pytest.approx(ref.min(), rel=5e-3)


@pytest.mark.parametrize("compiled_steps", [False, True])
def test_sprung_mass_matches_independent_modal_ode(compiled_steps):
    """Yang & Wu (2001) sprung mass (5750 kg, 1595 kN/m, massless wheel) at 100 km/h over their
    25 m beam vs the coupled modal ODE (8 modes) solved by solve_ivp (DOP853, rtol 1e-8):
    peak midspan deflection within 0.5 %, peak body acceleration within 2 % — stepped in Python and
    in compiled blocks (solver/step_kernels.py)."""
    n = 60
    asm, joints, members = ss_beam(n=n)
    v = 100 / 3.6
    t0 = (2 * SPAN / n) / v
    an = Analysis(asm, one_wheel(sprung_mass()), Track(tuple(members)), speed=v, dt=5e-4,
                  output_joints=(joints[n // 2],), duration=t0 + SPAN / v)
    res = solve(an, compiled_steps=compiled_steps)
    _, w_ref, zdd_ref, _ = sprung_mass_modal_ode(SPAN, E * I, MU, 5750.0, 1.595e6, 0.0, v, SPAN / v)
    w = res.joint_history(joints[n // 2], "uz")
    assert w.min() == pytest.approx(w_ref.min(), rel=5e-3)
    a_body = res.vehicle_a[:, 0]
    assert np.abs(a_body).max() == pytest.approx(np.abs(zdd_ref).max(), rel=2e-2)


def _roughness(kind):
    """max |Δ²λ| while a 1.8 t wheel under a sprung mass crosses a 10-element 25 m beam at 50 m/s."""
    asm, joints, members = ss_beam(n=10, self_weight=True)
    car = sprung_mass(m_w=1800.0)
    an = Analysis(asm, one_wheel(car), Track(tuple(members)), speed=50.0, dt=1e-3, interpolation=kind)
    res = solve(an)
    on = (res.wheel_s[:-1, 0] > 0) & (res.wheel_s[:-1, 0] < SPAN)
    lam = res.lam[on, 0]
    return np.abs(np.diff(lam, 2)).max()


def test_bspline_lambda_several_times_smoother_than_hermite():
    """docs/design.md §3/§7: with a massive wheel on a coarse mesh, Hermite's C¹ influence line makes λ kick
    at every joint (v²·∂²L_b/∂s² jumps); the C² B-spline does not. Largest second difference of λ:
    Hermite at least 3× the B-spline's."""
    assert _roughness("hermite") > 3.0 * _roughness("bspline")


def test_static_stage_sums_to_train_weight_and_reactions_balance():
    """Two ICE3 coaches standing across a two-span beam (coupled static stage): Σλ equals the train
    weight to 1e-9, and the vertical support reactions carry beam self-weight plus train weight."""
    b, joints, members = line_beam(40, 60.0, supports={0: "xyzX", 20: "yzX", 40: "yzX"}, everywhere="yXZ",
                                   E=E * I, Iy=1.0, A=1.0, rho=MU)
    b.self_weight()
    asm = assemble(b.build())
    train = Train.from_cars([ice3_coach(), ice3_coach()], gap=1.0)
    an = Analysis(asm, train, Track(tuple(members)), speed=50.0, dt=1e-3, duration=0.01, start=55.0)
    res = solve(an)
    weight = 2 * ice3_coach().mass * G_ACCEL
    assert res.static.lam_sum == pytest.approx(weight, rel=1e-9)
    assert res.static.train_weight == pytest.approx(weight, rel=1e-12)
    assert res.static.reactions[:, 2].sum() == pytest.approx(weight + MU * 60.0 * G_ACCEL, rel=1e-9)
    assert np.all(res.static.lam > 0)
    assert np.all((res.wheel_s[0] > 0) & (res.wheel_s[0] < 60.0))  # every wheel on the beam


def test_contact_tension_detected_at_an_irregularity_dip():
    """A 1 t wheel (light body above) on rigid ground runs into a C² dip ρ = −(a/4)(1 − cos θ)²,
    θ = 2π(s − s_a)/Lw: λ ≈ (m_w + m_s) g + m_w v² ρ'', and min ρ'' = −2.25 π² a / Lw² (at cos θ = ¼),
    so the wheel is pulled off the rail when a > g Lw² (m_w + m_s) / (2.25 π² v² m_w). Twice that
    depth is flagged, at a position inside the dip; half of it is not, and its λ minimum follows
    the closed form within 5 %."""
    v, Lw, s_a, m_w, m_s = 50.0, 4.0, -30.0, 1000.0, 50.0
    a_crit = G_ACCEL * Lw**2 * (m_w + m_s) / (2.25 * np.pi**2 * v**2 * m_w)
    asm, joints, members = ss_beam(n=10)
    out = {}
    for factor in (2.0, 0.5):
        a = factor * a_crit
        s = np.arange(s_a - 5.0, s_a + Lw + 5.0, 0.02)
        theta = 2 * np.pi * np.clip(s - s_a, 0.0, Lw) / Lw
        car = sprung_mass(m_s=m_s, k=2e4, m_w=m_w)
        irr = Irregularity.from_points(s, -0.25 * a * (1 - np.cos(theta)) ** 2)
        an = Analysis(asm, one_wheel(car), Track(tuple(members)), speed=v, dt=2e-4, start=-40.0, duration=0.4,
                      irregularity=irr)
        out[factor] = solve(an)
    flagged = out[2.0]
    assert not flagged.valid
    (record,) = flagged.contact_tension
    assert record.wheel == 0 and s_a <= record.position <= s_a + Lw
    assert any("contact tension at wheel 1" in w for w in flagged.warnings)
    safe = out[0.5]
    assert safe.valid
    assert safe.lam[:, 0].min() == pytest.approx(0.5 * (m_w + m_s) * G_ACCEL, rel=0.05)


def test_moving_force_and_stiff_light_vehicle_agree():
    """A 50 kg body on a very stiff spring over a massless wheel is, for a 57 t beam, a constant
    moving force Q = m g: midspan deflection histories agree within 1 % of the peak."""
    asm, joints, members = ss_beam(n=20)
    m = 50.0
    common = dict(speed=40.0, dt=1e-3, output_joints=(joints[10],))
    stiff = solve(Analysis(asm, one_wheel(sprung_mass(m_s=m, k=1e9)), Track(tuple(members)), **common))
    force = solve(Analysis(asm, one_wheel(moving_forces([m * G_ACCEL], [0.0])), Track(tuple(members)), **common))
    w1, w2 = stiff.joint_history(joints[10], "uz"), force.joint_history(joints[10], "uz")
    assert np.abs(w1 - w2).max() < 0.01 * np.abs(w2).max()
    np.testing.assert_allclose(force.lam.shape, (len(force.t_half), 0))


def test_level_track_removes_dead_load_from_the_interaction():
    """Track level under dead load: the constraint is measured from the dead-load state, so by
    superposition (linear system) λ does not depend on the beam's self-weight."""
    lam = []
    for self_weight in (False, True):
        asm, joints, members = ss_beam(n=20, self_weight=self_weight)
        an = Analysis(asm, one_wheel(sprung_mass(m_w=500.0)), Track(tuple(members)), speed=40.0, dt=1e-3)
        lam.append(solve(an).lam[:, 0])
    np.testing.assert_allclose(lam[1], lam[0], rtol=1e-9, atol=1e-9 * np.abs(lam[0]).max())


def test_generator_yields_progress_and_can_be_stopped():
    """run() is a generator: step 0 once set up, then one Progress per step in order; closing it
    early stops the run."""
    asm, joints, members = ss_beam(n=10)
    an = Analysis(asm, one_wheel(sprung_mass()), Track(tuple(members)), speed=40.0, dt=1e-3, duration=0.05)
    steps = [p.step for p in run(an)]
    assert steps == list(range(0, 51))
    gen = run(an)
    next(gen)
    gen.close()  # cancelling is simply stopping


def test_custom_structure_vehicle_equals_template():
    """A sprung mass built as a custom FE structure (body joint with a lumped mass on a spring over
    a wheel joint, as LARSA users model vehicles) and the template sprung mass are the same linear
    system: λ histories agree to 1e-9 of the static wheel load."""
    m_s, k, m_w = 5750.0, 1.595e6, 800.0
    vb = StructureBuilder()
    wheel = vb.add_joint(0.0, 0.0, 0.0, restraint="xyXYZ", label="wheel")
    body = vb.add_joint(0.0, 0.0, 1.0, restraint="xyXYZ", label="body")
    vb.add_spring(body, wheel, [0, 0, k, 0, 0, 0])
    vb.add_mass(body, m_s)
    vb.add_mass(wheel, m_w)
    vb.self_weight()
    custom = Train([vehicle_from_structure(assemble(vb.build()), [wheel], "custom")], [0.0])
    asm, joints, members = ss_beam(n=20)
    lam = []
    for train in (custom, one_wheel(sprung_mass(m_s=m_s, k=k, m_w=m_w))):
        lam.append(solve(Analysis(asm, train, Track(tuple(members)), speed=40.0, dt=1e-3)).lam[:, 0])
    np.testing.assert_allclose(lam[0], lam[1], rtol=0, atol=1e-9 * (m_s + m_w) * G_ACCEL)


def test_coarse_time_step_warns_and_bad_settings_are_listed():
    """Δt coarse for the frequency of interest gets a warning quoting Newmark's frequency error
    1 − (2/(ωΔt))·atan(ωΔt/2); bad settings are all reported at once, each naming its field."""
    asm, joints, members = ss_beam(n=10)
    an = Analysis(asm, one_wheel(sprung_mass()), Track(tuple(members)), speed=40.0, dt=0.01, duration=0.02,
                  f_interest=30.0)
    res = solve(an)
    w = 2 * np.pi * 30.0
    err = 1 - (2 / (w * 0.01)) * np.arctan(w * 0.01 / 2)
    assert any(f"frequency error {100 * err:.1f} %" in m for m in res.warnings)
    bad = Analysis(asm, one_wheel(sprung_mass()), Track(tuple(members)), speed=-1.0, dt=0.0,
                   interpolation="linear", knots_per_element=0, output_joints=(999,))
    with pytest.raises(SolverError) as info:
        solve(bad)
    text = str(info.value)
    for field in ("speed", "time step", "interpolation", "knots per element", "output joint 999"):
        assert field in text


def test_wheels_travelling_more_than_a_knot_interval_per_step_are_warned():
    """A 25 m span of 10 elements (2.5 m) with 2 knots per element has knots 1.25 m apart: at
    40 m/s, Δt = 0.04 s moves the wheel v·Δt = 1.6 m per step, more than a knot interval — warned,
    naming the travel, the spacing and the largest Δt = 1.25/40 = 0.03125 s that keeps within it;
    Δt = 0.03 s (1.2 m) is not warned, nor a moving-force train (no contact forces)."""
    asm, joints, members = ss_beam(n=10)

    def warnings(dt, car=None):
        an = Analysis(asm, one_wheel(car or sprung_mass()), Track(tuple(members)), speed=40.0, dt=dt, duration=0.12,
                      f_interest=1.0)
        return [m for m in solve(an).warnings if "per step" in m]

    (msg,) = warnings(0.04)
    assert "v·Δt = 1.6 m" in msg and "knot spacing 1.25 m" in msg and "Δt ≤ 0.0312 s" in msg
    assert warnings(0.03) == []
    assert warnings(0.04, moving_forces([98e3], [0.0])) == []


def test_vehicle_with_an_inert_dof_is_rejected_before_solving():
    """docs/design.md §6: a vehicle DOF with neither mass nor stiffness is caught before the run, naming the car."""
    asm, joints, members = ss_beam(n=10)
    M = np.diag([1000.0, 0.0, 500.0])
    K = np.array([[1e6, 0, -1e6], [0, 0, 0], [-1e6, 0, 1e6]])
    car = Vehicle(name="broken", M=M, C=np.zeros((3, 3)), K=K, P=np.array([-9806.65, 0, -4903.3]),
                  wheel_dofs=np.array([2]), wheel_x=np.array([0.0]), dof_labels=("body z", "loose", "wheel z"),
                  mass=1500.0, length=0.0)
    with pytest.raises(SolverError, match="car 1: .*loose"):
        solve(Analysis(asm, one_wheel(car), Track(tuple(members)), speed=10.0, dt=1e-3))


def test_irregularity_drives_a_sprung_mass_with_the_closed_form_transmissibility():
    """A damped sprung mass (m, k, c = 2ζ√(km)) on rigid ground follows a sinusoidal irregularity
    ρ = a·sin(2πs/λ): at steady state the body amplitude is a·√((k² + (cω)²)/((k − mω²)² + (cω)²)),
    ω = 2πv/λ (base-excitation transmissibility, e.g. Chopra, Dynamics of Structures, §3.6). 1 %."""
    m, k, zeta, a, lam_w, v = 5750.0, 1.595e6, 0.1, 2e-3, 10.0, 20.0
    c = 2 * zeta * np.sqrt(k * m)
    s = np.arange(-200.0, -5.0, 0.05)
    ramp = np.clip((s + 200.0) / 20.0, 0.0, 1.0) ** 3  # a smooth onset from rest
    irr = Irregularity.from_points(s, a * ramp * np.sin(2 * np.pi * s / lam_w))
    asm, joints, members = ss_beam(n=10)
    res = solve(Analysis(asm, one_wheel(sprung_mass(m_s=m, k=k, c=c)), Track(tuple(members)), speed=v, dt=1e-3,
                         start=-199.0, duration=8.0, irregularity=irr))
    w = 2 * np.pi * v / lam_w
    expected = a * np.sqrt((k**2 + (c * w) ** 2) / ((k - m * w**2) ** 2 + (c * w) ** 2))
    steady = (res.t > 6.0)
    z = res.vehicle_u[steady, 0] - res.static.vehicle_u[0]
    assert 0.5 * (z.max() - z.min()) == pytest.approx(expected, rel=1e-2)


def test_wrong_types_in_settings_are_messages_not_tracebacks():
    """Strings or booleans where numbers belong give SolverError messages naming the field."""
    asm, joints, members = ss_beam(n=10)
    bad = Analysis(asm, one_wheel(sprung_mass()), Track(tuple(members)), speed=True, dt="0.01", tail="x",
                   start="far")
    with pytest.raises(SolverError) as info:
        solve(bad)
    for field in ("speed", "time step", "tail", "start position"):
        assert field in str(info.value)
    with pytest.raises(SolverError, match="whole number"):
        ModalModel(n_modes="4")


def test_recorded_member_forces_under_dead_load_against_the_closed_form():
    """Closed form, simply supported beam under its self-weight q = μ g (N/m), span L: the bending
    moment at x is M(x) = q x (L − x)/2 and the shear V(x) = q (L/2 − x). A moving force still on
    the approach (it reaches the beam after the run's 0.1 s) leaves the static state: the recorded
    member end forces of the first member and of the member left of midspan equal it at every step,
    end i (x_i) and end j (x_j), to 1e-6 relative. Local axes: z up, so the joints exert V_z,i = +V(x_i), V_z,j = −V(x_j),
    M_y,i = +M(x_i), M_y,j = −M(x_j) (θ_y = −dw/dx; as test_assembly's fixed-end test)."""
    n = 20
    asm, joints, members = ss_beam(n=n, self_weight=True)
    an = Analysis(asm, one_wheel(moving_forces([1e5], [0.0])), Track(tuple(members)), speed=50.0, dt=0.01,
                  start=-10.0, duration=0.1, output_members=(members[0], members[n // 2 - 1]))
    res = solve(an)
    q, h = MU * 9.80665, SPAN / n
    M = lambda x: q * x * (SPAN - x) / 2.0
    V = lambda x: q * (SPAN / 2.0 - x)
    rtol = 1e-6
    for k, x_i in enumerate((0.0, (n // 2 - 1) * h)):
        f = res.member_forces[:, k]
        x_j = x_i + h
        np.testing.assert_allclose(f[:, 2], V(x_i), rtol=rtol, atol=rtol * q * SPAN)
        np.testing.assert_allclose(f[:, 8], -V(x_j), rtol=rtol, atol=rtol * q * SPAN)
        np.testing.assert_allclose(f[:, 4], M(x_i), rtol=rtol, atol=rtol * q * SPAN ** 2)
        np.testing.assert_allclose(f[:, 10], -M(x_j), rtol=rtol, atol=rtol * q * SPAN ** 2)
