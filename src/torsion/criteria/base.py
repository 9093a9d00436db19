"""Verdicts and the common machinery of acceptance criteria.

Every criterion turns arrays of a forced response (amplitudes per speed, per order, and
synthesised over all orders) into one or more :class:`Verdict` rows: what was checked
(``item``), against what (``criterion``, ``limit`` with ``unit``), the worst value and
the speed where it occurs, the margin and whether it passes.  Values are SI (rad, Pa,
N*m, W); display units are chosen by the report.

"Worst" is the point of highest *utilisation* ``value / limit``: for a constant limit
that is the largest value; for a limit that varies with speed (IACS UR M68, Goodman
with a speed-dependent mean torque) it is where the value comes closest to, or goes
furthest beyond, its limit.  ``margin_percent = 100 * (1 - worst / limit)`` at that
point: positive passes, negative fails.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..analysis.synthesis import extremes

#: SI unit of each quantity a criterion can check.
UNITS = {"angle": "rad", "stress": "Pa", "torque": "N*m", "power": "W", "ratio": "",
         "margin": "%"}


@dataclass(frozen=True)
class Series:
    """A checked curve over speed, for plotting (not exported to JSON).

    Attributes
    ----------
    label : str
        What the curve is.
    speeds_rpm : numpy.ndarray
        Speeds of the reference shaft, rpm.
    value : numpy.ndarray
        The checked value at each speed (SI).
    limit : numpy.ndarray
        The limit at each speed (SI); NaN where it does not apply.
    """

    label: str
    speeds_rpm: np.ndarray
    value: np.ndarray
    limit: np.ndarray


@dataclass(frozen=True)
class Verdict:
    """One row of the verdict table.

    Attributes
    ----------
    item : str
        The station, element, coupling or gear checked.
    criterion : str
        What it is checked against, with the source (e.g. ``"DEMA combined"``).
    limit : float
        The limit at the worst point, in ``unit`` (SI).
    worst : float
        The worst value, in ``unit`` (SI); NaN when nothing was assessed.
    unit : str
        SI unit of ``limit`` and ``worst`` (``"rad"``, ``"Pa"``, ``"N*m"``, ``"W"``; ``"%"``
        for separation margins, ``"rpm"`` for barred-range positions).
    speed_rpm : float or None
        Speed of the reference shaft where the worst value occurs, rpm.
    passed : bool
        True if the criterion is met.
    margin_percent : float
        ``100 * (1 - worst / limit)``.
    extras : dict
        Criterion-specific details (order of the worst value, barred speed ranges ...),
        JSON-ready.
    series : tuple of Series
        Curves for plots.
    """

    item: str
    criterion: str
    limit: float
    worst: float
    unit: str
    speed_rpm: float | None
    passed: bool
    margin_percent: float
    extras: dict = field(default_factory=dict)
    series: tuple = field(default=(), compare=False, repr=False)

    def plot(self, ax=None):
        """Plot the checked curve against its limit (see torsion.plot.criteria).

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plot.criteria import plot_verdict

        return plot_verdict(self, ax=ax)

    def to_dict(self) -> dict:
        """JSON-ready dict with keys item, criterion, limit, worst, unit, speed_rpm,
        pass, margin_percent and the extras."""
        d = {"item": self.item, "criterion": self.criterion, "limit": _num(self.limit),
             "worst": _num(self.worst), "unit": self.unit,
             "speed_rpm": _num(self.speed_rpm), "pass": bool(self.passed),
             "margin_percent": _num(self.margin_percent)}
        for k, v in self.extras.items():
            d.setdefault(k, v)
        return d


def _num(x):
    if x is None:
        return None
    x = float(x)
    return x if np.isfinite(x) else None


