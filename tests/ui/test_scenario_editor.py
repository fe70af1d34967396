"""Traffic scenarios in the GUI (issue 12 item 3): the other-trains spreadsheet of the analysis
editor, the preview of the trains' positions against time, the model view's trains, and the
results view with several trains (cars named by train, each train animated on its own track).

The project format of scenarios (``other_trains``, ``direction``, … in an analysis row, schema v3)
is written straight into the document here and compiled by the project layer's own compiler.
"""
from __future__ import annotations

import copy
import dataclasses
import json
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
from ui.analysis_editor import AnalysisEditor
from ui.document import DocumentController
from ui.model_view import ModelView, train_wheel_points
from ui.results_view import ResultsView
from ui.scenario_preview import front_positions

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
    """The paper example's analysis with a second train running backward on the same track; the
    editor showing it."""
    project = load_project(example_path("paper-two-span"))
    project.find("analyses", AID)["other_trains"] = [
        {"train": TRAIN, "track": TRACK, "speed": 40.0, "direction": "backward"}]
    controller = DocumentController(project)
    editor = AnalysisEditor(controller)
    qtbot.addWidget(editor)
    editor.set_analysis(AID)
    yield controller, editor
    controller.deleteLater()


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

def test_the_preview_has_one_curve_per_train_and_a_backward_train_falls(scenario):
    """With the scenario compiled, the preview shows each train's front s (m) against t (s): the
    first train rising from before s = 0, the backward one falling from beyond s = L, both from the
    solver's paths; dashed lines at s = 0 and s = L."""
    controller, editor = scenario
    text = editor.refresh_hint()
    assert "steps" in text
    curves = editor.preview.curves()
    assert [c.name for c in curves] == [TRAIN, f"{TRAIN} (2)"]
    (t1, s1), (t2, s2) = (c.data() for c in curves)
    assert t1[0] == 0.0 and np.all(np.diff(s1) > 0) and s1[0] == pytest.approx(-2.0)
    assert np.all(np.diff(s2) < 0) and s2[0] == pytest.approx(LENGTH + 2.0)
    np.testing.assert_allclose(np.diff(s2) / np.diff(t2), -40.0)
    levels = sorted(item.value() for item in editor.preview._extras)
    assert levels == [0.0, LENGTH]
    assert (editor.preview.plot.getAxis("bottom").labelText, editor.preview.plot.getAxis("left").labelText) == (
        "t (s)", "s (m)")


def test_the_preview_is_cleared_with_a_message_when_the_analysis_does_not_compile(scenario):
    """Δt = 0 does not compile: the hint line says why and the preview has no curve (no traceback)."""
    controller, editor = scenario
    editor.refresh_hint()
    assert len(editor.preview.curves()) == 2
    _row(controller)["dt"] = 0.0
    text = editor.refresh_hint()
    assert text.startswith("Steps: not known") and editor.preview.curves() == []


def test_front_positions_follow_the_solvers_paths(controller_for):
    """The preview's samples are RunPath.front of each run of the plan: a backward run entering at
    1 s at 20 m/s is at s = L + 20 − 20·t … and the first train at −2 + v·t."""
    controller = controller_for("paper-two-span")
    compiled = compile_analysis(controller.project, AID)
    plan = integrator.plan(compiled.analysis)
    assert [r.name for r in plan.runs] == [compiled.train_id] and plan.geometries[0].length == pytest.approx(LENGTH)
    backward = TrainRun(compiled.analysis.train, compiled.analysis.track, 20.0, direction=-1, entry_time=1.0)
    path = resolve_path(backward, plan.geometries[0].s_joint)
    t, s = front_positions([*plan.paths, path], 4.0, n=5)
    np.testing.assert_allclose(t, [0, 1, 2, 3, 4])
    np.testing.assert_allclose(s[1], [LENGTH + 20, LENGTH, LENGTH - 20, LENGTH - 40, LENGTH - 60])
    np.testing.assert_allclose(s[0], -2.0 + compiled.analysis.speed * t)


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

def _two_trains(rf, **changes):
    """The paper run's results as if its two cars were two trains of one car each (``train_names``,
    ``wheel_train``; ``wheel_car`` and ``vehicle_car`` number the cars of all trains together, as
    solver.results does)."""
    return dataclasses.replace(rf, train_names=("ICE", "TGV"), wheel_train=np.asarray(rf.wheel_car), **changes)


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
    view.set_results(_two_trains(rf))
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
    two = _two_trains(rf, project_json=json.dumps(data))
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
