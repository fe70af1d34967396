"""The `vtsi` command: run, validate, export and inspect analyses from a terminal.

    vtsi run PROJECT [--analysis ID] [-o RESULTS.h5]   run one analysis, print a summary
    vtsi sweep PROJECT --analysis ID [--speeds 150:360:5] [--trains T1,T2] [--workers N]
               [--scheduler ADDRESS] [-o SWEEP.csv]    run a speed sweep, print a table per train
    vtsi validate PROJECT [--compile]                  print every problem of a project
    vtsi export RESULTS --csv DIR                      write a results file's histories as CSV
    vtsi info RESULTS [--project PROJECT]              what a results file holds; stale check
    vtsi gui [PROJECT] [--run] [--screenshot FILE.png] open the GUI (PROJECT: a file or an example name);
                                                       with --screenshot render the window to a PNG and
                                                       exit (after running the first analysis: --run)
    vtsi                                               the same as `vtsi gui`

Exit codes: 0 done; 1 done with a warning that makes results suspect (contact
tension in ``run`` or in any case of ``sweep``, a failed design check in ``sweep``, stale results in
``info``); 2 bad input (a project that does
not load, validate or compile, a missing or unreadable file) or a failed run;
130 interrupted (Ctrl-C). Every error is a message, never a traceback, unless
``--debug`` is given.

This module only parses arguments and prints: the work is done by ``projects``
(``fileio``, ``validation``, ``compile``, ``results_io``, ``summary``), which
the GUI uses too. Nothing here imports Qt: `gui` hands over to :mod:`app.gui`.
"""
from __future__ import annotations

import argparse
import os
import shutil
import sys
import time
import traceback
from pathlib import Path

OK, WARNINGS, BAD_INPUT, INTERRUPTED = 0, 1, 2, 130



# --------------------------------------------------------------------------- helpers


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("vtsi")
    except Exception:  # noqa: BLE001 - not installed (running from a checkout)
        return "unknown"


def _err(*lines: str) -> None:
    for line in lines:
        print(line, file=sys.stderr)


def _examples() -> list[tuple[str, Path]]:
    """(name, path) of the bundled example projects ([] while there are none)."""
    try:
        from projects import examples
    except ImportError:
        return []
    out = []
    try:
        for item in examples.list_examples():
            name = item if isinstance(item, str) else getattr(item, "name", str(item))
            try:
                path = Path(examples.example_path(name))
            except Exception:  # noqa: BLE001
                path = Path(str(item))
            if name.endswith(".vtsi.json"):
                name = name[: -len(".vtsi.json")]
            out.append((name, path))
    except Exception:  # noqa: BLE001 - the list is a convenience
        return out
    return out


def project_path(text: str) -> tuple[Path, bool]:
    """The project file named on the command line: a path, or the name of a bundled example
    (``ss-beam-sprung-mass``); returns (path, is_example)."""
    path = Path(text)
    if path.exists() or os.sep in text or (os.altsep and os.altsep in text):
        return path, False
    for name, example in _examples():
        if text in (name, example.name):
            return example, True
    return path, False


def project_beside(results: Path) -> Path | None:
    """The project file beside a results file (``paper.vtsi.h5`` → ``paper.vtsi.json``), if it exists."""
    name = results.name
    stem = name[: -len(".h5")] if name.endswith(".h5") else results.stem
    for candidate in (results.with_name(stem + ".json"), results.with_name(stem + ".vtsi.json")):
        if candidate.is_file():
            return candidate
    return None