@dataclass(frozen=True)
class Verdicts:
    """The verdict table of an assessment.

    Attributes
    ----------
    model : str
        Model name.
    rows : tuple of Verdict
        One row per check.
    """

    model: str
    rows: tuple = ()

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    def __getitem__(self, i):
        return self.rows[i]

    @property
    def passed(self) -> bool:
        """True if every row passes (and there is at least one)."""
        return bool(self.rows) and all(r.passed for r in self.rows)

    @property
    def failed(self) -> list[Verdict]:
        """Rows that fail."""
        return [r for r in self.rows if not r.passed]

    def worst(self, count: int = 5) -> list[Verdict]:
        """The rows nearest to or furthest beyond their limits, worst first.

        Parameters
        ----------
        count : int, optional
            How many rows (default 5).

        Returns
        -------
        list of Verdict
            Failing rows first (rows that could not be assessed among them), then by
            increasing ``margin_percent``.
        """
        def key(r):
            m = r.margin_percent
            return (bool(r.passed), -np.inf if not np.isfinite(m) else m)

        return sorted(self.rows, key=key)[:count]

    def summary(self) -> str:
        """One line: ``"PASS: all 7 checks pass"`` or ``"FAIL: 2 of 7 checks fail"``."""
        if not self.rows:
            return "NO CHECKS: nothing was assessed"
        n = len(self.failed)
        if n == 0:
            return f"PASS: all {len(self.rows)} checks pass"
        return f"FAIL: {n} of {len(self.rows)} checks fail"

    def to_dict(self) -> list[dict]:
        """The rows as a list of JSON-ready dicts (see :meth:`Verdict.to_dict`)."""
        return [r.to_dict() for r in self.rows]

    def table(self) -> list[list]:
        """Rows as lists: item, criterion, limit, worst, unit, speed rpm, margin %, pass."""
        return [[r.item, r.criterion, r.limit, r.worst, r.unit, r.speed_rpm,
                 r.margin_percent, "pass" if r.passed else "FAIL"] for r in self.rows]

    def to_text(self) -> str:
        """A plain-text verdict table (SI values)."""
        head = (f"{'item':<16} {'criterion':<34} {'limit':>11} {'worst':>11} {'unit':<5} "
                f"{'rpm':>8} {'margin%':>8}  verdict")
        lines = [head]
        for r in self.rows:
            rpm = "-" if r.speed_rpm is None else f"{r.speed_rpm:.0f}"
            lines.append(f"{r.item:<16} {r.criterion:<34} {r.limit:>11.4g} {r.worst:>11.4g} "
                         f"{r.unit:<5} {rpm:>8} {r.margin_percent:>8.1f}  "
                         f"{'pass' if r.passed else 'FAIL'}")
        return "\n".join(lines)

    def plot(self, index: int = 0, ax=None):
        """Plot the curves of row ``index`` against its limit (see torsion.plot.criteria).

        Parameters
        ----------
        index : int, optional
            Row number (default 0).
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plot.criteria import plot_verdict

        return plot_verdict(self.rows[index], ax=ax)


# ------------------------------------------------------------------ array helpers
def worst_point(speeds_rpm, value, limit, mask=None) -> tuple[int | None, float]:
    """Index of the speed with the highest utilisation ``value / limit``.

    Parameters
    ----------
    speeds_rpm : array_like, shape (n_s,)
        Speeds, rpm (only for the length).
    value : array_like, shape (n_s,)
        Checked value at each speed (>= 0), SI.
    limit : float or array_like, shape (n_s,)
        Limit at each speed (> 0), SI; NaN where it does not apply.
    mask : array_like of bool, optional
        Speeds to consider (default all).

    Returns
    -------
    index : int or None
        Index of the worst speed; None if no speed is assessed.
    utilisation : float
        ``value / limit`` there (NaN if none).
    """
    n = len(np.asarray(speeds_rpm))
    v = np.asarray(value, dtype=float).reshape(n)
    lim = np.broadcast_to(np.asarray(limit, dtype=float), (n,))
    ok = np.isfinite(v) & np.isfinite(lim) & (lim > 0)
    if mask is not None:
        ok &= np.asarray(mask, dtype=bool)
    if not ok.any():
        return None, float("nan")
    u = np.full(n, -np.inf)
    u[ok] = v[ok] / lim[ok]
    i = int(np.argmax(u))
    return i, float(u[i])


def verdict_from_curve(item: str, criterion: str, unit: str, speeds_rpm, value, limit,
                       mask=None, extras=None, series_label=None) -> Verdict:
    """Build a Verdict from a checked curve and its limit (see :func:`worst_point`).

    Parameters
    ----------
    item, criterion, unit : str
        Row labels; ``unit`` is the SI unit of value and limit.
    speeds_rpm : array_like, shape (n_s,)
        Speeds, rpm.
    value : array_like, shape (n_s,)
        Checked value, SI.
    limit : float or array_like, shape (n_s,)
        Limit, SI.
    mask : array_like of bool, optional
        Speeds where the criterion applies.
    extras : dict, optional
        Extra JSON fields.
    series_label : str, optional
        Label of the plotted curve (default ``criterion``).

    Returns
    -------
    Verdict
        If no speed can be assessed the row fails with extra ``assessed = False``.
    """
    speeds = np.asarray(speeds_rpm, dtype=float)
    v = np.asarray(value, dtype=float)
    lim = np.broadcast_to(np.asarray(limit, dtype=float), speeds.shape).copy()
    if mask is not None:
        lim[~np.asarray(mask, dtype=bool)] = np.nan
    i, u = worst_point(speeds, v, lim)
    series = (Series(series_label or criterion, speeds, v, lim),)
    if i is None:
        finite = lim[np.isfinite(lim)]
        # nothing assessed (the limit's range misses the analysed speeds, or every value
        # is undefined): not shown to pass, so it does not pass
        return Verdict(item, criterion, float(finite[0]) if finite.size else float("nan"),
                       float("nan"), unit, None, False, float("nan"),
                       dict(extras or {}, assessed=False), series)
    return Verdict(item, criterion, float(lim[i]), float(v[i]), unit, float(speeds[i]),
                   bool(u <= 1.0), 100.0 * (1.0 - u), dict(extras or {}), series)


def exceedance_intervals(speeds, value, limit) -> list[tuple[float, float]]:
    """Speed intervals where ``value > limit``, with linearly interpolated ends.

    Parameters
    ----------
    speeds : array_like, shape (n_s,)
        Increasing speeds (any unit; the intervals come back in it).
    value : array_like, shape (n_s,)
        The checked curve.
    limit : float or array_like, shape (n_s,)
        The limit curve; NaN where it does not apply (such speeds end an interval).

    Returns
    -------
    list of (float, float)
        ``(lower, upper)`` of each interval.  An end inside the grid is where
        ``value - limit`` crosses zero by linear interpolation between the grid points
        either side; an interval open at the end of the grid ends at that grid speed.

    Examples
    --------
    >>> exceedance_intervals([0, 1, 2, 3, 4], [0, 2, 2, 0, 0], 1.0)
    [(0.5, 2.5)]
    """
    s = np.asarray(speeds, dtype=float)
    v = np.asarray(value, dtype=float)
    lim = np.broadcast_to(np.asarray(limit, dtype=float), s.shape)
    g = v - lim
    valid = np.isfinite(g)
    over = valid & (g > 0)
    out = []
    i, n = 0, len(s)
    while i < n:
        if not over[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and over[j + 1]:
            j += 1
        lo = s[i]
        if i > 0 and valid[i - 1]:
            lo = s[i - 1] + (s[i] - s[i - 1]) * (-g[i - 1]) / (g[i] - g[i - 1])
        hi = s[j]
        if j + 1 < n and valid[j + 1]:
            hi = s[j] + (s[j + 1] - s[j]) * g[j] / (g[j] - g[j + 1])
        out.append((float(lo), float(hi)))
        i = j + 1
    return out


def synthesised_amplitude(complex_amp, orders, samples: int | None = None) -> np.ndarray:
    """Half the peak-to-peak of the waveform summed over orders, with phases.

    Parameters
    ----------
    complex_amp : array_like, complex, shape (n_s, n_o, ...)
        Complex amplitude of each order: the waveform is
        ``x(phi) = Re(sum_k a_k exp(1j * orders[k] * phi))`` with ``phi`` the angle of
        the reference shaft.
    orders : array_like, shape (n_o,)
        Orders of the reference speed (any rational orders; see Notes).
    samples : int, optional
        Samples over the cycle for the first search (default: 16 per period of the
        highest order, at least 360).

    Returns
    -------
    numpy.ndarray, shape (n_s, ...)
        ``(max - min) / 2`` of the waveform over one cycle.

    Notes
    -----
    The same routine as the response's own synthesis,
    :func:`torsion.analysis.synthesis.extremes`: the cycle is the exact common period of
    the orders (rationalised to a relative 1e-9), the waveform is sampled over it and
    the extreme samples are polished by Newton steps, so the extremes are exact to
    round-off.  Orders without a common period short enough to sample give the upper
    bound ``sum_k |a_k|``.
    """
    a = np.asarray(complex_amp, dtype=complex)
    at = np.moveaxis(a, 1, -1)  # (n_s, ..., n_o)
    return extremes(at, np.asarray(orders, dtype=float), samples).amplitude


def speed_mask(speeds_rpm, window) -> np.ndarray:
    """Boolean mask of speeds inside a window.

    Parameters
    ----------
    speeds_rpm : array_like, shape (n_s,)
        Speeds, rpm.
    window : (float, float) or None
        ``(low, high)`` rpm, inclusive (to a relative 1e-9); None: every speed.

    Returns
    -------
    numpy.ndarray of bool, shape (n_s,)
        A window inside the analysed speeds that holds no grid speed (a constant-speed
        range ``lo == hi`` between two grid points) selects the two grid speeds that
        bracket it, so it is judged by its neighbours rather than not at all.
    """
    s = np.asarray(speeds_rpm, dtype=float)
    if window is None:
        return np.ones(s.shape, dtype=bool)
    lo, hi = window
    m = (s >= lo - 1e-9 * max(1.0, abs(lo))) & (s <= hi + 1e-9 * max(1.0, abs(hi)))
    if not m.any() and s.size and s.min() < lo and hi < s.max():
        m |= (s == s[s < lo].max()) | (s == s[s > hi].min())
    return m
