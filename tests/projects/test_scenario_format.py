"""Traffic scenarios in the project layer (issue 12): schema version 3, its validation, compiling
to the solver's scenario API, sweeps of scenarios and the results file's trains.

What is tested, and why:

* a version-2 file loads unchanged and saves as version 3 (the migration is the identity: old
  files mean the same; only the empty ``speed_profiles`` table is added on loading);
* each bad new field gives one problem on the right row and field (and the path inside
  ``other_trains`` or ``points``), with a message saying what is accepted — the house rule that a
  fault names entity, row and field;
* compiling builds the Analysis the solver's API describes (``solver.analysis.Analysis``,
  ``solver.scenario.TrainRun``, ``solver.motion.SpeedTable``): directions ±1, entry times, tables,
  the other trains' own tracks and irregularities, their names (train ids, " (2)" for a repeat)
  and labels prefixed by the train's name only when there are several trains;
* a solver fault on an other train comes back on ``analyses[i].other_trains[k].field``;
* a sweep sets the first train's speed, or every train's with ``speed_of: "all"``, and a scenario is
  never routed to the single-train fast path;
* results files keep each wheel's and axle's train and the trains' names; a file without them
  (written before) opens as one train, and a file whose train indices do not fit its wheels is
  refused as damaged (a hostile file never reaches the GUI).

The reference values are written by hand from the documents built here.
"""
import copy
import json

import h5py
import numpy as np
import pytest

from projects import document
from projects.compile import compile_analysis, run_names
from projects.document import Project
from projects.errors import ProjectError
from projects.examples import example_path
from projects.fileio import load_project, loads_project, save_project
from projects.solver_problems import Ids, problem_of
from projects.sweep import case_project
from projects.sweep.cases import Case
from projects.sweep.fast import fast_possible
from projects.validation import validate
from solver.errors import Fault
from solver.motion import SpeedTable

from .sample_documents import complete_document


def scenario() -> dict:
    """The complete sample with a speed profile by time and one by position, and analysis 'run'
    (train 'pair' on track 'T') meeting two other trains on the same track: 'pair' again, backward
    with the time profile, and 'mixed' braking."""
    data = complete_document()
    data["speed_profiles"] = [{"id": "ramp", "by": "time", "points": [[0.0, 10.0], [2.0, 20.0]]},
                              {"id": "stop", "by": "position", "points": [[0.0, 20.0], [15.0, 0.0]]}]
    data["analyses"][0].update(entry_time=0.5, other_trains=[
        {"train": "pair", "track": "T", "speed": 12.0, "direction": "backward", "speed_profile": "ramp",
         "entry_time": 0.2},
        {"train": "mixed", "track": "T", "speed": 30.0, "acceleration": -1.5, "v_min": 5.0, "start": -8.0,
         "irregularity": data["irregularities"][0]["id"]},
    ])
    data["analyses"][0].pop("start", None)
    return data


def problems_of(data: dict) -> list[tuple]:
    return [(p.entity, p.id, p.field, p.path, p.message) for p in validate(Project(data))]


def the_problem(data: dict):
    found = problems_of(data)
    assert len(found) == 1, found
    return found[0]


# ---- the file ---------------------------------------------------------------------------------

def test_a_version_2_file_loads_unchanged_and_saves_as_version_3(tmp_path):
    v2 = complete_document() | {"schema_version": 2}
    project = loads_project(json.dumps(v2))
    assert document.SCHEMA_VERSION == 3 and project.data["schema_version"] == 3
    assert project.data == Project(copy.deepcopy(v2)).data | {"schema_version": 3}
    assert project.data["speed_profiles"] == []
    save_project(project, tmp_path / "p.vtsi.json")
    saved = json.loads((tmp_path / "p.vtsi.json").read_text("utf-8"))
    assert saved["schema_version"] == 3 and load_project(tmp_path / "p.vtsi.json").data == project.data


def test_the_scenario_is_valid():
    assert problems_of(scenario()) == []


# ---- validation: every bad new field on its row and field ------------------------------------

def _other(k: int, **changes):
    def change(d):
        d["analyses"][0]["other_trains"][k].update(changes)
    return change


