"""The vehicle editor: pick a vehicle, edit its template parameters or custom structure, see it drawn.

Layout: a vehicle chooser, the template (changing it is one undo step that
resets the parameters), a **Library…** menu adding ready vehicles
(:data:`projects.vehicle_library.LIBRARY`: docs/design.md §9 cars, the paper's car,
the sprung mass, moving forces, HSLM-A1 … A10) and **Use in train**
(every car of a train becomes this vehicle); below, the parameter
spreadsheet (template vehicles) or the structure tables (custom vehicles),
and the to-scale side view (:class:`ui.car_drawing.CarDrawing`).

Parameter spreadsheet: one row per parameter of the template's signature
(``projects.validation.template_parameters``, the library cars' effective
defaults from :func:`projects.vehicle_library.template_defaults`), plus
``hertz_stiffness`` for templates with wheels, plus any name the row has that
the template does not take (so it can be seen and cleared). Columns:
parameter, value (the row's, else the default), default, SI unit, meaning.
Values are typed as numbers (``.`` decimal separator; a lone ``,`` is one
too), lists (``axle_loads``, ``axle_x``) as numbers separated by ``;`` or by
``,``/spaces; an empty cell removes the parameter (the default applies).
Invalid values are tinted and carry the message (validation's, or the
template's own range check found when building the car) as the tooltip.

Structure tables (custom vehicles): the structure's joints, members, springs,
… with the same columns as the bridge's tables (:mod:`ui.columns`), and the
wheel joints front to back. A cell edit is ``SetCell("vehicles", id,
("structure", table, k, field…), value)``; inserting, deleting and pasting
past the end set the whole list (one undo step each). Renaming a structure
id does not rename its references.
"""
from __future__ import annotations

import copy
import functools

from PySide6.QtWidgets import (QComboBox, QHBoxLayout, QLabel, QMenu, QSplitter, QStackedWidget, QTabWidget,
                               QToolButton, QVBoxLayout, QWidget)
from PySide6.QtCore import Qt

from projects.commands import DEFAULT_PREFIXES, UNSET, Macro, SetCell
from projects.catalogue import STRUCTURE_TABLES, TEMPLATES
from solver.vehicles.templates import LIST_PARAMETERS
from projects.vehicle_library import (DERIVED, LIBRARY, REQUIRED, add_vehicle_command, parameter_info,
                                      set_template_command, takes_hertz, template_defaults,
                                      use_in_train_command, whole)

from .car_drawing import CarDrawing, problems_text
from .columns import COLUMNS, DEFAULTS
from .forms import LazyRefresh, RowEditor
from .table_model import Column, RowsAdapter, TableModel, TableView, put_path, format_number, get_path, parse_number

HERTZ = "hertz_stiffness"
#: The custom structure's tables in tab order (the catalogue's, as the bridge's spreadsheets).
STRUCTURE_TABS = tuple(STRUCTURE_TABLES)
@functools.cache
def _defaults(template: str) -> dict:
    return template_defaults(template)


def fill_combo(combo: QComboBox, items: list, current) -> None:
    """Set a chooser's items and current item without emitting its signals."""
    combo.blockSignals(True)
    combo.clear()
    combo.addItems(items)
    combo.setCurrentIndex(items.index(current) if current in items else -1)
    combo.blockSignals(False)


def parse_list(text: str) -> list[float]:
    """Numbers separated by ``;`` (then ``,`` may be a decimal comma), else by ``,`` or spaces."""
    parts = text.split(";") if ";" in text else re.split(r"[,\s]+", text.strip())
    values = [parse_number(p) for p in parts if p.strip()]
    if not values:
        raise ValueError("give at least one number")
    return values


def _format(value) -> str | float | None:
    if isinstance(value, list):
        return ", ".join(format_number(v) for v in value)
    return None if value is REQUIRED else value


