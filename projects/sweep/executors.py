"""Running a sweep's cases: in this process, on a local process pool (one BLAS thread per worker),
or on a dask.distributed cluster — and :func:`run_sweep`, which computes what every case shares
(per bridge variant: the EN frequency limit, n₀, each train's static reference and resonance
speeds; each train's spacing; the EN damping of each train) and the bridge-level metrics
(:mod:`projects.sweep.bridge_metrics`, once per sweep, on the nominal model), picks the fast path
(:mod:`projects.sweep.fast`, one vectorised sweep per variant) or one coupled run per case
(:func:`projects.sweep.coupled.run_case`), and collects a
:class:`~projects.sweep.cases.SweepResult`. The results are the same whichever way the cases run.
"""
from __future__ import annotations

import json
import math
import os
import threading
import time

from ..catalogue import SWEEP_DAMPINGS
from ..document import Project
from ..errors import Problem, ProjectError
from .bridge_metrics import bridge_values
from .case_setup import CaseSetup, compile_train_case, moving_forces_only, variant_text
from .cases import NOMINAL, SweepResult, VariantResult, analysis_row, sweep_cases, sweep_damping, sweep_variants
from .coupled import run_case
from .en import (case_damping, en_frequencies, en_structural_damping, resonance_speeds_of, static_displacements,
                 train_spacing)
from .fast import fast_possible, run_fast

#: Environment variables set to 1 in worker processes (one BLAS thread per worker: the workers use the cores).
THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _cancelled(cancel) -> bool:
    if cancel is None:
        return False
    if isinstance(cancel, threading.Event) or hasattr(cancel, "is_set"):
        return bool(cancel.is_set())
    return bool(cancel())


def _init_worker() -> None:
    """Worker initializer: one BLAS/OpenMP thread per worker process."""
    for name in THREAD_VARIABLES:
        os.environ[name] = "1"
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return
    threadpool_limits(1)


class _Env:
    """Set environment variables for the duration of a block (inherited by spawned workers)."""

    def __init__(self, values: dict):
        self.values, self.saved = values, {}

    def __enter__(self):
        self.saved = {k: os.environ.get(k) for k in self.values}
        os.environ.update(self.values)

    def __exit__(self, *exc):
        for k, v in self.saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class _Finished:
    """The finished cases of a sweep, by case index: :meth:`take` gets one case's result, records
    it and reports it (``on_case(index, result)``, then ``progress(done, total)``); a case that fails
    other than with a :class:`ProjectError` (a worker process that ended — ``BrokenProcessPool`` —,
    any unexpected exception) becomes a :class:`ProjectError` naming the case and what to do."""

    def __init__(self, aid: str, cases, progress, on_case):
        self.aid, self.cases, self.progress, self.on_case = aid, cases, progress, on_case
        self.done: dict = {}

    def take(self, k: int, get) -> None:
        try:
            result = get()
        except ProjectError:
            raise
        except Exception as error:  # noqa: BLE001 - reported with its case, never as a traceback
            raise self._failure(k, error) from error
        self.add(k, result)

    def add(self, k: int, result) -> None:
        self.done[k] = result
        if self.on_case is not None:
            self.on_case(k, result)
        if self.progress is not None:
            self.progress(len(self.done), len(self.cases))

    def _failure(self, k: int, error: Exception) -> ProjectError:
        from concurrent.futures.process import BrokenProcessPool

        c = self.cases[k]
        case = f"train '{c.train}' at {c.kmh:g} km/h" + ("" if c.variant is None else f" on variant '{c.variant}'")
        if isinstance(error, BrokenProcessPool):
            what = (f"a worker process ended unexpectedly (out of memory?) while running {case} or a case running "
                    "beside it; run the sweep with 1 worker to see the error")
        else:
            what = (f"the case {case} failed unexpectedly ({type(error).__name__}: {error}): a fault of the "
                    "program; please report it with the project file")
        return ProjectError([Problem("analysis", self.aid, "sweep", what, "analyses")], "the sweep failed")


def _serial(text, aid, jobs, options, finished, cancel, on_step):
    """``jobs``: per case, the arguments of :func:`run_case` after the project text and analysis id;
    ``options``: its keyword arguments, the same for every case; ``on_step(index, fraction)``: each
    step of the case running (None: not reported)."""
    for k, job in enumerate(jobs):
        if _cancelled(cancel):
            break
        steps = None if on_step is None else (lambda p, k=k: on_step(k, p.fraction))
        finished.take(k, lambda job=job, steps=steps: run_case(text, aid, *job, **options,
                                                                         progress=steps))


