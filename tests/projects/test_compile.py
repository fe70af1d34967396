"""projects.compile: the document → solver model, id ↔ index maps, problems that name ids, run_analysis.

The hand-made document of tests/projects/sample_documents.py has every table (a beam girder with a
truss pier, springs, dashpots, masses, a rigid link, loads, four irregularities, template, moving-force
and custom vehicles, two analyses). Physical checks use closed forms: Σλ of the static stage equals
the train weight; a custom FE cart equals the same car built from a template.
"""
import dataclasses

import numpy as np
import pytest

from projects.compile import Compiled, compile_analysis, run_analysis, run_to_end
from projects.document import Project
from projects.errors import ProjectError
from solver import FullModel, ModalModel, Progress, generate_profile, psd, sprung_mass
from solver.constants import G_ACCEL

from .sample_documents import complete_document


def project(edit=None) -> Project:
    data = complete_document()
    if edit is not None:
        edit(data)
    return Project(data)


def problems_of(edit, analysis_id=None, run=False, validate=True):
    """Problems raised for an edited sample project. ``validate=False`` skips projects.validation, to
    reach the translation of the solver's own messages (what a validated project can still hit)."""
    p = project(edit)
    with pytest.raises(ProjectError) as info:
        if run:
            run_to_end(p, analysis_id)
        elif validate:
            compile_analysis(p, analysis_id)
        else:
            with pytest.MonkeyPatch.context() as mp:
                mp.setattr("projects.compile.check", lambda project: None)
                compile_analysis(p, analysis_id)
    return info.value.problems


# ---- maps -------------------------------------------------------------------------------------------

def test_ids_map_to_solver_indices_in_table_order():
    p = project()
    c = compile_analysis(p)
    asm = c.analysis.structure
    assert c.analysis_id == "run"  # None = the first analysis
    assert c.joint_ids == tuple(p.ids("joints"))
    assert c.member_ids == ("M1", "M2", "M3", "M4")  # beams only: the solver numbers frames …
    assert c.truss_ids == ("pier",)  # … and trusses separately
    assert asm.labels["joint"] == c.joint_ids and asm.labels["member"] == c.member_ids
    assert asm.labels["truss"] == ("pier",)
    assert len(asm.joint_coords) == len(c.joint_ids) and len(asm.frame_ends) == 4 and len(asm.truss_ends) == 1
    for k, row in enumerate(p.table("members")[:4]):  # frame k joins the joints the row names
        i, j = asm.frame_ends[k]
        assert (c.joint_ids[i], c.joint_ids[j]) == (row["i"], row["j"])
    assert [c.joint_ids[j] for j in asm.truss_ends[0]] == ["P", "J2"]
    assert c.analysis.track.elements == tuple(c.member_index(m) for m in ("M1", "M2", "M3", "M4"))
    assert c.analysis.output_joints == (c.joint_index("J2"),) and c.output_joint_ids == ("J2",)
    assert c.analysis.output_members == (c.member_index("M2"),) and c.output_member_ids == ("M2",)
    assert c.wheel_labels == tuple(f"car {i}: wheel {k}" for i in (1, 2) for k in range(1, 5))
    assert c.car_vehicle_ids == ("ice3", "ice3") and c.track_id == "T" and c.train_id == "pair"
    assert c.project_hash == p.content_hash()
    with pytest.raises(KeyError, match="pier"):
        c.member_index("pier")
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.analysis_id = "other"  # type: ignore[misc]
    assert isinstance(c, Compiled)


