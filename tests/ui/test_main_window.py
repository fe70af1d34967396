"""The main window (ui.main_window): files, modified marker, docks and layout, selection sync,
autosave recovery, and the issue's acceptance scenario end to end.

References: the files written (read back with projects.fileio, independent of the GUI), the
document's rows, and projects.validation for validity.
"""
from __future__ import annotations

import json

import numpy as np
import pytest
from PySide6.QtWidgets import QScrollArea

from projects.commands import InsertRows, SetCell
from projects.examples import example_path, list_examples
from projects.fileio import load_project, save_project
from projects.validation import validate
from ui.main_window import MainWindow
from ui.results_view import STACKED_PLOT_MIN_HEIGHT


class Answers:
    """Scripted answers to the window's questions (no modal dialogs in tests)."""

    def __init__(self, save_changes="cancel", recover=True, open_path=None, save_path=None, large_run=True):
        self.answers = dict(save_changes=save_changes, recover=recover, open_path=open_path, save_path=save_path,
                            large_run=large_run)
        self.asked: list[str] = []

    def __getattr__(self, name):
        if name not in self.answers:
            raise AttributeError(name)

        def answer(*_):
            self.asked.append(name)
            return self.answers[name]

        return answer


@pytest.fixture
def window(qtbot, settings, tmp_path):
    made = []

    def make(example: str | None = "paper-two-span", **answers):
        w = MainWindow(settings, tmp_path / "recovery", autosave_ms=3_600_000)
        qtbot.addWidget(w)
        w.ask = Answers(**answers)
        if example:
            assert w.open_example(example)
        made.append(w)
        return w

    yield make
    for w in made:
        w.close_discarding()


@pytest.mark.parametrize("name", list_examples())
def test_each_bundled_example_opens_with_every_table_in_its_sheet(window, name):
    w = window(name)
    project = w.controller.project
    for table, view in w.sheets.items():
        assert view.model().rowCount() == len(project.table(table)), table
    assert w.model_view.members_item is not None
    assert not w.controller.is_modified and w.controller.path == example_path(name)
    assert w.windowTitle().startswith(f"{name}.vtsi.json[*]")


def test_docks_have_stable_object_names(window):
    w = window()
    assert set(w.docks) == {"projectTreeDock", "propertiesDock", "spreadsheetsDock", "logDock"}
    assert all(w.docks[name].objectName() == name for name in w.docks)


def test_modified_marker_follows_the_undo_stack(window):
    w = window()
    assert not w.isWindowModified()
    w.controller.push(SetCell("joints", "J1", "z", -0.1))
    assert w.isWindowModified()
    assert "Set z of joint 'J1'" in w.actions["undo"].text()
    w.controller.undo_stack.undo()
    assert not w.isWindowModified()


def test_ctrl_y_and_ctrl_shift_z_redo_an_undone_edit(window, qtbot):
    """Edit → Redo answers Ctrl+Y (as the README says) and the platform's own redo keys
    (Ctrl+Shift+Z on Linux): each, pressed in the window, redoes an undone edit."""
    from PySide6.QtGui import QKeySequence
    from PySide6.QtWidgets import QApplication

    w = window()
    redo = w.actions["redo"]
    assert {QKeySequence("Ctrl+Y"), QKeySequence("Ctrl+Shift+Z")} <= set(redo.shortcuts())
    w.show()
    w.activateWindow()
    qtbot.waitUntil(lambda: QApplication.activeWindow() is w, timeout=2000)
    for keys in ("Ctrl+Y", "Ctrl+Shift+Z"):
        w.controller.push(SetCell("joints", "J1", "z", -0.1))
        w.controller.undo_stack.undo()
        assert w.controller.project.find("joints", "J1")["z"] != -0.1
        combo = QKeySequence(keys)[0]
        qtbot.keyClick(QApplication.focusWidget() or w, combo.key(), combo.keyboardModifiers())
        assert w.controller.project.find("joints", "J1")["z"] == -0.1, keys
        w.controller.undo_stack.undo()