class ProgressBar:
    """A one-line text progress bar on a stream: redrawn at most ``rate`` times a second on a
    terminal; elsewhere (a pipe, a log file) only the final line is written."""

    def __init__(self, stream=None, rate: float = 10.0, tty: bool | None = None, unit: str = "step"):
        self.unit = unit  # "step" (a run: shows t) or "case" (a sweep)
        self.stream = sys.stderr if stream is None else stream
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)()) if tty is None else tty
        self.interval = 1.0 / rate
        self.start = time.perf_counter()
        self._last = -1.0
        self._drawn = False

    def _line(self, step: int, n: int, t: float) -> str:
        elapsed = time.perf_counter() - self.start
        frac = step / n if n else 1.0
        at = f"  t = {t:.3f} s" if self.unit == "step" else ""
        tail = f" {100 * frac:5.1f}%  {self.unit} {step}/{n}{at}  {elapsed:.1f} s"
        width = max(10, min(40, shutil.get_terminal_size((80, 20)).columns - len(tail) - 3))
        fill = int(round(frac * width))
        return f"[{'#' * fill}{'.' * (width - fill)}]{tail}"

    def message(self, text: str) -> None:
        if self.tty:
            self.stream.write(f"\r{text}\x1b[K")
            self.stream.flush()
            self._drawn = True

    def update(self, step: int, n: int, t: float) -> None:
        if not self.tty:
            return
        now = time.perf_counter()
        if now - self._last >= self.interval or step == n:
            self._last = now
            self.stream.write("\r" + self._line(step, n, t) + "\x1b[K")
            self.stream.flush()
            self._drawn = True

    def finish(self, step: int, n: int, t: float) -> None:
        line = self._line(step, n, t)
        self.stream.write(("\r" + line + "\x1b[K\n") if self.tty else line + "\n")
        self.stream.flush()

    def abandon(self) -> None:
        if self.tty and self._drawn:
            self.stream.write("\n")
            self.stream.flush()


# --------------------------------------------------------------------------- commands


def _load(text: str):
    from projects.fileio import load_project

    path, is_example = project_path(text)
    return path, is_example, load_project(path)


def _invalid(path, project) -> bool:
    """Print every validation problem of ``project``; True if there were any (then nothing runs)."""
    from projects.validation import validate

    problems = validate(project)
    if problems:
        _err(f"{path}: {len(problems)} problem{'s' if len(problems) != 1 else ''}; nothing was run:",
             *(f"  - {p}" for p in problems))
    return bool(problems)


def cmd_run(args) -> int:
    path, is_example, project = _load(args.project)
    from projects.compile import compile_analysis, run_compiled, solver_problems
    from projects.errors import ProjectError
    from solver.errors import SolverError
    from solver.integrator import plan
    from projects.results_io import results_path_for, save_results
    from projects.summary import summarise

    if _invalid(path, project):
        return BAD_INPUT
    out = Path(args.output) if args.output else results_path_for(path, in_cwd=is_example)
    bar = ProgressBar(tty=False if args.no_progress else None)
    bar.message("compiling and setting up …")
    compiled = compile_analysis(project, args.analysis)
    try:
        size = plan(compiled.analysis).size  # a run too large is refused here, before anything is allocated
    except SolverError as e:
        raise ProjectError(solver_problems(e, compiled), "the run is refused; nothing was run") from None
    if size.large:
        bar.abandon()
        print(f"large run: {size.text()}", flush=True)
    gen = run_compiled(compiled)
    last = None
    try:
        while True:
            last = next(gen)
            bar.update(last.step, last.n_steps, last.t)
    except StopIteration as done:
        compiled, results = done.value
    except KeyboardInterrupt:
        gen.close()
        bar.abandon()
        _err("interrupted: the run was cancelled and no results were written")
        return INTERRUPTED
    except BaseException:
        bar.abandon()
        raise
    wall = time.perf_counter() - bar.start
    if last is not None:
        bar.finish(last.step, last.n_steps, last.t)
    summary = summarise(compiled, results, wall_time=wall)
    for line in summary.lines():
        print(line)
    try:
        save_results(out, compiled, results, project=project)
    except (ProjectError, OSError) as e:
        why = "; ".join(p.message for p in e.problems) if isinstance(e, ProjectError) else _os_text(e)
        _err(f"error: the run finished but the results could not be written to {out}: {why}")
        return BAD_INPUT
    print(f"results written to {out}")
    if results.idle_trains:
        _err(f"warning: {', '.join(results.idle_trains)} never loaded the bridge (see the warnings)")
    return WARNINGS if not summary.valid or results.idle_trains else OK


def default_sweep_path(project: Path, in_cwd: bool = False) -> Path:
    """``paper.vtsi.json`` → ``paper.vtsi.sweep.csv`` beside it (in the current directory for an example)."""
    return _beside(project, ".sweep.csv", in_cwd)


