"""The train editor (ui.train_editor): cars table, add/remove/move with undo, the to-scale train drawing.

References: the solver's Train as compiling builds it (projects.compile.compile_analysis →
analysis.train, and solver.vehicles.Train.from_cars), positions worked out by hand (car k's
front = front of car k − 1 + its length + gap), and the document read back directly.
"""
from __future__ import annotations

import copy

import numpy as np
import pytest
from PySide6.QtCore import Qt

from projects.commands import InsertRows, SetCell
from projects.compile import compile_analysis
from solver.vehicles import Train, ice3_coach, paper_car
from ui.table_model import INVALID_BRUSH
from ui.train_editor import TrainEditor

PAPER_TRAIN = "two paper cars"
PAPER_AXLES = np.array([0.0, 2.5, 17.5, 20.0])  # the paper car's wheel_x, m behind its front


@pytest.fixture
def editor(qtbot, controller_for):
    widget = TrainEditor(controller_for("paper-two-span"))
    qtbot.addWidget(widget)
    return widget


def cars(editor):
    return copy.deepcopy(editor.controller.project.find("trains", editor.train_id)["cars"])


def solver_axles(train: Train) -> np.ndarray:
    return np.sort(np.concatenate([train.wheel_x, train.force_x]))


def test_the_drawing_puts_the_axles_where_the_solver_does(editor):
    """Second car: front at 20 m (first car's length) + 10.5 m gap = 30.5 m."""
    np.testing.assert_allclose(editor.axle_positions(), np.concatenate([PAPER_AXLES, 30.5 + PAPER_AXLES]))
    np.testing.assert_array_equal(editor.axle_positions(), compile_analysis(editor.controller.project).analysis
                                  .train.wheel_x)
    assert editor.summary.text() == "2 cars, total length 50.5 m, 8 axles"
    model = editor.cars_view.model()
    assert [model.data(model.index(1, k)) for k in range(4)] == ["paper car", "10.5", "30.5", "20"]


def test_moving_force_axles_are_drawn_as_the_solver_places_them(qtbot, controller_for):
    editor = TrainEditor(controller_for("ss-beam-moving-force"))
    qtbot.addWidget(editor)
    train = compile_analysis(editor.controller.project).analysis.train
    assert train.n_wheels == 0 and train.force_x.size == 8
    np.testing.assert_array_equal(editor.axle_positions(), train.force_x)
    assert editor.drawing.wheel_x().size == 0


def test_add_remove_and_move_cars_each_one_undo_step(editor):
    controller = editor.controller
    controller.push(InsertRows("vehicles", None, [{"id": "ICE3 coach", "template": "ice3_coach", "parameters": {}}]))
    steps = []

    def step(done):
        assert done
        steps.append(copy.deepcopy(controller.project.data))

    step(editor.add_car("ICE3 coach", gap=2.0))            # paper, paper, ICE3
    assert cars(editor)[-1] == {"vehicle": "ICE3 coach", "gap": 2.0}
    expected = Train.from_cars([paper_car(), paper_car(), ice3_coach()], gap=[10.5, 2.0])
    np.testing.assert_allclose(editor.axle_positions(), solver_axles(expected))
    step(editor.move_car(2, -2))                            # ICE3, paper, paper: gaps move with the cars
    assert [c["vehicle"] for c in cars(editor)] == ["ICE3 coach", "paper car", "paper car"]
    expected = Train.from_cars([ice3_coach(), paper_car(), paper_car()], gap=[0.0, 10.5])  # car 1's gap unused
    np.testing.assert_allclose(editor.axle_positions(), solver_axles(expected))
    step(editor.move_car(0, 1))                             # paper, ICE3, paper
    assert [c["vehicle"] for c in cars(editor)] == ["paper car", "ICE3 coach", "paper car"]
    step(editor.remove_car(0))                              # ICE3 (gap 2, unused), paper (gap 10.5)
    np.testing.assert_allclose(editor.axle_positions(),
                               solver_axles(Train.from_cars([ice3_coach(), paper_car()], gap=[10.5])))
    assert editor.summary.text() == f"2 cars, total length {24.775 + 10.5 + 20:g} m, 8 axles"
    for k in range(len(steps) - 1, 0, -1):
        controller.undo_stack.undo()
        assert controller.project.data == steps[k - 1]
    assert not editor.move_car(0, -1)  # the front car cannot move further forward


