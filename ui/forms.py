"""Small form widgets shared by the editors: one-value line edits, choice combos, and a grid of
labelled fields each with an inline red message line (validation text or a refused entry; no dialogs).

Line edits parse through :class:`ui.table_model.Column` — the same parsers as the spreadsheets, so
numbers are read independently of the OS locale (``.`` decimal, a lone ``,`` accepted) and an empty
optional field becomes ``UNSET`` (the field is removed and its default applies).

The widgets never edit the document: they emit ``committed(value)`` with the parsed value (or
``refused(message)`` for text that does not parse) and the editor turns that into a command. Showing
a value read from the document (``show_value``) never emits.
"""
from __future__ import annotations

from typing import Any, Sequence

from PySide6.QtCore import Signal
from PySide6.QtWidgets import QComboBox, QGridLayout, QLabel, QLineEdit, QWidget

from projects.changes import EVERYTHING, Change
from projects.commands import UNSET, Macro, SetCell

from .table_model import Column, get_path

MESSAGE_STYLE = "color: #b00000;"


class LazyRefresh:
    """Mixin (put it before QWidget) for a view that re-reads the document: connect
    ``controller.changed`` to :meth:`document_changed` instead of ``refresh``. The view refreshes
    at once when it is on screen, or when its window is not shown at all (scripts, tests); a view
    hidden inside a shown window (another tab) refreshes when it is next shown. An edit then
    costs only what is on screen.

    ``shows`` names the tables and settings the view reads (None: the whole document); a change
    that touches none of them, nor the problems of their rows (``controller.problems_change``), is
    skipped — it leaves a pending refresh pending.
    """

    shows: tuple[str, ...] | None = None
    _refresh_pending = False

    def document_changed(self, change: Change = EVERYTHING) -> None:
        if self.shows is not None:
            touched = change | self.controller.problems_change
            if not any(touched.touches(name) for name in self.shows):
                return
        if self.isVisible() or not self.window().isVisible():
            self._refresh_pending = False
            self.refresh()
        else:
            self._refresh_pending = True

    def showEvent(self, event):  # noqa: N802 - Qt
        super().showEvent(event)
        if self._refresh_pending:
            self._refresh_pending = False
            self.refresh()


class RowEditor:
    """Mixin for an editor that shows one row of ``table`` at a time (put it before QWidget).

    The subclass sets ``table`` and implements ``show_row(row_id)``; :meth:`follow_document`
    (called once the widgets are built) makes the editor re-read the document on every change
    (``document_changed``, :class:`LazyRefresh`), start afresh on another document (:meth:`reset`)
    and show the row selected elsewhere (:meth:`follow_selection`: project tree, spreadsheets,
    model view); :meth:`choose` shows a row picked in the editor and selects it everywhere.
    """

    table: str = ""

    def show_row(self, row_id) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def follow_document(self) -> None:
        """Follow the controller's document: its changes, its replacement and the shared selection."""
        self.controller.changed.connect(self.document_changed)
        self.controller.replaced.connect(self.reset)
        self.controller.selectionChanged.connect(self.follow_selection)

    def reset(self) -> None:
        """Another document (New, Open): show its first row, as an editor just opened on it does (a
        subclass also forgets what it keeps of the last document: a preview, a plot's zoom)."""
        self.show_row(None)

    def follow_selection(self, table: str, ids: list, source) -> None:
        if (table == self.table and len(ids) == 1 and source is not self
                and ids[0] in self.controller.project.ids(table)):
            self.show_row(ids[0])

    def choose(self, row_id) -> None:
        self.show_row(row_id)
        self.controller.select(self.table, [row_id], self)


def set_fields(controller, table: str, row_id, changes: dict) -> bool:
    """Push ``changes`` {field or path: value or UNSET} of one row as one undo step (one SetCell, or
    a Macro of several); fields already holding the value are left out. False if nothing was pushed.

    Consecutive SetCells of the same field merge into one undo step (as typing in one cell does);
    a Macro never merges."""
    row = controller.project.find(table, row_id)
    if row is None:
        return False
    commands = [SetCell(table, row_id, field, value) for field, value in changes.items()
                if get_path(row, field if isinstance(field, tuple) else (field,), UNSET) != value]
    if not commands:
        return False
    if len(commands) == 1:
        return controller.push(commands[0])
    prefix = f"Set {table} {row_id} "
    return controller.push(Macro(prefix + ", ".join(c.text.removeprefix(prefix) for c in commands), commands))