def _sweep_table(result) -> list[str]:
    """Per train (and bridge variant, when the sweep has variants): cases, and the worst of each
    metric with a summary (:data:`solver.metrics.METRICS`), some with the speed it occurs at (the
    governing speed of the peak deck acceleration)."""
    from projects.sweep import KMH
    from projects.sweep.cases import has_variants, metrics_shown
    from solver.metrics import METRICS

    def num(v, fmt):
        return "-" if v != v else format(v, fmt)  # NaN: nothing to measure

    shown = [(key, METRICS[key].summary) for key in metrics_shown(result.cases) if METRICS[key].summary is not None]

    def cells(e, key, show):
        value = num(e.values[key] * show.scale, show.fmt)
        if not show.speed:
            return [value]
        speed = num(e.speeds[key] / KMH, ".1f")
        return [speed, value] if show.speed_first else [value, speed]

    def headers(show):
        return [show.header] if not show.speed else \
            ([show.speed, show.header] if show.speed_first else [show.header, show.speed])

    envelopes = list(result.envelopes.values())
    variant = ("variant",) if has_variants(envelopes) else ()
    head = ("train", *variant, "cases", *(h for _, show in shown for h in headers(show)), "tension")
    rows = [(e.train, *((e.variant,) if variant else ()), str(e.n_cases),
             *(c for key, show in shown for c in cells(e, key, show)), "YES" if e.contact_tension else "no")
            for e in envelopes]
    widths = [max(len(r[k]) for r in (head, *rows)) for k in range(len(head))]
    fmt = lambda r: "  ".join(c.ljust(w) if k == 0 else c.rjust(w) for k, (c, w) in enumerate(zip(r, widths)))  # noqa: E731
    return [fmt(head), fmt(tuple("-" * w for w in widths)), *map(fmt, rows)]


def _resonance_lines(result) -> list[str]:
    """n₀ of the bridge and, per train, its spacing D and the resonance speeds n₀·D/i in the swept
    range; with bridge variants, n₀, the EN frequency limit and the resonance speeds of each."""
    from projects.sweep import KMH

    n0 = getattr(result, "n0", float("nan"))
    if n0 != n0:
        return []

    def trains(variant, indent):
        out = []
        for train in result.trains:
            D = result.spacings.get(train, float("nan"))
            speeds = result.resonances(train, variant)
            listed = ", ".join(f"{v / KMH:.1f}" for v in speeds) + " km/h" if speeds else "none"
            out.append(f"{indent}{train}: D = {D:.3f} m: {listed}" if D == D else
                       f"{indent}{train}: no regular spacing D")
        return out

    if not result.variants:
        return [f"first vertical frequency n₀ = {n0:.3f} Hz; resonance speeds v = n₀·D/i (i = 1…4) in the swept "
                "range:", *trains(None, "  ")]
    lines = [f"nominal bridge: first vertical frequency n₀ = {n0:.3f} Hz (the bridge values below); per variant, "
             "n₀, the EN frequency limit and the resonance speeds v = n₀·D/i (i = 1…4) in the swept range:"]
    for vid, v in result.variants.items():
        lines.append(f"  variant {vid} (mass × {v.variant.mass:g}, stiffness × {v.variant.stiffness:g}): "
                     f"n₀ = {v.n0:.3f} Hz, EN limit {v.f_cut:.2f} Hz")
        lines += trains(vid, "    ")
    return lines


def _damping_lines(result) -> list[str]:
    """The EN damping of each train (:meth:`projects.sweep.SweepResult.damping_described`); nothing
    with the analysis's own damping."""
    lines = [f"  {label}: {text}" for label, text in result.damping_described()]
    return ["damping (sweep.damping 'EN 1991-2'):", *lines] if lines else []


def _bridge_lines(result) -> list[str]:
    """The bridge-level values of the sweep, one line each, generated from the catalogue
    (:data:`solver.metrics.BRIDGE_METRICS`): label, value (or verdict, or "not applicable"), and how
    it was found or why it was not."""
    from projects.sweep.bridge_metrics import detail, shown
    from solver.metrics import BRIDGE_METRICS

    bridge = getattr(result, "bridge", None) or {}
    rows = [(BRIDGE_METRICS[key].display.header, shown(key, value), detail(value)) for key, value in bridge.items()]
    if not rows:
        return []
    wl, wv = max(len(r[0]) for r in rows), max(len(r[1]) for r in rows)
    nominal = " on the nominal model (not per variant)" if getattr(result, "variants", None) else ""
    return [f"bridge (EN 1990 A2 / EN 1991-2, once per sweep{nominal}; every clause to verify):",
            *(f"  {label:<{wl}}  {value:<{wv}}  {why}".rstrip() for label, value, why in rows)]


