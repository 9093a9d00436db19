"""The lateral part of a coupled transient: orbits, criticals, the torsional measure.

:class:`LateralHistory` is ``TransientResult.lateral`` of a run of
:func:`torsion.rotor.coupled_sim.simulate_coupled`; :meth:`LateralHistory.to_json`
gives the keys it adds to ``torsion simulate --json`` (docs/rotor.md):

* ``x_m``, ``y_m``, ``radius_m``: ``{station: [..]}``, the geometric centre of every
  ``[[disk]]`` station (disks and bearing positions) on the output grid;
* ``mass_centre_radius_m``: ``{disk: [..]}``, the distance of the mass centre from the
  axis, for every disk with mass;
* ``criticals``: ``[{"station", "speed_rad_s", "radius_m"}]``, each disk's own speed at
  its largest geometric-centre radius during the start-up, and that radius (seed 004's
  omega_kr and A_kr); empty for a run without a start-up;
* ``torsional_velocity_range_rad_s``: ``{station: {"start_up", "steady"}}``, the range
  (max - min) of each torsional station's speed relative to the drive during the
  start-up and after it (seed 004's measure of torsional vibration velocity; ``null``
  for a phase of fewer than two samples);
* ``drive_torque_n_m`` (the drive's reaction torque) and ``start_up_end_s``.

The start-up ends when the drive's speed first reaches the lowest speed it has from
its first maximum on (for a ramp to a constant speed: the end of the ramp; for seed
004's ramp followed by a speed oscillation below the top speed: the first time the
ramp reaches the oscillation's lowest speed).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, eq=False)
class LateralHistory:
    """Lateral time histories and summary figures of a coupled run.

    Parameters
    ----------
    stations : tuple of str
        The ``[[disk]]`` stations.
    x_m, y_m, radius_m : numpy.ndarray, shape (n_t, n_stations)
        Geometric centre of each station and its distance from the axis, m.
    mass_centre_radius_m : dict
        ``{disk: array (n_t,)}`` for the disks with mass, m.
    criticals : list of dict
        ``{"station", "speed_rad_s", "radius_m"}`` per disk with mass.
    torsional_velocity_range_rad_s : dict
        ``{station: {"start_up", "steady"}}``, rad/s (None for an empty phase).
    drive_torque_n_m : numpy.ndarray, shape (n_t,)
        The drive's reaction torque (0 without a drive), N*m.
    relative_speed_rad_s : numpy.ndarray, shape (n_t, n_torsional)
        Each torsional station's speed minus the drive's.
    start_up_end_s : float
        End of the start-up phase, s.
    station_speed_rad_s : dict
        ``{station: array}``: each ``[[disk]]`` station's own speed (the drive's for a
        station without a torsional angle).
    relative_angle_rad : numpy.ndarray, shape (n_t, n_torsional)
        Each torsional station's angle minus the drive's (the reference rotation's).
    tilt_rad : numpy.ndarray, shape (n_t, n_stations)
        Each station's tilt ``hypot(a, b)`` (the slopes of its axis), rad.
    """

    stations: tuple
    x_m: np.ndarray
    y_m: np.ndarray
    radius_m: np.ndarray
    mass_centre_radius_m: dict
    criticals: list
    torsional_velocity_range_rad_s: dict
    drive_torque_n_m: np.ndarray
    relative_speed_rad_s: np.ndarray
    start_up_end_s: float
    station_speed_rad_s: dict = field(default_factory=dict)
    relative_angle_rad: np.ndarray | None = None
    tilt_rad: np.ndarray | None = None

    def to_json(self) -> dict:
        """The keys this part adds to the ``torsion simulate --json`` document."""
        return {
            "x_m": {s: self.x_m[:, i].tolist() for i, s in enumerate(self.stations)},
            "y_m": {s: self.y_m[:, i].tolist() for i, s in enumerate(self.stations)},
            "radius_m": {s: self.radius_m[:, i].tolist()
                         for i, s in enumerate(self.stations)},
            "mass_centre_radius_m": {k: np.asarray(v, float).tolist()
                                     for k, v in self.mass_centre_radius_m.items()},
            "criticals": [dict(c) for c in self.criticals],
            "torsional_velocity_range_rad_s": {
                k: dict(v) for k, v in self.torsional_velocity_range_rad_s.items()},
            "drive_torque_n_m": np.asarray(self.drive_torque_n_m, float).tolist(),
            "start_up_end_s": float(self.start_up_end_s),
        }

    def arrays(self) -> dict:
        """The arrays for a ``.npz`` file (``lateral_stations``, ``x_m`` ...)."""
        out = {"lateral_stations": np.array(self.stations, dtype=str),
               "x_m": self.x_m, "y_m": self.y_m, "radius_m": self.radius_m,
               "drive_torque_n_m": np.asarray(self.drive_torque_n_m, float)}
        for k, v in self.mass_centre_radius_m.items():
            out[f"mass_centre_radius_m_{k}"] = np.asarray(v, float)
        return out


def start_up_end(w: np.ndarray) -> int:
    """Index of the end of the start-up of a drive speed history (see the module).

    Parameters
    ----------
    w : numpy.ndarray
        The drive's speed on the output grid, rad/s.

    Returns
    -------
    int
        0 for a run without a start-up (a constant or falling speed).
    """
    w = np.asarray(w, float)
    if w.size < 2 or np.ptp(w) == 0:
        return 0
    top = np.max(w)
    i_top = int(np.argmax(w >= top))
    low = np.min(w[i_top:])
    return int(np.argmax(w >= low))


def _range(x: np.ndarray):
    return float(np.ptp(x)) if x.size >= 2 else None


def lateral_history(cm, t, Q, TH, W, R, drive_w, run, U=None) -> LateralHistory:
    """The :class:`LateralHistory` of a run's sampled states.

    Parameters
    ----------
    cm : CoupledModel
        The model.
    t : numpy.ndarray
        Output times, s.
    Q : numpy.ndarray, shape (n_t, nl)
        Lateral coordinates.
    TH, W : numpy.ndarray, shape (n_t, nt)
        Absolute torsional angles and speeds.
    R : numpy.ndarray
        The drive's torque.
    drive_w : numpy.ndarray
        The drive's (or reference) speed.
    run : object
        The run (``d``: the driven station or None).
    U : numpy.ndarray, optional
        Angles relative to the drive (the reference rotation).

    Returns
    -------
    LateralHistory
    """
    lat = cm.lateral_stations()
    names = tuple(n for n, _ in lat)
    idx = np.array([4 * node for _, node in lat], int)
    X, Yy = Q[:, idx], Q[:, idx + 1]
    rad = np.hypot(X, Yy)
    sidx = {s: j for j, s in enumerate(cm.stations)}
    mc = {}
    disks = {d.name: d for d in cm.rotor.disks}
    for i, n in enumerate(names):
        if disks[n].mass <= 0:
            continue
        eps = cm.disk_eps.get(n, 0.0)
        if eps:
            th = TH[:, sidx[n]] + disks[n].unbalance_phase
            mc[n] = np.hypot(X[:, i] + eps * np.cos(th), Yy[:, i] + eps * np.sin(th))
        else:
            mc[n] = rad[:, i].copy()
    k_up = start_up_end(drive_w)
    crit = []
    speeds = {}
    for i, n in enumerate(names):
        w = W[:, sidx[n]] if n in sidx else np.asarray(drive_w, float)
        speeds[n] = w
        if disks[n].mass <= 0 or k_up == 0:
            continue
        k = int(np.argmax(rad[:k_up + 1, i]))
        crit.append({"station": n, "speed_rad_s": float(w[k]),
                     "radius_m": float(rad[k, i])})
    rel = W - np.asarray(drive_w, float)[:, None]
    meas = {}
    for j, s in enumerate(cm.stations):
        if run.d is not None and j == run.d:
            continue
        meas[s] = {"start_up": _range(rel[:k_up + 1, j]) if k_up > 0 else None,
                   "steady": _range(rel[k_up:, j])}
    return LateralHistory(names, X, Yy, rad, mc, crit, meas, np.asarray(R, float), rel,
                          float(t[k_up]), speeds, U, np.hypot(Q[:, idx + 2], Q[:, idx + 3]))
