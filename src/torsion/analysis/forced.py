"""Steady-state forced response to harmonic torques, by order and speed.

For every speed ``Omega_i`` and order ``n_k`` of a :class:`~torsion.excitation.base.
HarmonicLoad` the complex amplitudes solve, at ``w = n_k Omega_i``,

    ( K(w) - w^2 M + i w C(w) ) q = T^T F,        theta = T q,

where each element contributes its complex dynamic stiffness ``z_e(w) = k_e(w) + i
d_e(w)`` (``d_e = w c_e``, see :mod:`torsion.assembly.damping`).  All ``n_s x n_o``
frequencies form one flat array and are solved together:

* ``method="direct"`` (default): the dynamic-stiffness matrices of a block of
  frequencies are put side by side as ONE block-diagonal banded matrix and solved by a
  single LAPACK call -- ``zgtsv`` for a chain (tridiagonal), ``zgbsv`` for a tree after
  reverse Cuthill-McKee ordering, batched ``zgesv`` when the matrix is full (modal
  damping).  This is Gaussian elimination with partial pivoting of every frequency's
  own matrix: exact to round-off, and it needs no eigenvectors, so it is exact also for
  non-proportional and frequency-dependent damping, massless stations and rigid-body
  modes, with cost O(n) per frequency for a chain.
* ``method="modal"``: superposition of the undamped modes (massless coordinates
  condensed statically; a torque on a massless coordinate adds its exact static part
  ``K_mm^-1 F_m``).  With proportional damping (none, Rayleigh, modal ratios) the
  modal equations are uncoupled and solved by division; otherwise the projected
  ``n_m x n_m`` equations are solved.  With all modes it equals the direct solve to
  round-off (the cross-check); with ``modes=m < n`` it is truncated **without** a
  residual-flexibility correction (the static contribution of the omitted modes is
  lost; the error is of order ``|F| / (J w_{m+1}^2)`` below the omitted frequencies).

At ``w = 0`` a system with rigid-body modes has no bounded response: those entries are
NaN.  An undamped system driven exactly at a natural frequency gives inf/NaN there.

Outputs, per speed, order and part: the complex angle of every station (its own
rotation), the dynamic torque ``z_e tw_e`` of every shaft and flexible mesh (referred
to the ``from`` side), the shear stress ``T / Zp * scf`` of every shaft with a diameter
(NaN otherwise), the mean power dissipated ``1/2 w d_e |tw_e|^2`` in every element and
``1/2 w^2 c_s |theta_s|^2`` at every station, modal-damping heat apart, and the mesh
torque of every gear.  For a rigid mesh the torque is found from the equilibrium of the
part of the train on its ``to`` side (see :func:`_rigid_mesh_weights`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse as sp

from ..assembly.damping import MaxwellElement, ModalDamping, RayleighDamping
from ..assembly.system import System
from ..errors import AnalysisError, ModelError
from ..excitation.base import HarmonicLoad
from ..model.parts import GROUND
from ..units import RPM
from .synthesis import common_cycle, extremes

_CHUNK_UNKNOWNS = 1 << 17  # unknowns per LAPACK call (keeps the block in cache)
_BAND_LIMIT = 0.4  # banded storage while bandwidth <= this fraction of n


# ============================================================================ results
@dataclass(frozen=True, eq=False)
class Resonance:
    """A peak of a response curve.

    Attributes
    ----------
    order : float
        The order whose curve peaks.
    speed : float
        Critical speed (reference shaft), rad/s, refined by a parabola through the
        three highest grid points.
    amplitude : float
        Peak amplitude (unit of the quantity: rad, N*m or Pa).
    q_factor : float
        Amplification factor by the half-power method, ``speed / (speed_hi -
        speed_lo)`` where the curve falls to ``amplitude / sqrt(2)``; NaN if a
        half-power point lies outside the grid.
    speed_lo, speed_hi : float
        The half-power speeds, rad/s (NaN if outside the grid).
    """

    order: float
    speed: float
    amplitude: float
    q_factor: float
    speed_lo: float
    speed_hi: float

    @property
    def speed_rpm(self) -> float:
        """Critical speed, rpm."""
        return self.speed / RPM

    @property
    def frequency_hz(self) -> float:
        """Frequency of the resonance ``order * speed / 2 pi``, Hz."""
        return self.order * self.speed / (2 * math.pi)

    @property
    def damping_ratio(self) -> float:
        """``1 / (2 Q)``, the damping ratio the peak implies (light damping)."""
        return 1.0 / (2.0 * self.q_factor)

    def to_dict(self) -> dict:
        """Return a JSON-ready dict (NaN as None)."""
        return {"order": float(self.order), "speed_rpm": _num(self.speed_rpm),
                "frequency_hz": _num(self.frequency_hz), "amplitude": _num(self.amplitude),
                "q_factor": _num(self.q_factor), "speed_lo_rpm": _num(self.speed_lo / RPM),
                "speed_hi_rpm": _num(self.speed_hi / RPM)}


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
        raise ValueError(f"quantity must be 'angle', 'torque', 'stress' or 'gear_torque', "
                         f"got {quantity!r}")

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
            synthesised amplitudes are the upper bound ``sum_k |X_k|``).
        """
        syn_a = self.synthesis("angle")
        a = syn_a.amplitude
        t = self.synthesis("torque").amplitude
        s = self.synthesis("stress").amplitude
        g = self.synthesis("gear_torque").amplitude if self.gears else None
        heat = np.nansum(self.heat, axis=1)
        sheat = np.nansum(self.station_heat, axis=1)
        d = {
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
        }
        return d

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