class ParameterRows(RowsAdapter):
    """The parameters of the editor's current (template) vehicle, one per spreadsheet row."""

    columns = (
        Column("name", "Parameter", kind="text", editable=False),
        Column("value", "Value", kind="text", optional=True,
               tip="empty: the default; lists (axle_loads, axle_x): numbers separated by ; or ,"),
        Column("default", "Default", kind="text", editable=False),
        Column("unit", "Unit", kind="text", editable=False),
        Column("meaning", "Meaning", kind="text", editable=False),
    )

    def __init__(self, editor: "VehicleEditor"):
        self.editor = editor

    def rows(self, project) -> list[str]:
        row = self.editor.row()
        template = row.get("template")
        if template not in TEMPLATES:
            return []
        names = list(_defaults(template)) + ([HERTZ] if takes_hertz(template) else [])
        given = row.get("parameters")
        return names + [n for n in given if n not in names] if isinstance(given, dict) else names

    def row_id(self, project, r):
        return self.rows(project)[r]

    def value(self, project, r, column):
        row, name = self.editor.row(), self.rows(project)[r]
        defaults = _defaults(row["template"])
        default = defaults.get(name) if name != HERTZ else None
        if column.key == "name":
            return name
        if column.key == "value":
            given = row if name == HERTZ else row.get("parameters")
            return _format(given.get(name, default) if isinstance(given, dict) else default)
        if column.key == "default":
            if name == HERTZ:
                return "none (rigid contact)"
            if name not in defaults:
                return "not a parameter"
            return "required" if default is REQUIRED else "derived" if default is None else default
        unit, meaning = parameter_info(name)
        if column.key == "unit":
            return unit
        return f"{meaning}; {DERIVED}" if default is None and name in ("overhang", "length") else meaning

    def problems(self, controller, r):
        message = self.editor.parameter_problems().get(self.rows(controller.project)[r])
        return {"value": message} if message else {}

    def set_values(self, project, edits):
        row, names = self.editor.row(), self.rows(project)
        vid, params = row.get("id"), row.get("parameters")
        commands, new_params = [], {}
        for r, column, text in edits:
            if r >= len(names) or column.key != "value":
                continue
            name = names[r]
            try:
                value = text if text is UNSET else parse_list(text) if name in LIST_PARAMETERS else parse_number(text)
            except ValueError as error:
                self.editor.controller.message.emit(f"vehicle '{vid}', {name}: {error}")
                return None
            if name == HERTZ:
                commands.append(SetCell("vehicles", vid, HERTZ, value))
            elif isinstance(params, dict):
                commands.append(SetCell("vehicles", vid, ("parameters", name), value))
            elif value is not UNSET:
                new_params[name] = value
        if new_params:  # the row had no parameters object
            commands.append(SetCell("vehicles", vid, "parameters", new_params))
        if not commands:
            return None
        return commands[0] if len(commands) == 1 else Macro(f"Set {len(commands)} parameters of {vid}", commands)


class _CustomRows(RowsAdapter):
    """Rows of a list inside the editor's current custom vehicle, at ``path`` (e.g. ("structure",
    "joints")); cell edits are SetCells on paths into it, the rest sets the whole list."""

    can_insert = True

    def __init__(self, editor: "VehicleEditor", path: tuple):
        self.editor, self.path = editor, path

    def rows(self, project) -> list:
        rows = get_path(self.editor.row(), self.path)
        return rows if isinstance(rows, list) else []

    def new_item(self, items: list):
        """The item an insert (or a paste past the end) adds to ``items``."""
        raise NotImplementedError

    def _cell_path(self, column) -> tuple:
        return column.path

    def set_values(self, project, edits):
        rows, vid = self.rows(project), self.editor.vehicle_id
        paths = [(*self.path, r, *self._cell_path(c)) for r, c, _ in edits]
        vehicle = self.editor.row()
        if all(isinstance(get_path(vehicle, p[:-1]), (dict, list)) and r < len(rows) for p, (r, _, _) in
               zip(paths, edits)):
            cells = [SetCell("vehicles", vid, p, v) for p, (_, _, v) in zip(paths, edits)]
            return cells[0] if len(cells) == 1 else Macro(f"Edit {len(cells)} cells of vehicle {vid}", cells)
        new = copy.deepcopy(rows)
        for r, column, value in edits:
            while r >= len(new):
                new.append(self.new_item(new))
            new[r] = self._assign(new[r], self._cell_path(column), value)
        return self._set_list(project, new)

    @staticmethod
    def _assign(item, path: tuple, value):
        if not path:
            return value
        if value is UNSET:
            get_path(item, path[:-1], {}).pop(path[-1], None)
        else:
            put_path(item, path, value)
        return item

    def insert(self, project, index, n):
        new = copy.deepcopy(self.rows(project))
        for k in range(n):
            new.insert(index + k, self.new_item(new))
        return self._set_list(project, new)

    def delete(self, project, rows):
        gone = set(rows)
        return self._set_list(project, [item for k, item in enumerate(self.rows(project)) if k not in gone])

    def _set_list(self, project, items: list):
        """SetCell of the whole list, or of the first container on its path that is missing."""
        vehicle = self.editor.row()
        depth = next(d for d in range(len(self.path) - 1, -1, -1)  # the row itself (d = 0) at worst
                     if isinstance(get_path(vehicle, self.path[:d]), dict))
        value = items
        for key in reversed(self.path[depth + 1:]):
            value = {key: value}
        return whole("vehicles", self.editor.vehicle_id, self.path[:depth + 1], value,
                     f"Edit {'.'.join(self.path)} of vehicle {self.editor.vehicle_id}")


