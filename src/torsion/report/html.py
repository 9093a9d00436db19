"""Self-contained HTML report.

The report is a list of sections, each a title and an HTML fragment; figures are PNGs
embedded as base64 ``data:`` URIs so the file opens anywhere with no network.  The
sections are built by :mod:`torsion.report.analysis` and
:mod:`torsion.report.excitation_sections` (and :func:`model_sections` here) from one
:class:`torsion.Analysis`; :class:`Section`, :func:`figure_html` and
:func:`table_html` are in :mod:`torsion.report.elements` (and importable from here).
"""

from __future__ import annotations

import html
from pathlib import Path

from ..analysis.pipeline import Analysis, analysis_of
from ..model.model import Model
from .analysis import (
    analysis_sections,
    campbell_placeholder,
    forced_response,
    overall_section,
)
from .elements import Section, figure_html, table_html
from .excitation_sections import excitation_sections
from .rotor_sections import lateral_sections
from .transient_sections import transient_sections

_CSS = """
body{font-family:system-ui,Segoe UI,Helvetica,Arial,sans-serif;margin:2em auto;max-width:1100px;
color:#222;line-height:1.4}
h1{border-bottom:2px solid #246;padding-bottom:.2em}h2{color:#246;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}
th,td{border:1px solid #bbb;padding:.25em .6em;text-align:right}
th{background:#e8eef5}td.l,th.l{text-align:left}
.pass{color:#070;font-weight:bold}.fail{color:#b00;font-weight:bold}
img{max-width:100%;border:1px solid #ddd;margin:.4em 0}
.note{color:#555;font-size:.9em}
td.pass{background:#e3f4e3}td.fail{background:#fbe0e0}tr.failrow td{border-color:#d99}
.verdict-banner{font-size:1.5em;padding:.4em .7em;border-radius:4px;display:inline-block}
p.verdict-banner.pass{background:#e3f4e3;border:2px solid #070}
p.verdict-banner.fail{background:#fbe0e0;border:2px solid #b00}
"""


def model_sections(model: Model | Analysis) -> list[Section]:
    """Sections for the model summary, mass-elastic table and modes.

    Parameters
    ----------
    model : Model or Analysis
        The model to report on (or its analysis, whose results are reused).

    Returns
    -------
    list of Section
    """
    analysis = analysis_of(model)
    model = analysis.model
    train = model.train
    system = analysis.system
    me = analysis.mass_elastic()
    summary = table_html(["item", "value"], [
        ["model", train.name], ["description", train.description or "-"],
        ["source file", model.source or "-"], ["stations", len(train.inertias)],
        ["shafts", len(train.shafts)], ["gears", len(train.gears)],
        ["reference station", train.reference_station],
        ["degrees of freedom", system.n_dofs]])
    inert = table_html(
        ["inertia", "J kg·m²", "c N·m·s/rad", "speed ratio", "J referred kg·m²", "source"],
        [[r["name"], r["inertia_kg_m2"], r["damping_n_m_s_per_rad"], r["speed_ratio"],
          r["referred_inertia_kg_m2"], r["source"]] for r in me.inertias])
    conn = table_html(
        ["connection", "type", "from", "to", "k N·m/rad", "c N·m·s/rad", "ratio", "source"],
        [[r["name"], r["type"], r["from"], r["to"],
          "rigid" if r["stiffness_n_m_per_rad"] is None else r["stiffness_n_m_per_rad"],
          r["damping_n_m_s_per_rad"], "" if r["ratio"] is None else r["ratio"], r["source"]]
         for r in me.connections], left=4)
    modes = analysis.modes(count=min(10, max(1, system.n_dofs - 1)))
    mrows = []
    for i in range(len(modes)):
        nodes = ", ".join(f"{n.element} @ {n.fraction:.3f}" if n.element else
                          f"at {n.station}" for n in modes.nodes[i]) or "-"
        mrows.append([i + 1, float(modes.frequency_hz[i]), float(modes.frequency_rpm[i]),
                      float(modes.damping_ratio[i]), nodes])
    mtab = table_html(["mode", "f Hz", "1x critical rpm", "ζ", "nodes (fraction from 'from')"],
                      mrows)
    fig = modes.plot()
    return [
        Section("summary", "Model summary", summary),
        Section("mass-elastic", "Mass-elastic data (SI)", inert + conn),
        Section("modes", "Natural frequencies and mode shapes",
                f"<p>{_rigid_text(modes.rigid_body_modes)}method "
                f"{html.escape(modes.method)}.</p>" + mtab
                + figure_html(fig, "mode shapes")),
    ]


