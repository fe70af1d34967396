"""EN 1990 Annex A2 / EN 1991-2 design checks of a speed sweep (docs/project-format.md, "Design limits").

:func:`limits_of` reads the project's ``design_limits`` table (absent: the defaults of
:func:`default_limit_ids`, from :data:`solver.design_checks.DEFAULT_LIMITS`, chosen by the site:
the deck-acceleration limit by ``assessment.track_type``, the deck-twist limit by ``line_speed``)
as :class:`~solver.design_checks.Limit` records; :func:`check_sweep` turns the cases of a
:class:`~projects.sweep.SweepResult` into rows for :func:`solver.design_checks.check`, with its
bridge-level values (:attr:`~projects.sweep.SweepResult.bridge`) checked once each, and returns one
:class:`~solver.design_checks.CheckResult` per limit (name, pass / fail / not applicable, value,
limit, unit, governing train, speed m/s, location joint id, source, note, and the governing bridge
variant of a sweep with variants); :func:`checks_to_csv` writes them with unit-labelled headers (a
"governing variant" column only when a check names one, so a sweep without variants writes what it
wrote before).

Rows given to the solver, one per case (SI units; a quantity is left out of a row where there is
nothing to measure, e.g. no car body): train, speed, the case's bridge variant (None: the nominal
model), the value of every metric a limit quantity bounds, under
that quantity's name (:data:`solver.metrics.METRICS`: ``deck_acceleration`` m/s² located at the
deck joint where it peaks, ``car_body_acceleration`` m/s², ``wheel_unloading`` ΔQ/Q, …). The project's
``line_speed`` (km/h) is given to the check in m/s: speeds above 1.2 × it are left out and the speed
range is checked.

Bridge-level limits (one value per sweep, measured on the nominal model: no train, speed or
variant; location the joint id): the first
lateral frequency ≥ 1.2 Hz, the deflection δ/L ≤ 1/600 and the deck twist by line speed (4.5 /
3.0 / 1.5 mm per 3 m; the strictest without a line speed), all EN 1990 A2.4.4 (to verify). A
bridge value that could not be computed gives a *not applicable* result (``passed`` None), never
a pass; :func:`any_failed` counts only the checks that failed.
"""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

from solver.design_checks import DECK_ACCELERATION_LIMITS, DEFAULT_LIMITS, CheckResult, Limit, check, twist_limit_key
from solver.metrics import BRIDGE_METRICS, METRICS, limit_bound

from .assessment import assessment_of
from .document import Project
from .catalogue import LIMIT_QUANTITIES

__all__ = ["default_limit_ids", "limits_of", "line_speed_of", "check_sweep", "check_cases", "checks_to_csv",
           "any_failed"]

#: The default limits that do not depend on the site: keys of ``DEFAULT_LIMITS`` ("very good"
#: comfort, the speed range — checked only with a ``line_speed`` —, the lateral frequency and the
#: deflection); :func:`default_limit_ids` adds the deck acceleration and the twist.
SITE_INDEPENDENT_IDS = ("comfort_very_good", "speed_range", "lateral_frequency", "deflection")
#: m/s per km/h.
_KMH = 1.0 / 3.6
#: Source of a project row that gives none.
PROJECT_SOURCE = "project design_limits"


def default_limit_ids(project: Project) -> tuple[str, ...]:
    """The keys of ``DEFAULT_LIMITS`` used when the project has no ``design_limits`` table: the deck
    acceleration of its track form (``assessment.track_type``: 3.5 m/s² ballasted, 5.0 m/s² direct
    fastening), the :data:`SITE_INDEPENDENT_IDS`, and the deck twist of its maximum line speed
    (:func:`solver.design_checks.twist_limit_key`; the strictest, 1.5 mm, without one)."""
    track = DECK_ACCELERATION_LIMITS[assessment_of(project).track_type]
    return (track, *SITE_INDEPENDENT_IDS, twist_limit_key(line_speed_of(project)))


#: What the default deck-twist limit's name says when the project has no line speed.
NO_LINE_SPEED = " (no line speed given: the strictest)"


def _site_named(limit: Limit, project: Project) -> Limit:
    """A default limit, its name saying when the site did not choose it (the twist limit without a
    line speed is the strictest)."""
    if limit.quantity == "deck_twist" and line_speed_of(project) is None:
        return replace(limit, name=limit.name + NO_LINE_SPEED)
    return limit