def _enhancement_lines(project, result) -> list[str]:
    """The design values of the sweep's effects (the deck deflection, M_y and V_z at its sections)
    per train (and bridge variant), the governing one of each effect with its train (and variant),
    and the Annex C comparison of its project trains, as fixed-width tables generated from
    :func:`projects.sweep.effects.design_rows`, :func:`~projects.sweep.effects.governing_rows` and
    :func:`~projects.sweep.effects.enhancement_rows`; the notes (Φ, φ″'s speed, why a value is
    missing) once each below."""
    from projects.sweep.effects import design_rows, design_values, enhancement_rows, governing_rows

    values = design_values(project, result)
    header, rows = design_rows(values)
    if not rows:
        return []
    unit, note = header.index("unit"), header.index("note")

    def cells(row):
        return [f"{row[0]} ({row[unit]})", *(c for k, c in enumerate(row) if k not in (0, unit, note))]

    lines = ["dynamic enhancement and design values (EN 1991-2 6.4.6.5(3), Annex C; every clause to verify):",
             *_table([cells(header)] + [cells(r) for r in rows], "  ", left=header.index("y_stat") - 1),
             *(f"  note: {n}" for n in dict.fromkeys(r[note] for r in rows) if n)]
    head, governing = governing_rows(values)
    if governing:
        lines += ["governing design value of each effect (the largest in magnitude over the trains"
                  + (" and variants" if "governing variant" in head else "") + "):",
                  *_table([[f"{r[0]} ({r[1]})", *r[2:]] for r in [head, *governing]], "  ", left=len(head) - 2)]
    head, annex = enhancement_rows(project, result)
    if annex:
        lines += ["Annex C dynamic factor of the real trains beside the dynamic analysis's largest 1 + φ′_dyn:",
                  *_table([head] + annex, "  ", left=1 + ("variant" in head))]
    return lines


def _table(rows, indent: str = "", left: int = 1) -> list[str]:
    """Rows of cells as fixed-width lines: the first ``left`` columns left-aligned (names), the
    others right-aligned (numbers), a rule under the first row."""
    widths = [max(len(r[k]) for r in rows) for k in range(len(rows[0]))]
    fmt = lambda r: indent + "  ".join(c.ljust(w) if k < left else c.rjust(w)  # noqa: E731
                                       for k, (c, w) in enumerate(zip(r, widths)))
    return [fmt(rows[0]), fmt(["-" * w for w in widths]), *map(fmt, rows[1:])]


def _swept(args, project):
    """Run the sweep the arguments ask for (``--analysis``, ``--speeds``, ``--trains``, ``--workers``,
    ``--scheduler``) with a progress bar; the SweepResult, or an exit code (bad input, interrupted)."""
    from projects.sweep import parse_speed_range, run_sweep, sweep_cases

    speeds = parse_speed_range(args.speeds) if args.speeds else None
    trains = [t.strip() for t in args.trains.split(",") if t.strip()] if args.trains else None
    if args.workers is not None and args.workers < 1:
        _err(f"error: --workers {args.workers}: accepted: a whole number ≥ 1")
        return BAD_INPUT
    cases = sweep_cases(project, args.analysis, speeds=speeds, trains=trains)
    bar = ProgressBar(tty=False if args.no_progress else None, unit="case")
    where = f"on {args.scheduler}" if args.scheduler else (
        "in this process" if args.workers == 1 else f"on {args.workers or os.cpu_count()} worker processes")
    bar.message(f"running {len(cases)} cases {where} …")

    def progress(done, total):
        bar.update(done, total, 0.0)

    try:
        result = run_sweep(project, args.analysis, workers=args.workers, scheduler=args.scheduler,
                           progress=progress, speeds=speeds, trains=trains)
    except KeyboardInterrupt:
        bar.abandon()
        _err("interrupted: the sweep was cancelled and no results were written")
        return INTERRUPTED
    except BaseException:
        bar.abandon()
        raise
    bar.finish(len(result.cases), result.total, 0.0)
    return result


def _contact_loss_lines(result) -> list[str]:
    """Unilateral contact: the speed range per train (and variant) in which a wheel lost contact."""
    out = []
    for (train, variant), (lo, hi, n) in result.contact_loss_speeds().items():
        on = f" on variant '{variant}'" if variant is not None else ""
        runs = sum(1 for c in result.cases if c.train == train and c.variant == variant)
        out.append(f"loss of contact: train '{train}'{on} from {3.6 * lo:.1f} to {3.6 * hi:.1f} km/h "
                   f"({n} of {runs} speeds)")
    return out


