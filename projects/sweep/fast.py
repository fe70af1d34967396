"""The fast path of a sweep: every case at once by the modal moving-force sweep.

When every train of the sweep is moving forces only (the library trains ``HSLM-A…``, or project
trains whose vehicles all have template ``moving_forces``), the analysis's bridge is modal
(``"bridge": {"representation": "modal", ...}``) and it runs one train (no ``other_trains``: a
traffic scenario is swept by coupled runs; :func:`fast_possible`),
:func:`projects.sweep.run_sweep` runs every case at once with :func:`run_fast` —
:func:`solver.sweep.moving_force_sweep` (same track, interpolation and start; the analysis's
``f_max`` / ``n_modes``; damping: the bridge's ``zeta`` in every mode when given, as the coupled
modal run has it — with the sweep's EN damping ζ + Δζ of the case setup
(:mod:`projects.sweep.case_setup`) —, else ζ_k from the structure's Rayleigh damping, ζ = 0 when
the structure has none — the coupled modal run is then undamped too; the sweep leaves dashpots
out, the coupled run keeps them) — instead of one coupled run per case; ``SweepResult.method`` says which ("modal
moving-force" or "coupled"). Its step is its own, not the analysis's ``dt``: the exact
per-mode propagation of loads linear within a step, a position step giving every speed at least
:data:`solver.sweep.STEPS_PER_PERIOD` steps per period of the highest kept mode and every axle
spacing :data:`solver.sweep.LOAD_SAMPLES` steps (:func:`solver.sweep.position_step`). Mapped into
:class:`~projects.sweep.cases.CaseResult` by each metric's ``sweep`` function
(:func:`solver.metrics.measure_sweep`): the deck acceleration counts the modes up to the EN
limit, each in full — the coupled path's :func:`solver.metrics.en_lowpass` passes the same band
(when the analysis keeps modes above the limit, a second sweep with ``f_max`` = the limit gives
``deck_acceleration``, the first ``deck_acceleration_unfiltered``); the displacement is the peak
magnitude, reported as a sag (negative; the fast sweep keeps magnitudes only); λ, ΔQ/Q and the
car-body acceleration are NaN, as for any moving-force case; ``wall_time`` is the sweep's time
shared over its cases. ``run_sweep(..., fast=False)`` forces the coupled per-case runs. A sweep with
bridge variants calls :func:`run_fast` once per variant (one vectorised sweep each, on the
variant's model, with its EN frequency limit and static references).
"""
from __future__ import annotations

import time

import numpy as np

from solver.metrics import SweepCase, en_modes_limit, measure_sweep

from ..document import Project
from ..errors import Problem, ProjectError
from .case_setup import CaseSetup, case_project, compile_case, deck_joints, library_train, moving_forces_only, \
    static_measure
from .cases import CaseResult, analysis_row
from .effects import annex_c_of, named_peaks, sweep_sections


def fast_possible(project: Project, analysis_id: str, cases) -> bool:
    """Every train moving forces only, the analysis's bridge modal, no ``other_trains`` and its own
    train running forward from a start (module docstring). A traffic scenario runs coupled:
    :func:`solver.sweep.moving_force_sweep` moves one train forward over one track at one constant
    speed from the analysis's start, so it has no place for a second train, a backward direction or
    an entry time."""
    row = analysis_row(project, analysis_id)
    bridge = row.get("bridge") or {}
    one_forward = (not row.get("other_trains") and row.get("direction", "forward") == "forward"
                   and row.get("entry_time") is None)
    return bridge.get("representation") == "modal" and one_forward and all(
        moving_forces_only(project, t) for t in dict.fromkeys(c.train for c in cases))


def run_fast(text: str, aid: str, cases, f_cut: float, statics: dict, setup: CaseSetup | None = None) -> dict:
    """Every case of ``cases`` (analysis ``aid`` of the project as JSON ``text``) by one
    :func:`solver.sweep.moving_force_sweep` (two when the analysis keeps modes above the EN limit
    ``f_cut``, Hz); {case index: CaseResult}. ``statics``: {train: (static deck displacement m,
    joint id)} (:func:`projects.sweep.en.static_displacements`), the DAF reference — the full-model statics, as for
    the coupled path, not the sweep's own modal quasi-static peak. ``setup``: the bridge variant and
    damping of every case (all of one variant; the trains are all moving forces, so one damping);
    None: the analysis as it is. The effects at ``sweep.sections`` (M_y, V_z) and the Annex C inputs
    are those of the variant's model: its :func:`solver.effects.load_effects`, its exact static
    lines (inside :func:`~solver.sweep.moving_force_sweep`) and its n₀."""
    from solver import SolverError
    from solver.effects import load_effects
    from solver.sweep import moving_force_sweep

    from ..compile import solver_problems

    start = time.perf_counter()
    names = list(dict.fromkeys(c.train for c in cases))
    speeds = list(dict.fromkeys(float(c.speed) for c in cases))
    trains, base, base_project = {}, None, None
    setup = setup or CaseSetup()
    zeta_case, delta_case = setup.damping_ratios
    for name in names:
        project = case_project(text, aid, name, setup=setup)
        if name in project.ids("trains") or base is None:
            comp = compile_case(project, aid, name)
            if base is None:
                base, base_project = comp, project
            trains[name] = comp.analysis.train
        else:
            trains[name] = library_train(name)
    deck = deck_joints(base_project, base)
    if not deck:
        raise ProjectError([Problem("analysis", aid, "sweep", "the track has no joints to measure on", "analyses")],
                           "the sweep cannot be run")
    a = base.analysis
    asm = a.structure
    rep = a.representation
    zeta = rep.zeta if rep.zeta is not None else (0.0 if asm.alpha == 0.0 and asm.beta == 0.0 else None)
    kw = dict(zeta=zeta, output_joints=deck,
              interpolation=a.interpolation, knots_per_element=a.knots_per_element, start=a.start, tail=a.tail)
    sections, section_names = sweep_sections(base_project, base)
    try:
        effects = load_effects(asm, sections=sections) if sections else None
        res = moving_force_sweep(asm, a.track, trains, speeds, f_max=rep.f_max, n_modes=rep.n_modes, effects=effects,
                                 **kw)
        res_en = res
        f_en = en_modes_limit(f_cut)
        if float(np.max(res.freq_hz)) > f_en:
            f_en = f_en if rep.f_max is None else min(f_en, float(rep.f_max))
            res_en = moving_force_sweep(asm, a.track, trains, speeds, f_max=f_en, n_modes=rep.n_modes, **kw)
    except (SolverError, ValueError) as e:
        raise ProjectError(solver_problems(e, base), f"analysis '{aid}' failed") from None
    share = (time.perf_counter() - start) / max(1, len(cases))
    done = {}
    for k, c in enumerate(cases):
        case = SweepCase(res, res_en, names.index(c.train), speeds.index(float(c.speed)), float(f_cut),
                         static_measure(base, statics.get(c.train)), zeta_case, delta_case,
                         annex_c_of(base_project, text, aid, c.train, c.speed, setup.variant))
        done[k] = CaseResult.of(c.train, c.speed, measure_sweep(case), base.joint_ids, section_names,
                                contact_tension=False, warnings=tuple(base.warnings), n_steps=res.n_steps,
                                wall_time=share, variant=setup.variant.id,
                                effects=named_peaks(case.effect_peaks, section_names))
    return done
