"""The speed profile editor: a profile's ``by``, its points spreadsheet, CSV import and a live plot.

Units and conventions
---------------------
A ``speed_profiles`` row (docs/project-format.md) tabulates a train's speed v against time t (s,
``by`` "time") or against the front wheel's track coordinate s (m, ``by`` "position"); the document
stores v in m/s. The points spreadsheet (the shared :class:`ui.points_sheet.PointsAdapter`) and the
plot show **v in km/h** (km/h = m/s × 3.6, as the analysis form shows speeds; typed or pasted km/h
are stored as m/s); the first column is ``t [s]`` or ``s [m]`` as ``by`` says. CSV files are read
as the project file holds the points: x in s or m, **v in m/s**.

What the plot shows
-------------------
The speed as the solver moves a train by the table: :func:`projects.build.speed_table_of` (the
compiler's call) gives the :class:`solver.motion.SpeedTable`, whose ``motion(s_start, +1)`` (from
the first point, in the direction of increasing s) is sampled on a fine grid of times and at its
breakpoints. By time the curve is v(t) (from t = 0, the first point's speed held before it); by
position it is v against s = first point's s + the distance travelled, so the constant acceleration
between points (v² linear in s) shows as it is; a train at rest at two points in a row stays there
for good and never reaches the points after them (they are not marked). Past the last point the
speed is held for a short margin. A row with validation problems is not plotted: its problems are
listed under the spreadsheet, and the cells of bad points are tinted with the validator's messages.

Edits
-----
A cell, a paste, inserted or deleted points and a CSV import are one undo step each (see
:mod:`ui.points_sheet`); ``by`` is one ``SetCell``; New and Delete add or remove a row (ids from
:func:`projects.commands.next_id`: SPD1, SPD2, …; a deleted profile that an analysis names is
reported by validation there).
"""
from __future__ import annotations

import copy
from pathlib import Path

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QFileDialog, QHBoxLayout, QLabel, QPushButton

from projects.build import speed_table_of
from projects.catalogue import SPEED_PROFILE
from projects.commands import DeleteRows
from solver.motion import TABLE_BY, Motion, SpeedTable

from .analysis_editor import KMH_PER_MS, NEW_SPEED
from .forms import ChoiceEdit, set_fields
from .plots import PALETTE, PlotPanel
from .points_sheet import PointsAdapter, PointsRowEditor, read_points_csv, replace_points
from .table_model import Column

TABLE = "speed_profiles"
#: Plot grid: this many samples per interval between breakpoints, within [PLOT_MIN, PLOT_MAX] in all.
PLOT_SAMPLES_PER_INTERVAL = 20
PLOT_MIN, PLOT_MAX = 1000, 40000
#: Time shown past the last breakpoint (fraction of its time): the held end speed.
PLOT_MARGIN = 0.05
#: Time shown for a table of one point (a constant speed), s.
PLOT_SPAN_CONSTANT = 1.0
#: Points are marked on the plot up to this many (beyond, the markers hide the curve).
MAX_MARKERS = 200
#: Largest points file imported (bytes): about half a million lines — a speed log of hours at 10 Hz.
MAX_PROFILE_FILE_BYTES = 16_000_000
#: A new profile: by time, a constant 200 km/h for a minute (valid; edit or paste over it).
NEW_PROFILE = {"by": "time", "points": [[0.0, NEW_SPEED], [60.0, NEW_SPEED]]}
#: The x column by ``by`` (another value, which validation flags, shows a neutral header).
X_COLUMNS = {"time": Column(0, "t", "s", tip="time, ≥ 0 and strictly increasing"),
             "position": Column(0, "s", "m", tip="track coordinate of the front wheel, strictly increasing")}
