"""The numbers an engineer looks at first after a run, with where and when they occur.

:func:`summarise` reduces a compiled analysis and its solver ``Results`` to a
:class:`Summary`: the static stage (Σλ against the train weight), the extreme
contact force of every wheel with its time, the peak vertical bridge
displacement (relative to the static state the run starts from) and
acceleration with the joint's user id and, when that joint's history was
recorded, the time; contact tension and every other warning; the trains' names when there are
several. ``Summary.lines()``
is the text the ``vtsi run`` command prints; the GUI shows the same numbers.

Units: values are SI (N, m, m/s², s); ``lines()`` prints kN, mm, m/s² and s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Summary", "WheelExtremes", "Peak", "JointPeaks", "summarise", "VERTICAL"]

#: The component the peaks are taken over: vertical translation uz (index 2 of ux … rz).
VERTICAL = 2


@dataclass(frozen=True)
class WheelExtremes:
    """Minimum and maximum contact force λ (N, compression positive) of one wheel, with times (s)."""

    label: str
    min: float
    t_min: float
    max: float
    t_max: float


@dataclass(frozen=True)
class Peak:
    """The largest magnitude of a vertical response: ``value`` keeps its sign (m or m/s², up
    positive), ``joint`` is the user id, ``time`` is None when that joint's history was not
    recorded (only its envelope)."""

    value: float
    joint: str
    time: float | None


@dataclass(frozen=True)
class JointPeaks:
    """Peak vertical displacement (relative to the static state) and acceleration of one output joint."""

    joint: str
    displacement: Peak
    acceleration: Peak | None


@dataclass(frozen=True)
class Summary:
    """What a run found; see the module docstring. ``lines()`` gives it as text."""

    analysis_id: str | None
    n_steps: int
    dt: float
    duration: float
    speed: float
    lam_sum: float
    train_weight: float
    wheels: tuple[WheelExtremes, ...]
    peak_displacement: Peak | None
    peak_acceleration: Peak | None
    output_joints: tuple[JointPeaks, ...]
    contact_tension: tuple[str, ...]
    warnings: tuple[str, ...]
    wall_time: float | None = None
    n_moving_forces: int = 0
    contact_loss: tuple[str, ...] = ()
    trains: tuple[str, ...] = ()

    @property
    def valid(self) -> bool:
        """False when a wheel went into tension (the no-separation model broke down)."""
        return not self.contact_tension

    @property
    def static_error(self) -> float | None:
        """Relative difference of Σλ from the train weight (None without wheels)."""
        return None if self.train_weight == 0 else self.lam_sum / self.train_weight - 1.0

    def lines(self) -> list[str]:
        """The summary as lines of text (kN, mm, m/s², s)."""
        head = f"analysis '{self.analysis_id}'" if self.analysis_id is not None else "analysis"
        out = [f"{head}: {self.n_steps} steps of Δt = {self.dt:g} s, {self.duration:.3f} s, "
               f"speed {self.speed:g} m/s ({3.6 * self.speed:.1f} km/h)"]
        if len(self.trains) > 1:
            out.append(f"{len(self.trains)} trains (the speed above is the first's): "
                       + ", ".join(f"'{name}'" for name in self.trains))
        if self.wheels:
            err = self.static_error
            out.append(f"static stage: Σλ = {self.lam_sum / 1e3:.3f} kN, train weight {self.train_weight / 1e3:.3f} kN"
                       + (f" (relative difference {err:.1e})" if err is not None else ""))
            out.append("contact force λ per wheel (kN, compression positive):")
            width = max(len(w.label) for w in self.wheels)
            for w in self.wheels:
                out.append(f"  {w.label:<{width}}  min {w.min / 1e3:9.2f} at t = {w.t_min:.4f} s   "
                           f"max {w.max / 1e3:9.2f} at t = {w.t_max:.4f} s")
        else:
            out.append("no wheels in contact: the train is moving forces only")
        if self.n_moving_forces and self.wheels:
            out.append(f"plus {self.n_moving_forces} moving-force axle{'s' if self.n_moving_forces != 1 else ''}")

        def when(p: Peak, what: str) -> str:
            return (f"t = {p.time:.4f} s" if p.time is not None
                    else f"time not recorded (add joint '{p.joint}' to the output joints for its {what} history)")

        d, a = self.peak_displacement, self.peak_acceleration
        if d is not None:
            out.append(f"peak bridge displacement (vertical, from the static state): {1e3 * d.value:+.3f} mm "
                       f"at joint '{d.joint}', {when(d, 'displacement')}")
        if a is not None:
            out.append(f"peak bridge acceleration (vertical): {a.value:+.3f} m/s² at joint '{a.joint}', "
                       f"{when(a, 'acceleration')}")
        for j in self.output_joints:
            text = f"  joint '{j.joint}': displacement {1e3 * j.displacement.value:+.3f} mm at t = {j.displacement.time:.4f} s"
            if j.acceleration is not None:
                text += f", acceleration {j.acceleration.value:+.3f} m/s² at t = {j.acceleration.time:.4f} s"
            if j is self.output_joints[0]:
                out.append("output joints (vertical):")
            out.append(text)
        if self.contact_tension:
            out.append(f"CONTACT TENSION ({len(self.contact_tension)} wheel{'s' if len(self.contact_tension) != 1 else ''}): "
                       "the results after the first tension are not valid")
            out.extend(f"  {m}" for m in self.contact_tension)
        if self.contact_loss:
            n = len(self.contact_loss)
            out.append(f"loss of contact (unilateral contact): {n} interval{'s' if n != 1 else ''}")
            out.extend(f"  {m}" for m in self.contact_loss)
        for m in self.warnings:
            out.append(f"warning: {m}")
        if self.wall_time is not None:
            out.append(f"wall time {self.wall_time:.2f} s")
        return out

    def __str__(self) -> str:
        return "\n".join(self.lines())


def _signed_peak(lo: np.ndarray, hi: np.ndarray) -> tuple[int, float] | None:
    """Index and signed value of the largest |value| among the per-joint extremes lo, hi."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    ok = np.isfinite(lo) & np.isfinite(hi)
    if not ok.any():
        return None
    mag = np.where(ok, np.maximum(np.abs(lo), np.abs(hi)), -1.0)
    k = int(np.argmax(mag))
    return k, float(lo[k] if abs(lo[k]) >= abs(hi[k]) else hi[k])