BAD = {
    # name: (change, (entity, id, field, path), words in the message)
    "direction": (lambda d: d["analyses"][0].update(direction="north"),
                  ("analysis", "run", "direction", ()), "'forward' or 'backward'"),
    "start and entry time": (lambda d: d["analyses"][0].update(start=-5.0),
                             ("analysis", "run", "entry_time", ()), "not both"),
    "entry time of an other train with a start": (_other(0, start=3.0),
                                                  ("analysis", "run", "other_trains", (("other train", 0), "entry_time")),
                                                  "not both"),
    "entry time with a position profile": (_other(0, speed_profile="stop"),
                                           ("analysis", "run", "other_trains", (("other train", 0), "entry_time")),
                                           "by position"),
    "unknown train": (_other(1, train="ICE 4"),
                      ("analysis", "run", "other_trains", (("other train", 1), "train")), "'ICE 4' does not exist"),
    "unknown track": (_other(1, track="T9"),
                      ("analysis", "run", "other_trains", (("other train", 1), "track")), "'T9' does not exist"),
    "other train without a speed": (lambda d: d["analyses"][0]["other_trains"][1].pop("speed"),
                                    ("analysis", "run", "other_trains", (("other train", 1), "speed")), "missing"),
    "negative v_min": (_other(1, v_min=-1.0), ("analysis", "run", "other_trains", (("other train", 1), "v_min")),
                       "≥ 0"),
    "v_max below v_min": (lambda d: d["analyses"][0].update(v_min=20.0, v_max=10.0, speed=15.0),
                          ("analysis", "run", "v_max", ()), "v_max ≥ v_min"),
    "speed outside the limits": (_other(1, v_max=20.0),
                                 ("analysis", "run", "other_trains", (("other train", 1), "speed")),
                                 "outside [v_min, v_max]"),
    "non-increasing points": (lambda d: d["speed_profiles"][0].update(points=[[0.0, 10.0], [2.0, 12.0], [2.0, 14.0]]),
                              ("speed profile", "ramp", "points", (("point", 2),)), "strictly increasing"),
    "negative time": (lambda d: d["speed_profiles"][0].update(points=[[-1.0, 10.0], [2.0, 12.0]]),
                      ("speed profile", "ramp", "points", (("point", 0),)), "times ≥ 0"),
    "negative speed in a profile": (lambda d: d["speed_profiles"][1].update(points=[[0.0, 20.0], [15.0, -1.0]]),
                                    ("speed profile", "stop", "points", (("point", 1),)), "speeds ≥ 0"),
    "profile by what": (lambda d: d["speed_profiles"][1].update(by="distance"),
                        ("speed profile", "stop", "by", ()), "'time' or 'position'"),
    "unknown profile": (lambda d: d["analyses"][0].update(speed_profile="fast"),
                        ("analysis", "run", "speed_profile", ()), "'fast' does not exist"),
    "too many other trains": (lambda d: d["analyses"][0]["other_trains"].extend(
        [{"train": "pair", "track": "T", "speed": 1.0}] * 7), ("analysis", "run", "other_trains", ()), "at most 8"),
    "sweep of an accelerating train": (lambda d: (d["analyses"][0].update(sweep={"speeds": [20.0], "speed_of": "all"}),
                                                  d["analyses"][0]["other_trains"][0].update(speed_profile=None)),
                                       ("analysis", "run", "sweep", ()), "other train 2 has acceleration -1.5"),
    "sections in a scenario": (
        lambda d: d["analyses"][0].update(sweep={"speeds": [20.0], "sections": [{"member": "M2", "end": "j"}]}),
        ("analysis", "run", "sweep", ("sections",)), "assessed for one train"),
    "sweep speed_of": (lambda d: d["analyses"][0].update(sweep={"speeds": [20.0], "speed_of": "every"}),
                       ("analysis", "run", "sweep", ("speed_of",)), "'first' or 'all'"),
}


@pytest.mark.parametrize("name", BAD)
def test_each_bad_field_is_one_problem_on_its_row_and_field(name):
    change, where, words = BAD[name]
    data = scenario()
    change(data)
    entity, id_, field, path, message = the_problem(data)
    assert (entity, id_, field, path) == where
    assert words in message, message


def test_a_sweep_of_the_first_train_only_accepts_other_trains_that_brake():
    """speed_of 'first' (the default): the braking other train keeps its own profile."""
    data = scenario()
    data["analyses"][0]["sweep"] = {"speeds": [20.0, 30.0]}
    assert problems_of(data) == []
    data["analyses"][0]["acceleration"] = 0.5
    entity, id_, field, _, message = the_problem(data)
    assert (entity, id_, field) == ("analysis", "run", "sweep") and "the analysis's train has acceleration" in message


