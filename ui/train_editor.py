"""The train editor: a train's cars in order, and the whole train drawn to scale.

A train row is ``{id, cars: [{vehicle, gap}]}``, cars front to back; car k's
``gap`` (m, ≥ 0, default 0) is the distance from the rear end of car k − 1 to
its front, and is not used for the first car. The drawing places each car
where the solver does (``projects.vehicle_library.build_train``, the rule of
``Train.from_cars`` that compiling uses): car 0's front at the train's front,
car k's front at position[k − 1] + length[k − 1] + gap[k], and draws each car
with :func:`ui.car_drawing.car_parts` at that offset; x is metres behind the
train's front.

Edits: the cars table (vehicle: a choice of the project's vehicles; gap) sets
``("cars", k, field)`` cells; **Add car** (``AddCarToTrain``, at the rear or
below the selected car), **Remove** (``RemoveCarFromTrain``), **Up**/**Down**
(the whole car list re-ordered, each car keeping its gap) — one undo step
each. Total length (front to the rear end of the last car) and the axle count
(wheels plus moving-force axles) are shown under the table.
"""
from __future__ import annotations

import copy

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (QComboBox, QHBoxLayout, QLabel, QPushButton, QSplitter, QStyledItemDelegate,
                               QVBoxLayout, QWidget)

from projects.commands import UNSET, AddCarToTrain, InsertRows, Macro, RemoveCarFromTrain, SetCell, next_id
from projects.errors import Problem, ProjectError
from projects.vehicle_library import build_train, move_car_command, whole
from solver.vehicles import Train

from .car_drawing import CarParts, SideView, car_parts, problems_text
from .forms import LazyRefresh, RowEditor
from .table_model import Column, RowsAdapter, TableModel, TableView
from .vehicle_editor import fill_combo

def train_problems(controller, train_id: str) -> list[Problem]:
    """Validation problems of the train and of the vehicles its cars use."""
    row = controller.project.find("trains", train_id) or {}
    vehicles = {car.get("vehicle") for car in row.get("cars") or [] if isinstance(car, dict)}
    return [p for p in controller.problems
            if (p.table == "trains" and p.id == train_id) or (p.table == "vehicles" and p.id in vehicles)]


class TrainDrawing(LazyRefresh, SideView):
    """The side view of one train of the document (``set_train(id)``), redrawn on every change.

    ``train`` is the built solver Train (None when it cannot be built: ``problems`` say why).
    """

    shows = ("trains", "vehicles")

    def __init__(self, controller, train_id: str | None = None, parent=None):
        super().__init__(parent)
        self.controller, self.train_id = controller, train_id
        self.train: Train | None = None
        self.problems: list[Problem] = []
        controller.changed.connect(self.document_changed)
        self.refresh()

    def set_train(self, train_id: str | None) -> None:
        self.train_id = train_id
        self.refresh()

    def refresh(self) -> None:
        project = self.controller.project
        row = project.find("trains", self.train_id) if self.train_id else None
        self.train, self.problems = None, []
        if row is None:
            self.show_message("no train selected" if not self.train_id else f"there is no train '{self.train_id}'")
            return
        self.problems = train_problems(self.controller, self.train_id)
        if not self.problems:
            try:
                self.train = build_train(project, self.train_id)
            except ProjectError as error:
                self.problems = list(error.problems)
        if self.train is None:
            self.show_message(problems_text(self.problems))
            return
        parts = CarParts()
        for car, entry, position in zip(self.train.cars, row["cars"], self.train.positions):
            parts.extend(car_parts(car, project.find("vehicles", entry["vehicle"]), float(position)))
        self.show_parts(parts, self.train.length)

    def axle_positions(self) -> np.ndarray:
        """x (m behind the train's front) of every drawn wheel and moving-force axle, sorted."""
        return np.sort(np.concatenate([self.wheel_x(), self.force_x()]))