def cmd_sweep(args) -> int:
    path, is_example, project = _load(args.project)
    if _invalid(path, project):
        return BAD_INPUT
    out = Path(args.output) if args.output else default_sweep_path(path, in_cwd=is_example)
    result = _swept(args, project)
    if isinstance(result, int):
        return result
    print(f"sweep of analysis '{result.analysis_id}': {len(result.cases)} cases "
          f"({len(result.trains)} train{'s' if len(result.trains) != 1 else ''}) in {result.wall_time:.2f} s")
    for line in _sweep_table(result):
        print(line)
    for line in _resonance_lines(result):
        print(line)
    for line in _damping_lines(result):
        print(line)
    for line in _bridge_lines(result):
        print(line)
    for line in _enhancement_lines(project, result):
        print(line)
    for c in result.cases:
        if c.contact_tension:
            on = f" on variant '{c.variant}'" if c.variant is not None else ""
            print(f"CONTACT TENSION: train '{c.train}'{on} at {c.kmh:.1f} km/h: the results after the first tension "
                  "are not valid")
    for line in _contact_loss_lines(result):
        print(line)
    seen = set()
    for c in result.cases:
        for w in c.warnings:
            if w not in seen and not w.startswith("contact tension"):
                seen.add(w)
                print(f"warning: {w}")
    result.to_csv(out)
    print(f"sweep written to {out}")
    from projects.checks import check_sweep, checks_to_csv

    checks = check_sweep(project, result)
    checks_out = checks_path(out)
    if checks:
        print("design checks (EN 1990 A2 / EN 1991-2):")
        for line in _checks_table(checks):
            print(line)
    else:
        print("design checks: none apply (no design limits, or nothing they bound was measured)")
    checks_to_csv(checks, checks_out)
    print(f"checks written to {checks_out}")
    failed = [c for c in checks if c.failed]
    if failed:
        print(f"{len(failed)} design check{'s' if len(failed) != 1 else ''} FAILED: "
              f"{', '.join(c.name for c in failed)}")
    return WARNINGS if result.contact_tension or failed else OK


def cmd_report(args) -> int:
    """Sweep an analysis and write its calculation report (HTML, and PDF with --pdf)."""
    path, is_example, project = _load(args.project)
    if _invalid(path, project):
        return BAD_INPUT
    result = _swept(args, project)
    if isinstance(result, int):
        return result
    from projects.checks import check_sweep
    from projects.fileio import write_atomically
    from projects.report import assessment_report, to_html

    report = assessment_report(project, result, str(path))
    out = Path(args.output) if args.output else _beside(path, ".report.html", in_cwd=is_example)
    write_atomically(str(out), to_html(report).encode("utf-8"))
    print(f"report written to {out}")
    if args.pdf:
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")  # no window is shown: any platform will do
        from PySide6.QtGui import QGuiApplication

        from ui.report_pdf import write_pdf

        app = QGuiApplication.instance() or QGuiApplication(sys.argv[:1])  # noqa: F841 - fonts need it
        print(f"PDF written to {write_pdf(report, args.pdf)}")
    failed = [c for c in check_sweep(project, result) if c.failed]
    if failed:
        print(f"{len(failed)} design check{'s' if len(failed) != 1 else ''} FAILED: "
              f"{', '.join(c.name for c in failed)}")
    return WARNINGS if result.contact_tension or failed else OK


def _beside(project: Path, suffix: str, in_cwd: bool) -> Path:
    """``paper.vtsi.json`` → ``paper.vtsi<suffix>`` beside it (in the current directory for an example)."""
    stem = project.name[: -len(".json")] if project.name.endswith(".json") else project.stem
    return Path(stem + suffix) if in_cwd else project.with_name(stem + suffix)


def checks_path(sweep_csv: Path) -> Path:
    """``x.sweep.csv`` → ``x.sweep-checks.csv`` beside it."""
    return sweep_csv.with_name(sweep_csv.stem + "-checks.csv")


