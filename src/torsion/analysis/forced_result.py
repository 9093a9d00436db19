"""The results of the forced response: :class:`ResponseResult`, its order synthesis
(:class:`Synthesis`) and resonance peaks (:class:`Resonance`), with their JSON and CSV
forms.  Computed by :func:`torsion.analysis.forced.harmonic_response`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..errors import ModelError
from ..units import RPM
from .resonance import Resonance, _num, _peaks
from .swing import pendulum_swing, swing_json, swing_notes
from .synthesis import common_cycle, extremes

#: The note of a response that no damping bounds (:attr:`ResponseResult.notes`).
UNDAMPED_NOTE = ("the model has no damping (no element, station or modal damping "
                 "dissipates power): near a resonance the amplitudes are bounded only by "
                 "how close a speed of the sweep falls to it; give damping "
                 "(docs/model-format-damping.md)")


@dataclass(frozen=True, eq=False)
class Synthesis:
    """All orders summed with their phases into the periodic waveform, per speed.

    ``x(phi) = Re( sum_k X_k exp(i n_k phi) )`` over one cycle of crank angle ``phi``
    (360 deg, or 720 deg when half orders are present: the cycle is the shortest
    whole number of revolutions that makes every order periodic).  The mean (order 0)
    is not included.

    Attributes
    ----------
    quantity : str
        ``"angle"`` (rad), ``"torque"`` (N*m) or ``"stress"`` (Pa).
    items : tuple of str
        Stations or elements (columns).
    speeds : numpy.ndarray
        rad/s.
    amplitude : numpy.ndarray, shape (n_speeds, n_items)
        Half of the peak-to-peak of the waveform: ``(max - min) / 2``.  For a single
        order it is ``|X|``.  This is "the synthesised amplitude" of the JSON.
    peak : numpy.ndarray, shape (n_speeds, n_items)
        ``max |x(phi)|``.
    peak_to_peak : numpy.ndarray, shape (n_speeds, n_items)
        ``max - min``.
    cycle_deg : float
        Length of the cycle, degrees of reference-shaft rotation: the exact common
        period of the orders in whole revolutions (see
        :mod:`torsion.analysis.synthesis`).
    bounded : bool
        True when the orders have no common cycle short enough to sample (incommensurate
        orders): ``amplitude`` and ``peak`` are then the upper bound ``sum_k |X_k|``.
    """

    quantity: str
    items: tuple[str, ...]
    speeds: np.ndarray
    amplitude: np.ndarray
    peak: np.ndarray
    peak_to_peak: np.ndarray
    cycle_deg: float
    _orders: np.ndarray = field(repr=False, default=None)
    _phasors: np.ndarray = field(repr=False, default=None)
    _points: int = field(repr=False, default=720)
    bounded: bool = False

    def waveform(self, speed_index: int, points: int | None = None):
        """The crank-angle history at one speed.

        Parameters
        ----------
        speed_index : int
            Index into :attr:`speeds`.
        points : int, optional
            Samples over the cycle (default: as used for the extremes).

        Returns
        -------
        crank_deg : numpy.ndarray, shape (points,)
            Crank angle of the reference shaft, deg, from 0 to ``cycle_deg``.
        values : numpy.ndarray, shape (points, n_items)
            The summed waveform (unit of the quantity).
        """
        pts = int(points or self._points)
        phi = np.arange(pts) * (self.cycle_deg / pts)
        e = np.exp(1j * np.outer(self._orders, np.radians(phi)))  # (n_o, pts)
        x = self._phasors[speed_index]  # (n_items, n_o)
        return phi, np.real(x @ e).T


@dataclass(frozen=True, eq=False)
class ResponseResult:
    """Steady-state forced response of a train, by speed and order.

    Attributes
    ----------
    model : str
        Model name.
    speeds : numpy.ndarray, shape (n_s,)
        Reference-shaft speeds, rad/s.
    orders : numpy.ndarray, shape (n_o,)
        Orders of the reference speed.
    stations : tuple of str
        Station names (last axis of ``angle``, ``station_heat``).
    elements : tuple of str
        Shaft and flexible-mesh names (last axis of ``torque``, ``stress``, ``heat``).
    angle : numpy.ndarray of complex, shape (n_s, n_o, n_stations)
        Angle amplitude of every station in its own rotation, rad.
    torque : numpy.ndarray of complex, shape (n_s, n_o, n_elements)
        Dynamic torque ``z_e(w) * twist`` (twist referred to the ``from`` side), N*m.
    stress : numpy.ndarray of complex, shape (n_s, n_o, n_elements)
        Shear stress ``torque / Zp * scf``, Pa (NaN for meshes and shafts without a
        diameter).
    heat : numpy.ndarray, shape (n_s, n_o, n_elements)
        Mean power dissipated in each element, W.
    station_heat : numpy.ndarray, shape (n_s, n_o, n_stations)
        Mean power dissipated by the absolute damping at each station, W.
    mean_torque : numpy.ndarray, shape (n_s, n_elements)
        Static torque from the mean torques of drivers and loads, N*m (zeros without a
        mean): with a balanced train (``net_mean_torque`` 0) the transmitted torque of
        steady running, the sum of the mean torques on one side of the element.
    gears : tuple of str
        Gear names (rigid and flexible meshes).
    gear_torque : numpy.ndarray of complex, shape (n_s, n_o, n_gears)
        Dynamic mesh torque referred to the ``from`` gear's shaft, N*m.
    gear_mean_torque : numpy.ndarray, shape (n_s, n_gears)
        Static mesh torque referred to the ``from`` shaft, N*m.
    modal_heat : numpy.ndarray, shape (n_s, n_o)
        Power dissipated by modal damping ratios (belongs to no part), W.
    input_power : numpy.ndarray, shape (n_s, n_o)
        Mean power put in by the excitation ``1/2 w Im(F . conj(theta))``, W.
    element_kinds : tuple of str
        ``"shaft"`` or ``"mesh"`` per element.
    method : str
        How it was solved (``"direct/tridiagonal"``, ``"direct/banded"``,
        ``"direct/dense"``, ``"modal"``).
    labels : tuple of str
        A label per order.
    stress_factor : numpy.ndarray
        ``scf / Zp`` per element, 1/m^3 (NaN for meshes and shafts without a
        diameter); :attr:`stress` is ``torque * stress_factor``.
    net_mean_torque : numpy.ndarray, shape (n_s,)
        Net mean torque ``sum_s rho_s mean_s`` referred to the reference shaft
        (``rho_s`` the speed ratio), N*m; 0 for steady running (e.g. a ``[[load]]``
        with ``law = "balance"``).  Nonzero means drivers and loads do not balance:
        the train then accelerates and ``mean_torque`` is the d'Alembert distribution
        of that acceleration, not the transmitted torque of steady running.
    pendulums : tuple of str
        The ``[[pendulum_absorber]]`` names (last axis of ``swing``).
    swing : numpy.ndarray of complex, shape (n_s, n_o, n_pendulums)
        Swing ``phi = swing_ratio (theta_pendulum - theta_hub)`` of each absorber, rad
        (the ``"swing"`` quantity; :attr:`pendulum_swing` and :attr:`notes`).
    """

    model: str
    speeds: np.ndarray
    orders: np.ndarray
    stations: tuple[str, ...]
    elements: tuple[str, ...]
    angle: np.ndarray
    torque: np.ndarray
    heat: np.ndarray
    station_heat: np.ndarray
    mean_torque: np.ndarray
    gears: tuple[str, ...]
    gear_torque: np.ndarray
    gear_mean_torque: np.ndarray
    modal_heat: np.ndarray
    input_power: np.ndarray
    element_kinds: tuple[str, ...] = ()
    method: str = "direct"
    labels: tuple[str, ...] = ()
    stress_factor: np.ndarray | None = field(default=None, repr=False)
    net_mean_torque: np.ndarray | None = field(default=None, repr=False)
    pendulums: tuple[str, ...] = ()
    swing: np.ndarray | None = field(default=None, repr=False)
    _memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @cached_property
    def stress(self) -> np.ndarray:
        """Shear stress ``torque * scf / Zp``, Pa, complex (n_s, n_o, n_elements).

        NaN for meshes and shafts without a diameter.  Computed on first use from
        :attr:`torque` and :attr:`stress_factor` (``scf / Zp``, 1/m^3, per element).
        """
        f = (np.full(len(self.elements), np.nan) if self.stress_factor is None
             else self.stress_factor)
        return self.torque * f

    @property
    def speeds_rpm(self) -> np.ndarray:
        """Reference-shaft speeds, rpm."""
        return self.speeds / RPM

    @property
    def frequencies(self) -> np.ndarray:
        """Excitation frequency ``order * speed`` of every entry, rad/s, (n_s, n_o)."""
        return np.outer(self.speeds, self.orders)

    @property
    def dissipated_power(self) -> np.ndarray:
        """Total power dissipated (elements + stations + modal damping), W, (n_s, n_o)."""
        return (np.nansum(self.heat, axis=2) + np.nansum(self.station_heat, axis=2)
                + self.modal_heat)

    def _quantity(self, quantity: str):
        if quantity == "angle":
            return self.angle, self.stations
        if quantity == "torque":
            return self.torque, self.elements
        if quantity == "stress":
            return self.stress, self.elements
        if quantity == "gear_torque":
            return self.gear_torque, self.gears
        if quantity == "swing":
            return self.swing, self.pendulums
        raise ValueError(f"quantity must be 'angle', 'torque', 'stress', 'gear_torque' or "
                         f"'swing', got {quantity!r}")

    @property
    def pendulum_swing(self) -> dict:
        """{absorber: swing amplitude by speed, rad}: :func:`.swing.pendulum_swing`."""
        return pendulum_swing(self)

    @property
    def notes(self) -> tuple[str, ...]:
        """Remarks on what the results can be trusted for: a pendulum absorber swinging
        beyond the small-swing model (:func:`.swing.swing_notes`), and a model without
        any damping, whose resonant amplitudes are set only by the speed grid."""
        notes = swing_notes(self)
        if self.speeds.size and not np.any(np.nan_to_num(self.dissipated_power) > 0):
            notes += (UNDAMPED_NOTE,)
        return notes

    def cycle_revolutions(self) -> int | None:
        """Revolutions of the reference shaft in the common cycle of the orders.

        1 for whole orders, 2 with half orders, 60 with an order 1/60 (a once-per-turn
        load behind a 60:1 gearbox); None when the orders have no common period (see
        :mod:`torsion.analysis.synthesis`).
        """
        cyc = common_cycle(self.orders)
        return None if cyc is None else int(cyc[0])

    def synthesis(self, quantity: str = "angle", points: int | None = None) -> Synthesis:
        """Sum the orders into the waveform over the cycle, at every speed.

        Parameters
        ----------
        quantity : str, optional
            ``"angle"``, ``"torque"``, ``"stress"`` or ``"gear_torque"``.
        points : int, optional
            Samples per cycle used to bracket the extremes (default: 16 per period of
            the highest order, at least 360); each extreme is then refined by Newton's
            method on the trigonometric sum, so the result does not depend on it.

        Returns
        -------
        Synthesis
        """
        key = (quantity, points)
        if key not in self._memo:
            self._memo[key] = self._synthesis(quantity, points)
        return self._memo[key]

    def _synthesis(self, quantity: str, points: int | None) -> Synthesis:
        if quantity == "stress":  # stress = torque * scf / Zp, a positive factor
            t = self.synthesis("torque", points)
            f = (np.full(len(self.elements), np.nan) if self.stress_factor is None
                 else self.stress_factor)
            return Synthesis("stress", t.items, t.speeds, t.amplitude * f, t.peak * f,
                             t.peak_to_peak * f, t.cycle_deg, t._orders,
                             t._phasors * f[None, :, None], t._points, t.bounded)
        x, items = self._quantity(quantity)
        orders = np.asarray(self.orders, dtype=float)
        ph = np.moveaxis(x, 1, 2)  # (n_s, n_items, n_o)
        ex = extremes(ph, orders, points)
        if not ex.bounded:
            cycle = 360.0 * ex.cycle_revolutions
        else:  # no cycle short enough: one period of the slowest order, for the waveform
            cycle = 360.0 / float(np.min(np.abs(orders[orders != 0]), initial=1.0))
        pts = ex.points or 360
        hi, lo = ex.hi, ex.lo
        return Synthesis(quantity, items, self.speeds, (hi - lo) / 2,
                         np.maximum(hi, -lo), hi - lo, cycle, orders, ph, pts,
                         ex.bounded)

    def resonances(self, quantity: str = "angle", item: str | None = None, *,
                   min_relative: float = 0.01) -> list[Resonance]:
        """Peaks of the per-order curves ``|X_k(speed)|`` of one station or element.

        Parameters
        ----------
        quantity : str, optional
            ``"angle"``, ``"torque"``, ``"stress"`` or ``"gear_torque"``.
        item : str, optional
            Station/element/gear name (default: the first).
        min_relative : float, optional
            Ignore peaks lower than this fraction of the curve's maximum.

        Returns
        -------
        list of Resonance
            In rising speed.  The amplification factor ``Q`` is found by the
            half-power method on the per-order curve: for light damping
            ``Q = 1 / (2 zeta)`` to ``O(zeta)``.
        """
        x, items = self._quantity(quantity)
        j = 0 if item is None else _find(items, item, quantity)
        out: list[Resonance] = []
        for k, order in enumerate(self.orders):
            out += _peaks(self.speeds, np.abs(x[:, k, j]), float(order), min_relative)
        return sorted(out, key=lambda r: (r.speed, r.order))

    def to_dict(self) -> dict:
        """JSON-ready results (SI; NaN as null).

        Returns
        -------
        dict
            ``model``, ``speeds_rpm``, ``orders``, ``stations`` (name -> synthesised
            angle amplitude per speed, rad), ``elements`` (name -> synthesised dynamic
            torque amplitude per speed, N*m), ``stress`` (shafts with a diameter ->
            synthesised shear-stress amplitude, Pa), ``gears`` (name -> synthesised
            mesh torque amplitude, N*m), ``mean_torque`` (element -> N*m per speed),
            ``heat`` (element -> total W over orders per speed), ``station_heat``,
            ``net_mean_torque`` (N*m per speed, see the attribute), ``method``,
            ``synthesis`` (``cycle_revolutions``: the common cycle of the orders, and
            ``bounded``: true when the orders have no common cycle short enough and the
            synthesised amplitudes are the upper bound ``sum_k |X_k|``),
            ``pendulum_swing_rad`` (:func:`torsion.analysis.swing.swing_json`) and ``notes``
            (:attr:`notes`).
        """
        syn_a = self.synthesis("angle")
        a = syn_a.amplitude
        t = self.synthesis("torque").amplitude
        s = self.synthesis("stress").amplitude
        g = self.synthesis("gear_torque").amplitude if self.gears else None
        heat = np.nansum(self.heat, axis=1)
        sheat = np.nansum(self.station_heat, axis=1)
        return {
            "model": self.model,
            "method": self.method,
            "speeds_rpm": _list(self.speeds_rpm),
            "orders": [float(o) for o in self.orders],
            "stations": {n: _list(a[:, i]) for i, n in enumerate(self.stations)},
            "elements": {n: _list(t[:, i]) for i, n in enumerate(self.elements)},
            "stress": {n: _list(s[:, i]) for i, n in enumerate(self.elements)
                       if not np.all(np.isnan(s[:, i]))},
            "gears": {n: _list(g[:, i]) for i, n in enumerate(self.gears)} if g is not None
            else {},
            "mean_torque": {n: _list(self.mean_torque[:, i])
                            for i, n in enumerate(self.elements)},
            "heat": {n: _list(heat[:, i]) for i, n in enumerate(self.elements)},
            "station_heat": {n: _list(sheat[:, i]) for i, n in enumerate(self.stations)
                             if np.any(sheat[:, i] != 0)},
            "net_mean_torque": _list(self.net_mean_torque if self.net_mean_torque is not None
                                     else np.zeros(self.speeds.size)),
            "synthesis": {"cycle_revolutions": (None if syn_a.bounded
                                                else round(syn_a.cycle_deg / 360.0)),
                          "bounded": bool(syn_a.bounded)},
        } | swing_json(self) | {"notes": list(self.notes)}

    def to_csv(self, directory) -> list:
        """Write CSV files: synthesised amplitudes and per-order amplitudes.

        Parameters
        ----------
        directory : str or pathlib.Path
            Created if missing.

        Returns
        -------
        list of pathlib.Path
            ``angle.csv`` (rad), ``torque.csv`` (N*m), ``stress.csv`` (Pa) -- one row per
            speed, synthesised amplitude per item -- and ``angle_orders.csv``,
            ``torque_orders.csv`` (speed, order, ``|X|`` per item).  Every header names
            its unit: ``speed_rpm``, ``order`` and ``"NAME angle_rad"``,
            ``"NAME torque_n_m"``, ``"NAME stress_pa"`` (SI, as the JSON).
        """
        import csv
        from pathlib import Path

        out = Path(directory)
        out.mkdir(parents=True, exist_ok=True)
        files = []
        for q in ("angle", "torque", "stress"):
            syn = self.synthesis(q)
            p = out / f"{q}.csv"
            with p.open("w", newline="", encoding="utf-8") as fh:
                w = csv.writer(fh)
                w.writerow(["speed_rpm"] + [f"{n} {_CSV_UNIT[q]}" for n in syn.items])
                for i, rpm in enumerate(self.speeds_rpm):
                    w.writerow([f"{rpm:.10g}"] + [f"{v:.10g}" for v in syn.amplitude[i]])
            files.append(p)
        for q in ("angle", "torque"):
            x, items = self._quantity(q)
            p = out / f"{q}_orders.csv"
            with p.open("w", newline="", encoding="utf-8") as fh:
                w = csv.writer(fh)
                w.writerow(["speed_rpm", "order"] + [f"{n} {_CSV_UNIT[q]}" for n in items])
                for i, rpm in enumerate(self.speeds_rpm):
                    for k, o in enumerate(self.orders):
                        w.writerow([f"{rpm:.10g}", f"{o:g}"]
                                   + [f"{v:.10g}" for v in np.abs(x[i, k])])
            files.append(p)
        return files

    def plot(self, quantity: str = "angle", item: str | None = None, ax=None, **kwargs):
        """Response curves per order and synthesised against rpm; see
        :func:`torsion.plot.response.plot_response`.

        Parameters
        ----------
        quantity : str, optional
            ``"angle"``, ``"torque"`` or ``"stress"``.
        item : str, optional
            Station or element (default: the largest response).
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.
        **kwargs
            Passed on.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plot.response import plot_response

        return plot_response(self, quantity=quantity, item=item, ax=ax, **kwargs)


#: CSV column suffix (quantity and SI unit) of each quantity of :meth:`ResponseResult.to_csv`.
_CSV_UNIT = {"angle": "angle_rad", "torque": "torque_n_m", "stress": "stress_pa"}


def _list(a) -> list:
    return [_num(v) for v in np.asarray(a, dtype=float)]


def _find(items, name, what) -> int:
    try:
        return list(items).index(name)
    except ValueError:
        raise ModelError(f"no {what} item called {name!r}; items: "
                         + ", ".join(items)) from None
