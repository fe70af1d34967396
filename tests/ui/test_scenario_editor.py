"""Traffic scenarios in the GUI (issue 12 item 3): the other-trains spreadsheet of the analysis
editor, the preview of the trains' positions against time, the model view's trains, and the
results view with several trains (cars named by train, each train animated on its own track).

The project format of scenarios (``other_trains``, ``direction``, … in an analysis row, schema v3)
is written straight into the document here. On this branch the validator does not know those
fields yet: it reports ``other_trains`` as an unknown field, and the compiler ignores it. So the
tests that need the compiled scenario stand in for the project layer's compiler with
:func:`_compile_scenario` (the real compiler, then the other trains added as
:class:`solver.scenario.TrainRun` s), and a cell's tint is checked against a problem of the shape
the validator gives a list item (``((noun, k), field)``).
"""
from __future__ import annotations

import copy
import json
import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from projects.compile import compile_analysis
from projects.document import Project
from projects.errors import Problem
from projects.examples import example_path
from projects.fileio import load_project
from projects.track_pick import ModelIndex
from solver import integrator
from solver.scenario import TrainRun, resolve_path
from ui import analysis_editor
from ui.analysis_editor import AnalysisEditor
from ui.document import DocumentController
from ui.model_view import ModelView, train_wheel_points
from ui.results_view import ResultsView
from ui.scenario import DIRECTION_SIGNS
from ui.scenario_preview import front_positions, scenario_of

from .test_run_worker import make_run, run_and_wait  # noqa: F401 - make_run is a fixture

AID = "200 km/h"
TRAIN, TRACK = "two paper cars", "girder"
#: The paper example's track: 300 m (two 150 m spans), 1 m elements.
LENGTH = 300.0


def _row(controller):
    return controller.project.find("analyses", AID)


def _other_trains(controller):
    return _row(controller).get("other_trains")


@pytest.fixture
def scenario(qtbot):
    """The paper example's analysis with a second train running backward on the same track (its
    document validated as it is: other_trains is an unknown field here); the editor showing it."""
    project = load_project(example_path("paper-two-span"))
    project.find("analyses", AID)["other_trains"] = [
        {"train": TRAIN, "track": TRACK, "speed": 40.0, "direction": "backward"}]
    controller = DocumentController(project)
    editor = AnalysisEditor(controller)
    qtbot.addWidget(editor)
    editor.set_analysis(AID)
    yield controller, editor
    controller.deleteLater()


def _compile_scenario(project, analysis_id, problems=None):
    """Compile as the project layer will: the analysis without its other trains by the real compiler
    (validation skipped: this branch's validator refuses the new fields), then each item of
    ``other_trains`` as a TrainRun on the analysis's train and track (the only ones of the example)."""
    data = copy.deepcopy(project.data)
    row = next(r for r in data["analyses"] if r["id"] == analysis_id)
    items = row.pop("other_trains", [])
    compiled = compile_analysis(Project(data), analysis_id, [])
    a = compiled.analysis
    others = tuple(TrainRun(a.train, a.track, item["speed"], start=item.get("start"), name=f"other {k + 1}",
                            direction=DIRECTION_SIGNS[item.get("direction", "forward")])
                   for k, item in enumerate(items))
    return dataclasses.replace(compiled, analysis=dataclasses.replace(a, other_trains=others))


# ---- the other-trains spreadsheet ---------------------------------------------------------------------

def test_the_table_shows_the_other_trains_with_units_in_the_headers(scenario):
    """One row per item of ``other_trains``, the columns of the brief with their units, the values
    as stored."""
    from PySide6.QtCore import Qt

    controller, editor = scenario
    m = editor.other_trains_model
    headers = [m.headerData(c, Qt.Horizontal) for c in range(m.columnCount())]
    assert headers == ["Train", "Track", "Direction", "Start [m]", "Entry time [s]", "Speed [m/s]",
                       "Acceleration [m/s²]", "Speed profile", "Irregularity"]
    assert m.rowCount() == 1
    assert [m.data(m.index(0, c)) for c in range(4)] == [TRAIN, TRACK, "backward", ""]
    assert m.data(m.index(0, 5)) == "40"