def test_the_toolbar_undo_reads_undo_and_names_the_edit_in_its_tooltip(window):
    """The toolbar's Undo and Redo read "Undo" / "Redo" whatever the edit (a long label cannot widen
    the toolbar, issue 13 item 9); the edit's label — entity, id and field, "Set z of joint 'J1'" —
    is the tooltip; they are enabled as Edit → Undo / Redo are, and trigger them."""
    from PySide6.QtWidgets import QToolBar

    w = window()
    toolbar = w.findChild(QToolBar, "mainToolBar")
    undo = next(a for a in toolbar.actions() if a.text() == "Undo")
    redo = next(a for a in toolbar.actions() if a.text() == "Redo")
    assert not undo.isEnabled() and not redo.isEnabled()
    w.controller.push(SetCell("joints", "J1", "z", -0.1))
    assert undo.isEnabled() and undo.text() == "Undo" and "Set z of joint 'J1'" in undo.toolTip()
    undo.trigger()
    assert w.controller.project.find("joints", "J1")["z"] != -0.1 and redo.isEnabled() and not undo.isEnabled()
    redo.trigger()
    assert w.controller.project.find("joints", "J1")["z"] == -0.1


def test_save_reopen_compare(window, tmp_path):
    w = window(save_path=str(tmp_path / "bridge.vtsi.json"))
    w.controller.push(SetCell("sections", "box", "A", 20.0))
    assert w.save()  # a bundled example: Save asks for a new name
    assert w.ask.asked == ["save_path"]
    assert not w.controller.is_modified and w.controller.path == tmp_path / "bridge.vtsi.json"
    saved = json.loads((tmp_path / "bridge.vtsi.json").read_text(encoding="utf-8"))
    assert saved == w.controller.project.data
    w2 = window(None)
    assert w2.open_path(tmp_path / "bridge.vtsi.json")
    assert w2.controller.project.data == w.controller.project.data
    assert str((tmp_path / "bridge.vtsi.json").resolve()) in w2.recent_files()


def test_close_with_changes_asks_and_cancel_keeps_the_window(window):
    w = window(save_changes="cancel")
    w.controller.push(SetCell("joints", "J1", "z", -0.1))
    assert not w.close()
    assert w.ask.asked == ["save_changes"] and w.controller.is_modified


def test_new_with_changes_discarded(window):
    w = window(save_changes="discard")
    w.controller.push(SetCell("joints", "J1", "z", -0.1))
    assert w.new_project()
    assert w.controller.project.table("joints") == [] and not w.controller.is_modified


def test_a_file_that_does_not_load_is_a_message_and_keeps_the_document(window, tmp_path):
    w = window()
    bad = tmp_path / "bad.vtsi.json"
    bad.write_text("{not json", encoding="utf-8")
    before = w.controller.project.data
    assert not w.open_path(bad)
    assert w.controller.project.data is before
    assert "bad.vtsi.json" in w.status_text.toolTip()


def test_layout_is_saved_and_restored(window, settings):
    w = window()
    w.docks["propertiesDock"].hide()
    w.save_layout()
    w2 = window()
    assert w2.docks["propertiesDock"].isHidden()


def test_autosave_is_offered_back_after_a_crash(window, tmp_path):
    """A session edits and autosaves, then dies (no close): opening the project offers the copy."""
    project_file = tmp_path / "p.vtsi.json"
    save_project(load_project(example_path("ss-beam-moving-force")), project_file)
    w = window(None)
    w.open_path(project_file)
    w.controller.push(SetCell("joints", "J1", "z", 0.5))
    assert w.autosaver.autosave() is not None
    w.autosaver.timer.stop()
    w.autosaver.discard = lambda: None  # the crash: nothing is cleaned up
    w2 = window(None, recover=True)
    assert w2.open_path(project_file)
    assert w2.ask.asked == ["recover"]
    assert w2.controller.project.find("joints", "J1")["z"] == 0.5
    assert w2.controller.is_modified  # the recovered copy is not saved yet
    assert load_project(project_file).find("joints", "J1")["z"] == 0.0  # the user's file is untouched