def _checks_table(checks) -> list[str]:
    """One line per design check: PASS / FAIL / NOT APPLICABLE, value, limit, governing train (and
    bridge variant, when the sweep has variants), km/h and joint, source; then why each check that
    is not applicable is not."""
    from projects.sweep import KMH
    from projects.sweep.cases import has_variants

    variant = has_variants(checks)
    head = ("check", "result", "value", "limit", "unit", "train", *(("variant",) if variant else ()), "km/h",
            "location", "source")
    rows = [(c.name, c.status, "-" if c.passed is None else f"{c.value:.4g}", f"{c.limit:.4g}", c.unit,
             c.train or "-", *((c.variant or "-",) if variant else ()),
             "-" if c.speed is None else f"{c.speed / KMH:.1f}",
             "-" if c.location is None else str(c.location), c.source) for c in checks]
    widths = [max(len(r[k]) for r in (head, *rows)) for k in range(len(head))]
    right = {2, 3, head.index("km/h")}
    fmt = lambda r: "  ".join(c.rjust(w) if k in right else c.ljust(w)  # noqa: E731
                              for k, (c, w) in enumerate(zip(r, widths))).rstrip()
    why = [f"  not applicable: {c.name}: {c.note}" for c in checks if c.passed is None]
    return [fmt(head), fmt(tuple("-" * w for w in widths)), *map(fmt, rows), *why]


def cmd_validate(args) -> int:
    from projects.errors import ProjectError
    from projects.validation import validate

    try:
        path, _, project = _load(args.project)
    except ProjectError as e:  # loading validates: a file that does not load lists every problem
        path, project, problems = project_path(args.project)[0], None, list(e.problems)
    else:
        problems = list(validate(project))
    if project is not None and not problems and args.compile:
        from projects.compile import compile_analysis

        for row in project.table("analyses"):
            try:
                compile_analysis(project, row.get("id"))
            except ProjectError as e:
                problems.extend(p for p in e.problems if p not in problems)
    if problems:
        print(f"{path}: {len(problems)} problem{'s' if len(problems) != 1 else ''}:")
        for p in problems:
            print(f"  - {p}")
        return BAD_INPUT
    singular = {"joints": "joint", "members": "member", "tracks": "track", "trains": "train", "analyses": "analysis"}
    counts = ", ".join(f"{len(project.table(t))} {t if len(project.table(t)) != 1 else one}"
                       for t, one in singular.items())
    print(f"{path}: valid ({counts})" + ("; every analysis compiles" if args.compile else ""))
    return OK


def cmd_schema(args) -> int:
    import json

    from projects.fileio import write_atomically
    from projects.schema import json_schema

    text = json.dumps(json_schema(), indent=2, ensure_ascii=False) + "\n"
    if args.output is None:
        print(text, end="")
    else:
        write_atomically(args.output, text.encode("utf-8"))
        print(f"JSON Schema written to {args.output}")
    return OK


def cmd_export(args) -> int:
    from projects.results_io import export_csv, load_results

    results = load_results(Path(args.results))
    files = export_csv(results, Path(args.csv))
    print(f"{len(files)} CSV file{'s' if len(files) != 1 else ''} written to {args.csv}:")
    for f in files:
        print(f"  {f}")
    return OK


def cmd_info(args) -> int:
    from projects.results_io import load_results
    from projects.summary import summarise

    path = Path(args.results)
    rf = load_results(path)
    print(f"results file: {path}")
    wheels = list(rf.wheel_labels)
    rows = [
        ("analysis", rf.analysis_id),
        ("project", rf.project_name or None),
        ("created", rf.created),
        ("vtsi version", rf.solver_version),
        ("project hash", rf.project_hash),
        ("steps", f"{rf.n_steps} of Δt = {rf.dt:g} s, {float(rf.t[-1]) if len(rf.t) else 0.0:.4g} s"),
        ("speed", f"{rf.speed:g} m/s ({3.6 * rf.speed:.1f} km/h)"),
        ("wheels", f"{len(wheels)}" + (f" ({', '.join(wheels[:4])}{', …' if len(wheels) > 4 else ''})" if wheels else "")),
        ("moving-force axles", str(len(rf.axle_labels)) if len(rf.axle_labels) else None),
        ("output joints", ", ".join(rf.output_joint_ids) or "none"),
        ("output members", ", ".join(rf.output_member_ids) or "none"),
        ("valid", "yes (no contact tension)" if rf.valid else "NO: contact tension"),
        ("warnings", str(len(rf.warnings)) if rf.warnings else "none"),
    ]
    width = max(len(k) for k, _ in rows)
    for key, value in rows:
        if value is not None:
            print(f"  {key:<{width}}  {value}")
    print("summary:")
    for line in summarise(None, rf).lines()[1:]:
        print(f"  {line}")

    project_file = Path(args.project) if args.project else project_beside(path)
    if project_file is None:
        print("stale check: no project file given (--project) or found beside the results"
              + ("; the project's JSON is stored in the results file" if rf.project_json else ""))
        return OK
    from projects.fileio import load_project

    project = load_project(project_file)
    if rf.is_stale(project):
        print(f"STALE: {project_file} has changed since these results were computed; run it again")
        return WARNINGS
    print(f"up to date with {project_file}")
    return OK