def test_add_train_adds_a_row_and_undo_removes_it(scenario):
    """Add train appends {first train, first track, the analysis's speed} in one undo step; undo
    takes it away again."""
    controller, editor = scenario
    assert editor.add_train()
    assert _other_trains(controller)[1] == {"train": TRAIN, "track": TRACK, "speed": _row(controller)["speed"]}
    assert editor.other_trains_model.rowCount() == 2
    assert controller.undo_stack.count() == 1
    assert "other train" in controller.undo_stack.undoText()
    controller.undo_stack.undo()
    assert len(_other_trains(controller)) == 1
    assert editor.other_trains_model.rowCount() == 1


def test_add_train_to_an_analysis_without_other_trains_creates_the_list(controller_for, qtbot):
    """The first Add train creates ``other_trains``; undo removes the field (the row is as it was)."""
    controller = controller_for("paper-two-span")
    editor = AnalysisEditor(controller)
    qtbot.addWidget(editor)
    before = copy.deepcopy(_row(controller))
    assert not editor.remove_train_button.isEnabled()
    assert editor.add_train()
    assert len(_other_trains(controller)) == 1 and editor.remove_train_button.isEnabled()
    controller.undo_stack.undo()
    assert _row(controller) == before


def test_editing_a_cell_is_one_undo_step(scenario):
    """Typing a speed into a cell stores it in the item (m/s); each cell edit is its own undo step,
    and emptying an optional cell removes the key."""
    controller, editor = scenario
    m = editor.other_trains_model
    assert m.setData(m.index(0, 5), "35,5")  # a lone comma is a decimal separator
    assert _other_trains(controller)[0]["speed"] == 35.5
    assert m.setData(m.index(0, 3), "310")
    assert _other_trains(controller)[0]["start"] == 310.0
    assert controller.undo_stack.count() == 2
    controller.undo_stack.undo()
    assert "start" not in _other_trains(controller)[0] and _other_trains(controller)[0]["speed"] == 35.5
    controller.undo_stack.undo()
    assert _other_trains(controller)[0]["speed"] == 40.0
    assert m.setData(m.index(0, 2), "")  # the default direction
    assert "direction" not in _other_trains(controller)[0]


def test_remove_deletes_the_selected_trains_and_the_last_removes_the_list(scenario):
    """Remove deletes the selected rows in one undo step; with none left the field is gone."""
    controller, editor = scenario
    editor.add_train()
    editor.other_trains_table.select_rows([0])
    assert editor.remove_trains()
    assert _other_trains(controller) == [{"train": TRAIN, "track": TRACK, "speed": _row(controller)["speed"]}]
    editor.other_trains_table.select_rows([0])
    assert editor.remove_trains()
    assert "other_trains" not in _row(controller)
    controller.undo_stack.undo()
    assert len(_other_trains(controller)) == 1


def test_an_invalid_cell_is_tinted_with_the_validators_message(scenario):
    """A problem inside item k of ``other_trains`` (path ((noun, k), field), as the validator gives
    list items) tints that item's cell, with the message as its tooltip; other cells, rows and
    analyses are left alone."""
    from PySide6.QtCore import Qt

    controller, editor = scenario
    editor.add_train()
    message = "speed: -1 is not accepted; accepted: a finite number ≥ 0 m/s"
    controller.problems = [Problem("analysis", AID, "other_trains", message, "analyses", (("other train", 1), "speed")),
                           Problem("analysis", "another", "other_trains", "elsewhere", "analyses",
                                   (("other train", 0), "train"))]
    m = editor.other_trains_model
    m.refresh()
    assert m.data(m.index(1, 5), Qt.ToolTipRole) == message
    assert m.data(m.index(1, 5), Qt.BackgroundRole) is not None
    assert m.data(m.index(0, 5), Qt.BackgroundRole) is None
    assert m.data(m.index(0, 0), Qt.ToolTipRole) != "elsewhere"


# ---- the preview ----------------------------------------------------------------------------------------

def test_the_preview_has_one_curve_per_train_and_a_backward_train_falls(scenario, monkeypatch):
    """With the scenario compiled, the preview shows each train's front s (m) against t (s): the
    first train rising from before s = 0, the backward one falling from beyond s = L, both from the
    solver's paths; dashed lines at s = 0 and s = L."""
    controller, editor = scenario
    monkeypatch.setattr(analysis_editor, "compile_analysis", _compile_scenario)
    text = editor.refresh_hint()
    assert "steps" in text
    curves = editor.preview.curves()
    assert [c.name for c in curves] == ["train 1", "other 1"]
    (t1, s1), (t2, s2) = (c.data() for c in curves)
    assert t1[0] == 0.0 and np.all(np.diff(s1) > 0) and s1[0] == pytest.approx(-2.0)
    assert np.all(np.diff(s2) < 0) and s2[0] == pytest.approx(LENGTH + 2.0)
    np.testing.assert_allclose(np.diff(s2) / np.diff(t2), -40.0)
    levels = sorted(item.value() for item in editor.preview._extras)
    assert levels == [0.0, LENGTH]
    assert (editor.preview.plot.getAxis("bottom").labelText, editor.preview.plot.getAxis("left").labelText) == (
        "t (s)", "s (m)")


