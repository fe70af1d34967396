"""The positions of an analysis's trains against time, as the solver will move them.

For every train of the analysis (:meth:`solver.analysis.Analysis.runs`, the first train first) the
front wheel's track coordinate s (m) against t (s) over the run's duration, one curve each, and
dashed horizontal lines at s = 0 and s = L of each track: where the curves of two trains on one
track cross, they meet. A train running backward (against s) has a falling curve.

Nothing here moves a train: the positions are the solver's own (the ``paths`` of
:func:`solver.integrator.plan`, :class:`solver.scenario.RunPath`).
"""
from __future__ import annotations

import numpy as np

from .plots import PlotPanel, color

__all__ = ["ScenarioPreview", "front_positions", "PREVIEW_SAMPLES"]

#: Times sampled over the duration (the motion is piecewise quadratic: smooth at this many).
PREVIEW_SAMPLES = 201
#: Colour of the track-end lines.
TRACK_END_COLOR = "#7f7f7f"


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
