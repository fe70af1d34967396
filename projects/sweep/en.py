"""EN 1991-2 physics of a sweep: the frequency limit of the deck accelerations and n₀, the low-pass
filter at that limit, the static reference of the DAF, a train's regular spacing and its
resonance speeds. SI units (Hz, m, m/s).

**Deck acceleration, EN frequency limit.** EN 1991-2 §6.4.6 counts deck accelerations up to
max(30 Hz, 1.5·n₀, n₃) (n₀, n₃ the first and third vertical bending frequencies), and both paths
of a sweep count every frequency up to it in full (the definition is :mod:`solver.metrics`'s).
:func:`projects.sweep.run_case` adds every deck joint to the analysis's output joints, takes
their vertical acceleration histories (``results.joint_a[:, k, 2]``, at the half steps),
low-passes them with :func:`solver.metrics.en_lowpass` (zero-phase Butterworth of order 8
forward and backward, its pass band ending at the limit: ≥ 99 % of the amplitude kept up to the
limit, ≈ 13 % at 1.5 × and ≤ 1 % from 16/9 × the limit) and reports the peak of the filtered
signal as ``deck_acceleration``; the fast path (:mod:`projects.sweep.fast`) keeps the modes up
to the limit (:func:`solver.metrics.en_modes_limit`, n₃ included). ``deck_acceleration_unfiltered``
is the peak of the run's (unfiltered) envelopes, and ``f_cut`` the limit used (Hz). The limit
comes from the bridge's vertical frequencies (:func:`en_cutoff`, full finite-element model,
modes mostly in uz), computed once per sweep by :func:`projects.sweep.run_sweep` and passed to
each case. When the limit is at or above the Nyquist frequency of the run (1/(2Δt)), or the
history is too short to filter, the history is not filtered.

**Static reference and DAF.** ``static_displacement`` (m, signed as ``deck_displacement``: up
positive, a sag negative) is the peak static vertical deck displacement, over the same deck
joints, of the train's static loads crawling over the bridge (moving forces: the axle loads;
multibody cars: the static wheel loads with the wheels held level), relative to the bridge
without the train: :func:`static_displacements` → :func:`solver.sweep.static_crawl` (full
finite-element stiffness factorised once, the track basis's influence on the deck joints by one
multi-right-hand-side solve, front positions every quarter of the shortest track element, refined
around the extreme). ``daf`` = |deck_displacement| / |static_displacement| (-, ≥ 0; NaN when the
static value is 0; the metric `daf` of :mod:`solver.metrics`). :func:`projects.sweep.run_sweep`
computes the static reference once per train (not per speed) and gives it to every case, on the
coupled and on the fast path alike — so a modal bridge's truncation shows as a DAF slightly
below 1 at crawling speed (a simply supported span's first mode alone carries 96/π⁴ ≈ 98.6 % of
the midspan deflection under a central load).

**n₀ and resonance speeds.** ``SweepResult.n0`` is the first vertical bending frequency (Hz) of
the same eigen-solve that gives the EN limit (:func:`en_frequencies`); ``resonance_speeds`` lists
per train v_i = n₀·D/i (m/s) for i = 1 … 4 inside the swept speeds ± one step
(:func:`resonance_speeds_of`), D the train's regular spacing (:func:`train_spacing`: the HSLM coach
length, or the length of a project train's most common car), kept in ``spacings``. A sweep with
bridge variants computes n₀, the limit and the resonance speeds for each variant's model
(``SweepResult.variants``).

**EN damping** (``sweep.damping`` = "EN 1991-2"; EN 1991-2 6.4.6.3.1, Table 6.6, to verify):
:func:`en_structural_damping` takes ζ, the lower limit of Table 6.6 for the assessment's bridge type
and span L, from the sweep's bridge values (the bridge metric ``structural_damping`` of
:mod:`solver.metrics`, L = L_Φ of ``determinant_length``: the nominal model, as every bridge
metric); :func:`case_damping` adds the interaction damping Δζ (:func:`solver.en1991.interaction_damping`,
L < 30 m) for trains of moving forces only — library trains and project trains whose vehicles are
all ``moving_forces`` —, never for a train with a multibody car (the coupled run models the
interaction; adding Δζ would count it twice). Where the damping goes in the model:
:mod:`projects.sweep.case_setup`.
"""
from __future__ import annotations