def test_speed_0_needs_a_duration_only_when_every_train_stands():
    data = scenario()
    run = data["analyses"][0]
    run.update(speed=0.0, duration=None)
    assert problems_of(data) == []  # the other trains move
    for other in run["other_trains"]:
        other.update(speed=0.0, acceleration=0.0, speed_profile=None, v_min=0.0)
    entity, id_, field, _, message = the_problem(data)
    assert (entity, id_, field) == ("analysis", "run", "speed") and "every other train" in message


# ---- compiling ----------------------------------------------------------------------------------

def test_compile_builds_the_scenario_of_the_solver():
    data = scenario()
    compiled = compile_analysis(Project(data), "run")
    a = compiled.analysis
    assert (a.direction, a.entry_time, a.start, a.speed_table, a.train_name) == (1, 0.5, None, None, "pair")
    back, brake = a.other_trains
    assert (back.name, back.direction, back.speed, back.entry_time, back.start) == ("pair (2)", -1, 12.0, 0.2, None)
    assert back.speed_table == SpeedTable(by="time", x=(0.0, 2.0), v=(10.0, 20.0))
    assert back.irregularity is a.irregularity  # absent: the analysis's
    assert (brake.name, brake.direction, brake.speed, brake.acceleration, brake.v_min, brake.v_max, brake.start) == \
        ("mixed", 1, 30.0, -1.5, 5.0, None, -8.0)
    assert back.track.elements == a.track.elements == brake.track.elements
    assert compiled.train_names == ("pair", "pair (2)", "mixed")
    trains = [a.train, back.train, brake.train]
    assert len(compiled.wheel_labels) == sum(len(t.wheel_labels) for t in trains)
    assert compiled.wheel_labels[0] == f"pair: {a.train.wheel_labels[0]}"
    assert compiled.wheel_labels[-1] == f"mixed: {brake.train.wheel_labels[-1]}"
    assert len(compiled.car_vehicle_ids) == sum(len(t.cars) for t in trains)
    assert all(label.startswith(("pair: ", "pair (2): ", "mixed: ")) for label in compiled.vehicle_dof_labels)


def test_a_backward_train_with_a_position_profile_compiles_to_direction_minus_1():
    data = scenario()
    data["analyses"][0].update(direction="backward", speed_profile="stop", entry_time=None, start=40.0,
                               other_trains=[])
    a = compile_analysis(Project(data), "run").analysis
    assert (a.direction, a.start, a.other_trains) == (-1, 40.0, ())
    assert a.speed_table == SpeedTable(by="position", x=(0.0, 15.0), v=(20.0, 0.0))


def test_one_train_keeps_its_labels_and_name():
    compiled = compile_analysis(Project(complete_document()), "run")
    assert compiled.wheel_labels == tuple(compiled.analysis.train.wheel_labels)
    assert compiled.train_names == ("pair",) and compiled.analysis.train_name == "pair"
    assert compiled.analysis.other_trains == () and compiled.analysis.direction == 1


def test_run_names_number_repeated_trains():
    assert run_names(["ICE3", "ICE3", "TGV", "ICE3"]) == ("ICE3", "ICE3 (2)", "TGV", "ICE3 (3)")


def test_a_fault_of_an_other_train_is_put_on_its_item_and_field():
    ids = Ids(rows={"analyses": "run"})
    p = problem_of(Fault("other train", 1, "v_max", "maximum speed 3 m/s is below the minimum speed 5 m/s"), ids,
                   ("analyses", "run", None))
    assert (p.entity, p.id, p.field, p.table, p.path) == ("analysis", "run", "other_trains", "analyses",
                                                         (("other train", 1), "v_max"))
    assert p.message.startswith("other train 2: v_max: maximum speed")
    p = problem_of(Fault("other train", 0, "speed_table", "row 2: …", item=1), ids, ("analyses", "run", None))
    assert (p.field, p.path) == ("other_trains", (("other train", 0), "speed_profile"))


def test_a_solver_fault_of_an_other_train_comes_back_from_compiling():
    """The solver's own check of the run (a NaN speed the validation was skipped for)."""
    data = scenario()
    data["analyses"][0]["other_trains"][1]["speed"] = float("nan")
    with pytest.raises(ProjectError) as error:
        compile_analysis(Project(data), "run", problems=[])
    [p] = error.value.problems
    assert (p.entity, p.id, p.field, p.path) == ("analysis", "run", "other_trains", (("other train", 1), "speed"))


