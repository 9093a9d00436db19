"""Report sections for the excitation sources and the Campbell diagram."""

from __future__ import annotations

import html

import numpy as np

from ..analysis.pipeline import analysis_of
from ..errors import TorsionError
from ..units import RPM
from .elements import Section, figure_html, table_html


def excitation_sections(model, system=None) -> list[Section]:
    """Sections "Excitation" and "Campbell diagram" (empty if the model has neither).

    Parameters
    ----------
    model : Model or Analysis
        The model; needs ``operating`` (a sweep) for the Campbell diagram.  Given its
        :class:`torsion.Analysis`, the Campbell result is the analysis's (computed once,
        shared with the verdicts).
    system : System, optional
        ``assemble(model.train)``, for a model given without its analysis.

    Returns
    -------
    list of Section
    """
    analysis = analysis_of(model)
    if system is not None and "system" not in analysis.__dict__:
        analysis.system = system            # the caller's, not assembled again
    model = analysis.model
    out = []
    if model.excitations:
        rows = []
        for s in model.excitations:
            rows.append([s.type, getattr(s, "name", "") or "-",
                         ", ".join(s.station_names()),
                         "periodic" if getattr(type(s), "periodic", True) else "transient"])
        out.append(Section("excitation", "Excitation sources",
                           table_html(["type", "name", "acts on", "kind"], rows, left=4)))
    if model.operating is None:
        return out
    try:
        r = analysis.campbell()
    except TorsionError as exc:
        out.append(Section("campbell", "Campbell diagram",
                           f"<p class='note'>not drawn: {html.escape(str(exc))}</p>"))
        return out
    crows = [[f"{c.order:g}", c.mode, c.speed / RPM, c.frequency / (2 * np.pi),
              "yes" if c.in_operating_range else "no",
              "-" if c.relative_strength is None else f"{c.relative_strength:.3f}"]
             for c in r.crossings]
    mrows = [[m.mode, f"{m.order:g}", m.critical_speed / RPM, m.margin_percent, m.side,
              "pass" if m.passed else "FAIL", "yes" if m.significant else "no"]
             for m in r.margins if m.significant]
    verdict = {True: "<p class='pass'>All significant separation margins pass.</p>",
               False: "<p class='fail'>Some significant separation margins fail.</p>",
               None: "<p class='note'>No operating range: margins not checked.</p>"}
    body = (verdict[r.passed]
            + f"<p class='note'>Required margin {r.required_margin:g} % (API 684-style, "
              "from the nearer range edge); relative strength = resonant vibratory torque "
              "of the crossing (phase-vector sum of the order weighted by the mode "
              "shape, same dynamic magnifier in every mode) in an element over the "
              "most that element carries in any crossing from standstill to the top of "
              "the margin band, largest over the elements; "
              f"significant from {r.significance.get('threshold', 0.02):g}. "
              "See docs/campbell.md.</p>"
            + figure_html(r.plot(), "Campbell diagram")
            + "<h3>Significant margins</h3>"
            + table_html(["mode", "order", "N_c rpm", "margin %", "side", "result",
                          "significant"], mrows, left=0)
            + "<h3>All crossings in the sweep</h3>"
            + table_html(["order", "mode", "speed rpm", "f Hz", "in range",
                          "rel. strength"], crows, left=0))
    out.append(Section("campbell", "Campbell diagram and separation margins", body))
    return out