class StructureRows(_CustomRows):
    """One table of a custom vehicle's structure (joints, members, springs, …), bridge columns."""

    def __init__(self, editor: "VehicleEditor", table: str):
        super().__init__(editor, ("structure", table))
        self.name, self.columns = table, COLUMNS[table]

    def new_item(self, items):
        used, prefix, n = {item.get("id") for item in items if isinstance(item, dict)}, DEFAULT_PREFIXES[self.name], 1
        while f"{prefix}{n}" in used:
            n += 1
        return {"id": f"{prefix}{n}", **copy.deepcopy(DEFAULTS.get(self.name, {}))}

    def problems(self, controller, r):
        """Problems on the vehicle's ``structure`` whose path is (this table, this row, field): by field."""
        rid = self.row_id(controller.project, r)
        fields = {c.field for c in self.columns}
        out: dict[str, str] = {}
        for p in self.editor.drawing.problems:
            if p.field == "structure" and p.path[:1] == (self.name,) and len(p.path) > 1 and p.path[1][1] in (
                    rid, f"row {r + 1}"):
                key = p.path[2] if len(p.path) > 2 and p.path[2] in fields else ""
                out[key] = f"{out[key]}\n{p.message}" if key in out else p.message
        return out


class WheelRows(_CustomRows):
    """The wheel joints of a custom vehicle, front to back."""

    columns = (Column("joint", "Wheel joint", kind="text", tip="a joint of the structure; wheels front to back"),)

    def __init__(self, editor: "VehicleEditor"):
        super().__init__(editor, ("wheels",))

    def row_id(self, project, r):
        return self.rows(project)[r]

    def value(self, project, r, column):
        return self.rows(project)[r]

    def _cell_path(self, column) -> tuple:
        return ()

    def new_item(self, items):
        joints = get_path(self.editor.row(), ("structure", "joints"), [])
        free = [j.get("id") for j in joints if isinstance(j, dict) and j.get("id") not in items]
        return free[0] if free else ""

    def problems(self, controller, r):
        """Problems on ``wheels`` whose path is this wheel (validation's and building's alike)."""
        found = [p.message for p in self.editor.drawing.problems if p.field == "wheels"
                 and p.path[:1] and p.path[0][1] == r]
        return {"joint": "\n".join(found)} if found else {}