def test_table_edits_and_the_rows_insert_and_delete(editor):
    view, model = editor.cars_view, editor.cars_view.model()
    assert model.setData(model.index(1, 1), "0", Qt.EditRole)
    np.testing.assert_allclose(editor.axle_positions(), np.concatenate([PAPER_AXLES, 20.0 + PAPER_AXLES]))
    view.select_rows([0])
    assert view.insert_below()
    assert [c.get("gap") for c in cars(editor)] == [None, 0.0, 0.0] and len(editor.axle_positions()) == 12
    view.select_rows([0, 1])
    assert editor.remove_selected()
    assert cars(editor) == [{"vehicle": "paper car", "gap": 0.0}]
    assert editor.summary.text() == "1 car, total length 20 m, 4 axles"
    count = editor.controller.undo_stack.count()
    view.setCurrentIndex(model.index(0, 0))
    view.select_rows([])
    assert view.paste_text("paper car\t\npaper car\t3\n")  # a paste past the last car adds cars
    assert cars(editor) == [{"vehicle": "paper car"}, {"vehicle": "paper car", "gap": 3.0}]  # empty: no gap
    assert editor.controller.undo_stack.count() == count + 1
    np.testing.assert_allclose(editor.axle_positions(), np.concatenate([PAPER_AXLES, 23.0 + PAPER_AXLES]))


def test_a_vehicle_that_does_not_exist_is_refused(editor, qtbot):
    model = editor.cars_view.model()
    with qtbot.waitSignal(editor.controller.message) as said:
        assert not model.setData(model.index(0, 0), "tram", Qt.EditRole)
    assert "'tram' is not accepted" in said.args[0]


def test_an_invalid_gap_is_tinted_and_the_drawing_says_why(editor):
    model = editor.cars_view.model()
    assert model.setData(model.index(1, 1), "-1", Qt.EditRole)
    assert model.data(model.index(1, 1), Qt.BackgroundRole) == INVALID_BRUSH
    assert "car 2: gap: -1" in model.data(model.index(1, 1), Qt.ToolTipRole)
    assert model.data(model.index(0, 1), Qt.BackgroundRole) != INVALID_BRUSH
    assert editor.drawing.train is None and "gap" in editor.drawing.message()
    assert "gap" in editor.summary.text() and editor.axle_positions().size == 0
    editor.controller.undo_stack.undo()
    assert editor.summary.text() == "2 cars, total length 50.5 m, 8 axles"


def test_a_car_that_cannot_be_built_is_reported_not_drawn(editor):
    """A negative mass passes validation (a number) but not the template: the train says so."""
    editor.controller.push(SetCell("vehicles", "paper car", ("parameters", "m_b"), -5.0))
    assert editor.drawing.train is None and "m_b (bogie mass) = -5.0 kg" in editor.drawing.message()


def test_new_train_starts_a_train_of_the_chosen_vehicle_even_in_an_empty_project(qtbot):
    """Issue 13 item 2: the Trains tab starts a train by itself (before, everything was disabled
    until a spreadsheet row existed): New train in a project with a vehicle adds a one-car train of
    it and shows it, one undo step; without vehicles it adds an empty train, flagged."""
    from projects.document import Project
    from ui.document import DocumentController
    from ui.train_editor import TrainEditor

    project = Project.new()
    controller = DocumentController(project)
    editor = TrainEditor(controller)
    qtbot.addWidget(editor)
    assert editor.buttons["new"].isEnabled() and not editor.buttons["add"].isEnabled()
    rid = editor.new_train()
    assert controller.project.find("trains", rid)["cars"] == [] and editor.train_id == rid
    assert any(p.table == "trains" and p.id == rid for p in controller.problems)
    controller.push(InsertRows("vehicles", None, [{"id": "V", "template": "sprung_mass", "parameters": {}}]))
    editor.refresh()
    second = editor.new_train()
    assert controller.project.find("trains", second)["cars"] == [{"vehicle": "V", "gap": 0.0}]
    assert editor.train_id == second and editor.buttons["add"].isEnabled()
    controller.undo_stack.undo()
    assert controller.project.find("trains", second) is None
