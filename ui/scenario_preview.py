"""The positions of an analysis's trains against time, as the solver will move them.

For every train of the analysis (:meth:`solver.analysis.Analysis.runs`, the first train first) the
front wheel's track coordinate s (m) against t (s) over the run's duration, one curve each, and
dashed horizontal lines at s = 0 and s = L of each track: where the curves of two trains on one
track cross, they meet. A train running backward (against s) has a falling curve.

Nothing here moves a train: the positions are the solver's own (:class:`solver.scenario.RunPath`,
the plan's ``paths`` when it has them, else :func:`solver.scenario.resolve_path` of each run on its
resolved track).
"""
from __future__ import annotations

import numpy as np

from solver.scenario import resolve_path
from solver.track import resolve_track

from .plots import PlotPanel, color

__all__ = ["ScenarioPreview", "scenario_of", "front_positions", "PREVIEW_SAMPLES"]

#: Times sampled over the duration (the motion is piecewise quadratic: smooth at this many).
PREVIEW_SAMPLES = 201
#: Colour of the track-end lines.
TRACK_END_COLOR = "#7f7f7f"


def scenario_of(analysis, plan) -> tuple[tuple, tuple, tuple]:
    """(runs, paths, track geometries, one per run) of a compiled analysis and its plan
    (:func:`solver.integrator.plan`): the plan's ``runs``, ``paths`` and ``geometries`` when it has
    them, else ``analysis.runs()`` resolved on their tracks (the plan's ``geometry`` for the first
    train's). Raises SolverError for a track that does not resolve."""
    runs = tuple(getattr(plan, "runs", None) or analysis.runs())
    tracks = getattr(plan, "geometries", None)
    if tracks is None:
        resolved = {analysis.track: plan.geometry}
        for run in runs:
            if run.track not in resolved:
                resolved[run.track] = resolve_track(analysis.structure, run.track)
        tracks = tuple(resolved[run.track] for run in runs)
    paths = getattr(plan, "paths", None) or tuple(resolve_path(run, g.s_joint) for run, g in zip(runs, tracks))
    return runs, tuple(paths), tuple(tracks)


def front_positions(paths, duration: float, n: int = PREVIEW_SAMPLES) -> tuple[np.ndarray, np.ndarray]:
    """Times t (n,) from 0 to ``duration`` (s) and the front wheel's s (len(paths), n) (m)."""
    t = np.linspace(0.0, float(duration), n)
    return t, np.array([path.front(t) for path in paths]).reshape(len(paths), n)


class ScenarioPreview(PlotPanel):
    """s (m) of each train's front wheel against t (s), with the track ends (see the module docstring).

    ``draw(runs, paths, duration, tracks)`` draws; ``clear()`` empties it. Its curves
    (:meth:`PlotPanel.curves`) are the trains', named by ``run.name``, in the order of the runs.
    """

    def __init__(self, parent=None):
        super().__init__("scenario", "Trains: front wheel position", "t", "s", "s", "m", time_axis=False,
                         parent=parent)
        self.setMinimumHeight(220)

    def draw(self, runs, paths, duration: float, tracks) -> None:
        """Draw the front wheel of each of ``runs`` (on ``paths``) over ``duration`` (s), and the
        ends of ``tracks`` (one :class:`solver.track.TrackGeometry` per run)."""
        self.clear()
        t, s = front_positions(paths, duration)
        for k, (run, front) in enumerate(zip(runs, s)):
            self.add_curve(run.name or f"train {k + 1}", t, front, color(k))
        ends = {}
        for geometry in tracks:
            for value in (0.0, float(geometry.length)):
                ends.setdefault(value, []).append(geometry.name)
        for value, names in ends.items():
            names = ", ".join(dict.fromkeys(names))
            self.add_level(value, TRACK_END_COLOR, tip=f"{names}: s = {value:g} m")
        self.add_legend_note("track ends s = 0, s = L (dashed)")