class VehicleEditor(LazyRefresh, RowEditor, QWidget):
    """Edit the vehicles of the document (see the module docstring).

    ``vehicle_id`` is the vehicle shown; ``parameters_view`` the parameter spreadsheet,
    ``structure_views`` the custom structure's tables by name (and "wheels"), ``drawing``
    the side view.
    """

    table = "vehicles"
    shows = ("vehicles", "trains")

    def __init__(self, controller, parent=None):
        super().__init__(parent)
        self.controller = controller
        ids = controller.project.ids("vehicles")
        self.vehicle_id: str | None = ids[0] if ids else None

        self.chooser = QComboBox()
        self.chooser.activated.connect(lambda i: self.choose(self.chooser.itemText(i)))
        self.template = QComboBox()
        self.template.addItems([*TEMPLATES, "custom"])
        self.template.activated.connect(lambda i: self.set_template(self.template.itemText(i)))
        library = QMenu(self)
        for name, entry in LIBRARY.items():
            action = library.addAction(name, lambda n=name: self.add_from_library(n))
            action.setToolTip(entry.description)
        library.setToolTipsVisible(True)
        self.library_button = self._menu_button("Library…", library, "add a ready vehicle to the project")
        self.trains_menu = QMenu(self)
        self.trains_menu.aboutToShow.connect(self._fill_trains_menu)
        self.train_button = self._menu_button("Use in train", self.trains_menu,
                                              "make every car of a train this vehicle (gaps kept)")

        self.drawing = CarDrawing(controller, self.vehicle_id)  # first: the tables read its problems
        self.parameters = ParameterRows(self)
        self.parameters_view = TableView(TableModel(controller, self.parameters, self))
        self.parameters_view.horizontalHeader().setStretchLastSection(True)
        self.structure_views: dict[str, TableView] = {}
        tabs = QTabWidget()
        for table in STRUCTURE_TABS:
            self.structure_views[table] = TableView(TableModel(controller, StructureRows(self, table), self))
            tabs.addTab(self.structure_views[table], table.replace("_", " ").capitalize())
        self.structure_views["wheels"] = TableView(TableModel(controller, WheelRows(self), self))
        tabs.addTab(self.structure_views["wheels"], "Wheels")
        self.stack = QStackedWidget()
        self.stack.addWidget(self.parameters_view)
        self.stack.addWidget(tabs)
        self.problem_label = QLabel()
        self.problem_label.setWordWrap(True)
        self.problem_label.setStyleSheet("color: #a00000")

        top = QHBoxLayout()
        for label, widget in (("Vehicle", self.chooser), ("Template", self.template)):
            top.addWidget(QLabel(label))
            top.addWidget(widget, 1)
        top.addWidget(self.library_button)
        top.addWidget(self.train_button)
        split = QSplitter(Qt.Vertical)
        split.addWidget(self.stack)
        split.addWidget(self.drawing)
        layout = QVBoxLayout(self)
        layout.addLayout(top)
        layout.addWidget(split, 1)
        layout.addWidget(self.problem_label)

        self.follow_document()
        self.refresh()

    @staticmethod
    def _menu_button(text: str, menu: QMenu, tip: str) -> QToolButton:
        button = QToolButton()
        button.setText(text)
        button.setToolTip(tip)
        button.setMenu(menu)
        button.setPopupMode(QToolButton.InstantPopup)
        return button

    # ---- what is shown ------------------------------------------------------------------------
    def set_vehicle(self, vehicle_id: str | None) -> None:
        """Show vehicle ``vehicle_id`` (None: none)."""
        self.vehicle_id = vehicle_id
        self.drawing.set_vehicle(vehicle_id)
        self.refresh()

    show_row = set_vehicle

    def refresh(self) -> None:
        project = self.controller.project
        ids = [i for i in project.ids("vehicles") if isinstance(i, str)]
        if self.vehicle_id not in ids:
            self.vehicle_id = ids[0] if ids else None
            self.drawing.set_vehicle(self.vehicle_id)
        fill_combo(self.chooser, ids, self.vehicle_id)
        row = self.row() or None
        template = row.get("template") if row else None
        self.template.setEnabled(row is not None)
        self.template.setCurrentIndex(self.template.findText(template) if isinstance(template, str) else -1)
        self.train_button.setEnabled(row is not None and bool(project.ids("trains")))
        self.stack.setCurrentIndex(1 if template == "custom" else 0)
        for view in (self.parameters_view, *self.structure_views.values()):
            view.table_model().refresh()
        self.problem_label.setText(problems_text(self.drawing.problems))

    def row(self) -> dict:
        """The shown vehicle's row ({} if none)."""
        project = self.controller.project
        return (project.find("vehicles", self.vehicle_id) if self.vehicle_id else None) or {}

    def parameter_problems(self) -> dict[str, str]:
        """The shown vehicle's problems by parameter name (``hertz_stiffness`` included): those on
        the ``parameters`` field whose path names a parameter, and those on ``hertz_stiffness``."""
        out: dict[str, str] = {}
        for p in self.drawing.problems:
            name = HERTZ if p.field == HERTZ else p.path[0] if p.field == "parameters" and p.path else None
            if name:
                out[name] = f"{out[name]}\n{p.message}" if name in out else p.message
        return out

    # ---- edits --------------------------------------------------------------------------------
    def set_template(self, template: str) -> bool:
        """Give the shown vehicle another template, its parameters reset (one undo step)."""
        row = self.row()
        if not row or row.get("template") == template:
            return False
        return self.controller.push(set_template_command(self.controller.project, self.vehicle_id, template))

    def add_from_library(self, name: str, train_id: str | None = None) -> str | None:
        """Add library vehicle ``name`` (a key of ``LIBRARY``) and show it; with ``train_id`` it also
        becomes every car of that train in the same undo step. Returns the new vehicle's id."""
        command, vid = add_vehicle_command(self.controller.project, name, train_id)
        if not self.controller.push(command):
            return None
        self.set_vehicle(vid)
        return vid

    def use_in_trains(self, vehicle_id: str, train_id: str) -> bool:
        """Make every car of train ``train_id`` vehicle ``vehicle_id`` (gaps kept; one undo step)."""
        return self.controller.push(use_in_train_command(self.controller.project, vehicle_id, train_id))

    def _fill_trains_menu(self) -> None:
        self.trains_menu.clear()
        for tid in self.controller.project.ids("trains"):
            self.trains_menu.addAction(tid, lambda t=tid: self.use_in_trains(self.vehicle_id, t))