# ---- sweeps -------------------------------------------------------------------------------------

@pytest.mark.parametrize("speed_of, expected", [("first", (50.0, 12.0, 30.0)), ("all", (50.0, 50.0, 50.0))])
def test_a_sweep_case_sets_the_speed_of_the_first_train_or_of_all(speed_of, expected):
    data = scenario()
    for other in data["analyses"][0]["other_trains"]:
        other.update(acceleration=0.0, speed_profile=None, v_min=0.0)
    data["analyses"][0]["sweep"] = {"speeds": [50.0], "speed_of": speed_of}
    row = case_project(json.dumps(data), "run", "pair", 50.0).find("analyses", "run")
    assert (row["speed"], *(o["speed"] for o in row["other_trains"])) == expected


def test_a_library_train_in_place_of_the_first_keeps_the_other_trains():
    """A sweep's library train (HSLM-A1) replaces the first train only: the other trains keep their
    runs, are renamed as their train ids now stand ('pair' is no longer a repeat) and keep their
    cars' vehicle ids after the library train's cars (which have none)."""
    from projects.sweep import compile_case

    data = scenario()
    data["analyses"][0]["sweep"] = {"speeds": [50.0], "trains": ["HSLM-A1"]}
    compiled = compile_case(Project(data), "run", "HSLM-A1")
    a = compiled.analysis
    assert compiled.train_names == ("HSLM-A1", "pair", "mixed") and a.train_name == "HSLM-A1"
    assert [r.name for r in a.other_trains] == ["pair", "mixed"]
    assert compiled.axle_labels[0] == "HSLM-A1: axle 1"
    assert compiled.car_vehicle_ids[:len(a.train.cars)] == ("",) * len(a.train.cars)
    assert compiled.car_vehicle_ids[len(a.train.cars):] == tuple(
        c["vehicle"] for t in ("pair", "mixed") for c in next(r for r in data["trains"] if r["id"] == t)["cars"])


def test_a_scenario_never_takes_the_single_train_fast_path():
    """A modal bridge and moving-force trains would take the fast path; other trains, a backward
    direction or an entry time send the sweep to coupled runs (the fast path moves one train forward
    from a start)."""
    data = load_project(example_path("ss-beam-moving-force")).data
    row = data["analyses"][0]
    row["bridge"] = {"representation": "modal", "f_max": 30.0}
    cases = [Case(row["train"], 30.0)]
    assert fast_possible(Project(data), row["id"], cases)
    row["other_trains"] = [{"train": row["train"], "track": row["track"], "speed": 20.0, "direction": "backward"}]
    assert problems_of(data) == [] and not fast_possible(Project(data), row["id"], cases)
    del row["other_trains"]
    for field, value in (("direction", "backward"), ("entry_time", 0.5)):  # one train, but not from a start forward
        row[field] = value
        assert problems_of(data) == [] and not fast_possible(Project(data), row["id"], cases), field
        del row[field]


def test_the_deck_of_a_scenario_is_on_every_track():
    """The joints a sweep measures the deck on: the members' joints of the analysis's track and of
    its other trains' tracks (here: those of T, and of T2 = M9 from J0 to a new joint E), with the
    output joints."""
    from projects.sweep import deck_joints

    one_track = Project(scenario())
    data = scenario()
    data["joints"].append({"id": "E", "x": 0.0, "y": 3.0, "z": 0.0})
    data["members"].append({"id": "M9", "i": "J0", "j": "E", "material": "C50", "section": "box"})
    data["tracks"].append({"id": "T2", "members": ["M9"]})
    data["analyses"][0]["other_trains"][1]["track"] = "T2"
    project = Project(data)
    compiled = compile_analysis(project, "run")
    expected = set(deck_joints(one_track, compile_analysis(one_track, "run"))) | {compiled.joint_index("E")}
    assert set(deck_joints(project, compiled)) == expected


def test_the_summary_names_the_trains(short_scenario):
    from projects.results_io import ResultsFile
    from projects.summary import summarise

    project, compiled, results = short_scenario
    for summary in (summarise(compiled, results), summarise(None, ResultsFile.from_results(compiled, results))):
        assert "3 trains (the speed above is the first's): 'pair', 'pair (2)', 'mixed'" in summary.lines()
    single = complete_document()
    single["analyses"][0]["duration"] = 2 * single["analyses"][0]["dt"]
    from projects.compile import run_to_end

    assert not any("trains" in line for line in summarise(*run_to_end(Project(single), "run")).lines())


