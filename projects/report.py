"""The calculation report of a dynamic assessment (EN 1991-2 §6.4.6): what was analysed, how, and
whether each check passes — as a document model that renders to a self-contained HTML file (and,
through ``ui.report_pdf``, to a paginated PDF).

:func:`assessment_report` builds a :class:`Report` from a project, the analysis swept and its
:class:`~projects.sweep.SweepResult`: the project and software (version, project hash, date), the
bridge (a drawing, the modes table and the first vertical mode shape, n₀ and the EN frequency
limit, every bridge-level value of :data:`solver.metrics.BRIDGE_METRICS` — L_Φ, n₀ against the
Figure 6.10 limits, the lateral and torsional frequencies, deflection, end rotation and twist
under LM71 — and the Figure 6.9 decision with its reasons), damping and mass (the EN damping of
each train, and the bridge variants: their factors, n₀ and EN frequency limit, and the checks each
governs), the load models and speeds, every design check (pass / fail / not applicable, value,
limit, governing train, variant, speed and location, clause, note), the worst of every metric per
train and variant, a plot
against speed of every metric with a plot in the catalogue (:data:`solver.metrics.METRICS`:
limits and resonance speeds drawn), the warnings and the assumptions. A reader who never opens the
program can follow it. Everything shown comes from the catalogues, so a new metric or check
appears without editing this module.

:func:`to_html` renders it; with ``inline=False`` figures are referenced by name (the PDF writer
supplies them as images).
"""
from __future__ import annotations

import html
import math
from dataclasses import dataclass, field
from datetime import datetime, timezone

import numpy as np

from solver.metrics import BRIDGE_METRICS, METRICS, static_envelopes

from .checks import check_sweep, limits_of, line_speed_of
from .compile import compile_analysis
from .document import Project
from .svg_plot import COLOURS, LinePlot, elevation
from .sweep.bridge_metrics import DECISION, bridge_case, current_bridge, detail, shown
from .sweep.case_setup import compile_train_case, library_train
from .sweep.cases import has_variants, metrics_shown, series_label

#: m/s per km/h.
KMH = 1.0 / 3.6
#: Modes listed in the report's modes table.
MODES_LISTED = 12


@dataclass
class Table:
    """A table: ``header`` (column titles, units in brackets), ``rows`` of cell texts; ``emphasis``
    row indices shown as failures."""

    header: list[str]
    rows: list[list[str]]
    emphasis: set = field(default_factory=set)


@dataclass
class Figure:
    """An SVG figure and its caption; ``name`` identifies it in a document that references figures."""

    name: str
    svg: str
    caption: str


@dataclass
class Section:
    heading: str
    blocks: list = field(default_factory=list)  # str (a paragraph), list[str] (a bullet list), Table, Figure


@dataclass
class Report:
    title: str
    subtitle: str
    sections: list[Section]

    @property
    def figures(self) -> list[Figure]:
        return [b for s in self.sections for b in s.blocks if isinstance(b, Figure)]


# ---- rendering --------------------------------------------------------------------------------------

_STYLE = """
body { font-family: sans-serif; font-size: 10pt; margin: 2em; color: #111; }
h1 { font-size: 18pt; margin-bottom: 0.2em; } h2 { font-size: 13pt; margin-top: 1.4em;
border-bottom: 1px solid #888; } table { border-collapse: collapse; margin: 0.6em 0; }
th, td { border: 1px solid #999; padding: 2px 6px; text-align: left; } th { background: #e8e8e8; }
td.fail { color: #a00000; font-weight: bold; } p.caption { font-size: 9pt; color: #444; }
"""


_FAIL = ' class="fail"'


def _esc(text) -> str:
    return html.escape(str(text))