def limits_of(project: Project) -> list[Limit]:
    """The limits of the project's ``design_limits`` rows (name = row id; unit = the row's, else the
    quantity's SI unit; source = the row's, else ``"project design_limits"``; bound = the quantity's,
    :func:`solver.metrics.limit_bound`: from below for the lateral frequency), or the defaults
    (:func:`default_limit_ids`) when the table is absent. An empty table means no limits.
    The project is assumed valid (:func:`projects.validation.check`)."""
    rows = project.data.get("design_limits")
    if rows is None:
        return [_site_named(DEFAULT_LIMITS[k], project) for k in default_limit_ids(project)]
    return [Limit(str(r["id"]), str(r["quantity"]), float(r["limit"]),
                  r.get("unit") or LIMIT_QUANTITIES[r["quantity"]][0], r.get("source") or PROJECT_SOURCE,
                  bound=limit_bound(str(r["quantity"])))
            for r in rows]


def line_speed_of(project: Project) -> float | None:
    """The project's ``line_speed`` in m/s (it is given in km/h), or None."""
    v = project.data.get("line_speed")
    return None if v is None else float(v) * _KMH


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def _rows(cases) -> list[dict]:
    """One row per case for :func:`solver.design_checks.check`: train, speed (m/s), bridge variant
    (None: the nominal model), and for every metric that a limit quantity bounds
    (:attr:`solver.metrics.Metric.limits`) its value under the quantity's name where the case
    measured it, with its location in ``locations``."""
    rows = []
    for c in cases:
        row = {"train": c.train, "speed": float(c.speed), "variant": c.variant, "locations": {}}
        for key, metric in METRICS.items():
            value = c.values[key]
            for quantity in metric.limits if _finite(value) else ():
                row[quantity] = float(value)
                row["locations"][quantity] = c.locations.get(key)
        rows.append(row)
    return rows


def _bridge_rows(bridge) -> dict:
    """{limit quantity: bridge row of :func:`solver.design_checks.check`} of bridge values {key:
    :class:`~projects.sweep.cases.BridgeValue`} (none for None)."""
    bridge = bridge or {}
    return {q: bridge[key].row() for key, metric in BRIDGE_METRICS.items() if key in bridge for q in metric.limits}


def check_sweep(project: Project, sweep_result, limits=None) -> list[CheckResult]:
    """One result per limit (``limits``: default :func:`limits_of` the project) over the sweep's
    cases and bridge values, in the limits' order; limits on a quantity nothing measured (no car
    body, no wheels, no bridge values) and the speed range without a ``line_speed`` are left out.
    ``location`` is where the governing case's metric occurs (a deck joint id for the deck
    acceleration; None for metrics with no location), or the joint of a bridge value; ``variant``
    the governing case's bridge variant (None without variants, and for the bridge values). A bridge
    value that could not be computed is *not applicable* (``passed`` None, ``note`` says why)."""
    return check_cases(project, sweep_result.cases, getattr(sweep_result, "bridge", None), limits)


def check_cases(project: Project, cases, bridge=None, limits=None) -> list[CheckResult]:
    """:func:`check_sweep` of :class:`~projects.sweep.cases.CaseResult` s and bridge values {key:
    :class:`~projects.sweep.cases.BridgeValue`} (None: none) — a sweep's, or one run's
    (:mod:`projects.run_checks`)."""
    limits = limits_of(project) if limits is None else list(limits)
    rows = _rows(cases)
    if not rows or not limits:
        return []
    return check(rows, limits, line_speed_of(project), _bridge_rows(bridge))


def any_failed(results) -> bool:
    """Whether a check failed (one that is not applicable has not)."""
    return any(r.failed for r in results)


#: CSV columns: header (with unit) → value of a CheckResult (the variant's only with variants: :func:`checks_to_csv`).
_CSV_COLUMNS = {
    "check": lambda r: r.name,
    "result": lambda r: r.status,
    "value": lambda r: "" if r.passed is None else r.value,
    "limit": lambda r: r.limit,
    "unit (value, limit)": lambda r: r.unit,
    "governing train": lambda r: r.train or "",
    "governing variant": lambda r: r.variant or "",
    "speed (m/s)": lambda r: "" if r.speed is None else r.speed,
    "speed (km/h)": lambda r: "" if r.speed is None else r.speed / _KMH,
    "location (joint)": lambda r: "" if r.location is None else r.location,
    "source": lambda r: r.source,
    "note": lambda r: r.note,
}


#: The CSV column of the governing bridge variant: only when a check names one.
_VARIANT_COLUMN = "governing variant"


def checks_to_csv(results, path) -> Path:
    """One row per check, unit-labelled headers (UTF-8 with BOM, atomic, as the sweep CSV); the
    governing variant's column only when a check names one; returns the path."""
    from .results_io import write_series_csv

    variants = any(r.variant is not None for r in results)
    return write_series_csv(path, {h: [f(r) for r in results] for h, f in _CSV_COLUMNS.items()
                                   if variants or h != _VARIANT_COLUMN})
