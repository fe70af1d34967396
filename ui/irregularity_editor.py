"""The irregularity editor: points spreadsheet, CSV import, PSD generation and a live profile plot.

Units and conventions
---------------------
The document stores SI (docs/design.md §5): s and r in metres, r positive up. The points spreadsheet and
the plot show **r in millimetres** (``r [mm]`` in the header and on the axis) — the unit
irregularities are measured and quoted in — and convert both ways (typed or pasted mm are stored as
m). CSV files are read in **metres** (two columns s, r), like the project file.

What the plot shows
-------------------
The profile is the solver's own :class:`solver.irregularity.Irregularity`, built from the row by
:func:`projects.compile.irregularity_of` (the same call the compiler makes) and evaluated on a fine
grid, so cubic vs linear interpolation — and, for a 'psd' row, the generated sample — look exactly
as the analysis will use them. The dashed curve is a PSD preview that is not in the document.

Edits
-----
The points table is the shared :class:`ui.points_sheet.PointsAdapter`: one cell is one ``SetCell``
on ``("points", k, 0|1)``; a paste, an inserted or a deleted row, and a CSV import replace the whole
``points`` list with one ``SetCell`` (one undo step, wrapped in a Macro so consecutive replacements
do not merge). Generated profiles are new rows, either kept as a 'psd' row (spectrum, length, band,
seed: small, and the solver regenerates the same sample from the seed) or as sampled 'points' (to
edit by hand or hand over to other programs).
"""
from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (QFileDialog, QGroupBox, QHBoxLayout, QLabel, QPushButton,
                               QStackedWidget, QVBoxLayout, QWidget)

from projects.commands import UNSET
from projects.compile import irregularity_of
from projects.errors import ProjectError
from solver.irregularity import INTERPOLATIONS as IRREGULARITY_INTERPOLATIONS
from solver.irregularity import FRA_A, GERMAN_AV, Irregularity

from .forms import ChoiceEdit, FormGrid, ValueEdit, set_fields
from .plots import PALETTE, PlotPanel
from .points_sheet import PointsAdapter, PointsRowEditor, replace_points
from .points_sheet import read_points_csv as read_pairs_csv
from .table_model import Column

TABLE = "irregularities"
#: r is shown in mm and stored in m: shown = stored × R_SCALE.
R_SCALE = 1000.0
#: Plot grid: this many samples per interval between points, within [PLOT_MIN, PLOT_MAX] in all.
PLOT_SAMPLES_PER_INTERVAL = 10
PLOT_MIN, PLOT_MAX = 1000, 40000
#: Points are marked on the plot up to this many (beyond, the markers hide the curve).
MAX_MARKERS = 200
#: Margin shown beyond the first and last point (fraction of the span): the held end values.
PLOT_MARGIN = 0.02
#: The spectrum levels of each family, as the solver knows them (FRA class 1 roughest … 6 smoothest).
LEVELS = {"FRA": sorted(FRA_A), "German": list(GERMAN_AV)}
#: The level a family change picks when the old level does not belong to the new family.
DEFAULT_LEVEL = {"FRA": 5, "German": "low"}
#: The generator panel's starting values.
DEFAULT_PSD = {"family": "FRA", "level": 5, "length": 100.0, "seed": 0, "taper": 0.0}
#: A new points irregularity: a flat 10 m profile (valid; edit or paste over it).
NEW_POINTS = [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]]
#: The points spreadsheet's columns (keys: the index in the point [s, r]); r shown in mm.
POINTS_COLUMNS = (Column(0, "s", "m", tip="track coordinate, strictly increasing"),
                  Column(1, "r", "mm", tip="irregularity, positive up (stored in m)"))


# ---- Qt-free helpers ---------------------------------------------------------------------------

def profile_of(row: dict) -> tuple[Irregularity | None, list[str]]:
    """The solver's profile of an irregularity row, or None and the messages why it cannot be built."""
    try:
        return irregularity_of({"id": "preview", **row}), []
    except ProjectError as failure:
        return None, [p.message for p in failure.problems]