def to_html(report: Report, inline: bool = True) -> str:
    """The report as HTML: one self-contained file (``inline``: figures as inline SVG), or, for the
    PDF writer, figures as ``<img src="NAME.svg">`` references."""
    out = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\">", f"<title>{_esc(report.title)}</title>",
           f"<style>{_STYLE}</style></head><body>", f"<h1>{_esc(report.title)}</h1>",
           f"<p>{_esc(report.subtitle)}</p>"]
    for section in report.sections:
        out.append(f"<h2>{_esc(section.heading)}</h2>")
        for block in section.blocks:
            if isinstance(block, str):
                out.append(f"<p>{_esc(block)}</p>")
            elif isinstance(block, list):
                out.append("<ul>" + "".join(f"<li>{_esc(item)}</li>" for item in block) + "</ul>")
            elif isinstance(block, Table):
                head = "".join(f"<th>{_esc(h)}</th>" for h in block.header)
                rows = "".join("<tr>" + "".join(f"<td{_FAIL if r in block.emphasis else ''}>{_esc(c)}</td>"
                                                for c in row) + "</tr>" for r, row in enumerate(block.rows))
                out.append(f"<table><tr>{head}</tr>{rows}</table>")
            elif isinstance(block, Figure):
                body = block.svg if inline else f'<img src="{block.name}.svg" width="640">'
                out.append(f"<div>{body}</div><p class=\"caption\">{_esc(block.caption)}</p>")
    out.append("</body></html>")
    return "\n".join(out)


# ---- building ----------------------------------------------------------------------------------------

def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("vtsi")
    except PackageNotFoundError:
        return "unknown"


def _g(value, digits: int = 4) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    return f"{value:.{digits}g}" if isinstance(value, float) else str(value)


def _bridge_section(project: Project, compiled, result) -> Section:
    from solver.modal import modal
    from solver.sweep import vertical_modes
    from solver.track import resolve_track

    a = compiled.analysis
    asm = a.structure
    geo = resolve_track(asm, a.track)
    nj, nf = len(asm.joint_coords), len(asm.frame_ends)
    restrained_z = np.flatnonzero(np.asarray(asm.structure.joint_restraint)[:, 2])
    track_rows = np.asarray(geo.elements, int)
    segments = np.vstack([asm.frame_ends, asm.truss_ends]) if len(asm.truss_ends) else np.asarray(asm.frame_ends)
    section = Section("The bridge", [
        f"{nj} joints, {nf} beam members, {len(asm.truss_ends)} truss members, {asm.n} degrees of freedom. "
        f"Track '{compiled.track_id}': {len(geo.elements)} members, {geo.length:.3f} m from its first to its "
        f"last joint (approach {geo.approach:g} m, exit {geo.exit:g} m).",
        Figure("elevation", elevation(asm.joint_coords, segments, "Elevation (x–z), track in orange",
                                      highlight=track_rows, supports=restrained_z), "The bridge in elevation; "
               "triangles mark joints restrained vertically."),
    ])
    if np.ptp(np.asarray(asm.joint_coords)[:, 1]) > 1e-9:
        section.blocks.append(Figure("plan", elevation(asm.joint_coords, segments, "Plan (x–y), track in orange",
                                                       axes=(0, 1), labels=("x (m)", "y (m)"), highlight=track_rows),
                                     "The bridge in plan."))
    modes = modal(asm, n_modes=min(MODES_LISTED, max(1, asm.n - 1)))
    phi = np.asarray(modes.phi)
    vertical = vertical_modes(asm, phi)
    m = asm.M.diagonal()
    energy = phi**2 * m[:, None]
    total = np.where(energy.sum(axis=0) > 0, energy.sum(axis=0), 1.0)
    comp = np.asarray(asm.dof_component)
    rows = [[str(k + 1), f"{f:.4g}", "vertical" if vertical[k] else
             ("lateral" if energy[comp == 1, k].sum() > 0.5 * total[k] else "other"),
             f"{100 * energy[comp == 2, k].sum() / total[k]:.0f} %", f"{100 * energy[comp == 1, k].sum() / total[k]:.0f} %"]
            for k, f in enumerate(modes.freq_hz)]
    frequencies = (
        f"First vertical bending frequency n₀ = {_g(result.n0)} Hz; deck accelerations are counted up to the "
        f"EN 1991-2 §6.4.6 frequency limit max(30 Hz, 1.5·n₀, n₃) = {_g(_f_cut(result))} Hz."
        if not result.variants else f"First vertical bending frequency of the nominal model n₀ = {_g(result.n0)} Hz (the modes and the "
             "bridge-level values below are the nominal model's; each variant's n₀ and EN 1991-2 §6.4.6 frequency "
             "limit max(30 Hz, 1.5·n₀, n₃) are in 'Damping and mass').")
    section.blocks += [frequencies, Table(["mode", "f [Hz]", "kind", "mass in uz", "mass in uy"], rows)]
    first = next((k for k in range(len(modes.freq_hz)) if vertical[k]), None)
    if first is not None:
        w = np.asarray(geo.Gt[: len(geo.joints)] @ phi[:, first]).ravel()
        scale = 1.0 / max(np.abs(w).max(), 1e-300)
        plot = LinePlot(f"Mode {first + 1} ({modes.freq_hz[first]:.4g} Hz) along the track", "track coordinate s (m)",
                        "vertical deflection (normalised)", y_from_zero=True)
        plot.add("uz", geo.s_joint, w * scale)
        section.blocks.append(Figure("mode", plot.svg(), "The first vertical mode at the track joints, "
                                                         "normalised to a peak of 1."))
    section.blocks += _bridge_values(project, result)
    section.blocks += _static_envelopes(project, compiled, result)
    return section