def test_the_preview_is_cleared_with_a_message_when_the_analysis_does_not_compile(scenario, monkeypatch):
    """Δt = 0 does not compile: the hint line says why and the preview has no curve (no traceback)."""
    controller, editor = scenario
    monkeypatch.setattr(analysis_editor, "compile_analysis", _compile_scenario)
    editor.refresh_hint()
    assert len(editor.preview.curves()) == 2
    _row(controller)["dt"] = 0.0
    text = editor.refresh_hint()
    assert text.startswith("Steps: not known") and editor.preview.curves() == []


def test_the_preview_on_this_branch_compiler_shows_why_it_is_empty(scenario):
    """Without the project layer's support, ``other_trains`` is an unknown field: the preview is
    empty and the hint line names the problem, as does the line of the problems off the form."""
    controller, editor = scenario
    assert "other_trains" in editor.refresh_hint() and editor.preview.curves() == []
    assert "other_trains: unknown field" in editor.other_problems.text()


def test_front_positions_follow_the_solvers_paths(controller_for):
    """The preview's samples are RunPath.front of each run, whether the plan has ``paths`` or they
    come from resolve_path (the committed API): same start, direction and motion."""
    controller = controller_for("paper-two-span")
    compiled = _compile_scenario(controller.project, AID)
    plan = integrator.plan(compiled.analysis)
    runs, paths, tracks = scenario_of(compiled.analysis, plan)
    assert [r.name for r in runs] == ["train 1"] and tracks[0].length == pytest.approx(LENGTH)
    backward = TrainRun(compiled.analysis.train, compiled.analysis.track, 20.0, direction=-1, entry_time=1.0)
    path = resolve_path(backward, tracks[0].s_joint)
    t, s = front_positions([*paths, path], 4.0, n=5)
    np.testing.assert_allclose(t, [0, 1, 2, 3, 4])
    np.testing.assert_allclose(s[1], [LENGTH + 20, LENGTH, LENGTH - 20, LENGTH - 40, LENGTH - 60])
    np.testing.assert_allclose(s[0], -2.0 + compiled.analysis.speed * t)
    planned = SimpleNamespace(geometry=plan.geometry, runs=(*runs, backward), paths=(*paths, path))
    assert scenario_of(compiled.analysis, planned)[1][1] is path


# ---- the model view ---------------------------------------------------------------------------------------

def test_the_model_view_draws_every_train_at_its_start_in_its_direction(scenario, qtbot):
    """Both trains of the analysis are drawn: the first one's front at s = −2 m trailing towards
    −s, the backward one's front at s = L + 2 m trailing towards +s (mirrored), each 8 wheels, in
    different colours; the wheels_item holds them all."""
    controller, _ = scenario
    view = ModelView(controller)
    qtbot.addWidget(view)
    first, second = view.model_geometry.trains
    assert len(first) == len(second) == 8
    assert first[:, 0].max() == pytest.approx(-2.0) and first[:, 0].min() < -50
    assert second[:, 0].min() == pytest.approx(LENGTH + 2.0) and second[:, 0].max() > LENGTH + 50
    np.testing.assert_allclose(np.sort(second[:, 0] - LENGTH), np.sort(-first[:, 0]))  # mirrored
    x, _ = view.wheels_item.getData()
    assert len(x) == 16
    brushes = {b.color().name() for b in view.wheels_item.data["brush"]}
    assert len(brushes) == 2


