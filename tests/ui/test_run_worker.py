"""ui.run_worker: runs in a worker thread, progress, cancel, a responsive GUI, saving, reopening, stale results.

Every run goes through the real worker (a QThreadPool thread) and is waited for with
``qtbot.waitSignal``; the λ shown is compared with the solver's own run of the same project
(``projects.compile.run_to_end``, no GUI involved).
"""
from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QTimer

from projects.commands import SetCell
from projects.compile import run_compiled, run_to_end
from projects.examples import example_path
from projects.fileio import load_project
from ui.log_panel import LogPanel
from ui.results_view import ResultsView
from projects.results_io import results_path_for as results_path
from ui.run_worker import RunController, RunStatus

RUN_TIMEOUT_MS = 60000


@pytest.fixture
def make_run(qtbot):
    """``make_run(controller)`` → a RunController with a LogPanel attached (``run.log``); every
    worker is joined at the end of the test."""
    made = []

    def make(controller):
        run = RunController(controller)
        run.log = LogPanel()
        qtbot.addWidget(run.log)
        run.attach_log(run.log)
        made.append(run)
        return run

    yield make
    for run in made:
        run.shutdown()
        assert not run.is_running
        run.deleteLater()


def run_and_wait(qtbot, run, analysis_id=None):
    """Start a run and wait for ``finished``; returns the ResultsFile."""
    with qtbot.waitSignal(run.finished, timeout=RUN_TIMEOUT_MS) as blocker:
        assert run.start(analysis_id)
    return blocker.args[0]


def test_sprung_mass_through_the_worker_plots_the_solvers_lambda(qtbot, controller_for, make_run):
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    view = ResultsView(c, run)
    status = RunStatus(run)
    qtbot.addWidget(view)
    qtbot.addWidget(status)
    steps = []
    run.progress.connect(lambda step, n, t: steps.append((step, n, t)))
    rf = run_and_wait(qtbot, run)

    _, expected = run_to_end(load_project(example_path("ss-beam-sprung-mass")))
    (curve,) = view.panel("lambda").curves()
    x, y = curve.data()
    np.testing.assert_array_equal(x, expected.t_half)
    np.testing.assert_allclose(y * 1e3, expected.lam[:, 0], rtol=1e-12, atol=0)
    assert rf is run.current_results is view.results
    # progress: step 0 after the set-up, the last step, throttled to ≤ ~20 Hz (1454 steps in well under 5 s)
    assert steps[0][0] == 0 and steps[-1][0] == steps[-1][1] == rf.n_steps
    assert len(steps) < 0.2 * rf.n_steps
    assert "finished" in status.label.text() and status.bar.isHidden()
    log = run.log.toPlainText()
    assert "running analysis '100 km/h'" in log and "static stage: Σλ" in log and "finished in" in log


def test_cancel_mid_run_is_quick_and_changes_nothing(qtbot, controller_for, make_run, tmp_path):
    c = controller_for("paper-two-span")
    c.save(tmp_path / "paper.vtsi.json")
    run = make_run(c)
    first = run_and_wait(qtbot, run)
    saved = results_path(c.path).read_bytes()
    hash_before = c.project.content_hash()

    seen = []

    def cancel_once(step, n, t):
        if not seen:
            run.cancel()
        seen.append((step, n))

    run.progress.connect(cancel_once)
    ticks = []
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(len(ticks)))
    timer.start(10)
    with qtbot.waitSignal(run.cancelled, timeout=RUN_TIMEOUT_MS):
        assert run.start()
    assert seen and max(step for step, _ in seen) < seen[0][1]  # stopped before the last step
    n = len(ticks)
    qtbot.waitUntil(lambda: len(ticks) >= n + 3, timeout=500)  # the GUI thread goes on with its timers
    timer.stop()
    assert not run.is_running
    assert run.current_results is first
    assert c.project.content_hash() == hash_before and not run.stale
    assert results_path(c.path).read_bytes() == saved
    assert "run cancelled" in run.log.toPlainText()


def test_the_solve_runs_off_the_gui_thread(qtbot, controller_for, make_run, monkeypatch):
    """What keeps the GUI responsive during a run: every step of the solver's generator is taken in the
    worker thread, never on the GUI thread, and the GUI thread goes on running its timers meanwhile.
    (How long the GUI thread's longest gap is, is measured by benchmarks/gui.py, not here.)"""
    import threading

    import ui.run_worker as run_worker

    threads = set()

    def recording(compiled):
        generator = run_compiled(compiled)
        try:
            while True:
                threads.add(threading.get_ident())
                yield next(generator)
        except StopIteration as done:
            return done.value

    monkeypatch.setattr(run_worker, "run_compiled", recording)
    c = controller_for("paper-two-span")
    run = make_run(c)
    view = ResultsView(c, run)
    qtbot.addWidget(view)
    ticks = []
    timer = QTimer()
    timer.setInterval(10)
    timer.timeout.connect(lambda: ticks.append(len(ticks)))
    timer.start()
    run_and_wait(qtbot, run)
    timer.stop()
    assert threads and threading.get_ident() not in threads
    assert ticks and view.results is run.current_results


