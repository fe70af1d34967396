"""The recorder's path for large models (solver/record_kernels.py and the column-gathering products of
solver/recorder.py) against its numpy/scipy path.

Reference: the recorder's numpy path, the one every model below :data:`solver.compiled.COMPILED_FROM`
takes — the products T Xᵀ of whole blocks with scipy and their reductions, the reactions from the
whole stacked block [ū v̄ a load]. It shares no code with the compiled envelopes or the
column-restricted operators, so agreement to round-off checks them (member end forces and energy
are computed by the same per-step code in both: compared, they check that each step gets its own
state). Both paths record the same small runs from the same states (the threshold moved by
monkeypatching for each recorder), so that the solver's own compiled path, which the threshold
also selects, does not enter the comparison.
"""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

import solver.compiled as compiled
import solver.integrator as integrator
import solver.recorder as recorder
from benchmarks import models
from solver.analysis import Analysis
from solver.assembly import assemble
from solver.integrator import solve
from solver.record_kernels import SortedEnvelope
from solver.recorder import Envelope
from solver.structure import StructureBuilder
from solver.track import Track
from solver.vehicles import Train, sprung_mass

#: Fields of Results compared, each to 1e-12 of its largest magnitude.
FIELDS = ("joint_u", "joint_v", "joint_a", "envelope_u_min", "envelope_u_max", "envelope_a_min", "envelope_a_max",
          "reactions", "member_forces", "energy")


def _girder_1000() -> Analysis:
    """``benchmarks.models.girder(1_000)`` (a 5 × 32 m box girder on piers and bearings, the paper's
    two cars, 1 055 DOFs), 40 steps, every 7th joint and three members output, energy recorded."""
    case = models.girder(1_000, steps=40)
    nj = len(case.structure.joint_coords)
    return Analysis(case.structure, case.train, case.track, **case.kwargs, output_joints=tuple(range(0, nj, 7)),
                    output_members=(0, 5, 9), record_energy=True)


def _linked_girder() -> Analysis:
    """A 20 m simply supported girder of 10 members with a rail line 1.5 m off its axis, each rail
    joint rigidly linked to the girder joint beside it (so the joint operator T has rows of several
    entries), a sprung mass crossing on the rail at 20 m/s under the energy-conserving scheme for
    40 steps; the middle joints of girder and rail and two members output, energy recorded."""
    b = StructureBuilder()
    n = 10
    girder = [b.add_joint(2.0 * k, 0.0, 0.0, restraint={0: "xyzX", n: "yzX"}.get(k)) for k in range(n + 1)]
    rail = [b.add_joint(2.0 * k, 1.5, 0.0) for k in range(n + 1)]
    for g, r in zip(girder, rail):
        b.add_rigid_link(g, r)
    section = dict(E=3.0e10, G=1.25e10, A=1.0, Iy=0.5, Iz=2.0, J=0.3)
    members = [b.add_frame(i, j, **section, rho=2500.0) for i, j in zip(girder[:-1], girder[1:])]
    track = [b.add_frame(i, j, **{**section, "Iy": 1e-3, "Iz": 1e-3}, rho=0.0) for i, j in zip(rail[:-1], rail[1:])]
    return Analysis(assemble(b.build()), Train([sprung_mass(m_w=500.0)], [0.0]), Track(tuple(track)), speed=20.0,
                    dt=0.01, duration=0.4, scheme="energy-conserving", output_joints=(girder[5], rail[5]),
                    output_members=(members[2], members[5]), record_energy=True)


def _record_both(analysis: Analysis, monkeypatch) -> tuple:
    """Solve ``analysis`` once, recording it with two recorders that see the same states: one made
    with COMPILED_FROM above the model (numpy path), one with COMPILED_FROM = 0 (large-model path).
    Returns their (numpy, large) Results. The solver itself runs on its numpy path, as the threshold
    is above the model again once the recorders are made."""
    results = []

    class Both:
        def __init__(self, *args, **kwargs):
            self.pair = []
            for threshold in (10**12, 0, 10**12):
                monkeypatch.setattr(compiled, "COMPILED_FROM", threshold)
                if len(self.pair) < 2:
                    self.pair.append(recorder.Recorder(*args, **kwargs))
            assert [r.large for r in self.pair] == [False, True]

        def __getattr__(self, name):
            def call(*args):
                out = [getattr(r, name)(*args) for r in self.pair]
                if name == "results":
                    results.extend(out)
                return out[0]
            return call

    monkeypatch.setattr(integrator, "Recorder", Both)
    solve(analysis)
    return tuple(results)


@pytest.mark.parametrize("make", [_girder_1000, _linked_girder], ids=["girder-1000", "linked-girder"])
def test_large_model_path_matches_numpy_path(make, monkeypatch):
    """One run recorded by the numpy path and by the large-model path from the same states, in
    blocks of at most 7 steps (40 steps: 5 full blocks and a partial one): joint u, v, a histories,
    u and a envelopes, reactions, member end forces and energy agree to 1e-12 of each field's largest
    value, and the compiled envelopes took every block."""
    analysis = make()
    monkeypatch.setattr(recorder, "MAX_CHUNK", 7)
    blocks = []
    update = SortedEnvelope.update
    monkeypatch.setattr(SortedEnvelope, "update", lambda self, X, Y=None: (blocks.append(len(X)), update(self, X, Y))[1])
    reference, large = _record_both(analysis, monkeypatch)
    assert blocks == [k for k in (7, 7, 7, 7, 7, 5) for _ in ("u", "a")]
    for name in FIELDS:
        ref, got = getattr(reference, name), getattr(large, name)
        scale = np.abs(ref).max()
        assert scale > 0.0, name
        assert got.shape == ref.shape, name
        assert np.abs(got - ref).max() <= 1e-12 * scale, name


def test_sorted_envelope_equals_numpy_envelope_bit_for_bit():
    """SortedEnvelope against Envelope on a random sparse T (60 × 40: empty rows, rows of one entry,
    rows of several with unsorted column indices) over three blocks of 1, 5 and 9 states, from a
    finite start and from ±inf: the extremes are equal, bit for bit (each value is summed in the
    order of T's row, as scipy's product sums it)."""
    rng = np.random.default_rng(3)
    T = sp.random(60, 40, density=0.06, random_state=4, format="csr")
    T = T[rng.permutation(60)]
    T.indices = T.indices.copy()
    for i in range(60):  # reverse each row's entries: column indices unsorted
        T.indices[T.indptr[i]:T.indptr[i + 1]] = T.indices[T.indptr[i]:T.indptr[i + 1]][::-1].copy()
        T.data[T.indptr[i]:T.indptr[i + 1]] = T.data[T.indptr[i]:T.indptr[i + 1]][::-1].copy()
    T.has_sorted_indices = False
    counts = np.diff(T.indptr)
    assert (counts == 0).any() and (counts == 1).any() and (counts > 2).any()
    u0 = T @ rng.standard_normal(40)
    for lo, hi in ((u0, u0), (np.full(60, np.inf), np.full(60, -np.inf))):
        reference, compiled = Envelope(T, lo, hi), SortedEnvelope(T, lo, hi)
        for k in (1, 5, 9):
            X = rng.standard_normal((k, 40))
            reference.update(X)
            compiled.update(X)
        for a, b in zip(compiled.bounds(), reference.bounds()):
            assert np.array_equal(a, b)