def test_structure_values_defaults_and_settings_reach_the_solver():
    p = project(lambda d: d["materials"][0].pop("G"))
    c = compile_analysis(p, "run")
    s = c.analysis.structure.structure
    assert s.frame_G[0] == pytest.approx(3.6e10 / 2.6)  # G defaults to E/2.6
    assert s.frame_rho[0] == 2500.0 and s.frame_Ip[0] == 47.5 and s.frame_Iz[0] == 40.0
    assert s.truss_lumped[0] and not s.frame_lumped[0]
    assert s.joint_restraint[0].tolist() == [True, True, True, True, False, False]  # "xyzX"
    assert s.joint_restraint[1].tolist() == [False] * 6  # "" = free
    assert s.spring_joints[0].tolist() == [c.joint_index("P"), -1]  # j null = ground
    assert s.spring_k[0].tolist() == [1e9] * 6
    assert s.dashpot_joints[0].tolist() == [c.joint_index("P"), c.joint_index("J2")]
    assert s.mass_values[0].tolist() == [1000.0, 0.0, 10.0, 0.0]
    assert (s.link_master[0], s.link_slave[0]) == (c.joint_index("J2"), c.joint_index("D"))
    assert s.joint_load_F[0, 2] == -1e4
    # member loads: gravity with mass (ballast, 1.2e5/g kg/m of line mass), and a global vector (wind)
    assert s.member_load_w[0].tolist() == [0.0, 0.0, -1.2e5] and s.member_load_w[1].tolist() == [0.0, 1e3, 0.0]
    assert s.frame_added_mass[0] == pytest.approx(1.2e5 / G_ACCEL) and s.frame_added_mass[1] == 0.0
    assert s.gravity_factor == 1.0 and s.rayleigh == (2.0, 30.0, 0.01)
    a = c.analysis
    assert (a.speed, a.dt, a.duration, a.start, a.tail, a.f_interest) == (69.4, 0.002, None, None, 0.5, 30.0)
    assert (a.interpolation, a.knots_per_element, a.track_profile) == ("bspline", 2, "level")
    assert isinstance(a.representation, FullModel)
    assert (a.track.approach, a.track.exit) == (10.0, 10.0)
    off = compile_analysis(project(lambda d: d.update(self_weight=False, damping=None)))
    assert off.analysis.structure.structure.gravity_factor == 0.0 and off.analysis.structure.structure.rayleigh is None


def test_second_analysis_settings_modal_bridge_and_moving_forces():
    c = compile_analysis(project(), "standing")
    a = c.analysis
    assert a.representation == ModalModel(n_modes=4)
    assert (a.speed, a.duration, a.start, a.interpolation, a.track_profile) == (0, 1.0, 5.0, "hermite", "follows")
    assert a.irregularity is None
    # car 1 is moving forces (no wheels): its axles are separate from the constrained wheels of cars 2, 3
    assert c.axle_labels == ("car 1: axle 1", "car 1: axle 2")
    assert c.wheel_labels == ("car 2: wheel 1", "car 2: wheel 2", "car 3: wheel 1", "car 3: wheel 2")
    assert a.train.force_loads.tolist() == [1.7e5, 1.7e5]
    # the gap of the first car is meaningless; the others are from the previous car's rear end
    pair = compile_analysis(project(), "run").analysis.train
    assert pair.positions[1] == pytest.approx(pair.cars[0].length + 0.5)


def test_irregularities_points_and_psd():
    def use(irr_id):
        return compile_analysis(project(lambda d: d["analyses"][0].update(irregularity=irr_id))).analysis.irregularity

    bump = use("bump")
    assert bump.interpolation == "cubic" and bump(1.0) == pytest.approx(0.001)
    step = use("step")
    assert step.interpolation == "linear" and step(0.5) == pytest.approx(0.001)
    german = use("german")
    ref = generate_profile(psd("German", "low"), 60.0, band=(1.0, 80.0), seed=1, taper=5.0)
    np.testing.assert_array_equal(german.r, ref.r)
    fra = use("fra")  # defaults: the spectrum's band, seed 0, no taper
    np.testing.assert_array_equal(fra.r, generate_profile(psd("FRA", 5), 40.0).r)


def test_a_generated_profile_is_reused_only_for_the_same_row():
    """projects.build keeps generated PSD profiles for the next compile of the same row (a sweep
    compiles every case). Reference: solver.generate_profile called directly. Compiling twice gives
    the same profile object; changing the row's seed, then its length, gives the directly generated
    profile of the new row, not the kept one."""
    def use(**fields):
        def edit(d):
            d["analyses"][0].update(irregularity="german")
            next(r for r in d["irregularities"] if r["id"] == "german").update(fields)
        return compile_analysis(project(edit)).analysis.irregularity

    first, again = use(), use()
    assert first is again
    for fields, length, seed in (({"seed": 7}, 60.0, 7), ({"seed": 7, "length": 45.0}, 45.0, 7)):
        got = use(**fields)
        ref = generate_profile(psd("German", "low"), length, band=(1.0, 80.0), seed=seed, taper=5.0)
        assert got is not first
        np.testing.assert_array_equal(got.s, ref.s)
        np.testing.assert_array_equal(got.r, ref.r)


