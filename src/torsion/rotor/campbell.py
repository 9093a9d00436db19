"""Lateral Campbell diagram: whirl lines against speed and the critical speeds (issue 14).

The lines are the lowest modes at the lowest speed, each followed from speed to speed
by its mode shape: at each new speed the modes are assigned to the lines by the largest
total score, the modal assurance criterion (MAC) against the line's shape at the speed
before less half the relative change of frequency (Hungarian assignment; the shape holds
each node's ``x``, ``y`` and slopes times the rotor's length), so that a forward line
passes through a backward one where they cross.  The whirl of a line is the whirl
(:func:`torsion.rotor.modes.lateral_modes`) that most of its speeds give it (a
``planar`` orbit at rest on anisotropic bearings has none); near a crossing on
anisotropic bearings the two modes mix and veer, and the line follows the mode shape.
(Planar modes at the first speed are followed from their shapes at a speed just above.)
A critical speed is a crossing of a whirl line with the synchronous line
``f = Omega / 2 pi``: a sign change of ``2 pi f(Omega) - Omega`` between two speeds of
the grid, refined by Brent's method on the same line (followed by MAC from the grid
speed below, to 1e-10 relative), so that its accuracy does not depend on the grid; its
whirl is that of the mode at the crossing.  A forward crossing is what unbalance excites; a
backward crossing is excited only by anisotropy (bearings with ``kxx != kyy``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from ..errors import AnalysisError
from .assembly import assemble
from .modes import _circular_pairs, _eig, _whirl
from .parts import LateralRotor

#: Default grid of the lateral Campbell diagram (``torsion campbell --lateral``, the
#: report): speeds and whirl lines.
CAMPBELL_POINTS, LINES = 61, 6
#: Weight of the relative frequency change against the MAC when following the lines.
_NEAR = 0.5


def _modes_at(system, speed: float, nodes):
    """Frequencies (Hz), shape vectors (every node's ``x, y`` and its slopes times the
    rotor's length; one column per mode) and whirl labels of every mode at a speed,
    lowest first."""
    lam, vec = _eig(system, speed)
    vec = _circular_pairs(lam, vec, nodes)
    labels = _whirl(vec, nodes)
    length = max(float(system.node_z[-1] - system.node_z[0]), 1e-300)
    shape = np.vstack([vec[4 * nodes], vec[4 * nodes + 1], length * vec[4 * nodes + 2],
                       length * vec[4 * nodes + 3]])
    return lam.imag / (2 * math.pi), shape, labels


def _mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Modal assurance criterion of the columns of a against those of b."""
    num = np.abs(a.conj().T @ b) ** 2
    return num / np.outer(np.sum(np.abs(a) ** 2, 0), np.sum(np.abs(b) ** 2, 0))


def _track(prev_vec, prev_f, freqs, vecs):
    """The new mode of each line: the assignment of largest total score, the MAC less
    half the relative change of frequency (at most 1)."""
    mac = _mac(prev_vec, vecs)
    near = np.abs(freqs[None, :] - prev_f[:, None]) / np.maximum(prev_f[:, None], 1e-300)
    rows, cols = scipy.optimize.linear_sum_assignment(-(mac - _NEAR * np.minimum(near, 1)))
    out = np.full(prev_f.size, -1)  # -1: no mode left for the line (overdamped)
    out[rows] = cols
    return out


@dataclass
class LateralCampbell:
    """Whirl frequencies of a rotor against speed, with the critical speeds.

    Attributes
    ----------
    speeds : ndarray
        Spin speeds, rad/s.
    modes : list of dict
        ``{"whirl", "frequency_hz"}`` per line (``frequency_hz`` an array over the
        speeds, NaN where the line has no mode: overdamped), lowest first at the lowest
        speed.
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
        Number of whirl lines: the ``count`` lowest modes at the first speed.

    Returns
    -------
    LateralCampbell
    """
    speeds = np.asarray(speeds, dtype=float)
    if (speeds.ndim != 1 or speeds.size < 2 or not np.all(np.isfinite(speeds))
            or np.any(speeds < 0) or np.any(np.diff(speeds) <= 0)):
        raise AnalysisError("the lateral Campbell diagram needs two or more increasing "
                            "speeds >= 0 (rad/s)")
    system = assemble(rotor)
    nodes = np.arange(len(system.node_z))
    f0, v0, w0 = _modes_at(system, float(speeds[0]), nodes)
    n = min(count, f0.size)
    freq = np.full((speeds.size, n), np.nan)
    labels = [[""] * speeds.size for _ in range(n)]
    vecs = [None] * speeds.size  # the lines' vectors at each speed
    freq[0], vecs[0] = f0[:n], v0[:, :n]
    if "planar" in w0[:n]:
        # straight-line orbits (at rest on anisotropic bearings) match a forward and a
        # backward shape alike: follow the shapes from just above the first speed
        _, va, _ = _modes_at(system, float(speeds[0] + 1e-3 * (speeds[1] - speeds[0])),
                             nodes)
        vecs[0] = va[:, :n]
    for j in range(n):
        labels[j][0] = w0[j]
    for i in range(1, speeds.size):
        fr, vv, ww = _modes_at(system, float(speeds[i]), nodes)
        pick = _track(vecs[i - 1], np.nan_to_num(freq[i - 1]), fr, vv)
        ok = pick >= 0
        freq[i] = np.where(ok, fr[np.maximum(pick, 0)], np.nan)
        vecs[i] = np.where(ok, vv[:, np.maximum(pick, 0)], vecs[i - 1])
        for j in range(n):
            labels[j][i] = ww[pick[j]] if ok[j] else ""
    lines = []
    for j in range(n):
        votes = [w for w in labels[j] if w in ("forward", "backward")]
        whirl = max(("backward", "forward"), key=votes.count) if votes else "planar"
        lines.append({"whirl": whirl, "frequency_hz": freq[:, j]})
    order = sorted(range(n), key=lambda j: freq[0, j])
    crit = []
    for pos, j in enumerate(order, 1):
        g = 2 * math.pi * freq[:, j] - speeds
        for i in np.flatnonzero(np.isfinite(g[:-1]) & np.isfinite(g[1:])
                                & (np.sign(g[:-1]) * np.sign(g[1:]) <= 0)):
            if g[i] == 0 and i > 0:
                continue  # counted as the end of the interval before
            s, whirl = _refine(system, nodes, vecs[i][:, j], freq[i, j], speeds[i],
                               speeds[i + 1], g[i], g[i + 1])
            crit.append({"speed_rad_s": s, "whirl": whirl or lines[j]["whirl"],
                         "mode": pos})
    crit.sort(key=lambda c: c["speed_rad_s"])
    return LateralCampbell(speeds, [lines[j] for j in order], crit)


def _refine(system, nodes, vec, f, lo: float, hi: float, glo: float, ghi: float):
    """The crossing with 1x of the line whose mode at ``lo`` is ``vec`` (frequency
    ``f``), and the whirl of its mode there."""
    if glo == 0 or ghi == 0:
        s = float(lo if glo == 0 else hi)
        fr, vv, ww = _modes_at(system, s, nodes)
        k = _track(vec[:, None], np.array([f]), fr, vv)[0]
        return s, ww[k] if k >= 0 and ww[k] != "planar" else ""

    def g(s):
        fr, vv, ww = _modes_at(system, s, nodes)
        k = _track(vec[:, None], np.array([f]), fr, vv)[0]
        if k < 0:
            raise ValueError("no mode")
        g.whirl = ww[k]
        return 2 * math.pi * fr[k] - s

    g.whirl = ""
    try:
        s = float(scipy.optimize.brentq(g, lo, hi, xtol=1e-12 * max(hi, 1.0), rtol=1e-10))
    except ValueError:  # the tracked mode jumped between the grid speeds: interpolate
        s = float(lo - glo * (hi - lo) / (ghi - glo))
    return s, g.whirl if g.whirl in ("forward", "backward") else ""