def plot_samples(profile: Irregularity) -> tuple[np.ndarray, np.ndarray]:
    """(s [m], r [m]) of ``profile`` on a uniform grid over its points plus a small margin, and at
    the points themselves (so a linear profile's corners are drawn exactly)."""
    s0, s1 = float(profile.s[0]), float(profile.s[-1])
    pad = PLOT_MARGIN * (s1 - s0)
    n = int(np.clip(PLOT_SAMPLES_PER_INTERVAL * (profile.s.size - 1), PLOT_MIN, PLOT_MAX))
    s = np.union1d(np.linspace(s0 - pad, s1 + pad, n + 1), profile.s)
    return s, np.asarray(profile(s))


def psd_row(family: str, level, length: float, band=None, seed: int = 0, taper: float = 0.0) -> dict:
    """A 'psd' irregularity row (no id): spectrum ``family``/``level``, ``length`` m, wavelength
    ``band`` [λ_min, λ_max] m (None: the spectrum's own), ``seed``, ``taper`` m."""
    row = {"kind": "psd", "family": family, "level": level, "length": length}
    if band is not None:
        row["band"] = [band[0], band[1]]
    row.update(seed=seed, taper=taper)
    return row


#: Largest points file imported (bytes): about 2 million lines "s, r" — far beyond a measured profile.
MAX_POINTS_FILE_BYTES = 64_000_000


def read_points_csv(path) -> list[list[float]]:
    """Points [[s, r], …] (m) from a two-column text file, s and r in metres
    (:func:`ui.points_sheet.read_points_csv`, at most MAX_POINTS_FILE_BYTES)."""
    return read_pairs_csv(path, "s, r in m", MAX_POINTS_FILE_BYTES)


# ---- the PSD form ------------------------------------------------------------------------------

class PsdForm(QWidget):
    """The fields of a 'psd' irregularity: family, level, length [m], band [λ_min, λ_max] m, seed,
    taper [m]. ``show_row(row)`` shows a row; ``row()`` reads the fields; ``changed(dict)`` gives
    the fields a user edit changes ({field: value or UNSET}; a family change brings a level that
    belongs to it)."""

    changed = Signal(dict)

    def __init__(self, parent=None):
        super().__init__(parent)
        self.form = FormGrid(self)
        QVBoxLayout(self).addWidget(self.form)
        self.layout().setContentsMargins(0, 0, 0, 0)
        self.family = ChoiceEdit([(f, f) for f in LEVELS])
        self.level = ChoiceEdit()
        self.length = ValueEdit(Column("length", "Length", "m"))
        self.band_min = ValueEdit(Column("band", "λ min", "m", optional=True), "spectrum's own")
        self.band_max = ValueEdit(Column("band", "λ max", "m", optional=True), "spectrum's own")
        self.seed = ValueEdit(Column("seed", "Seed", kind="int", optional=True), "0")
        self.taper = ValueEdit(Column("taper", "Taper", "m", optional=True,
                                      tip="C² lead-in and lead-out from and to 0 at both ends"), "0")
        self.level.setToolTip("FRA: class 1 (roughest) … 6 (smoothest); German: low or high interference")
        self.form.add("Family", self.family, field="family")
        self.form.add("Level", self.level, field="level")
        self.form.add("Length", self.length, "m", field="length")
        self.form.add("λ min", self.band_min, "m", field="band", message=False)
        self.form.add("λ max", self.band_max, "m", field="band")
        self.form.add("Seed", self.seed, field="seed")
        self.form.add("Taper", self.taper, "m", field="taper")
        self.family.committed.connect(self._family_chosen)
        self.level.committed.connect(lambda v: self.changed.emit({"level": v}))
        for edit in (self.length, self.seed, self.taper):
            edit.committed.connect(lambda v, f=edit.column.key: self.changed.emit({f: v}))
        for edit in (self.band_min, self.band_max):
            edit.committed.connect(self._band_edited)

    def _set_levels(self, family, level) -> None:
        self.level.set_choices([(str(v), v) for v in LEVELS.get(family, ())], level)

    def _family_chosen(self, family: str) -> None:
        level = self.level.value()
        if level not in LEVELS[family]:
            level = DEFAULT_LEVEL[family]
        self._set_levels(family, level)
        self.changed.emit({"family": family, "level": level})

    def _band(self):
        """[λ_min, λ_max] from the two fields, UNSET if both are empty (raises ValueError)."""
        low, high = self.band_min.value(), self.band_max.value()
        if low is UNSET and high is UNSET:
            return UNSET
        if low is UNSET or high is UNSET:
            raise ValueError("band: give both λ min and λ max, or neither (the spectrum's own band)")
        return [low, high]

    def _band_edited(self, _value) -> None:
        try:
            self.changed.emit({"band": self._band()})
        except ValueError as error:
            self.form.show_message("band", str(error))

    def show_row(self, row: dict) -> None:
        self.family.show_value(row.get("family"))
        self._set_levels(row.get("family"), row.get("level"))
        self.length.show_value(row.get("length"))
        band = row.get("band")
        low, high = band if isinstance(band, list) and len(band) == 2 else (None, None)
        self.band_min.show_value(low)
        self.band_max.show_value(high)
        self.seed.show_value(row.get("seed"))
        self.taper.show_value(row.get("taper"))

    def row(self) -> dict:
        """The 'psd' row the fields describe (no id); raises ValueError naming a field that does not parse."""
        band, seed, taper = self._band(), self.seed.value(), self.taper.value()
        return psd_row(self.family.value(), self.level.value(), self.length.value(),
                       band=None if band is UNSET else band, seed=0 if seed is UNSET else seed,
                       taper=0.0 if taper is UNSET else taper)