def test_results_are_flagged_stale_after_an_edit(qtbot, controller_for, make_run):
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    view = ResultsView(c, run)
    qtbot.addWidget(view)
    run_and_wait(qtbot, run)
    assert not run.stale and view.stale_banner.isHidden()
    with qtbot.waitSignal(run.staleChanged) as blocker:
        assert c.push(SetCell("analyses", "100 km/h", "speed", 30.0))
    assert blocker.args == [True] and run.stale and not view.stale_banner.isHidden()
    with qtbot.waitSignal(run.staleChanged) as blocker:
        c.undo_stack.undo()
    assert blocker.args == [False] and view.stale_banner.isHidden()


def test_results_are_saved_beside_the_project_and_reopened(qtbot, controller_for, make_run, tmp_path):
    c = controller_for("ss-beam-sprung-mass")
    project_file = tmp_path / "beam.vtsi.json"
    c.save(project_file)
    run = make_run(c)
    rf = run_and_wait(qtbot, run)
    assert rf.path == tmp_path / "beam.vtsi.h5" == results_path(project_file)
    assert f"results saved to {rf.path}" in run.log.toPlainText()

    c2 = controller_for("ss-beam-sprung-mass")
    c2.open(project_file)
    run2 = make_run(c2)
    view = ResultsView(c2, run2)
    qtbot.addWidget(view)
    with qtbot.waitSignal(run2.resultsChanged):
        reopened = run2.load_results_for(project_file)
    assert reopened is run2.current_results is view.results and not run2.stale
    np.testing.assert_array_equal(reopened.lam, rf.lam)
    assert run2.load_results_for(tmp_path / "none.vtsi.json") is None

    c2.push(SetCell("analyses", "100 km/h", "speed", 30.0))
    c2.save()
    c3 = controller_for("ss-beam-sprung-mass")
    c3.open(project_file)
    run3 = make_run(c3)
    assert run3.load_results_for(project_file) is not None and run3.stale
    assert "stale" in run3.log.toPlainText()


def test_a_damaged_results_file_is_an_error_in_the_log(qtbot, controller_for, make_run, tmp_path):
    c = controller_for("ss-beam-sprung-mass")
    project_file = tmp_path / "beam.vtsi.json"
    c.save(project_file)
    results_path(project_file).write_bytes(b"not HDF5")
    run = make_run(c)
    assert run.load_results_for(project_file) is None and run.current_results is None
    assert "error" in run.log.toPlainText() and "beam.vtsi.h5" in run.log.toPlainText()


def test_a_second_run_replaces_the_results(qtbot, controller_for, make_run):
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    view = ResultsView(c, run)
    qtbot.addWidget(view)
    first = run_and_wait(qtbot, run)
    c.push(SetCell("analyses", "100 km/h", "speed", 30.0))
    assert run.stale
    second = run_and_wait(qtbot, run)
    assert second is not first and run.current_results is second is view.results and not run.stale
    assert second.speed == 30.0
    (curve,) = view.panel("lambda").curves()
    np.testing.assert_array_equal(curve.data()[1] * 1e3, second.lam[:, 0])
    assert not np.array_equal(second.lam[: len(first.lam)], first.lam[: len(second.lam)])


def test_bundled_examples_keep_results_in_memory(qtbot, controller_for, make_run):
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    rf = run_and_wait(qtbot, run)
    assert rf.path is None and not results_path(example_path("ss-beam-sprung-mass")).exists()
    assert "kept in memory" in run.log.toPlainText()


def test_compile_problems_go_to_the_log_and_nothing_runs(qtbot, controller_for, make_run):
    c = controller_for("ss-beam-sprung-mass")
    c.push(SetCell("analyses", "100 km/h", "train", "no such train"))
    run = make_run(c)
    with qtbot.waitSignal(run.failed, timeout=1000):
        assert not run.start()
    assert not run.is_running and run.current_results is None
    log = run.log.toPlainText()
    assert "error" in log and "no such train" in log and "nothing was run" in log
    c.undo_stack.undo()
    assert not run.start("no such analysis")
    assert "analysis 'no such analysis' does not exist" in run.log.toPlainText()


def test_run_blocking_and_shutdown(qtbot, controller_for, make_run):
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    assert run.run_blocking(timeout_s=60)
    assert run.current_results is not None and not run.is_running
    assert not run.run_blocking(timeout_s=0.0)  # cancelled at once: no new results
    assert run.current_results is not None

    c2 = controller_for("paper-two-span")
    run2 = make_run(c2)
    assert run2.start()
    assert not run2.start()  # one run at a time
    run2.shutdown()  # what the main window does on close: the worker is joined
    assert not run2.is_running and run2._pool.activeThreadCount() == 0
    assert run2.current_results is None


def test_a_new_document_cancels_the_run_and_clears_the_results(qtbot, controller_for, make_run):
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    run_and_wait(qtbot, run)
    assert run.start()
    with qtbot.waitSignal(run.cancelled, timeout=RUN_TIMEOUT_MS):
        c.replace(load_project(example_path("paper-two-span")), example_path("paper-two-span"))
    assert run.current_results is None and not run.stale


