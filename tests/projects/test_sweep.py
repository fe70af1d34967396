"""Speed sweeps (projects.sweep): serial, process pool and dask give the same numbers; cancel;
validation of the sweep object."""
import copy
import csv
import json
import threading

import numpy as np
import pytest

from projects.document import Project
from projects.errors import ProjectError
from projects.examples import example_path
from projects.fileio import load_project
from projects.sweep import KMH, Case, run_case, run_sweep, sweep_cases
from projects.validation import validate

SPEEDS = [20.0, 30.0]  # m/s, the sprung mass over the Yang & Wu beam


@pytest.fixture(scope="module")
def sprung():
    return load_project(example_path("ss-beam-sprung-mass"))


@pytest.fixture(scope="module")
def serial(sprung):
    return run_sweep(sprung, workers=1, speeds=SPEEDS)


def test_cases_from_the_project_sweep(sprung):
    p = sprung.copy()
    row = p.table("analyses")[0]
    row["sweep"] = {"speeds": {"from": 72, "to": 108, "step": 18}}
    cases = sweep_cases(p, row["id"])
    assert [c.train for c in cases] == [row["train"]] * 3
    assert np.allclose([c.speed for c in cases], [20.0, 25.0, 30.0])
    row["sweep"] = {"speeds": [10.0, 12.0], "trains": [row["train"], row["train"] + "x"]}
    with pytest.raises(ProjectError):
        sweep_cases(p, row["id"])  # an unknown train
    del row["sweep"]
    assert sweep_cases(p, row["id"]) == [Case(row["train"], row["speed"])]


def test_case_result_numbers(sprung, serial):
    assert serial.complete and serial.total == 2 and len(serial.cases) == 2
    c = serial.cases[0]
    assert c.speed == 20.0 and c.train == sprung.table("trains")[0]["id"]
    assert c.deck_acceleration > 0 and c.deck_displacement < 0  # the beam sags
    assert 0 < c.lam_min <= c.lam_max
    assert 0 < c.unloading < 1 and c.body_acceleration > 0 and not c.contact_tension
    assert c == run_case(json.dumps(sprung.data), sprung.table("analyses")[0]["id"], c.train, 20.0)
    env = serial.envelopes[c.train]
    assert env.n_cases == 2
    assert env.deck_acceleration == max(x.deck_acceleration for x in serial.cases)
    assert env.deck_acceleration_speed in SPEEDS


def test_parallel_equals_serial(sprung, serial):
    seen = []
    parallel = run_sweep(sprung, workers=2, speeds=SPEEDS, progress=lambda done, total: seen.append((done, total)))
    assert parallel.cases == serial.cases  # the same deterministic function: equal, not only close
    assert seen[-1] == (2, 2)


def test_dask_local_cluster_equals_serial(sprung, serial):
    distributed = pytest.importorskip("distributed", reason="dask.distributed is not installed (vtsi[cluster])")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        result = run_sweep(sprung, scheduler=client, speeds=SPEEDS)
    assert result.complete
    assert result.envelopes == serial.envelopes
    assert result.cases == serial.cases


def test_cancel_stops_queued_cases_serial(sprung):
    calls = []
    result = run_sweep(sprung, workers=1, speeds=[20.0, 25.0, 30.0], progress=lambda d, n: calls.append(d),
                       cancel=lambda: len(calls) >= 1)
    assert not result.complete and result.total == 3 and len(result.cases) == 1
    assert result.cases[0].speed == 20.0


def test_cancel_stops_queued_cases_pool(sprung):
    event = threading.Event()
    result = run_sweep(sprung, workers=2, speeds=[20.0, 22.0, 24.0, 26.0, 28.0, 30.0],
                       progress=lambda d, n: event.set(), cancel=event)
    assert not result.complete and result.total == 6
    assert 1 <= len(result.cases) < 6