# ---- results files --------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def short_scenario():
    """The scenario's analysis 'run' for 10 steps, compiled and run with the solver at hand."""
    from projects.compile import run_to_end

    data = scenario()
    data["analyses"][0]["duration"] = 10 * data["analyses"][0]["dt"]
    project = Project(data)
    return project, *run_to_end(project, "run")


def test_results_files_keep_the_trains(short_scenario, tmp_path):
    from projects.results_io import ResultsFile, load_results, save_results

    project, compiled, results = short_scenario
    rf = ResultsFile.from_results(compiled, results, project)
    nw, na = results.lam.shape[1], results.axle_s.shape[1]
    expected_names = tuple(getattr(results, "train_names", compiled.train_names))
    assert rf.train_names == expected_names and rf.wheel_train.shape == (nw,) and rf.axle_train.shape == (na,)
    back = load_results(save_results(tmp_path / "r.h5", compiled, results, project))
    assert back.train_names == rf.train_names
    np.testing.assert_array_equal(back.wheel_train, rf.wheel_train)
    np.testing.assert_array_equal(back.axle_train, rf.axle_train)


def test_a_results_file_without_trains_opens_as_one_train(short_scenario, tmp_path):
    from projects.results_io import load_results, save_results

    project, compiled, results = short_scenario
    path = save_results(tmp_path / "old.h5", compiled, results, project)
    with h5py.File(path, "a") as f:
        del f["wheels/train"], f["axles/train"], f["train_names"]
    rf = load_results(path)
    assert rf.train_names == ("train 1",)
    assert rf.wheel_train.tolist() == [0] * results.lam.shape[1]


@pytest.mark.parametrize("bad, words", [("shape", "/wheels/train: dimension 1 is"),
                                        ("index", "/wheels/train: values 7 … 7; accepted: 0 … 2")])
def test_a_results_file_whose_trains_do_not_fit_is_damaged(short_scenario, tmp_path, bad, words):
    """Checked with the file's layout (projects.results_layout) before anything is read."""
    from projects.results_io import load_results, save_results

    project, compiled, results = short_scenario
    path = save_results(tmp_path / "bad.h5", compiled, results, project)
    nw = results.lam.shape[1]
    with h5py.File(path, "a") as f:
        del f["wheels/train"]
        f["wheels/train"] = np.zeros(nw + 1, dtype=np.int64) if bad == "shape" else np.full(nw, 7, dtype=np.int64)
    with pytest.raises(ProjectError) as error:
        load_results(path)
    [p] = error.value.problems
    assert p.entity == "file" and "damaged" in error.value.title and p.message.startswith(words), p.message


def test_a_sweep_of_the_double_track_example_runs_coupled_and_the_report_says_so():
    """One case of the bundled scenario (the northbound train at its own speed, the southbound one
    braking as in the analysis) runs coupled, and the report's assumptions name the other train
    (HTML-escaped quotes) and the DAF's static reference: the same traffic at rest, whose peak is
    solver.sweep.scenario_static of the case's analysis (both trains; more than the northbound
    train's static crawl alone)."""
    from projects.report import assessment_report, to_html
    from projects.sweep import run_sweep

    project = load_project(example_path("double-track"))
    result = run_sweep(project, speeds=[200 / 3.6], workers=1)
    assert result.method == "coupled" and len(result.cases) == 1
    page = to_html(assessment_report(project, result))
    assert "Traffic scenario: each case also runs &#x27;southbound&#x27;" in page
    assert "the same traffic at rest" in page
    from projects.sweep import case_project, compile_case, deck_joints
    from projects.sweep.en import static_displacements
    from solver.sweep import scenario_static

    case = result.cases[0]
    p = case_project(json.dumps(project.data), "meeting at midspan", "northbound", case.speed)
    compiled = compile_case(p, "meeting at midspan", "northbound")
    both, _, _ = scenario_static(compiled.analysis, deck_joints(p, compiled))
    alone = static_displacements(json.dumps(project.data), "meeting at midspan", ["northbound"])["northbound"][0]
    assert case.static_displacement == pytest.approx(both, rel=1e-12) and both < 1.5 * alone < 0