class CarRows(RowsAdapter):
    """The cars of the editor's current train, front to back."""

    def __init__(self, editor: "TrainEditor"):
        self.editor = editor

    @property
    def columns(self):
        ids = tuple(self.editor.controller.project.ids("vehicles"))
        return (Column("vehicle", "Vehicle", kind="choice", choices=ids, tip="the vehicle of this car"),
                Column("gap", "Gap", "m", optional=True,
                       tip="distance from the rear end of the car in front (empty: 0; not used for the first car)"),
                Column("front", "Front at", "m", editable=False, tip="the car's front, behind the train's front"),
                Column("length", "Length", "m", editable=False))

    def rows(self, project) -> list:
        row = project.find("trains", self.editor.train_id) if self.editor.train_id else None
        cars = row.get("cars") if row else None
        return cars if isinstance(cars, list) else []

    def row_id(self, project, r):
        return f"car {r + 1}"

    def value(self, project, r, column):
        train = self.editor.drawing.train
        if column.key == "front":
            return float(train.positions[r]) if train is not None else None
        if column.key == "length":
            return float(train.cars[r].length) if train is not None else None
        car = self.rows(project)[r]
        return car.get(column.key) if isinstance(car, dict) else None

    def problems(self, controller, r):
        out: dict[str, str] = {}
        for p in self.editor.drawing.problems:
            if p.table == "trains" and p.field == "cars" and p.path[:1] == (("car", r),):
                key = p.path[1] if len(p.path) > 1 and p.path[1] in ("vehicle", "gap") else ""
                out[key] = f"{out[key]}\n{p.message}" if key in out else p.message
        return out

    def set_values(self, project, edits):
        """Cells of existing cars are SetCells; a paste past the last car adds cars (with the
        pasted vehicle, else the one chosen for Add car) and sets the whole car list."""
        tid, cars = self.editor.train_id, self.rows(project)
        if all(r < len(cars) for r, _, _ in edits):
            cells = [SetCell("trains", tid, ("cars", r, c.key), v) for r, c, v in edits]
            return cells[0] if len(cells) == 1 else Macro(f"Edit {len(cells)} cars of {tid}", cells)
        new = copy.deepcopy(cars)
        for r, column, value in edits:
            while r >= len(new):
                new.append({"vehicle": self.editor.vehicle_to_add(), "gap": 0.0})
            if value is UNSET:
                new[r].pop(column.key, None)
            else:
                new[r][column.key] = value
        return whole("trains", tid, "cars", new, f"Paste {len(edits)} cells into train {tid}")

    def insert(self, project, index, n):
        vehicle = self.editor.vehicle_to_add()
        if vehicle is None:
            return None
        tid = self.editor.train_id
        return Macro(f"Add {n} cars to {tid}", [AddCarToTrain(tid, vehicle, 0.0, index + k) for k in range(n)])

    def delete(self, project, rows):
        tid = self.editor.train_id
        return Macro(f"Remove {len(rows)} cars from {tid}", [RemoveCarFromTrain(tid, r) for r in sorted(rows)[::-1]])


class _VehicleChoice(QStyledItemDelegate):
    """Edits the vehicle column with a combo box of the project's vehicle ids."""

    def __init__(self, controller, parent=None):
        super().__init__(parent)
        self.controller = controller

    def createEditor(self, parent, option, index):  # noqa: N802 - Qt
        combo = QComboBox(parent)
        combo.addItems([i for i in self.controller.project.ids("vehicles") if isinstance(i, str)])
        return combo

    def setEditorData(self, editor, index):  # noqa: N802 - Qt
        editor.setCurrentText(index.data(Qt.EditRole) or "")

    def setModelData(self, editor, model, index):  # noqa: N802 - Qt
        model.setData(index, editor.currentText(), Qt.EditRole)


