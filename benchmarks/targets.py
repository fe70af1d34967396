"""Issue 17's performance table, measured row by row: prints a table, writes
``benchmarks/results/targets.json``.

    .venv/bin/python benchmarks/targets.py              # every row (≈ 3 min on 2 cores)
    .venv/bin/python benchmarks/targets.py --quick      # smoke run, small sizes (≈ 30 s)
    .venv/bin/python benchmarks/targets.py --only paper,wheels
    .venv/bin/python benchmarks/targets.py --opensees --opensees-path /tmp/ospy

Rows (``--only`` keys; benchmarks/README.md, "Issue 17 targets", says what each times and how):

* ``paper`` — the paper example's total solve, best of 3, split into set-up and stepping;
* ``girder_step``, ``girder_setup``, ``girder_memory`` — the 10⁵-DOF girder (``models.girder``),
  8 wheels, 100 steps, in one child process: ms per step, set-up split into compile / static stage /
  factorisation / track flexibility F, and that process's own peak resident memory (VmHWM:
  :func:`peak_rss_bytes` says why not ``ru_maxrss``);
* ``wheels`` — per step with 128 wheels over 8 wheels on one 1 km viaduct (``models.train_with_wheels``);
* ``sweep`` — the coupled sweep of 8 ICE 3 coaches (the vehicle library's) × 51 speeds 150–400 km/h
  on the bundled ``viaduct-3d`` example, 2 worker processes;
* ``opensees`` — per step against OpenSeesPy on one planar beam and the same moving axle forces,
  10³ and 10⁴ DOFs: only with ``--opensees`` (openseespy is not a dependency of the project);
* ``track_length`` — a 16.7 km all-track viaduct (≈ 10⁵ DOFs, ``models.long_viaduct``) in a child
  process with its address space capped (``--memory-cap``, GiB), a few steps: its peak memory or
  the MemoryError and what it asked for.

The goals are issue 17's ("Solver speed near the hardware limit"; docs/design.md §8 gives the same
targets). Nothing here fails the build: a benchmark, not a test. BLAS threads are pinned to one in
this process and in every child (see benchmarks/README.md, "Reading the numbers").
"""
from __future__ import annotations

import argparse
import os
import sys

_THREAD_VARS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
ROWS = ("paper", "girder_step", "girder_setup", "wheels", "sweep", "opensees", "girder_memory", "track_length")


def _parse(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("--quick", action="store_true", help="small sizes, few steps, one repeat (smoke run)")
    p.add_argument("--only", default=",".join(ROWS), help=f"comma-separated rows: {', '.join(ROWS)} (default: all)")
    p.add_argument("--out", default=None, help="JSON output (default benchmarks/results/targets.json)")
    p.add_argument("--opensees", action="store_true", help="also measure the OpenSeesPy row (needs openseespy)")
    p.add_argument("--opensees-path", default=os.environ.get("VTSI_OPENSEES_PATH"),
                   help="a `pip install --target` directory holding openseespy (default $VTSI_OPENSEES_PATH; "
                        "else it must be importable)")
    p.add_argument("--memory-cap", type=float, default=3.0,
                   help="address-space cap (GiB) of the track-length run, so an oversized allocation fails "
                        "at once with MemoryError instead of swapping (default 3)")
    p.add_argument("--child", default=None, help=argparse.SUPPRESS)  # internal: one measurement in a subprocess
    p.add_argument("--child-args", default="{}", help=argparse.SUPPRESS)
    return p.parse_args(argv)


ARGS = _parse() if __name__ == "__main__" else None
for _v in _THREAD_VARS:  # before numpy is imported: one BLAS thread (run.py's default)
    os.environ[_v] = "1"

import contextlib  # noqa: E402
import dataclasses  # noqa: E402
import json  # noqa: E402
import re  # noqa: E402
import resource  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))

from benchmarks import models  # noqa: E402
from benchmarks import run as bench  # noqa: E402  (timed_run, best_of, case_paper, case_wheels, machine_info)
from solver.analysis import Analysis  # noqa: E402

#: Issue 17's goals (its table; docs/design.md §8 states the same targets). Memory in GB = 10⁹ bytes.
GOALS = dict(paper=0.20, girder_step=10.0, girder_setup=5.0, wheels=1.5, sweep=6.0, opensees=0.10,
             girder_memory=1.0, track_length=1.5)
