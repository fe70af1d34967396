"""New and Open leave nothing of the last document on screen (issue 13, item 5).

Each test opens an example, makes the state a user makes (a status-bar message, a selection, a
track-created note, a zoomed plot with data, a sweep's progress), then File → New: every widget is
blank or at its default; then opens another example: it shows that one only. What is checked is
what the user sees: the texts, choices and selections of the widgets, the curves and the ranges
of the plots.
"""
from __future__ import annotations

import pytest

from ui.main_window import MESSAGE_MS
from ui.model_view import EMPTY_RANGE

from .test_main_window import window  # noqa: F401 - the fixture

#: pyqtgraph's first range of a plot: what an empty plot shows.
FIRST_RANGE = [0.0, 1.0, 0.0, 1.0]


def _zoom(panel) -> None:
    """A user's zoom on a plot (autorange off, a range of the old data)."""
    panel.plot.vb.setRange(xRange=(5.0, 6.0), yRange=(-3.0, -2.0), padding=0.0)


def _shows_nothing(panel) -> bool:
    """No curve, and the first range: nothing of the last document's data, extent or zoom."""
    (x0, x1), (y0, y1) = panel.plot.vb.viewRange()
    return not panel.curves() and [x0, x1, y0, y1] == pytest.approx(FIRST_RANGE)


def test_new_and_open_leave_nothing_of_the_last_example(window):  # noqa: F811 - the fixture
    w = window("paper-two-span", save_changes="discard")
    c = w.controller
    # the state a user leaves behind
    c.message.emit("'abc' is not a number")
    assert "'abc' is not a number" in w.status_text.text()
    c.select("members", ["M1", "M2", "M3"])
    assert w.tree.selectedItems()
    assert w.model_view.track_from_selection() is not None
    assert "Created track" in w.model_view.status_label.text()
    analysis = w.editors["analyses"]
    assert analysis.choices["train"].currentText() == "two paper cars"
    assert analysis.refresh_hint() and analysis.preview.curves()
    _zoom(analysis.preview)
    irregularity = w.editors["irregularities"]
    assert irregularity.preview() and irregularity.preview_curve is not None
    _zoom(irregularity.plot)
    w.sweep_view.sweeper.progress.emit(3, 10)
    assert w.sweep_view.status.text().startswith("3 of 10 cases done")
    sweep_plot = next(iter(w.sweep_view.panels.values()))
    sweep_plot.add_curve("a train", [100.0, 200.0], [1.0, 2.0])  # as a sweep's results draw
    _zoom(sweep_plot)
    results_plot = w.results_view.panel("lambda")
    _zoom(results_plot)  # no results: an empty plot, zoomed

    assert w.new_project()
    assert w.status_text.text() == "" and w.status_text.toolTip() == ""
    assert not w.tree.selectedItems()
    assert w.model_view.status_label.text() == ""
    (x0, x1), _ = w.model_view.view_box.viewRange()
    assert x0 <= EMPTY_RANGE[0][0] and x1 >= EMPTY_RANGE[0][1] and x1 - x0 < 20.0  # not the 300 m bridge
    assert analysis.current_id() is None and not analysis.form.isEnabled()
    for key in ("train", "track", "irregularity"):
        assert analysis.choices[key].currentText() in ("", "none"), key
        offered = [analysis.choices[key].itemText(k) for k in range(analysis.choices[key].count())]
        assert "two paper cars" not in offered and "girder" not in offered
    assert all(edit.text() == "" for edit in analysis.edits.values())
    assert _shows_nothing(analysis.preview)
    assert irregularity.current_id() is None and irregularity.preview_curve is None
    assert _shows_nothing(irregularity.plot)
    assert w.sweep_view.status.text() == "" and w.sweep_view.bar.value() == w.sweep_view.bar.minimum() - 1
    assert _shows_nothing(sweep_plot)
    assert _shows_nothing(results_plot)
    assert w.sheets["members"].selected_rows() == []

    assert w.open_example("ss-beam-sprung-mass")
    assert analysis.choices["train"].currentText() == "one sprung mass"
    assert analysis.choices["irregularity"].currentText() == "none"
    assert irregularity.current_id() is None and irregularity.chooser.count() == 0
    (x0, x1), _ = w.model_view.view_box.viewRange()
    assert x0 < 0.0 and x1 > 25.0 and x1 - x0 <= 1.1 * 25.0 * (1 + 1e-9)  # the 25 m beam, framed
    assert "Joints (51)" in [w.tree.topLevelItem(k).text(0) for k in range(w.tree.topLevelItemCount())]


def test_new_clears_the_results_and_their_plots(window):  # noqa: F811 - the fixture
    w = window("ss-beam-sprung-mass", save_changes="discard")
    assert w.run.run_blocking()
    assert w.run_status.label.text().startswith("run finished")
    results = w.results_view
    assert results.panel("lambda").curves()
    _zoom(results.panel("lambda"))
    results.set_time(float(results.results.t[10]))

    assert w.new_project()
    assert results.results is None and w.run_status.label.text() == ""
    assert results.header.text().startswith("No results")
    for name in results.plots:
        panel = results.panel(name)
        assert _shows_nothing(panel) and not panel.cursor.isVisible(), name


def test_status_bar_messages_time_out(window):  # noqa: F811 - the fixture
    """A message stays MESSAGE_MS (10 s), then the status bar is empty; the log keeps it."""
    w = window()
    w.controller.message.emit("'abc' is not a number")
    assert w.status_timer.isActive() and w.status_timer.interval() == MESSAGE_MS == 10000
    w.status_timer.timeout.emit()  # the time is up
    assert w.status_text.text() == ""
    assert "'abc' is not a number" in w.log.toPlainText()


def test_the_editors_show_the_first_row_of_the_opened_example(window):  # noqa: F811 - the fixture
    """Open B after A: the train and vehicle editors show B's first rows, the Add-car vehicle is B's."""
    w = window("paper-two-span")
    assert w.open_example("viaduct-3d")
    project = w.controller.project
    trains, vehicles = w.editors["trains"], w.editors["vehicles"]
    assert trains.train_id == project.ids("trains")[0]
    assert trains.vehicle_to_add() == project.ids("vehicles")[0]
    assert vehicles.vehicle_id == project.ids("vehicles")[0]