def _num(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def _list(a) -> list:
    return [_num(v) for v in np.asarray(a, dtype=float)]


def _find(items, name, what) -> int:
    try:
        return list(items).index(name)
    except ValueError:
        raise ModelError(f"no {what} item called {name!r}; items: "
                         + ", ".join(items)) from None


def _peaks(speeds, y, order, min_relative) -> list[Resonance]:
    """Local maxima of ``y(speeds)`` with half-power Q (linear interpolation)."""
    out: list[Resonance] = []
    if y.size < 3 or not np.any(np.isfinite(y)):
        return out
    yy = np.where(np.isfinite(y), y, -np.inf)
    top = np.nanmax(np.where(np.isfinite(y), y, np.nan))
    idx = np.flatnonzero((yy[1:-1] > yy[:-2]) & (yy[1:-1] >= yy[2:])) + 1
    for i in idx:
        if yy[i] < min_relative * top:
            continue
        # parabola through the three highest points for the peak
        xs = speeds[i - 1:i + 2]
        a, b, c = np.polyfit(xs - xs[1], yy[i - 1:i + 2], 2)
        xp, yp = float(xs[1]), float(yy[i])
        if a < 0 and abs(b / (2 * a)) <= (xs[2] - xs[0]) / 2:
            xp, yp = float(xs[1] - b / (2 * a)), float(c - b * b / (4 * a))
        half = yp / math.sqrt(2.0)
        lo_s = hi_s = math.nan
        j = i
        while j > 0 and half < yy[j] <= yp:
            j -= 1
        if yy[j] <= half and j < i:
            lo_s = speeds[j] + (half - yy[j]) * (speeds[j + 1] - speeds[j]) / (yy[j + 1] - yy[j])
        j = i
        while j < y.size - 1 and half < yy[j] <= yp:
            j += 1
        if yy[j] <= half and j > i:
            hi_s = speeds[j - 1] + (yy[j - 1] - half) * (speeds[j] - speeds[j - 1]) / (
                yy[j - 1] - yy[j])
        q = xp / (hi_s - lo_s) if math.isfinite(lo_s) and math.isfinite(hi_s) else math.nan
        out.append(Resonance(order, float(xp), float(yp), float(q), float(lo_s), float(hi_s)))
    return out


# ============================================================================ operator
class _Operator:
    """The dynamic stiffness of a system with a damping model, in banded form."""

    def __init__(self, system: System, damping=None):
        self.system = system
        T = system.T.tocsr()
        if np.any(np.diff(T.indptr) != 1):
            raise AnalysisError("internal: every station must map to one coordinate")
        nq = system.n_dofs
        self.nq = nq
        self.col = T.indices.astype(int)
        self.fac = T.data.astype(float)
        J = np.asarray(system.station_inertia, float)
        cabs = np.asarray(system.station_damping, float).copy()
        ea = system.element_arrays
        self.k0 = ea["stiffness"].copy()
        self.c0 = ea["damping"].copy()
        self.modal = None
        if isinstance(damping, RayleighDamping):
            cabs = cabs + damping.alpha * J
            self.c0 = self.c0 + damping.beta * self.k0
        elif isinstance(damping, ModalDamping):
            self.modal = damping
        elif damping is not None:
            raise ModelError(f"unknown system damping {damping!r}: expected "
                             "RayleighDamping or ModalDamping")
        self.cabs = cabs
        self.J = J
        self.prop = [(i, p.damping_law) for i, p in enumerate(system.train.inertias)
                     if getattr(p, "damping_law", None) is not None]
        self.speed_ratio = np.abs(np.asarray(system.speed_ratio, float))
        # element vectors in q: twist = ua q[ia] + ub q[ib] (index nq = ground)
        # (one pass over the elements for their end stations; the rest on arrays)
        sa, sb, ratio = ea["from"], ea["to"], ea["ratio"]
        col_g = np.append(self.col, nq)   # index -1 (ground) -> coordinate nq
        fac_g = np.append(self.fac, 0.0)  # ... with a zero factor
        self.sa, self.sb = sa, sb
        self.ia, self.ib = col_g[sa], col_g[sb]
        self.ua, self.ub = fac_g[sa] + 0.0, -ratio * fac_g[sb] + 0.0  # + 0.0: no -0
        # frequency-dependent elements
        emap = system.element_map
        self.varying = sorted(
            ((emap[p.name], p) for p in system.train.shafts
             if (p.damping_law is not None and p.damping_law.frequency is None)
             or p.dynamic_table is not None), key=lambda v: v[0])
        # station-coordinate inertia and damping (diagonal in q)
        self.mq = np.bincount(self.col, J * self.fac**2, minlength=nq)
        self.cq = np.bincount(self.col, cabs * self.fac**2, minlength=nq)
        self.Cm = None
        if self.modal is not None:
            self.Cm = _modal_damping_matrix(system, self.modal)
        self.rigid = system.rigid_body_count > 0
        self._pattern()

    # ------------------------------------------------------------------ pattern
    def _pattern(self):
        nq, ne = self.nq, len(self.k0)
        # the entries u_i u_j of every element on its ends (i, j) in q, element by
        # element in the order (a, a), (a, b), (b, a), (b, b); an end at ground or
        # with a zero factor has none
        ia, ib, ua, ub = self.ia, self.ib, self.ua, self.ub
        va = (ia < nq) & (ua != 0)
        vb = (ib < nq) & (ub != 0)
        keep = np.stack([va, va & vb, va & vb, vb], axis=1).ravel()
        rows = np.stack([ia, ia, ib, ib], axis=1).ravel()[keep]
        cols = np.stack([ia, ib, ia, ib], axis=1).ravel()[keep]
        vals = np.stack([ua * ua, ua * ub, ub * ua, ub * ub], axis=1).ravel()[keep]
        eidx = np.repeat(np.arange(ne), 4)[keep]
        diag = np.arange(nq)
        r = np.concatenate([rows, diag])
        c = np.concatenate([cols, diag])
        self.dense = self.Cm is not None
        perm = np.arange(nq)
        if not self.dense and nq > 2:
            from scipy.sparse.csgraph import reverse_cuthill_mckee

            A = sp.csr_matrix((np.ones(r.size), (r, c)), shape=(nq, nq))
            bw0 = int(np.max(np.abs(r - c))) if r.size else 0
            if bw0 > 1:
                p = np.asarray(reverse_cuthill_mckee(A, symmetric_mode=True))
                pos = np.empty(nq, int)
                pos[p] = np.arange(nq)
                if np.max(np.abs(pos[r] - pos[c])) < bw0:
                    perm = p
        pos = np.empty(nq, int)
        pos[perm] = np.arange(nq)
        self.perm, self.pos = perm, pos
        pr, pc = pos[r], pos[c]
        bw = int(np.max(np.abs(pr - pc))) if pr.size else 0
        if not self.dense and bw > max(1, int(_BAND_LIMIT * nq)):
            self.dense = True
        self.bw = bw
        if self.dense:
            self.kind = "dense"
            flat = pr * nq + pc
            size = nq * nq
        else:
            self.kind = "tridiagonal" if bw <= 1 else "banded"
            b = max(bw, 1)
            flat = (b + pr - pc) * nq + pc
            size = (2 * b + 1) * nq
        self.size = size
        uniq, inv = np.unique(flat, return_inverse=True)
        self.flat = uniq
        n_el_entries = len(rows)
        self.S = sp.csr_matrix((vals, (inv[:n_el_entries], eidx)),
                               shape=(uniq.size, ne))
        dpos = inv[n_el_entries:]
        self.m_entries = np.zeros(uniq.size)
        self.c_entries = np.zeros(uniq.size)
        np.add.at(self.m_entries, dpos, self.mq)
        np.add.at(self.c_entries, dpos, self.cq)
        var = np.zeros(ne, bool)
        var[[e for e, _ in self.varying]] = True
        self.var_mask = var
        const = ~var
        Sc = self.S[:, const]
        self.Kb = np.zeros(size)
        self.Cb = np.zeros(size)
        self.Mb = np.zeros(size)
        self.Kb[uniq] = Sc @ self.k0[const]
        self.Cb[uniq] = Sc @ self.c0[const] + self.c_entries
        self.Mb[uniq] = self.m_entries
        Scsc = self.S.tocsc()
        self.var_entries = []
        for e in np.flatnonzero(var):
            lo, hi = Scsc.indptr[e], Scsc.indptr[e + 1]
            self.var_entries.append((int(e), uniq[Scsc.indices[lo:hi]], Scsc.data[lo:hi]))
        if self.Cm is not None:
            self.Cb = self.Cb + self.Cm[np.ix_(perm, perm)].reshape(-1)
        self.identity_T = bool(np.array_equal(self.col, np.arange(nq))
                               and np.all(self.fac == 1.0) and len(self.col) == nq)
        self.perm_identity = bool(np.array_equal(perm, np.arange(nq)))
        self._unit_ends = bool(np.all(self.ua == 1.0) and np.all(self.ub == -1.0))
        self._ga = _gather(self.ia, nq)
        self._gb = _gather(self.ib, nq)

    # ------------------------------------------------------------ station values
    def station_extra(self, speed: np.ndarray):
        """Speed-dependent absolute damping: (N, n_stations) and in q (N, nq), or None."""
        if not self.prop:
            return None, None
        cs = np.zeros((speed.size, len(self.J)))
        for i, law in self.prop:
            cs[:, i] = law.coefficient(self.speed_ratio[i] * speed)
        cq = np.zeros((speed.size, self.nq))
        np.add.at(cq.T, self.col, (cs * self.fac**2).T)
        return cs, cq

    # ------------------------------------------------------------ element values
    def element_z(self, w: np.ndarray):
        """Stiffness k (N, n_e) and loss stiffness d = w c (N, n_e) at frequencies w."""
        k = np.broadcast_to(self.k0, (w.size, self.k0.size))
        d = np.outer(w, self.c0)
        if not self.varying:
            return k, d
        k = k.copy()
        for e, p in self.varying:
            law, tab = p.damping_law, p.dynamic_table
            de = None
            if isinstance(tab, MaxwellElement):
                ke, dm = tab.dynamic(w, p.stiffness)
                k[:, e] = ke
                # a hysteretic law belongs to the parallel (nominal) spring
                base = (law.eta * p.stiffness if (law is not None and law.frequency is None)
                        else w * p.damping)
                d[:, e] = base + dm + w * (self.c0[e] - p.damping)
                continue
            if tab is not None:
                # w = 0 is static: the nominal stiffness, no loss (tables not consulted)
                pos = w > 0
                ke = np.full(w.shape, float(p.stiffness))
                de = np.zeros(w.shape)
                ke[pos], de[pos] = tab.dynamic(w[pos], p.stiffness, p.name)
                k[:, e] = ke
                if tab.damping_kind is None:
                    de = None
            if de is None:
                if law is not None and law.frequency is None:
                    de = law.eta * k[:, e]
                else:
                    de = w * p.damping
            # what the system damping added (Rayleigh beta k) stays viscous
            d[:, e] = de + w * (self.c0[e] - p.damping)
        return k, d

    # ------------------------------------------------------------------- solve
    def solve(self, w: np.ndarray, Fq: np.ndarray, k: np.ndarray, d: np.ndarray,
              cq_extra: np.ndarray | None = None):
        """Coordinates q (N, nq) for frequencies w (N,) and loads Fq (N, nq); ``cq_extra``
        is speed-dependent absolute damping on the coordinates (N, nq)."""
        nq = self.nq
        N = w.size
        bad = (w == 0) if self.rigid else np.zeros(N, bool)
        rhs = Fq if self.perm_identity else Fq[:, self.perm]
        if self.dense:
            A = np.empty((N, nq, nq), complex)
            np.subtract(self.Kb.reshape(1, nq, nq),
                        (w * w)[:, None, None] * self.Mb.reshape(1, nq, nq), out=A.real)
            np.multiply(w[:, None, None], self.Cb.reshape(1, nq, nq), out=A.imag)
            Af = A.reshape(N, -1)
            for e, flat, coef in self.var_entries:
                z = k[:, e] + 1j * d[:, e]
                Af[:, flat] += z[:, None] * coef[None, :]
            if cq_extra is not None:
                ii = np.arange(nq)
                A[:, ii, ii] += 1j * w[:, None] * cq_extra[:, self.perm]
            if np.any(bad):
                A[bad] = np.eye(nq)
            try:
                x = np.linalg.solve(A, rhs[..., None])[..., 0]
            except np.linalg.LinAlgError:
                x = np.empty(rhs.shape, complex)
                for i in range(N):  # only when some matrix is exactly singular
                    try:
                        x[i] = np.linalg.solve(A[i], rhs[i])
                    except np.linalg.LinAlgError:
                        x[i] = np.nan
        else:
            x = self._banded(w, rhs, k, d, bad, cq_extra)
        x[bad] = np.nan
        return x if self.perm_identity else x[:, self.pos]

    def _banded(self, w, rhs, k, d, bad, cq_extra=None):
        """One LAPACK call for the block-diagonal band matrix of all frequencies."""
        from scipy.linalg import lapack

        nq = self.nq
        N = w.size
        b = max(self.bw, 1)
        nb = 2 * b + 1
        top = 0 if self.kind == "tridiagonal" else b  # gbsv needs b rows of fill-in
        ab = np.empty((top + nb, N, nq), complex)
        if top:
            ab[:top] = 0.0
        D = ab[top:]
        Kb, Mb, Cb = (x.reshape(nb, 1, nq) for x in (self.Kb, self.Mb, self.Cb))
        D.real[...] = Kb
        D.real[b] -= np.outer(w * w, Mb[b, 0])
        np.multiply(w[None, :, None], Cb, out=D.imag)
        for e, flat, coef in self.var_entries:
            z = k[:, e] + 1j * d[:, e]
            for f, cf in zip(flat, coef, strict=True):
                r, c = divmod(int(f), nq)
                D[r, :, c] += cf * z
        if cq_extra is not None:
            D[b] += 1j * w[:, None] * cq_extra[:, self.perm]
        if np.any(bad):
            D[:, bad, :] = 0.0
            D[b, bad, :] = 1.0
        if nq == 1:
            with np.errstate(divide="ignore", invalid="ignore"):
                return rhs / D[b]
        while True:
            if self.kind == "tridiagonal":
                flat_d = D.reshape(nb, N * nq)
                du, dd, dl = flat_d[0, 1:], flat_d[1], flat_d[2, :-1]
                _, _, _, x, info = lapack.zgtsv(dl, dd, du, rhs.reshape(-1, 1), 1, 1, 1, 0)
            else:
                _, _, x, info = lapack.zgbsv(b, b, ab.reshape(top + nb, N * nq),
                                             rhs.reshape(-1, 1), 1, 0)
            if info == 0:
                return x.reshape(N, nq)
            if info < 0:  # pragma: no cover - argument error
                raise AnalysisError(f"internal: LAPACK argument error {info}")
            # an exactly singular frequency (undamped resonance): NaN it and redo the
            # block (LAPACK overwrote the factors, so rebuild from scratch)
            i = (info - 1) // nq
            bad = bad.copy()
            bad[i] = True
            return self._banded(w, rhs, k, d, bad, cq_extra)

    # -------------------------------------------------------------- projections
    def twist(self, q: np.ndarray) -> np.ndarray:
        """Element twists (N, n_e) from coordinates (N, nq)."""
        if self._unit_ends:  # every element 1:1 between two coordinates (a plain chain)
            return self._ga(q) - self._gb(q)
        return self.ua * self._ga(q) + self.ub * self._gb(q)


def _gather(idx: np.ndarray, nq: int):
    """A fast ``q[:, idx]`` (index ``nq`` = ground, reads 0): a slice when possible."""
    idx = np.asarray(idx)
    if idx.size and np.all(idx < nq) and np.all(np.diff(idx) == 1):
        lo, hi = int(idx[0]), int(idx[-1]) + 1
        return lambda q: q[:, lo:hi]
    if idx.size and np.all(idx < nq):
        return lambda q: q[:, idx]
    ground = idx >= nq
    safe = np.where(ground, 0, idx)

    def take(q):
        out = q[:, safe]
        out[:, ground] = 0.0
        return out

    return take


def _modal_basis(system: System, count: int | None = None):
    """Mass-normalised undamped modes in q (n_q x n_m), frequencies (rad/s), rigid count."""
    import scipy.linalg as sla

    Kc, m, E = system.condensed()
    Kd = Kc.toarray()
    s = 1.0 / np.sqrt(m)
    A = Kd * s[:, None] * s[None, :]
    A = (A + A.T) / 2
    lam, V = sla.eigh(A)
    nrb = system.rigid_body_count
    lam[:nrb] = 0.0
    lam = np.clip(lam, 0.0, None)
    Phi_c = V * s[:, None]
    Phi = np.asarray(E @ Phi_c)
    if count is not None:
        Phi, lam = Phi[:, :count], lam[:count]
    return Phi, np.sqrt(lam), nrb


def _modal_damping_matrix(system: System, modal: ModalDamping) -> np.ndarray:
    """``C = M Phi diag(2 zeta_r w_r) Phi^T M`` over the elastic modes, in q."""
    Phi, om, nrb = _modal_basis(system)
    zeta = modal.ratios_for(len(om) - nrb)
    diag = np.zeros(len(om))
    diag[nrb:] = 2 * zeta * om[nrb:]
    Mq = system.M.diagonal()
    MP = Phi * Mq[:, None]
    return (MP * diag) @ MP.T


# ============================================================================ analysis
def harmonic_response(system: System, load: HarmonicLoad, *, damping=None,
                      method: str = "direct", stations_out=None, modes: int | None = None,
                      model: str | None = None) -> ResponseResult:
    """Steady-state response of every order at every speed.

    Parameters
    ----------
    system : System
        ``assemble(train)``.
    load : HarmonicLoad
        Complex torques (N*m) by speed (rad/s) and order at stations.
    damping : RayleighDamping or ModalDamping, optional
        System-level damping (a model's ``damping``), added to the element and station
        damping of the train (default: ``system.damping``, the one given to
        :func:`~torsion.assembly.system.assemble`).
    method : str, optional
        ``"direct"`` (default, exact) or ``"modal"`` (superposition of undamped modes).
    stations_out : sequence of str, optional
        Stations reported in ``angle``/``station_heat`` (default all).
    modes : int, optional
        With ``method="modal"``: number of lowest modes kept (rigid-body modes
        included; default all).  Truncation has no residual-flexibility correction.
    model : str, optional
        Name for the result (default: the train's name).

    Returns
    -------
    ResponseResult

    Examples
    --------
    >>> import numpy as np, torsion
    >>> from torsion.excitation.base import HarmonicLoad
    >>> from torsion.analysis.forced import harmonic_response
    >>> tr = torsion.Train("sdof", [torsion.Inertia("J", 2.0)],
    ...                    [torsion.Shaft("k", "J", "ground", 800.0, damping=4.0)])
    >>> load = HarmonicLoad(np.array([20.0]), np.array([1.0]),
    ...                     np.ones((1, 1, 1), complex), ("J",))
    >>> r = harmonic_response(torsion.assemble(tr), load)
    >>> bool(np.isclose(r.angle[0, 0, 0], 1 / (800 - 2 * 400 + 4j * 20)))
    True
    """
    if method not in ("direct", "modal"):
        raise ModelError(f"method must be 'direct' or 'modal', got {method!r}")
    op = _Operator(system, damping if damping is not None else system.damping)
    speeds = np.asarray(load.speeds, dtype=float)
    orders = np.asarray(load.orders, dtype=float)
    ns, no = speeds.size, orders.size
    nst, ne = len(system.stations), len(system.elements)
    # map the load's stations onto the system's
    idx = _load_index(system, load)
    F = np.zeros((ns, no, nst), complex)
    F[:, :, idx] = load.torque
    if stations_out is None:
        out_idx = np.arange(nst)
    else:
        out_idx = _station_indices(system, stations_out)
    w_all = np.outer(speeds, orders).reshape(-1)
    sp_all = np.repeat(speeds, no)
    F_all = F.reshape(-1, nst)
    N = w_all.size
    angle = np.empty((N, out_idx.size), complex)
    torque = np.empty((N, ne), complex)
    heat = np.empty((N, ne))
    sheat = np.empty((N, out_idx.size))
    mheat = np.zeros(N)
    pin = np.empty(N)
    gear_names = tuple(g.name for g in system.train.gears)
    W_rigid, rigid_cols, flex_cols, flex_el = _rigid_mesh_weights(system)
    gtq = np.empty((N, len(gear_names)), complex)
    Bt = system.B.T.tocsr()
    if method == "modal":
        solver = _ModalSolver(op, modes)
        kind = "modal"
    else:
        solver = None
        kind = f"direct/{op.kind}"
    width = op.nq if not (op.dense or method == "modal") else op.nq * op.nq
    chunk = max(1, _CHUNK_UNKNOWNS // max(width, 1))
    sfac = _stress_factor(system)
    all_out = out_idx.size == nst and np.array_equal(out_idx, np.arange(nst))
    any_abs = bool(np.any(op.cabs != 0))
    cabs_o = op.cabs[out_idx]
    Tt = system.T.T.tocsr()
    for a in range(0, N, chunk):
        sl = slice(a, min(N, a + chunk))
        w = w_all[sl]
        Fs = F_all[sl]
        Fq = Fs if op.identity_T else (Tt @ Fs.T).T
        k, d = op.element_z(w)
        cs_x, cq_x = op.station_extra(sp_all[sl])
        q = (solver.solve(w, Fq, k, d, cq_x) if solver is not None
             else op.solve(w, Fq, k, d, cq_x))
        theta = q if op.identity_T else q[:, op.col] * op.fac
        tw = op.twist(q)
        tq = torque[sl]
        z = np.empty(tw.shape, complex)  # k + 1j d, without the temporaries
        z.real[...] = k
        z.imag[...] = d
        np.multiply(z, tw, out=tq)
        del z
        tw2 = tw.real**2 + tw.imag**2
        np.multiply(0.5 * w[:, None] * d, tw2, out=heat[sl])
        th_o = theta if all_out else theta[:, out_idx]
        angle[sl] = th_o
        if cs_x is not None:
            c_o = cabs_o + cs_x[:, out_idx]
            sheat[sl] = (0.5 * (w * w)[:, None] * c_o) * (th_o.real**2 + th_o.imag**2)
        elif any_abs:
            sheat[sl] = (0.5 * (w * w)[:, None] * cabs_o) * (th_o.real**2 + th_o.imag**2)
        else:
            sheat[sl] = 0.0
        if op.Cm is not None:
            qr, qi = q.real, q.imag  # q^H C q for a real symmetric C
            mheat[sl] = 0.5 * w * w * (np.einsum("ij,ij->i", qr @ op.Cm, qr)
                                       + np.einsum("ij,ij->i", qi @ op.Cm, qi))
        # Im(F conj(theta)) = F.imag theta.real - F.real theta.imag
        pin[sl] = 0.5 * w * (np.einsum("ij,ij->i", Fs.imag, theta.real)
                             - np.einsum("ij,ij->i", Fs.real, theta.imag))
        if gear_names:
            if rigid_cols:
                c_st = op.cabs if cs_x is None else op.cabs + cs_x
                G = (Fs + (w * w)[:, None] * op.J * theta - 1j * w[:, None] * c_st * theta
                     - (Bt @ tq.T).T)
                gtq[sl, rigid_cols] = G.real @ W_rigid + 1j * (G.imag @ W_rigid)
            if flex_cols:
                gtq[sl, flex_cols] = tq[:, flex_el]
    shape = (ns, no)
    mean, gmean = _mean_torque(system, op, load, W_rigid, rigid_cols, flex_cols, flex_el)
    name = model or system.train.name
    labels = tuple(load.labels) if len(load.labels) == no else tuple(f"{o:g}" for o in orders)
    return ResponseResult(
        model=name, speeds=speeds, orders=orders,
        stations=tuple(system.stations[i] for i in out_idx),
        elements=system.element_names,
        angle=angle.reshape(shape + (out_idx.size,)),
        torque=torque.reshape(shape + (ne,)), stress_factor=sfac,
        heat=heat.reshape(shape + (ne,)), station_heat=sheat.reshape(shape + (out_idx.size,)),
        mean_torque=mean, gears=gear_names,
        gear_torque=gtq.reshape(shape + (len(gear_names),)), gear_mean_torque=gmean,
        modal_heat=mheat.reshape(shape), input_power=pin.reshape(shape),
        element_kinds=tuple(e.kind for e in system.elements), method=kind, labels=labels,
        net_mean_torque=_net_mean(system, load))


def frequency_response(system: System, omegas, station: str, amplitude: complex = 1.0, *,
                       damping=None, method: str = "direct",
                       modes: int | None = None) -> ResponseResult:
    """Response to one harmonic torque at one station over a list of frequencies.

    Parameters
    ----------
    system : System
        The assembled train.
    omegas : array_like
        Excitation frequencies, rad/s (they become the ``speeds`` of the result, with
        the single order 1).
    station : str
        The excited station.
    amplitude : complex, optional
        Torque amplitude, N*m (default 1: the result's ``angle`` is the receptance,
        rad/(N*m)).
    damping : RayleighDamping or ModalDamping, optional
        System-level damping.
    method : str, optional
        ``"direct"`` or ``"modal"``.
    modes : int, optional
        Modes kept by the modal method.

    Returns
    -------
    ResponseResult
        One order (1); ``speeds`` are the frequencies.
    """
    w = np.asarray(omegas, dtype=float).reshape(-1)
    j = system.station_index(station)
    tq = np.zeros((w.size, 1, len(system.stations)), complex)
    tq[:, 0, j] = amplitude
    load = HarmonicLoad(w, np.array([1.0]), tq, tuple(system.stations))
    return harmonic_response(system, load, damping=damping, method=method, modes=modes)


# ---------------------------------------------------------------------- modal solver
class _ModalSolver:
    """Superposition of undamped modes (condensed)."""

    def __init__(self, op: _Operator, modes: int | None):
        sysm = op.system
        massless = op.mq == 0
        if np.any(massless):
            touched = np.zeros(op.nq + 1, bool)
            var = np.zeros(op.k0.size, bool)
            var[[e for e, _ in op.varying]] = True
            damped = (op.c0 != 0) | var
            touched[op.ia[damped]] = True
            touched[op.ib[damped]] = True
            prop_q = np.zeros(op.nq, bool)
            prop_q[op.col[[i for i, _ in op.prop]]] = True
            if (np.any(touched[:-1] & massless) or np.any(op.cq[massless] != 0)
                    or np.any(prop_q & massless)):
                raise AnalysisError(
                    "method='modal' condenses massless stations statically, which is exact "
                    "only when no damping or frequency-dependent element is attached to "
                    "them; use method='direct'")
        Phi, om, _ = _modal_basis(sysm, modes)
        self.op, self.Phi, self.om = op, Phi, om
        # Static part of a torque on a massless coordinate: the modes span only the
        # condensed motion q = E q_kept, in which a massless coordinate follows its
        # neighbours; a torque acting on it also twists its own springs by
        # K_mm^-1 F_m (masters held).  Exact: no inertia or damping acts there.
        self.mless = np.flatnonzero(massless)
        self.lu = None
        if self.mless.size:
            from scipy.sparse.linalg import splu

            K = sp.csc_matrix(sysm.K)
            self.lu = splu(sp.csc_matrix(K[self.mless][:, self.mless]))
        Phi_p = np.concatenate([Phi, np.zeros((1, Phi.shape[1]))], axis=0)
        self.V = op.ua[:, None] * Phi_p[op.ia] + op.ub[:, None] * Phi_p[op.ib]  # (ne, nm)
        Cs = (Phi * op.cq[:, None]).T @ Phi
        if op.Cm is not None:
            Cs = Cs + Phi.T @ op.Cm @ Phi
        self.Cs = Cs
        const = ~op.var_mask
        Vc = self.V[const]
        self.Kp = (Vc * op.k0[const, None]).T @ Vc  # projected constant stiffness
        Cel = (Vc * op.c0[const, None]).T @ Vc
        self.Cp = Cs + Cel  # projected constant damping (stations, modal, elements)
        self.Vvar = [(e, self.V[e]) for e in np.flatnonzero(op.var_mask)]
        Ctot = Cs + (self.V * op.c0[:, None]).T @ self.V
        off = Ctot - np.diag(np.diag(Ctot))
        scale = max(np.abs(Ctot).max(), 1e-300)
        self.diagonal = (not op.varying and not op.prop
                         and np.abs(off).max() <= 1e-12 * scale)
        self.cdiag = np.diag(Ctot)

    def solve(self, w, Fq, k, d, cq_extra=None):
        # real @ real products: numpy's complex @ float matmul does not use BLAS
        f = Fq.real @ self.Phi + 1j * (Fq.imag @ self.Phi)  # (N, nm)
        if self.diagonal:
            den = self.om**2 - (w * w)[:, None] + 1j * w[:, None] * self.cdiag
            with np.errstate(divide="ignore", invalid="ignore"):
                y = f / den
        else:
            nm = self.Phi.shape[1]
            A = np.empty((w.size, nm, nm), complex)
            np.subtract(self.Kp[None], (w * w)[:, None, None] * np.eye(nm)[None], out=A.real)
            np.multiply(w[:, None, None], self.Cp[None], out=A.imag)
            for e, v in self.Vvar:
                z = k[:, e] + 1j * d[:, e]
                A += z[:, None, None] * np.outer(v, v)[None]
            if cq_extra is not None:
                wc = w[:, None] * cq_extra  # (N, nq)
                A += 1j * ((self.Phi.T[None] * wc[:, None, :]) @ self.Phi[None])
            if self.op.rigid:
                A[w == 0] = np.eye(self.Phi.shape[1])
            y = np.linalg.solve(A, f[..., None])[..., 0]
        if self.op.rigid:
            y[w == 0] = np.nan
        q = y.real @ self.Phi.T + 1j * (y.imag @ self.Phi.T)
        if self.lu is not None:
            Fm = Fq[:, self.mless]
            if np.any(Fm != 0):
                q[:, self.mless] += (self.lu.solve(np.ascontiguousarray(Fm.real.T))
                                     + 1j * self.lu.solve(np.ascontiguousarray(Fm.imag.T))).T
        return q


# ------------------------------------------------------------------- post-processing
def _stress_factor(system: System) -> np.ndarray:
    """``scf / Zp`` of every element, 1/m^3 (NaN for meshes and shafts without diameter)."""
    factor = np.full(len(system.elements), np.nan)
    shafts = system.train.shafts
    # assemble() makes the shafts the first elements, in model order
    nan = float("nan")
    factor[:len(shafts)] = [nan if p.diameter is None else p.scf / p.polar_modulus
                            for p in shafts]
    return factor


def _rigid_mesh_weights(system: System):
    """Weights giving each rigid mesh's torque from the station force balance.

    For a rigid mesh ``from`` a, ``to`` b with ratio n (speed a / speed b), cut the
    tree at the mesh and let S be the part on b's side.  A rotation of S proportional
    to the speeds (``rho_s = speed_s / speed_b``) twists no element inside S, so its
    virtual work gives the mesh torque referred to the ``from`` side::

        T_mesh = -(1/n) sum_{s in S} rho_s g_s,
        g_s = tau_s - J_s theta_s'' - c_s theta_s' - (B^T T_el)_s,

    (``B^T T_el``: the restoring torques of the elements on the stations; only elements
    to ground inside S contribute).  Modal damping ratios belong to no station and are
    not included.  Sign: as for a flexible mesh, positive when the ``from`` gear leads.

    Returns
    -------
    W : numpy.ndarray, shape (n_stations, n_rigid)
    rigid_cols, flex_cols : list of int
        Gear indices of rigid / flexible meshes.
    flex_el : list of int
        Element index of each flexible mesh.
    """
    train = system.train
    st = system.station_map
    rigid_cols, flex_cols, flex_el = [], [], []
    rigid = []
    for g_i, g in enumerate(train.gears):
        if g.rigid:
            rigid_cols.append(g_i)
            rigid.append(g)
        else:
            flex_cols.append(g_i)
            flex_el.append(system.element_index(g.name))
    W = np.zeros((len(system.stations), len(rigid)))
    if not rigid:
        return W, rigid_cols, flex_cols, flex_el
    adj: dict[str, list[tuple[str, str]]] = {n: [] for n in system.stations}
    for c in train.connections:
        if GROUND in (c.from_, c.to):
            continue
        adj[c.from_].append((c.to, c.name))
        adj[c.to].append((c.from_, c.name))
    ratio = system.speed_ratio
    for col, g in enumerate(rigid):
        seen = {g.to}
        stack = [g.to]
        while stack:
            a = stack.pop()
            for b, via in adj[a]:
                if via == g.name or b in seen:
                    continue
                seen.add(b)
                stack.append(b)
        b0 = st[g.to]
        for s in seen:
            i = st[s]
            W[i, col] = -(ratio[i] / ratio[b0]) / g.ratio
    return W, rigid_cols, flex_cols, flex_el


def _net_mean(system: System, load: HarmonicLoad) -> np.ndarray:
    """Net mean torque referred to the reference shaft, N*m, per speed.

    ``sum_s rho_s mean_s``; a net below ``1e-12`` of the gross ``sum_s |rho_s mean_s|``
    is round-off of a balanced train (e.g. a ``balance`` load) and reported as 0.
    """
    if load.mean is None:
        return np.zeros(len(load.speeds))
    rho = np.asarray(system.speed_ratio, float)[_load_index(system, load)]
    return _balanced(np.asarray(load.mean, float), rho)


def _balanced(mean: np.ndarray, rho: np.ndarray) -> np.ndarray:
    """``mean @ rho``, with a net below 1e-12 of the gross set to 0 (round-off)."""
    net = mean @ rho
    gross = np.abs(mean) @ np.abs(rho)
    return np.where(np.abs(net) <= 1e-12 * gross, 0.0, net)


def _load_index(system: System, load: HarmonicLoad) -> np.ndarray:
    """Indices of the load's stations among the system's (one dict, no list search)."""
    if tuple(load.stations) == tuple(system.stations):
        return np.arange(len(system.stations))
    st = system.station_map
    try:
        return np.array([st[s] for s in load.stations], dtype=int)
    except KeyError as exc:
        raise ModelError(f"the load acts on {exc.args[0]!r}, which is no station of "
                         "the system") from None


def _station_indices(system: System, names) -> np.ndarray:
    """Indices of the named stations (one dict, no list search)."""
    st = system.station_map
    try:
        return np.array([st[s] for s in names], dtype=int)
    except (KeyError, TypeError) as exc:
        raise ModelError(f"no station named {exc.args[0]!r}") from None


def _mean_tree(system: System):
    """The topology for the static mean torques, or None if it is not a tree.

    Nodes are the stations and ground; edges every element (shafts, flexible meshes)
    and rigid mesh.  An element to ground without stiffness (a dashpot) carries no
    mean torque and is left out.  The train is statically determinate when these edges
    form a tree (at most one tie to ground); the torque of every edge is then the sum
    of the mean torques on one side of it.

    Returns
    -------
    dict or None
        ``root`` (the ground node ``n`` or the reference station), ``pos`` and
        ``size`` (each node's place in the depth-first preorder and its subtree's
        size: the subtree is ``order[pos:pos + size]``), ``order``, and per edge:
        ``kind`` (0 element, 1 rigid mesh), ``col`` (element or gear index),
        ``child`` (the end away from the root), ``child_is_to``, ``rho_from`` (speed
        ratio of the ``from`` side; the ``to`` side's for a shaft from ground).
    """
    from scipy.sparse.csgraph import depth_first_order

    n = len(system.stations)
    st = system.station_map
    rho = np.asarray(system.speed_ratio, float)
    arr = system.element_arrays
    ea, eb = (np.where(arr[k] < 0, n, arr[k]) for k in ("from", "to"))  # ground: node n
    er, ek = arr["ratio"], arr["stiffness"]
    use = ~(((ea == n) | (eb == n)) & (ek == 0))  # a dashpot to ground carries none
    rigid = [(g_i, g) for g_i, g in enumerate(system.train.gears) if g.rigid]
    ga = np.array([st[g.from_] for _, g in rigid], int)  # (gears never touch ground)
    gb = np.array([st[g.to] for _, g in rigid], int)
    ends = np.concatenate([np.stack([ea[use], eb[use]], axis=1),
                           np.stack([ga, gb], axis=1)])
    kind = np.concatenate([np.zeros(int(use.sum()), int), np.ones(len(rigid), int)])
    col = np.concatenate([np.flatnonzero(use), np.array([g_i for g_i, _ in rigid], int)])
    ratio = np.concatenate([er[use], np.array([g.ratio for _, g in rigid], float)])
    ab = ends.reshape(-1, 2)
    grounded = bool(np.any(ab == n))
    nodes = n + 1 if grounded else n
    if len(ends) != nodes - 1:
        return None
    A = sp.csr_matrix((np.arange(1, len(ends) + 1, dtype=float), (ab[:, 0], ab[:, 1])),
                      shape=(n + 1, n + 1))
    A = (A + A.T).tocsr()
    root = n if grounded else st[system.train.reference_station]
    order, pred = depth_first_order(A, root, directed=False, return_predecessors=True)
    if order.size != nodes:
        return None
    pos = np.full(n + 1, -1)
    pos[order] = np.arange(order.size)
    size = _subtree_sizes(order, pred, n + 1)
    child = np.where(pos[ab[:, 0]] > pos[ab[:, 1]], ab[:, 0], ab[:, 1])
    rho_g = np.concatenate([rho, [0.0]])
    rho_from = np.where(ab[:, 0] == n, rho_g[ab[:, 1]] * np.asarray(ratio, float),
                        rho_g[ab[:, 0]])
    return {"root": root, "grounded": grounded, "order": order, "pos": pos, "size": size,
            "kind": kind, "col": col, "child": child,
            "child_is_to": child == ab[:, 1], "rho_from": rho_from}


def _subtree_sizes(order: np.ndarray, pred: np.ndarray, nodes: int) -> np.ndarray:
    """Size of every node's subtree from a depth-first preorder and its predecessors.

    Reverse preorder visits children before parents: one pass, O(N), on Python lists
    (a numpy scalar access per node costs several times more).
    """
    size = [1] * nodes
    par = pred.tolist()
    for v in order[:0:-1].tolist():
        size[par[v]] += size[v]
    return np.asarray(size, dtype=int)


def _mean_torque(system: System, op: _Operator, load: HarmonicLoad, W, rigid_cols,
                 flex_cols, flex_el):
    """Static element and mesh torques from the mean torques of drivers and loads.

    For a tree (see :func:`_mean_tree`) the torque of an edge is the sum of the mean
    torques on its side away from the root, referred through the speed ratios:
    cutting edge ``e`` (``from`` a) and rotating the part ``S`` beyond it by the speed
    ratios twists nothing in ``S``, so ``T_e = -+ sum_{s in S} rho_s g_s / rho_a`` (minus
    when ``S`` holds the ``to`` end).  ``g_s = tau_s - J_s rho_s alpha`` with the
    rigid-body acceleration ``alpha = net / sum_s J_s rho_s^2`` of a free train whose
    mean torques do not balance (d'Alembert; ``alpha = 0`` when tied to ground or when
    ``net = 0``, the steady operating point).  One cumulative sum over the depth-first
    order gives every subtree at every speed: O(n) per speed.  A statically
    indeterminate train (ties to ground at both ends, parallel elements) is solved on
    the stiffness matrix instead.
    """
    ns = len(load.speeds)
    ne = len(system.elements)
    ng = len(system.train.gears)
    mean = np.zeros((ns, ne))
    gmean = np.zeros((ns, ng))
    if load.mean is None:
        return mean, gmean
    tau = np.zeros((ns, len(system.stations)))
    tau[:, _load_index(system, load)] = np.asarray(load.mean, dtype=float)
    topo = _mean_tree(system)
    if topo is None:
        return _mean_torque_stiffness(system, op, tau, W, rigid_cols, flex_cols, flex_el)
    n = len(system.stations)
    rho = np.asarray(system.speed_ratio, float)
    J = np.asarray(system.station_inertia, float)
    if topo["grounded"]:
        alpha = np.zeros(ns)
    else:
        net = _balanced(tau, rho)
        jr = float(J @ rho**2)
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = np.where(net == 0, 0.0, net / jr) if jr > 0 else \
                np.where(net == 0, 0.0, np.nan)
    # stations along the first axis: the gathers below take whole rows
    u = np.zeros((n + 1, ns))
    u[:n] = rho[:, None] * (tau.T - np.outer(J * rho, alpha))
    cs = np.zeros((topo["order"].size + 1, ns))
    np.cumsum(u[topo["order"]], axis=0, out=cs[1:])
    c = topo["child"]
    p0 = topo["pos"][c]
    U = cs[p0 + topo["size"][c]] - cs[p0]
    T = (np.where(topo["child_is_to"][:, None], -U, U) / topo["rho_from"][:, None]
         + 0.0).T  # + 0.0: no -0 in the output
    k = topo["kind"]
    mean[:, topo["col"][k == 0]] = T[:, k == 0]
    gmean[:, topo["col"][k == 1]] = T[:, k == 1]
    if flex_cols:
        gmean[:, flex_cols] = mean[:, flex_el]
    return mean, gmean


def _mean_torque_stiffness(system: System, op: _Operator, tau, W, rigid_cols, flex_cols,
                           flex_el):
    """Static torques of a statically indeterminate train from ``K q = f`` (d'Alembert
    for a net torque: each free group accelerates as a rigid body)."""
    import scipy.linalg as sla

    ns = tau.shape[0]
    mean = np.zeros((ns, len(system.elements)))
    gmean = np.zeros((ns, len(system.train.gears)))
    f = np.zeros((ns, op.nq))
    np.add.at(f.T, op.col, (tau * op.fac).T)
    K = system.K.toarray()
    Mq = op.mq
    acc = np.zeros_like(f)
    if system.rigid_body_count:
        R = sla.null_space(K, rcond=1e-10)
        MR = R.T @ (Mq[:, None] * R)
        acc = (R @ np.linalg.solve(MR, R.T @ f.T)).T
    f_el = f - acc * Mq
    q = np.linalg.lstsq(K, f_el.T, rcond=None)[0].T
    tw = op.twist(q)
    tq = op.k0 * tw
    mean[:] = tq
    if rigid_cols:
        th_acc = acc[:, op.col] * op.fac
        G = tau - op.J * th_acc - (system.B.T @ tq.T).T
        gmean[:, rigid_cols] = G @ W
    if flex_cols:
        gmean[:, flex_cols] = tq[:, flex_el]
    return mean, gmean