import math

import numpy as np

from ..document import Project
from ..errors import Problem, ProjectError
from ..catalogue import LIBRARY_TRAINS
from .case_setup import CaseDamping, compile_case, compile_train_case, deck_joints, library_train
from .cases import analysis_row


def _vertical_frequencies_raw(asm) -> np.ndarray:
    """The vertical frequencies (Hz, ascending, unrounded) of :func:`en_frequencies`'s eigen-solve."""
    from solver.modal import modal
    from solver.sweep import vertical_modes

    probe = 60.0
    vert = np.zeros(0)
    for _ in range(6):
        modes = modal(asm, f_max=probe)
        vert = np.asarray(modes.freq_hz)[vertical_modes(asm, np.asarray(modes.phi))]
        if vert.size >= 3 or modes.freq_hz.size >= asm.n - 1:
            break
        probe *= 2.0
    return np.sort(vert)


def en_frequencies(asm) -> tuple[float, float]:
    """(f_cut, n₀) of an assembled bridge, from one eigen-solve: the EN 1991-2 §6.4.6 frequency
    limit max(30 Hz, 1.5·n₀, n₃) (Hz, :func:`solver.sweep.en_frequency_limit`) and the first
    vertical bending frequency n₀ (Hz; NaN if no vertical mode was found). A mode is vertical when
    most of its modal mass is in uz. Modes are computed up to 60 Hz, doubled until three vertical
    modes are found or every mode is in (then n₃ is left out). Both rounded to 1 µHz: the iterative
    eigensolver starts from a random vector, and the rounding makes every call (parent process,
    worker, a lone ``run_case``) give the same numbers."""
    from solver.sweep import en_frequency_limit

    vert = _vertical_frequencies_raw(asm)
    return round(en_frequency_limit(vert), 6), (round(float(vert[0]), 6) if vert.size else math.nan)


def en_cutoff(asm) -> float:
    """The EN 1991-2 §6.4.6 frequency limit max(30 Hz, 1.5·n₀, n₃) (Hz) of an assembled bridge
    (:func:`en_frequencies`, rounded to 1 µHz)."""
    return en_frequencies(asm)[0]


def vertical_frequencies(asm) -> np.ndarray:
    """The vertical bending frequencies found (Hz, ascending, rounded to 1 µHz; see :func:`en_frequencies`)."""
    return np.round(_vertical_frequencies_raw(asm), 6)


def static_displacements(project_json_text: str, analysis_id: str, trains) -> dict:
    """{train: (static deck displacement (m), joint id)}: the peak static vertical displacement of
    the deck (the same deck joints as the dynamic peak: the track's joints and the output joints)
    under each train's static loads crawling over the bridge (moving forces: axle loads;
    multibody cars: static wheel loads), relative to the bridge without the train; signed, up
    positive (a sag is negative). The bridge stiffness is factorised once for all the trains and
    the loads are stepped at a quarter of the shortest track element
    (:func:`solver.sweep.static_crawl`). Each train crawls alone over the analysis's own track: an
    analysis's ``other_trains`` are left out here (a scenario case's reference is its own quasi-static
    run: :func:`solver.sweep.scenario_static`, :mod:`projects.sweep`, "Traffic scenarios"). Raises :class:`ProjectError` when it cannot be
    computed."""
    from solver import SolverError
    from solver.sweep import static_crawl

    from ..compile import solver_problems

    names = list(dict.fromkeys(trains))
    base, base_project = compile_train_case(project_json_text, analysis_id, names[0])
    own = set(base_project.ids("trains"))
    train_objects = {names[0]: base.analysis.train}
    for name in names[1:]:  # library trains need no compile of their own
        train_objects[name] = compile_train_case(project_json_text, analysis_id, name)[0].analysis.train \
            if name in own else library_train(name)
    deck = deck_joints(base_project, base)
    if not deck:
        return {name: (math.nan, None) for name in names}
    a = base.analysis
    try:
        crawl = static_crawl(a.structure, a.track, train_objects, output_joints=deck,
                             interpolation=a.interpolation, knots_per_element=a.knots_per_element)
    except (SolverError, ValueError) as e:
        raise ProjectError(solver_problems(e, base), f"analysis '{base.analysis_id}' failed") from None
    return {name: (float(crawl.peak[i]), base.joint_ids[int(crawl.location[i])]) for i, name in enumerate(names)}


