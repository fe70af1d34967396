"""Autosave to a recovery file (ui.autosave): written only after edits, removed on save,
found again for a project whose previous session did not end cleanly."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from projects.commands import SetCell
from projects.examples import example_path
from projects.fileio import load_project, save_project
from ui.autosave import Autosaver, find_recovery, recovery_path
from ui.document import DocumentController


def test_recovery_file_follows_edits_and_disappears_on_save(qapp, tmp_path, controller_for):
    project_file = tmp_path / "bridge.vtsi.json"
    save_project(controller_for().project, project_file)
    c = DocumentController(load_project(project_file), project_file)
    saver = Autosaver(c, tmp_path / "recovery", interval_ms=10_000)
    assert saver.autosave() is None  # nothing edited yet
    c.push(SetCell("joints", "J1", "z", -0.25))
    written = saver.autosave()
    assert written == recovery_path(tmp_path / "recovery", project_file)
    assert load_project(written).find("joints", "J1")["z"] == -0.25
    assert find_recovery(tmp_path / "recovery", project_file) == written
    c.save()
    assert not written.exists() and find_recovery(tmp_path / "recovery", project_file) is None
    saver.timer.stop()


def test_undo_back_to_the_saved_state_removes_the_recovery_file(qapp, tmp_path, controller_for):
    c = controller_for("ss-beam-moving-force")
    saver = Autosaver(c, tmp_path, interval_ms=10_000)
    c.push(SetCell("joints", "J1", "z", 1.0))
    path = saver.autosave()
    c.undo_stack.undo()
    assert not path.exists()
    saver.timer.stop()


def test_a_recovery_file_older_than_the_project_is_not_offered(tmp_path):
    project_file = tmp_path / "p.vtsi.json"
    project_file.write_text("{}")
    rec = recovery_path(tmp_path, project_file)
    rec.write_text("{}")
    os.utime(rec, (1, 1))
    assert find_recovery(tmp_path, project_file) is None


def test_timer_writes_the_recovery_file(qtbot, tmp_path, controller_for):
    c = controller_for("ss-beam-moving-force")
    saver = Autosaver(c, tmp_path, interval_ms=20)
    c.push(SetCell("joints", "J1", "z", 2.0))
    qtbot.waitUntil(saver.path.exists, timeout=2000)
    saver.timer.stop()


_EDIT_AND_WAIT = r"""
import os, sys, time
os.environ["QT_QPA_PLATFORM"] = "offscreen"
from pathlib import Path
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QApplication
from projects.commands import SetCell
from ui.autosave import recovery_path
from ui.main_window import MainWindow

project, recovery_dir, ini = map(Path, sys.argv[1:4])
app = QApplication([])
w = MainWindow(QSettings(str(ini), QSettings.IniFormat), recovery_dir, autosave_ms=50)
assert w.open_path(project, ask_first=False)
w.controller.push(SetCell("joints", "J1", "z", 2.5))
target = recovery_path(recovery_dir, project)
while not target.exists():
    app.processEvents()
    time.sleep(0.01)
print("autosaved", flush=True)
while True:  # keep running, edited and unsaved, until killed
    app.processEvents()
    time.sleep(0.05)
"""


def test_a_killed_session_is_offered_back_with_its_edit(qtbot, tmp_path, settings):
    """A real GUI process edits a saved project (joint J1 z → 2.5 m), autosaves, and is killed
    (SIGKILL: no clean-up runs). The next window opening the project offers the recovery file, and
    accepting it restores the edit; the project file itself is untouched (issue 14: the recovery
    tested with a killed process)."""
    from ui.main_window import MainWindow

    from .test_main_window import Answers

    project = tmp_path / "beam.vtsi.json"
    save_project(load_project(example_path("ss-beam-moving-force")), project)
    before = project.read_bytes()
    recovery_dir = tmp_path / "recovery"
    root = Path(__file__).resolve().parents[2]
    proc = subprocess.Popen([sys.executable, "-c", _EDIT_AND_WAIT, str(project), str(recovery_dir),
                             str(tmp_path / "child.ini")], stdout=subprocess.PIPE, text=True, cwd=root,
                            env={**os.environ, "PYTHONPATH": str(root)})
    try:
        assert proc.stdout.readline().strip() == "autosaved"
    finally:
        proc.kill()
        proc.wait(timeout=30)
    assert project.read_bytes() == before
    w = MainWindow(settings, recovery_dir, autosave_ms=3_600_000)
    qtbot.addWidget(w)
    w.ask = Answers(recover=True)
    assert w.open_path(project, ask_first=False)
    assert "recover" in w.ask.asked
    assert w.controller.project.find("joints", "J1")["z"] == 2.5
    w.controller.undo_stack.setClean()
    w.close()