def cmd_gui(args) -> int:
    from app.gui import run_gui

    text = getattr(args, "project", None)
    path = project_path(text)[0] if text else None
    return run_gui(path, getattr(args, "screenshot", None), getattr(args, "run", False))


# --------------------------------------------------------------------------- entry point


#: The exit codes of the commands that sweep (``vtsi sweep``, ``vtsi report``).
SWEEP_EXIT_CODES = ("Exit codes: 0 done, every check passed; 1 done, but a design check failed or a case had contact "
                    "tension; 2 bad input or a failed run; 130 interrupted.")


def sweep_arguments(p: argparse.ArgumentParser) -> None:
    """The arguments of a command that sweeps an analysis (``vtsi sweep``, ``vtsi report``)."""
    p.add_argument("project", metavar="PROJECT", help="project file (*.vtsi.json) or a bundled example's name")
    p.add_argument("--analysis", "-a", metavar="ID", help="the analysis to sweep (default: the first)")
    p.add_argument("--speeds", metavar="FROM:TO:STEP",
                   help="speeds in km/h, from:to:step inclusive (e.g. 150:360:5) or a list 200,250; "
                        "overrides the project's sweep")
    p.add_argument("--trains", metavar="T1,T2", help="train ids (or HSLM-A1 … HSLM-A10), comma-separated; "
                                                     "overrides the project's sweep")
    p.add_argument("--workers", "-j", type=int, metavar="N",
                   help="worker processes (default: one per core; 1 runs in this process)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="run on a dask.distributed cluster at this address (needs vtsi[cluster])")
    p.add_argument("--no-progress", action="store_true", help="no progress bar, only its final line")


def build_parser() -> argparse.ArgumentParser:
    def common():  # --debug before or after the command (a fresh action per parser: parents share them)
        c = argparse.ArgumentParser(add_help=False)
        c.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="show tracebacks of errors (for reporting bugs)")
        return c

    parser = argparse.ArgumentParser(
        prog="vtsi", parents=[common()],
        description="Dynamic train–bridge interaction analysis (vehicle–track–structure interaction).",
        epilog="Exit codes: 0 done; 1 done with warnings (contact tension, a failed design check in sweep, "
               "stale results); "
               "2 bad input or a failed run; 130 interrupted.",
    )
    parser.add_argument("--version", action="version", version=f"vtsi {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("run", parents=[common()], help="run an analysis and print a summary",
                       description="Load, validate, compile and run one analysis of a project; print a summary "
                                   "and write the results (HDF5).")
    p.add_argument("project", metavar="PROJECT", help="project file (*.vtsi.json) or a bundled example's name")
    p.add_argument("--analysis", "-a", metavar="ID", help="the analysis to run (default: the first)")
    p.add_argument("-o", "--output", metavar="RESULTS.h5",
                   help="results file (default: the project's name with .h5, beside it)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar, only its final line")
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("sweep", parents=[common()], help="run an analysis at many speeds (and trains)",
                       description="Run one analysis for every speed and train of its sweep (or of --speeds and "
                                   "--trains); print the worst values per train and write one CSV row per case; "
                                   "then check the project's design_limits (default: EN 1990 A2 deck acceleration "
                                   "3.5 m/s², car-body 1.0 m/s²), print PASS/FAIL per check and write them to "
                                   "SWEEP-checks.csv beside the CSV.", epilog=SWEEP_EXIT_CODES)
    sweep_arguments(p)
    p.add_argument("-o", "--output", metavar="SWEEP.csv",
                   help="CSV file (default: the project's name with .sweep.csv, beside it)")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("report", parents=[common()], help="sweep an analysis and write its calculation report",
                       description="Run the analysis's sweep (or --speeds and --trains) as 'vtsi sweep' does, check "
                                   "the design limits, and write the calculation report: a self-contained HTML file "
                                   "and, with --pdf, a paginated PDF (Qt's own PDF writer).", epilog=SWEEP_EXIT_CODES)
    sweep_arguments(p)
    p.add_argument("-o", "--output", metavar="REPORT.html",
                   help="HTML file (default: the project's name with .report.html, beside it)")
    p.add_argument("--pdf", metavar="REPORT.pdf", help="also write the report as a PDF")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("validate", parents=[common()], help="check a project and print every problem",
                       description="Check a project file; print every problem. Exit 0 if valid, 2 if not.")
    p.add_argument("project", metavar="PROJECT")
    p.add_argument("--compile", action="store_true",
                   help="also compile every analysis (the checks that need the solver: collinear tracks, …)")
    p.set_defaults(func=cmd_validate)

    p = sub.add_parser("schema", parents=[common()], help="print (or write) the project file's JSON Schema",
                       description="The JSON Schema (draft 2020-12) of a project file, generated from the "
                                   "program's catalogue of fields, for editors and other tools.")
    p.add_argument("-o", "--output", metavar="FILE.json", help="write it to this file instead of printing it")
    p.set_defaults(func=cmd_schema)

    p = sub.add_parser("export", parents=[common()], help="write a results file's histories as CSV files")
    p.add_argument("results", metavar="RESULTS")
    p.add_argument("--csv", metavar="DIR", required=True, help="directory for the CSV files (created)")
    p.set_defaults(func=cmd_export)

    p = sub.add_parser("info", parents=[common()], help="what a results file holds, and whether it is stale")
    p.add_argument("results", metavar="RESULTS")
    p.add_argument("--project", metavar="PROJECT",
                   help="project file for the stale check (default: the one beside the results, if any)")
    p.set_defaults(func=cmd_info)

    p = sub.add_parser("gui", parents=[common()], help="open the GUI")
    p.add_argument("project", metavar="PROJECT", nargs="?", help="a project file, or a bundled example's name")
    p.add_argument("--screenshot", metavar="FILE.png", help="render the window to a PNG and exit")
    p.add_argument("--run", action="store_true", help="with --screenshot: run the first analysis first")
    p.set_defaults(func=cmd_gui)
    parser.set_defaults(func=cmd_gui)
    return parser


