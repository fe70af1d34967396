"""The irregularity editor: points spreadsheet edits and undo, CSV import, the live plot and PSD generation.

References: the plotted profile is compared with a :class:`solver.irregularity.Irregularity` (or
``generate_profile``) built here, independently of the editor, from the row's values — the solver is
the reference for the editor's wiring (it is verified against analytic references in tests/solver).
The plot shows r in mm (stored in m).
"""
from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QPushButton

from projects.commands import SetCell
from projects.validation import validate
from solver.irregularity import Irregularity, generate_profile, psd
from ui.irregularity_editor import R_SCALE, IrregularityEditor, read_points_csv
from ui.table_model import INVALID_BRUSH

BUMPS = "paper bumps"


@pytest.fixture
def paper(controller_for, qtbot):
    controller = controller_for("paper-two-span")
    editor = IrregularityEditor(controller)
    qtbot.addWidget(editor)
    editor.set_irregularity(BUMPS)
    return controller, editor


def points(controller, rid=BUMPS):
    return controller.project.find("irregularities", rid)["points"]


def messages(controller) -> list[str]:
    got: list[str] = []
    controller.message.connect(got.append)
    return got


def reference(row) -> Irregularity:
    pts = np.asarray(row["points"], dtype=float)
    return Irregularity.from_points(pts[:, 0], pts[:, 1], row.get("interpolation", "cubic"))


def curve(item):
    """The complete data of a plotted curve (before the plot's downsampling); empty if not shown."""
    if item is None:
        return np.empty(0), np.empty(0)
    x, y = item.getOriginalDataset()
    return np.asarray(x), np.asarray(y)


# ---- the points spreadsheet --------------------------------------------------------------------

def test_points_show_r_in_mm_and_an_edit_is_one_undo_step(paper):
    controller, editor = paper
    model = editor.points_model
    assert model.rowCount() == len(points(controller))
    assert [model.headerData(c, Qt.Horizontal) for c in (0, 1)] == ["s [m]", "r [mm]"]
    k = 3
    before = list(points(controller)[k])
    assert model.setData(model.index(k, 1), "2.5")
    assert points(controller)[k] == [before[0], pytest.approx(0.0025)]
    assert model.data(model.index(k, 1)) == "2.5"
    assert controller.undo_stack.count() == 1
    controller.undo_stack.undo()
    assert points(controller)[k] == before
    controller.undo_stack.redo()
    assert points(controller)[k][1] == pytest.approx(0.0025)


def test_pasting_a_block_past_the_end_is_one_undo_step(paper):
    controller, editor = paper
    model, view = editor.points_model, editor.points_view
    original = [list(p) for p in points(controller)]
    n = len(original)
    last = original[-1][0]
    view.setCurrentIndex(model.index(n - 1, 0))
    block = "\n".join(f"{last + k}\t{k}" for k in range(3))  # rows n-1, n, n+1; r in mm
    assert view.paste_text(block)
    assert controller.undo_stack.count() == 1
    assert model.rowCount() == n + 2
    assert points(controller)[-2:] == [[last + 1, pytest.approx(0.001)], [last + 2, pytest.approx(0.002)]]
    controller.undo_stack.undo()
    assert points(controller) == original
    assert model.rowCount() == n


def test_insert_and_delete_points_are_one_undo_step_each(paper):
    controller, editor = paper
    original = [list(p) for p in points(controller)]
    assert editor.points_model.insert_rows(1, 1)
    assert points(controller)[1] == [pytest.approx(0.5 * (original[0][0] + original[1][0])), 0.0]
    assert len(points(controller)) == len(original) + 1
    editor.points_view.select_rows([0, 1, 2])
    assert editor.points_view.delete_selected()
    assert points(controller) == original[2:]
    assert controller.undo_stack.count() == 2
    controller.undo_stack.undo()
    controller.undo_stack.undo()
    assert points(controller) == original


def test_consecutive_whole_list_edits_do_not_merge(paper):
    controller, editor = paper
    original = [list(p) for p in points(controller)]
    editor.points_model.insert_rows(0, 1)
    editor.points_model.insert_rows(0, 1)
    controller.undo_stack.undo()
    assert len(points(controller)) == len(original) + 1


def test_a_point_out_of_order_is_tinted_with_the_validators_message(paper):
    controller, editor = paper
    model = editor.points_model
    assert model.setData(model.index(5, 0), "0.1")  # s of point 6 below point 5's
    message = controller.problems_of("irregularities", BUMPS)["points"]
    assert "point 6" in message
    assert model.data(model.index(5, 0), Qt.BackgroundRole) == INVALID_BRUSH
    assert "point 6" in model.data(model.index(5, 1), Qt.ToolTipRole)
    assert model.data(model.index(4, 0), Qt.BackgroundRole) != INVALID_BRUSH
    assert "point 6" in editor.problems_label.text()


# ---- CSV import --------------------------------------------------------------------------------

