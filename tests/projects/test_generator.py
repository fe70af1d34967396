"""The new-bridge generator (projects.generator) and the section library (projects.section_library)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from projects import section_library as sl
from projects.compile import compile_analysis, run_to_end
from projects.document import Project
from projects.generator import divisions, viaduct
from projects.validation import check
from solver.constants import G_ACCEL
from solver.static import solve_static


# ---- sections ---------------------------------------------------------------------------------

def test_rectangle_against_closed_forms():
    """A = bh, I_y = bh³/12, I_z = hb³/12; J = β·a·b³ with β = 0.1406 for a square and 0.2287 for
    a/b = 2 (Timoshenko & Goodier, Theory of Elasticity, §109, table of k₁ for the rectangle's
    torsion; a thin strip tends to ab³/3)."""
    r = sl.rectangle(0.6, 1.2)
    assert r["A"] == pytest.approx(0.72)
    assert r["Iy"] == pytest.approx(0.6 * 1.2**3 / 12)
    assert r["Iz"] == pytest.approx(1.2 * 0.6**3 / 12)
    assert r["J"] == pytest.approx(0.2287 * 1.2 * 0.6**3, rel=1e-3)
    assert sl.rectangle(1.0, 1.0)["J"] == pytest.approx(0.1406, rel=1e-3)
    assert sl.rectangle(100.0, 1.0)["J"] == pytest.approx(100 / 3 * (1 - 0.630 / 100), rel=1e-4)


def test_box_with_equal_walls_against_thin_wall_formulas():
    """A square box, outer side a, walls t everywhere (centre-line side s = a − t):
    A = a² − (a − 2t)² = 4ts exactly; thin walls: I = 2·t s³/12 + 2·s t (s/2)² = (2/3) t s³ (error
    O(t²/s²)); Bredt J = 4 (s²)² / (4s/t) = t s³."""
    a, t = 4.0, 0.04
    s = a - t
    box = sl.box(a, a, t, t)
    assert box["A"] == pytest.approx(4 * t * s)
    assert box["Iy"] == pytest.approx(2 / 3 * t * s**3, rel=1e-3)
    assert box["Iz"] == pytest.approx(box["Iy"])
    assert box["J"] == pytest.approx(t * s**3)


def test_box_unequal_flanges_by_parts():
    """A box with a thicker bottom flange: A and I_y by the parallel-axis sum of its four walls
    (two flanges of the full width, two webs between them), the centroid moved down."""
    b, h, tw, tt, tb = 5.0, 2.0, 0.4, 0.3, 0.5
    parts = [(b, tt, h - tt / 2), (b, tb, tb / 2), (2 * tw, h - tt - tb, tb + (h - tt - tb) / 2)]
    A = sum(w * d for w, d, _ in parts)
    zc = sum(w * d * z for w, d, z in parts) / A
    Iy = sum(w * d**3 / 12 + w * d * (z - zc) ** 2 for w, d, z in parts)
    box = sl.box(b, h, tw, tt, tb)
    assert box["A"] == pytest.approx(A)
    assert box["Iy"] == pytest.approx(Iy)
    assert zc < h / 2


def test_bad_dimensions_are_refused():
    with pytest.raises(ValueError, match="fill the box"):
        sl.box(1.0, 1.0, 0.5, 0.2)
    with pytest.raises(ValueError, match="t_w"):
        sl.box(1.0, 1.0, 0.0, 0.2)


def test_concrete_moduli_follow_the_table_formula():
    """EN 1992-1-1 Table 3.1: E_cm = 22·(f_cm/10)^0.3 GPa with f_cm = f_ck + 8 MPa; the table lists it
    rounded to 1 GPa (C30/37: 22·3.8^0.3 = 32.8 → 33 GPa)."""
    for name, e in sl.E_CM_GPA.items():
        fck = float(name[1:].split("/")[0])
        assert e == round(22 * ((fck + 8) / 10) ** 0.3), name


def test_materials():
    """G = E/(2(1 + ν)); density = 25 kN/m³ / g for concrete; ρA is the girder's mass per length."""
    c = sl.MATERIALS["C50/60"]
    assert c["E"] == 37e9 and c["G"] == pytest.approx(37e9 / 2.4)
    assert c["density"] == pytest.approx(25e3 / G_ACCEL)
    assert sl.STEEL["G"] == pytest.approx(210e9 / 2.6)
    assert sl.mass_per_length({"A": 2.0}, c) == pytest.approx(2 * c["density"])


