"""Firing of a reciprocating engine and its pressure-to-torque table.

:func:`firing_angles` (firing order, V banks) and :func:`cycle_length` give each
cylinder's firing TDC over the working cycle; :class:`TangentialEffort` is a
tangential-effort table (the torque per unit piston area and throw radius as orders).
Used by :class:`torsion.excitation.engine.EngineSource`; moved from
:mod:`torsion.excitation.engine`, which re-exports them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from . import _common
from .fourier import HarmonicSeries


def firing_angles(firing_order, cycle: int, crank_angles_rad=None, bank=None,
                  bank_angle: float = 0.0) -> tuple[float, ...]:
    """Firing angles (rad of the engine shaft) of cylinders 1..n.

    Parameters
    ----------
    firing_order : sequence of int
        Cylinder numbers (1-based) in firing sequence; each exactly once.
    cycle : int
        2 or 4 (strokes).
    crank_angles_rad : sequence of float, optional
        Angle of each cylinder's crank throw (rad, in the direction of rotation,
        cylinder 1 first).  Without it the firing intervals are even
        (``cycle_angle / n``).
    bank : sequence of str, optional
        Bank of each cylinder (``"A"``/``"B"``) for a V engine.
    bank_angle : float, optional
        V angle, rad: a bank-B cylinder reaches TDC ``bank_angle`` after its throw
        passes bank A's cylinder axis.

    Returns
    -------
    tuple of float
        Firing angle of each cylinder (cylinder 1 first), rad, in
        ``[phi_first, phi_first + cycle angle)``.

    Notes
    -----
    With throw angles, cylinder ``j`` is at a TDC at ``gamma_j + delta_j`` (mod
    360 deg, ``delta_j`` the bank offset).  Walking the firing order, each cylinder
    fires at its first TDC after the previous firing; the sequence must close within
    one cycle, else the firing order does not fit the crank.
    """
    order = [int(c) for c in firing_order]
    n = len(order)
    if sorted(order) != list(range(1, n + 1)):
        raise ModelError(f"firing order {order} must name cylinders 1..{n} once each")
    cyc = 2 * np.pi * (cycle // 2)
    out = np.zeros(n)
    if crank_angles_rad is None:
        for k, c in enumerate(order):
            out[c - 1] = k * cyc / n
        return tuple(float(x) for x in out)
    g = np.asarray(crank_angles_rad, dtype=float)
    if g.size != n:
        raise ModelError(f"crank_angles has {g.size} values for {n} cylinders")
    delta = np.zeros(n)
    if bank is not None:
        if len(bank) != n:
            raise ModelError(f"bank has {len(bank)} values for {n} cylinders")
        for j, b in enumerate(bank):
            if b not in ("A", "B"):
                raise ModelError(f"bank of cylinder {j + 1} must be 'A' or 'B', got {b!r}")
            delta[j] = bank_angle if b == "B" else 0.0
    tdc = np.mod(g + delta, 2 * np.pi)
    first = order[0] - 1
    prev = tdc[first]
    out[first] = prev
    for c in order[1:]:
        t = tdc[c - 1]
        k = np.ceil((prev - t) / (2 * np.pi) + 1e-9)
        phi = t + 2 * np.pi * k
        if phi <= prev + 1e-9:
            phi += 2 * np.pi
        out[c - 1] = phi
        prev = phi
    if prev - out[first] >= cyc - 1e-9:
        raise ModelError(f"firing order {order} does not fit the crank angles within one "
                         f"{cycle}-stroke cycle")
    return tuple(float(x) for x in out)


def cycle_length(cycle: int) -> float:
    """The length of an engine's working cycle, rad of the crankshaft.

    Parameters
    ----------
    cycle : int
        2 (two-stroke) or 4 (four-stroke).

    Returns
    -------
    float
        ``2 pi`` or ``4 pi``.
    """
    if cycle not in (2, 4):
        raise _common.invalid("cycle", f"expected 2 (two-stroke) or 4 (four-stroke), got "
                              f"{cycle}")
    return 2 * np.pi * (cycle // 2)


@dataclass(frozen=True)
class TangentialEffort:
    """Gas torque given as a table of tangential-pressure harmonics per order.

    Parameters
    ----------
    orders : tuple of float
        Orders of the engine speed.
    coefficients : tuple of float
        Tangential pressure amplitude of each order, Pa (torque = coefficient x piston
        area x crank radius), as class societies tabulate for one cylinder firing at
        0 deg.
    phases : tuple of float
        Cosine phase of each order, rad (default 0).
    mean : float
        Mean tangential pressure, Pa (``IMEP / pi`` two-stroke, ``IMEP / (2 pi)``
        four-stroke).
    imep : float or None
        The IMEP the table is for, Pa, when it was given (:meth:`from_table`); kept so
        that a saved model gives the same ``mean`` back.
    """

    orders: tuple
    coefficients: tuple
    phases: tuple = ()
    mean: float = 0.0
    imep: float | None = None

    @classmethod
    def from_table(cls, orders, coefficients, cycle: int, *, imep: float | None = None,
                   imep_points=None, relative: bool = False,
                   phases=()) -> TangentialEffort:
        """A tangential-effort table as class rules print it.

        Parameters
        ----------
        orders : sequence of float
            Orders of the engine speed (> 0).
        coefficients : sequence
            One entry per order: a tangential pressure (Pa) or, with ``relative``, a
            fraction of the mean tangential pressure; with ``imep_points``, a sequence
            of such values, one per IMEP point, interpolated linearly at ``imep``.
        cycle : int
            2 or 4 (strokes): the mean tangential pressure is ``imep / pi``
            (two-stroke) or ``imep / (2 pi)`` (four-stroke).
        imep : float, optional
            The engine's IMEP, Pa.
        imep_points : sequence of float, optional
            The IMEPs of the table's columns, Pa (no extrapolation beyond them).
        relative : bool, optional
            True when the coefficients are fractions of the mean tangential pressure.
        phases : sequence of float, optional
            Cosine phase of each order, rad.

        Returns
        -------
        TangentialEffort
            Coefficients in Pa; ``mean`` from ``imep`` (0 without it).
        """
        orders = tuple(float(o) for o in orders)
        if len(coefficients) != len(orders):
            raise _common.invalid("coefficients", f"expected one entry per order "
                                  f"({len(orders)}), got {len(coefficients)}")
        ptm = None
        if imep is not None:
            ptm = imep / np.pi if cycle == 2 else imep / (2 * np.pi)
        coeffs = []
        if imep_points is not None:
            pts = np.asarray(imep_points, float)
            if imep is None:
                raise _common.invalid("imep_points", "needs 'imep' to interpolate between "
                                      "'imep_points'")
            if not pts.min() <= imep <= pts.max():
                raise _common.invalid("imep", f"imep {imep / 1e5:g} bar is outside "
                                      "imep_points; torsion does not extrapolate")
            o = np.argsort(pts)
            for k, c in enumerate(coefficients):
                if np.ndim(c) != 1 or len(c) != len(pts):
                    raise _common.invalid("coefficients", f"entry {k + 1}: expected "
                                          f"{len(pts)} values (one per imep_points)")
                coeffs.append(float(np.interp(imep, pts[o], np.asarray(c, float)[o])))
        else:
            coeffs = [float(c) for c in coefficients]
        if relative:
            if ptm is None:
                raise _common.invalid("relative", "relative coefficients need 'imep' (the "
                                      "mean tangential pressure is imep/pi two-stroke, "
                                      "imep/(2 pi) four-stroke)")
            coeffs = [c * ptm for c in coeffs]
        return cls(orders, tuple(coeffs), tuple(phases or ()), ptm or 0.0, imep)

    def __post_init__(self):
        if len(self.orders) != len(self.coefficients) or not self.orders:
            raise ModelError("a tangential-effort table needs one coefficient per order")
        if self.phases and len(self.phases) != len(self.orders):
            raise ModelError("give one phase per order (or none)")
        if any(o <= 0 for o in self.orders):
            raise ModelError("tangential-effort orders must be positive")

    def series(self, area: float, radius: float) -> HarmonicSeries:
        """Gas-torque series of one cylinder, N*m.

        Parameters
        ----------
        area : float
            Piston area, m^2.
        radius : float
            Crank radius, m.

        Returns
        -------
        HarmonicSeries
        """
        ph = np.asarray(self.phases if self.phases else np.zeros(len(self.orders)))
        c = np.asarray(self.coefficients, float) * area * radius * np.exp(1j * ph)
        return HarmonicSeries(np.asarray(self.orders, float), c, self.mean * area * radius)