def test_a_structure_is_assembled_once_for_compiles_of_the_same_structure(monkeypatch):
    """projects.compile keeps the last structures it assembled (a sweep compiles every case of one
    bridge). Compiling twice, or with only the analysis's speed changed, gives the same assembled
    structure; a changed member section or damping gives a new one whose stiffness, mass and damping
    equal a fresh assembly's (the cache switched off by STRUCTURE_CACHE_ROWS = −1), bit for bit."""
    import projects.compile as pc

    def speed(d):
        d["analyses"][0]["speed"] = 12.5

    def section(d):
        d["sections"][0]["Iy"] *= 1.5

    def damping(d):
        d["damping"] = {"f1": 1.0, "f2": 20.0, "zeta": 0.02}

    first = compile_analysis(project()).analysis.structure
    assert compile_analysis(project()).analysis.structure is first
    assert compile_analysis(project(speed)).analysis.structure is first
    for edit in (section, damping):
        kept = compile_analysis(project(edit)).analysis.structure
        assert kept is not first
        monkeypatch.setattr(pc, "STRUCTURE_CACHE_ROWS", -1)
        fresh = compile_analysis(project(edit)).analysis.structure
        monkeypatch.undo()
        assert fresh is not kept
        for name in ("K", "M", "C"):
            assert (getattr(kept, name) != getattr(fresh, name)).nnz == 0, name
        assert (kept.K != first.K).nnz > 0 if edit is section else (kept.C != first.C).nnz > 0


def test_template_parameters_and_hertz_reach_the_vehicle():
    train = compile_analysis(project()).analysis.train
    car = train.cars[0]
    assert car.name == "ice3" and "car 1: contact 1 z" in train.dof_labels  # Hertz: a contact point per wheel
    assert car.mass == pytest.approx(47_800 + 2 * 3_500 + 4 * 1_800)


def test_custom_fe_vehicle_equals_the_template_car():
    """A sprung mass built as a custom structure (body joint with a lumped mass on a spring over a wheel
    joint) and the template sprung_mass are the same linear system: same λ history (1e-9 of the load)."""
    m_s, k, m_w = 5750.0, 1.595e6, 800.0
    cart = {
        "joints": [{"id": "wheel", "x": 0.0, "y": 0.0, "z": 0.0, "restraint": "xyXYZ"},
                   {"id": "body", "x": 0.0, "y": 0.0, "z": 1.0, "restraint": "xyXYZ"}],
        "springs": [{"id": "k", "i": "body", "j": "wheel", "k": [0, 0, k, 0, 0, 0]}],
        "masses": [{"id": "m_s", "joint": "body", "m": m_s}, {"id": "m_w", "joint": "wheel", "m": m_w}],
    }

    def edit(d):
        d["vehicles"] = [{"id": "custom", "template": "custom", "structure": cart, "wheels": ["wheel"]},
                         {"id": "template", "template": "sprung_mass", "parameters": {"m_s": m_s, "k": k, "m_w": m_w}}]
        d["trains"] = [{"id": "c", "cars": [{"vehicle": "custom"}]}, {"id": "t", "cars": [{"vehicle": "template"}]}]
        d["analyses"] = [{"id": name, "train": name, "track": "T", "speed": 40.0, "dt": 2e-3, "duration": 0.6}
                         for name in ("c", "t")]

    p = project(edit)
    (cc, rc), (ct, rt) = run_to_end(p, "c"), run_to_end(p, "t")
    assert cc.analysis.train.cars[0].dof_labels == ("joint 0 uz", "joint 1 uz")
    assert ct.analysis.train.cars[0].dof_labels == sprung_mass().dof_labels
    np.testing.assert_allclose(rc.lam[:, 0], rt.lam[:, 0], rtol=0, atol=1e-9 * (m_s + m_w) * G_ACCEL)