def test_the_model_view_places_a_train_by_its_entry_time_and_redraws_on_edits(scenario, qtbot):
    """A train with an entry time of 0.5 s at 50 m/s starts 25 m before s = 0 (the solver's
    resolve_path); editing the other trains redraws; an invalid item (a direction not known) is
    not drawn, the others are."""
    controller, editor = scenario
    view = ModelView(controller)
    qtbot.addWidget(view)
    m = editor.other_trains_model
    editor.add_train()
    m.setData(m.index(1, 5), "50")
    m.setData(m.index(1, 4), "0.5")
    assert len(view.model_geometry.trains) == 3
    assert view.model_geometry.trains[2][:, 0].max() == pytest.approx(-25.0)
    _row(controller)["other_trains"][0]["direction"] = "sideways"
    assert len(train_wheel_points(ModelIndex(controller.project))[1]) == 0
    assert [len(t) for t in train_wheel_points(ModelIndex(controller.project))] == [8, 0, 8]


# ---- the results view --------------------------------------------------------------------------------------

class _TwoTrains:
    """A results file as one of two trains reads (solver.results.Results on main): the paper run's
    two cars as two trains of one car each (``train_names``, ``wheel_train``; ``wheel_car`` and
    ``vehicle_car`` number the cars of all trains together)."""

    def __init__(self, rf):
        self._rf = rf
        self.train_names = ("ICE", "TGV")
        self.wheel_train = np.asarray(rf.wheel_car)

    def __getattr__(self, name):
        return getattr(self._rf, name)


def test_cars_are_named_by_their_train(qtbot, controller_for, make_run):  # noqa: F811 - a fixture
    """With several trains each car of the wheel list and each vehicle curve is named by its train
    and numbered within it; a single-train run keeps "car k"."""
    c = controller_for("paper-two-span")
    run = make_run(c)
    view = ResultsView(c, run)
    qtbot.addWidget(view)
    rf = run_and_wait(qtbot, run)
    tree = view.wheel_tree

    def groups():
        return [tree.topLevelItem(i).text(0) for i in range(tree.topLevelItemCount())]

    assert [g.split(" (")[0] for g in groups()] == ["car 1", "car 2"]
    view.set_results(_TwoTrains(rf))
    assert [g.split(" (")[0] for g in groups()] == ["ICE: car 1", "TGV: car 1"]
    assert [tree.topLevelItem(i).childCount() for i in range(2)] == [4, 4]
    assert view.checked_wheels() == list(range(8))
    assert [curve.name for curve in view.panel("vehicle_bounce").curves()] == ["ICE: car 1", "TGV: car 1"]


def test_the_animation_puts_each_train_on_its_own_track(qtbot, controller_for, make_run):  # noqa: F811 - a fixture
    """A run whose second train (the last four wheels) runs on a second track — the girder's members
    the other way round, s measured from the far end — draws each wheel on its train's track line
    at its own s (``frame_at``)."""
    c = controller_for("paper-two-span")
    run = make_run(c)
    view = ResultsView(c, run)
    qtbot.addWidget(view)
    rf = run_and_wait(qtbot, run)
    data = json.loads(rf.project_json)
    girder = next(t for t in data["tracks"] if t["id"] == TRACK)
    data["tracks"].append({"id": "back", "members": girder["members"][::-1]})
    next(a for a in data["analyses"] if a["id"] == AID)["other_trains"] = [
        {"train": TRAIN, "track": "back", "speed": 40.0}]
    two = _TwoTrains(rf)
    two.project_json = json.dumps(data)
    view.set_results(two)
    first, back = view.train_tracks
    np.testing.assert_allclose(back.direction, -first.direction)
    n = len(rf.t) // 2
    _, wheels = view.frame_at(float(rf.t[n]))
    np.testing.assert_allclose(wheels[:4], first.xyz(rf.wheel_s[n, :4]))
    np.testing.assert_allclose(wheels[4:], back.xyz(rf.wheel_s[n, 4:]))
    np.testing.assert_array_equal(view.point_trains(), [0, 0, 0, 0, 1, 1, 1, 1])


def test_wheels_shown_from_results_are_coloured_by_train(scenario, qtbot):
    """show_wheels with the trains of the points colours them by train, as the start positions are;
    without trains (one train) they are black; None goes back to the start positions."""
    controller, _ = scenario
    view = ModelView(controller)
    qtbot.addWidget(view)
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [5.0, 0.0, 0.0]])
    view.show_wheels(points, [0, 0, 1])
    assert len({b.color().name() for b in view.wheels_item.data["brush"]}) == 2
    view.show_wheels(points)  # one brush for every point: the item's own
    assert view.wheels_item.opts["brush"].color().name() == "#000000"
    assert all(b is None for b in view.wheels_item.data["brush"])
    view.show_wheels(None)
    assert len(view.wheels_item.data) == 16