def _pool(text, aid, jobs, options, workers, finished, cancel):
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    env = _Env({k: "1" for k in THREAD_VARIABLES})  # spawned workers start with one BLAS thread
    env.__enter__()
    executor = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_init_worker)
    try:
        futures = {executor.submit(run_case, text, aid, *job, **options): k for k, job in enumerate(jobs)}
        pending = set(futures)
        while pending:
            if _cancelled(cancel):
                for f in pending:
                    f.cancel()
                break
            done, pending = wait(pending, timeout=0.05, return_when=FIRST_COMPLETED)
            for f in sorted(done, key=futures.get):  # a broken pool fails them all: the earliest case is named
                finished.take(futures[f], f.result)
    finally:
        executor.shutdown(wait=True, cancel_futures=True)
        env.__exit__(None, None, None)


def _dask(text, aid, jobs, options, scheduler, finished, cancel):
    try:
        import distributed
    except ImportError:
        raise ProjectError([Problem("project", None, None, "running on a cluster needs dask.distributed; install "
                                    "it with  pip install 'vtsi[cluster]'")], "the sweep cannot be run") from None
    own = not isinstance(scheduler, distributed.Client)
    client = distributed.Client(scheduler) if own else scheduler
    try:
        futures = [client.submit(run_case, text, aid, *job, **options, pure=False) for job in jobs]
        index = {f.key: k for k, f in enumerate(futures)}
        pending = set(futures)
        ac = distributed.as_completed(futures)
        while pending:
            if _cancelled(cancel):
                client.cancel(list(pending))
                break
            batch = ac.next_batch(block=False) if ac.has_ready() else []
            if not batch:
                time.sleep(0.02)
                continue
            for f in batch:
                pending.discard(f)
                finished.take(index[f.key], f.result)
    finally:
        if own:
            client.close()


def _variant_frequencies(text: str, aid: str, variant, nominal: tuple[float, float]):
    """(f_cut, n₀) of the bridge ``variant`` (Hz; ``nominal``: the nominal model's, computed once)."""
    if variant.mass == 1.0 and variant.stiffness == 1.0:
        return nominal
    from ..compile import compile_analysis

    return en_frequencies(compile_analysis(Project(json.loads(variant_text(text, variant))), aid).analysis.structure)


def _en_damping_error(aid: str, why: str) -> ProjectError:
    return ProjectError([Problem("analysis", aid, "sweep", f"damping: 'EN 1991-2' on a full model needs n₀ and "
                                 f"the EN frequency limit for its Rayleigh damping: {why}; accepted: a bridge with a "
                                 "vertical mode, or damping 'analysis'", "analyses")], "the sweep cannot be run")


def compiled_steps(analysis, speeds, per_process: int) -> bool:
    """Whether a process that runs ``per_process`` coupled cases of ``analysis`` repays loading the
    compiled step kernels (:data:`solver.compiled.COMPILED_STEPS_FROM` steps in all; estimated from the
    steps of one case at the median of ``speeds``, m/s). The results agree with the Python steps to
    round-off either way."""
    import dataclasses
    import statistics

    from solver import compiled
    from solver.integrator import plan

    if not speeds:
        return False
    steps = plan(dataclasses.replace(analysis, speed=statistics.median(speeds))).n_steps
    return steps * per_process >= compiled.COMPILED_STEPS_FROM


