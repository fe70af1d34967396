"""Agreement "to round-off" of two runs of one analysis that sum the same products in another order.

These runs amplify round-off (the energy-conserving scheme keeps the 2Δt mode undamped): the bound is
measured on the run itself, as the change that a 1-ulp nudge of the reference's predictor right-hand
side causes.
"""
from __future__ import annotations

import numpy as np

import solver.compiled as compiled
from solver.bridge import Factorised
from solver.integrator import solve


def rel(x, ref) -> float:
    """‖x − ref‖ / ‖ref‖ (2-norms of the flattened arrays)."""
    return float(np.linalg.norm(np.ravel(x - ref)) / np.linalg.norm(np.ravel(ref)))


def assert_round_off(monkeypatch, an, ours, fields) -> None:
    """``ours`` (a run of ``an`` by another order of the same products) is the reference — SuperLU's
    solve twice a step, stepped in Python — to round-off: each field within 10 times the change that
    multiplying the right-hand side of every solve of the bridge's factorised matrices by 1 + 2⁻⁵²
    causes (1e-12 where it causes none). That 1-ulp change moves λ by ~2e-9 and the joint
    accelerations by ~5e-6 relative on the 60 m beams of the solver tests."""
    monkeypatch.setattr(compiled, "COMPILED_FROM", 10**9)
    ref = solve(an, compiled_steps=False)
    init = Factorised.__init__

    def nudged_init(self, A, what):
        init(self, A, what)
        exact = self.solve
        self.solve = lambda b: exact(b * (1.0 + 2.0 ** -52))

    monkeypatch.setattr(Factorised, "__init__", nudged_init)
    nudged = solve(an, compiled_steps=False)
    monkeypatch.setattr(Factorised, "__init__", init)
    for field in fields:
        want, noise = getattr(ref, field), rel(getattr(nudged, field), getattr(ref, field))
        assert rel(getattr(ours, field), want) <= max(10.0 * noise, 1e-12), (field, noise)