def train_spacing(project: Project, train_id: str, compiled=None) -> float:
    """The regular axle-group spacing D (m) of a train, which sets its resonance speeds n₀·D/i: the
    coach length D of an HSLM-A library train (:func:`solver.hslm.coach_length`); for a project
    train the length of its most common car (the vehicle used most often; ties: the first of them
    from the front), NaN for a train of one car."""
    if train_id not in project.ids("trains") and train_id in LIBRARY_TRAINS:
        from solver.hslm import coach_length

        return coach_length(train_id)
    if compiled is None:
        compiled = compile_case(project, analysis_row(project, None)["id"], train_id)
    cars = compiled.analysis.train.cars
    if len(cars) < 2:
        return math.nan
    from collections import Counter

    keys = list(compiled.car_vehicle_ids) if len(compiled.car_vehicle_ids) == len(cars) else \
        [round(c.length, 9) for c in cars]
    common = Counter(keys).most_common(1)[0][0]
    return float(cars[keys.index(common)].length)


def resonance_speeds_of(n0: float, spacing: float, speeds) -> list[float]:
    """v_i = n₀·D/i (m/s) for i = 1, 2, 3, 4 inside the swept speeds (m/s) ± one step (the smallest
    gap between the sorted speeds; none for one speed) — :func:`solver.sweep.resonance_speeds`."""
    from solver.sweep import resonance_speeds

    v = np.unique(np.asarray(list(speeds), float))
    if v.size == 0:
        return []
    step = float(np.diff(v).min()) if v.size > 1 else 0.0
    return resonance_speeds(n0, spacing, (1, 2, 3, 4), float(v[0]) - step, float(v[-1]) + step)


def en_structural_damping(bridge: dict, analysis_id: str) -> tuple[float, float]:
    """(ζ, L): the lower limit of the structural damping ζ of EN 1991-2 Table 6.6 (fraction; to
    verify) and the span L (m) it is for, from the sweep's bridge values ``bridge`` {key:
    :class:`~projects.sweep.cases.BridgeValue`} (the metrics ``structural_damping`` and
    ``determinant_length``). A :class:`ProjectError` on the analysis's ``sweep`` when they could not
    be found: no ``assessment.bridge_type``, or no span (several spans and no ``assessment.span``)."""
    zeta, span = bridge.get("structural_damping"), bridge.get("determinant_length")
    why = list(dict.fromkeys("not measured" if v is None else v.not_applicable or "not computed"
                             for v in (zeta, span) if v is None or not v.applicable or not math.isfinite(v.value)))
    if why:
        raise ProjectError([Problem("analysis", analysis_id, "sweep", f"damping: 'EN 1991-2' needs the bridge type "
                                    f"and the span of the assessment (EN 1991-2 Table 6.6): {'; '.join(why)}; "
                                    "accepted: assessment.bridge_type and, for a track over several spans, "
                                    "assessment.span — or damping 'analysis'", "analyses")],
                           "the sweep cannot be run")
    return float(zeta.value), float(span.value)


def case_damping(zeta: float, span: float, moving_forces: bool, rayleigh: tuple[float, float] | None) -> CaseDamping:
    """The EN damping of a case (module docstring): Table 6.6's ``zeta`` (fraction) for the span
    ``span`` (m), plus Δζ (:func:`solver.en1991.interaction_damping`) when the train is
    ``moving_forces`` only; ``rayleigh``: None for a modal bridge, else (n₀, EN frequency limit) Hz
    of the case's bridge variant, where the full model's Rayleigh damping has that ratio."""
    from solver.en1991 import interaction_damping

    delta = interaction_damping(span) if moving_forces else 0.0
    return CaseDamping(float(zeta), delta, bool(moving_forces),
                       None if rayleigh is None else (float(rayleigh[0]), float(rayleigh[1])))