def _history_peak(h: np.ndarray, t: np.ndarray) -> tuple[float, float] | None:
    if h.size == 0:
        return None
    k = int(np.argmax(np.abs(h)))
    return float(h[k]), float(t[k])


def _tension_message(c) -> str:
    """The solver's text for a contact-tension record (``ContactTension`` or a results file's ``ContactRecord``)."""
    if hasattr(c, "message"):
        return c.message()
    from solver.results import ContactTension

    return ContactTension(int(c.wheel), float(c.time), float(c.position), float(c.lam), int(c.n_steps)).message()


def summarise(compiled, results, wall_time: float | None = None) -> Summary:
    """Summarise one run.

    ``compiled`` is the :class:`~projects.compile.Compiled` of the run (for user ids:
    ``joint_ids``, ``wheel_labels``, ``analysis_id``, ``analysis``, ``warnings``) and ``results``
    the solver's ``Results``; or ``results`` is a :class:`~projects.results_io.ResultsFile`
    (which carries its own ids) and ``compiled`` may be None. ``wall_time`` (s) is reported
    when given.
    """
    is_file = hasattr(results, "output_joint_ids") and hasattr(results, "static_lam_sum")
    analysis = getattr(compiled, "analysis", None)
    source = results if is_file else compiled
    joint_ids = list(getattr(source, "joint_ids", None) or [])

    def jid(k: int) -> str:
        return str(joint_ids[k]) if 0 <= k < len(joint_ids) else f"#{k}"

    t, t_half = np.asarray(results.t), np.asarray(results.t_half)
    lam = np.asarray(results.lam)
    nw = lam.shape[1] if lam.ndim == 2 else 0
    labels = list(getattr(source, "wheel_labels", None) or [])
    if len(labels) != nw and analysis is not None:
        labels = list(getattr(analysis.train, "wheel_labels", ()))
    if len(labels) != nw:
        labels = [f"wheel {k + 1}" for k in range(nw)]
    wheels = []
    if len(t_half):
        for k in range(nw):
            i0, i1 = int(np.argmin(lam[:, k])), int(np.argmax(lam[:, k]))
            wheels.append(WheelExtremes(labels[k], float(lam[i0, k]), float(t_half[i0]),
                                        float(lam[i1, k]), float(t_half[i1])))

    static = np.asarray(results.bridge_static)[:, VERTICAL]
    if is_file:
        index = {j: k for k, j in enumerate(joint_ids)}
        out_joints = [index[j] for j in results.output_joint_ids]
    else:
        out_joints = [int(j) for j in np.asarray(results.joints)]
    recorded = {j: k for k, j in enumerate(out_joints)}

    def disp_history(j):
        return np.asarray(results.joint_u)[:, recorded[j], VERTICAL] - static[j]

    def acc_history(j):
        return np.asarray(results.joint_a)[:, recorded[j], VERTICAL]

    peak_d = peak_a = None
    found = _signed_peak(np.asarray(results.envelope_u_min)[:, VERTICAL] - static,
                         np.asarray(results.envelope_u_max)[:, VERTICAL] - static)
    if found is not None:
        j, value = found
        time = _history_peak(disp_history(j), t)[1] if j in recorded else None
        peak_d = Peak(value, jid(j), time)
    found = _signed_peak(np.asarray(results.envelope_a_min)[:, VERTICAL], np.asarray(results.envelope_a_max)[:, VERTICAL])
    if found is not None and len(t_half):
        j, value = found
        time = _history_peak(acc_history(j), t_half)[1] if j in recorded else None
        peak_a = Peak(value, jid(j), time)
    per_joint = []
    for j in out_joints:
        d = _history_peak(disp_history(j), t)
        a = _history_peak(acc_history(j), t_half)
        if d is not None:
            per_joint.append(JointPeaks(jid(j), Peak(d[0], jid(j), d[1]),
                                        None if a is None else Peak(a[0], jid(j), a[1])))

    tension = tuple(_tension_message(c) for c in results.contact_tension)
    seen = set(tension)
    warnings = []
    for w in (*tuple(getattr(compiled, "warnings", ()) or ()), *results.warnings):
        if w not in seen:
            seen.add(w)
            warnings.append(w)
    if is_file:
        dt, speed = float(results.dt), float(results.speed)
        lam_sum, weight = float(results.static_lam_sum), float(results.static_train_weight)
        analysis_id = results.analysis_id
    else:
        dt = float(analysis.dt) if analysis is not None else (float(t[1] - t[0]) if len(t) > 1 else math.nan)
        speed = float(analysis.speed) if analysis is not None else math.nan
        lam_sum, weight = float(results.static.lam_sum), float(results.static.train_weight)
        analysis_id = getattr(compiled, "analysis_id", None)
    return Summary(
        analysis_id=analysis_id,
        n_steps=len(t) - 1,
        dt=dt,
        duration=float(t[-1]) if len(t) else 0.0,
        speed=speed,
        lam_sum=lam_sum,
        train_weight=weight,
        wheels=tuple(wheels),
        peak_displacement=peak_d,
        peak_acceleration=peak_a,
        output_joints=tuple(per_joint),
        contact_tension=tension,
        warnings=tuple(warnings),
        wall_time=wall_time,
        n_moving_forces=int(np.asarray(results.axle_loads).size),
        contact_loss=tuple(c.message() for c in getattr(results, "contact_loss", ())),
        trains=tuple(getattr(source, "train_names", None) or ()),
    )