def test_csv(serial, tmp_path):
    path = serial.to_csv(tmp_path / "sweep.csv")
    with open(path, encoding="utf-8-sig", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 2
    assert float(rows[1]["speed (m/s)"]) == 30.0
    assert float(rows[0]["speed (km/h)"]) == pytest.approx(20.0 / KMH)
    assert float(rows[0]["peak deck acceleration |a_z| (m/s²)"]) == serial.cases[0].deck_acceleration
    assert "wheel unloading ΔQ/Q (-)" in rows[0] and "λ min (N)" in rows[0]
    for r, c in zip(rows, serial.cases):  # the static reference (m) and the DAF (-)
        assert float(r["static deck displacement u_z (m)"]) == c.static_displacement < 0
        assert r["static displacement joint"] == c.static_displacement_joint
        assert float(r["DAF (-)"]) == c.daf == pytest.approx(abs(c.deck_displacement / c.static_displacement))


def _with_sweep(sweep):
    data = copy.deepcopy(load_project(example_path("ss-beam-moving-force")).data)
    data["analyses"][0]["sweep"] = sweep
    return validate(Project(data)), data["analyses"][0]["id"]


@pytest.mark.parametrize("sweep, field_text", [
    ({"speeds": []}, "speeds: is empty; accepted"),
    ({"speeds": [50, -1]}, "speeds: speed 2: -1 is not accepted"),
    ({"speeds": "fast"}, "speeds: 'fast' is not accepted"),
    ({"speeds": {"from": 300, "to": 200, "step": 5}}, "speeds: to: 200 km/h is below from"),
    ({"speeds": {"from": 100, "to": 200}}, "speeds: step: missing"),
    ({"speeds": [50], "trains": ["nope"]}, "trains: train 1: 'nope' does not exist"),
    ({"speeds": [50], "speed": 3}, "speed: unknown field; accepted: speeds, trains"),
    ({"trains": []}, "speeds: missing"),
])
def test_validation_rejects_a_bad_sweep(sweep, field_text):
    problems, aid = _with_sweep(sweep)
    assert problems, sweep
    p = problems[0]
    assert (p.entity, p.id, p.field, p.table) == ("analysis", aid, "sweep", "analyses")
    assert field_text in p.message, str(p)


def test_validation_accepts_a_good_sweep():
    assert _with_sweep({"speeds": [50.0, 60.0]})[0] == []
    assert _with_sweep({"speeds": {"from": 150, "to": 360, "step": 5}, "trains": ["HSLM-A1"]})[0] == []


# ---- EN frequency limit of the deck accelerations ----------------------------------------------

def test_deck_acceleration_is_en_filtered(serial):
    for c in serial.cases:
        assert c.f_cut > 30.0
        assert 0 < c.deck_acceleration <= c.deck_acceleration_unfiltered


def test_en_limit_is_the_third_bending_frequency_of_the_span(sprung):
    """Yang & Wu beam: n₀ = 4.78 Hz, n₃ = 9·n₀ = 43.0 Hz > 30 Hz, 1.5·n₀ → the limit is n₃."""
    from projects.compile import compile_analysis
    from projects.sweep import en_cutoff

    n0 = (np.pi / 25.0) ** 2 * np.sqrt(2.87e9 * 2.9 / 2303.0) / (2 * np.pi)
    assert en_cutoff(compile_analysis(sprung).analysis.structure) == pytest.approx(9 * n0, rel=0.01)


def test_run_case_peak_is_lowpass_of_the_history(sprung, serial):
    """Recompute independently: run the analysis with every track joint as an output joint, low-pass
    the uz acceleration histories with the EN low-pass of the case's f_cut (Butterworth of order
    ``EN_FILTER_ORDER`` forward and backward, pass band up to f_cut: ``en_filter_cutoff``), take the peak."""
    import dataclasses

    from projects.compile import compile_analysis
    from solver import integrator
    from solver.metrics import EN_FILTER_ORDER, en_filter_cutoff
    from solver.sweep import lowpass

    c = serial.cases[0]
    p = sprung.copy()
    p.table("analyses")[0]["speed"] = c.speed
    compiled = compile_analysis(p)
    track = p.table("tracks")[0]
    members = {m["id"]: m for m in p.table("members")}
    ids = sorted({j for mid in track["members"] for j in (members[mid]["i"], members[mid]["j"])}
                 | set(compiled.output_joint_ids))
    joints = tuple(compiled.joint_ids.index(j) for j in ids)
    analysis = dataclasses.replace(compiled.analysis, output_joints=joints)
    results = integrator.drain(integrator.run(analysis))
    dt = float(results.t[1] - results.t[0])
    a = np.asarray(results.joint_a)[:, :, 2]
    filtered = np.abs(lowpass(a, dt, en_filter_cutoff(c.f_cut, dt), order=EN_FILTER_ORDER, axis=0)).max(axis=0)
    k = int(np.argmax(filtered))
    assert c.deck_acceleration == pytest.approx(float(filtered[k]), rel=1e-9)
    assert c.deck_acceleration_joint == ids[k]
    assert c.deck_acceleration_unfiltered == pytest.approx(float(np.abs(a).max()), rel=1e-9)
    assert filtered[k] < np.abs(a).max()  # something above the limit was removed


# ---- fast path: modal moving-force sweep -------------------------------------------------------

FAST_SPEEDS = [45.0, 64.0, 75.0]  # m/s; 64 m/s ≈ the second resonance n₀·D/2 of the ICE 3 coaches


@pytest.fixture(scope="module")
def modal_forces():
    data = copy.deepcopy(load_project(example_path("ss-beam-moving-force")).data)
    data["analyses"][0]["bridge"] = {"representation": "modal", "f_max": 80.0}
    data["damping"] = {"f1": 5.0, "f2": 30.0, "zeta": 0.02}
    return Project(data)


def test_fast_path_agrees_with_coupled(modal_forces):
    fast = run_sweep(modal_forces, speeds=FAST_SPEEDS)
    coupled = run_sweep(modal_forces, workers=1, speeds=FAST_SPEEDS, fast=False)
    assert fast.method == "modal moving-force" and coupled.method == "coupled"
    assert fast.complete and len(fast.cases) == len(coupled.cases) == 3
    for f, c in zip(fast.cases, coupled.cases):
        assert (f.train, f.speed) == (c.train, c.speed)
        # one static reference (full model) for both paths; DAF = |u_dyn| / |u_static| agrees within 2 %
        assert f.static_displacement == c.static_displacement < 0
        assert f.daf == pytest.approx(c.daf, rel=0.02) and f.daf > 1.0
        assert f.deck_displacement < 0
        assert f.deck_displacement == pytest.approx(c.deck_displacement, rel=0.01)
        assert f.deck_displacement_joint == c.deck_displacement_joint
        assert f.f_cut == c.f_cut
        assert np.isnan(f.lam_min) and np.isnan(f.unloading) and np.isnan(f.body_acceleration)
        # the EN modes include n₃ (the limit) and the coupled low-pass keeps ≥ 99 % up to it (was 15 %)
        assert f.deck_acceleration == pytest.approx(c.deck_acceleration, rel=0.01)
    (train,) = fast.trains
    ef, ec = fast.envelopes[train], coupled.envelopes[train]
    assert ef.deck_displacement_speed == ec.deck_displacement_speed == 64.0
    assert ef.daf_speed == ec.daf_speed == 64.0 and ef.daf == max(f.daf for f in fast.cases)
    assert ef.static_displacement == fast.cases[0].static_displacement
    assert ef.deck_acceleration_speed == ec.deck_acceleration_speed


def test_fast_path_only_where_it_applies(sprung, modal_forces):
    with pytest.raises(ProjectError):
        run_sweep(sprung, speeds=SPEEDS, fast=True)  # a sprung mass, a full bridge
    full = modal_forces.copy()
    del full.table("analyses")[0]["bridge"]
    assert run_sweep(full, workers=1, speeds=[64.0]).method == "coupled"


# ---- static reference, DAF, n₀ and resonance speeds --------------------------------------------

#: The bundled 25 m simply supported span (ss-beam-moving-force): EI (N·m²), μ (kg/m), span (m).
EI, MU, SPAN = 2.1e11 * 0.1, 5000.0, 25.0


def _one_train(axles):
    """The bundled moving-force beam with its train replaced by one car of the given (load N, x m)
    axles (the analysis's train keeps its id), as a Project and its analysis id."""
    data = copy.deepcopy(load_project(example_path("ss-beam-moving-force")).data)
    loads, xs = zip(*axles)
    data["vehicles"][0]["parameters"] = {"axle_loads": list(loads), "axle_x": list(xs), "length": max(xs) + 1.0}
    data["trains"][0]["cars"] = [{"vehicle": data["vehicles"][0]["id"]}]
    return Project(data), data["analyses"][0]["id"], data["trains"][0]["id"]


def test_static_displacement_of_one_force_is_PL3_over_48EI():
    """One moving force P = 150 kN over the bundled span: the static reference (m, a sag negative)
    is −P L³/(48 E I) (closed form) at midspan within 0.5 %."""
    from projects.sweep import static_displacements

    project, aid, train = _one_train([(150e3, 0.0)])
    value, joint = static_displacements(json.dumps(project.data), aid, [train])[train]
    assert value == pytest.approx(-150e3 * SPAN**3 / (48 * EI), rel=0.005)
    assert joint == "J20"  # midspan


def test_static_displacement_of_a_force_pair_is_the_superposed_influence_line():
    """Two forces (150 kN, 100 kN, 4 m apart) over the bundled span: the static reference (m) equals
    the extreme over the deck joints (every 0.625 m) and front positions (1 cm grid) of the
    superposed closed-form influence lines w(x, a) = −P·b·x·(L² − b² − x²)/(6 L EI) (x ≤ a,
    b = L − a; mirrored for x > a), within 0.5 %."""
    from projects.sweep import static_displacements

    project, aid, train = _one_train([(150e3, 0.0), (100e3, 4.0)])
    value, _ = static_displacements(json.dumps(project.data), aid, [train])[train]
    x = np.linspace(0.0, SPAN, 41)[:, None]
    ref = np.inf
    for front in np.arange(0.0, SPAN + 4.0, 0.01):
        w = np.zeros_like(x)
        for P, xa in ((150e3, 0.0), (100e3, 4.0)):
            a = front - xa
            if 0.0 <= a <= SPAN:
                b = SPAN - a
                w += np.where(x <= a, -P * b * x * (SPAN**2 - b**2 - x**2),
                              -P * a * (SPAN - x) * (SPAN**2 - a**2 - (SPAN - x) ** 2)) / (6 * SPAN * EI)
        ref = min(ref, float(w.min()))
    assert value == pytest.approx(ref, rel=0.005)


def test_daf_of_hslm_a1_at_crawling_speed_is_one(modal_forces):
    """HSLM-A1 at 20 km/h over the bundled span (modal fast path, modes up to 80 Hz, ζ = 2 %):
    DAF = |peak dynamic| / |peak static| deck displacement = 1 within 2 % (quasi-static)."""
    result = run_sweep(modal_forces, speeds=[20 * KMH], trains=["HSLM-A1"])
    (c,) = result.cases
    assert result.method == "modal moving-force"
    assert c.daf == pytest.approx(1.0, abs=0.02)
    assert c.static_displacement < 0 and c.daf == pytest.approx(c.deck_displacement / c.static_displacement)


def test_n0_and_resonance_speeds_of_hslm_a1_on_the_bundled_span(modal_forces):
    """n₀ = (π / 2L²)·√(EI/μ) (Hz, closed form for the simply supported Euler–Bernoulli span) =
    5.151 Hz within 0.5 %; resonance speeds v = n₀·D/i (m/s) with D = 18 m (HSLM-A1 coach) and,
    for the project train, D = 24.775 m (its car), i = 1 … 4, kept inside 150–350 km/h ± 50 km/h:
    for HSLM-A1 i = 1, 2, 3 (333.8, 166.9, 111.3 km/h; 83.4 km/h is out)."""
    result = run_sweep(modal_forces, speeds=[v * KMH for v in (150, 200, 250, 300, 350)],
                       trains=["HSLM-A1", "two ICE3 coaches (forces)"])
    n0 = np.pi / (2 * SPAN**2) * np.sqrt(EI / MU)
    assert result.n0 == pytest.approx(n0, rel=0.005)
    assert result.spacings == {"HSLM-A1": 18.0, "two ICE3 coaches (forces)": 24.775}
    assert result.resonance_speeds["HSLM-A1"] == pytest.approx([result.n0 * 18.0 / i for i in (1, 2, 3)])
    lo, hi = 100 * KMH, 400 * KMH
    expected = [result.n0 * 24.775 / i for i in (1, 2, 3, 4) if lo <= result.n0 * 24.775 / i <= hi]
    assert result.resonance_speeds["two ICE3 coaches (forces)"] == pytest.approx(expected)
    assert len(expected) == 3  # 459 km/h is out


def test_static_reference_of_a_multibody_train(sprung, serial):
    """Every case of a train carries the same static reference — the sprung mass's static wheel
    load crawling over the Yang & Wu beam: m g L³/(48 EI) = 5750·9.81·25³/(48·2.87e9·2.9) ≈
    2.206 mm of sag (m, negative), within 0.5 % (a lone run_case gives the same:
    test_case_result_numbers)."""
    statics = {c.static_displacement for c in serial.cases}
    (value,) = statics
    assert value == pytest.approx(-5750 * 9.81 * 25.0**3 / (48 * 2.87e9 * 2.9), rel=0.005)
    assert serial.envelopes[serial.cases[0].train].static_displacement == value


def test_static_reference_is_computed_once_per_sweep(modal_forces, monkeypatch):
    """Two trains × three speeds: one static crawl (one stiffness factorisation) for the sweep."""
    import solver.sweep

    calls = []
    real = solver.sweep.static_crawl
    monkeypatch.setattr(solver.sweep, "static_crawl", lambda *a, **k: calls.append(1) or real(*a, **k))
    result = run_sweep(modal_forces, speeds=FAST_SPEEDS, trains=["HSLM-A1", "HSLM-A2"])
    assert len(result.cases) == 6 and len(calls) == 1
    assert len({c.static_displacement for c in result.cases}) == 2


def test_each_case_is_reported_as_it_finishes(sprung, serial):
    """``on_case(index, result)`` sees every case as it finishes, before ``progress`` counts it: in
    case order in this process; on a pool in any order, the same results by index."""
    events = []
    result = run_sweep(sprung, workers=1, speeds=SPEEDS, on_case=lambda k, case: events.append((k, case)),
                       progress=lambda done, total: events.append((done, total)))
    assert result.cases == serial.cases
    assert events == [(0, serial.cases[0]), (1, 2), (1, serial.cases[1]), (2, 2)]
    seen = {}
    parallel = run_sweep(sprung, workers=2, speeds=SPEEDS, on_case=seen.__setitem__)
    assert parallel.cases == serial.cases and [seen[k] for k in sorted(seen)] == list(serial.cases)


def test_the_steps_of_the_case_running_are_reported_on_one_worker(sprung, serial):
    """``on_step(index, fraction)``: every step of each case in this process, 0 (after the set-up)
    to 1, case after case; the results unchanged."""
    steps = []
    result = run_sweep(sprung, workers=1, speeds=SPEEDS, on_step=lambda k, fraction: steps.append((k, fraction)))
    assert result.cases == serial.cases
    for k, case in enumerate(serial.cases):
        mine = [f for j, f in steps if j == k]
        assert len(mine) == case.n_steps + 1 and mine[0] == 0.0 and mine[-1] == 1.0 and mine == sorted(mine)
    assert [k for k, _ in steps] == sorted(k for k, _ in steps)


class BrokenPool:
    """A process pool whose every case fails as when a worker process is killed (out of memory);
    monkeypatched in for ``concurrent.futures.ProcessPoolExecutor`` (tests/ui/test_sweep_view.py too)."""

    def __init__(self, *args, **kwargs):
        pass

    def submit(self, *args, **kwargs):
        from concurrent.futures import Future
        from concurrent.futures.process import BrokenProcessPool

        future = Future()
        future.set_exception(BrokenProcessPool("A process in the process pool was terminated abruptly"))
        return future

    def shutdown(self, **kwargs):
        pass


def test_a_broken_pool_or_a_worker_exception_names_the_case(sprung, monkeypatch):
    """A worker process that ended (``BrokenProcessPool``) or an unexpected exception in a case is a
    ProjectError naming the first case (train, speed in km/h) and what to do, not the raw exception."""
    import concurrent.futures

    from projects.sweep import executors

    train = sprung.table("trains")[0]["id"]
    monkeypatch.setattr(concurrent.futures, "ProcessPoolExecutor", BrokenPool)
    with pytest.raises(ProjectError) as raised:
        run_sweep(sprung, workers=2, speeds=SPEEDS)
    (problem,) = raised.value.problems
    assert raised.value.title == "the sweep failed"
    assert f"a worker process ended unexpectedly (out of memory?) while running train '{train}' at 72 km/h" \
           in problem.message and "run the sweep with 1 worker" in problem.message

    def fails(*args, **kwargs):
        raise ZeroDivisionError("float division by zero")

    monkeypatch.setattr(executors, "run_case", fails)
    with pytest.raises(ProjectError) as raised:
        run_sweep(sprung, workers=1, speeds=SPEEDS)
    (problem,) = raised.value.problems
    assert f"the case train '{train}' at 72 km/h failed unexpectedly (ZeroDivisionError: float division by " \
           "zero)" in problem.message


def test_compiled_step_kernels_give_the_case_numbers_of_python_steps(sprung, monkeypatch):
    """A case run in compiled blocks of steps (solver/step_kernels.py) gives every metric of the case
    stepped in Python to 1e-7 relative (or 1e-12 absolute: the steps agree to round-off, see
    tests/solver/test_step_kernels.py), at the same locations; and the sweep asks for the kernels
    exactly when one process runs at least COMPILED_STEPS_FROM steps (steps of one case at the
    median speed × cases per process)."""
    import dataclasses

    import solver.compiled as compiled
    import solver.step_kernels as step_kernels
    from projects.compile import compile_analysis
    from projects.sweep.executors import compiled_steps
    from solver.integrator import plan

    calls = []
    for name in ("alpha_steps", "energy_steps"):
        real = getattr(step_kernels, name)
        monkeypatch.setattr(step_kernels, name, lambda *a, real=real: calls.append(1) or real(*a))
    text, aid, train = json.dumps(sprung.data), sprung.table("analyses")[0]["id"], sprung.table("trains")[0]["id"]
    python = run_case(text, aid, train, 25.0, compiled_steps=False)
    ours = run_case(text, aid, train, 25.0, compiled_steps=True, validated=True)
    assert calls and ours.locations == python.locations and ours.n_steps == python.n_steps
    for key, value in python.values.items():
        assert ours.values[key] == pytest.approx(value, rel=1e-7, abs=1e-12, nan_ok=True), key
    analysis = compile_analysis(sprung).analysis
    steps = plan(dataclasses.replace(analysis, speed=25.0)).n_steps
    monkeypatch.setattr(compiled, "COMPILED_STEPS_FROM", 3 * steps)
    assert compiled_steps(analysis, [20.0, 25.0, 30.0], 3) and not compiled_steps(analysis, [20.0, 25.0, 30.0], 2)
    assert not compiled_steps(analysis, [], 100)
