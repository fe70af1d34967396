"""The project tree (left dock): every table with its row count and ids, the results, and the
problems count; and the properties panel (right dock): the fields of the selected row.

Clicking a table opens its spreadsheet (``tableActivated``); clicking a row
selects it everywhere (``controller.select``). Tables with more than
``MAX_CHILDREN`` rows list the first ones and say how many more there are.
A document opened (and New) shows the tables of at most ``EXPAND_ROWS`` rows
expanded and the larger ones (a mesh's joints and members) collapsed, nothing selected;
edits keep what the user expanded.
"""
from __future__ import annotations

import json

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QHeaderView, QLabel, QTableWidget, QTableWidgetItem, QTreeWidget, QTreeWidgetItem, \
    QVBoxLayout, QWidget

from projects.changes import EVERYTHING, Change
from projects.commands import ENTITY
from projects.document import TABLES

from .columns import TITLES

MAX_CHILDREN = 200
#: Tables of at most this many rows are shown expanded when a document is shown.
EXPAND_ROWS = 20
TABLE_ROLE = Qt.UserRole
ID_ROLE = Qt.UserRole + 1


class ProjectTree(QTreeWidget):
    """Tables → row ids, plus a Results entry; kept in step with the controller."""

    tableActivated = Signal(str)
    resultsActivated = Signal()

    def __init__(self, controller, parent=None):
        super().__init__(parent)
        self.controller = controller
        self.setHeaderHidden(True)
        self._tables: dict[str, QTreeWidgetItem] = {}
        for table in TABLES:
            item = QTreeWidgetItem([TITLES[table]])
            item.setData(0, TABLE_ROLE, table)
            self.addTopLevelItem(item)
            self._tables[table] = item
        self.results_item = QTreeWidgetItem(["Results"])
        self.addTopLevelItem(self.results_item)
        self._shown: dict[str, list] = {}
        self._bad: set = set()
        self.itemClicked.connect(self._clicked)
        controller.changed.connect(self.refresh)
        controller.replaced.connect(self.reset)
        controller.selectionChanged.connect(self._select)
        self.reset()

    def reset(self) -> None:
        """Show the controller's (new) document: small tables expanded, large ones collapsed
        (``EXPAND_ROWS``), nothing selected."""
        self.refresh()
        self.clearSelection()
        for table, item in self._tables.items():
            item.setExpanded(len(self.controller.project.ids(table)) <= EXPAND_ROWS)

    def refresh(self, change: Change = EVERYTHING) -> None:
        """Re-read the tables whose ids (or order, or problem marker) ``change`` may have altered."""
        project = self.controller.project
        bad = {p.table for p in self.controller.problems if p.table}
        for table, item in self._tables.items():
            if not change.table(table).ids_changed and (table in bad) == (table in self._bad):
                continue
            ids = [str(i) for i in project.ids(table)]
            marker = "  ⚠" if table in bad else ""
            item.setText(0, f"{TITLES[table]} ({len(ids)}){marker}")
            item.setForeground(0, Qt.darkRed if marker else Qt.black)
            shown = ids[:MAX_CHILDREN]
            if self._shown.get(table) == shown and item.childCount() == len(shown) + (len(ids) > MAX_CHILDREN):
                continue
            self._shown[table] = shown
            item.takeChildren()
            children = []
            for rid in shown:
                child = QTreeWidgetItem([rid])
                child.setData(0, TABLE_ROLE, table)
                child.setData(0, ID_ROLE, rid)
                children.append(child)
            if len(ids) > MAX_CHILDREN:
                more = QTreeWidgetItem([f"… {len(ids) - MAX_CHILDREN} more (see the spreadsheet)"])
                more.setData(0, TABLE_ROLE, table)
                children.append(more)
            item.addChildren(children)
        self._bad = bad

    def set_results_text(self, text: str) -> None:
        self.results_item.setText(0, text)

    def _clicked(self, item, _column) -> None:
        if item is self.results_item:
            self.resultsActivated.emit()
            return
        table, rid = item.data(0, TABLE_ROLE), item.data(0, ID_ROLE)
        self.tableActivated.emit(table)
        if rid is not None:
            self.controller.select(table, [rid], source=self)

    def _select(self, table, ids, source) -> None:
        if source is self or table not in self._tables:
            return
        parent = self._tables[table]
        wanted = set(ids)
        self.blockSignals(True)
        self.clearSelection()
        for k in range(parent.childCount()):
            child = parent.child(k)
            if child.data(0, ID_ROLE) in wanted:
                child.setSelected(True)
                self.scrollToItem(child)
        self.blockSignals(False)


class PropertiesPanel(QWidget):
    """The fields of the selected row (read-only here; edit in the spreadsheet or an editor),
    with the row's validation messages underneath."""

    def __init__(self, controller, parent=None):
        super().__init__(parent)
        self.controller = controller
        self.title = QLabel("Nothing selected")
        self.title.setStyleSheet("font-weight: bold")
        self.table = QTableWidget(0, 2)
        self.table.setHorizontalHeaderLabels(["Field", "Value"])
        self.table.horizontalHeader().setSectionResizeMode(1, QHeaderView.Stretch)
        self.table.verticalHeader().hide()
        self.table.setEditTriggers(QTableWidget.NoEditTriggers)
        self.problems = QLabel("")
        self.problems.setWordWrap(True)
        self.problems.setStyleSheet("color: #a00000")
        layout = QVBoxLayout(self)
        layout.addWidget(self.title)
        layout.addWidget(self.table)
        layout.addWidget(self.problems)
        controller.selectionChanged.connect(lambda *_: self.refresh())
        controller.changed.connect(self.refresh)

    def refresh(self, change: Change = EVERYTHING) -> None:
        """Show the selected row; a change that touches neither its table nor its problems is skipped."""
        table, ids = self.controller.selection
        if not (change | self.controller.problems_change).touches(table):
            return
        row = self.controller.project.find(table, ids[0]) if table and len(ids) == 1 else None
        if row is None:
            self.title.setText(f"{len(ids)} {TITLES.get(table, table).lower()} selected" if ids else "Nothing selected")
            self.table.setRowCount(0)
            self.problems.setText("")
            return
        self.title.setText(f"{ENTITY[table].capitalize()} {ids[0]}")
        items = [(k, v) for k, v in row.items()]
        self.table.setRowCount(len(items))
        for r, (k, v) in enumerate(items):
            text = v if isinstance(v, str) else json.dumps(v, ensure_ascii=False)
            if len(text) > 200:
                text = text[:200] + " …"
            self.table.setItem(r, 0, QTableWidgetItem(str(k)))
            self.table.setItem(r, 1, QTableWidgetItem(text))
        problems = self.controller.problems_of(table, ids[0])
        self.problems.setText("\n".join(f"{f or 'row'}: {m}" for f, m in problems.items()))