def _bridge_values(project: Project, result) -> list:
    """The bridge-level values (one row per metric of :data:`solver.metrics.BRIDGE_METRICS`) and the
    Figure 6.9 decision with its steps, for the bridge section; nothing for a sweep without them."""
    bridge = current_bridge(project, result)
    if not bridge:
        return []
    rows = [[BRIDGE_METRICS[key].name, shown(key, value), detail(value)] for key, value in bridge.items()]
    blocks = ["The bridge-level values of the EN assessment, once for the sweep (static values under LM71 × α × Φ "
              "from the track's influence lines; frequencies from the modes; every clause to verify):",
              Table(["quantity", "value", "how it was found, or why it is not applicable"], rows,
                    {k for k, (key, value) in enumerate(bridge.items()) if not value.applicable})]
    decision = bridge.get(DECISION)
    if decision is not None:
        blocks += [f"Is a dynamic analysis required (EN 1991-2 6.4.4, Figure 6.9, to verify)? {shown(DECISION, decision)}.",
                   [step.strip() for step in detail(decision).split(";") if step.strip()]]
    return blocks


def _static_envelopes(project: Project, compiled, result) -> list:
    """The deflection and deck-twist envelopes along the track under LM71 × α × Φ (and SW/0 on a
    continuous bridge) — :func:`solver.metrics.static_envelopes` of the nominal model — with the
    project's limits on them: the deflection limit as −δ/L × the span each joint lies in, the twist
    limits as levels ±t. Nothing for a sweep without bridge values or without L_Φ."""
    if not getattr(result, "bridge", None):
        return []
    case = bridge_case(project, compiled, float(result.n0))
    envelopes = static_envelopes(case)
    if not envelopes:
        return []
    limits = limits_of(project)
    d = envelopes["deflection"]
    plot = LinePlot("Deflection envelope along the track", "track coordinate s (m)", "u_z (mm)")
    plot.add("max u_z", d.s, 1e3 * d.maximum)
    plot.add("min u_z", d.s, 1e3 * d.minimum)
    spans = case.statics.spans
    for k, lim in enumerate(lim for lim in limits if lim.quantity == "deflection_ratio"):
        plot.add(f"limit −L/{1 / lim.value:.4g}", d.s, -1e3 * lim.value * spans,
                 COLOURS[-1 - k % len(COLOURS)])
    blocks = [Figure("deflection_envelope", plot.svg(), f"The largest and smallest vertical deflection of each track "
                     f"joint under {d.loads} (up positive), and the deflection limit of the span each joint lies in "
                     "(none on a support).")]
    t = envelopes.get("deck_twist")
    if t is not None and not (np.any(t.maximum) or np.any(t.minimum)):
        blocks.append("The track loads do not twist the deck (a centric track): no twist envelope.")
    elif t is not None:
        plot = LinePlot("Deck twist envelope along the track", "middle of the 3 m window s (m)", "twist (mm per 3 m)",
                        y_from_zero=True)
        plot.add("max twist", t.s, 1e3 * t.maximum)
        plot.add("min twist", t.s, 1e3 * t.minimum)
        for lim in (lim for lim in limits if lim.quantity == "deck_twist"):
            for sign in (1.0, -1.0):
                plot.level(sign * 1e3 * lim.value, label=f"limit ±{1e3 * lim.value:g} mm" if sign > 0 else "")
        blocks.append(Figure("twist_envelope", plot.svg(), f"The largest and smallest deck twist over 3 m (gauge × "
                             f"the difference of the deck's rotation about the track axis) under {t.loads}, and the "
                             "project's twist limits."))
    return blocks