# ---- running --------------------------------------------------------------------------------------

def test_run_analysis_yields_progress_and_returns_compiled_and_results():
    p = project(lambda d: d["analyses"][0].update(duration=0.02, irregularity=None))
    gen = run_analysis(p)
    steps = []
    try:
        while True:
            progress = next(gen)
            assert isinstance(progress, Progress)
            steps.append(progress.step)
    except StopIteration as done:
        compiled, results = done.value
    assert steps == list(range(0, 11))
    assert compiled.analysis_id == "run" and results.lam.shape == (10, 8)
    assert results.static.lam_sum == pytest.approx(results.static.train_weight, rel=1e-9)
    gen = run_analysis(p)
    next(gen)
    gen.close()  # cancelling is simply stopping


def test_mixed_train_static_stage_carries_the_cars_with_wheels():
    """Σλ of the coupled static stage = weight of the cars with wheels: wagon 20 t, cart 3 t of joint
    masses + its 4 m steel bar (7850 kg/m³ × 0.01 m²); the moving-force axles load the bridge but are
    not wheels."""
    _, r = run_to_end(project(lambda d: d["analyses"][1].update(duration=0.05)), "standing")
    assert r.static.lam_sum == pytest.approx((2e4 + 3000.0 + 7850.0 * 0.01 * 4.0) * G_ACCEL, rel=1e-9)
    assert r.axle_loads.tolist() == [1.7e5, 1.7e5]


# ---- problems name the user's ids --------------------------------------------------------------------

def test_structure_error_names_the_member_and_field():
    (p,) = problems_of(lambda d: d["joints"][1].update(x=0.0), validate=False)
    assert (p.entity, p.id, p.field, p.table) == ("member", "M1", "j", "members")
    assert "length 0 m between joints 'J0' and 'J1'" in p.message and "(index" not in p.message


def test_every_structure_problem_is_reported_at_once():
    def edit(d):
        d["sections"][0]["A"] = -1.0
        d["members"][1]["orientation"] = [1.0, 0.0, 0.0]

    found = {(p.entity, p.id, p.field) for p in problems_of(edit)}
    assert found == {("section", "box", "A"), ("member", "M2", "orientation")}


def test_track_problems_name_the_track_and_joint():
    (p,) = problems_of(lambda d: d["joints"][2].update(z=0.5))
    assert (p.entity, p.id, p.field, p.table) == ("track", "T", "members", "tracks")
    assert "joint 'J2'" in p.message and "collinear" in p.message
    (p,) = problems_of(lambda d: d["tracks"][0].update(members=["M1", "pier"]))
    assert (p.entity, p.id, p.field) == ("track", "T", "members") and "truss" in p.message


def test_vehicle_parameter_problems_name_the_vehicle():
    (p,) = problems_of(lambda d: d["vehicles"][0]["parameters"].update(k_p=-1.0))
    assert (p.entity, p.id, p.field, p.table) == ("vehicle", "ice3", "parameters", "vehicles")
    assert p.message.startswith("k_p (primary suspension stiffness per axle) = -1.0 N/m is not accepted")
    (p,) = problems_of(lambda d: d["vehicles"][0]["parameters"].update(foo=1))
    assert p.field == "parameters" and "'foo'" in p.message


def test_custom_vehicle_problems_are_put_on_the_vehicles_structure():
    def restrained_wheel(d):
        d["vehicles"][3]["structure"]["joints"][2]["restraint"] = "xyzXYZ"

    (p,) = problems_of(restrained_wheel, "standing")
    assert (p.entity, p.id, p.field) == ("vehicle", "cart", "wheels") and "wheel joint 'w1'" in p.message

    def bad_spring(d):
        d["vehicles"][3]["structure"]["springs"][0]["k"] = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]

    (p,) = problems_of(bad_spring, "standing", validate=False)
    assert (p.entity, p.id, p.field, p.table) == ("vehicle", "cart", "structure", "vehicles")
    assert p.message.startswith("springs: spring 's1': k: k6 = ")  # as projects.validation words it


