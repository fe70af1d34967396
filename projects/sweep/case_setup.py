"""One case's project and compiled analysis: the analysis set to the case's train and speed (a
project train, or a library train ``HSLM-A1`` … ``HSLM-A10`` put in the place of the analysis's own
train), its bridge variant and damping (:class:`CaseSetup`), the deck joints it is measured on, and
those joints added to its outputs.

**Variant** (:func:`variant_text`, a :class:`~projects.sweep.cases.Variant`): the project with the
``w`` of every member load marked ``mass`` (superimposed dead load: ballast, track) times the mass
factor — its weight and its mass |w|/g —, and every material's ``E`` and ``G`` (when given; else
G = E/2.6 follows E) times the stiffness factor. Other masses (self-weight, joint masses), springs,
dashpots and the vehicles are not changed.

**EN damping** (:class:`CaseDamping`, EN 1991-2 6.4.6.3.1 and Table 6.6, to verify): a modal bridge
gets ζ + Δζ in every kept mode (``bridge.zeta``: :class:`solver.ModalModel` replaces the Rayleigh
damping, keeps the dashpots); a full model gets Rayleigh damping with ζ + Δζ at n₀ and at the EN
frequency limit of its variant (the project's ``damping``, replaced; dashpots kept). Rayleigh
damping is below ζ between the two frequencies and above it outside: the modes that count for the
deck acceleration (n₀ … the limit) get at most the standard's lower limit, which is conservative
for the resonant response; modes below n₀ (lateral, torsional) and above the limit are damped more.
That this is acceptable practice for EN 1991-2 §6.4.6 is **to verify**.

Shared by the coupled runs (:mod:`projects.sweep.coupled`), the fast path
(:mod:`projects.sweep.fast`), the static reference (:mod:`projects.sweep.en`) and the GUI's
"open a case" (``ui/run_worker.py``).
"""
from __future__ import annotations

import dataclasses
import json
import math

from solver.metrics import Measure

from ..document import Project
from ..errors import Problem, ProjectError
from ..catalogue import LIBRARY_TRAINS
from .cases import NOMINAL, Variant, analysis_row


@dataclasses.dataclass(frozen=True)
class CaseDamping:
    """The EN 1991-2 damping of one case (fractions of critical; EN 1991-2 6.4.6.3.1, Table 6.6, to
    verify): ``zeta`` the lower limit of Table 6.6 for the bridge type and span, ``delta`` the
    interaction damping Δζ added; ``moving_forces``: the train is moving forces only, so Δζ applies
    (it is 0 from L = 30 m), while a train with a multibody car models the interaction and gets
    none; ``rayleigh``: None for a modal bridge (ζ + Δζ in every kept mode), else (f₁, f₂) Hz, the
    frequencies at which the full model's Rayleigh damping has ζ + Δζ: n₀ and the EN frequency
    limit of the case's bridge variant."""

    zeta: float
    delta: float
    moving_forces: bool
    rayleigh: tuple[float, float] | None = None

    @property
    def total(self) -> float:
        """ζ + Δζ, the damping ratio the case uses."""
        return self.zeta + self.delta

    def describe(self) -> str:
        """In words, for the displays: "ζ = 0.5 % (EN 1991-2 Table 6.6) + Δζ = 0.0596 % (6.4.6.3.1,
        moving forces) = 0.5596 % in every mode (to verify)", or "… as Rayleigh damping at n₀ =
        4.34 Hz and the EN limit 40.9 Hz (to verify)" for a full model."""
        text = f"ζ = {100 * self.zeta:.4g} % (EN 1991-2 Table 6.6)"
        text += (f" + Δζ = {100 * self.delta:.4g} % (6.4.6.3.1, moving forces) = {100 * self.total:.4g} %"
                 if self.moving_forces else " and no Δζ (multibody cars model the interaction)")
        where = "in every mode" if self.rayleigh is None else \
            f"as Rayleigh damping at n₀ = {self.rayleigh[0]:.4g} Hz and the EN limit {self.rayleigh[1]:.4g} Hz"
        return f"{text} {where} (to verify)"


@dataclasses.dataclass(frozen=True)
class CaseSetup:
    """What a sweep sets in the analysis of a case besides its train and speed: the bridge
    ``variant`` (:data:`~projects.sweep.cases.NOMINAL`: unchanged) and the EN ``damping`` (None:
    the analysis's own)."""

    variant: Variant = NOMINAL
    damping: CaseDamping | None = None

    @property
    def damping_ratios(self) -> tuple[float, float]:
        """(ζ + Δζ, Δζ) the case runs with — the metrics ``zeta`` and ``delta_zeta`` of
        :data:`solver.metrics.METRICS` —, (NaN, NaN) with the analysis's own damping."""
        d = self.damping
        return (math.nan, math.nan) if d is None else (d.total, d.delta)


def _apply_variant(project: Project, variant: Variant) -> None:
    """The variant's factors applied to ``project`` (module docstring), in place."""
    if variant.mass != 1.0:
        for load in project.table("member_loads"):
            if load.get("mass"):
                load["w"] = float(load["w"]) * variant.mass
    if variant.stiffness != 1.0:
        for material in project.table("materials"):
            for modulus in ("E", "G"):
                if material.get(modulus) is not None:
                    material[modulus] = float(material[modulus]) * variant.stiffness


def _apply_damping(project: Project, row: dict, damping: CaseDamping) -> None:
    """The EN damping put in ``project`` for the analysis ``row`` (module docstring), in place."""
    if damping.rayleigh is None:
        row["bridge"] = {**(row.get("bridge") or {}), "zeta": damping.total}
    else:
        f1, f2 = damping.rayleigh
        project.data["damping"] = {"f1": f1, "f2": f2, "zeta": damping.total}