def _f_cut(result) -> float:
    values = [c.values.get("f_cut", math.nan) for c in result.cases]
    return next((v for v in values if math.isfinite(v)), math.nan)


def _damping_section(project: Project, compiled, result, checks) -> Section:
    data = project.data
    a = compiled.analysis
    damping = data.get("damping")
    rep = a.representation
    lines = []
    en = [f"{label}: {text}" for label, text in result.damping_described()]
    if en:
        lines.append("Damping from EN 1991-2 (sweep.damping 'EN 1991-2'): the lower limit ζ of Table 6.6 for "
                     "the assessment's bridge type and L_Φ, plus the interaction damping Δζ of 6.4.6.3.1 for "
                     "moving-force trains (none for multibody cars, which model the interaction). A full model gets "
                     "Rayleigh damping with that ratio at n₀ and at the EN frequency limit: below it between them, "
                     "above it outside (whether this is acceptable practice is to verify). It replaces the "
                     "project's damping:")
        lines += [f"  {line}" for line in en]
    elif damping:
        lines.append(f"Rayleigh damping ζ = {damping['zeta']:g} at f₁ = {damping['f1']:g} Hz and f₂ = "
                     f"{damping['f2']:g} Hz (ζ varies between and outside them).")
    else:
        lines.append("No Rayleigh damping in the project.")
    zeta = getattr(rep, "zeta", None)
    if zeta is not None and not en:
        lines.append(f"Modal bridge: ζ = {zeta:g} in every kept mode.")
    lines.append("Self-weight of the structure: " + ("included." if data.get("self_weight", True) else "left out."))
    masses = [r for r in project.table("member_loads") if r.get("mass")]
    if masses:
        lines.append(f"{len(masses)} member loads also move as mass (superimposed dead load: ballast, track).")
    if not result.variants:
        lines.append("Mass and stiffness variants: the nominal model only (no lower/upper-bound variants were run).")
        return Section("Damping and mass", [lines])
    lines.append(f"Mass and stiffness variants: {len(result.variants)}, each run with every train at every speed. "
                 "The mass factor multiplies the member loads marked as mass (their weight and mass: ballast, track); "
                 "the stiffness factor every material's E and G (EN 1991-2 6.4.6.3.2, 6.4.6.3.3: to verify). The "
                 "bridge-level values are those of the nominal model.")
    governs = {vid: [c.name for c in checks if c.variant == vid] for vid in result.variants}
    rows = [[vid, f"{v.variant.mass:g}", f"{v.variant.stiffness:g}", _g(v.n0), _g(v.f_cut),
             "; ".join(governs[vid]) or "–"] for vid, v in result.variants.items()]
    return Section("Damping and mass", [lines, Table(["variant", "mass ×", "stiffness ×", "n₀ [Hz]",
                                                      "EN frequency limit [Hz]", "governs"], rows)])


def _loads_section(project: Project, result, compiled) -> Section:
    text = project_json(project)
    rows = []
    for train in result.trains:
        if train in project.ids("trains"):
            t = compile_train_case(text, result.analysis_id, train)[0].analysis.train
            kind = "multibody cars" if t.n_wheels else "moving forces"
        else:
            t, kind = library_train(train), "moving forces (EN 1991-2 Annex E)"
        rows.append([train, str(t.n_cars), f"{t.length:.3f}", str(len(t.force_x) + t.n_wheels),
                     f"{t.mass / 1e3:.1f}", kind])
    speeds = sorted({c.speed for c in result.cases})
    line = line_speed_of(project)
    return Section("Load models and speeds", [
        Table(["train", "cars", "length [m]", "axles / wheels", "mass [t]", "model"], rows),
        f"{len(speeds)} speeds from {speeds[0] / KMH:.1f} to {speeds[-1] / KMH:.1f} km/h; {len(result.cases)} "
        f"cases ({result.method}). " + (f"Maximum line speed {line / KMH:g} km/h: speeds up to 1.2 × it are "
                                        "checked (EN 1991-2 §6.4.6.2)." if line else "No line speed given."),
    ])