#: The "today" column of issue 17 as filed (for the JSON only: the measured figures are below).
AS_FILED = dict(paper="0.27–0.46 s", girder_step="39–47 ms", girder_setup="20.9 s (F alone 16 s)",
                wheels="3.0×", sweep="29.5 s", opensees="0.44× / 0.27×",
                girder_memory="1.28 GB (girder on a frame, 101 136 DOF)",
                track_length="16.7 km viaduct (100 008 DOF): MemoryError, asked for 8.28 GiB")
KMH = 1 / 3.6
RESULT_TAG = "@@targets-result@@"
GB = 1e9


# ---- set-up phases: timed by wrapping solver.integrator's module-level helpers ----------------------

@contextlib.contextmanager
def setup_phases():
    """Time the set-up phases of ``solver.integrator.run`` without changing the solver: its module
    globals ``_compile`` (track, basis, ordering), ``_static_stage`` (the coupled static solve),
    ``Factorised`` (the effective-mass factorisation; one inside the static stage counts as static)
    and ``_flexibility`` (the track flexibility's columns under the wheels at t = 0,
    :class:`solver.flexibility.TrackFlexibility`; the rest are computed while stepping) are wrapped
    for the duration.
    Yields the dict of seconds per phase (top-level calls only); a helper that no longer exists is
    simply not split out."""
    import solver.integrator as integrator

    names = dict(_compile="compile", _static_stage="static", Factorised="factor", _flexibility="F")
    times: dict = {}
    depth = [0]
    saved = {}

    def wrap(fn, phase):
        def timed(*a, **k):
            top = depth[0] == 0
            depth[0] += 1
            t = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                depth[0] -= 1
                if top:
                    times[phase] = times.get(phase, 0.0) + time.perf_counter() - t
        return timed

    for name, phase in names.items():
        if hasattr(integrator, name):
            saved[name] = getattr(integrator, name)
            setattr(integrator, name, wrap(saved[name], phase))
    try:
        yield times
    finally:
        for name, fn in saved.items():
            setattr(integrator, name, fn)


def peak_rss_bytes() -> int:
    """This process's own peak resident set: ``VmHWM`` of /proc/self/status, the high-water mark of
    its address space since its ``execve``. Not ``ru_maxrss`` (kept beside it as ``ru_maxrss_bytes``):
    Linux carries that over fork and execve, so a child of a large process reports at least the
    parent's resident set at the fork (measured here: 1.08 GB in a child of a 1 GiB parent, whose
    own VmHWM was 11 MB). ``ru_maxrss`` where /proc is not there."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return ru_maxrss_bytes()


def ru_maxrss_bytes() -> int:
    """``getrusage(RUSAGE_SELF).ru_maxrss`` in bytes (KiB on Linux); see :func:`peak_rss_bytes`."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024


# ---- child processes ---------------------------------------------------------------------------------

def _child_env(extra_path: str | None = None, ld_path: str | None = None) -> dict:
    env = dict(os.environ)
    env.update({v: "1" for v in _THREAD_VARS})
    env["PYTHONPATH"] = os.pathsep.join([p for p in (str(ROOT), extra_path, env.get("PYTHONPATH")) if p])
    if ld_path:
        env["LD_LIBRARY_PATH"] = os.pathsep.join([p for p in (ld_path, env.get("LD_LIBRARY_PATH")) if p])
    return env