class ValueEdit(QLineEdit):
    """A line edit for one value, parsed and formatted by ``column`` (kind, unit, optional).

    Signals: ``committed(object)`` — the parsed value (``UNSET`` for an empty optional field) when
    the user finishes editing text that differs from what is shown; ``refused(str)`` — why the
    text does not parse (the document is left as it is).
    """

    committed = Signal(object)
    refused = Signal(str)

    def __init__(self, column: Column, placeholder: str = "", parent=None):
        super().__init__(parent)
        self.column = column
        self._shown = ""
        self.setPlaceholderText(placeholder)
        if column.tip:
            self.setToolTip(column.tip)
        self.editingFinished.connect(self.commit)

    def show_value(self, value) -> None:
        """Show a value from the document (does not emit)."""
        self._shown = self.column.format(value)
        self.setText(self._shown)

    def value(self):
        """The parsed text (raises ValueError naming the field)."""
        try:
            return self.column.parse(self.text())
        except ValueError as error:
            raise ValueError(f"{self.column.header}: {error}") from None

    def commit(self) -> None:
        """Emit ``committed`` (or ``refused``) for the text, unless it is what is shown already."""
        if self.text().strip() == self._shown:
            return
        try:
            value = self.value()
        except ValueError as error:
            self.refused.emit(str(error))
            return
        self.committed.emit(value)


class ChoiceEdit(QComboBox):
    """A combo box of ``(label, value)`` choices; ``committed(value)`` when the user picks one."""

    committed = Signal(object)

    def __init__(self, choices: Sequence[tuple[str, Any]] = (), parent=None):
        super().__init__(parent)
        self.set_choices(choices)
        self.activated.connect(lambda index: self.committed.emit(self.itemData(index)))

    def set_choices(self, choices: Sequence[tuple[str, Any]], current=None) -> None:
        """Replace the choices (does not emit). A ``current`` value not among them (a reference to a
        row that does not exist) is shown as ``'value' (missing)`` so its message makes sense."""
        self.blockSignals(True)
        self.clear()
        for label, value in choices:
            self.addItem(label, value)
        if current is not None and self.findData(current) < 0:
            self.addItem(f"'{current}' (missing)", current)
        self.blockSignals(False)
        self.show_value(current)

    def show_value(self, value) -> None:
        """Select the choice of ``value`` (does not emit)."""
        self.blockSignals(True)
        self.setCurrentIndex(self.findData(value))
        self.blockSignals(False)

    def value(self):
        return self.currentData()

    def choose(self, value) -> None:
        """Select ``value`` and emit ``committed`` as if the user had picked it."""
        index = self.findData(value)
        if index < 0:
            raise ValueError(f"{value!r} is not a choice")
        self.setCurrentIndex(index)
        self.activated.emit(index)


class FormGrid(QWidget):
    """Rows ``label | widget | unit``, each field followed by a red message line (hidden when empty).

    ``show_problems(problems)`` shows ``controller.problems_of(...)`` by field; a refused entry of a
    widget added with a field shows in that field's line until the next ``show_problems``.
    """

    def __init__(self, parent=None):
        super().__init__(parent)
        self.grid = QGridLayout(self)
        self.grid.setContentsMargins(0, 0, 0, 0)
        self.messages: dict[str, QLabel] = {}

    def add(self, label: str, widget: QWidget, unit: str = "", field: str | None = None,
            message: bool = True) -> QWidget:
        """Add a row; with ``field``, route the widget's refusals to that field's message line and
        (``message=True``) put the line under this row. Returns ``widget``."""
        row = self.grid.rowCount()
        self.grid.addWidget(QLabel(label), row, 0)
        self.grid.addWidget(widget, row, 1)
        if unit:
            self.grid.addWidget(QLabel(unit), row, 2)
        if field is not None:
            if isinstance(widget, ValueEdit):
                widget.refused.connect(lambda text, f=field: self.show_message(f, text))
            if message:
                line = QLabel()
                line.setStyleSheet(MESSAGE_STYLE)
                line.setWordWrap(True)
                line.hide()
                self.grid.addWidget(line, row + 1, 1, 1, 2)
                self.messages[field] = line
        return widget

    def show_message(self, field: str, text: str) -> None:
        line = self.messages[field]
        line.setText(text)
        line.setVisible(bool(text))

    def show_problems(self, problems: dict[str, str]) -> None:
        """Show each field's validation message (clears the others)."""
        for field in self.messages:
            self.show_message(field, problems.get(field, ""))