def project_json(project: Project) -> str:
    import json

    return json.dumps(project.data, allow_nan=False)


def _checks_section(checks) -> tuple[Section, int, int]:
    """The design checks' section, how many failed and how many could not be made (not applicable);
    a governing-variant column when the sweep has variants."""
    variant = has_variants(checks)
    rows = [[r.name, r.status, "–" if r.passed is None else _g(r.value), _g(r.limit), r.unit, r.train or "–",
             *([r.variant or "–"] if variant else []), "–" if r.speed is None else f"{r.speed / KMH:.1f}",
             "–" if r.location is None else str(r.location), r.source, r.note] for r in checks]
    failed = {k for k, r in enumerate(checks) if r.failed}
    unchecked = [r for r in checks if r.passed is None]
    verdict = ("Every design check passes." if checks and not failed and not unchecked else
               f"{len(failed)} of {len(checks)} design checks FAIL." if failed else
               "Every design check that applies passes." if checks else "No design check applies.")
    if unchecked:
        verdict += f" {len(unchecked)} could not be made (NOT APPLICABLE: see the note) and are not passes."
    return Section("Design checks (EN 1990 Annex A2, EN 1991-2 §6.4.6)", [
        verdict, Table(["check", "result", "value", "limit", "unit", "governing train",
                        *(["governing variant"] if variant else []), "speed [km/h]", "location", "source", "note"],
                       rows, failed | {k for k, r in enumerate(checks) if r.passed is None}),
        "Limits are the recommended values unless the project's design_limits table gives others; the National "
        "Annex may change them. Clauses marked 'to verify' could not be confirmed from the text of the standard.",
    ]), len(failed), len(unchecked)


def _envelope_section(result) -> Section:
    shown = [(k, METRICS[k].summary) for k in metrics_shown(result.cases) if METRICS[k].summary is not None]
    envelopes = list(result.envelopes.values())
    variant = has_variants(envelopes)
    header = ["train", *(["variant"] if variant else []), "cases"] + \
        [show.header + (f" / {show.speed}" if show.speed else "") for _, show in shown]
    rows = []
    for e in envelopes:
        cells = [e.train, *([e.variant] if variant else []), str(e.n_cases)]
        for key, show in shown:
            value = e.values[key]
            cell = "–" if not math.isfinite(value) else format(value * show.scale, show.fmt)
            if show.speed and math.isfinite(e.speeds[key]):
                cell += f" at {e.speeds[key] / KMH:.1f} km/h"
            cells.append(cell)
        rows.append(cells)
    return Section("The worst of each quantity per train" + (" and variant" if variant else ""), [Table(header, rows)])


