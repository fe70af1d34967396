"""Every analysis of every bundled example, saved and compared: the end-to-end check that a change of
the solver's arithmetic leaves results unchanged to round-off (issue 17's "done when").

    # before the change, from a checkout of the old commit (this file may be copied there):
    .venv/bin/python benchmarks/examples_roundoff.py save /tmp/before.npz
    # after it, and with the compiled paths forced on these small models, and the 1-ulp reference:
    .venv/bin/python benchmarks/examples_roundoff.py save /tmp/after.npz
    .venv/bin/python benchmarks/examples_roundoff.py save /tmp/forced.npz --forced
    .venv/bin/python benchmarks/examples_roundoff.py save /tmp/kernels.npz --kernels
    .venv/bin/python benchmarks/examples_roundoff.py save /tmp/nudged.npz --nudge
    .venv/bin/python benchmarks/examples_roundoff.py compare /tmp/before.npz /tmp/after.npz /tmp/forced.npz \
        /tmp/kernels.npz
    .venv/bin/python benchmarks/examples_roundoff.py compare /tmp/after.npz /tmp/nudged.npz

Saved per analysis: λ, joint displacements, the u and a envelopes' maxima, vehicle displacements,
reactions, member end forces. ``compare`` prints, per analysis and field, max |a − b| / max |a|.
``--forced``: solver.compiled.COMPILED_FROM = 0 and solver.triangular.COLUMNS_MAX_RATIO = 1e9, so that
the bundled examples (all below 3·10⁴ DOFs) run the compiled substitutions, one solve a step and the
compiled recorder and K·u. ``--kernels``: solver.compiled.COMPILED_STEPS_FROM = 0, so that every run the
step kernels cover steps in compiled blocks (solver/step_kernels.py). ``--nudge``: the predictor's right-hand side multiplied by 1 + 2⁻⁵² every
step — how far these runs amplify a 1-ulp change, the scale "round-off" means here (the
energy-conserving and generalised-α schemes carry the undamped or lightly damped 2Δt mode of λ and
the joint accelerations). No clock is read; nothing is written but the named file.
"""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
sys.path.insert(0, str(os.getcwd()))  # the checkout being measured (run from its root)

import numpy as np  # noqa: E402

FIELDS = ("lam", "joint_u", "envelope_u_max", "envelope_a_max", "vehicle_u", "reactions", "member_forces")


def save(path: str, forced: bool, nudge: bool, kernels: bool = False) -> None:
    from projects.compile import compile_analysis
    from projects.fileio import load_project
    from solver.integrator import solve

    if kernels:
        import solver.compiled as compiled
        compiled.COMPILED_STEPS_FROM = 0
    if forced:
        import solver.compiled as compiled
        import solver.triangular as triangular
        compiled.COMPILED_FROM, triangular.COLUMNS_MAX_RATIO = 0, 1e9
    if nudge:
        import solver.step_solves as step_solves
        forward = step_solves.TwoSolves.forward
        step_solves.TwoSolves.forward = lambda self, b: forward(self, b * (1.0 + 2.0 ** -52))
    out = {}
    for example in sorted((Path(os.getcwd()) / "projects" / "examples").glob("*.vtsi.json")):
        project = load_project(example)
        for aid in project.ids("analyses"):
            an = compile_analysis(project, aid).analysis
            res = solve(an)
            key = f"{example.name.split('.')[0]}:{aid}"
            out.update({f"{key}:{f}": np.asarray(getattr(res, f)) for f in FIELDS})
            print(f"{key}: {an.structure.n} DOF, {an.train.n_wheels} wheels, {an.scheme}", flush=True)
    np.savez(path, **out)


def compare(reference: str, others: list[str]) -> None:
    a = np.load(reference)
    for other in others:
        b = np.load(other)
        print(f"== {other} against {reference}: max |b − a| / max |a|")
        rows: dict[str, list[str]] = {}
        for k in a.files:
            x, y = a[k], b[k]
            scale = float(np.abs(x).max()) if x.size else 0.0
            d = float(np.abs(x - y).max()) / scale if scale > 0 else 0.0
            case, field = k.rsplit(":", 1)
            rows.setdefault(case, []).append(f"{field} {d:.1e}")
        for case, items in rows.items():
            print(f"{case} | {', '.join(items)}")


def main(argv=None) -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("save")
    s.add_argument("path")
    s.add_argument("--forced", action="store_true")
    s.add_argument("--nudge", action="store_true")
    s.add_argument("--kernels", action="store_true")
    c = sub.add_parser("compare")
    c.add_argument("reference")
    c.add_argument("others", nargs="+")
    args = p.parse_args(argv)
    if args.cmd == "save":
        save(args.path, args.forced, args.nudge, args.kernels)
    else:
        compare(args.reference, args.others)


if __name__ == "__main__":
    main()
