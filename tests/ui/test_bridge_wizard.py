"""The new-bridge dialog (ui.bridge_wizard) and File → New bridge (MainWindow.create_bridge).

References: projects.generator.from_values of the same inputs (the dialog only collects them),
projects.validation for validity; no modal exec (the accept logic is called directly).
"""
from __future__ import annotations

import pytest

from projects.commands import SetCell
from projects.generator import default_values, from_values
from projects.validation import validate
from ui.bridge_wizard import BridgeWizard
from ui.main_window import MainWindow

from .test_main_window import Answers


@pytest.fixture
def wizard(qtbot):
    w = BridgeWizard()
    qtbot.addWidget(w)
    return w


def test_defaults_round_trip_and_make_the_3_by_20_m_viaduct(wizard):
    """values() gives back the generator's defaults (SI, through the fields' GPa, km/h, %), and the
    document is the generator's 3 × 20 m viaduct: 30 members of 2 m, 31 joints."""
    values = wizard.values()
    for key, value in default_values().items():
        expected = pytest.approx(value, rel=1e-3, abs=1e-6) if isinstance(value, (int, float, list)) else value
        assert values[key] == expected, key
    doc = wizard.document()
    assert doc == from_values(values)
    assert "30 deck members, 31 joints" in wizard.summary.text()
    assert "kg/m" in wizard.summary.text()


def test_set_values_two_tracks_typed_section(wizard):
    wizard.set_values({"spans": [25.0, 30.0], "tracks": 2, "section": "typed", "A": 6.0, "Iy": 4.0,
                       "material": "typed", "E": 34e9, "train": None})
    v = wizard.values()
    assert v["spans"] == [25.0, 30.0] and v["tracks"] == 2 and v["train"] is None
    doc = wizard.document()
    assert doc["sections"][0]["A"] == pytest.approx(6.0) and doc["materials"][0]["E"] == pytest.approx(34e9)
    assert [t["id"] for t in doc["tracks"]] == ["track 1", "track 2"] and doc["analyses"] == []
    assert not wizard.material_page.isHidden() and wizard.section_pages.currentIndex() == 2


def test_the_line_mass_follows_the_tracks_while_it_is_a_default(wizard):
    """The defaults of projects.generator.default_line_mass for one and two tracks; a typed value stays."""
    from projects.generator import default_line_mass

    wizard.set_values({"tracks": 2})
    assert wizard.values()["line_mass"] == default_line_mass(2)
    wizard.set_values({"tracks": 1})
    assert wizard.values()["line_mass"] == default_line_mass(1)
    wizard.set_values({"line_mass": 5000.0, "tracks": 2})
    assert wizard.values()["line_mass"] == 5000.0
    wizard.set_values({"tracks": 1, "line_mass": default_line_mass(2)})  # given with the tracks: kept
    assert wizard.values()["line_mass"] == default_line_mass(2)


@pytest.mark.parametrize("spans", ["20, x", ""])
def test_bad_spans_are_a_message_and_no_ok(wizard, spans):
    wizard.spans.setText(spans)
    assert wizard.document() is None
    assert wizard.summary.text().startswith("No bridge: spans")
    assert not wizard.buttons.button(wizard.buttons.StandardButton.Ok).isEnabled()


def test_walls_filling_the_box_are_a_message(wizard):
    wizard.set_values({"b": 1.0, "t_w": 0.6})
    assert wizard.document() is None and "fill the box" in wizard.summary.text()


def test_new_bridge_asks_then_replaces_the_document(qtbot, settings, tmp_path, wizard):
    """OK's path: unsaved changes are asked about (cancel keeps them); discard replaces the
    document by the generated, valid, untitled and unmodified project."""
    w = MainWindow(settings, tmp_path / "recovery", autosave_ms=3_600_000)
    qtbot.addWidget(w)
    w.ask = Answers(save_changes="cancel")
    try:
        assert w.open_example("ss-beam-sprung-mass")
        w.controller.push(SetCell("joints", "J1", "z", -0.1))
        assert not w.create_bridge(wizard.document())
        assert w.ask.asked == ["save_changes"] and w.controller.is_modified
        w.ask.answers["save_changes"] = "discard"
        assert w.create_bridge(wizard.document())
        project = w.controller.project
        assert project.data == wizard.document() and validate(project) == []
        assert w.controller.path is None and not w.controller.is_modified
        assert w.sheets["members"].model().rowCount() == 30
        assert not w.create_bridge(None)
    finally:
        w.close_discarding()


def test_too_many_members_are_a_message(wizard):
    wizard.set_values({"spans": [1e6], "element": 1.0})
    assert wizard.document() is None and "at most 5000" in wizard.summary.text()


def test_both_menus_open_the_dialog_and_ok_makes_the_bridge(qtbot, settings, tmp_path, monkeypatch):
    """File → New bridge… and Model → Generate bridge… run the dialog; its OK (exec answering
    Accepted, no modal loop) replaces the document by the dialog's default bridge."""
    from PySide6.QtWidgets import QDialog, QMenu

    import ui.main_window as main_window

    monkeypatch.setattr(main_window.BridgeWizard, "exec", lambda self: QDialog.DialogCode.Accepted)
    w = MainWindow(settings, tmp_path / "recovery", autosave_ms=3_600_000)
    qtbot.addWidget(w)
    w.ask = Answers(save_changes="discard")
    try:
        actions = {a.text(): a for menu in w.menuBar().findChildren(QMenu) for a in menu.actions()}
        for text in ("New &bridge…", "&Generate bridge…"):
            assert w.new_project()
            actions[text].trigger()
            assert w.controller.project.data == from_values(default_values()), text
    finally:
        w.close_discarding()
