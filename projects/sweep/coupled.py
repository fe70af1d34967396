"""One case by one coupled run: :func:`run_case` compiles the analysis with the case's train and
speed, adds the deck joints to its outputs, runs it to the end and reduces the results to a
:class:`~projects.sweep.cases.CaseResult` (the EN-filtered deck acceleration and the DAF as
:mod:`projects.sweep.en` defines them).

:func:`run_case` is a top-level function of plain arguments (the project as JSON text, ids, a
speed), so the same function runs in the calling process, in a
:class:`concurrent.futures.ProcessPoolExecutor` worker, or on a dask worker
(:mod:`projects.sweep.executors`; workers import it as ``projects.sweep.coupled.run_case``); each
run is deterministic, so a parallel sweep gives the serial numbers exactly.

With ``sweep.sections`` the sections' members are recorded too, and M_y and V_z there are the
run's own (member end forces) plus the static correction of :mod:`solver.effects`
(:func:`projects.sweep.effects.run_effects`, once per process and train); a project train's case
also gets its Annex C inputs (:func:`projects.sweep.effects.annex_c_of`).
"""
from __future__ import annotations

import json
import time

import numpy as np

from solver.metrics import RunCase, measure_run

from .case_setup import CaseSetup, case_project, compile_case, deck_joints, static_measure, with_deck_outputs
from .cases import CaseResult, analysis_row
from .effects import annex_c_of, named_peaks, run_effects, sweep_sections, with_section_outputs
from .en import en_cutoff, static_displacements


def _scenario_static(compiled, deck) -> tuple[float, str]:
    """(static deck displacement m, joint id) of a scenario's case: every train's static loads where
    the run has them at each step (:func:`solver.sweep.scenario_static`), so the DAF compares the
    run with the same traffic at rest, the trains together where they meet."""
    from solver import SolverError
    from solver.sweep import scenario_static

    from ..compile import solver_problems
    from ..errors import ProjectError

    try:
        peak, joint, _ = scenario_static(compiled.analysis, deck)
    except (SolverError, ValueError) as e:
        raise ProjectError(solver_problems(e, compiled), f"analysis '{compiled.analysis_id}' failed") from None
    return peak, compiled.joint_ids[joint]


def static_reference(project, compiled, deck, train_id: str) -> tuple[float, str | None]:
    """The case's static reference (static deck displacement m, joint id) for the DAF: a scenario's
    quasi-static run of the same traffic (:func:`_scenario_static`), else the train crawling alone
    over the analysis's track (:func:`static_displacements`). ``compiled``: the case's analysis of
    ``project``; ``deck``: its deck joints (:func:`~projects.sweep.case_setup.deck_joints`)."""
    if compiled.analysis.other_trains:  # a scenario: the quasi-static run of the same traffic
        return _scenario_static(compiled, deck)
    return static_displacements(json.dumps(project.data, allow_nan=False), compiled.analysis_id, [train_id])[train_id]


def run_case(project_json_text: str, analysis_id: str, train_id: str, speed: float,
             f_cut: float | None = None, static: tuple | None = None, setup: CaseSetup | None = None,
             compiled_steps: bool | None = None, validated: bool = False, progress=None) -> CaseResult:
    """Compile the analysis with this train and speed (m/s), run it to the end, and reduce it to a
    :class:`CaseResult`. Takes the project as JSON text so it ships to worker processes. ``f_cut``
    (Hz): the EN frequency limit the deck accelerations are low-passed at (:mod:`projects.sweep.en`);
    None: computed here from the bridge (:func:`en_cutoff`). ``static``: the train's static
    reference (static deck displacement m, joint id) for the DAF; None: computed here
    (:func:`static_displacements`; :func:`projects.sweep.run_sweep` computes it once per train).
    ``setup``: the case's bridge variant and EN damping (:class:`~projects.sweep.case_setup.CaseSetup`;
    None: the analysis as it is). ``compiled_steps``: as :func:`solver.integrator.run` (None: by the
    run's length; a sweep asks for them when its cases repay loading the kernels,
    :func:`projects.sweep.executors.compiled_steps`). ``validated``: the project text has passed
    :func:`projects.validation.check` (the sweep checks it once; the case's speed, train and variant
    come from its checked rows), so the case's compile does not check it again. ``progress``: called
    with each :class:`solver.Progress` of the run (step 0 after the set-up, then every step; in this
    process only). Raises
    :class:`ProjectError` (picklable) when the case cannot be compiled or run."""
    start = time.perf_counter()
    setup = setup or CaseSetup()
    project = case_project(project_json_text, analysis_id, train_id, speed, setup)
    aid = analysis_row(project, analysis_id)["id"]
    compiled = compile_case(project, aid, train_id, validated)
    deck = deck_joints(project, compiled)
    sections, names = sweep_sections(project, compiled)
    compiled = with_section_outputs(with_deck_outputs(compiled, deck), sections)
    if f_cut is None:
        f_cut = en_cutoff(compiled.analysis.structure)
    f_cut = float(f_cut)
    static_ref = static if static is not None and not compiled.analysis.other_trains else \
        static_reference(project, compiled, deck, train_id)
    from solver.integrator import drain

    from ..compile import run_compiled

    _, results = drain(run_compiled(compiled, compiled_steps), progress)
    case = RunCase(results, np.asarray(deck, dtype=int), f_cut, static_measure(compiled, static_ref),
                   *setup.damping_ratios, effects=run_effects(project_json_text, aid, train_id, setup.variant),
                   annex_c=annex_c_of(project, project_json_text, aid, train_id, speed, setup.variant))
    measures = measure_run(case)
    warnings = list(dict.fromkeys((*compiled.warnings, *results.warnings)))
    tension = bool(len(results.contact_tension))
    if tension:
        warnings.append(f"contact tension at {len(results.contact_tension)} wheel(s): results after the first "
                        "tension are not valid")
    return CaseResult.of(train_id, speed, measures, compiled.joint_ids, names, contact_tension=tension,
                         warnings=tuple(warnings), n_steps=len(results.t) - 1,
                         wall_time=time.perf_counter() - start, variant=setup.variant.id,
                         effects=named_peaks(case.effect_peaks, names),
                         contact_loss=len(getattr(results, "contact_loss", ())))
