"""Cylinder pressure over one cycle: measured cards and a synthetic combustion model.

Crank angle ``theta`` is measured after the firing TDC (engines) or the head-end TDC
(compressors), in rad, and is periodic over the cycle: ``2 pi`` for a two-stroke engine
or a compressor, ``4 pi`` for a four-stroke engine.  Pressures are absolute, Pa.

* :class:`PressureCard` -- a P-theta card (table of angle and pressure), linear
  interpolation, periodic.
* :class:`SyntheticPressure` -- a single-zone model: polytropic compression from the
  inlet pressure at BDC, heat release by a Wiebe function, polytropic expansion to BDC,
  then (four-stroke) exhaust and intake strokes at constant pressure, or (two-stroke)
  blow-down and scavenge at BDC.  With ``V`` the cylinder volume and ``Q`` the heat
  released, a polytropic process with heat addition obeys
  ``d(p V^n) = (n - 1) V^(n - 1) dQ`` (Heywood, *Internal Combustion Engine
  Fundamentals*, 1988, sec. 9.2 with the ratio of specific heats replaced by the
  polytropic exponent), and the Wiebe burn fraction is
  ``x_b = 1 - exp(-a ((theta - theta_s) / dtheta)^(m + 1))`` (Wiebe 1956; Heywood
  eq. 9.23; ``a = 6.908`` burns 99.9 %).  The heat ``Q`` is chosen so that the peak
  pressure or the IMEP (``(1/V_d) oint p dV``) equals the given value; both are affine in
  ``Q``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .kinematics import SliderCrank

ATMOSPHERE = 101325.0
"""Standard atmosphere, Pa."""


def _wrap(theta, period):
    return np.mod(np.asarray(theta, dtype=float), period)


@dataclass(frozen=True)
class PressureCard:
    """A measured or computed pressure-angle card.

    Parameters
    ----------
    angle : tuple of float
        Crank angles after firing TDC, rad, strictly increasing, spanning less than
        one cycle (any start, e.g. -360 to 359 deg or 0 to 719 deg).
    pressure : tuple of float
        Absolute pressures at those angles, Pa.
    period : float
        Cycle length, rad (``2 pi`` or ``4 pi``).
    """

    angle: tuple
    pressure: tuple
    period: float

    def __post_init__(self):
        a = np.asarray(self.angle, dtype=float)
        p = np.asarray(self.pressure, dtype=float)
        if a.ndim != 1 or a.size < 4 or a.size != p.size:
            raise ModelError("a pressure card needs at least 4 (angle, pressure) points of "
                             "equal count")
        if not (np.all(np.isfinite(a)) and np.all(np.isfinite(p))):
            raise ModelError("a pressure card has a non-finite value")
        if np.any(np.diff(a) <= 0):
            i = int(np.flatnonzero(np.diff(a) <= 0)[0])
            raise ModelError(f"card angles must increase; point {i + 2} "
                             f"({np.degrees(a[i + 1]):g} deg) does not")
        if a[-1] - a[0] >= self.period - 1e-12:
            raise ModelError(f"card spans {np.degrees(a[-1] - a[0]):g} deg, more than one "
                             f"cycle ({np.degrees(self.period):g} deg): drop the repeated "
                             "end point")
        if np.any(p < 0):
            raise ModelError("card pressures must be absolute (not negative)")

    def pressure_at(self, theta) -> np.ndarray:
        """Absolute pressure, Pa.

        Parameters
        ----------
        theta : array_like
            Crank angle after firing TDC, rad (periodic over the cycle).

        Returns
        -------
        numpy.ndarray
        """
        a = np.asarray(self.angle, dtype=float)
        p = np.asarray(self.pressure, dtype=float)
        start = a[0]
        aa = np.concatenate([a - start, [self.period]])
        pp = np.concatenate([p, [p[0]]])
        return np.interp(_wrap(np.asarray(theta) - start, self.period), aa, pp)

    def motored(self, crank: SliderCrank, bore: float, compression_ratio: float | None,
                exponent: float = 1.35) -> PressureCard:
        """A motored (misfire) card: polytropic compression/expansion about TDC.

        The pressure at the start of compression (BDC, 180 deg before firing TDC) is
        taken from this card; the exhaust and intake strokes are kept.

        Parameters
        ----------
        crank : SliderCrank
            Kinematics of the cylinder.
        bore : float
            Bore, m.
        compression_ratio : float or None
            Fixes the clearance volume; if None it is estimated from the card's
            compression line between -180 and -60 deg assuming ``exponent``.
        exponent : float, optional
            Polytropic exponent of the motored cycle.

        Returns
        -------
        PressureCard
        """
        th = np.asarray(self.angle, dtype=float)
        p = np.asarray(self.pressure, dtype=float)
        p_bdc = float(self.pressure_at(-np.pi))
        area = np.pi * bore**2 / 4
        vd = area * 2 * crank.crank_radius
        if compression_ratio is None:
            p60 = float(self.pressure_at(-np.pi / 3))
            # V(-60)/V(BDC) = (p_bdc/p60)^(1/n); solve for the clearance volume.
            ratio = (p_bdc / p60) ** (1 / exponent)
            x60 = float(crank.displacement(-np.pi / 3))
            xb = float(crank.displacement(np.pi))
            vc = area * (x60 - ratio * xb) / (ratio - 1.0)
            if not vc > 0:
                raise ModelError("cannot estimate the compression ratio from the card; "
                                 "give 'compression_ratio'")
        else:
            vc = vd / (compression_ratio - 1.0)
        vol = vc + area * crank.displacement(th)
        v_bdc = vc + area * float(crank.displacement(np.pi))
        mot = p_bdc * (v_bdc / vol) ** exponent
        gas_exchange = _gas_exchange_mask(th, self.period)
        mot = np.where(gas_exchange, p, mot)
        return PressureCard(tuple(th), tuple(mot), self.period)


def _gas_exchange_mask(theta, period):
    """True on the exhaust and intake strokes (four-stroke: 180..540 deg after TDC)."""
    if period < 3 * np.pi:
        return np.zeros(np.shape(theta), dtype=bool)
    w = _wrap(theta, period)
    return (w > np.pi) & (w < 3 * np.pi)


@dataclass(frozen=True)
class SyntheticPressure:
    """A single-zone compression / Wiebe combustion / expansion cycle.

    Parameters
    ----------
    crank : SliderCrank
        Kinematics of the cylinder.
    bore : float
        Bore, m.
    compression_ratio : float
        Geometric compression ratio (> 1).
    period : float
        ``2 pi`` (two-stroke) or ``4 pi`` (four-stroke), rad.
    peak_pressure : float, optional
        Target peak (firing) pressure, Pa absolute.  Give this or ``imep``.
    imep : float, optional
        Target indicated mean effective pressure, Pa.
    inlet_pressure : float
        Pressure at the start of compression (BDC) and on the intake stroke
        (charge-air pressure), Pa absolute.
    exhaust_pressure : float or None
        Pressure on the exhaust stroke (four-stroke), Pa; default the inlet pressure.
    compression_exponent, expansion_exponent : float
        Polytropic exponents (typ. 1.35 and 1.30).
    combustion_start : float
        Start of heat release, rad after TDC (negative: before TDC).
    combustion_duration : float
        Burn duration, rad.
    wiebe_a, wiebe_m : float
        Wiebe efficiency and shape parameters.
    fired : bool
        False gives the motored (misfire) cycle.
    """

    crank: SliderCrank
    bore: float
    compression_ratio: float
    period: float
    peak_pressure: float | None = None
    imep: float | None = None
    inlet_pressure: float = ATMOSPHERE
    exhaust_pressure: float | None = None
    compression_exponent: float = 1.35
    expansion_exponent: float = 1.30
    combustion_start: float = np.radians(-10.0)
    combustion_duration: float = np.radians(60.0)
    wiebe_a: float = 6.908
    wiebe_m: float = 2.0
    fired: bool = True

    @classmethod
    def from_rating(cls, crank: SliderCrank, bore: float, compression_ratio: float,
                    period: float, *, rated_power: float, rated_speed: float,
                    cylinders: int = 1, mechanical_efficiency: float = 0.9,
                    **kw) -> SyntheticPressure:
        """The synthetic cycle of an engine whose IMEP follows from its rating.

        The brake mean effective pressure is the work per cycle over the swept volume
        of all cylinders, ``BMEP = P (2 pi n_rev / Omega) / (z V_d)``, and
        ``IMEP = BMEP / eta_m`` (:func:`imep_from_rating`).

        Parameters
        ----------
        crank : SliderCrank
            Kinematics of each cylinder.
        bore : float
            Bore, m.
        compression_ratio : float
            Geometric compression ratio (> 1).
        period : float
            ``2 pi`` (two-stroke) or ``4 pi`` (four-stroke), rad.
        rated_power : float
            Rated (brake) power of the engine, W.
        rated_speed : float
            Engine speed at that power, rad/s.
        cylinders : int, optional
            Number of cylinders sharing the power.
        mechanical_efficiency : float, optional
            ``eta_m`` in (0, 1] (default 0.9).
        **kw
            The other fields of :class:`SyntheticPressure` (``inlet_pressure``,
            ``combustion_start`` ...).

        Returns
        -------
        SyntheticPressure
            With ``imep`` set.
        """
        imep = imep_from_rating(rated_power, rated_speed, crank, bore, period, cylinders,
                                mechanical_efficiency)
        return cls(crank, bore, compression_ratio, period, imep=imep, **kw)

    def __post_init__(self):
        if not self.compression_ratio > 1:
            raise ModelError(f"compression_ratio must exceed 1, got "
                             f"{self.compression_ratio}")
        if self.fired and (self.peak_pressure is None) == (self.imep is None):
            raise ModelError("a synthetic pressure model needs exactly one of "
                             "'peak_pressure' and 'imep'")
        for k in ("compression_exponent", "expansion_exponent"):
            v = getattr(self, k)
            if not 1.0 <= v < 2.0:
                raise ModelError(f"{k} must be between 1 and 2, got {v}")
        if not 0 < self.combustion_duration < np.pi:
            raise ModelError("combustion_duration must be between 0 and 180 deg")
        if not -np.pi / 2 < self.combustion_start < np.pi / 2:
            raise ModelError("combustion_start must be within 90 deg of TDC")
        if not self.inlet_pressure > 0:
            raise ModelError("inlet_pressure must be positive")

    @property
    def area(self) -> float:
        """Piston area, m^2."""
        return np.pi * self.bore**2 / 4

    @property
    def swept_volume(self) -> float:
        """Swept volume ``A (x(BDC) - x(TDC))``, m^3."""
        return self.area * float(self.crank.displacement(np.pi))

    def volume(self, theta) -> np.ndarray:
        """Cylinder volume, m^3.

        Parameters
        ----------
        theta : array_like
            Crank angle after TDC, rad.

        Returns
        -------
        numpy.ndarray
        """
        vc = self.swept_volume / (self.compression_ratio - 1.0)
        return vc + self.area * self.crank.displacement(theta)

    def _parts(self, theta):
        """Motored pressure and pressure per joule of heat on ``theta``."""
        th = np.asarray(theta, dtype=float)
        # closed part of the cycle: from -pi (BDC) to +pi (BDC)
        w = _wrap(th + np.pi, self.period) - np.pi
        nc, ne = self.compression_exponent, self.expansion_exponent
        v_bdc = float(self.volume(np.pi))
        p0 = self.inlet_pressure
        ts, dt = self.combustion_start, self.combustion_duration
        v = self.volume(w)
        comp = p0 * (v_bdc / v) ** nc
        vs = float(self.volume(ts))
        ps = p0 * (v_bdc / vs) ** nc
        # Heat-release integral I(theta) = int_ts^theta V^(ne-1) dx_b on a fine grid.
        g = np.linspace(ts, np.pi, 4001)
        z = np.clip((g - ts) / dt, 0, None)
        xb = 1.0 - np.exp(-self.wiebe_a * z ** (self.wiebe_m + 1))
        f = self.volume(g) ** (ne - 1.0)
        I = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(xb))])
        after = w >= ts
        p_mot = np.where(after, ps * (vs / v) ** ne, comp)
        per_q = np.where(after, (ne - 1.0) * np.interp(w, g, I) / v**ne, 0.0)
        closed = np.abs(w) <= np.pi
        open_p = self._open_pressure(th)
        p_mot = np.where(closed, p_mot, open_p)
        per_q = np.where(closed, per_q, 0.0)
        return p_mot, per_q

    def _open_pressure(self, theta):
        if self.period < 3 * np.pi:
            return np.full(np.shape(theta), self.inlet_pressure)
        w = _wrap(theta, self.period)
        pe = self.inlet_pressure if self.exhaust_pressure is None else self.exhaust_pressure
        return np.where(w < 2 * np.pi, pe, self.inlet_pressure)

    def heat(self) -> float:
        """Heat released per cycle that meets the target, J (0 when not fired)."""
        if not self.fired:
            return 0.0
        th = np.linspace(-np.pi, np.pi, 7201)
        p_mot, per_q = self._parts(th)
        if self.peak_pressure is not None:
            if self.peak_pressure <= p_mot.max():
                raise ModelError(f"peak_pressure {self.peak_pressure / 1e5:g} bar is below "
                                 f"the motored peak {p_mot.max() / 1e5:g} bar")
            from scipy.optimize import brentq

            # max(p_mot + Q per_q) rises monotonically with Q (per_q >= 0)
            def excess(q):
                return float(np.max(p_mot + q * per_q)) - self.peak_pressure

            hi = (self.peak_pressure - p_mot.max()) / per_q.max()
            while excess(hi) < 0:
                hi *= 2.0
            return float(brentq(excess, 0.0, hi, xtol=1e-12 * hi, rtol=1e-14))
        vol = self.volume(th)
        w_mot = np.trapezoid(p_mot, vol)
        w_q = np.trapezoid(per_q, vol)
        pumping = 0.0
        if self.period > 3 * np.pi:
            pe = self.inlet_pressure if self.exhaust_pressure is None else \
                self.exhaust_pressure
            pumping = (self.inlet_pressure - pe) * self.swept_volume
        q = (self.imep * self.swept_volume - w_mot - pumping) / w_q
        if q <= 0:
            raise ModelError(f"imep {self.imep / 1e5:g} bar is not reachable by heat "
                             "release from this compression")
        return float(q)

    def pressure_at(self, theta) -> np.ndarray:
        """Absolute pressure, Pa.

        Parameters
        ----------
        theta : array_like
            Crank angle after firing TDC, rad (periodic over the cycle).

        Returns
        -------
        numpy.ndarray
        """
        p_mot, per_q = self._parts(theta)
        return p_mot + self.heat() * per_q

    def motored(self, *args, **kw) -> SyntheticPressure:
        """The same cylinder without combustion (misfire).

        Parameters
        ----------
        *args, **kw
            Ignored (the signature matches :meth:`PressureCard.motored`).

        Returns
        -------
        SyntheticPressure
        """
        from dataclasses import replace

        return replace(self, fired=False)


def imep_of(pressure_at, crank: SliderCrank, bore: float, period: float,
            samples: int = 14400) -> float:
    """Indicated mean effective pressure ``(1/V_d) oint p dV`` of a cycle, Pa.

    Parameters
    ----------
    pressure_at : callable
        Absolute pressure (Pa) at crank angle (rad after firing TDC).
    crank : SliderCrank
        Kinematics.
    bore : float
        Bore, m.
    period : float
        Cycle length, rad.
    samples : int, optional
        Quadrature points.

    Returns
    -------
    float
        IMEP, Pa.
    """
    th = np.linspace(-np.pi, period - np.pi, samples + 1)
    area = np.pi * bore**2 / 4
    x = crank.displacement(th)
    p = pressure_at(th)
    vd = area * float(crank.displacement(np.pi))
    return float(np.trapezoid(p, area * x) / vd)


def imep_from_rating(rated_power: float, rated_speed: float, crank: SliderCrank,
                     bore: float, period: float, cylinders: int = 1,
                     mechanical_efficiency: float = 0.9) -> float:
    """The IMEP that delivers a rated power: ``BMEP / eta_m``, Pa.

    ``BMEP = P * (2 pi n_rev / Omega) / (z V_d)``: the work per cycle (power times the
    time of one cycle of ``n_rev`` revolutions) over the swept volume of the ``z``
    cylinders.

    Parameters
    ----------
    rated_power : float
        Brake power, W (> 0).
    rated_speed : float
        Engine speed, rad/s (> 0).
    crank : SliderCrank
        Kinematics of each cylinder.
    bore : float
        Bore, m.
    period : float
        Cycle length, rad (``2 pi`` or ``4 pi``).
    cylinders : int, optional
        Number of cylinders.
    mechanical_efficiency : float, optional
        ``eta_m`` in (0, 1].

    Returns
    -------
    float
        IMEP, Pa.

    Examples
    --------
    One cylinder of 1 litre, four-stroke, 10 kW at 3000 rpm, ``eta_m = 1``: the work of
    a cycle (2 revolutions, 0.04 s) is 400 J, so the mean pressure is 4 bar.

    >>> import math
    >>> crank = SliderCrank(0.05, 0.2)
    >>> bore = math.sqrt(1e-3 / 0.1 * 4 / math.pi)
    >>> round(imep_from_rating(10e3, 100 * math.pi, crank, bore, 4 * math.pi,
    ...                        mechanical_efficiency=1.0) / 1e5, 9)
    4.0
    """
    from ._common import invalid

    if not rated_power > 0:
        raise invalid("rated_power", f"rated_power must be positive, got {rated_power}")
    if not rated_speed > 0:
        raise invalid("rated_speed", f"rated_speed must be positive, got {rated_speed}")
    if not 0 < mechanical_efficiency <= 1:
        raise invalid("mechanical_efficiency", f"must be a fraction <= 1, got "
                      f"{mechanical_efficiency:g}")
    revs = period / (2 * np.pi)
    vd = np.pi * bore**2 / 4 * float(crank.displacement(np.pi))
    return float(rated_power / rated_speed * 2 * np.pi * revs / (vd * cylinders)
                 / mechanical_efficiency)