X_COLUMN_OTHER = Column(0, "x", "s or m", tip="time (by time) or track coordinate (by position)")
V_COLUMN = Column(1, "v", "km/h", tip="speed ≥ 0, stored in m/s (km/h ÷ 3.6)")
#: How the ``by`` choice names its values.
BY_LABELS = {"time": "time: v linear in t between points",
             "position": "position: constant acceleration between points (v² linear in s)"}
#: What the two columns of a CSV file are, by ``by`` (a new profile from a file is by time).
CSV_COLUMNS = {"time": "t, v in s, m/s", "position": "s, v in m, m/s"}


# ---- Qt-free helpers ---------------------------------------------------------------------------

def solver_motion(table: SpeedTable) -> Motion:
    """The solver's motion by ``table`` from its first point, forward (s_start = first x, +1)."""
    return table.motion(table.x[0], +1)


def plot_samples(table: SpeedTable) -> tuple[np.ndarray, np.ndarray]:
    """(x, v [m/s]) of the speed a train moved by ``table`` has (see the module docstring): x = t
    (s) by time, s (m) by position, on a uniform grid of times from 0 to a margin past the last
    breakpoint, and at the breakpoints themselves (so the corners are drawn exactly)."""
    motion = solver_motion(table)
    t_end = motion.t_last * (1.0 + PLOT_MARGIN) if motion.t_last > 0 else PLOT_SPAN_CONSTANT
    n = int(np.clip(PLOT_SAMPLES_PER_INTERVAL * (motion.t.size - 1), PLOT_MIN, PLOT_MAX))
    t = np.union1d(np.linspace(0.0, t_end, n + 1), motion.t)
    v = motion.speed(t)
    return (t, v) if table.by == "time" else (table.x[0] + motion.distance(t), v)


def marked_points(table: SpeedTable) -> tuple[np.ndarray, np.ndarray]:
    """(x, v [m/s]) of the points a train moved by ``table`` reaches: all of them by time; by
    position those up to where it comes to rest for good, if it does."""
    x, v = np.asarray(table.x, dtype=float), np.asarray(table.v, dtype=float)
    if table.by == "time":
        return x, v
    reached = x - x[0] <= solver_motion(table).d[-1]
    return x[reached], v[reached]


# ---- the editor --------------------------------------------------------------------------------