# ---- the editor --------------------------------------------------------------------------------

class IrregularityEditor(PointsRowEditor):
    """Edit the irregularities of the open project (see the module docstring for units).

    Public: ``set_irregularity(id)`` (``show_row``), ``current_id()``, ``new_points()``, ``import_csv(path)``,
    ``preview()``, ``generate(...)``; widgets ``chooser``, ``interpolation``, ``points_view`` (and
    ``points_model``), ``psd_form``, ``generator``, ``plot`` (a :class:`ui.plots.PlotPanel`: readout,
    CSV and image export); its items ``profile_curve`` (r in mm), ``points_curve`` and
    ``preview_curve`` (dashed), each None when not shown.
    """

    table = "irregularities"
    shows = ("irregularities",)

    def __init__(self, controller, parent=None):
        super().__init__(controller, PointsAdapter(TABLE, POINTS_COLUMNS, (1.0, R_SCALE),
                                                   lambda row: row.get("kind") == "points"), parent)
        self._profile_key: str | None = None
        self._profile_value: tuple[Irregularity | None, list[str]] = (None, [])

        new_button = QPushButton("New (points)")
        new_button.clicked.connect(self.new_points)
        import_button = QPushButton("Import CSV…")
        import_button.setToolTip("two columns s, r in m; optional header line; comma, semicolon or tab")
        import_button.clicked.connect(self._import_dialog)
        top = QHBoxLayout()
        top.addWidget(QLabel("Irregularity"))
        top.addWidget(self.chooser, 1)
        top.addWidget(new_button)
        top.addWidget(import_button)

        self.interpolation = ChoiceEdit([(k, k) for k in IRREGULARITY_INTERPOLATIONS])
        self.interpolation.setToolTip("cubic: C² natural spline (default); linear: for ramps and steps")
        self.interpolation.committed.connect(lambda v: set_fields(controller, TABLE, self._id, {"interpolation": v}))
        points_page = QWidget()
        points_layout = QVBoxLayout(points_page)
        points_layout.setContentsMargins(0, 0, 0, 0)
        interpolation_row = QHBoxLayout()
        interpolation_row.addWidget(QLabel("Interpolation"))
        interpolation_row.addWidget(self.interpolation, 1)
        points_layout.addLayout(interpolation_row)
        points_layout.addWidget(self.points_view)

        self.psd_form = PsdForm()
        self.psd_form.changed.connect(lambda changes: set_fields(controller, TABLE, self._id, changes))
        psd_page = QWidget()
        psd_layout = QVBoxLayout(psd_page)
        psd_layout.addWidget(QLabel("Generated from a spectrum; the solver regenerates it from the seed."))
        psd_layout.addWidget(self.psd_form)
        psd_layout.addStretch(1)

        self.pages = QStackedWidget()
        for page in (QLabel("No irregularity: add one with New or generate one from a spectrum."),
                     points_page, psd_page):
            self.pages.addWidget(page)

        self.generator = PsdForm()
        self.generator.show_row(DEFAULT_PSD)
        generate_box = QGroupBox("Generate from a PSD")
        generate_layout = QVBoxLayout(generate_box)
        generate_layout.addWidget(self.generator)
        buttons = QHBoxLayout()
        for text, slot, tip in (
                ("Preview", self.preview, "dashed curve; the document is not changed"),
                ("Add as PSD", lambda: self._accept(False), "a 'psd' row: the solver regenerates it from the seed"),
                ("Add as points", lambda: self._accept(True), "the sampled points, to edit by hand")):
            button = QPushButton(text)
            button.setToolTip(tip)
            button.clicked.connect(slot)
            buttons.addWidget(button)
        generate_layout.addLayout(buttons)

        self.plot = PlotPanel("irregularity", "Vertical track irregularity (positive up)", "s", "m", "r", "mm",
                              time_axis=False)
        self.plot.message.connect(controller.message)
        self.profile_curve: pg.PlotDataItem | None = None
        self.points_curve: pg.ScatterPlotItem | None = None
        self.preview_curve: pg.PlotDataItem | None = None
        self._preview: tuple[np.ndarray, np.ndarray] | None = None  # s [m], r [mm]

        self._assemble((top, self.pages, self.problems_label, generate_box), self.pages, self.plot)

    set_irregularity = PointsRowEditor.show_row

    def reset(self) -> None:
        """Another document: its first irregularity, no preview, the generator at its defaults and
        the plot fitted afresh."""
        self._preview = None
        self.generator.show_row(DEFAULT_PSD)
        self.generator.form.show_problems({})
        self.plot.reset()
        super().reset()

    def _profile(self, row: dict) -> tuple[Irregularity | None, list[str]]:
        """:func:`profile_of`, remembered for the last row content (ids aside): a generated
        profile takes ~0.1–0.5 s, and the editor refreshes on every change of the document."""
        key = json.dumps({k: v for k, v in row.items() if k != "id"}, sort_keys=True, default=repr)
        if key != self._profile_key:
            self._profile_key, self._profile_value = key, profile_of(row)
        return self._profile_value

    # ---- showing ---------------------------------------------------------------------------------
    def _show(self, row: dict | None) -> None:
        """The page, messages and plot of ``row``."""
        problems = self.controller.problems_of(TABLE, self._id) if row is not None else {}
        inline = ()
        if row is None:
            self.pages.setCurrentIndex(0)
        elif row.get("kind") == "psd":
            self.pages.setCurrentIndex(2)
            self.psd_form.show_row(row)
            self.psd_form.form.show_problems(problems)
            inline = tuple(self.psd_form.form.messages)
        else:
            self.pages.setCurrentIndex(1)
            self.interpolation.show_value(row.get("interpolation", "cubic"))
        profile, errors = self._profile(row) if row is not None else (None, [])
        self._draw(profile, row is not None and row.get("kind") == "points")
        lines = [f"{field}: {text}" if field else text for field, text in problems.items() if field not in inline]
        lines += [e for e in errors if not problems]
        self._show_problems(lines)

    def _draw(self, profile: Irregularity | None, markers: bool) -> None:
        """Plot ``profile`` (and its points if ``markers`` and not too many) and the preview, if any."""
        self.plot.clear()
        self.profile_curve = self.points_curve = self.preview_curve = None
        if profile is not None:
            s, r = plot_samples(profile)
            self.profile_curve = self.plot.add_curve("profile", s, r * R_SCALE, PALETTE[0])
            if markers and profile.s.size <= MAX_MARKERS:
                self.points_curve = self.plot.add_markers(profile.s, profile.r * R_SCALE, "points", PALETTE[0], "o")
        if self._preview is not None:
            self.preview_curve = self.plot.add_curve("PSD preview (not in the project)", *self._preview, PALETTE[3])
            self.preview_curve.setPen(pg.mkPen(PALETTE[3], width=1.5, style=Qt.DashLine))

    # ---- editing ---------------------------------------------------------------------------------
    def _insert(self, row: dict) -> str | None:
        """Add ``row`` as a new irregularity and show it without the preview (see
        :meth:`PointsRowEditor._insert`)."""
        self._preview = None
        return super()._insert(row)

    def new_points(self) -> str | None:
        """Add a flat 'points' irregularity (cubic) and show it; returns its id."""
        return self._insert({"kind": "points", "points": copy.deepcopy(NEW_POINTS), "interpolation": "cubic"})

    def import_csv(self, path) -> bool:
        """Replace the points of the shown 'points' irregularity with those of a CSV file (s, r in m;
        see :func:`read_points_csv`), or add a new one if a 'psd' row or nothing is shown. One undo
        step. A bad file changes nothing: ``controller.message`` names its bad lines."""
        try:
            points = read_points_csv(path)
        except (OSError, ValueError) as error:
            self.controller.message.emit(f"CSV import: {error}")
            return False
        row = self._row()
        if row is None or row.get("kind") != "points":
            return self._insert({"kind": "points", "points": points, "interpolation": "cubic"}) is not None
        return self.controller.push(replace_points(TABLE, self._id, points, f"Import {Path(path).name} into {self._id}"))

    def _import_dialog(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Import irregularity points (s, r in m)", "",
                                              "CSV or text (*.csv *.txt *.tsv);;All files (*)")
        if path:
            self.import_csv(path)

    # ---- generating ------------------------------------------------------------------------------
    def _generator_row(self) -> dict | None:
        try:
            return self.generator.row()
        except ValueError as error:
            self.controller.message.emit(f"Generate from a PSD: {error}")
            return None

    def preview(self) -> bool:
        """Draw the generator panel's profile as the dashed preview curve (the document is not
        changed). False (with a message) if the panel's values do not give a profile."""
        row = self._generator_row()
        profile, errors = self._profile(row) if row is not None else (None, [])
        if profile is None:
            if errors:
                self.controller.message.emit("Generate from a PSD: " + "; ".join(errors))
            return False
        s, r = plot_samples(profile)
        self._preview = (s, r * R_SCALE)
        self.refresh()
        return True

    def _accept(self, as_points: bool) -> None:
        row = self._generator_row()
        if row is not None:
            self.generate(row["family"], row["level"], row["length"], row.get("band"), row["seed"],
                          as_points, row["taper"])

    def generate(self, family: str, level, length: float, band=None, seed: int = 0, as_points: bool = False,
                 taper: float = 0.0) -> str | None:
        """Add a profile generated from a spectrum (``solver.irregularity.generate_profile`` of
        ``psd(family, level)`` over ``length`` m, wavelength ``band`` [λ_min, λ_max] m or None for
        the spectrum's own, ``seed``, ``taper`` m) and show it. ``as_points=False`` stores a 'psd'
        row (the solver regenerates it); True stores the sampled points (cubic). Returns the new
        id, or None (with a message, nothing added) if the values give no profile."""
        row = psd_row(family, level, length, band, seed, taper)
        profile, errors = self._profile(row)
        if profile is None:
            self.controller.message.emit("Generate from a PSD: " + "; ".join(errors))
            return None
        if as_points:
            row = {"kind": "points", "points": profile.points.tolist(), "interpolation": "cubic"}
        return self._insert(row)
