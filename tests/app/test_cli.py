"""The `vtsi` command: exit codes, messages (never a traceback), run → summary + results file."""
import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from app import cli
from app.cli import main
from projects.document import Project

ROOT = Path(__file__).resolve().parents[2]
VTSI = Path(sys.executable).with_name("vtsi")


def small_project(n: int = 10, L: float = 10.0, speed: float = 20.0, dt: float = 0.002) -> Project:
    """A 10 m simply supported beam in 10 members, one sprung mass (Yang & Wu's defaults)."""
    d = Project.new("small beam").data
    d["materials"] = [{"id": "C", "E": 3.0e10, "density": 2500.0}]
    d["sections"] = [{"id": "S", "A": 0.5, "Iy": 0.05, "Iz": 0.5, "J": 0.05}]
    d["joints"] = [{"id": f"J{k}", "x": L * k / n, "y": 0.0, "z": 0.0} for k in range(n + 1)]
    d["joints"][0]["restraint"] = "xyzX"
    d["joints"][-1]["restraint"] = "yzX"
    d["members"] = [{"id": f"M{k + 1}", "i": f"J{k}", "j": f"J{k + 1}", "material": "C", "section": "S"}
                    for k in range(n)]
    d["damping"] = {"f1": 1.0, "f2": 30.0, "zeta": 0.01}
    d["tracks"] = [{"id": "T1", "members": [f"M{k + 1}" for k in range(n)]}]
    d["vehicles"] = [{"id": "V1", "template": "sprung_mass", "parameters": {}}]
    d["trains"] = [{"id": "TR1", "cars": [{"vehicle": "V1", "gap": 0.0}]}]
    d["analyses"] = [{"id": "A1", "train": "TR1", "track": "T1", "speed": speed, "dt": dt,
                      "output_joints": [f"J{n // 2}"], "output_members": [f"M{n // 2}"]}]
    return Project(d)


def write(tmp_path: Path, project: Project, name: str = "beam.vtsi.json") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(project.data, indent=1), encoding="utf-8")
    return path


def no_traceback(text: str) -> None:
    assert "Traceback" not in text and 'File "' not in text


# ----------------------------------------------------------------------------- validate


def test_validate_valid_project(tmp_path, capsys):
    path = write(tmp_path, small_project())
    assert main(["validate", str(path)]) == 0
    out = capsys.readouterr().out
    assert "valid" in out and "11 joints" in out


def test_validate_invalid_project_prints_every_problem(tmp_path, capsys):
    p = small_project()
    p.data["members"][3]["section"] = "box2"
    p.data["analyses"][0]["dt"] = -1.0
    path = write(tmp_path, p)
    assert main(["validate", str(path)]) == 2
    captured = capsys.readouterr()
    text = captured.out + captured.err
    assert "M4" in text and "box2" in text and "dt" in text
    no_traceback(text)