def variant_text(project_json_text: str, variant: Variant) -> str:
    """The project (JSON text) with the bridge ``variant``'s factors applied (module docstring); the
    text itself for the nominal model."""
    if variant.mass == 1.0 and variant.stiffness == 1.0:
        return project_json_text
    project = Project(json.loads(project_json_text))
    _apply_variant(project, variant)
    return json.dumps(project.data, allow_nan=False)


def library_train(name: str):
    """A library train (``HSLM-A1`` …) as a solver Train, from :mod:`solver.hslm`."""
    try:
        from solver.hslm import hslm_train
    except ImportError:
        raise ProjectError([Problem("analysis", None, "sweep", f"trains: library train {name!r} needs "
                                    "solver.hslm, which this version of vtsi does not have", "analyses")],
                           "the sweep cannot be run") from None
    return hslm_train(name)


def case_project(project_json_text: str, analysis_id: str, train_id: str, speed: float | None = None,
                 setup: CaseSetup | None = None) -> Project:
    """A fresh project from JSON with the analysis set to this train (a project train) and speed
    (m/s: the first train's, or every train's with ``sweep.speed_of`` "all"), and to the ``setup``'s
    bridge variant and damping (None: neither changed)."""
    project = Project(json.loads(project_json_text))
    row = analysis_row(project, analysis_id)
    if speed is not None:
        row["speed"] = float(speed)
        if (row.get("sweep") or {}).get("speed_of") == "all":
            for other in row.get("other_trains") or []:
                other["speed"] = float(speed)
    if train_id in project.ids("trains"):
        row["train"] = train_id
    if setup is not None:
        _apply_variant(project, setup.variant)
        if setup.damping is not None:
            _apply_damping(project, row, setup.damping)
    return project


def moving_forces_only(project: Project, train_id: str) -> bool:
    """A library train, or a project train whose vehicles are all template ``moving_forces``: a
    train that does not model the vehicle–bridge interaction."""
    if train_id not in project.ids("trains"):
        return train_id in LIBRARY_TRAINS
    cars = (project.find("trains", train_id) or {}).get("cars") or []
    return bool(cars) and all((project.find("vehicles", c.get("vehicle")) or {}).get("template") == "moving_forces"
                              for c in cars)


def compile_case(project: Project, analysis_id: str, train_id: str, validated: bool = False):
    """The analysis compiled with this train (a project train, or a library train put in the
    place of the analysis's own train); ``validated``: the project is known to pass
    :func:`projects.validation.check` (not checked again)."""
    from ..compile import compile_analysis, run_labels, run_names

    compiled = compile_analysis(project, analysis_id, problems=[] if validated else None)
    if train_id in project.ids("trains") or train_id not in LIBRARY_TRAINS:
        return compiled
    train = library_train(train_id)
    analysis = dataclasses.replace(compiled.analysis, train=train)
    from solver import SolverError

    try:
        analysis.check()
    except SolverError as e:
        raise ProjectError([Problem("analysis", compiled.analysis_id, "sweep", f"trains: {train_id}: {e}",
                                    "analyses")], "the sweep cannot be run") from None
    others = [o.get("train") for o in analysis_row(project, analysis_id).get("other_trains") or []]
    names = run_names([train_id, *others])
    analysis = dataclasses.replace(analysis, train_name=names[0], other_trains=tuple(
        dataclasses.replace(r, name=n) for r, n in zip(analysis.other_trains, names[1:])))
    others_cars = compiled.car_vehicle_ids[len(compiled.analysis.train.cars):]  # a library car has no vehicle row
    return dataclasses.replace(
        compiled, analysis=analysis, train_id=train_id, train_names=names,
        car_vehicle_ids=("",) * len(train.cars) + others_cars if others_cars else (),
        **run_labels(names, [train, *(r.train for r in analysis.other_trains)], numbered_axles=True))


def compile_train_case(project_json_text: str, analysis_id: str, train_id: str):
    """(compiled analysis, project) of :func:`case_project` and :func:`compile_case` with train
    ``train_id`` (a project or a library train) at the analysis's own speed."""
    project = case_project(project_json_text, analysis_id, train_id)
    return compile_case(project, analysis_id, train_id), project


def deck_joints(project: Project, compiled) -> list[int]:
    """Bridge joint indices of the tracks' members — the analysis's track and its other trains'
    tracks — and the output joints (the deck)."""
    ids = list(compiled.output_joint_ids)
    others = (analysis_row(project, compiled.analysis_id).get("other_trains") or [])
    for tid in dict.fromkeys([compiled.track_id, *(o.get("track") for o in others)]):
        for mid in (project.find("tracks", tid) or {}).get("members") or []:
            m = project.find("members", mid) or {}
            ids += [m.get("i"), m.get("j")]
    index = {j: k for k, j in enumerate(compiled.joint_ids)}
    return sorted({index[j] for j in ids if j in index})


def with_deck_outputs(compiled, deck: list[int]):
    """The compiled analysis with every deck joint among its output joints (own output joints first)."""
    own = list(compiled.analysis.output_joints)
    joints = own + [j for j in deck if j not in own]
    analysis = dataclasses.replace(compiled.analysis, output_joints=tuple(joints))
    return dataclasses.replace(compiled, analysis=analysis,
                               output_joint_ids=tuple(compiled.joint_ids[j] for j in joints))


def static_measure(compiled, static) -> Measure | None:
    """The train's static reference (static deck displacement m, joint id) — as
    :func:`projects.sweep.en.static_displacements` gives it — as a metric's :class:`Measure` at the
    joint's index in ``compiled``; None for none."""
    if static is None:
        return None
    value, joint = static
    return Measure(float(value), None if joint is None else compiled.joint_index(joint))
