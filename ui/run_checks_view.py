"""The Checks tab of the results view: the EN checks of the current run, as the sweep view shows a
sweep's (the same columns: check, PASS / FAIL / NOT APPLICABLE, value, limit, unit, governing
train, speed, location, source with its clause and "to verify", note).

The checks are :func:`projects.run_checks.run_checks` of the results (computed when the tab is
shown: they need the EN frequencies, the static reference and the bridge values of the stored
project). Stale results, or results without a stored project, show why there are none.
"""
from __future__ import annotations

import math

from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

from projects.run_checks import RunChecks, run_checks

from .forms import MESSAGE_STYLE
# the checks table of the sweep view, shared
from .sweep_view import CHECK_COLUMNS, ListRows, check_failure
from .table_model import TableModel, TableView

__all__ = ["RunChecksView"]

#: What the tab says without results.
NO_RESULTS = "No results: run an analysis (Analysis → Run)."


class RunChecksView(QWidget):
    """The checks of one run (:meth:`show_checks`); ``checks`` the :class:`RunChecks` shown."""

    def __init__(self, controller, parent=None):
        super().__init__(parent)
        self.checks = RunChecks(message=NO_RESULTS)
        self.summary = QLabel(NO_RESULTS)
        self.summary.setWordWrap(True)
        self.summary.setObjectName("runChecksSummary")
        self.model = TableModel(controller, ListRows(lambda: list(self.checks.rows), CHECK_COLUMNS,
                                                      check_failure), self)
        self.table = TableView(self.model)
        self.table.setObjectName("runChecksTable")
        layout = QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.table, 1)

    def show_checks(self, rf, stale: bool) -> None:
        """Show the checks of results ``rf`` (None: none); ``stale``: not of the open project."""
        self.checks = RunChecks(message=NO_RESULTS) if rf is None else run_checks(rf, stale)
        self.model.refresh()
        self.table.fit_columns()
        self.summary.setStyleSheet(MESSAGE_STYLE if self.checks.message else "")
        self.summary.setText(self.checks.message or self._summary())

    def _summary(self) -> str:
        c = self.checks
        failed = [r.name for r in c.rows if r.failed]
        verdict = f"FAIL: {', '.join(failed)}" if failed else "no check failed"
        a, raw = c.case.values["deck_acceleration"], c.case.values["deck_acceleration_unfiltered"]
        recorded, all_ = c.deck
        part = f" over {recorded} of the {all_} deck joints (the others not recorded)" if recorded < all_ else ""
        deck = (f"deck a_z {a:.4g} m/s² EN-filtered (frequencies up to {c.f_cut:.4g} Hz), {raw:.4g} m/s² unfiltered"
                f"{part} · " if math.isfinite(a) else "")
        return (f"{deck}{verdict} · limits: the project's design limits or the EN 1990 Annex A2 defaults "
                "(every clause to verify)")