# ---- the generator ------------------------------------------------------------------------------

def test_divisions():
    assert divisions([20, 25, 20], 2.0) == [10, 12, 10]
    assert divisions([1.0], 5.0) == [1]
    with pytest.raises(ValueError):
        divisions([20, -1], 2.0)


@pytest.mark.parametrize("tracks", [1, 2])
def test_viaduct_validates_compiles_and_runs(tracks):
    """The default 3 × 20 m viaduct with an ICE 3 train at 200 km/h validates, compiles and runs
    (a short duration); with two tracks the rails are on rigid links at ∓2.25 m."""
    data = viaduct(tracks=tracks)
    data["analyses"][0]["duration"] = 0.1
    project = Project(data)
    check(project)
    compiled, results = run_to_end(project)
    assert len(results.t) > 10 and np.isfinite(results.joint_u).all()
    assert list(compiled.output_joint_ids) == ["D5", "D15", "D25"]
    assert len([m for m in data["members"] if m["section"] == "girder"]) == 30
    restrained = {j["id"]: j["restraint"] for j in data["joints"] if "restraint" in j}
    assert restrained == {"D0": "xyzX", "D10": "yzX", "D20": "yzX", "D30": "yzX"}
    assert [t["id"] for t in data["tracks"]] == [f"track {k}" for k in range(1, tracks + 1)]
    if tracks == 2:
        assert {j["y"] for j in data["joints"] if j["id"].startswith("R1.")} == {-2.25}
    assert data["analyses"][0]["speed"] == pytest.approx(200 / 3.6)
    assert all(row["mass"] for row in data["member_loads"])


def test_no_train_no_analysis():
    data = viaduct(train=None, material="structural steel", section=sl.rectangle(1.0, 1.5))
    check(Project(data))
    assert data["analyses"] == [] and data["trains"] == []


def test_unknown_names_and_bad_inputs_are_value_errors():
    for kwargs in ({"material": "C99/99"}, {"train": "TGV"}, {"tracks": 3}, {"tracks": 2, "eccentricity": 0.0},
                   {"speed": 0.0}, {"cars": 0}, {"spans": [1e5], "element": 1.0}):
        with pytest.raises(ValueError):
            viaduct(**kwargs)


def test_a_typed_material_without_g_takes_the_format_default():
    data = viaduct(material={"E": 30e9, "density": 2400.0}, tracks=2)
    check(Project(data))
    assert [m["id"] for m in data["materials"]] == ["girder material", "dummy"]


def test_static_deflection_of_three_equal_spans():
    """Dead load (self weight ρAg + superimposed line mass·g) q on three equal continuous spans L.

    The end span carries, from the support moment M_B = −0.1 qL² (three-moment equation, e.g.
    Roark's Formulas for Stress and Strain, continuous beams), the deflection
    w(x) = q x (L³ − 2 L x² + x³)/(24 EI) − 0.1 q L² x (L² − x²)/(6 EI L) (simply supported span
    under q, less the end moment's), whose maximum 0.0069 qL⁴/EI at x = 0.446 L is the classic
    coefficient of the three-span beam (AISC Manual, Beam Diagrams, "three equal spans, uniform
    load"). Checked at the joints x = 0.4 L and 0.5 L (exact form, 0.3 %) and the largest joint
    deflection against 0.0069 (1.5 %: the joints miss 0.446 L)."""
    data = viaduct(element=2.0, tracks=1)
    compiled = compile_analysis(Project(data))
    asm = compiled.analysis.structure
    w = -asm.joint_displacements(solve_static(asm))[:, 2]
    sec, mat = data["sections"][0], data["materials"][0]
    q = (mat["density"] * sec["A"] + data["member_loads"][0]["w"] / G_ACCEL) * G_ACCEL
    L, EI = 20.0, mat["E"] * sec["Iy"]
    index = {j: k for k, j in enumerate(compiled.joint_ids)}

    def exact(x):
        return q * x * (L**3 - 2 * L * x**2 + x**3) / (24 * EI) - 0.1 * q * L * x * (L**2 - x**2) / (6 * EI)

    for k in (4, 5):
        assert w[index[f"D{k}"]] == pytest.approx(exact(k * 2.0), rel=3e-3)
    end_span = [w[index[f"D{k}"]] for k in range(11)]
    assert max(end_span) == pytest.approx(0.0069 * q * L**4 / EI, rel=1.5e-2)
    assert math.isclose(max(end_span), max(w), rel_tol=1e-9)  # the end spans deflect most