def _enhancement_section(project: Project, result) -> Section:
    """The dynamic enhancement φ′_dyn of each effect and the design values per train (and bridge
    variant) (:func:`projects.sweep.effects.design_values`), the governing one of each effect with
    its train and variant (:func:`~projects.sweep.effects.governing_rows`), and the Annex C factor of
    the real trains beside the dynamic analysis's 1 + φ′_dyn
    (:func:`projects.sweep.effects.enhancement_rows`)."""
    from .sweep.effects import design_rows, design_values, enhancement_rows, governing_rows

    values = design_values(project, result)
    header, rows = design_rows(values)
    sections = {v.effect[1] for v in values if v.effect[1] is not None}
    per = "train and bridge variant (each on its own model: its n₀, its static lines)" if has_variants(values) \
        else "train"
    section = Section("Dynamic enhancement and design values", [
        f"Per effect and {per} (EN 1991-2 6.4.6.5(3), to verify): the larger in magnitude of "
        "(1 + φ′_dyn + φ″/2) × y_stat of the train and Φ × α × y of LM71 (and of SW/0 on a continuous bridge, the "
        "more unfavourable). φ′_dyn = max|y_dyn| / max|y_stat| − 1 (EN 1991-2 6.4.6.5, to verify) is the largest "
        "over the speeds swept (the deck deflection's is DAF − 1); y_stat is the train's static loads crawling "
        "over the bridge; φ″ (Annex C, to verify) is taken at the largest speed swept, where it is largest (only "
        "α = min(v/22 m/s, 1) in it depends on the speed; which speed the standard means is to verify); Φ "
        "(6.4.5.2) and α from the assessment settings.",
        "M_y and V_z are the stress resultants at the member end in the member's local axes (M_y positive when "
        "it puts the local +z fibres in tension: a sagging moment of a deck member with its local z up is "
        "negative; V_z = dM_y/dx). Their static values come from exact influence lines (the members' own "
        "shape functions and the fixed-end forces of a load inside the member); in the dynamic analysis each "
        "is that exact static effect plus the model's dynamic part (a static correction: for a modal bridge "
        "the mode-acceleration method, so that the modes kept do not truncate the moment).",
        Table(header, rows, {k for k, v in enumerate(values) if not v.governs}),
    ])
    head, governing = governing_rows(values)
    if governing:
        section.blocks += ["The design value of each effect: the largest in magnitude over the trains"
                           + (" and the bridge variants" if has_variants(values) else "")
                           + ", with what governs it:", Table(head, governing)]
    if not sections:
        section.blocks.append("No sections are assessed (the analysis's sweep.sections): the deck deflection only.")
    head, annex = enhancement_rows(project, result)
    section.blocks += ["The dynamic factor of EN 1991-2 Annex C for real trains (to verify) — 1 + φ′ + φ″/2 "
                       "for carefully maintained track, 1 + φ′ + φ″ for standard maintenance — beside the largest "
                       "1 + φ′_dyn of the dynamic analysis, per project train (Annex C is not for the HSLM):",
                       Table(head, annex)] if annex else \
        ["No real (project) train in the sweep: the Annex C dynamic factor is not compared."]
    return section


def _plots_section(project: Project, result) -> Section:
    limits = limits_of(project)
    section = Section("Results against speed", [])
    for key, metric in METRICS.items():
        plot_spec = metric.plot
        if plot_spec is None:
            continue
        if not any(math.isfinite(c.values[key]) for c in result.cases):
            section.blocks.append(f"{metric.name}: not measured in this sweep (its cases are moving forces: no "
                                  "wheel–rail contact forces or car bodies; run the trains as multibody vehicles "
                                  "to have them).")
            continue
        plot = LinePlot(plot_spec.title, "speed (km/h)", f"{plot_spec.label} ({plot_spec.unit})")
        for k, (train, variant) in enumerate(result.series):
            cases = [c for c in result.cases if (c.train, c.variant) == (train, variant)]
            y = [c.values[key] * plot_spec.scale for c in cases]
            plot.add(series_label(train, variant), [c.speed / KMH for c in cases],
                     np.abs(y) if plot_spec.absolute else y, COLOURS[k % len(COLOURS)])
            for v in result.resonances(train, variant):
                plot.marker(v / KMH, COLOURS[k % len(COLOURS)], "")
        for lim in limits:
            if lim.quantity in metric.limits:
                plot.level(lim.value * plot_spec.scale, label=f"{lim.name}: {lim.value:g} {lim.unit}")
        section.blocks.append(Figure(f"plot_{key}", plot.svg(), f"{metric.name} against speed, one curve per "
                                     f"train{' and variant' if result.variants else ''}; dashed vertical lines: "
                                     "resonance speeds n₀·D/i; dashed horizontal lines: design limits."))
    rows = [[series_label(train, variant), _g(result.spacings.get(train, math.nan)),
             ", ".join(f"{v / KMH:.1f}" for v in result.resonances(train, variant)) or "none"]
            for train, variant in result.series]
    section.blocks.append(Table(["train" + (" / variant" if result.variants else ""), "spacing D [m]",
                                 "resonance speeds n₀·D/i in range [km/h]"], rows))
    return section


