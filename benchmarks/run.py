"""Solver benchmarks: prints a table, writes ``benchmarks/results/latest.json``.

    .venv/bin/python benchmarks/run.py            # full run (≈ 70 s on 2 cores)
    .venv/bin/python benchmarks/run.py --quick    # smoke run (a few seconds)
    .venv/bin/python benchmarks/run.py --only paper,wheels --profile

Cases (see benchmarks/README.md): ``paper`` — the paper's example, whole solve split into
setup and stepping, best of 3; ``dofs`` — time per step against bridge size (10³, 10⁴, 10⁵
DOFs); ``wheels`` — time per step against wheel count (8, 32, 128) on one bridge; ``modal`` —
the paper's example with ``ModalModel(f_max=30)``; ``long`` — the 16.68 km all-track viaduct
(≈ 10⁵ DOFs, eight ICE 3 coaches) in a child process (``targets.py``'s ``child_long``): setup, time per step and
peak resident memory against track length.

BLAS threads are pinned to 1 by default (``--blas-threads``; 0 keeps the library's default):
on a 2-core machine a multi-threaded OpenBLAS slows some dense solves by 10–500× as soon as
another process keeps one core busy, which makes timings meaningless (see the README).
"""
from __future__ import annotations

import argparse
import os
import sys

_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _parse(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--quick", action="store_true", help="small sizes, few steps, one repeat (smoke run)")
    p.add_argument("--only", default="paper,modal,dofs,wheels,long",
                   help="comma-separated cases: paper, modal, dofs, wheels, long (default: all)")
    p.add_argument("--profile", action="store_true",
                   help="cProfile the stepping of the largest 'dofs' and 'wheels' cases in one extra run each "
                        "(printed, and saved as .prof next to the JSON; adds ≈ 50 s)")
    p.add_argument("--blas-threads", type=int, default=1,
                   help="threads for OpenBLAS/OpenMP/MKL (default 1; 0 = leave the library default)")
    p.add_argument("--out", default=None, help="JSON output (default benchmarks/results/latest.json)")
    return p.parse_args(argv)


ARGS = _parse() if __name__ == "__main__" else None
if ARGS is not None and ARGS.blas_threads > 0:  # must happen before numpy is imported
    for _v in _THREAD_VARS:
        os.environ[_v] = str(ARGS.blas_threads)

import cProfile  # noqa: E402
import datetime  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import pstats  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from benchmarks import models  # noqa: E402
from solver.analysis import Analysis  # noqa: E402
from solver.bridge import ModalModel, bridge_system  # noqa: E402
from solver.integrator import run  # noqa: E402

#: docs/design.md §8 targets (s or ratio); the 10⁵ slope limit is our reading of "near-linear".
TARGETS = dict(paper_total_s=0.5, paper_total_stretch_s=0.2, wheels_ratio_128_to_8=1.5, dof_1e5_step_ms=20.0,
               dof_slope_1e4_1e5=1.2, long_track_peak_rss_mb=1500.0)


# ---- timing ----------------------------------------------------------------------------------------

def timed_run(analysis: Analysis, profile: cProfile.Profile | None = None, compiled_steps: bool | None = None) -> dict:
    """Drive ``run(analysis, compiled_steps)`` to the end (``compiled_steps``: see
    :func:`solver.integrator.run`; None: as a user's run chooses, by its length).

    setup = time to the first yielded Progress, step 0 (compile, static stage, factorisations,
    track flexibility); stepping = every step; finish = building the Results after the last
    step. step = stepping / steps.
    """
    t0 = time.perf_counter()
    gen = run(analysis, compiled_steps)
    next(gen)
    t1 = time.perf_counter()
    if profile is not None:
        profile.enable()
    n = 0
    t_last = t1
    try:
        while True:
            next(gen)
            n += 1
            t_last = time.perf_counter()
    except StopIteration as stop:
        results = stop.value
    t_end = time.perf_counter()
    if profile is not None:
        profile.disable()
    stepping = t_last - t1
    return dict(setup_s=t1 - t0, stepping_s=stepping, finish_s=t_end - t_last, total_s=t_end - t0, n_steps=n,
                step_ms=1e3 * stepping / max(n, 1), results=results)


def best_of(analysis: Analysis, repeat: int, compiled_steps: bool | None = None) -> dict:
    """Best (smallest total) of ``repeat`` runs; also the best setup and step time seen. With
    ``compiled_steps`` True, one run first loads the kernels (not counted: a process pays it once)."""
    if compiled_steps:
        timed_run(analysis, compiled_steps=True)
    runs = [timed_run(analysis, compiled_steps=compiled_steps) for _ in range(repeat)]
    best = dict(min(runs, key=lambda r: r["total_s"]))
    best["best_setup_s"] = min(r["setup_s"] for r in runs)
    best["best_step_ms"] = min(r["step_ms"] for r in runs)
    best["repeat"] = repeat
    best["all_total_s"] = [r["total_s"] for r in runs]
    return best


def public(r: dict) -> dict:
    """A timed run's dict without its ``results`` (what goes into the JSON)."""
    return {k: v for k, v in r.items() if k != "results"}


# ---- cases -------------------------------------------------------------------------------------------

def paper_checks(case: models.Case, res) -> dict:
    """Physical plausibility of the paper example's results."""
    st = res.static
    mid = np.asarray(case.info["midspan_joints"])
    uz = res.joint_u[:, :, 2]
    dyn = uz - uz[0]
    bridge_u0 = st.bridge_u[mid, 2]
    return dict(
        static_lam_sum_N=st.lam_sum, train_weight_N=st.train_weight,
        static_lam_rel_error=abs(st.lam_sum - st.train_weight) / st.train_weight,
        lam_min_N=float(res.lam.min()), lam_max_N=float(res.lam.max()),
        lam_range_over_static=float((res.lam.max() - res.lam.min()) / st.lam.mean()),
        contact_tension=len(res.contact_tension),
        midspan_deadload_uz_m=bridge_u0.tolist(),
        midspan_train_uz_min_m=dyn.min(axis=0).tolist(), midspan_train_uz_max_m=dyn.max(axis=0).tolist(),
        midspan_acc_max_m_s2=float(np.abs(res.joint_a[:, :, 2]).max()),
        deck_acc_max_m_s2=float(max(np.abs(res.envelope_a_min[:, 2]).max(), np.abs(res.envelope_a_max[:, 2]).max())),
        body_acc_max_m_s2=float(np.abs(res.vehicle_a[:, [k for k, role in enumerate(res.vehicle_roles)
                                                          if (role.part, role.motion) == ("body", "z")]]).max()),
        duration_s=float(res.t[-1]), warnings=list(res.warnings),
    )


def case_paper(repeat: int, compiled_steps: bool | None = None) -> dict:
    case = models.paper_example()
    an = Analysis(case.structure, case.train, case.track, **case.kwargs)
    r = best_of(an, repeat, compiled_steps)
    info = {k: v for k, v in case.info.items() if k != "f_modes_hz"}
    info["f_modes_hz"] = [round(f, 3) for f in case.info["f_modes_hz"]]
    return dict(info=info, timing=public(r), checks=paper_checks(case, r["results"]))


def case_modal(repeat: int, f_max: float = 30.0) -> dict:
    case = models.paper_example()
    an = Analysis(case.structure, case.train, case.track, **case.kwargs, representation=ModalModel(f_max=f_max))
    r = best_of(an, repeat)
    res = r["results"]
    return dict(info=dict(name=f"paper example, modal f ≤ {f_max:g} Hz", n_dof=case.info["n_dof"], f_max=f_max,
                          n_modes=_n_modes(an)),
                timing=public(r), checks=paper_checks(case, res))


def _n_modes(an: Analysis) -> int:
    """Modes kept by the modal representation (recomputed: the results do not say)."""
    return bridge_system(an.structure, an.representation).n


def case_dofs(sizes, steps, repeat, profile_largest=False) -> tuple[list[dict], cProfile.Profile | None]:
    out, prof = [], None
    for k, size in enumerate(sizes):
        n_steps = steps if size < 50_000 else max(steps * 2 // 3, 20)
        t = time.perf_counter()
        case = models.girder(size, steps=n_steps)
        build = time.perf_counter() - t
        an = Analysis(case.structure, case.train, case.track, **case.kwargs)
        reps = repeat if size < 50_000 else 1
        r = best_of(an, reps)
        if profile_largest and k == len(sizes) - 1:  # an extra run, so the timings above are not profiled
            prof = cProfile.Profile()
            timed_run(an, prof)
        info = {k2: v for k2, v in case.info.items() if k2 != "girder_section"}
        out.append(dict(info=info, build_s=build, timing=public(r)))
    return out, prof


def case_wheels(counts, steps, repeat, profile_largest=False,
                compiled_steps: bool | None = None) -> tuple[list[dict], cProfile.Profile | None]:
    bridge = models.wheel_bridge()
    out, prof = [], None
    for k, nw in enumerate(counts):
        case = models.train_with_wheels(nw, steps=steps, bridge=bridge)
        an = Analysis(case.structure, case.train, case.track, **case.kwargs)
        r = best_of(an, repeat, compiled_steps)
        if profile_largest and k == len(counts) - 1:  # an extra run, so the timings above are not profiled
            prof = cProfile.Profile()
            timed_run(an, prof)
        info = {k2: v for k2, v in case.info.items() if k2 != "girder_section"}
        out.append(dict(info=info, timing=public(r)))
    return out, prof


def case_long(quick: bool) -> dict:
    """The long all-track viaduct in a child process (:func:`benchmarks.targets.child_long`, its own
    peak RSS): 300 steps on the 16.68 km viaduct, or 30 steps on its first 25 spans (1 km) for a quick run."""
    from benchmarks.targets import in_child  # it imports this module: here, not at the top

    r = in_child("long", dict(n_spans=25 if quick else models.LONG_VIADUCT["n_spans"], steps=30 if quick else 300,
                              cap_gib=None), timeout=1800)
    if r.get("outcome") != "ran":
        raise RuntimeError(f"the long viaduct did not run: {r.get('error') or r.get('message')}")
    t = r["timing"]  # one run: its times are the best seen
    return dict(info=r["info"], build_s=r["build_s"], timing=dict(t, repeat=1, best_setup_s=t["setup_s"],
                                                                  best_step_ms=t["step_ms"],
                                                                  peak_rss_mb=r["peak_rss_bytes"] / 1e6))


# ---- machine, targets, table ---------------------------------------------------------------------------

def machine_speed() -> dict:
    """Two fixed reference workloads, so runs on a shared or throttled host can be compared:
    a 300 × 300 matrix product (BLAS) and a small numpy operation (interpreter overhead)."""
    a = np.random.default_rng(0).random((300, 300))
    x = a[0].repeat(7)
    t = time.perf_counter()
    for _ in range(50):
        a @ a
    t1 = time.perf_counter()
    for _ in range(5000):
        (x * 2.0).sum()
    t2 = time.perf_counter()
    return dict(matmul_300_ms=1e3 * (t1 - t) / 50, small_op_us=1e6 * (t2 - t1) / 5000)


def machine_info(blas_threads: int) -> dict:
    try:
        cfg = np.show_config(mode="dicts")
        blas = cfg["Build Dependencies"]["blas"]
        blas = f"{blas.get('name')} {blas.get('version')}"
    except Exception:  # noqa: BLE001 — informational only
        blas = "unknown"
    try:
        affinity = len(os.sched_getaffinity(0))
    except AttributeError:
        affinity = None
    return dict(
        date=datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        platform=platform.platform(), processor=platform.processor() or platform.machine(),
        cpu_count=os.cpu_count(), cpus_usable=affinity, python=platform.python_version(),
        numpy=np.__version__, scipy=scipy.__version__, blas=blas,
        blas_threads="library default" if blas_threads <= 0 else blas_threads,
        thread_env={v: os.environ.get(v) for v in _THREAD_VARS},
        load_average_start=list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
        reference_speed=machine_speed(),
    )


def evaluate_targets(res: dict) -> list[dict]:
    rows = []

    def add(name, value, limit, unit, ok=None, note=""):
        passed = (value <= limit) if ok is None else ok
        rows.append(dict(target=name, value=value, limit=limit, unit=unit, passed=bool(passed), note=note))

    if "paper" in res:
        tot = res["paper"]["timing"]["total_s"]
        add("paper example, total solve", tot, TARGETS["paper_total_s"], "s")
        add("paper example, total solve (stretch)", tot, TARGETS["paper_total_stretch_s"], "s")
    dofs = res.get("dofs") or []
    big = [d for d in dofs if d["info"]["target"] == 100_000]
    if big:
        add(f"10⁵-DOF bridge ({big[0]['info']['n_dof']}), time per step", big[0]["timing"]["best_step_ms"],
            TARGETS["dof_1e5_step_ms"], "ms")
    pair = {d["info"]["target"]: d for d in dofs}
    if 10_000 in pair and 100_000 in pair:
        a, b = pair[10_000], pair[100_000]
        slope = (np.log(b["timing"]["best_step_ms"] / a["timing"]["best_step_ms"])
                 / np.log(b["info"]["n_dof"] / a["info"]["n_dof"]))
        add("step cost ∝ DOFs^k, k from 10⁴ to 10⁵", float(slope), TARGETS["dof_slope_1e4_1e5"], "",
            note="near-linear: k ≤ 1.2 (our reading)")
    wheels = {w["info"]["n_wheels"]: w for w in res.get("wheels") or []}
    if 8 in wheels and max(wheels) >= 32:
        top = max(wheels)
        ratio = wheels[top]["timing"]["best_step_ms"] / wheels[8]["timing"]["best_step_ms"]
        add(f"{top} wheels / 8 wheels, time per step", float(ratio), TARGETS["wheels_ratio_128_to_8"], "×",
            note="" if top == 128 else "quick run: not 128 wheels")
    if "long" in res:
        i = res["long"]["info"]
        add(f"{i['length'] / 1e3:.4g} km all-track viaduct, peak memory", res["long"]["timing"]["peak_rss_mb"],
            TARGETS["long_track_peak_rss_mb"], "MB", note="issue 17: linear in track length")
    return rows


def _fmt(v, unit=""):
    if isinstance(v, float):
        return f"{v:.3g}{unit}" if abs(v) < 1000 else f"{v:.0f}{unit}"
    return f"{v}{unit}"


def table(res: dict) -> str:
    lines = []
    m = res["machine"]
    load = f", load avg at start {m['load_average_start'][0]:.2f}" if m.get("load_average_start") else ""
    lines.append(f"VTSI solver benchmarks{' (QUICK)' if res.get('quick') else ''} — {m['date']} — {m['cpu_count']} "
                 f"CPUs, numpy {m['numpy']}, scipy {m['scipy']}, {m['blas']}, BLAS threads: {m['blas_threads']}{load}")
    speed = m.get("reference_speed")
    if speed:
        lines.append(f"machine speed reference: 300×300 matmul {speed['matmul_300_ms']:.2f} ms, small numpy op "
                     f"{speed['small_op_us']:.1f} µs (compare runs by these: shared hosts vary about 2×)")
    lines.append("")
    hdr = f"{'case':34s} {'DOFs':>7s} {'wheels':>6s} {'steps':>6s} {'runs':>4s} {'setup s':>8s} {'stepping s':>10s} " \
          f"{'ms/step':>8s} {'total s':>8s}"
    lines += [hdr, "-" * len(hdr)]

    def row(name, info, t):
        lines.append(f"{name:34s} {info.get('n_dof', ''):>7} {info.get('n_wheels', 8):>6} {t['n_steps']:>6} "
                     f"{t['repeat']:>4} "
                     f"{t['best_setup_s']:>8.3f} {t['stepping_s']:>10.3f} {t['best_step_ms']:>8.3f} "
                     f"{t['total_s']:>8.3f}")

    if "paper" in res:
        row("(a) paper example", res["paper"]["info"],
            res["paper"]["timing"])
    if "modal" in res:
        info = dict(res["modal"]["info"], n_dof=f"{res['modal']['info']['n_modes']} md")
        row(f"(d) paper example, modal ≤ 30 Hz", info, res["modal"]["timing"])
    for d in res.get("dofs") or []:
        i = d["info"]
        name = f"(b) {i['n_girders']}-girder {i['length']:.0f} m" if i["n_girders"] > 1 else \
            f"(b) box girder {i['length']:.0f} m"
        row(name, i, d["timing"])
    for w in res.get("wheels") or []:
        i = w["info"]
        row(f"(c) {i['n_cars']} ICE3 coaches, 1 km viaduct", i, w["timing"])
    if "long" in res:
        i = res["long"]["info"]
        row(f"(e) {i['length'] / 1e3:.4g} km viaduct, peak {res['long']['timing']['peak_rss_mb']:.0f} MB", i,
            res["long"]["timing"])
    lines.append("")
    lines.append("setup: time to the first Progress, step 0 (compile, static stage, factorisation, track "
                 "flexibility); ms/step: mean over the")
    lines.append("steps; setup and ms/step: best of the runs; stepping and total: the run with the smallest "
                 "total.")
    load = m.get("load_average_start")
    if load and m.get("cpu_count") and load[0] >= 0.5 * m["cpu_count"]:
        lines.append(f"NOTE: load average {load[0]:.2f} at the start: other processes were using the CPUs; "
                     "timings may be inflated.")
    if "paper" in res:
        c = res["paper"]["checks"]
        lines.append("")
        lines.append("Paper example, physics: "
                     f"static Σλ = {c['static_lam_sum_N'] / 1e3:.1f} kN vs weight {c['train_weight_N'] / 1e3:.1f} kN "
                     f"(rel. error {c['static_lam_rel_error']:.1e}); λ ∈ [{c['lam_min_N'] / 1e3:.1f}, "
                     f"{c['lam_max_N'] / 1e3:.1f}] kN, contact tension: {c['contact_tension']} wheels; "
                     f"midspan deflection by the train {1e3 * min(c['midspan_train_uz_min_m']):.2f} mm "
                     f"(dead load {1e3 * min(c['midspan_deadload_uz_m']):.0f} mm); peak deck acceleration "
                     f"{c['deck_acc_max_m_s2']:.3f} m/s² (midspans {c['midspan_acc_max_m_s2']:.3f}); car body {c['body_acc_max_m_s2']:.3f} m/s²")
        for w in c["warnings"]:
            lines.append(f"  warning: {w}")
    lines.append("")
    hdr = f"{'docs/design.md §8 target':44s} {'value':>10s} {'limit':>8s}  result"
    lines += [hdr, "-" * len(hdr)]
    for t in res["targets"]:
        lines.append(f"{t['target']:44s} {_fmt(t['value'], ' ' + t['unit'] if t['unit'] else ''):>10s} "
                     f"{_fmt(t['limit'], ' ' + t['unit'] if t['unit'] else ''):>8s}  "
                     f"{'PASS' if t['passed'] else 'FAIL'}{('  (' + t['note'] + ')') if t['note'] else ''}")
    return "\n".join(lines)


def _profile_text(prof: cProfile.Profile, title: str, n: int = 14) -> str:
    s = io.StringIO()
    pstats.Stats(prof, stream=s).sort_stats("tottime").print_stats(n)
    body = s.getvalue()
    keep = body[body.find("ncalls") - 2:] if "ncalls" in body else body
    return f"--- profile of the stepping: {title} (sorted by own time) ---\n{keep.rstrip()}\n"


def main(args) -> dict:
    only = {c.strip() for c in args.only.split(",") if c.strip()}
    unknown = only - {"paper", "modal", "dofs", "wheels", "long"}
    if unknown:
        raise SystemExit(f"--only: unknown case(s) {', '.join(sorted(unknown))}; use paper, modal, dofs, wheels, "
                         "long")
    quick = args.quick
    repeat = 1 if quick else 3
    steps = 30 if quick else 150
    res: dict = dict(machine=machine_info(args.blas_threads), quick=quick)
    t_all = time.perf_counter()
    profiles = []
    if "paper" in only:
        res["paper"] = case_paper(repeat)
    if "modal" in only:
        res["modal"] = case_modal(repeat)
    if "dofs" in only:
        sizes = (1_000, 10_000) if quick else (1_000, 10_000, 100_000)
        res["dofs"], prof = case_dofs(sizes, steps, repeat=2 if not quick else 1, profile_largest=args.profile)
        if prof:
            profiles.append((f"{res['dofs'][-1]['info']['n_dof']} DOFs, 8 wheels", prof, "dofs"))
    if "wheels" in only:
        counts = (8, 32) if quick else (8, 32, 128)
        res["wheels"], prof = case_wheels(counts, steps, repeat=repeat, profile_largest=args.profile)
        if prof:
            profiles.append((f"{res['wheels'][-1]['info']['n_wheels']} wheels, "
                             f"{res['wheels'][-1]['info']['n_dof']} DOFs", prof, "wheels"))
    if "long" in only:
        res["long"] = case_long(quick)
    res["targets"] = evaluate_targets(res)
    res["machine"]["load_average_end"] = list(os.getloadavg()) if hasattr(os, "getloadavg") else None
    res["wall_time_s"] = time.perf_counter() - t_all
    print(table(res))
    print(f"\nwall time {res['wall_time_s']:.1f} s")
    out = Path(args.out) if args.out else HERE / "results" / "latest.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    for title, prof, tag in profiles:
        text = _profile_text(prof, title)
        print("\n" + text)
        prof.dump_stats(str(out.parent / f"profile_{tag}.prof"))
        res.setdefault("profiles", {})[tag] = text
    out.write_text(json.dumps(res, indent=2, default=json_default) + "\n", encoding="utf-8")
    print(f"results written to {out}")
    return res


def json_default(o):
    """``json.dumps`` fallback: numpy scalars and arrays as Python numbers and lists, tuples as lists, else str."""
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, tuple):
        return list(o)
    return str(o)


if __name__ == "__main__":
    main(ARGS)