def test_selection_is_shared_between_model_view_sheet_and_tree(window):
    w = window()
    x, y = w.model_view.to_view(np.array([[9.5, 0.0, 0.0]]))[0]  # the middle of M10 (J9 at x = 9 m, J10 at 10 m)
    w.model_view.pick_at(x, y, tolerance=0.2)  # m: the joints are 0.5 m away
    assert w.controller.selection == ("members", ["M10"])
    sheet = w.sheets["members"]
    assert sheet.selected_rows() == [9]
    assert w.sheet_tabs.currentWidget() is sheet
    sheet.select_rows([4])
    assert w.controller.selection == ("members", ["M5"])
    assert w.properties.title.text() == "Member M5"


def test_refused_edit_shows_in_the_status_bar_without_a_dialog(window):
    w = window()
    model = w.sheets["joints"].model()
    assert not model.setData(model.index(0, 1), "twelve")
    assert "not a number" in w.status_text.text()


def test_screenshot_writes_a_png(window, tmp_path):
    w = window()
    path = w.screenshot(tmp_path / "shot.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_acceptance_track_ice3_fra5_save_reopen(window, tmp_path):
    """Issue 4's 'done means': open the paper example, build a new track by picking members, swap
    the car for the ICE3 coach, generate an FRA class 5 irregularity, point the analysis at them,
    save and reopen; the reopened file validates and holds every change."""
    target = tmp_path / "paper-ice3.vtsi.json"
    w = window(save_path=str(target))
    view = w.model_view
    view.set_draw_track(True)
    for m in [f"M{k}" for k in range(1, 151)]:  # the first span, picked member by member
        assert view.pick_member(m)
    track = view.finish_track()
    assert w.controller.project.find("tracks", track)["members"] == [f"M{k}" for k in range(1, 151)]

    vehicles = w.editors["vehicles"]
    ice3 = vehicles.add_from_library("ICE 3 coach", train_id="two paper cars")
    cars = w.controller.project.find("trains", "two paper cars")["cars"]
    assert [c["vehicle"] for c in cars] == [ice3, ice3]

    irregularities = w.editors["irregularities"]
    irr = irregularities.generate("FRA", 5, 300.0, band=[1.0, 50.0], seed=7)

    analyses = w.editors["analyses"]
    analyses.set_analysis("200 km/h")
    analyses.choices["track"].choose(track)
    analyses.choices["irregularity"].choose(irr)
    row = w.controller.project.find("analyses", "200 km/h")
    assert row["track"] == track and row["irregularity"] == irr
    assert validate(w.controller.project) == []

    assert w.save() and target.is_file()
    w2 = window(None)
    assert w2.open_path(target)
    reopened = w2.controller.project
    assert reopened.data == w.controller.project.data
    assert reopened.find("irregularities", irr)["level"] == 5
    assert validate(reopened) == []
    assert np.isfinite(w2.model_view.to_view(np.zeros((1, 3)))).all()


def test_opening_a_sweep_case_shows_the_results_tab(window):
    w = window()
    assert w.centre.indexOf(w.sweep_view) >= 0
    w.sweep_view.caseOpened.emit("HSLM-A1", 60.0)
    assert w.centre.currentWidget() is w.results_view


def test_animation_moves_the_deck_and_the_train_in_the_model_view(window):
    """Scrubbing the results' time slider draws the deflected deck (joints + scale · u) and the
    wheels at their positions of that time (reference: ResultsView.frame_at, tested on its own)."""
    w = window("ss-beam-sprung-mass")
    assert w.run.run_blocking()
    rv = w.results_view
    t = float(rv.results.t[300])
    rv.set_time(t)
    u, wheels = rv.frame_at(t, wheel_scale=rv.deformation_scale())
    xyz = np.array([[j["x"], j["y"], j["z"]] for j in w.controller.project.table("joints")])
    drawn = w.model_view.deformed_item.getData()
    expected = w.model_view.to_view(xyz + rv.deformation_scale() * u)
    assert drawn[0] is not None and np.isin(np.round(drawn[1], 9), np.round(expected[:, 1], 9)).all()
    np.testing.assert_allclose(w.model_view.wheels_item.getData()[0], w.model_view.to_view(wheels)[:, 0])


def test_an_untitled_projects_autosave_is_offered_at_start_up(window):
    w = window(None)
    assert w.controller.push(InsertRows("materials", None, [{"id": "steel", "E": 2.1e11}]))
    assert w.autosaver.autosave() is not None
    w.autosaver.timer.stop()
    w.autosaver.discard = lambda: None  # the crash
    w2 = window(None, recover=True)
    assert w2.offer_untitled_recovery()
    assert w2.controller.project.find("materials", "steel")["E"] == 2.1e11 and w2.controller.is_modified


def test_hidden_editors_refresh_when_shown(window, qtbot):
    """In a shown window an edit refreshes only the views on screen; an editor in another tab
    catches up when its tab is shown (reference: the wheel positions by hand, overhang 0 and
    bogie spacing s: 0, 2.5, s, s + 2.5 m for the paper car's 2.5 m wheelbase)."""
    w = window()
    w.show()
    qtbot.waitExposed(w)
    editor = w.editors["vehicles"]
    assert w.centre.currentWidget() is w.model_view
    before = list(editor.drawing.wheel_x())
    assert w.controller.push(SetCell("vehicles", "paper car", ("parameters", "bogie_spacing"), 15.0))
    assert list(editor.drawing.wheel_x()) == before  # not on screen: not redrawn yet
    w.centre.setCurrentWidget(editor)
    np.testing.assert_allclose(sorted(editor.drawing.wheel_x()), [0.0, 2.5, 15.0, 17.5])


def test_hidden_editors_wait_only_for_changes_they_show(window, qtbot):
    """The vehicle editor shows vehicles and trains: a joint edit neither refreshes it nor marks it for
    a refresh; a vehicle edit while hidden is caught up once, when its tab is shown (wheels by hand,
    as above: 0, 2.5, s, s + 2.5 m)."""
    w = window()
    w.show()
    qtbot.waitExposed(w)
    editor = w.editors["vehicles"]
    refreshed = []
    real = editor.refresh
    editor.refresh = lambda: (refreshed.append(True), real())
    assert w.controller.push(SetCell("joints", "J1", "z", 0.5))
    assert not refreshed and not editor._refresh_pending
    assert w.controller.push(SetCell("vehicles", "paper car", ("parameters", "bogie_spacing"), 15.0))
    assert w.controller.push(SetCell("joints", "J1", "z", 0.25))
    assert not refreshed and editor._refresh_pending
    w.centre.setCurrentWidget(editor)
    assert refreshed == [True]
    np.testing.assert_allclose(sorted(editor.drawing.wheel_x()), [0.0, 2.5, 15.0, 17.5])
    assert w.controller.push(SetCell("joints", "J1", "z", 0.0))  # on screen, but not shown by it
    assert refreshed == [True]


def test_the_tree_follows_renames_and_problem_markers(window):
    w = window()
    joints, members = w.tree._tables["joints"], w.tree._tables["members"]
    first = joints.child(0)
    assert w.controller.push(SetCell("joints", "J0", "z", 0.5))
    assert joints.child(0) is first and members.text(0) == "Members (300)"
    assert w.controller.push(SetCell("joints", "J0", "id", "start"))  # member M1 loses its joint i
    assert joints.child(0).text(0) == "start"
    assert joints.text(0) == "Joints (301)" and members.text(0) == "Members (300)  ⚠"
    w.controller.undo_stack.undo()
    assert joints.child(0).text(0) == "J0" and members.text(0) == "Members (300)"


def test_a_sweep_edit_keeps_the_run_current_and_save_as_keeps_its_results(window, tmp_path):
    """Issue 13 item 4: a bundled example's run is in memory only; changing its sweep's speeds does
    not make the single run stale (Project.run_hash leaves the sweep out), and Save As writes the
    results beside the new project file, where reopening finds them current."""
    from projects.results_io import load_results, results_path_for

    target = tmp_path / "beam.vtsi.json"
    w = window("ss-beam-moving-force", save_path=str(target))
    assert w.run.run_blocking() and w.run.unsaved_results
    row = w.controller.project.table("analyses")[0]
    w.controller.push(SetCell("analyses", row["id"], ("sweep", "speeds"), [30.0, 40.0]))
    assert not w.run.stale
    assert w.save()
    saved = load_results(results_path_for(target))
    assert not saved.is_stale(load_project(target)) and not w.run.unsaved_results


def test_new_asks_before_discarding_results_kept_in_memory_only(window):
    """Issue 13 item 4: an unmodified bundled example with the results of a run in memory: File →
    New asks (save_changes, naming the results); "cancel" keeps document and results."""
    w = window("ss-beam-sprung-mass", save_changes="cancel")
    assert w.run.run_blocking() and not w.controller.is_modified and w.run.unsaved_results
    assert not w.new_project()
    assert w.ask.asked == ["save_changes"] and w.run.current_results is not None
    w.ask.answers["save_changes"] = "discard"
    assert w.new_project() and w.run.current_results is None


def test_a_real_model_change_leaves_stale_results_unsaved_with_a_warning(window, tmp_path):
    """A change the run depends on (a joint moved) makes the in-memory results stale: Save As does
    not write them beside the project, and the log says why."""
    from ui.log_panel import LogPanel

    from projects.results_io import results_path_for

    target = tmp_path / "beam.vtsi.json"
    w = window("ss-beam-moving-force", save_path=str(target))
    assert w.run.run_blocking()
    w.run.log = LogPanel()
    w.run.attach_log(w.run.log)
    w.controller.push(SetCell("joints", "J1", "z", 0.01))
    assert w.run.stale and w.save()
    assert not results_path_for(target).exists()
    assert "were not saved with the project" in w.run.log.toPlainText()


def test_the_help_menu_shows_the_guide_the_shortcuts_and_the_versions(window):
    """Issue 13 item 2 (no Help menu): Help shows the README as the user guide (F1), the project
    format, the keyboard shortcuts of the window's actions and About with the versions."""
    from importlib.metadata import version

    w = window()
    titles = [a.text() for a in w.menuBar().actions()]
    assert "&Help" in titles
    help_menu = next(a.menu() for a in w.menuBar().actions() if a.text() == "&Help")
    entries = [a.text() for a in help_menu.actions() if a.text()]
    assert entries[:2] == ["User guide", "Project file format"] and "&About vtsi" in entries
    guide = next(a for a in help_menu.actions() if a.text() == "User guide")
    guide.trigger()
    dialog = w._help["User guide"]
    assert "Quick start" in dialog.browser.toPlainText() and dialog.isVisible()
    next(a for a in help_menu.actions() if a.text() == "&Keyboard shortcuts").trigger()
    shortcuts = w._help["Keyboard shortcuts"].browser.toPlainText()
    assert "Run" in shortcuts and "F5" in shortcuts and "Ctrl+S" in shortcuts
    next(a for a in help_menu.actions() if a.text() == "&About vtsi").trigger()
    assert version("numpy") in w._help["About vtsi"].browser.toPlainText()
    for dialog in w._help.values():
        dialog.close()


def test_stacked_plots_keep_a_readable_height_and_scroll(window, qtbot):
    """Issue 13 item 7: at the default size (1600×1000) each of the three plots of the Bridge joint
    tab (the output joint's u, v, a) is at least STACKED_PLOT_MIN_HEIGHT high; the tab scrolls to
    the ones below instead of squeezing them."""
    w = window()
    w.resize(1600, 1000)
    w.show()
    qtbot.waitExposed(w)
    assert w.run.run_blocking()
    rv = w.results_view
    rv.tabs.setCurrentIndex([rv.tabs.tabText(i) for i in range(rv.tabs.count())].index("Bridge joint"))
    qtbot.wait(1)  # the layout of the shown tab
    panels = [rv.panel(f"joint_{q}") for q in "uva"]
    heights = [p.height() for p in panels]
    assert all(h >= STACKED_PLOT_MIN_HEIGHT for h in heights), heights
    scroll = rv.tabs.currentWidget().findChild(QScrollArea, "stackedPlots")
    assert panels[-1].isVisibleTo(scroll.widget())
    if sum(heights) > scroll.viewport().height():
        assert scroll.verticalScrollBar().maximum() > 0
