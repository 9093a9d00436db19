"""Separation margins of the Campbell diagram as verdict rows.

The Campbell analysis (:func:`torsion.analysis.campbell.campbell`) measures the
separation of every critical speed from the operating range (API 684 practice) and
marks which (mode, order) pairs are significant.  Each significant margin becomes one
row of the verdict table, next to the stress and angle checks, so that one table holds
every check.  A margin must be *at least* the required one, so the row's
``margin_percent`` is ``100 (actual / required - 1)`` (>= 0 passes), and ``worst`` is
the actual separation, ``limit`` the required one, both in percent.
"""

from __future__ import annotations

import numpy as np

from ..units import RPM
from .base import Verdict

#: Criterion label of a separation-margin row.
CRITERION = "separation margin (Campbell)"


def margin_verdicts(result) -> list:
    """One verdict row per significant separation margin of a Campbell result.

    Parameters
    ----------
    result : CampbellResult
        From :func:`torsion.analysis.campbell.campbell`; its ``margins`` (each with
        ``mode``, ``order``, ``critical_speed`` rad/s, ``margin_percent``, ``side``,
        ``required_percent``, ``passed``, ``significant``) are used as they are.

    Returns
    -------
    list of Verdict
        Item ``"mode M, order N"``, unit ``"%"``, ``speed_rpm`` the critical speed,
        extras ``mode``, ``order``, ``side``, ``relative_strength``,
        ``check = "minimum"`` (the value must reach the limit).  Empty without an
        operating range.
    """
    rows = []
    for m in getattr(result, "margins", ()):
        if not m.significant:
            continue
        req = float(m.required_percent)
        got = float(m.margin_percent)
        mp = 100.0 * (got / req - 1.0) if req > 0 else float("inf")
        extras = {"mode": int(m.mode), "order": float(m.order), "side": m.side,
                  "relative_strength": None if m.relative_strength is None
                  else float(m.relative_strength), "check": "minimum"}
        rows.append(Verdict(f"mode {m.mode}, order {m.order:g}", CRITERION, req, got, "%",
                            float(m.critical_speed / RPM), bool(m.passed),
                            mp if np.isfinite(mp) else float("nan"), extras))
    return rows
