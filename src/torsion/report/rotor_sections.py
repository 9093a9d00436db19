"""The report's lateral-rotor section, for a model with ``[[disk]]``/``[[beam]]``/``[[bearing]]``.

Through the report's one :class:`~torsion.analysis.pipeline.Analysis` (its lateral rotor
has the broadband dampers' rings on their hubs): the lateral modes at rest with their
whirl and damping, the lateral Campbell diagram (forward and backward whirl against
speed) with the critical speeds, and the steady unbalance response when a disk has an
``unbalance`` or a ``skew``.  The speeds are those of the command line
(:meth:`~torsion.analysis.pipeline.Analysis.lateral_speeds`: the ``[operating]`` sweep,
else up to 1.5 times a lateral frequency), so the report and ``torsion campbell
--lateral`` / ``torsion response --lateral`` show the same numbers.  A model without a
lateral rotor gets no section and costs nothing.
"""

from __future__ import annotations

import math

import numpy as np

from ..analysis.pipeline import Analysis
from ..errors import TorsionError
from ..rotor.campbell import CAMPBELL_POINTS, LINES
from ..rotor.unbalance import RESPONSE_POINTS
from .elements import Section, figure_html, table_html
from .elements import note as _note

#: Lateral modes listed (the lowest; a finite-element rotor has four per node).
MODE_ROWS = 8


def lateral_sections(analysis: Analysis) -> list[Section]:
    """The lateral-rotor section of the report (none for a model without a rotor).

    Parameters
    ----------
    analysis : Analysis
        The model's analysis.

    Returns
    -------
    list of Section
    """
    rotor = analysis.lateral_rotor
    if rotor is None:
        return []
    body = [_note("Lateral (bending) vibration of the [[disk]]/[[beam]]/[[bearing]] rotor: "
                  "Timoshenko beam elements in two planes with gyroscopic terms "
                  "(docs/rotor.md). Roots with a damping ratio of 0.707 or more have no "
                  "resonance peak and are left out.")]
    try:
        body.append(_modes_table(analysis))
        campbell = analysis.lateral_campbell(
            analysis.lateral_speeds(CAMPBELL_POINTS, LINES), LINES)
    except TorsionError as exc:
        body.append(_note(f"Not analysed: {exc}"))
        return [Section("lateral", "Lateral rotor", "".join(body))]
    body.append(figure_html(campbell.plot(), "lateral Campbell diagram"))
    body.append(_criticals_table(campbell.critical_speeds))
    if any(d.unbalance is not None or d.skew is not None for d in rotor.disks):
        try:
            body.append(_unbalance(analysis))
        except TorsionError as exc:
            body.append(_note(f"Unbalance response not computed: {exc}"))
    return [Section("lateral", "Lateral rotor", "".join(body))]


def _modes_table(analysis) -> str:
    modes = analysis.lateral_modes(0.0)
    rows = [[i, m["frequency_hz"], m["whirl"], m["damping_ratio"]]
            for i, m in enumerate(modes[:MODE_ROWS], 1)]
    more = (f" The lowest {MODE_ROWS} of {len(modes)}; torsion modes MODEL --lateral "
            "--json lists every one." if len(modes) > MODE_ROWS else "")
    return (f"<p>Lateral modes at rest.{more}</p>"
            + table_html(["mode", "frequency Hz", "whirl", "damping ratio"], rows))


def _criticals_table(crit) -> str:
    if not crit:
        return "<p>No critical speed (1x crossing) in the speed range.</p>"
    rows = [[c["speed_rad_s"], c["speed_rad_s"] * 30 / math.pi, c["whirl"], c["mode"]]
            for c in crit]
    return ("<p>Critical speeds: crossings of the whirl lines with the synchronous line. "
            "Unbalance excites the forward ones; the backward ones need anisotropic "
            "bearings.</p>"
            + table_html(["speed rad/s", "speed rpm", "whirl", "line"], rows))


def _unbalance(analysis) -> str:
    result = analysis.unbalance_response(analysis.lateral_speeds(RESPONSE_POINTS, 4))
    s, r = result.speeds, result.radius
    rows = []
    for i, name in enumerate(result.stations):
        j = int(np.argmax(r[i]))
        rows.append([name, r[i, j] * 1e6, s[j], s[j] * 30 / math.pi])
    return ("<p>Steady unbalance response: the largest orbit radius of each station's "
            "geometric centre over the speeds.</p>"
            + table_html(["station", "largest radius µm", "at rad/s", "at rpm"], rows)
            + figure_html(result.plot(), "unbalance response"))