class SpeedProfileEditor(PointsRowEditor):
    """Edit the speed profiles of the open project (see the module docstring for units).

    Public: ``set_profile(id)`` (``show_row``), ``current_id()``, ``new_profile()``, ``delete_profile()``,
    ``import_csv(path)``; widgets ``chooser``, ``by``, ``points_view`` (and ``points_model``),
    ``problems_label``, ``plot`` (a :class:`ui.plots.PlotPanel`: readout, CSV and image export);
    its items ``speed_curve`` (v in km/h) and ``points_curve``, each None when not shown.
    """

    table = TABLE
    shows = (TABLE,)

    def __init__(self, controller, parent=None):
        super().__init__(controller, PointsAdapter(TABLE, (X_COLUMNS["time"], V_COLUMN), (1.0, KMH_PER_MS)), parent)
        top = QHBoxLayout()
        top.addWidget(QLabel("Speed profile"))
        top.addWidget(self.chooser, 1)
        for text, slot, tip in (
                ("New", self.new_profile, "a profile by time: 200 km/h for a minute"),
                ("Delete", self.delete_profile, "the analyses that name it are flagged"),
                ("Import CSV…", self._import_dialog, "two columns: t in s or s in m, and v in m/s (as in the "
                                                     "project file); optional header line; comma, semicolon or tab")):
            button = QPushButton(text)
            button.setToolTip(tip)
            button.clicked.connect(slot)
            top.addWidget(button)

        self.by = ChoiceEdit([(BY_LABELS[b], b) for b in TABLE_BY])
        self.by.setToolTip(SPEED_PROFILE.fields["by"].tip)
        self.by.committed.connect(lambda v: set_fields(controller, TABLE, self._id, {"by": v}))
        by_row = QHBoxLayout()
        by_row.addWidget(QLabel("By"))
        by_row.addWidget(self.by, 1)

        self.plot = PlotPanel("speed profile", "Speed as the solver moves the train (from the first point)",
                              "t", "s", "v", "km/h", time_axis=False)
        self.plot.message.connect(controller.message)
        self.speed_curve: pg.PlotDataItem | None = None
        self.points_curve: pg.ScatterPlotItem | None = None

        self._assemble((top, by_row, self.points_view, self.problems_label), self.points_view, self.plot)

    set_profile = PointsRowEditor.show_row

    def reset(self) -> None:
        """Another document: its first profile, the plot fitted afresh."""
        self.plot.reset()
        super().reset()

    # ---- showing ---------------------------------------------------------------------------------
    def _show(self, row: dict | None) -> None:
        """The by, headers, messages and plot of ``row``."""
        by = row.get("by") if row is not None else None
        self.by.setEnabled(row is not None)
        self.by.show_value(by)
        x_column = X_COLUMNS.get(by, X_COLUMN_OTHER)
        if self.adapter.columns[0] != x_column:
            self.adapter.columns = (x_column, V_COLUMN)
            self.points_model.headerDataChanged.emit(Qt.Horizontal, 0, 1)
        problems = self.controller.problems_of(TABLE, self._id) if row is not None else {}
        self._show_problems([f"{field}: {text}" if field else text for field, text in problems.items()])
        self.plot.set_axes(x_column.header, x_column.unit)
        self._draw(speed_table_of(row) if row is not None and not problems else None)

    def _draw(self, table: SpeedTable | None) -> None:
        """Plot the speed by ``table`` (and its points reached, if not too many); nothing for None."""
        self.plot.clear()
        self.speed_curve = self.points_curve = None
        if table is None:
            return
        x, v = plot_samples(table)
        self.speed_curve = self.plot.add_curve("speed", x, v * KMH_PER_MS, PALETTE[0])
        px, pv = marked_points(table)
        if px.size <= MAX_MARKERS:
            self.points_curve = self.plot.add_markers(px, pv * KMH_PER_MS, "points", PALETTE[0], "o")
        self.plot.plot.setYRange(0.0, 1.1 * max(float(v.max()) * KMH_PER_MS, 1.0))  # speeds read from 0

    # ---- editing ---------------------------------------------------------------------------------
    def new_profile(self) -> str | None:
        """Add a profile (by time, 200 km/h for a minute) and show it; returns its id."""
        return self._insert(copy.deepcopy(NEW_PROFILE))

    def delete_profile(self) -> bool:
        """Delete the shown profile (one undo step); the first of the others is shown."""
        return self._id is not None and self.controller.push(DeleteRows(TABLE, [self._id], cascade=True))

    def import_csv(self, path) -> bool:
        """Replace the points of the shown profile with those of a CSV file (x in s or m, v in m/s;
        see :func:`ui.points_sheet.read_points_csv`), or add a profile by time if there is none.
        One undo step. A bad file changes nothing: ``controller.message`` names its bad lines."""
        try:
            points = read_points_csv(path, self._csv_columns(), MAX_PROFILE_FILE_BYTES)
        except (OSError, ValueError) as error:
            self.controller.message.emit(f"CSV import: {error}")
            return False
        if self._row() is None:
            return self._insert({"by": "time", "points": points}) is not None
        return self.controller.push(replace_points(TABLE, self._id, points, f"Import {Path(path).name} into {self._id}"))

    def _csv_columns(self) -> str:
        """What the columns of a file imported now are (by the shown row's ``by``; else by time)."""
        row = self._row()
        return CSV_COLUMNS.get(row.get("by") if row is not None else "time", CSV_COLUMNS["time"])

    def _import_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, f"Import speed profile points ({self._csv_columns()})", "",
                                              "CSV or text (*.csv *.txt *.tsv);;All files (*)")
        if path:
            self.import_csv(path)