class TrainEditor(LazyRefresh, RowEditor, QWidget):
    """Edit the trains of the document (see the module docstring).

    ``train_id`` is the train shown; ``cars_view`` the cars table; ``drawing`` the side view
    of the whole train; ``summary`` the label with the total length and axle count.
    """

    table = "trains"
    shows = ("trains", "vehicles")

    def __init__(self, controller, parent=None):
        super().__init__(parent)
        self.controller = controller
        ids = controller.project.ids("trains")
        self.train_id: str | None = ids[0] if ids else None

        self.chooser = QComboBox()
        self.chooser.activated.connect(lambda i: self.choose(self.chooser.itemText(i)))
        self.vehicle = QComboBox()
        self.vehicle.setToolTip("the vehicle Add car adds")
        buttons = {}
        for name, text, slot in (("new", "New train", self.new_train), ("add", "Add car", self.add_car),
                                 ("remove", "Remove", self.remove_selected),
                                 ("up", "Up", lambda: self.move_selected(-1)),
                                 ("down", "Down", lambda: self.move_selected(1))):
            buttons[name] = QPushButton(text)
            buttons[name].clicked.connect(lambda _=False, f=slot: f())
        self.buttons = buttons

        self.drawing = TrainDrawing(controller, self.train_id)  # first: the table reads its train
        self.cars = CarRows(self)
        self.cars_view = TableView(TableModel(controller, self.cars, self))
        self.cars_view.setItemDelegateForColumn(0, _VehicleChoice(controller, self.cars_view))
        self.summary = QLabel()

        top = QHBoxLayout()
        top.addWidget(QLabel("Train"))
        top.addWidget(self.chooser, 1)
        top.addWidget(QLabel("Vehicle"))
        top.addWidget(self.vehicle, 1)
        for button in buttons.values():
            top.addWidget(button)
        upper = QWidget()
        column = QVBoxLayout(upper)
        column.setContentsMargins(0, 0, 0, 0)
        column.addWidget(self.cars_view, 1)
        column.addWidget(self.summary)
        split = QSplitter(Qt.Vertical)
        split.addWidget(upper)
        split.addWidget(self.drawing)
        layout = QVBoxLayout(self)
        layout.addLayout(top)
        layout.addWidget(split, 1)

        self.follow_document()
        self.refresh()

    # ---- what is shown ------------------------------------------------------------------------
    def set_train(self, train_id: str | None) -> None:
        self.train_id = train_id
        self.drawing.set_train(train_id)
        self.refresh()

    show_row = set_train

    def reset(self) -> None:
        """Another document: its first train, and its first vehicle for Add car."""
        self.vehicle.clear()
        super().reset()

    def refresh(self) -> None:
        project = self.controller.project
        ids = [i for i in project.ids("trains") if isinstance(i, str)]
        if self.train_id not in ids:
            self.train_id = ids[0] if ids else None
            self.drawing.set_train(self.train_id)
        fill_combo(self.chooser, ids, self.train_id)
        vehicles = [i for i in project.ids("vehicles") if isinstance(i, str)]
        fill_combo(self.vehicle, vehicles, self.vehicle.currentText() or (vehicles[0] if vehicles else None))
        for name, button in self.buttons.items():
            button.setEnabled(name == "new" or self.train_id is not None)
        self.cars_view.table_model().refresh()
        self.summary.setText(self.summary_text())

    def summary_text(self) -> str:
        """The cars, total length and axle count of the built train, or why it cannot be built."""
        train = self.drawing.train
        if train is None:
            return problems_text(self.drawing.problems)
        axles = train.n_wheels + train.force_x.size
        return f"{train.n_cars} car{'s' * (train.n_cars != 1)}, total length {train.length:.10g} m, {axles} axles"

    def axle_positions(self) -> np.ndarray:
        """The drawn wheels' and moving-force axles' x, m behind the train's front, sorted."""
        return self.drawing.axle_positions()

    def vehicle_to_add(self) -> str | None:
        return self.vehicle.currentText() or None

    # ---- edits --------------------------------------------------------------------------------
    def new_train(self) -> str | None:
        """Add a train of one car, the vehicle chosen next to Add car (none yet: an empty train, which
        validation flags until a car is added), and show it; returns its id (issue 13 item 2: the
        tab had no way to start a train but a spreadsheet row)."""
        rid = next_id(self.controller.project, self.table)
        vehicle_id = self.vehicle_to_add()
        row = {"id": rid, "cars": [] if vehicle_id is None else [{"vehicle": vehicle_id, "gap": 0.0}]}
        if not self.controller.push(InsertRows(self.table, None, [row])):
            return None
        self.choose(rid)
        return rid

    def add_car(self, vehicle_id: str | None = None, gap: float = 0.0, index: int | None = None) -> bool:
        """Add a car (default: the vehicle chosen next to Add car) at ``index`` (None: below the
        selected car, or at the rear)."""
        vehicle_id = vehicle_id or self.vehicle_to_add()
        if self.train_id is None or vehicle_id is None:
            return False
        if index is None:
            selected = self.cars_view.selected_rows()
            index = selected[-1] + 1 if selected else None
        return self.controller.push(AddCarToTrain(self.train_id, vehicle_id, gap, index))

    def remove_car(self, index: int) -> bool:
        """Remove car ``index`` (0: the front car)."""
        return self.train_id is not None and self.controller.push(RemoveCarFromTrain(self.train_id, index))

    def move_car(self, index: int, delta: int) -> bool:
        """Move car ``index`` by ``delta`` places (−1: one towards the front); it keeps its gap."""
        n = len(self.cars.rows(self.controller.project))
        if self.train_id is None or not (0 <= index < n and 0 <= index + delta < n) or delta == 0:
            return False
        done = self.controller.push(move_car_command(self.controller.project, self.train_id, index, index + delta))
        if done:
            self.cars_view.select_rows([index + delta])
        return done

    def remove_selected(self) -> bool:
        return self.cars_view.delete_selected()

    def move_selected(self, delta: int) -> bool:
        rows = self.cars_view.selected_rows()
        return len(rows) == 1 and self.move_car(rows[0], delta)