def run_sweep(project: Project, analysis_id=None, workers: int | None = None, scheduler=None, progress=None,
              cancel=None, speeds=None, trains=None, fast: bool | None = None, on_case=None,
              on_step=None) -> SweepResult:
    """Run every case of the analysis's sweep (:func:`sweep_cases`; ``speeds`` m/s and ``trains``
    override the project's).

    ``workers == 1``: in this process. Otherwise a process pool of ``workers`` processes (default
    ``os.cpu_count()``), one BLAS thread each. ``scheduler`` (an address such as
    ``"tcp://host:8786"``, or a ``distributed.Client``): on that dask.distributed cluster instead.
    ``progress(done, total)`` is called as cases finish, after ``on_case(index, result)`` (the
    case's index in :func:`sweep_cases`, its :class:`~projects.sweep.cases.CaseResult`: in the order
    they finish, which on a pool or cluster need not be case order); ``on_step(index, fraction)``
    after each solver step of the coupled case running when the cases run in this process
    (``workers == 1``; the fraction of its steps done, 0 … 1); ``cancel`` (a callable returning True, or a
    ``threading.Event``) stops the cases not yet started and returns those that finished, with
    ``complete`` False. The results are the same whichever way the cases run. A case that fails
    other than with a :class:`ProjectError` (a worker process that ended, an unexpected exception)
    raises a :class:`ProjectError` naming it (train, speed km/h, variant) and what to do.

    The EN frequency limit of the deck accelerations and n₀ (:func:`en_frequencies`, one
    eigen-solve) and each train's static reference for the DAF (:func:`static_displacements`,
    one stiffness factorisation) are computed once here — once per bridge variant, on the
    variant's model (:func:`~projects.sweep.case_setup.variant_text`; the static references once per
    stiffness factor: the mass does not change them) — and passed to every case; the resonance
    speeds n₀·D/i (i = 1 … 4) inside the swept speeds ± one step go to
    ``SweepResult.resonance_speeds`` (the nominal model) and ``SweepResult.variants``; the
    bridge-level metrics (:func:`bridge_values`: the EN checks of the bridge under LM71 and its
    frequencies) are measured once, from the nominal compiled analysis and n₀, into
    ``SweepResult.bridge``. With ``sweep.damping`` "EN 1991-2" each (variant, train) gets its
    :class:`~projects.sweep.case_setup.CaseDamping` (:func:`en_structural_damping`,
    :func:`case_damping`: Δζ for moving-force trains only). ``fast``: None (default) — the modal
    moving-force fast path (:mod:`projects.sweep.fast`; in this process, all cases of a variant at
    once, ``workers`` and ``scheduler`` unused) when every train is moving forces only and the
    bridge is modal, else one coupled run per case; False — always coupled runs; True — the fast
    path, a :class:`ProjectError` if the sweep does not allow it. ``SweepResult.method`` says which
    ran.
    """
    start = time.perf_counter()
    cases = sweep_cases(project, analysis_id, speeds=speeds, trains=trains)
    aid = analysis_row(project, analysis_id)["id"]
    text = json.dumps(project.data, allow_nan=False)
    n = len(cases)
    possible = fast_possible(project, aid, cases)
    if fast and not possible:
        raise ProjectError([Problem("analysis", aid, "sweep", "the fast sweep needs a modal bridge (\"bridge\": "
                                    "{\"representation\": \"modal\", ...}) and moving-force trains only",
                                    "analyses")], "the sweep cannot be run")
    use_fast = possible if fast is None else bool(fast)
    names = list(dict.fromkeys(c.train for c in cases))
    variants = sweep_variants(project, aid)
    damping = sweep_damping(project, aid)
    n0, spacings, resonance, bridge, found, setups = math.nan, {}, {}, {}, {}, {}
    finished = _Finished(aid, cases, progress, on_case)
    if not _cancelled(cancel):
        from ..compile import compile_analysis

        swept = compile_analysis(project, aid)
        f_cut, n0 = en_frequencies(swept.analysis.structure)
        bridge = bridge_values(project, swept, n0)
        en = en_structural_damping(bridge, aid) if damping != SWEEP_DAMPINGS[0] else None
        modal = (analysis_row(project, aid).get("bridge") or {}).get("representation") == "modal"
        for name in names:
            compiled = None if name not in project.ids("trains") else compile_train_case(text, aid, name)[0]
            spacings[name] = train_spacing(project, name, compiled)
            resonance[name] = resonance_speeds_of(n0, spacings[name], [c.speed for c in cases if c.train == name])
        statics_of, frequencies = {}, {}
        for v in variants:
            frequencies[v.id] = _variant_frequencies(text, aid, v, (f_cut, n0))
            if v.stiffness not in statics_of:
                statics_of[v.stiffness] = static_displacements(variant_text(text, v), aid, names)
            f_v, n0_v = frequencies[v.id]
            if en is not None and not modal and not math.isfinite(n0_v):
                raise _en_damping_error(aid, f"variant {v.id!r} has no vertical mode" if v.id else "no vertical mode")
            for name in names:
                setups[(v.id, name)] = CaseSetup(v, None if en is None else case_damping(
                    *en, moving_forces_only(project, name), None if modal else (n0_v, f_v)))
            if v != NOMINAL:
                found[v.id] = VariantResult(v, n0_v, f_v, {name: resonance_speeds_of(
                    n0_v, spacings[name], [c.speed for c in cases if (c.train, c.variant) == (name, v.id)])
                    for name in names})
        if use_fast:
            for v in variants:
                if _cancelled(cancel):
                    break
                mine = [k for k, c in enumerate(cases) if c.variant == v.id]
                ran = run_fast(text, aid, [cases[k] for k in mine], frequencies[v.id][0],
                               statics_of[v.stiffness], setups[(v.id, names[0])])
                for j in sorted(ran):
                    finished.add(mine[j], ran[j])
        else:
            by_id = {v.id: v for v in variants}
            workers = max(1, min(int(workers or os.cpu_count() or 1), n))
            kernels = compiled_steps(swept.analysis, [c.speed for c in cases], -(-n // workers))
            jobs = [(c.train, c.speed, frequencies[c.variant][0], statics_of[by_id[c.variant].stiffness].get(c.train),
                     setups[(c.variant, c.train)]) for c in cases]
            options = dict(compiled_steps=kernels, validated=True)  # the project was checked above
            if scheduler is not None:
                _dask(text, aid, jobs, options, scheduler, finished, cancel)
            else:
                if workers == 1:
                    _serial(text, aid, jobs, options, finished, cancel, on_step)
                else:
                    _pool(text, aid, jobs, options, workers, finished, cancel)
    results = tuple(finished.done[k] for k in sorted(finished.done))
    return SweepResult(aid, results, n, len(results) == n, wall_time=time.perf_counter() - start,
                       method="modal moving-force" if use_fast else "coupled", n0=n0, spacings=spacings,
                       resonance_speeds=resonance, bridge=bridge, variants=found, damping=damping, setups=setups)