def test_validate_missing_file(tmp_path, capsys):
    assert main(["validate", str(tmp_path / "nope.vtsi.json")]) == 2
    captured = capsys.readouterr()
    text = captured.out + captured.err
    assert "nope.vtsi.json" in text and "cannot be read" in text
    no_traceback(text)
    assert main(["run", str(tmp_path / "nope.vtsi.json")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "nope.vtsi.json" in err and "cannot be read" in err
    no_traceback(err)


def test_validate_bad_json(tmp_path, capsys):
    path = tmp_path / "broken.vtsi.json"
    path.write_text('{"format": "vtsi-project", "schema_version": 1, "joints": [', encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    captured = capsys.readouterr()
    text = captured.out + captured.err
    assert "broken.vtsi.json" in text and "not valid JSON" in text and "line 1" in text
    no_traceback(text)
    assert main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error:") and "not valid JSON" in err
    no_traceback(err)


def test_debug_shows_the_traceback(tmp_path, capsys, monkeypatch):
    def boom(args):
        raise RuntimeError("kaboom")

    monkeypatch.setattr(cli, "cmd_validate", boom)
    path = write(tmp_path, small_project())
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert "unexpected RuntimeError: kaboom" in err and "--debug" in err
    no_traceback(err)
    assert main(["--debug", "validate", str(path)]) == 2
    assert "Traceback" in capsys.readouterr().err
    assert main(["validate", "--debug", str(path)]) == 2
    assert "Traceback" in capsys.readouterr().err


def test_usage_errors_return_2(capsys):
    assert main(["run"]) == 2
    assert main(["frobnicate"]) == 2
    assert main(["--help"]) == 0
    assert "run" in capsys.readouterr().out


# ----------------------------------------------------------------------------- run, export, info


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    """One run of the small project: (project path, results path, exit code, stdout, stderr)."""
    tmp = tmp_path_factory.mktemp("run")
    path = write(tmp, small_project())
    out, err = io.StringIO(), io.StringIO()
    old = sys.stdout, sys.stderr
    sys.stdout, sys.stderr = out, err
    try:
        code = main(["run", str(path)])
    finally:
        sys.stdout, sys.stderr = old
    return path, tmp / "beam.vtsi.h5", code, out.getvalue(), err.getvalue()


def test_run_writes_results_beside_the_project_and_prints_a_summary(ran):
    path, results, code, out, err = ran
    assert code == 0, err
    assert results.is_file()
    assert "static stage: Σλ = 56.388 kN, train weight 56.388 kN" in out
    assert "car 1: wheel 1" in out and "min" in out and "max" in out
    assert "peak bridge displacement" in out and "joint 'J5'" in out
    assert "peak bridge acceleration" in out
    assert "wall time" in out and f"results written to {results}" in out
    # not a terminal: only the final progress line
    assert err.count("step 575/575") == 1 and "\r" not in err


def test_run_output_option_and_analysis_id(tmp_path, capsys):
    path = write(tmp_path, small_project(speed=40.0))
    target = tmp_path / "sub" / "fast.h5"
    target.parent.mkdir()
    assert main(["run", str(path), "--analysis", "A1", "-o", str(target), "--no-progress"]) == 0
    assert target.is_file() and not (tmp_path / "beam.vtsi.h5").exists()
    assert "analysis 'A1'" in capsys.readouterr().out


def test_run_unknown_analysis_is_bad_input(tmp_path, capsys):
    path = write(tmp_path, small_project())
    assert main(["run", str(path), "--analysis", "nope"]) == 2
    err = capsys.readouterr().err
    assert "nope" in err
    no_traceback(err)


def test_run_invalid_project_runs_nothing(tmp_path, capsys):
    p = small_project()
    p.data["analyses"][0]["speed"] = "fast"
    path = write(tmp_path, p)
    assert main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    assert "speed" in err and err.startswith("error:")
    no_traceback(err)
    assert not (tmp_path / "beam.vtsi.h5").exists()


def test_run_with_contact_tension_exits_1(tmp_path, capsys):
    """A light, stiff car over a 20 mm bump lifts off: the run finishes, with exit code 1."""
    p = small_project()
    p.data["irregularities"] = [{"id": "bump", "kind": "points", "interpolation": "linear",
                                 "points": [[-20, 0], [4.0, 0], [4.5, 0.02], [5.0, 0], [40, 0]]}]
    p.data["vehicles"][0]["parameters"] = {"m_s": 500.0, "k": 1e7, "m_w": 500.0}
    p.data["analyses"][0]["irregularity"] = "bump"
    path = write(tmp_path, p)
    assert main(["run", str(path)]) == 1
    out = capsys.readouterr().out
    assert "CONTACT TENSION" in out and "contact tension at wheel 1" in out
    assert (tmp_path / "beam.vtsi.h5").is_file()


def test_run_with_a_coarse_time_step_warns_but_exits_0(tmp_path, capsys):
    path = write(tmp_path, small_project(dt=0.01))        # 30 Hz of interest: 3.3 steps per period
    assert main(["run", str(path)]) == 0
    out = capsys.readouterr().out
    assert "warning: time step Δt = 0.01 s" in out


def test_run_too_large_is_refused_and_a_large_one_prints_its_size(tmp_path, capsys, monkeypatch):
    """Speed 10⁻⁶ m/s over the 10 m beam (≈ 10⁷ s at Δt = 2 ms, 5·10⁹ steps) is refused before
    anything is allocated, on the analysis's speed, with what to change (exit 2, no results file);
    a run above LARGE_STEPS prints its size first (issue 14 item 3: the limit lowered to 100 steps
    so the run stays short)."""
    import solver.integrator

    path = write(tmp_path, small_project(speed=1e-6))
    assert main(["run", str(path)]) == 2
    err = capsys.readouterr().err
    assert "analysis 'A1'" in err and "speed" in err and "use a higher speed" in err
    no_traceback(err)
    assert not (tmp_path / "beam.vtsi.h5").exists()
    monkeypatch.setattr(solver.integrator, "LARGE_STEPS", 100)
    path = write(tmp_path, small_project())
    assert main(["run", str(path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("large run: ") and " steps, about " in out.splitlines()[0]


def test_a_train_that_never_loads_the_bridge_exits_1_with_a_warning(tmp_path, capsys):
    """A start 5 m beyond the 10 m beam's far end, running on (issue 14 item 3: this ran to a zero
    response and exited 0): the run finishes, warns that the train never loads the bridge, and
    exits 1."""
    p = small_project()
    p.data["analyses"][0]["start"] = 15.0
    path = write(tmp_path, p)
    assert main(["run", str(path)]) == 1
    out, err = capsys.readouterr()
    assert "never loads the bridge" in out and "never loaded the bridge" in err


def test_run_unwritable_results_is_an_error(tmp_path, capsys):
    path = write(tmp_path, small_project())
    assert main(["run", str(path), "-o", str(tmp_path / "missing-dir" / "r.h5")]) == 2
    captured = capsys.readouterr()
    assert "peak bridge displacement" in captured.out      # the summary is still shown
    assert "could not be written" in captured.err
    no_traceback(captured.err)


def test_export_writes_csv_files(ran, tmp_path, capsys):
    _, results, *_ = ran
    out_dir = tmp_path / "csv"
    assert main(["export", str(results), "--csv", str(out_dir)]) == 0
    files = sorted(out_dir.glob("*.csv"))
    assert files
    assert "CSV file" in capsys.readouterr().out


def test_info_prints_the_metadata_and_hash(ran, capsys):
    path, results, *_ = ran
    from projects.fileio import load_project

    assert main(["info", str(results)]) == 0
    out = capsys.readouterr().out
    assert load_project(path).content_hash() in out
    assert "A1" in out and "575" in out and "up to date" in out


def test_info_flags_stale_results(ran, tmp_path, capsys):
    _, results, *_ = ran
    p = small_project()
    p.data["joints"][3]["z"] = 0.001
    other = write(tmp_path, p, "changed.vtsi.json")
    assert main(["info", str(results), "--project", str(other)]) == 1
    assert "STALE" in capsys.readouterr().out


def test_info_missing_results_file(tmp_path, capsys):
    assert main(["info", str(tmp_path / "none.h5")]) == 2
    err = capsys.readouterr().err
    assert "none.h5" in err
    no_traceback(err)


# ----------------------------------------------------------------------------- gui, helpers


def test_default_paths(tmp_path):
    from projects.results_io import results_path_for

    assert results_path_for(Path("a/paper.vtsi.json")) == Path("a/paper.vtsi.h5")
    assert results_path_for(Path("a/model.json")) == Path("a/model.h5")
    assert results_path_for(Path("a/x.vtsi.json"), in_cwd=True) == Path("x.vtsi.h5")
    (tmp_path / "p.vtsi.json").write_text("{}")
    assert cli.project_beside(tmp_path / "p.vtsi.h5") == tmp_path / "p.vtsi.json"
    assert cli.project_beside(tmp_path / "q.vtsi.h5") is None


def test_progress_bar_on_a_terminal_and_in_a_pipe():
    class Tty(io.StringIO):
        def isatty(self):
            return True

    tty = Tty()
    bar = cli.ProgressBar(tty, rate=1e9)
    for k in range(5):
        bar.update(k, 4, 0.1 * k)
    bar.finish(4, 4, 0.4)
    assert tty.getvalue().count("\r") == 6 and "100.0%" in tty.getvalue()
    pipe = io.StringIO()
    bar = cli.ProgressBar(pipe)
    for k in range(5):
        bar.update(k, 4, 0.1 * k)
    bar.finish(4, 4, 0.4)
    assert pipe.getvalue().count("\n") == 1 and "step 4/4" in pipe.getvalue()


# ----------------------------------------------------------------------------- subprocesses


def _env():
    env = dict(os.environ)
    env.pop("QT_QPA_PLATFORM", None)
    return env


def test_vtsi_console_script_help():
    exe = str(VTSI) if VTSI.exists() else None
    cmd = [exe, "--help"] if exe else [sys.executable, "-m", "app.cli", "--help"]
    proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=_env(), timeout=60)
    assert proc.returncode == 0 and "validate" in proc.stdout


def test_python_m_app_cli_validate(tmp_path):
    good = write(tmp_path, small_project(), "good.vtsi.json")
    bad = tmp_path / "bad.vtsi.json"
    bad.write_text("not json", encoding="utf-8")
    proc = subprocess.run([sys.executable, "-m", "app.cli", "validate", str(good)], capture_output=True,
                          text=True, cwd=ROOT, env=_env(), timeout=60)
    assert proc.returncode == 0, proc.stderr
    proc = subprocess.run([sys.executable, "-m", "app.cli", "validate", str(bad)], capture_output=True,
                          text=True, cwd=ROOT, env=_env(), timeout=60)
    assert proc.returncode == 2 and "not valid JSON" in proc.stdout + proc.stderr
    no_traceback(proc.stdout + proc.stderr)


def test_projects_solver_and_cli_do_not_import_qt():
    code = ("import sys, solver, projects, projects.commands, projects.summary, projects.compile, "
            "projects.validation, projects.fileio, projects.results_io, projects.examples, app.cli\n"
            "app.cli.main(['validate', '--help'])\n"
            "bad = [m for m in sys.modules if m.split('.')[0] in ('PySide6', 'pyqtgraph', 'shiboken6')]\n"
            "assert not bad, bad\nprint('ok')\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, env=_env(),
                          timeout=60)
    assert proc.returncode == 0 and proc.stdout.strip().endswith("ok"), proc.stderr


def test_run_with_unilateral_contact_reports_the_loss_of_contact(tmp_path, capsys):
    """A sprung mass on an 1800 kg wheel drops off a 10 mm step (over 1 cm) on the beam: with
    "contact": "unilateral" the run is valid (exit 0), the summary lists the flight, and the results
    file keeps it."""
    from projects.results_io import load_results

    p = small_project()
    p.data["vehicles"][0]["parameters"] = {"m_w": 1800.0}
    p.data["irregularities"] = [{"id": "drop", "kind": "points", "points": [[4.0, 0.0], [4.01, -0.01]],
                                 "interpolation": "linear"}]
    p.data["analyses"][0].update(irregularity="drop", contact="unilateral", duration=0.5)
    path = write(tmp_path, p)
    assert main(["run", str(path)]) == 0
    out = capsys.readouterr().out
    assert "loss of contact (unilateral contact):" in out and "CONTACT TENSION" not in out
    first = next(line for line in out.splitlines() if "lifts off" in line)
    assert first.strip().startswith("wheel 1 lifts off at t = ") and "lands at t = " in first
    rf = load_results(tmp_path / "beam.vtsi.h5")
    loss = rf.contact_loss[0]
    assert loss.s_start == pytest.approx(4.0, abs=0.05) and 0.009 < loss.height < 0.011 and loss.impact > 0


def test_run_and_info_name_each_train_of_a_scenario(tmp_path, capsys):
    """The small beam with a second sprung mass running backward: ``vtsi run`` and ``vtsi info``
    both list the two trains, and the wheels carry their train's name."""
    p = small_project()
    p.data["analyses"][0]["other_trains"] = [{"train": "TR1", "track": "T1", "speed": 20.0, "direction": "backward"}]
    path = write(tmp_path, p)
    results = tmp_path / "beam.vtsi.h5"
    assert main(["run", str(path), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "2 trains (the speed above is the first's): 'TR1', 'TR1 (2)'" in out
    assert "TR1 (2): car 1: wheel 1" in out
    assert main(["info", str(results)]) == 0
    out = capsys.readouterr().out
    assert "2 trains" in out and "'TR1 (2)'" in out
