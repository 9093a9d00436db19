"""The result of a time-domain simulation.

This module fixes the arrays every integrator returns and the JSON contract of
``torsion simulate --json`` (see docs/transient.md)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SOLVER_KEYS = ("method", "steps", "rejected_steps", "rtol", "atol")
"""The keys of ``solver`` in the JSON (the issue's contract; an integrator may keep more
statistics in :attr:`TransientResult.solver`, and the NPZ file stores them all)."""


@dataclass(frozen=True, eq=False)
class TransientResult:
    """Time histories of one scenario on a uniform output grid.

    Parameters
    ----------
    scenario : str
        The scenario's name.
    time_s : numpy.ndarray, shape (n_t,)
        Output times, s (uniform, ``1 / sample_rate`` apart, from 0 to ``duration``).
    stations : tuple of str
        Station names (the model's inertias), in model order.
    angle_rad : numpy.ndarray, shape (n_t, n_stations)
        Absolute angle of each station, rad, in its own shaft's sense.
    speed_rad_s : numpy.ndarray, shape (n_t, n_stations)
        Absolute speed of each station, rad/s.
    elements : tuple of str
        Shafts, couplings and flexible meshes, in model order.
    torque_n_m : numpy.ndarray, shape (n_t, n_elements)
        Torque each element transmits (spring + damper + nonlinear law), N*m,
        referred to its ``from`` side.
    energy : dict
        ``input_j`` (net work of drives, loads and excitations), ``kinetic_j`` and
        ``strain_j`` (change from start to end), ``dissipated_j`` and ``residual_j``
        (= input - kinetic - strain - dissipated), all J.
    solver : dict
        ``method``, ``steps``, ``rejected_steps``, ``rtol``, ``atol``.
    reference_station : str
        The station whose speed defines the train's speed (its speed ratio is 1).
    speed_ratio : numpy.ndarray, shape (n_stations,)
        Nominal speed of each station over the reference station's.
    events : tuple of dict, optional
        What happened when: ``{"time_s", "kind", "element"}`` (contact, separation,
        stick, slip, lock-up, a scenario event).
    lateral : object, optional
        The lateral part of a coupled flexural-torsional run of a rotor
        (:class:`torsion.rotor.coupled_result.LateralHistory`), else None.
    """

    scenario: str
    time_s: np.ndarray
    stations: tuple
    angle_rad: np.ndarray
    speed_rad_s: np.ndarray
    elements: tuple
    torque_n_m: np.ndarray
    energy: dict
    solver: dict
    reference_station: str
    speed_ratio: np.ndarray
    events: tuple = field(default=())
    lateral: object = None

    def peaks(self) -> dict:
        """Largest and smallest torque of every element and when they occur.

        Returns
        -------
        dict
            ``{element: {"max_n_m", "max_time_s", "min_n_m", "min_time_s"}}``.
        """
        tq = np.asarray(self.torque_n_m, float)
        if tq.size == 0:
            return {}
        imax = np.argmax(tq, axis=0)
        imin = np.argmin(tq, axis=0)
        cols = np.arange(tq.shape[1])
        t = np.asarray(self.time_s, float)
        return {name: {"max_n_m": float(tq[imax[j], j]), "max_time_s": float(t[imax[j]]),
                       "min_n_m": float(tq[imin[j], j]), "min_time_s": float(t[imin[j]])}
                for j, name in zip(cols, self.elements, strict=False)}

    # ------------------------------------------------------------- selection
    def select(self, stations=None, elements=None) -> tuple[list, list]:
        """Indices of the chosen stations and elements (default: all).

        Parameters
        ----------
        stations, elements : sequence of str, optional
            Names; ``None`` for all of them.

        Returns
        -------
        (list of int, list of int)

        Raises
        ------
        ModelError
            For a name that is not in the result (with the closest one).
        """
        return (_indices(self.stations, stations, "station"),
                _indices(self.elements, elements, "element"))

    def to_json(self, stations=None, elements=None, order_cuts=None) -> dict:
        """The ``torsion simulate --json`` document.

        Parameters
        ----------
        stations, elements : sequence of str, optional
            Stations and elements whose time histories are included (default: all);
            ``peaks`` always holds every element.
        order_cuts : OrderCuts, optional
            Added as ``order_cuts`` (:meth:`OrderCuts.to_json`).

        Returns
        -------
        dict
            ``time_s``, ``stations`` {name: {``angle_rad``, ``speed_rad_s``}},
            ``elements`` {name: {``torque_n_m``}}, ``energy``, ``peaks``, ``solver``
            (the keys of :data:`SOLVER_KEYS`) and ``order_cuts``.
        """
        si, ei = self.select(stations, elements)
        a = np.asarray(self.angle_rad, float)
        w = np.asarray(self.speed_rad_s, float)
        tq = np.asarray(self.torque_n_m, float)
        d = {
            "time_s": np.asarray(self.time_s, float).tolist(),
            "stations": {self.stations[i]: {"angle_rad": a[:, i].tolist(),
                                            "speed_rad_s": w[:, i].tolist()} for i in si},
            "elements": {self.elements[j]: {"torque_n_m": tq[:, j].tolist()} for j in ei},
            "energy": {k: float(v) for k, v in self.energy.items()},
            "peaks": self.peaks(),
            "solver": {k: v for k, v in _plain(self.solver).items() if k in SOLVER_KEYS},
        }
        if order_cuts is not None:
            d["order_cuts"] = order_cuts.to_json()
        if self.lateral is not None:  # a coupled rotor run (docs/rotor.md)
            d.update(self.lateral.to_json())
        return d

    # ----------------------------------------------------------------- files
    def csv_header(self, stations=None, elements=None) -> list:
        """Column names of :meth:`to_csv`, each with its unit.

        Parameters
        ----------
        stations, elements : sequence of str, optional
            Chosen items (default: all).

        Returns
        -------
        list of str
            ``time_s``, then ``"NAME angle_rad"`` and ``"NAME speed_rad_s"`` per station
            and ``"NAME torque_n_m"`` per element.
        """
        si, ei = self.select(stations, elements)
        lat = ([] if self.lateral is None else  # a coupled rotor run: its orbits
               [f"{s} {q}" for s in self.lateral.stations
                for q in ("x_m", "y_m", "radius_m")])
        return (["time_s"]
                + [f"{self.stations[i]} {q}" for i in si for q in ("angle_rad",
                                                                  "speed_rad_s")]
                + [f"{self.elements[j]} torque_n_m" for j in ei] + lat)

    def to_csv(self, path, stations=None, elements=None):
        """Write the time histories as one CSV table (one row per output time).

        Parameters
        ----------
        path : str or pathlib.Path
            The file (its folder is created if missing).
        stations, elements : sequence of str, optional
            Chosen items (default: all).

        Returns
        -------
        pathlib.Path
            The file; the header names each column's unit (:meth:`csv_header`), as the
            CSV files of ``torsion response`` do; values SI, 10 significant digits.
        """
        from pathlib import Path

        si, ei = self.select(stations, elements)
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        a = np.asarray(self.angle_rad, float)[:, si]
        w = np.asarray(self.speed_rad_s, float)[:, si]
        cols = [np.asarray(self.time_s, float)[:, None]]
        aw = np.empty((a.shape[0], 2 * len(si)))
        aw[:, 0::2], aw[:, 1::2] = a, w
        cols += [aw, np.asarray(self.torque_n_m, float)[:, ei]]
        if self.lateral is not None:
            L = self.lateral
            xyr = np.empty((a.shape[0], 3 * len(L.stations)))
            xyr[:, 0::3], xyr[:, 1::3], xyr[:, 2::3] = L.x_m, L.y_m, L.radius_m
            cols.append(xyr)
        table = np.hstack(cols)
        header = ",".join(_csv_field(h) for h in self.csv_header(stations, elements))
        np.savetxt(p, table, fmt="%.10g", delimiter=",", header=header, comments="",
                   encoding="utf-8")
        return p

    def to_npz(self, path, stations=None, elements=None, order_cuts=None):
        """Write the arrays to a NumPy ``.npz`` file (compressed).

        Parameters
        ----------
        path : str or pathlib.Path
            The file (its folder is created if missing).
        stations, elements : sequence of str, optional
            Chosen items (default: all).
        order_cuts : OrderCuts, optional
            Also stored: ``order_cut_orders``, ``order_cut_speed_rpm``,
            ``order_cut_stations``/``order_cut_station_amplitude_rad`` (windows x orders
            x stations) and ``order_cut_elements``/``order_cut_element_amplitude_n_m``.

        Returns
        -------
        pathlib.Path
            With arrays ``time_s``, ``stations``, ``angle_rad`` and ``speed_rad_s``
            (times x stations), ``elements``, ``torque_n_m``, ``speed_ratio``,
            ``reference_station``, ``scenario``, ``energy_<key>`` (J) and
            ``solver_<key>``.
        """
        from pathlib import Path

        si, ei = self.select(stations, elements)
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        arrays = {
            "scenario": np.array(self.scenario),
            "time_s": np.asarray(self.time_s, float),
            "stations": np.array([self.stations[i] for i in si], dtype=str),
            "angle_rad": np.asarray(self.angle_rad, float)[:, si],
            "speed_rad_s": np.asarray(self.speed_rad_s, float)[:, si],
            "speed_ratio": np.asarray(self.speed_ratio, float)[si],
            "elements": np.array([self.elements[j] for j in ei], dtype=str),
            "torque_n_m": np.asarray(self.torque_n_m, float)[:, ei],
            "reference_station": np.array(self.reference_station),
        }
        arrays.update({f"energy_{k}": np.array(float(v)) for k, v in self.energy.items()})
        arrays.update({f"solver_{k}": np.array(v) for k, v in _plain(self.solver).items()})
        if self.lateral is not None:
            arrays.update(self.lateral.arrays())
        if order_cuts is not None:
            arrays.update({
                "order_cut_orders": np.asarray(order_cuts.orders, float),
                "order_cut_speed_rpm": np.asarray(order_cuts.speed_rpm, float),
                "order_cut_stations": np.array(order_cuts.stations, dtype=str),
                "order_cut_station_amplitude_rad": order_cuts.station_amplitude,
                "order_cut_elements": np.array(order_cuts.elements, dtype=str),
                "order_cut_element_amplitude_n_m": order_cuts.element_amplitude})
        with p.open("wb") as fh:
            np.savez_compressed(fh, **arrays)
        return p

    def write(self, path, stations=None, elements=None, order_cuts=None):
        """Write a ``.csv`` (:meth:`to_csv`) or ``.npz`` (:meth:`to_npz`) file.

        Parameters
        ----------
        path : str or pathlib.Path
            The file; its suffix picks the format.
        stations, elements : sequence of str, optional
            Chosen items (default: all).
        order_cuts : OrderCuts, optional
            Stored in a ``.npz`` file (a CSV holds the time histories only).

        Returns
        -------
        pathlib.Path

        Raises
        ------
        TorsionError
            For another suffix.
        """
        from pathlib import Path

        from ...errors import TorsionError

        suffix = Path(path).suffix.lower()
        if suffix == ".csv":
            return self.to_csv(path, stations, elements)
        if suffix == ".npz":
            return self.to_npz(path, stations, elements, order_cuts)
        raise TorsionError(f"{path}: cannot write a time history as "
                           f"{suffix or 'a file without a suffix'!s}; use .csv or .npz")

    def prominent(self, stations: int = 1, elements: int = 1) -> tuple[list, list]:
        """The stations that vibrate most and the elements with the largest peak torque.

        Parameters
        ----------
        stations : int, optional
            How many stations besides the reference station (by the range of
            :meth:`vibratory_angle`).
        elements : int, optional
            How many elements (by ``max |torque|``).

        Returns
        -------
        (list of str, list of str)
            The reference station first, then the others; the elements, largest first.
        """
        va = self.vibratory_angle()
        rng = (np.ptp(va, axis=0) if va.size else np.zeros(len(self.stations)))
        r = list(self.stations).index(self.reference_station)
        rng[r] = -np.inf
        order = [int(i) for i in np.argsort(-rng, kind="stable")[:stations] if i != r]
        tq = np.asarray(self.torque_n_m, float)
        big = np.max(np.abs(tq), axis=0) if tq.size else np.zeros(len(self.elements))
        el = [self.elements[int(j)] for j in np.argsort(-big, kind="stable")[:elements]]
        return [self.reference_station] + [self.stations[i] for i in order], el

    # ------------------------------------------------------------- analyses
    def vibratory_angle(self) -> np.ndarray:
        """Each station's angle minus the rigid rotation ``speed_ratio * reference angle``.

        Returns
        -------
        numpy.ndarray, shape (n_t, n_stations)
            rad (the twist of each station from the reference station, referred by the
            speed ratio; zero for the reference station itself).
        """
        a = np.asarray(self.angle_rad, float)
        r = list(self.stations).index(self.reference_station)
        return a - np.asarray(self.speed_ratio, float)[None, :] * a[:, [r]]

    def mean_speed(self, revolutions: int = 2) -> np.ndarray:
        """The reference station's mean speed over cycles of ``revolutions`` turns
        (:func:`torsion.analysis.transient.orders.mean_speed`).

        Parameters
        ----------
        revolutions : int, optional
            Turns per cycle (2: a four-stroke cycle).

        Returns
        -------
        numpy.ndarray, shape (n_t,)
            rad/s; NaN outside the first and last cycle pulse.
        """
        from .orders import mean_speed

        return mean_speed(self, revolutions)

    def order_cuts(self, orders, **options):
        """Order cuts of this run (:func:`torsion.analysis.transient.orders.order_cuts`).

        Parameters
        ----------
        orders : sequence of float
            Orders of the reference speed.
        **options
            ``stations``, ``elements``, ``revolutions``, ``window``,
            ``samples_per_revolution``.

        Returns
        -------
        OrderCuts
        """
        from .orders import order_cuts

        return order_cuts(self, orders, **options)

    def plot(self, kind: str = "torque", ax=None, **kwargs):
        """A figure of this run; see :mod:`torsion.plot.transient`.

        Parameters
        ----------
        kind : {"torque", "speed", "waterfall"}, optional
            Element torques against time, station speeds against time, or the colour map
            of order against speed of one item (``item=``, default the element with the
            largest peak torque; ``max_order=``, default 12).
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.
        **kwargs
            Passed on (``elements=``, ``stations=``, ``item=`` ...).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ...plot import transient as tp

        funcs = {"torque": tp.plot_torques, "speed": tp.plot_speeds,
                 "waterfall": tp.plot_waterfall}
        if kind not in funcs:
            from ...errors import ModelError, did_you_mean

            raise ModelError(f"plot kind must be one of {', '.join(funcs)}, got {kind!r}"
                             + did_you_mean(kind, funcs))
        if kind == "waterfall":
            from .orders import order_spectrum

            item = kwargs.pop("item", None) or self.prominent(0, 1)[1][0]
            spec = order_spectrum(self, item, max_order=kwargs.pop("max_order", 12.0))
            return tp.plot_waterfall(spec, ax=ax, scenario=self.scenario, **kwargs)
        return funcs[kind](self, ax=ax, **kwargs)


def _indices(names, chosen, kind: str) -> list:
    """Indices of ``chosen`` in ``names`` (all when None), one clear error otherwise."""
    from .orders import _indices as idx

    return idx(names, chosen, kind)


def _plain(d: dict) -> dict:
    """A dict with numpy scalars turned into Python numbers (for JSON)."""
    out = {}
    for k, v in dict(d).items():
        if isinstance(v, np.generic):
            v = v.item()
        out[k] = v
    return out


def _csv_field(text: str) -> str:
    """A CSV header field, quoted when it holds a comma or a quote."""
    if any(c in text for c in ',"\n'):
        return '"' + text.replace('"', '""') + '"'
    return text
