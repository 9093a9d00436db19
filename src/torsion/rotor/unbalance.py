"""Steady synchronous unbalance response of a lateral rotor (issue 14).

At each spin speed ``Omega`` the harmonic solution ``q = Re(Q e^{i Omega t})`` of
``M q'' + (C + Omega G) q' + K q = f`` solves the complex system

    (K - Omega^2 M + i Omega (C + Omega G)) Q = F(Omega),

one dense LU per speed (the speeds are solved as a stack, in batches).  The forcing is
synchronous and forward, with the rotor's angle 0 along +x at t = 0:

- static unbalance ``(e, m)`` of a disk (its mass centre ``e`` off the shaft, leading
  the rotor's angle 0 by ``unbalance_phase`` p): ``F_x = m e Omega^2 e^{i p}``,
  ``F_y = -i F_x`` (``x = e cos(Omega t + p)``, ``y = e sin(Omega t + p)``);
- skew ``(gamma, angle)`` (the disk's principal axis tilted by ``gamma`` towards
  ``angle``): on the slopes ``a``, ``b`` the moments ``F_a = -(Jp - Jt) gamma Omega^2
  e^{i angle}``, ``F_b = -i F_a`` (the disk's kinetic energy written in the angles of its
  own axis, ``a + gamma cos(Omega t + angle)`` and ``b + gamma sin(Omega t + angle)``,
  and the tilt moved to the right-hand side).

Each station's orbit ``x + i y = P e^{i Omega t} + R e^{-i Omega t}`` has the forward
part ``P = (X + i Y) / 2`` and the backward part ``R = (conj X + i conj Y) / 2``: an
ellipse of semi-axes ``|P| + |R|`` and ``||P| - |R||``, whirling forward when
``|P| > |R|``.  The radius (the largest distance from the axis over a revolution) is the
semi-major axis.  The mean drive torque that keeps the speed is the power the dampers
dissipate over Omega, ``T = Omega Re(Q^H C Q) / 2`` (the gyroscopic forces do no work):
for a Jeffcott rotor ``c Omega r^2``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import AnalysisError
from .assembly import assemble
from .parts import LateralRotor

#: Default speeds of the unbalance response (``torsion response --lateral``, the report).
RESPONSE_POINTS = 201
#: Complex entries of one batch of the stacked solve (about 64 MB).
_BATCH_ENTRIES = 4_000_000
#: Whirl lines searched for the critical speeds marked on the response.
_CRITICAL_LINES = 24


def unbalance_forces(rotor: LateralRotor, system, speeds) -> np.ndarray:
    """The complex synchronous force amplitudes, one column per speed.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor (its disks' ``unbalance`` and ``skew``).
    system : LateralSystem
        Its assembled matrices (the station -> node map).
    speeds : ndarray
        Spin speeds, rad/s.

    Returns
    -------
    ndarray
        ``(ndof, nspeeds)`` complex amplitudes.
    """
    n = system.M.shape[0]
    unit = np.zeros(n, dtype=complex)  # the amplitude per Omega^2
    for d in rotor.disks:
        i = 4 * system.station_nodes[d.name]
        if d.unbalance is not None:
            e, m = d.unbalance[0], d.unbalance[1]
            fx = m * e * np.exp(1j * d.unbalance_phase)
            unit[i] += fx
            unit[i + 1] += -1j * fx
        if d.skew is not None:
            gamma, angle = d.skew
            fa = -(d.polar_inertia - d.transverse_inertia) * gamma * np.exp(1j * angle)
            unit[i + 2] += fa
            unit[i + 3] += -1j * fa
    return unit[:, None] * np.asarray(speeds, dtype=float) ** 2


def _solve(system, speeds: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Q (ndof, nspeeds) of the stacked dynamic-stiffness systems."""
    M, C, K, G = system.M, system.C, system.K, system.G
    n = M.shape[0]
    out = np.empty((n, speeds.size), dtype=complex)
    step = max(1, _BATCH_ENTRIES // (n * n))
    for lo in range(0, speeds.size, step):
        w = speeds[lo:lo + step, None, None]
        D = K - w**2 * M + 1j * w * (C + w * G)
        rhs = F[:, lo:lo + step].T[:, :, None]
        try:
            out[:, lo:lo + step] = np.linalg.solve(D, rhs)[:, :, 0].T
        except np.linalg.LinAlgError:
            for j, s in enumerate(speeds[lo:lo + step]):
                try:
                    out[:, lo + j] = np.linalg.solve(D[j], rhs[j, :, 0])
                except np.linalg.LinAlgError:
                    raise AnalysisError(
                        f"the unbalance response is unbounded at {s:.6g} rad/s "
                        f"({s * 30 / math.pi:.6g} rpm): an undamped critical speed; add "
                        "bearing damping or leave that speed out") from None
    if not np.all(np.isfinite(out)):
        raise AnalysisError("the unbalance response is not finite: the model's values "
                            "are too extreme (or a speed is an undamped critical speed)")
    return out


@dataclass
class UnbalanceResponse:
    """The steady unbalance response of a rotor against speed.

    Attributes
    ----------
    speeds : ndarray
        Spin speeds, rad/s (n,).
    stations : list of str
        Station names in axial order.
    x, y : ndarray
        Complex amplitudes of the displacements, m, ``(nstations, n)``:
        ``x(t) = Re(x e^{i Omega t})``.
    drive_torque : ndarray
        Mean drive torque that feeds the damping, N m (n,).
    critical_speeds : list of dict
        ``{"speed_rad_s", "whirl", "mode"}`` of the 1x crossings in the speed range
        (from :func:`torsion.rotor.campbell.lateral_campbell_diagram`; may be empty).
    """

    speeds: np.ndarray
    stations: list
    x: np.ndarray
    y: np.ndarray
    drive_torque: np.ndarray
    critical_speeds: list = field(default_factory=list)

    @property
    def forward(self) -> np.ndarray:
        """Forward circular part ``(X + i Y) / 2`` of each orbit, m."""
        return (self.x + 1j * self.y) / 2

    @property
    def backward(self) -> np.ndarray:
        """Backward circular part ``(conj X + i conj Y) / 2`` of each orbit, m."""
        return (np.conj(self.x) + 1j * np.conj(self.y)) / 2

    @property
    def semi_major(self) -> np.ndarray:
        """Semi-major axis of each orbit, m (= the radius)."""
        return np.abs(self.forward) + np.abs(self.backward)

    @property
    def semi_minor(self) -> np.ndarray:
        """Semi-minor axis of each orbit, m."""
        return np.abs(np.abs(self.forward) - np.abs(self.backward))

    @property
    def radius(self) -> np.ndarray:
        """Largest distance of each station from the axis over a revolution, m."""
        return self.semi_major

    @property
    def phase(self) -> np.ndarray:
        """Phase of the forward part of each orbit against the rotor's angle 0, rad
        (for a circular orbit, the angle by which the high spot leads the mark: a
        Jeffcott rotor gives ``-atan2(2 zeta r, 1 - r^2)``)."""
        return np.angle(self.forward)

    @property
    def whirl(self) -> list:
        """``"forward"``, ``"backward"`` or ``"planar"`` per station and speed."""
        f, b = np.abs(self.forward), np.abs(self.backward)
        tol = 1e-9 * np.maximum(f + b, np.finfo(float).tiny)
        return [["planar" if abs(p - q) <= t else "forward" if p > q else "backward"
                 for p, q, t in zip(fr, br, tr, strict=True)]
                for fr, br, tr in zip(f, b, tol, strict=True)]

    def station(self, name: str) -> int:
        """Row of a station.

        Parameters
        ----------
        name : str
            Station name.

        Returns
        -------
        int
        """
        try:
            return self.stations.index(name)
        except ValueError:
            raise AnalysisError(f"no station {name!r}; the stations are "
                                + ", ".join(self.stations)) from None

    def to_dict(self) -> dict:
        """JSON-ready dict: ``speeds_rad_s``, ``drive_torque_n_m``, ``critical_speeds``
        and ``unbalance_response`` (one entry per station, arrays over the speeds).

        Returns
        -------
        dict
        """
        sp = [float(s) for s in self.speeds]
        rows = []
        whirl = self.whirl
        for i, name in enumerate(self.stations):
            rows.append({
                "station": name,
                "speed_rad_s": sp,
                "radius_m": self.radius[i].tolist(),
                "semi_major_m": self.semi_major[i].tolist(),
                "semi_minor_m": self.semi_minor[i].tolist(),
                "phase_rad": self.phase[i].tolist(),
                "whirl": whirl[i],
                "x_amplitude_m": np.abs(self.x[i]).tolist(),
                "x_phase_rad": np.angle(self.x[i]).tolist(),
                "y_amplitude_m": np.abs(self.y[i]).tolist(),
                "y_phase_rad": np.angle(self.y[i]).tolist(),
            })
        return {"speeds_rad_s": sp, "drive_torque_n_m": self.drive_torque.tolist(),
                "critical_speeds": list(self.critical_speeds),
                "unbalance_response": rows}

    def plot(self, ax=None, stations=None):
        """Radius against speed per station, the critical speeds marked; see
        :func:`torsion.plot.rotor.plot_unbalance_response`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.
        stations : list of str, optional
            Stations drawn (default every station that moves).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plot.rotor import plot_unbalance_response

        return plot_unbalance_response(self, ax=ax, stations=stations)


def unbalance_response(rotor: LateralRotor, speeds, critical_speeds: bool = True
                       ) -> UnbalanceResponse:
    """Steady synchronous response of a rotor to its disks' unbalance and skew.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor; at least one disk needs an ``unbalance`` or a ``skew``.
    speeds : array_like
        Spin speeds, rad/s.
    critical_speeds : bool, optional
        Also find the critical speeds in the speed range (the 1x crossings of the
        Campbell diagram), for the result's plot and JSON.

    Returns
    -------
    UnbalanceResponse

    Raises
    ------
    AnalysisError
        Without any unbalance or skew, or at an undamped critical speed.
    """
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if speeds.size == 0 or not np.all(np.isfinite(speeds)) or np.any(speeds < 0):
        raise AnalysisError("the unbalance response needs finite speeds >= 0 (rad/s)")
    if not any(d.unbalance is not None or d.skew is not None for d in rotor.disks):
        raise AnalysisError("no [[disk]] has an 'unbalance' or a 'skew': nothing drives "
                            "the unbalance response (docs/rotor.md)")
    system = assemble(rotor)
    Q = _solve(system, speeds, unbalance_forces(rotor, system, speeds))
    stations = sorted(system.station_nodes, key=system.station_nodes.get)
    rows = np.array([4 * system.station_nodes[s] for s in stations])
    torque = 0.5 * speeds * np.real(np.einsum("is,ij,js->s", Q.conj(), system.C, Q))
    crit = []
    if critical_speeds and speeds.size > 1 and speeds.max() > speeds.min():
        from .campbell import lateral_campbell_diagram

        # every line (the modes are all computed anyway): a backward line from far
        # above can fall onto 1x inside the range
        crit = lateral_campbell_diagram(rotor, np.linspace(speeds.min(), speeds.max(), 41),
                                        count=_CRITICAL_LINES).critical_speeds
    return UnbalanceResponse(speeds, stations, Q[rows], Q[rows + 1], torque, crit)