@pytest.mark.parametrize("separator, header", [(",", "s,r\n"), (";", "s [m];r [m]\n"), ("\t", "")])
def test_csv_import_replaces_the_points_as_one_undo_step(paper, tmp_path, separator, header):
    controller, editor = paper
    original = [list(p) for p in points(controller)]
    rows = [(0.0, 0.0), (1.5, 0.002), (3.0, -0.001), (4.5, 0.0)]
    path = tmp_path / "profile.csv"
    path.write_text(header + "\n".join(f"{s}{separator}{r}" for s, r in rows) + "\n\n", encoding="utf-8")
    assert editor.import_csv(path)
    assert points(controller) == [list(p) for p in rows]
    assert controller.undo_stack.count() == 1
    controller.undo_stack.undo()
    assert points(controller) == original


def test_csv_with_a_bad_line_changes_nothing_and_names_the_line(paper, tmp_path):
    controller, editor = paper
    got = messages(controller)
    before = controller.project.content_hash()
    path = tmp_path / "bad.csv"
    path.write_text("s,r\n0,0\n1,0.001\n2,abc\n3,0\n4\n", encoding="utf-8")
    assert not editor.import_csv(path)
    assert controller.project.content_hash() == before
    assert controller.undo_stack.count() == 0
    assert len(got) == 1 and "line 4" in got[0] and "abc" in got[0] and "line 6" in got[0]
    assert "bad.csv" in got[0]


def test_csv_reader_takes_a_header_only_on_the_first_line(tmp_path):
    path = tmp_path / "p.txt"
    path.write_text("0 0\ns r\n1 0\n", encoding="utf-8")
    with pytest.raises(ValueError, match="line 2"):
        read_points_csv(path)


def test_csv_import_without_a_points_row_adds_one(controller_for, qtbot, tmp_path):
    controller = controller_for("ss-beam-sprung-mass")  # no irregularities
    editor = IrregularityEditor(controller)
    qtbot.addWidget(editor)
    assert editor.current_id() is None
    path = tmp_path / "p.csv"
    path.write_text("0,0\n1,0.001\n2,0\n", encoding="utf-8")
    assert editor.import_csv(path)
    rid = editor.current_id()
    assert points(controller, rid) == [[0.0, 0.0], [1.0, 0.001], [2.0, 0.0]]
    assert controller.problems_of("irregularities", rid) == {}


# ---- the plot ----------------------------------------------------------------------------------

@pytest.mark.parametrize("interpolation", ["cubic", "linear"])
def test_plot_is_the_solver_profile_evaluated_at_the_plotted_s(paper, interpolation):
    controller, editor = paper
    editor.interpolation.choose(interpolation)
    row = controller.project.find("irregularities", BUMPS)
    assert row["interpolation"] == interpolation
    x, y = curve(editor.profile_curve)
    assert x.size >= 10 * (len(row["points"]) - 1)
    assert x[0] < row["points"][0][0] and x[-1] > row["points"][-1][0]  # shows the held ends
    np.testing.assert_allclose(y, R_SCALE * reference(row)(x), rtol=0, atol=1e-12)


def test_switching_interpolation_changes_the_curve_between_knots(paper):
    controller, editor = paper
    s, r = np.array([0.0, 10.0, 20.0, 30.0, 40.0]), np.array([0.0, 0.0, 0.01, 0.0, 0.0])
    assert editor.points_curve is None  # 601 points: no markers over the curve
    controller.push(SetCell("irregularities", BUMPS, "points", np.column_stack([s, r]).tolist()))
    np.testing.assert_array_equal(editor.points_curve.getData()[0], s)
    x, cubic = curve(editor.profile_curve)
    editor.interpolation.choose("linear")
    x2, linear = curve(editor.profile_curve)
    np.testing.assert_array_equal(x, x2)
    np.testing.assert_allclose(linear, R_SCALE * np.interp(x, s, r), atol=1e-12)
    between = (x > 10.0) & (x < 20.0)
    assert np.max(np.abs(cubic - linear)[between]) > 0.5  # mm: the spline bulges between the knots
    knots = np.isin(x, s)
    assert knots.sum() == s.size  # the grid has the knots: both curves pass through the points there
    np.testing.assert_allclose(cubic[knots], linear[knots], atol=1e-12)
    controller.undo_stack.undo()
    np.testing.assert_allclose(curve(editor.profile_curve)[1], cubic)


def test_plot_follows_a_cell_edit(paper):
    controller, editor = paper
    model = editor.points_model
    model.setData(model.index(300, 1), "7")
    x, y = curve(editor.profile_curve)
    np.testing.assert_allclose(y, R_SCALE * reference(controller.project.find("irregularities", BUMPS))(x),
                               atol=1e-12)
    assert y.max() >= 7.0 - 1e-9


# ---- generation from a PSD ---------------------------------------------------------------------

FRA5 = {"family": "FRA", "level": 5, "length": 300.0, "seed": 7, "taper": 0.0}


def test_preview_draws_the_panel_profile_and_leaves_the_document_alone(paper):
    controller, editor = paper
    before = controller.project.content_hash()
    editor.generator.show_row(FRA5)
    assert editor.preview()
    assert controller.project.content_hash() == before
    assert controller.undo_stack.count() == 0
    x, y = curve(editor.preview_curve)
    expected = generate_profile(psd("FRA", 5), 300.0, seed=7)
    np.testing.assert_allclose(y, R_SCALE * expected(x), atol=1e-12)
    assert editor.preview_curve.opts["pen"].style() == Qt.DashLine