def test_log_panel_stamps_levels_and_indents_continuation_lines(qtbot):
    log = LogPanel()
    qtbot.addWidget(log)
    log.add("first\nsecond", "error")
    log.add("plain <b>text</b>", "no such level")
    lines = log.toPlainText().splitlines()
    assert lines[0].endswith("error    first") and lines[0][2] == ":" and lines[0][5] == ":"
    assert lines[1].strip() == "second" and lines[1].startswith(" " * 19)
    assert lines[2].endswith("info     plain <b>text</b>")


def test_a_run_that_fails_reports_in_the_log(qtbot, controller_for, make_run):
    """A solver error found by the run itself (here: a mechanism in the static stage) is a message, and the
    earlier results stay."""
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    status = RunStatus(run)
    qtbot.addWidget(status)
    first = run_and_wait(qtbot, run)
    for joint in ("J0", "J50"):
        assert c.push(SetCell("joints", joint, "restraint", ""))
    with qtbot.waitSignal(run.failed, timeout=RUN_TIMEOUT_MS) as blocker:
        assert run.start()
    assert "mechanism" in blocker.args[0] and "joint 'J" in blocker.args[0]
    assert not run.is_running and run.current_results is first and run.stale
    assert "mechanism" in run.log.toPlainText() and "failed" in status.label.text()


def test_saving_the_project_keeps_its_results_beside_it(qtbot, controller_for, make_run, tmp_path):
    """Results of an untitled or example project live in memory until the project is saved under a name."""
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    rf = run_and_wait(qtbot, run)
    assert rf.path is None
    with qtbot.waitSignal(run.resultsChanged) as blocker:
        c.save(tmp_path / "mine.vtsi.json")
    saved = blocker.args[0]
    assert saved.path == tmp_path / "mine.vtsi.h5" and saved.path.is_file() and run.current_results is saved
    np.testing.assert_array_equal(saved.lam, rf.lam)
    c.push(SetCell("analyses", "100 km/h", "speed", 30.0))
    c.save(tmp_path / "other.vtsi.json")  # stale results are not written beside the edited project
    assert not (tmp_path / "other.vtsi.h5").exists()


def test_opening_another_project_never_writes_the_old_results_beside_it(qtbot, controller_for, make_run, tmp_path):
    other = controller_for("paper-two-span")
    other.save(tmp_path / "paper.vtsi.json")
    c = controller_for("ss-beam-sprung-mass")
    run = make_run(c)
    run_and_wait(qtbot, run)
    c.open(tmp_path / "paper.vtsi.json")
    assert not (tmp_path / "paper.vtsi.h5").exists() and run.current_results is None


def test_a_large_run_asks_first_and_a_refused_one_never_starts(qtbot, controller_for, make_run):
    """Δt = 1 µs gives the sprung-mass example more than LARGE_STEPS steps (≈ 1.1 s of run):
    the controller asks ``confirm_large`` with the size text, and a "no" keeps it from starting; a
    crawling speed (10⁻⁶ m/s) is refused before anything is allocated, with the field to change
    in the log (issue 14 item 3)."""
    from solver.integrator import LARGE_STEPS

    c = controller_for("ss-beam-sprung-mass")
    c.push(SetCell("analyses", "100 km/h", "dt", 1e-6))
    run = make_run(c)
    asked = []
    run.confirm_large = lambda size: asked.append(size) or False
    assert not run.start()
    assert not run.is_running and len(asked) == 1 and "steps" in asked[0]
    assert int(asked[0].split(" steps")[0].replace(" ", "")) > LARGE_STEPS
    assert "large run" in run.log.toPlainText() and "not started" in run.log.toPlainText()
    c.push(SetCell("analyses", "100 km/h", "speed", 1e-6))
    with qtbot.waitSignal(run.failed, timeout=5000):
        assert not run.start()
    log = run.log.toPlainText()
    assert "refused" in log and "use a higher speed" in log and not run.is_running


def test_every_hostile_results_file_beside_the_project_is_an_error_in_the_log(qtbot, controller_for, make_run,
                                                                             tmp_path):
    """Each hostile results file of tests/projects/test_hostile_results.py (a right format, a broken
    layout: issue 14 item 2), found beside the project, opens as an error in the log naming the
    dataset; no results are shown and nothing is raised."""
    import shutil

    import h5py

    from projects.results_io import save_results
    from tests.projects.test_hostile_results import HOSTILE

    c = controller_for("ss-beam-sprung-mass")
    project_file = tmp_path / "beam.vtsi.json"
    c.save(project_file)
    good = save_results(tmp_path / "good.h5", *run_to_end(c.project), project=c.project)
    for name, (damage, expected) in HOSTILE.items():
        shutil.copy(good, results_path(project_file))
        with h5py.File(results_path(project_file), "a") as f:
            damage(f)
        run = make_run(c)
        assert run.load_results_for(project_file) is None and run.current_results is None, name
        log = run.log.toPlainText()
        assert "error" in log and expected in log, name