def _warnings_section(compiled, result) -> Section:
    counts: dict[str, int] = {}
    for c in result.cases:
        for w in c.warnings:
            counts[w] = counts.get(w, 0) + 1
    tension = [c for c in result.cases if c.contact_tension]
    items = [f"{w} ({n} case{'s' if n != 1 else ''})" for w, n in counts.items()]
    if tension:
        items.insert(0, f"CONTACT TENSION (a wheel lifting off) in {len(tension)} case(s): results after the first "
                        "tension are not valid for those cases.")
    if not result.complete:
        items.insert(0, f"The sweep is incomplete: {len(result.cases)} of {result.total} cases ran.")
    return Section("Warnings", [items or ["none"]])


def _assumptions_section(compiled, result) -> Section:
    a = compiled.analysis
    rep = a.representation
    items = [
        f"Method: {result.method} ("
        + ("every case at once by modal superposition of moving axle forces" if result.method != "coupled" else
           "one coupled train–bridge time-history per case, contact forces as Lagrange multipliers") + ").",
        "Bridge: " + ("full finite-element model." if type(rep).__name__ == "FullModel" else
                      f"modal superposition ({rep}).") ,
        "Deck accelerations count the frequencies up to the EN 1991-2 §6.4.6 limit (modal truncation in the "
        "modal moving-force path, a low-pass filter of the coupled histories).",
        f"Time step Δt = {a.dt:g} s (coupled runs); track interpolation {a.interpolation} with "
        f"{a.knots_per_element} knots per element; the rail is {a.track_profile} under dead load.",
        "Displacements are relative to the dead-load state, vertical, up positive; the DAF is the peak dynamic "
        "over the peak static deck displacement of the same train crawling over the bridge.",
        "Moving-force cases have no wheel–rail contact forces, wheel unloading or car-body accelerations.",
    ]
    if a.other_trains:
        items.append(f"Traffic scenario: each case also runs {', '.join(repr(n) for n in compiled.train_names[1:])} "
                     "with their own tracks, speeds, directions and entry times (the sweep sets the speed of "
                     "the analysis's train, or of every train with speed_of 'all'); the DAF's static reference is "
                     "the same traffic at rest: every train's static loads where the run has them at each step, "
                     "quasi-statically (the trains together where they meet). LM71 (and SW/0) in the static checks "
                     "and the design values load the analysis's own track only: the simultaneous loading of "
                     "the other tracks (EN 1991-2 6.8.1, to verify) is not applied.")
    return Section("Assumptions", [items])


def assessment_report(project: Project, result, source: str = "") -> Report:
    """The report of the sweep ``result`` of one analysis of ``project`` (module docstring);
    ``source``: the project file it came from (shown)."""
    compiled = compile_analysis(project, result.analysis_id)
    check_results = check_sweep(project, result, limits_of(project))
    checks, failed, unchecked = _checks_section(check_results)
    now = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    name = project.data.get("name") or "untitled project"
    subtitle = (f"Project '{name}'{f' ({source})' if source else ''}, analysis '{result.analysis_id}'. "
                f"vtsi {_version()}; project hash {project.content_hash()[:16]}; {now}.")
    return Report(f"Dynamic assessment: {name}", subtitle, [
        Section("Summary", [
            (project.data.get("description") or ""),
            f"{len(result.cases)} cases, {len(result.trains)} train(s). "
            + (f"{failed} design check(s) FAIL: see below." if failed else
               "Every design check passes." if not unchecked else "Every design check that applies passes.")
            + (f" {unchecked} design check(s) could not be made (NOT APPLICABLE): see below." if unchecked else ""),
        ]),
        _bridge_section(project, compiled, result),
        _damping_section(project, compiled, result, check_results),
        _loads_section(project, result, compiled),
        checks,
        _envelope_section(result),
        _enhancement_section(project, result),
        _plots_section(project, result),
        _warnings_section(compiled, result),
        _assumptions_section(compiled, result),
    ])