def _os_text(e: OSError) -> str:
    what = e.strerror or str(e)
    return f"{what}: {e.filename}" if e.filename else what


def _unbreakable_streams() -> None:
    """Make stdout and stderr escape what their encoding cannot show (``\\ud800``, ``\\xe9`` on an
    ASCII terminal) instead of raising UnicodeEncodeError: every line the CLI prints — a user's id,
    a file name, a message quoting either — goes through these two streams."""
    for stream in (sys.stdout, sys.stderr):
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="backslashreplace")
            except (ValueError, OSError):  # a stream that cannot change (closed, or not a text file)
                pass


def main(argv: list[str] | None = None) -> int:
    _unbreakable_streams()
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, or a usage error (argparse printed it)
        return e.code if isinstance(e.code, int) else (OK if e.code is None else BAD_INPUT)
    debug = bool(getattr(args, "debug", False))
    try:
        return args.func(args)
    except KeyboardInterrupt:
        _err("interrupted")
        return INTERRUPTED
    except Exception as e:  # noqa: BLE001 - every error is a message (docs/design.md §6)
        if debug:
            traceback.print_exc()
        _err(_error_text(e))
        return BAD_INPUT


def _error_text(e: Exception) -> str:
    from projects.errors import ProjectError

    if isinstance(e, ProjectError):
        return f"error: {e}"
    try:
        from solver import SolverError

        if isinstance(e, SolverError):
            return f"error: {e}"
    except ImportError:  # pragma: no cover
        pass
    if isinstance(e, OSError):
        return f"error: {_os_text(e)}"
    if isinstance(e, ImportError):
        return f"error: this part of vtsi is not installed ({e})"
    return (f"error: unexpected {type(e).__name__}: {e}\n"
            "(this is a bug; run the command again with --debug to see the traceback)")


if __name__ == "__main__":
    sys.exit(main())