def test_analysis_settings_and_references():
    found = problems_of(lambda d: d["analyses"][0].update(dt=-1, knots_per_element=0))
    assert [(p.entity, p.id, p.field) for p in found] == [("analysis", "run", "dt"),
                                                          ("analysis", "run", "knots_per_element")]
    (p,) = problems_of(lambda d: d["analyses"][0].update(train="nope"))
    assert (p.entity, p.id, p.field) == ("analysis", "run", "train") and "'pair', 'mixed'" in p.message
    (p,) = problems_of(lambda d: None, analysis_id="missing")
    assert p.entity == "analysis" and "'run', 'standing'" in p.message
    (p,) = problems_of(lambda d: d.update(analyses=[]))
    assert (p.entity, p.field) == ("project", "analyses")


def test_mechanism_found_by_the_run_names_joints():
    def unsupported(d):
        d["joints"][0]["restraint"] = ""
        d["joints"][4]["restraint"] = ""

    problems = problems_of(unsupported, run=True)
    assert problems  # one per free motion, each on the joint it moves most, in its restraint field
    for p in problems:
        assert p.entity == "joint" and p.table == "joints" and p.field == "restraint" and "mechanism" in p.message
        assert "joint 'J" in p.message and "(index" not in p.message


@pytest.mark.parametrize("edit", [
    lambda d: d["analyses"][0].update(speed="fast"),
    lambda d: d["analyses"][0].update(tail="long"),
    lambda d: d["joints"][1].update(x=None),
    lambda d: d["irregularities"][0].update(points=[[0.0], [1.0, 2.0]]),
    lambda d: d["trains"][0]["cars"][0].update(vehicle=None),
    lambda d: d["analyses"][0].update(bridge={"representation": "modal"}),
    lambda d: d["materials"][0].update(E="hard"),
    lambda d: d.update(damping={"f1": None}),
])
def test_nothing_but_project_errors_escape(edit):
    """Documents that did not pass validation still give a ProjectError, never a KeyError/TypeError."""
    def edit_and_use_bump(d):
        d["analyses"][0]["irregularity"] = "bump"
        edit(d)

    found = problems_of(edit_and_use_bump)
    assert found and all(isinstance(p.message, str) and p.message for p in found)


def test_mismatched_ids_in_messages_are_not_invented():
    """Ids appear in messages only for indices that exist: a text without any index is kept as it is."""
    (p,) = problems_of(lambda d: d["analyses"][0].update(speed=-3.0), validate=False)
    assert p.message == "speed (m/s) must be a finite number ≥ 0, got -3.0"


def test_run_compiled_is_run_analysis_after_compiling():
    """run_compiled (compile first, run later: the GUI worker) gives the results run_analysis gives, and
    translates a solver error the run finds into a ProjectError naming ids, as run_analysis does."""
    from projects.compile import run_compiled
    from solver.integrator import drain

    p = project()
    compiled = compile_analysis(p)
    same, results = drain(run_compiled(compiled))
    assert same is compiled
    _, expected = run_to_end(p)
    np.testing.assert_array_equal(results.lam, expected.lam)

    def unsupported(d):
        d["joints"][0]["restraint"] = ""
        d["joints"][4]["restraint"] = ""

    with pytest.raises(ProjectError) as info:
        drain(run_compiled(compile_analysis(project(unsupported))))
    assert info.value.problems
    for problem in info.value.problems:
        assert problem.entity == "joint" and "mechanism" in problem.message and "(index" not in problem.message


def test_compile_trusts_problems_the_caller_already_holds():
    """compile_analysis(..., problems=[...]) does not validate again: given problems are raised as
    they are, an empty list compiles (the GUI passes its cached validation)."""
    from projects.errors import Problem, ProjectError
    from projects.examples import example_path
    from projects.fileio import load_project

    project = load_project(example_path("ss-beam-sprung-mass"))
    known = [Problem("joint", "J1", "x", "a problem the caller found", "joints")]
    with pytest.raises(ProjectError) as error:
        compile_analysis(project, None, known)
    assert error.value.problems == tuple(known)
    assert compile_analysis(project, None, []).analysis_id == compile_analysis(project).analysis_id
