"""Lateral Campbell diagram: whirl lines against speed and the critical speeds (issue 14).

At each speed every lateral mode (:func:`torsion.rotor.modes.lateral_modes`) is sorted
into the forward or the backward whirl lines: the k-th forward line is the k-th lowest
forward frequency at each speed, likewise backward (a ``planar`` mode, a straight-line
orbit, e.g. at rest on anisotropic bearings, takes the label of the same mode at the
nearest speed where it has one).  The lines are listed by their frequency at the lowest
speed.  A critical speed is a crossing of a whirl line with the synchronous line
``f = Omega / 2 pi``: a sign change of ``2 pi f(Omega) - Omega`` between two speeds of
the grid, refined by Brent's method on the same line (to 1e-10 relative), so that its
accuracy does not depend on the grid.  A forward crossing is what unbalance excites; a
backward crossing is excited only by anisotropy (bearings with ``kxx != kyy``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..errors import AnalysisError
from .modes import lateral_modes
from .parts import LateralRotor


def _labelled(rotor, speed: float):
    """Frequencies (Hz) and whirl labels of every mode at a speed, lowest first."""
    modes = lateral_modes(rotor, speed)
    return (np.array([m["frequency_hz"] for m in modes]), [m["whirl"] for m in modes])


def _resolve_planar(labels: list) -> list:
    """Give each planar mode the label of the same mode at the nearest labelled speed."""
    out = [list(lb) for lb in labels]
    for i, lb in enumerate(labels):
        for j, w in enumerate(lb):
            if w != "planar":
                continue
            for d in range(1, len(labels)):
                cands = [labels[k][j] for k in (i - d, i + d)
                         if 0 <= k < len(labels) and j < len(labels[k])]
                cands = [c for c in cands if c != "planar"]
                if cands:
                    out[i][j] = cands[0]
                    break
    return out


def _line(freqs, labels, whirl: str, k: int) -> float:
    sel = [f for f, w in zip(freqs, labels, strict=True) if w == whirl]
    return sel[k] if k < len(sel) else math.nan


@dataclass
class LateralCampbell:
    """Whirl frequencies of a rotor against speed, with the critical speeds.

    Attributes
    ----------
    speeds : ndarray
        Spin speeds, rad/s.
    modes : list of dict
        ``{"whirl", "frequency_hz"}`` per line (``frequency_hz`` an array over the
        speeds, NaN where the line has no mode), lowest first at the lowest speed.
    critical_speeds : list of dict
        ``{"speed_rad_s", "whirl", "mode"}`` per crossing with the 1x line, by speed;
        ``mode`` is the line's position in :attr:`modes` (1-based).
    """

    speeds: np.ndarray
    modes: list
    critical_speeds: list

    def to_dict(self) -> dict:
        """JSON-ready dict (``speeds_rad_s``, ``modes``, ``critical_speeds``).

        Returns
        -------
        dict
        """
        return {"speeds_rad_s": [float(s) for s in self.speeds],
                "modes": [{"whirl": m["whirl"],
                           "frequency_hz": [None if math.isnan(f) else float(f)
                                            for f in m["frequency_hz"]]}
                          for m in self.modes],
                "critical_speeds": list(self.critical_speeds)}

    def plot(self, ax=None):
        """Draw the diagram; see :func:`torsion.plot.rotor.plot_lateral_campbell`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plot.rotor import plot_lateral_campbell

        return plot_lateral_campbell(self, ax=ax)


def lateral_campbell_diagram(rotor: LateralRotor, speeds, count: int = 6
                             ) -> LateralCampbell:
    """The lateral Campbell diagram of a rotor over a speed grid.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor.
    speeds : array_like
        Spin speeds, rad/s, increasing (at least two).
    count : int, optional
        Number of whirl lines: the lowest ``ceil(count / 2)`` backward and forward
        lines, the ``count`` lowest at the first speed kept.

    Returns
    -------
    LateralCampbell
    """
    speeds = np.asarray(speeds, dtype=float)
    if (speeds.ndim != 1 or speeds.size < 2 or not np.all(np.isfinite(speeds))
            or np.any(speeds < 0) or np.any(np.diff(speeds) <= 0)):
        raise AnalysisError("the lateral Campbell diagram needs two or more increasing "
                            "speeds >= 0 (rad/s)")
    per = [_labelled(rotor, float(s)) for s in speeds]
    labels = _resolve_planar([lb for _, lb in per])
    half = -(-count // 2)
    lines = []
    for whirl in ("backward", "forward"):
        for k in range(half):
            f = np.array([_line(fr, lb, whirl, k) for (fr, _), lb in
                          zip(per, labels, strict=True)])
            if np.any(np.isfinite(f)):
                lines.append({"whirl": whirl, "k": k, "frequency_hz": f})

    def first(line):
        f = line["frequency_hz"]
        return f[np.isfinite(f)][0] if np.any(np.isfinite(f)) else math.inf

    lines = sorted(lines, key=first)[:count]
    crit = []
    for pos, line in enumerate(lines, 1):
        g = 2 * math.pi * line["frequency_hz"] - speeds
        for i in np.flatnonzero(np.isfinite(g[:-1]) & np.isfinite(g[1:])
                                & (np.sign(g[:-1]) * np.sign(g[1:]) <= 0)):
            if g[i] == 0 and i > 0:
                continue  # counted as the end of the interval before
            s = _refine(rotor, line["whirl"], line["k"], speeds[i], speeds[i + 1],
                        g[i], g[i + 1])
            crit.append({"speed_rad_s": s, "whirl": line["whirl"], "mode": pos})
    crit.sort(key=lambda c: c["speed_rad_s"])
    return LateralCampbell(speeds, [{"whirl": ln["whirl"], "frequency_hz": ln["frequency_hz"]}
                                    for ln in lines], crit)


def _refine(rotor, whirl: str, k: int, lo: float, hi: float, glo: float, ghi: float):
    """The crossing of the k-th ``whirl`` line with 1x between two grid speeds."""
    if glo == 0:
        return float(lo)
    if ghi == 0:
        return float(hi)

    def g(s):
        fr, lb = _labelled(rotor, s)
        f = _line(fr, lb, whirl, k)
        if math.isnan(f):  # planar or missing: the grid's straight line instead
            return glo + (ghi - glo) * (s - lo) / (hi - lo)
        return 2 * math.pi * f - s

    try:
        return float(scipy.optimize.brentq(g, lo, hi, xtol=1e-12 * max(hi, 1.0),
                                           rtol=1e-10))
    except ValueError:  # the line re-sorted between the grid speeds: interpolate
        return float(lo - glo * (hi - lo) / (ghi - glo))
