"""The speed profile editor: rows, points spreadsheet (km/h shown, m/s stored), headers following
``by``, undo steps, the validator's flags, CSV import and the live plot.

References: the plotted speed is compared with closed forms worked by hand (v linear in t by time;
v² linear in s by position) and with the solver's :class:`solver.motion.SpeedTable` built here from
the row's values, independently of the editor's wiring. The plot shows v in km/h (stored in m/s).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import Qt

from projects.commands import InsertRows, SetCell
from solver.motion import SpeedTable
from ui.speed_profile_editor import SpeedProfileEditor
from ui.table_model import INVALID_BRUSH

KMH = 3.6


@pytest.fixture
def editor(controller_for, qtbot):
    controller = controller_for("paper-two-span")  # no speed profiles
    widget = SpeedProfileEditor(controller)
    qtbot.addWidget(widget)
    return controller, widget


def points(controller, rid):
    return controller.project.find("speed_profiles", rid)["points"]


def curve(item):
    """The complete data of a plotted curve (before the plot's downsampling)."""
    x, y = item.getOriginalDataset()
    return np.asarray(x), np.asarray(y)


def with_profile(controller, editor, by, pts, rid="P"):
    assert controller.push(InsertRows("speed_profiles", None, [{"id": rid, "by": by, "points": pts}]))
    editor.set_profile(rid)
    return rid


def headers(editor):
    model = editor.points_model
    return [model.headerData(c, Qt.Horizontal) for c in (0, 1)]


def test_new_adds_a_valid_profile_by_time_and_undo_removes_it(editor):
    """New adds one row (id from next_id) by time, valid, shown in km/h; one undo step removes it."""
    controller, widget = editor
    assert widget.current_id() is None and widget.points_model.rowCount() == 0
    rid = widget.new_profile()
    assert rid == "SPD1" and widget.current_id() == rid
    row = controller.project.find("speed_profiles", rid)
    assert row["by"] == "time" and controller.problems_of("speed_profiles", rid) == {}
    model = widget.points_model
    assert model.rowCount() == 2 and model.data(model.index(0, 1)) == "200"
    assert widget.new_profile() == "SPD2"
    controller.undo_stack.undo()
    assert controller.project.ids("speed_profiles") == ["SPD1"] and widget.current_id() == "SPD1"


def test_delete_removes_the_shown_profile_in_one_step(editor):
    """Delete removes the shown row (one undo step) and shows the next one."""
    controller, widget = editor
    first, second = widget.new_profile(), widget.new_profile()
    assert widget.current_id() == second and widget.delete_profile()
    assert controller.project.ids("speed_profiles") == [first] and widget.current_id() == first
    controller.undo_stack.undo()
    assert controller.project.ids("speed_profiles") == [first, second]


def test_a_cell_typed_in_kmh_is_stored_in_ms_in_one_undo_step(editor):
    """Typing 90 (km/h) in the v column stores 25 m/s; one undo step restores the point."""
    controller, widget = editor
    rid = with_profile(controller, widget, "time", [[0.0, 10.0], [10.0, 20.0]])
    before = controller.undo_stack.count()
    model = widget.points_model
    assert model.setData(model.index(1, 1), "90")
    assert points(controller, rid)[1] == [10.0, pytest.approx(25.0)]
    assert model.data(model.index(1, 1)) == "90"
    assert model.setData(model.index(1, 0), "12.5")  # x is stored as typed (s)
    assert points(controller, rid)[1][0] == 12.5
    assert controller.undo_stack.count() == before + 2
    controller.undo_stack.undo()
    controller.undo_stack.undo()
    assert points(controller, rid) == [[0.0, 10.0], [10.0, 20.0]]


def test_changing_by_is_one_step_and_the_headers_and_axis_follow(editor):
    """Choosing 'position' stores by = position (one SetCell) and relabels the x column and axis."""
    controller, widget = editor
    rid = with_profile(controller, widget, "time", [[0.0, 10.0], [10.0, 20.0]])
    assert headers(widget) == ["t [s]", "v [km/h]"]
    assert widget.plot.plot.getAxis("bottom").labelText == "t (s)"
    assert widget.plot.plot.getAxis("left").labelText == "v (km/h)"
    before = controller.undo_stack.count()
    widget.by.choose("position")
    assert controller.project.find("speed_profiles", rid)["by"] == "position"
    assert controller.undo_stack.count() == before + 1
    assert headers(widget) == ["s [m]", "v [km/h]"]
    assert widget.plot.plot.getAxis("bottom").labelText == "s (m)"
    controller.undo_stack.undo()
    assert headers(widget) == ["t [s]", "v [km/h]"]


def test_pasting_a_block_past_the_end_is_one_undo_step(editor):
    """A pasted 3 × 2 block from the last row (km/h) replaces and extends the points in one step."""
    controller, widget = editor
    rid = with_profile(controller, widget, "time", [[0.0, 10.0], [10.0, 20.0]])
    before = controller.undo_stack.count()
    view, model = widget.points_view, widget.points_model
    view.setCurrentIndex(model.index(1, 0))
    assert view.paste_text("10\t72\n20\t108\n30\t0\n")
    assert controller.undo_stack.count() == before + 1
    assert points(controller, rid) == [[0.0, 10.0], [10.0, pytest.approx(20.0)], [20.0, pytest.approx(30.0)],
                                       [30.0, 0.0]]
    assert model.rowCount() == 4
    controller.undo_stack.undo()
    assert points(controller, rid) == [[0.0, 10.0], [10.0, 20.0]] and model.rowCount() == 2


def test_a_non_increasing_x_is_tinted_with_the_validators_message(editor):
    """A time not above the previous one tints both cells of that point with the validator's
    message, lists it under the sheet, and the plot is cleared (nothing raises)."""
    controller, widget = editor
    rid = with_profile(controller, widget, "time", [[0.0, 10.0], [10.0, 20.0], [20.0, 20.0]])
    model = widget.points_model
    assert model.setData(model.index(2, 0), "5")
    message = controller.problems_of("speed_profiles", rid)["points"]
    assert "is not greater than the previous point's 10 s" in message
    assert model.data(model.index(2, 0), Qt.BackgroundRole) == INVALID_BRUSH
    assert "not greater" in model.data(model.index(2, 1), Qt.ToolTipRole)
    assert model.data(model.index(1, 0), Qt.BackgroundRole) != INVALID_BRUSH
    assert "not greater" in widget.problems_label.text() and not widget.problems_label.isHidden()
    assert widget.speed_curve is None
    controller.undo_stack.undo()
    assert widget.speed_curve is not None


def test_the_time_plot_is_the_solvers_speed(editor):
    """By time the curve is v(t) in km/h: from t = 0 (the first point's 10 m/s held until t = 2 s),
    linear between points, held after the last; equal to SpeedTable.motion's speed and to np.interp."""
    controller, widget = editor
    pts = [[2.0, 10.0], [12.0, 30.0], [20.0, 0.0]]
    with_profile(controller, widget, "time", pts)
    t, y = curve(widget.speed_curve)
    assert t[0] == 0.0 and t[-1] > 20.0 and np.isin([2.0, 12.0, 20.0], t).all()
    motion = SpeedTable("time", (2.0, 12.0, 20.0), (10.0, 30.0, 0.0)).motion(2.0, +1)
    np.testing.assert_allclose(y, KMH * motion.speed(t), rtol=0, atol=1e-9)
    np.testing.assert_allclose(y, KMH * np.interp(t, [2.0, 12.0, 20.0], [10.0, 30.0, 0.0]), atol=1e-9)
    np.testing.assert_allclose(widget.points_curve.getData()[1], [36.0, 108.0, 0.0])


def test_the_position_plot_is_the_solvers_speed_against_s(editor):
    """By position 30 m/s at s = 10 m braking to 0 at s = 100 m: constant deceleration, so
    v(s) = 30·√((100 − s)/90) m/s (v at 55 m is 30/√2 m/s) — the curve against s, in km/h."""
    controller, widget = editor
    with_profile(controller, widget, "position", [[10.0, 30.0], [100.0, 0.0]])
    s, y = curve(widget.speed_curve)
    assert s[0] == 10.0 and s[-1] == pytest.approx(100.0)
    np.testing.assert_allclose(y / KMH, 30.0 * np.sqrt(np.clip((100.0 - s) / 90.0, 0.0, None)), rtol=0, atol=1e-9)
    assert np.interp(55.0, s, y) / KMH == pytest.approx(30.0 / math.sqrt(2.0), rel=1e-4)
    assert headers(widget)[0] == "s [m]"


def test_a_position_profile_that_stops_marks_only_the_points_reached(editor):
    """At rest at s = 50 m and at 60 m, the train stays at 50 m for good: the points at 60 and 80 m
    are not marked and the curve ends at 50 m (the solver's motion is cut there)."""
    controller, widget = editor
    with_profile(controller, widget, "position", [[0.0, 20.0], [50.0, 0.0], [60.0, 0.0], [80.0, 10.0]])
    s, y = curve(widget.speed_curve)
    assert s.max() == pytest.approx(50.0) and y[-1] == 0.0
    np.testing.assert_allclose(widget.points_curve.getData()[0], [0.0, 50.0])


def test_csv_import_replaces_the_points_in_ms_as_one_undo_step(editor, tmp_path):
    """A file's v is in m/s (as in the project file): imported as it is, one undo step."""
    controller, widget = editor
    rid = with_profile(controller, widget, "time", [[0.0, 10.0]])
    before = controller.undo_stack.count()
    path = tmp_path / "v.csv"
    path.write_text("t [s];v [m/s]\n0;0\n30;50\n", encoding="utf-8")
    assert widget.import_csv(path)
    assert points(controller, rid) == [[0.0, 0.0], [30.0, 50.0]]
    assert controller.undo_stack.count() == before + 1
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0\n1\n", encoding="utf-8")
    got = []
    controller.message.connect(got.append)
    assert not widget.import_csv(bad)
    assert "line 2" in got[0] and "t, v in s, m/s" in got[0]


def test_a_point_at_rest_between_moving_ones_is_passed_through(editor):
    """v = 0 at s = 50 m between 20 m/s at 0 m and 10 m/s at 80 m: the train brakes to rest and
    accelerates again at once (v² linear in s on both sides), as the solver moves it."""
    controller, widget = editor
    with_profile(controller, widget, "position", [[0.0, 20.0], [50.0, 0.0], [80.0, 10.0]])
    s, y = curve(widget.speed_curve)
    assert s.max() > 80.0
    v = y / KMH
    before, after = s <= 50.0, (s >= 50.0) & (s <= 80.0)
    np.testing.assert_allclose(v[before], 20.0 * np.sqrt((50.0 - s[before]) / 50.0), atol=1e-9)
    np.testing.assert_allclose(v[after], 10.0 * np.sqrt((s[after] - 50.0) / 30.0), atol=1e-6)
    assert widget.points_curve.getData()[0].size == 3


def test_csv_import_without_a_profile_adds_one_by_time(editor, tmp_path):
    """With no speed profile in the project, an import adds a valid one by time holding the file's points."""
    controller, widget = editor
    path = tmp_path / "v.txt"
    path.write_text("0 10\n5 20\n", encoding="utf-8")
    assert widget.import_csv(path)
    rid = widget.current_id()
    assert controller.project.find("speed_profiles", rid) == {"id": rid, "by": "time", "points": [[0.0, 10.0], [5.0, 20.0]]}
    assert controller.problems_of("speed_profiles", rid) == {}


def test_the_editor_follows_the_shared_selection_and_edits_from_elsewhere(editor):
    """Selecting a profile elsewhere shows it; an edit of its points elsewhere redraws the plot."""
    controller, widget = editor
    first = with_profile(controller, widget, "time", [[0.0, 10.0]], rid="A")
    with_profile(controller, widget, "time", [[0.0, 20.0]], rid="B")
    controller.select("speed_profiles", [first])
    assert widget.current_id() == first
    assert controller.push(SetCell("speed_profiles", first, ("points", 0, 1), 5.0))
    assert curve(widget.speed_curve)[1] == pytest.approx(18.0)


def test_the_tab_is_in_the_main_window_after_irregularities(qtbot, settings, tmp_path):
    """The main window has a "Speed profiles" tab, right after "Irregularities", holding this editor."""
    from ui.main_window import MainWindow

    w = MainWindow(settings, tmp_path / "recovery", autosave_ms=3_600_000)
    qtbot.addWidget(w)
    editor = w.editors["speed_profiles"]
    assert isinstance(editor, SpeedProfileEditor)
    index = w.centre.indexOf(editor)
    assert w.centre.tabText(index) == "Speed profiles"
    assert w.centre.tabText(index - 1) == "Irregularities"
    w.show_table("speed_profiles")
    assert w.centre.currentWidget() is editor
    w.close()