def _rigid_text(n: int) -> str:
    """The rigid-body note of the modes section (nothing for a grounded train)."""
    return f"{n} rigid-body mode(s) not listed; " if n else ""


def build_report(model: Model | Analysis, extra: list[Section] | None = None,
                 response=None, speeds: str | None = None, transients: bool = True) -> str:
    """Build the HTML report of a model.

    The report opens with the overall verdict (PASS/FAIL, n of m checks, the worst
    items) and the verdict table of every check (Campbell separation margins and every
    ``[[limit]]``), then the model, its modes, excitation, Campbell diagram, forced
    response and the plots of each check.  Every section takes its results from one
    :class:`torsion.Analysis`: the model is assembled once and the modes, Campbell
    diagram, forced response and verdicts are each computed once.  A model with
    ``[[scenario]]`` tables also gets the transient section
    (:func:`torsion.report.transient_sections.transient_sections`: each scenario simulated
    once, peak torques, energy balance, order cuts and fatigue damage); a model without
    them pays nothing for it.

    Parameters
    ----------
    model : Model or Analysis
        The model (with whatever analysis settings it carries), or an analysis of it
        (whose results computed so far are reused).
    extra : list of Section, optional
        More sections appended after the standard ones.
    response : ResponseResult, optional
        Forced response to report and assess (default: computed from the model's
        excitation and operating speeds, when it has them).
    speeds : str, optional
        ``"sweep"``: limits without a ``range`` are judged over the whole sweep (and
        speeds below the operating range set the plots' scales); default: the
        ``[operating] range`` (or, for an ``Analysis``, its ``speeds``).
    transients : bool, optional
        Simulate the model's scenarios for the transient section (default); ``False``
        leaves the section out (the report of a model with long nonlinear scenarios
        then costs what it costs without them).

    Returns
    -------
    str
        A complete, self-contained HTML document.
    """
    if isinstance(model, Analysis):
        analysis = model
        if speeds is not None and speeds != analysis.speeds:
            analysis = Analysis(analysis.model, damping=analysis.damping,
                                method=analysis.method, speeds=speeds)
    else:
        analysis = Analysis(model, speeds=speeds)
    model = analysis.model
    all_speeds = analysis.speeds == "sweep"
    excitation = excitation_sections(analysis)
    if not any(s.id == "campbell" for s in excitation):
        excitation.append(campbell_placeholder(model))
    why = ""
    if response is None:
        response, why = forced_response(analysis)
    verdicts = analysis.verdicts(False if response is None else response)
    sections_of_analysis = analysis_sections(analysis, response, verdicts, all_speeds)
    if response is None and why:
        sections_of_analysis[0] = Section(sections_of_analysis[0].id,
                                          sections_of_analysis[0].title,
                                          f'<p class="note">{html.escape(why)}</p>')
    table = [s for s in sections_of_analysis if s.id == "verdicts"]
    rest = [s for s in sections_of_analysis if s.id != "verdicts"]
    measured = []
    if getattr(model, "measurements", ()):
        from ..signals.compare import measurement_sections

        measured = measurement_sections(analysis)
    sections = ([overall_section(model, verdicts, response)] + table
                + model_sections(analysis) + excitation + rest
                + lateral_sections(analysis) + measured
                + (transient_sections(analysis, response) if transients else [])
                + list(extra or []))
    toc = "".join(f'<li><a href="#{s.id}">{html.escape(s.title)}</a></li>' for s in sections)
    body = "".join(f'<h2 id="{s.id}">{html.escape(s.title)}</h2>\n{s.body}\n'
                   for s in sections)
    title = html.escape(f"Torsional vibration report: {model.train.name}")
    from .. import __version__

    return (f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>{title}"
            f"</title><style>{_CSS}</style></head><body><h1>{title}</h1>"
            f"<p class='note'>Generated by torsion {__version__}. All values SI unless "
            f"marked.</p><ol>{toc}</ol>{body}</body></html>")


def write_report(model: Model | Analysis, path: str | Path,
                 speeds: str | None = None, transients: bool = True) -> Path:
    """Write the HTML report to ``path``; returns the path.

    Parameters
    ----------
    model : Model or Analysis
        The model, or an analysis of it (see :func:`build_report`).
    path : str or pathlib.Path
        Output file (``.html``).
    speeds : str, optional
        ``"sweep"`` to judge limits over the whole sweep (see :func:`build_report`).
    transients : bool, optional
        Include the transient section (see :func:`build_report`).

    Returns
    -------
    pathlib.Path
    """
    p = Path(path)
    p.write_text(build_report(model, speeds=speeds, transients=transients),
                 encoding="utf-8")
    return p
