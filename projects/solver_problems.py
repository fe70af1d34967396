"""Solver faults as project problems: which row, which field, where inside it.

The solver raises :class:`~solver.errors.SolverError` s whose :class:`~solver.errors.Fault` s
name an entity by kind and 0-based index (and label), a field by the solver's argument name,
and the item of a list. :func:`problems_of` turns them into :class:`~projects.errors.Problem` s
of the document, through the catalogue only:

* the kind gives the table: a spec's entity ("joint" → joints, "analysis" → analyses), or one
  of the solver's own kinds in :data:`ALIASES` ("truss" → members, "template" → vehicles, …);
* the index gives the row's id (:class:`Ids`, the maps of the structure that was built); rows
  that have no index (the analysis, its track, train, irregularity, the vehicle being built)
  are the ones being compiled, also in :class:`Ids`;
* the argument name gives the document field, and the item the path inside it
  (:func:`document_field`: the catalogue's ``Field.solver`` names);
* a kind that is an item of a list field of a row (:data:`ITEMS`: an other train of an analysis)
  is put on that field of the row being compiled, its index giving the item and its argument name
  the item's field (``other_trains`` → other train 2: speed);
* the message is the fault's (a custom vehicle's structure problem names the table, row and
  field in front, as validation's do). Nothing reads the message text.
"""
from __future__ import annotations

from dataclasses import dataclass, field as dataclass_field

from solver.errors import Fault, SolverError
from solver.structure import KINDS

from .catalogue import DAMPING, TABLE_SPECS
from .errors import Problem, render_path
from .fields import ListOf, Object, Spec

#: Solver kinds that are no spec's entity → (table, the row's field that holds them, or None: the
#: row's fields map by name). A template's problems and its rigid bodies' are the vehicle row's;
#: a modal model is the analysis's ``bridge`` (a field of the analysis spec, so None here); a
#: spectrum is a psd irregularity's; the sweep's own kinds are the analysis's ``sweep``.
ALIASES: dict[str, tuple[str, str | None]] = {
    "template": ("vehicles", None), "body": ("vehicles", "parameters"), "point body": ("vehicles", "parameters"),
    "spectrum": ("irregularities", None), "modal": ("analyses", None), "sweep": ("analyses", "sweep"),
    "static crawl": ("analyses", "sweep"), "lowpass": ("analyses", "sweep"), "damping": ("analyses", "sweep"),
}
#: Solver kinds that are the items of a list field of a row → (table, that field, a list of objects):
#: a fault's index is the item's position (0-based).
ITEMS: dict[str, tuple[str, str]] = {"other train": ("analyses", "other_trains")}
#: The structure's model-wide settings → the project field.
SETTINGS = {"self-weight": "self_weight", "Rayleigh damping": "damping"}
#: Structure kind (:data:`solver.structure.KINDS`) → its table; truss members are ``members`` rows.
STRUCTURE_KINDS = {kind: "members" if kind == "truss" else
                   next(t for t, spec in TABLE_SPECS.items() if spec.entity == kind) for kind in KINDS}


def document_field(specs, solver_field: str | None, item: int | None = None) -> tuple[str | None, tuple]:
    """(field, path): the document field of the first of ``specs`` that the solver argument
    ``solver_field`` feeds, and the path inside it — a nested object's key, a list's item as
    (noun, ``item``), a template parameter's name in ``parameters`` — or (None, ()) if none."""
    if solver_field is None:
        return None, ()
    for spec in specs:
        for key, f in spec.fields.items():
            if solver_field in f.solver_names:
                return key, _inside(f, solver_field, item)
        for key, f in spec.fields.items():  # a field of the objects of a list field (a car's gap)
            if isinstance(f.check, ListOf) and isinstance(f.check.item, Object):
                inner, path = document_field([f.check.item.spec], solver_field)
                if inner is not None:
                    return key, (*(((f.check.noun, item),) if item is not None else ()), inner, *path)
    return None, ()


def _inside(f, solver_field: str, item: int | None) -> tuple:
    """The path inside field ``f`` of what ``solver_field`` (and ``item``) name."""
    if isinstance(f.check, Object):
        key, path = document_field([f.check.spec], solver_field, item)
        return (key, *path) if key is not None else ()
    if isinstance(f.check, ListOf):
        return ((f.check.noun, item),) if item is not None else ()
    if f.check.json.get("type") == "object":  # named values: a template's parameters
        return (solver_field,)
    return ()


