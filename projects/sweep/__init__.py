"""Speed sweeps: one analysis run for every (train, speed) case, serially, on local processes, or
on a dask.distributed cluster, reduced to the numbers a design check needs.

An analysis may carry a ``sweep`` object (docs/project-format.md): ``speeds`` (a list in m/s, or
``{"from", "to", "step"}`` in km/h, inclusive), ``trains`` (train ids, or the library trains
``HSLM-A1`` … ``HSLM-A10``; default: the analysis's own train), ``damping`` ("analysis", or
"EN 1991-2": Table 6.6 ζ plus Δζ for moving forces), ``variants`` (bridge variants {id, mass,
stiffness}; default: the nominal model only) and ``sections`` (member ends {member, end} where M_y
and V_z are assessed; default: none). :func:`sweep_cases` lists the cases, :func:`run_case`
runs one, :func:`run_sweep` runs them all and returns a :class:`SweepResult` (every case, the
envelope per train and variant, CSV export).

**Traffic scenarios.** An analysis with ``other_trains`` is swept by coupled runs (the fast path
moves one train on one track: :func:`~projects.sweep.fast.fast_possible`). ``sweep.speed_of`` says
whose speed a case sets: "first" (the default) the analysis's own train's — the train the sweep's
``trains`` put in its place —, the other trains keeping theirs; "all" every train's. A swept train
runs at a constant speed (validation refuses an acceleration or a speed profile on it). The static
reference of a scenario case's DAF is the same traffic at rest: every train's static loads where the
run has them at each step, quasi-statically (:func:`solver.sweep.scenario_static`, per case: the
speeds decide where the trains meet); a single train's stays its static crawl
(:func:`static_displacements`, once per train).
The deck is measured on the joints of every train's track (:func:`deck_joints`); ``sections`` are
refused in a scenario (validation): a section's φ′_dyn compares one train's effect with its own
static crawl (:class:`solver.effects.RunEffects`).

The modules, by what they hold (each one's docstring says more):

* :mod:`.cases` — :class:`Case`, :class:`CaseResult`, :class:`TrainEnvelope`, :class:`SweepResult`
  (envelopes, CSV columns and export), the bridge variants (:class:`~.cases.Variant`,
  :class:`~.cases.VariantResult`, :func:`~.cases.sweep_variants`), :func:`~.cases.sweep_damping`,
  speeds (:func:`parse_speed_range`, :func:`sweep_speeds`) and :func:`sweep_cases`;
* :mod:`.case_setup` — one case's project and compiled analysis (:func:`case_project`,
  :func:`compile_case`, :func:`deck_joints`, :func:`with_deck_outputs`), with its bridge variant
  and EN damping (:class:`~.case_setup.CaseSetup`, :class:`~.case_setup.CaseDamping`,
  :func:`~.case_setup.variant_text`);
* :mod:`.en` — EN 1991-2 physics: the frequency limit and n₀ (:func:`en_frequencies`), the
  low-pass of deck accelerations, the static reference of the DAF
  (:func:`static_displacements`), :func:`train_spacing` and :func:`resonance_speeds_of`, the EN
  damping (:func:`~.en.en_structural_damping`, :func:`~.en.case_damping`);
* :mod:`.coupled` — :func:`run_case`, one case by one coupled run;
* :mod:`.fast` — the modal moving-force path, every case (of one variant) at once;
* :mod:`.bridge_metrics` — the bridge-level metrics, once per sweep (``bridge_values``, ``BridgeValue``
  of :mod:`.cases`);
* :mod:`.effects` — the effects at the sections (M_y, V_z: :func:`~.effects.sweep_sections`,
  :func:`~.effects.run_effects`), the Annex C inputs of a case (:func:`~.effects.annex_c_of`), and
  the design values per train and variant with the governing ones (:func:`~.effects.design_values`,
  :func:`~.effects.governing_values`; EN 1991-2 6.4.6.5(3), Annex C, to verify);
* :mod:`.executors` — serial, process-pool and dask execution, and :func:`run_sweep`.
"""
from __future__ import annotations

from .case_setup import case_project, compile_case, deck_joints, with_deck_outputs
from .cases import KMH, Case, CaseResult, SweepResult, TrainEnvelope, parse_speed_range, sweep_cases, sweep_speeds
from .coupled import run_case
from .en import (
    en_cutoff,
    en_frequencies,
    resonance_speeds_of,
    static_displacements,
    train_spacing,
    vertical_frequencies,
)
from .executors import run_sweep

__all__ = ["Case", "CaseResult", "TrainEnvelope", "SweepResult", "sweep_cases", "sweep_speeds",
           "case_project", "compile_case", "deck_joints", "with_deck_outputs", "run_case", "run_sweep",
           "parse_speed_range", "en_cutoff",
           "en_frequencies", "vertical_frequencies", "static_displacements", "train_spacing",
           "resonance_speeds_of", "KMH"]
