"""Spreadsheets over a list kept as one JSON value of the document (Qt-free rows adapters).

Some tables are not project tables but one list value: a top-level setting (the design limits), a
list inside an analysis row (its sweep's variants and sections, its other trains). Commands edit
the project's tables by row, so every edit of such a table — a cell, a paste, an insert, a delete —
is one command setting the whole list (:meth:`WholeList._store`), wrapped in a
:class:`~projects.commands.Macro` so that edits of different cells stay separate undo steps.

:class:`WholeList` is the general adapter; :class:`RowList` one for a list at a path inside the row
an editor shows, whose cells are tinted with the validator's problems inside the list.
"""
from __future__ import annotations

import copy

from projects.commands import UNSET, Macro

from .table_model import RowsAdapter, get_path

__all__ = ["WholeList", "RowList", "new_id"]


def new_id(rows, noun: str) -> str:
    """The first of "noun 1", "noun 2", … that no row has as its id."""
    used = {r.get("id") for r in rows}
    return next(f"{noun} {k}" for k in range(1, len(rows) + 2) if f"{noun} {k}" not in used)


class WholeList(RowsAdapter):
    """Rows kept as one JSON list in the document: every edit is one command setting the whole list
    (:meth:`_store`), wrapped in a :class:`Macro` so that edits of different cells stay separate undo
    steps. ``noun`` names a row in the undo texts; :meth:`new_row` is what an inserted (or
    pasted-past-the-end) row starts as."""

    can_insert = True
    noun = "row"

    def new_row(self, project, rows: list) -> dict:
        return {"id": new_id(rows, self.noun)}

    def label(self, row: dict, r: int) -> str:
        """How the undo texts name row ``r``: its id."""
        return str(row.get("id"))

    def _store(self, text: str, rows: list):
        raise NotImplementedError

    def set_values(self, project, edits):
        rows = copy.deepcopy(self.rows(project))
        for r, column, value in edits:
            while r >= len(rows):
                rows.append(self.new_row(project, rows))
            if value is UNSET:
                rows[r].pop(column.key, None)
            else:
                rows[r][column.key] = value
        what = f"{edits[0][1].header} of {self.noun} {self.label(rows[edits[0][0]], edits[0][0])}" if len(edits) == 1 \
            else f"{len(edits)} cells of the {self.noun}s"
        return self._store(f"Set {what}", rows)

    def insert(self, project, index, n):
        rows = copy.deepcopy(self.rows(project))
        for k in range(n):
            rows.insert(index + k, self.new_row(project, rows))
        return self._store(f"Insert {n} {self.noun}{'s' if n != 1 else ''}", rows)

    def delete(self, project, rows):
        gone = set(rows)
        kept = [copy.deepcopy(row) for k, row in enumerate(self.rows(project)) if k not in gone]
        return self._store(f"Delete {len(gone)} {self.noun}{'s' if len(gone) != 1 else ''}", kept)


class RowList(WholeList):
    """The list at ``path`` (a field, then keys inside it: ``("sweep", "variants")``,
    ``("other_trains",)``) inside the row of table ``owner`` that an editor shows.

    ``row()`` gives that row (None: no rows); ``command(value)`` is the command storing the list
    (``UNSET``: removing it; None: nothing to do). Deleting the last row removes the list. A cell's
    tint and tooltip are the validator's problem with it: a problem of that row on field
    ``path[0]`` whose path goes on with ``path[1:]``, then the item (noun, r), then the item's field
    (a problem of the whole item goes on the first column)."""

    owner = "analyses"
    path: tuple = ()

    def __init__(self, row, command):
        self.row, self.command = row, command

    def rows(self, project) -> list:
        rows = get_path(self.row() or {}, self.path)
        return rows if isinstance(rows, list) else []

    def row_id(self, project, r: int):
        return None

    def label(self, row: dict, r: int) -> str:
        """Its id, if it has one; else its number from 1 ("section 2", as the validator says)."""
        return str(row["id"]) if isinstance(row.get("id"), str) else str(r + 1)

    def problems(self, controller, r):
        """{field: message} of the validator's problems inside item ``r``."""
        owner_id = (self.row() or {}).get("id")
        field, inner = self.path[0], tuple(self.path[1:])
        n = len(inner)
        out = {}
        for p in controller.problems:
            path = tuple(p.path)
            if (p.table, p.id, p.field) != (self.owner, owner_id, field) or path[:n] != inner or len(path) <= n:
                continue
            item = path[n]
            if not (isinstance(item, tuple) and len(item) == 2 and item[1] == r):
                continue
            key = path[n + 1] if len(path) > n + 1 and isinstance(path[n + 1], str) else self.columns[0].key
            out[key] = "\n".join(filter(None, (out.get(key), p.message)))
        return out

    def _store(self, text: str, rows: list):
        command = self.command(rows or UNSET)
        return None if command is None else Macro(text, [command])
