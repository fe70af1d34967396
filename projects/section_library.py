"""Parametric cross-sections and materials for generated bridges (Qt-free).

Sections (SI: m, m², m⁴), each returned as a ``sections`` row without its ``id`` (docs/project-format.md):

* :func:`rectangle` — a solid b × h rectangle: A = bh, I_y = bh³/12 (vertical bending), I_z = hb³/12,
  J from the series of the rectangle's Saint-Venant torsion (Timoshenko & Goodier, *Theory of
  Elasticity*, §109): J = (a b³/3)·[1 − (192/π⁵)(b/a) Σ_{n odd} tanh(nπa/2b)/n⁵], a ≥ b the sides.
* :func:`box` — a single-cell rectangular box girder, outer width b and height h, two webs t_w,
  top and bottom flanges t_top, t_bottom: A, I_y, I_z exactly (outer rectangle less the cell),
  J by Bredt's thin-walled formula J = 4A_m²/∮ds/t on the wall centre lines.

Materials, each a ``materials`` row without its ``id``: :data:`CONCRETE` classes (E_cm of
EN 1992-1-1 Table 3.1, ν = 0.2, 25 kN/m³), :data:`STEEL` (E = 210 GPa, ν = 0.3, 77 kN/m³), and
:func:`material` for typed values. The standards themselves were not read here (E_cm only in
reproductions of Table 3.1): each number is marked "to verify" where it is defined.
"""
from __future__ import annotations

import math

from solver.constants import G_ACCEL

#: Terms of the rectangle's torsion series (odd n = 1 … 2·TERMS − 1): the n⁻⁵ tail past them is < 1e-12.
TERMS = 50


def rectangle(b: float, h: float) -> dict:
    """Solid rectangle, width b (horizontal, m) × height h (vertical, m): A, Iy, Iz, J."""
    _positive(b=b, h=h)
    a, t = max(b, h), min(b, h)
    series = sum(math.tanh(n * math.pi * a / (2 * t)) / n**5 for n in range(1, 2 * TERMS, 2))
    J = a * t**3 / 3 * (1 - 192 / math.pi**5 * (t / a) * series)
    return {"A": b * h, "Iy": b * h**3 / 12, "Iz": h * b**3 / 12, "J": J}


def box(b: float, h: float, t_w: float, t_top: float, t_bottom: float | None = None) -> dict:
    """Single-cell box girder: outer width b, outer height h, webs t_w, flanges t_top and t_bottom
    (t_bottom None: t_top), all m. A, Iy (about the horizontal centroidal axis), Iz, J (Bredt)."""
    t_bottom = t_top if t_bottom is None else t_bottom
    _positive(b=b, h=h, t_w=t_w, t_top=t_top, t_bottom=t_bottom)
    bi, hi = b - 2 * t_w, h - t_top - t_bottom  # the cell
    if bi <= 0 or hi <= 0:
        raise ValueError(f"the walls fill the box: inner cell {bi:g} m × {hi:g} m")
    A = b * h - bi * hi
    zi = t_bottom + hi / 2  # cell centre above the bottom face
    zc = (b * h * h / 2 - bi * hi * zi) / A
    Iy = b * h**3 / 12 + b * h * (h / 2 - zc) ** 2 - bi * hi**3 / 12 - bi * hi * (zi - zc) ** 2
    Iz = h * b**3 / 12 - hi * bi**3 / 12
    bm, hm = b - t_w, h - (t_top + t_bottom) / 2  # wall centre lines
    J = 4 * (bm * hm) ** 2 / (2 * hm / t_w + bm / t_top + bm / t_bottom)
    return {"A": A, "Iy": Iy, "Iz": Iz, "J": J}


def _positive(**values) -> None:
    for name, v in values.items():
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{name} must be a number > 0 m, not {v!r}")


def material(E: float, nu: float, weight: float) -> dict:
    """A materials row (no id): E (N/m²), G = E/(2(1 + ν)), density = weight (N/m³)/g (kg/m³)."""
    return {"E": float(E), "G": E / (2 * (1 + nu)), "density": weight / G_ACCEL}


def mass_per_length(section: dict, mat: dict) -> float:
    """ρA (kg/m) of a section row on a material row."""
    return mat["density"] * section["A"]


#: ν of uncracked concrete, EN 1992-1-1 §3.1.3(4) (to verify).
NU_CONCRETE = 0.2
#: Unit weight of reinforced and prestressed concrete, 25 kN/m³, EN 1991-1-1 Table A.1 (to verify).
WEIGHT_CONCRETE = 25.0e3
#: E_cm (GPa) of the concrete strength classes, EN 1992-1-1 Table 3.1, as two reproductions of the table
#: give them (buildinghow.com, "Concrete and Steel", Table 3.1 [EC2, 3.1.2(3)]; readle.co.uk, "Concrete
#: Grades to Eurocodes"): secondary sources, to verify against the standard. They agree with the
#: table's formula E_cm = 22·(f_cm/10)^0.3 GPa, f_cm = f_ck + 8 MPa, rounded to 1 GPa (tested).
E_CM_GPA = {"C25/30": 31.0, "C30/37": 33.0, "C35/45": 34.0, "C40/50": 35.0, "C45/55": 36.0, "C50/60": 37.0}
CONCRETE = {name: material(e * 1e9, NU_CONCRETE, WEIGHT_CONCRETE) for name, e in E_CM_GPA.items()}
#: Structural steel: E = 210 GPa, ν = 0.3, EN 1993-1-1 §3.2.6 (to verify); 77 kN/m³, EN 1991-1-1
#: Table A.4 (to verify).
STEEL = material(210.0e9, 0.3, 77.0e3)
#: Every named material, in menu order.
MATERIALS = {**CONCRETE, "structural steel": STEEL}
