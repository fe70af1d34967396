"""Speed profiles of a train and the exact distance they travel.

A profile gives the train's speed v(t) ≥ 0 (m/s) from t = 0; the train never reverses. Every
profile is resolved to a :class:`Motion`: v piecewise linear in t between breakpoints, constant
after the last one, so the distance travelled d(t) = ∫₀ᵗ v dt is piecewise quadratic and is
evaluated exactly (no time integration of the kinematics), and its inverse t(d) is the root of
a quadratic per segment.

Profiles (all speeds m/s, accelerations m/s², times s, positions m):

:class:`Constant`
    v(t) = v.
:class:`Accelerating`
    v(t) = clip(v₀ + a·t, v_min, v_max): constant acceleration (a > 0) or braking (a < 0) until
    the speed reaches v_max or v_min, then constant (v_min = 0: the train stops and stays).
:class:`SpeedTable`
    Rows (x, v). ``by = "time"``: x = t, v linear in t between rows. ``by = "position"``: x = the
    track coordinate s of the front wheel, constant acceleration between rows (v² linear in s, as
    for a train braking at a constant rate), so a row with v = 0 is reached in finite time.
    Before the first row and after the last the speed is that row's.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import Fault

#: The ways a speed table is tabulated.
TABLE_BY = ("time", "position")


@dataclass(frozen=True)
class Motion:
    """v(t) piecewise linear through (t[k], v[k]), t[0] = 0, constant v[-1] after t[-1];
    d[k] = distance travelled at t[k] (m); a[k] = acceleration (m/s²) from t[k] on (0 after t[-1])."""

    t: np.ndarray
    v: np.ndarray
    d: np.ndarray
    a: np.ndarray

    @classmethod
    def through(cls, t, v) -> Motion:
        t, v = np.asarray(t, dtype=float), np.asarray(v, dtype=float)
        d = np.concatenate([[0.0], np.cumsum(0.5 * (v[1:] + v[:-1]) * np.diff(t))])
        return cls(t, v, d, np.append(np.diff(v) / np.diff(t), 0.0))

    @property
    def stops(self) -> bool:
        """The train ends at rest (v = 0 after the last breakpoint)."""
        return self.v[-1] == 0.0

    @property
    def t_last(self) -> float:
        """Time of the last breakpoint (s): from then on the speed is constant."""
        return float(self.t[-1])

    def _segment(self, t: np.ndarray) -> np.ndarray:
        return np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 1)

    def speed(self, t) -> np.ndarray:
        """v(t) (m/s)."""
        t = np.asarray(t, dtype=float)
        k = self._segment(t)
        return self.v[k] + self.a[k] * np.maximum(t - self.t[k], 0.0)

    def distance(self, t) -> np.ndarray:
        """d(t) = ∫₀ᵗ v dt (m), exact; t ≥ 0."""
        t = np.asarray(t, dtype=float)
        k = self._segment(t)
        tau = np.maximum(t - self.t[k], 0.0)
        return self.d[k] + self.v[k] * tau + 0.5 * self.a[k] * tau * tau

    def time_at(self, distance: float) -> float:
        """The first t with d(t) = distance (s); inf if the train stops before it."""
        if distance <= 0.0:
            return 0.0
        k = int(np.searchsorted(self.d, distance, side="left")) - 1
        if k >= len(self.t) - 1:  # beyond the last breakpoint: constant speed
            k = len(self.t) - 1
            return math.inf if self.v[k] == 0.0 else float(self.t[k] + (distance - self.d[k]) / self.v[k])
        v0, rest, a = self.v[k], distance - self.d[k], self.a[k]
        if abs(a) < 1e-300:
            return float(self.t[k] + rest / v0)
        # ½ a τ² + v₀ τ − rest = 0, the smaller non-negative root (written to avoid cancellation)
        disc = max(v0 * v0 + 2.0 * a * rest, 0.0)
        return float(self.t[k] + 2.0 * rest / (v0 + math.sqrt(disc)))


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


@dataclass(frozen=True)
class Constant:
    """v(t) = speed (m/s)."""

    speed: float

    def faults(self, entity: str, label=None) -> list[Fault]:
        if _number(self.speed) and self.speed >= 0:
            return []
        return [Fault(entity, None, "speed", f"speed (m/s) must be a finite number ≥ 0, got {self.speed!r}",
                      self.speed, "a finite number ≥ 0 (m/s)", label=label)]

    def motion(self, s_start: float, direction: int) -> Motion:
        return Motion.through([0.0], [float(self.speed)])


@dataclass(frozen=True)
class Accelerating:
    """v(t) = clip(speed + acceleration·t, v_min, v_max) (m/s, m/s²); v_max None = no limit."""

    speed: float
    acceleration: float
    v_min: float = 0.0
    v_max: float | None = None

    def faults(self, entity: str, label=None) -> list[Fault]:
        out = Constant(self.speed).faults(entity, label)

        def bad(field, message, value, accepted):
            out.append(Fault(entity, None, field, message, value, accepted, label=label))

        if not _number(self.acceleration):
            bad("acceleration", f"acceleration (m/s²) must be a finite number, got {self.acceleration!r}",
                self.acceleration, "a finite number (m/s², negative to brake)")
        if not (_number(self.v_min) and self.v_min >= 0):
            bad("v_min", f"minimum speed (m/s) must be a finite number ≥ 0, got {self.v_min!r}", self.v_min,
                "a finite number ≥ 0 (m/s)")
        if self.v_max is not None and not (_number(self.v_max) and self.v_max > 0):
            bad("v_max", f"maximum speed (m/s) must be a finite number > 0, got {self.v_max!r}", self.v_max,
                "a finite number > 0 (m/s), or none")
        speeds_ok = not any(f.field in ("speed", "v_min", "v_max") for f in out)
        if speeds_ok and self.v_max is not None and self.v_max < self.v_min:
            bad("v_max", f"maximum speed {self.v_max:g} m/s is below the minimum speed {self.v_min:g} m/s",
                self.v_max, f"a speed ≥ {self.v_min:g} m/s")
        elif speeds_ok and not (self.v_min <= self.speed <= (math.inf if self.v_max is None else self.v_max)):
            bad("speed", f"initial speed {self.speed:g} m/s is outside the speed limits "
                         f"[{self.v_min:g}, {'∞' if self.v_max is None else f'{self.v_max:g}'}] m/s",
                self.speed, "a speed between v_min and v_max")
        return out

    def motion(self, s_start: float, direction: int) -> Motion:
        v0, a = float(self.speed), float(self.acceleration)
        target = self.v_min if a < 0 else (math.inf if self.v_max is None else self.v_max)
        if a == 0.0 or target == v0:
            return Motion.through([0.0], [v0])
        if math.isinf(target):
            # unbounded acceleration: one linear segment as long as any run can need (v grows
            # without limit, so a segment to 10⁶ s is beyond every duration this solver accepts)
            return Motion.through([0.0, 1.0e6], [v0, v0 + a * 1.0e6])
        return Motion.through([0.0, (target - v0) / a], [v0, target])


@dataclass(frozen=True)
class SpeedTable:
    """Rows (x, v): ``by`` "time" (x = t, s) or "position" (x = track coordinate of the front
    wheel, m, in the train's direction of travel); v ≥ 0 (m/s). See the module docstring."""

    by: str
    x: tuple[float, ...]
    v: tuple[float, ...]

    def faults(self, entity: str, label=None) -> list[Fault]:
        out = []

        def bad(message, value, accepted, item=None):
            out.append(Fault(entity, None, "speed_table", message, value, accepted, label=label, item=item))

        if self.by not in TABLE_BY:
            bad(f"a speed table is by 'time' or 'position', got {self.by!r}", self.by, "time or position")
            return out
        if len(self.x) != len(self.v) or len(self.x) < 1:
            bad("a speed table needs at least one row (x, v)", len(self.x), "at least one row")
            return out
        unit = "s" if self.by == "time" else "m"
        for k, (x, v) in enumerate(zip(self.x, self.v)):
            if not _number(x):
                bad(f"row {k + 1}: {self.by} must be a finite number ({unit}), got {x!r}", x,
                    f"a finite number ({unit})", k)
            elif self.by == "time" and x < 0:
                bad(f"row {k + 1}: time {x:g} s is negative", x, "a time ≥ 0 s", k)
            elif k and _number(self.x[k - 1]) and x <= self.x[k - 1]:
                bad(f"row {k + 1}: {self.by} {x:g} {unit} must be greater than row {k}'s {self.x[k - 1]:g} {unit}",
                    x, f"increasing {self.by}s", k)
            if not (_number(v) and v >= 0):
                bad(f"row {k + 1}: speed must be a finite number ≥ 0 (m/s), got {v!r}", v,
                    "a finite number ≥ 0 (m/s)", k)
        return out

    def motion(self, s_start: float, direction: int) -> Motion:
        x, v = np.asarray(self.x, dtype=float), np.asarray(self.v, dtype=float)
        if self.by == "time":
            if x[0] > 0.0:
                x, v = np.concatenate([[0.0], x]), np.concatenate([[v[0]], v])
            return Motion.through(x, v)
        # position: distances ahead of the start in the direction of travel, v² linear in distance
        d = direction * (x - s_start)
        if direction < 0:
            d, v = d[::-1], v[::-1]
        ahead = d > 0.0
        if not ahead.any():
            return Motion.through([0.0], [v[-1]])
        k = int(np.argmax(ahead))
        if k == 0:
            v_start = v[0]
        else:  # the start is between rows k−1 and k: interpolate v² in distance
            f = (0.0 - d[k - 1]) / (d[k] - d[k - 1])
            v_start = math.sqrt(max(v[k - 1] ** 2 + f * (v[k] ** 2 - v[k - 1] ** 2), 0.0))
        dd = np.concatenate([[0.0], d[k:]])
        vv = np.concatenate([[v_start], v[k:]])
        if k == 0:  # constant speed v[0] up to the first row
            vv[0] = v[0]
        t = [0.0]
        for i in range(1, len(dd)):
            mean = 0.5 * (vv[i] + vv[i - 1])
            if mean == 0.0:  # at rest at the previous row: the rows after it are never reached
                vv, t = vv[:i], t[:i]
                break
            t.append(t[-1] + (dd[i] - dd[i - 1]) / mean)
        return Motion.through(t, vv[:len(t)])


def profile_of(speed: float, acceleration: float = 0.0, v_min: float = 0.0, v_max: float | None = None,
               speed_table: SpeedTable | None = None):
    """The profile the analysis fields describe: the table if given, else accelerating when
    ``acceleration`` ≠ 0, else constant."""
    if speed_table is not None:
        return speed_table
    if acceleration != 0.0 or v_max is not None or v_min != 0.0:
        return Accelerating(speed, acceleration, v_min, v_max)
    return Constant(speed)
