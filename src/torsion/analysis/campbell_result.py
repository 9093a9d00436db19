"""The result of the Campbell analysis: :class:`CampbellResult` with its
:class:`Crossing` and :class:`Margin` entries and their JSON form.  Computed by
:func:`torsion.analysis.campbell.campbell`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np

from ..units import RPM

#: Orders whose largest station amplitude is below this fraction of the largest one
#: are not shown (default order selection from the model's sources).
ORDER_THRESHOLD = 0.01

#: Relative strength below which a crossing is not significant.
SIGNIFICANCE = 0.02

#: A crossing whose modal excitation is below this fraction of the largest source
#: harmonic (any order, any station, at its speed) is numerically zero: never
#: significant.
EXCITATION_FLOOR = 1e-9

#: Elements whose largest resonant torque over the reference set, referred to the
#: reference shaft (times their speed ratio), is below this fraction of the largest
#: element's are not used to judge significance: no crossing loads them, so their
#: ratios would be round-off over round-off.
ELEMENT_FLOOR = 1e-3


@dataclass(frozen=True)
class Crossing:
    """A critical speed: mode ``mode`` crossed by order ``order``.

    Attributes
    ----------
    order : float
        Order of the reference speed.
    mode : int
        Elastic mode number (1-based).
    speed : float
        Critical speed of the reference shaft, rad/s.
    frequency : float
        Natural frequency there, rad/s.
    in_operating_range : bool
        True if ``speed`` lies in the operating range.
    strength : float or None
        ``|sum_s T_s phi_s|`` with ``max |phi| = 1``, N*m (None without sources).
    relative_strength : float or None
        Largest, over the elements, of the crossing's resonant torque in an element
        over that element's largest in the train's crossings from standstill to the
        top of the margin band (see the module notes); may exceed 1 for a crossing
        above that band.
    significant : bool
        ``relative_strength >= significance`` and the excitation above
        :data:`EXCITATION_FLOOR` (always True without sources).
    in_sweep : bool
        False for a crossing outside the sweep but inside the margin band.
    torque : float or None
        Resonant vibratory torque per unit dynamic magnifier (the largest elastic
        torque of the single-mode response with ``Q = 1``), N*m; multiply by the
        mode's ``Q = 1 / (2 zeta)`` for the resonant estimate (None without sources).
    element : str or None
        The element that sets ``relative_strength``: where the crossing's resonant
        torque is the largest fraction of that element's own reference (None without
        sources).
    """

    order: float
    mode: int
    speed: float
    frequency: float
    in_operating_range: bool
    strength: float | None = None
    relative_strength: float | None = None
    significant: bool = True
    in_sweep: bool = True
    torque: float | None = None
    element: str | None = None

    def to_dict(self) -> dict:
        """JSON-ready dict (rpm and Hz)."""
        return {"order": float(self.order), "mode": int(self.mode),
                "speed_rpm": float(self.speed / RPM),
                "frequency_hz": float(self.frequency / (2 * np.pi)),
                "in_operating_range": bool(self.in_operating_range),
                "strength_n_m": None if self.strength is None else float(self.strength),
                "relative_strength": None if self.relative_strength is None
                else float(self.relative_strength),
                "significant": bool(self.significant), "in_sweep": bool(self.in_sweep),
                "resonant_torque_n_m_per_q": None if self.torque is None
                else float(self.torque), "element": self.element}


@dataclass(frozen=True)
class Margin:
    """Separation of one critical speed from the operating range.

    Attributes
    ----------
    mode : int
        Elastic mode number (1-based).
    order : float
        Order of the reference speed.
    critical_speed : float
        rad/s.
    margin_percent : float
        Separation, percent of the nearer range edge (0 inside the range).
    side : str
        ``"below"``, ``"above"`` or ``"inside"``.
    required_percent : float
        The criterion, percent.
    passed : bool
        ``margin_percent >= required_percent``.
    significant : bool
        As in :class:`Crossing`.
    relative_strength : float or None
        As in :class:`Crossing`.
    """

    mode: int
    order: float
    critical_speed: float
    margin_percent: float
    side: str
    required_percent: float
    passed: bool
    significant: bool = True
    relative_strength: float | None = None

    def to_dict(self) -> dict:
        """JSON-ready dict."""
        return {"mode": int(self.mode), "order": float(self.order),
                "critical_speed_rpm": float(self.critical_speed / RPM),
                "margin_percent": float(self.margin_percent), "side": self.side,
                "required_percent": float(self.required_percent),
                "pass": bool(self.passed), "significant": bool(self.significant),
                "relative_strength": None if self.relative_strength is None
                else float(self.relative_strength)}


@dataclass(frozen=True, eq=False)
class CampbellResult:
    """A Campbell diagram with its critical speeds and margins.

    Attributes
    ----------
    model : str
        Model name.
    reference : str
        Reference station (whose speed is "the speed").
    speeds : numpy.ndarray
        Sweep grid, rad/s.
    frequencies : numpy.ndarray, shape (n_speeds, n_modes)
        Natural frequencies on the grid, rad/s.
    orders : numpy.ndarray
        Orders shown, of the reference speed.
    crossings : tuple of Crossing
        Every crossing within the sweep or the margin band, by speed.
    margins : tuple of Margin
        One per crossing (empty without an operating range).
    operating_range : tuple of float or None
        rad/s.
    required_margin : float
        Percent.
    order_strength : dict
        ``order -> largest station amplitude`` at the top of the range, N*m (empty
        without sources).
    lines : tuple
        Other excitation frequency lines ``(label, frequency array on the grid rad/s)``
        (e.g. a synchronous-motor start-up), with their crossings in
        ``line_crossings``.
    line_crossings : tuple of dict
        ``{"source", "mode", "speed_rpm", "frequency_hz"}``.
    significance : dict
        ``threshold``, ``excitation_floor``, ``element_floor``, ``interval_rpm`` (the
        speeds whose crossings set the references), ``reference`` (``mode``,
        ``order``, ``speed_rpm``, ``resonant_torque_n_m_per_q`` and ``element`` of the
        crossing with the largest torque in any element, or None) and
        ``element_references`` (for each element named by a crossing: ``mode``,
        ``order``, ``speed_rpm`` of the crossing that loads it most, and that torque
        ``resonant_torque_n_m_per_q``).
    order_matching : tuple of dict
        For typed orders of a model with sources: ``{"typed", "order",
        "nearest_source_order"}``, ``order`` None when no source order is within
        0.1 %.
    """

    model: str
    reference: str
    speeds: np.ndarray
    frequencies: np.ndarray
    orders: np.ndarray
    crossings: tuple
    margins: tuple
    operating_range: tuple | None
    required_margin: float
    order_strength: dict = field(default_factory=dict)
    lines: tuple = ()
    line_crossings: tuple = ()
    significance: dict = field(default_factory=dict)
    order_matching: tuple = ()

    @property
    def passed(self) -> bool | None:
        """All significant margins pass (None without an operating range)."""
        if self.operating_range is None:
            return None
        return all(m.passed for m in self.margins if m.significant)

    def to_dict(self) -> dict:
        """JSON-ready dict: ``crossings``, ``margins`` and the settings, in rpm/Hz."""
        rng = None if self.operating_range is None else [
            float(x / RPM) for x in self.operating_range]
        f0 = self.frequencies[0] if len(self.frequencies) else np.zeros(0)
        return {
            "model": self.model, "reference": self.reference,
            "sweep_rpm": [float(self.speeds[0] / RPM), float(self.speeds[-1] / RPM)],
            "range_rpm": rng, "required_margin_percent": float(self.required_margin),
            "orders": [float(o) for o in self.orders],
            "modes": [{"mode": i + 1, "frequency_hz": float(f / (2 * np.pi))}
                      for i, f in enumerate(f0)],
            "crossings": [c.to_dict() for c in self.crossings],
            "margins": [m.to_dict() for m in self.margins],
            "pass": self.passed,
            "line_crossings": list(self.line_crossings),
            "significance": dict(self.significance),
            "order_matching": list(self.order_matching),
        }

    def to_json(self, **kw) -> str:
        """:meth:`to_dict` as JSON text.

        Parameters
        ----------
        **kw
            Passed to :func:`json.dumps`.

        Returns
        -------
        str
        """
        return json.dumps(self.to_dict(), **kw)

    def plot(self, ax=None, **kw):
        """Draw the diagram; see :func:`torsion.plot.campbell.plot_campbell`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.
        **kw
            Passed on to :func:`~torsion.plot.campbell.plot_campbell`.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plot.campbell import plot_campbell

        return plot_campbell(self, ax=ax, **kw)
