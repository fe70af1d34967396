"""Fixtures for the GUI tests (pytest-qt, offscreen).

Garbage is collected on the GUI thread only, as in the application (``gui_thread_gc``).
``controller_for(name)`` opens a bundled example in a :class:`ui.document.DocumentController`;
``settings`` is a QSettings in a temporary INI file, so tests never touch the user's settings;
``no_leaked_windows`` (autouse) fails a test that leaves a visible top-level widget behind.
"""
from __future__ import annotations

import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import pytest

from projects.examples import example_path
from projects.fileio import load_project


@pytest.fixture(autouse=True, scope="session")
def gui_thread_gc(qapp):
    """As the application does: garbage is collected on the GUI thread only (ui.gui_gc)."""
    from ui.gui_gc import collect_on_gui_thread

    collect_on_gui_thread(0.2)


@pytest.fixture
def controller_for(qapp):
    from ui.document import DocumentController

    made = []

    def make(name: str = "paper-two-span"):
        c = DocumentController(load_project(example_path(name)), example_path(name))
        made.append(c)
        return c

    yield make
    for c in made:
        c.deleteLater()


@pytest.fixture
def settings(qapp, tmp_path):
    from PySide6.QtCore import QSettings

    return QSettings(str(tmp_path / "vtsi-test.ini"), QSettings.IniFormat)


@pytest.fixture(autouse=True)
def no_leaked_windows(qapp):
    yield
    from PySide6.QtWidgets import QApplication, QToolTip

    QToolTip.hideText()  # a tooltip shown by the test (a refused edit's reason) is not a window
    qapp.processEvents()
    leaked = [w for w in QApplication.topLevelWidgets() if w.isVisible() and w.objectName() != "qtooltip_label"]
    for w in leaked:
        w.close()
    assert not leaked, f"visible top-level widgets left open: {[type(w).__name__ for w in leaked]}"