@pytest.mark.parametrize("as_points", [False, True])
def test_accepting_fra5_gives_a_valid_row_with_the_solver_profile(paper, as_points):
    controller, editor = paper
    rid = editor.generate("FRA", 5, 300.0, None, 7, as_points=as_points)
    assert rid is not None and editor.current_id() == rid
    row = controller.project.find("irregularities", rid)
    assert row["kind"] == ("points" if as_points else "psd")
    assert not [p for p in validate(controller.project) if p.id == rid]
    expected = generate_profile(psd("FRA", 5), 300.0, seed=7)
    if as_points:
        np.testing.assert_array_equal(np.asarray(row["points"]), expected.points)
    else:
        assert {k: row[k] for k in FRA5} == FRA5
    x, y = curve(editor.profile_curve)
    np.testing.assert_allclose(y, R_SCALE * expected(x), atol=1e-12)
    assert curve(editor.preview_curve)[0].size == 0
    controller.undo_stack.undo()
    assert controller.project.find("irregularities", rid) is None
    assert editor.current_id() == BUMPS


def test_the_panel_buttons_add_what_the_panel_says(paper):
    controller, editor = paper
    editor.generator.show_row({"family": "German", "level": "high", "length": 50.0, "band": [2.0, 40.0],
                               "seed": 3, "taper": 5.0})
    button = next(b for b in editor.findChildren(QPushButton) if b.text() == "Add as PSD")
    button.click()
    row = controller.project.find("irregularities", editor.current_id())
    assert {k: row[k] for k in ("family", "level", "length", "band", "seed", "taper")} == {
        "family": "German", "level": "high", "length": 50.0, "band": [2.0, 40.0], "seed": 3, "taper": 5.0}


def test_a_bad_panel_value_is_a_message_and_adds_nothing(paper):
    controller, editor = paper
    got = messages(controller)
    editor.generator.length.setText("long")
    assert not editor.preview()
    assert editor.generate("FRA", 9, 300.0, None, 7) is None
    assert controller.undo_stack.count() == 0
    assert "Length" in got[0] and "class 9" in got[1]


def test_a_psd_row_shows_its_fields_and_edits_regenerate_the_plot(controller_for, qtbot):
    controller = controller_for("viaduct-3d")
    editor = IrregularityEditor(controller)
    qtbot.addWidget(editor)
    rid = editor.current_id()
    form = editor.psd_form
    assert editor.pages.currentIndex() == 2
    assert (form.family.value(), form.level.value(), form.length.text(), form.seed.text(), form.taper.text()) == (
        "FRA", 5, "104", "1", "5")
    form.seed.setText("3")
    form.seed.editingFinished.emit()
    assert controller.project.find("irregularities", rid)["seed"] == 3
    x, y = curve(editor.profile_curve)
    np.testing.assert_allclose(y, R_SCALE * generate_profile(psd("FRA", 5), 104.0, seed=3, taper=5.0)(x),
                               atol=1e-12)
    form.family.choose("German")  # the level follows, in the same undo step
    row = controller.project.find("irregularities", rid)
    assert (row["family"], row["level"]) == ("German", "low")
    controller.undo_stack.undo()
    row = controller.project.find("irregularities", rid)
    assert (row["family"], row["level"], row["seed"]) == ("FRA", 5, 3)


def test_a_psd_field_out_of_range_is_stored_and_flagged_inline(controller_for, qtbot):
    controller = controller_for("viaduct-3d")
    editor = IrregularityEditor(controller)
    qtbot.addWidget(editor)
    editor.psd_form.taper.setText("60")  # more than half of 104 m
    editor.psd_form.taper.editingFinished.emit()
    line = editor.psd_form.form.messages["taper"]
    assert controller.project.find("irregularities", editor.current_id())["taper"] == 60
    assert not line.isHidden() and "half the length" in line.text()
    assert curve(editor.profile_curve)[0].size == 0


def test_the_editor_follows_the_shared_selection(paper):
    controller, editor = paper
    rid = editor.new_points()
    assert editor.current_id() == rid and editor.points_model.rowCount() == 3
    controller.select("irregularities", [BUMPS])
    assert editor.current_id() == BUMPS and editor.points_model.rowCount() == 601


def test_csv_reader_refuses_a_file_over_the_size_limit_before_reading(tmp_path, monkeypatch):
    """A points file larger than MAX_POINTS_FILE_BYTES (lowered to 100 B) is refused by its size,
    named, without being read."""
    import ui.irregularity_editor

    monkeypatch.setattr(ui.irregularity_editor, "MAX_POINTS_FILE_BYTES", 100)
    path = tmp_path / "big.csv"
    path.write_text("0, 0\n" * 50, encoding="utf-8")
    with pytest.raises(ValueError, match="big.csv: the file has 0.00025 MB"):
        read_points_csv(path)