def in_child(name: str, args: dict, timeout: float, env: dict | None = None) -> dict:
    """Run ``child_<name>(**args)`` in a fresh Python process; its result dict, or
    {"error": ...} when the process failed (its exit code and the end of its stderr)."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", name, "--child-args", json.dumps(args)]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=env or _child_env(), cwd=ROOT)
    except subprocess.TimeoutExpired:
        return dict(error=f"timed out after {timeout:.0f} s")
    for line in reversed(p.stdout.splitlines()):
        if line.startswith(RESULT_TAG):
            return json.loads(line[len(RESULT_TAG):])
    tail = " | ".join(p.stderr.strip().splitlines()[-3:])
    return dict(error=f"exit code {p.returncode}: {tail or 'no output'}")


def child_girder(size: int, steps: int) -> dict:
    """The 10⁵ girder (or 10⁴ when quick): build, one timed run with its set-up phases, peak RSS."""
    t = time.perf_counter()
    case = models.girder(size, steps=steps)
    build = time.perf_counter() - t
    an = Analysis(case.structure, case.train, case.track, **case.kwargs)
    with setup_phases() as phases:
        r = bench.timed_run(an)
    info = {k: v for k, v in case.info.items() if k != "girder_section"}
    return dict(info=info, build_s=build, timing=bench.public(r), phases=dict(phases),
                peak_rss_bytes=peak_rss_bytes(), ru_maxrss_bytes=ru_maxrss_bytes())


def child_long(n_spans: int, steps: int, cap_gib: float | None) -> dict:
    """The all-track viaduct (``models.long_viaduct``) under an address-space cap of ``cap_gib`` GiB
    (None: none): its timing and peak RSS, or the MemoryError and its size. Also ``run.py --only long``'s."""
    if cap_gib is not None:
        cap = int(cap_gib * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
    out: dict = dict(cap_gib=cap_gib)
    t = time.perf_counter()
    try:
        case = models.long_viaduct(spans=n_spans, steps=steps)
        out["info"] = dict(case.info)
        out["build_s"] = time.perf_counter() - t
        an = Analysis(case.structure, case.train, case.track, **case.kwargs)
        with setup_phases() as phases:
            r = bench.timed_run(an)
        out.update(timing=bench.public(r), phases=dict(phases), outcome="ran")
    except MemoryError as exc:
        msg = str(exc) or type(exc).__name__
        m = re.search(r"allocate ([\d.]+) ([KMGT]i?B)", msg)
        out.update(outcome="MemoryError", message=msg, asked=f"{m.group(1)} {m.group(2)}" if m else None,
                   failed_after_s=time.perf_counter() - t)
    out.update(peak_rss_bytes=peak_rss_bytes(), ru_maxrss_bytes=ru_maxrss_bytes())
    return out


# ---- OpenSeesPy comparison -----------------------------------------------------------------------------

#: The beam of benchmarks/fine_mesh.py (the paper's 2 × 150 m girder, planar) at two element sizes:
#: 167 + 167 members (1 001 DOFs) and 1 667 + 1 667 (10 001 DOFs).
OPENSEES_H = {1_000: 150 / 167, 10_000: 150 / 1667}


def _os_paths(path: str | None) -> tuple[str | None, str | None]:
    """(PYTHONPATH entry, LD_LIBRARY_PATH entry) for an openseespy installed with ``pip --target``:
    its Linux wheel ships libblas/liblapack in openseespylinux/lib but its liblapack finds libblas only
    on the library path."""
    if not path:
        return None, None
    lib = Path(path) / "openseespylinux" / "lib"
    return path, (str(lib) if lib.is_dir() else None)


def child_opensees_probe() -> dict:
    import openseespy.opensees as ops
    return dict(version=ops.version() if hasattr(ops, "version") else "unknown")


def child_opensees(n_members: int, spans, E: float, A: float, I: float, m: float, alpha: float, beta: float,
                   axles, loads, speed: float, start: float, dt: float, n_steps: int, mid_x: float,
                   repeat: int = 1) -> dict:
    """The same beam in OpenSeesPy: 2D elasticBeamColumn members with consistent mass, Rayleigh
    C = αM + βK, Newmark average acceleration (β = ¼, γ = ½), a linear algorithm factorising once, the
    moving axle forces as consistent (Hermite) nodal forces and moments per node, each a Path time
    series of the whole run (so the stepping loop holds no load updates), one ``analyze(1)`` and one
    ``nodeDisp`` per step. Then the same model once more with one constant nodal load instead of the
    Path series: OpenSees's step without the moving loads (``floor_step_ms``). Times: the best of
    ``repeat`` builds and runs."""
    import openseespy.opensees as ops

    n = n_members
    xs = np.concatenate([[0.0], spans[0] * np.arange(1, n + 1) / n, spans[0] + spans[1] * np.arange(1, n + 1) / n])
    mid = int(np.argmin(np.abs(xs - mid_x))) + 1

    def build(moving: bool) -> int:
        ops.wipe()
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        for k, x in enumerate(xs):
            ops.node(k + 1, float(x), 0.0)
        ops.fix(1, 1, 1, 0)
        ops.fix(n + 1, 0, 1, 0)
        ops.fix(2 * n + 1, 0, 1, 0)
        ops.geomTransf("Linear", 1)
        for e in range(2 * n):
            ops.element("elasticBeamColumn", e + 1, e + 1, e + 2, A, E, I, 1, "-mass", m, "-cMass")
        tag = 0
        if moving:  # consistent nodal loads of the axles at t_j = j·dt: N1..N4 of the cubic Hermite element
            t = dt * np.arange(n_steps + 1)
            fy = np.zeros((len(xs), n_steps + 1))
            mz = np.zeros_like(fy)
            for x_a, p in zip(axles, loads):
                s = start + speed * t - x_a
                on = (s >= xs[0]) & (s <= xs[-1])
                j = np.nonzero(on)[0]
                e = np.clip(np.searchsorted(xs, s[on], side="right") - 1, 0, len(xs) - 2)
                le = xs[e + 1] - xs[e]
                xi = (s[on] - xs[e]) / le
                np.add.at(fy, (e, j), -p * (1 - 3 * xi**2 + 2 * xi**3))
                np.add.at(mz, (e, j), -p * le * (xi - 2 * xi**2 + xi**3))
                np.add.at(fy, (e + 1, j), -p * (3 * xi**2 - 2 * xi**3))
                np.add.at(mz, (e + 1, j), -p * le * (-xi**2 + xi**3))
            for k in range(len(xs)):
                for dof, hist in ((2, fy[k]), (3, mz[k])):
                    if np.any(hist):
                        tag += 1
                        ops.timeSeries("Path", tag, "-dt", dt, "-values", *hist.tolist())
                        ops.pattern("Plain", tag, tag)
                        ops.load(k + 1, 0.0, 1.0 if dof == 2 else 0.0, 1.0 if dof == 3 else 0.0)
        else:
            ops.timeSeries("Constant", 1)
            ops.pattern("Plain", 1, 1)
            ops.load(mid, 0.0, -float(sum(loads)), 0.0)
        ops.rayleigh(alpha, beta, 0.0, 0.0)
        ops.constraints("Plain")
        ops.numberer("RCM")
        ops.system("BandSPD")
        ops.algorithm("Linear", "-factorOnce")
        ops.integrator("Newmark", 0.5, 0.25)
        ops.analysis("Transient")
        return tag

    def stepping() -> tuple[np.ndarray, float]:
        w = np.empty(n_steps + 1)
        w[0] = ops.nodeDisp(mid, 2)
        t = time.perf_counter()
        for j in range(n_steps):
            if ops.analyze(1, dt) != 0:
                raise RuntimeError(f"OpenSees analyze failed at step {j + 1}")
            w[j + 1] = ops.nodeDisp(mid, 2)
        return w, time.perf_counter() - t

    setup, run_s, floor_s = [], [], []
    for _ in range(repeat):  # best of ``repeat``, as ours
        t0 = time.perf_counter()
        n_series = build(True)
        setup.append(time.perf_counter() - t0)
        w, dt_run = stepping()
        run_s.append(dt_run)
        build(False)
        floor_s.append(stepping()[1])
    ops.wipe()
    setup, run_s, floor_s = min(setup), min(run_s), min(floor_s)
    return dict(n_dof=3 * len(xs) - 4, setup_s=setup, stepping_s=run_s, step_ms=1e3 * run_s / n_steps,
                floor_step_ms=1e3 * floor_s / n_steps, peak_m=float(-(w - w[0]).min()), n_series=n_series,
                version=ops.version() if hasattr(ops, "version") else "")


def measure_opensees(args, sizes, repeat: int) -> dict:
    from benchmarks.fine_mesh import AXLE_LOAD, AXLES_X, DT, SPANS, SPEED, planar_beam
    from projects.examples.models import C50_60, ballasted_track_sdl, box_girder_section
    from solver.assembly import rayleigh_coefficients
    from solver.constants import G_ACCEL
    from solver.track import Track
    from solver.vehicles import Train, moving_forces

    extra, ld = _os_paths(args.opensees_path)
    env = _child_env(extra, ld)
    probe = in_child("opensees_probe", {}, 120, env)
    if "error" in probe:
        return dict(outcome="not measured", reason=f"openseespy not importable here ({probe['error']}); "
                    "install it with `pip install --target DIR openseespy` and pass --opensees-path DIR")
    sec, sdl = box_girder_section(), ballasted_track_sdl()
    alpha, beta = rayleigh_coefficients(0.69, 6.0, 0.01)  # fine_mesh.planar_beam's Rayleigh damping
    out = dict(outcome="measured", opensees=probe["version"], sizes=[])
    for size in sizes:
        h = OPENSEES_H[size]
        asm, members, mid = planar_beam(h)
        n_members = len(members) // 2
        start = -2 * h
        duration = (sum(SPANS) + AXLES_X[-1] - start) / SPEED + 0.5
        train = Train([moving_forces([AXLE_LOAD] * len(AXLES_X), list(AXLES_X))], [0.0])
        an = Analysis(asm, train, Track(tuple(members)), speed=SPEED, dt=DT, start=start, duration=duration,
                      output_joints=(mid,), tail=0.5, f_interest=1.0 / (4 * DT), scheme="energy-conserving",
                      interpolation="hermite")
        r = bench.best_of(an, repeat, compiled_steps=True)
        python = bench.best_of(an, repeat, compiled_steps=False)
        res = r["results"]
        w = res.joint_history(mid, "uz")
        ours = dict(n_dof=asm.n, setup_s=r["best_setup_s"], step_ms=r["best_step_ms"], n_steps=r["n_steps"],
                    peak_m=float(-(w - w[0]).min()), python_step_ms=python["best_step_ms"])
        mid_x = float(asm.joint_coords[mid][0])
        os_run = in_child("opensees", dict(
            n_members=n_members, spans=list(SPANS), E=C50_60["E"], A=sec["A"], I=sec["Iy"],
            m=C50_60["rho"] * sec["A"] + sdl["load"] / G_ACCEL, alpha=alpha, beta=beta, axles=list(AXLES_X),
            loads=[AXLE_LOAD] * len(AXLES_X), speed=SPEED, start=start, dt=DT, n_steps=r["n_steps"],
            mid_x=mid_x, repeat=repeat), 1800, env)
        if "error" in os_run:
            out["sizes"].append(dict(size=size, ours=ours, error=os_run["error"]))
            continue
        agree = abs(ours["peak_m"] - os_run["peak_m"]) / abs(os_run["peak_m"])
        out["sizes"].append(dict(size=size, h_m=h, ours=ours, opensees=os_run, peak_rel_diff=agree,
                                 ratio=ours["step_ms"] / os_run["step_ms"],
                                 python_ratio=ours["python_step_ms"] / os_run["step_ms"],
                                 ratio_to_floor=ours["step_ms"] / os_run["floor_step_ms"]))
        print(f"  OpenSees check, {asm.n} DOFs: peak midspan deflection ours {1e3 * ours['peak_m']:.5f} mm, "
              f"OpenSeesPy {1e3 * os_run['peak_m']:.5f} mm, relative difference {agree:.1e} "
              f"({'agrees' if agree <= 1e-4 else 'DOES NOT agree'} to 0.01 %); per step {ours['step_ms']:.3f} "
              f"against {os_run['step_ms']:.3f} ms (OpenSees without the moving loads "
              f"{os_run['floor_step_ms']:.3f} ms)", flush=True)
    return out


# ---- the rows ------------------------------------------------------------------------------------------

def _row(key: str, figure: str, value, unit: str, display: str, model: str, passed=None, **extra) -> dict:
    goal = GOALS[key]
    if passed is None and isinstance(value, (int, float)):
        passed = value <= goal
    return dict(key=key, figure=figure, value=value, unit=unit, measured=display, goal=goal,
                goal_text=f"≤ {goal:g}{' ' if unit not in ('×',) else ''}{unit}", passed=passed,
                as_filed=AS_FILED[key], model=model, **extra)


def row_paper(quick: bool) -> dict:
    """The paper example as a run of its length steps (in Python: 687 steps do not repay loading the
    compiled kernels), and stepped in compiled blocks in a process that has them loaded (a sweep, or
    any run of COMPILED_STEPS_FROM steps or more)."""
    repeat = 1 if quick else 3
    p, c = bench.case_paper(repeat), bench.case_paper(repeat, compiled_steps=True)
    t, i, tc = p["timing"], p["info"], c["timing"]
    return _row("paper", "paper example, total solve", t["total_s"], "s",
                f"{t['total_s']:.3f} s (set-up {t['best_setup_s']:.3f} s + stepping {t['stepping_s']:.3f} s, "
                f"{t['best_step_ms']:.3f} ms/step); compiled steps {tc['total_s']:.3f} s "
                f"({tc['best_step_ms']:.3f} ms/step)",
                f"{i.get('n_dof')} DOF, {i.get('n_wheels', 8)} wheels, {t['n_steps']} steps, best of {repeat}",
                timing=t, compiled_timing=tc, info=i)


def rows_girder(quick: bool, only: set) -> list[dict]:
    size, steps = (10_000, 30) if quick else (100_000, 100)
    g = in_child("girder", dict(size=size, steps=steps), 1800)
    keys = [k for k in ("girder_step", "girder_setup", "girder_memory") if k in only]
    if "error" in g:
        return [_row(k, k, None, "", f"not measured: {g['error']}", f"girder ~{size:.0e} DOF", passed=False)
                for k in keys]
    t, i, ph = g["timing"], g["info"], g["phases"]
    model = f"{i['n_girders']}-girder {i['length']:.0f} m deck, {i['n_dof']} DOF, {i['n_wheels']} wheels, " \
            f"{t['n_steps']} steps, one run in a child process"
    split = ", ".join(f"{name} {ph[name]:.2f} s" for name in ("compile", "static", "factor", "F") if name in ph)
    other = t["setup_s"] - sum(ph.values())
    rows = []
    if "girder_step" in keys:
        rows.append(_row("girder_step", f"per step, {i['n_dof']}-DOF girder", t["step_ms"], "ms",
                         f"{t['step_ms']:.1f} ms", model, timing=t, info=i))
    if "girder_setup" in keys:
        rows.append(_row("girder_setup", "set-up of that girder", t["setup_s"], "s",
                         f"{t['setup_s']:.1f} s ({split}, other {other:.2f} s)",
                         model + f"; model building {g['build_s']:.1f} s not counted", phases=ph,
                         build_s=g["build_s"]))
    if "girder_memory" in keys:
        gb = g["peak_rss_bytes"] / GB
        rows.append(_row("girder_memory", f"peak memory of the {i['n_dof']}-DOF run", gb, "GB",
                         f"{gb:.2f} GB", model + "; VmHWM of that process (its own peak resident set, building included)",
                         peak_rss_bytes=g["peak_rss_bytes"]))
    return rows


def row_wheels(quick: bool) -> dict:
    """Per step with 128 (or 32, quick) wheels against 8 on the 1 km viaduct, stepped in compiled blocks
    (its runs at line speed take ≈ 6 000 steps of 2 ms: COMPILED_STEPS_FROM and more) and, for
    comparison, in Python."""
    counts, steps, repeat = ((8, 32), 30, 1) if quick else ((8, 128), 150, 3)
    w, _ = bench.case_wheels(counts, steps, repeat, compiled_steps=True)
    p, _ = bench.case_wheels(counts, steps, repeat, compiled_steps=False)
    lo, hi = w[0]["timing"]["best_step_ms"], w[-1]["timing"]["best_step_ms"]
    plo, phi = p[0]["timing"]["best_step_ms"], p[-1]["timing"]["best_step_ms"]
    i = w[-1]["info"]
    return _row("wheels", f"per step, {counts[-1]} wheels / 8 wheels", hi / lo, "×",
                f"{hi / lo:.2f}× ({hi:.2f} / {lo:.2f} ms; stepped in Python {phi / plo:.2f}×, "
                f"{phi:.2f} / {plo:.2f} ms)",
                f"1 km viaduct, {i['n_dof']} DOF, {counts[0]} and {counts[-1]} wheels ({i['n_cars']} ICE3 coaches), "
                f"{steps} steps, best of {repeat}, compiled steps",
                per_step_ms={str(c): r["timing"]["best_step_ms"] for c, r in zip(counts, w)},
                python_per_step_ms={str(c): r["timing"]["best_step_ms"] for c, r in zip(counts, p)})


def sweep_project(n_coaches: int):
    """The bundled viaduct-3d example with its train replaced by ``n_coaches`` ICE 3 coaches of the
    vehicle library, coupled with no gap."""
    from projects.fileio import loads_project
    from projects.vehicle_library import library_row

    path = ROOT / "projects" / "examples" / "viaduct-3d.vtsi.json"
    data = json.loads(path.read_text(encoding="utf-8"))
    car = library_row("ICE 3 coach")
    tid = f"{n_coaches} ICE3 coaches"
    data["vehicles"] = [car]
    data["trains"] = [dict(id=tid, cars=[dict(vehicle=car["id"])] + [dict(vehicle=car["id"], gap=0.0)] *
                           (n_coaches - 1))]
    for a in data["analyses"]:
        a["train"] = tid
    return loads_project(json.dumps(data), source=f"{path.name} with {tid}")


def row_sweep(quick: bool) -> dict:
    from projects.compile import compile_analysis
    from projects.sweep import run_sweep
    from solver.integrator import plan

    n_coaches, workers = (2, 2) if quick else (8, 2)
    speeds_kmh = [150.0, 400.0] if quick else [150.0 + 5.0 * k for k in range(51)]
    project = sweep_project(n_coaches)
    compiled = compile_analysis(project)
    an = compiled.analysis
    steps = [plan(dataclasses.replace(an, speed=v * KMH)).n_steps for v in (speeds_kmh[0], speeds_kmh[-1])]
    stamps: list[float] = []
    t = time.perf_counter()
    res = run_sweep(project, workers=workers, speeds=[v * KMH for v in speeds_kmh], fast=False,
                    on_case=lambda index, case: stamps.append(time.perf_counter() - t))
    wall = time.perf_counter() - t
    ok = res.complete and res.method == "coupled" and len(res.cases) == len(speeds_kmh)
    env = next(iter(res.envelopes.values()))
    return _row("sweep", f"coupled sweep, {n_coaches} ICE3 coaches × {len(speeds_kmh)} speeds", wall, "s",
                f"{wall:.1f} s ({len(res.cases)} cases, {res.method}, {workers} workers; first case done at "
                f"{min(stamps, default=float('nan')):.1f} s)",
                f"viaduct-3d, {an.structure.n} DOF, {an.train.n_wheels} wheels, {len(speeds_kmh)} speeds "
                f"{speeds_kmh[0]:g}–{speeds_kmh[-1]:g} km/h, {steps[0]}–{steps[-1]} steps per case "
                f"(Δt = {an.dt:g} s), the analysis's own damping",
                passed=(wall <= GOALS["sweep"]) and ok, complete=res.complete, method=res.method,
                n_cases=len(res.cases), case_done_s=stamps, peak_deck_acceleration_m_s2=env.deck_acceleration,
                governing_speed_kmh=env.deck_acceleration_speed / KMH)


def row_opensees(args, quick: bool) -> dict:
    if not args.opensees:
        return _row("opensees", "per step vs OpenSeesPy", None, "×", "not measured (run with --opensees)",
                    "planar 2 × 150 m beam, 8 moving axle forces", passed=None)
    sizes = (1_000,) if quick else (1_000, 10_000)
    m = measure_opensees(args, sizes, 1 if quick else 3)
    if m["outcome"] != "measured":
        return _row("opensees", "per step vs OpenSeesPy", None, "×", f"not measured: {m['reason']}",
                    "planar 2 × 150 m beam, 8 moving axle forces", passed=None, detail=m)
    good = [s for s in m["sizes"] if "ratio" in s]
    ratios = [s["ratio"] for s in good]
    agree = all(s["peak_rel_diff"] <= 1e-4 for s in good) and len(good) == len(sizes)
    text = " / ".join(f"{s['ratio']:.2f}×" for s in good) + \
        f" at {' / '.join(str(s['ours']['n_dof']) for s in good)} DOF (peaks differ by " + \
        ", ".join(f"{s['peak_rel_diff']:.0e}" for s in good) + " relative; against OpenSees without the " + \
        "moving loads " + " / ".join(f"{s['ratio_to_floor']:.2f}×" for s in good) + "; stepped in Python " + \
        " / ".join(f"{s['python_ratio']:.2f}×" for s in good) + ")"
    if not agree:
        text += ": the peaks do not agree to 0.01 %, the timing means little"
    n = good[0]["ours"]["n_steps"] if good else 0
    return _row("opensees", "per step vs OpenSeesPy, same beam and loads", max(ratios) if ratios else None, "×",
                text, f"planar 2 × 150 m beam (fine_mesh.py), 8 moving 150 kN axles, 200 km/h, {n} steps; ours "
                f"energy-conserving + Hermite track basis, compiled steps, OpenSeesPy {m['opensees']} Newmark ¼ ½, BandSPD",
                passed=(agree and bool(ratios) and max(ratios) <= GOALS["opensees"]), detail=m)


def row_track_length(args, quick: bool) -> dict:
    n_spans, steps = (42, 5) if quick else (models.LONG_VIADUCT["n_spans"], 20)
    runs = []
    for spans in ((n_spans,) if quick else (42, n_spans)):  # full: also a 1.7 km one, for the trend
        runs.append(in_child("long", dict(n_spans=spans, steps=steps, cap_gib=args.memory_cap), 900))
    last = runs[-1]
    if "error" in last:
        return _row("track_length", "memory vs track length", None, "GB", f"not measured: {last['error']}",
                    f"{n_spans} × {models.LONG_VIADUCT['span']:g} m all-track viaduct", passed=False, runs=runs)
    i = last["info"]
    model = f"{i['length'] / 1e3:.1f} km all-track viaduct, {i['n_dof']} DOF, {i['n_track_members']} track " \
            f"members of {i['element_length']:g} m, {i['n_wheels']} wheels, {steps} steps, child process capped " \
            f"at {args.memory_cap:g} GiB of address space"
    trend = "; ".join(f"{r['info']['length'] / 1e3:.1f} km: " +
                      (f"{r['peak_rss_bytes'] / GB:.2f} GB" if r.get("outcome") == "ran" else
                       f"MemoryError (asked for {r.get('asked')})") for r in runs if "info" in r)
    if last.get("outcome") == "MemoryError":
        return _row("track_length", "memory vs track length", None, "GB",
                    f"MemoryError (asked for {last.get('asked') or '?'}) after {last['failed_after_s']:.1f} s",
                    model + f" [{trend}]", passed=False, runs=runs)
    gb = last["peak_rss_bytes"] / GB
    return _row("track_length", "memory vs track length", gb, "GB", f"ran: peak {gb:.2f} GB [{trend}]", model,
                runs=runs)


# ---- output --------------------------------------------------------------------------------------------

def table(res: dict) -> str:
    m = res["machine"]
    load = m.get("load_average_start")
    lines = [f"Issue 17 targets{' (QUICK)' if res['quick'] else ''} — {m['date']} — {m['cpu_count']} CPUs, "
             f"{m['platform']}, Python {m['python']}, numpy {m['numpy']}, scipy {m['scipy']}, {m['blas']}, "
             f"BLAS threads {m['blas_threads']}" + (f", load avg at start {load[0]:.2f}" if load else ""), ""]
    w1 = max([len(r["figure"]) for r in res["rows"]] + [6])
    w2 = max([len(r["measured"]) for r in res["rows"]] + [8])
    hdr = f"{'figure':{w1}s} | {'measured':{w2}s} | {'goal':9s} | pass"
    lines += [hdr, "-" * len(hdr)]
    for r in res["rows"]:
        ok = "—" if r["passed"] is None else ("PASS" if r["passed"] else "FAIL")
        lines.append(f"{r['figure']:{w1}s} | {r['measured']:{w2}s} | {r['goal_text']:9s} | {ok}")
    lines.append("")
    for r in res["rows"]:
        lines.append(f"{r['key']}: {r['model']}")
    if load and m.get("cpu_count") and load[0] >= 0.5 * m["cpu_count"]:
        lines.append(f"NOTE: load average {load[0]:.2f} at the start: other processes were using the CPUs.")
    return "\n".join(lines)


def main(args) -> dict:
    only = [c.strip() for c in args.only.split(",") if c.strip()]
    unknown = set(only) - set(ROWS)
    if unknown:
        raise SystemExit(f"--only: unknown row(s) {', '.join(sorted(unknown))}; use {', '.join(ROWS)}")
    quick = args.quick
    res: dict = dict(machine=bench.machine_info(1), quick=quick, goals_source="issue 17, 'Solver speed near the "
                     "hardware limit' (docs/design.md §8)", rows=[])
    t_all = time.perf_counter()
    girder = [k for k in ("girder_step", "girder_setup", "girder_memory") if k in only]
    done: dict = {}
    for key in ROWS:  # the issue's order
        if key not in only or key in done:
            continue
        t = time.perf_counter()
        print(f"[{key}] …", flush=True)
        if key in girder:
            for r in rows_girder(quick, set(only)):
                done[r["key"]] = r
        elif key == "paper":
            done[key] = row_paper(quick)
        elif key == "wheels":
            done[key] = row_wheels(quick)
        elif key == "sweep":
            done[key] = row_sweep(quick)
        elif key == "opensees":
            done[key] = row_opensees(args, quick)
        elif key == "track_length":
            done[key] = row_track_length(args, quick)
        print(f"[{key}] {time.perf_counter() - t:.1f} s", flush=True)
    res["rows"] = [done[k] for k in ROWS if k in done]
    res["machine"]["load_average_end"] = list(os.getloadavg()) if hasattr(os, "getloadavg") else None
    res["wall_time_s"] = time.perf_counter() - t_all
    print()
    print(table(res))
    print(f"\nwall time {res['wall_time_s']:.1f} s")
    out = Path(args.out) if args.out else HERE / "results" / "targets.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(res, indent=2, default=bench.json_default) + "\n", encoding="utf-8")
    print(f"results written to {out}")
    return res


def _child_main(args) -> None:
    fn = globals()[f"child_{args.child}"]
    result = fn(**json.loads(args.child_args))
    print(RESULT_TAG + json.dumps(result, default=bench.json_default), flush=True)


if __name__ == "__main__":
    if ARGS.child:
        _child_main(ARGS)
    else:
        main(ARGS)