@dataclass(frozen=True)
class Ids:
    """What the solver's indices of one build are in the document.

    structure : solver kind → the user id of each index, of the structure that was built (the
        bridge's, or a custom vehicle's).
    rows : table → the id of the row being compiled there (the analysis, its track, train,
        irregularity; the vehicle being built): faults of those kinds carry no index.
    vehicle : the custom vehicle whose structure was built (its structure's problems are put on
        its ``structure`` field, naming the table, row and field), None for the bridge.
    cars : the vehicle id of each car of the trains, train by train (a "vehicle" fault's index is its
        car); "" for a car with no vehicle row (a library train's).
    """

    structure: dict[str, list] = dataclass_field(default_factory=dict)
    rows: dict[str, str] = dataclass_field(default_factory=dict)
    vehicle: str | None = None
    cars: tuple[str, ...] = ()

    def structure_id(self, kind: str, index: int | None) -> str | None:
        names = self.structure.get(kind, ())
        return names[index] if index is not None and 0 <= index < len(names) else None


def _structure_problem(fault: Fault, ids: Ids) -> Problem:
    table = STRUCTURE_KINDS[fault.entity]
    spec = TABLE_SPECS[table]
    row = ids.structure_id(fault.entity, fault.index)
    key, path = document_field([spec], fault.field, fault.item)
    if row is None:  # an index no row has (a reference to a joint that is not there)
        where = f"{fault.entity} {fault.index}" if fault.index is not None else fault.entity
        return _on(ids, ("vehicles", ids.vehicle, "structure") if ids.vehicle else ("project", None, None),
                   f"{where}: {fault.message}")
    if ids.vehicle is not None:  # the message names the place in the structure, as validation's do
        where = (table, (spec.entity, row), *((key,) if key else ()))
        return Problem("vehicle", ids.vehicle, "structure", f"{render_path(where)}: {fault.message}", "vehicles",
                       (*where, *path))
    return Problem(spec.entity, row, key, fault.message, table, path)


def _item_problem(fault: Fault, ids: Ids, owner: tuple) -> Problem:
    """The problem of a fault on an item of a list field (:data:`ITEMS`), the message naming the item
    and its field in front (as validation's do: "other train 2: speed: …")."""
    table, key = ITEMS[fault.entity]
    spec, row = TABLE_SPECS[table], ids.rows.get(table)
    listing = spec.fields[key].check
    if row is None or fault.index is None:
        return _on(ids, owner, str(fault))
    inner, path = document_field([listing.item.spec], fault.field, fault.item)
    where = ((listing.noun, fault.index), *((inner,) if inner else ()))
    return Problem(spec.entity, row, key, f"{render_path(where)}: {fault.message}", table, (*where, *path))


def _on(ids: Ids, owner: tuple, reason: str) -> Problem:
    table, row, field = owner
    entity = TABLE_SPECS[table].entity if table in TABLE_SPECS else "project"
    return Problem(entity, row, field, reason, table if table in TABLE_SPECS else None)


def problem_of(fault: Fault, ids: Ids, owner: tuple[str, str | None, str | None]) -> Problem:
    """The problem of one fault (module docstring); ``owner`` = (table, id, field) takes the faults
    that name nothing of the document (a run that diverged, a fault without an entity)."""
    kind = fault.entity
    if kind in SETTINGS:
        key, path = document_field([DAMPING], fault.field) if kind == "Rayleigh damping" else (None, ())
        return Problem("project", None, SETTINGS[kind], fault.message, None, (key, *path) if key else ())
    if kind in STRUCTURE_KINDS:
        return _structure_problem(fault, ids)
    if kind in ITEMS:
        return _item_problem(fault, ids, owner)
    table, holder = ALIASES.get(kind, (None, None))
    if table is None:
        table = next((t for t, spec in TABLE_SPECS.items() if spec.entity == kind), None)
    row = ids.rows.get(table)
    if kind == "vehicle":  # the car of a train (index), or the vehicle by its name (= its id)
        cars = ids.cars
        known = fault.index is not None and fault.index < len(cars) and cars[fault.index]  # "": a library car
        row = cars[fault.index] if known else fault.label or row
    if table is None or row is None:
        return _on(ids, owner, str(fault) if kind else fault.message)
    kind_spec = TABLE_SPECS[table]
    if holder is not None:
        key, path = holder, ()
    else:
        specs = [kind_spec] if isinstance(kind_spec, Spec) else list(dict.fromkeys(kind_spec.specs.values()))
        key, path = document_field(specs, fault.field, fault.item)
    return Problem(kind_spec.entity, row, key, fault.message, table, path)


def problems_of(error: SolverError, ids: Ids, owner: tuple[str, str | None, str | None]) -> list[Problem]:
    """Every fault of ``error`` as a problem of the document (see :func:`problem_of`)."""
    return [problem_of(f, ids, owner) for f in error.faults]
