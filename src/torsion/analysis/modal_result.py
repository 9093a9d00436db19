"""The results of the modal analysis: :class:`ModeResult` (undamped modes with nodes,
energies and sensitivities), :class:`DampedModes` (complex modes) and
:func:`mode_result`, which builds a :class:`ModeResult` from frequencies and shapes;
:class:`Node` and the node finding are in :mod:`torsion.analysis.modal_nodes` (re-exported
here).  Computed by :mod:`torsion.analysis.modal`.
"""

from __future__ import annotations

import json
from collections.abc import Sequence  # noqa: F401  (importable here before the split)
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..assembly.system import System
from ..errors import AnalysisError
from ..model.parts import GROUND  # noqa: F401  (importable here before the split)
from .modal_kernel import csr_columns, scale_columns, use_kernel
from .modal_nodes import (  # noqa: F401  (re-exported: importable here before the split)
    NODE_THRESHOLD,
    Node,
    _all_nodes,
    _NodeTable,
)


# ============================================================================ results
@dataclass(frozen=True, eq=False)
class DampedModes:
    """Complex (damped) modes of a system.

    Attributes
    ----------
    poles : numpy.ndarray of complex
        Eigenvalues ``s`` with positive imaginary part, rad/s, in rising ``|s|``.
    shapes : numpy.ndarray of complex, shape (n_stations, n_modes)
        Complex station shapes, scaled so the reference station (or the largest
        entry) is 1.
    real_poles : numpy.ndarray of float
        Non-oscillatory (overdamped or rigid-body) eigenvalues, 1/s.
    stations : tuple of str
        Station names.
    solver : str
        ``"refined"`` or ``"dense"`` (with the reason when the refined solver fell
        back), see :func:`damped_modes`.
    """

    poles: np.ndarray
    shapes: np.ndarray
    real_poles: np.ndarray
    stations: tuple[str, ...]
    solver: str = "dense"

    @property
    def natural_frequency_hz(self) -> np.ndarray:
        """Undamped natural frequency ``|s| / 2 pi`` of each damped mode, Hz."""
        return np.abs(self.poles) / (2 * np.pi)

    @property
    def damped_frequency_hz(self) -> np.ndarray:
        """Damped frequency ``Im(s) / 2 pi``, Hz."""
        return self.poles.imag / (2 * np.pi)

    @property
    def damping_ratio(self) -> np.ndarray:
        """Damping ratio ``-Re(s) / |s|`` of each damped mode."""
        return -self.poles.real / np.abs(self.poles)

    def to_dict(self) -> dict:
        """Return a JSON-ready dict."""
        return {
            "modes": [
                {"number": i + 1,
                 "damped_frequency_hz": float(self.damped_frequency_hz[i]),
                 "natural_frequency_hz": float(self.natural_frequency_hz[i]),
                 "damping_ratio": float(self.damping_ratio[i])}
                for i in range(len(self.poles))
            ],
            "real_poles_per_s": [float(x) for x in self.real_poles],
        }


@dataclass(frozen=True, eq=False)
class ModeResult:
    """Natural frequencies and modes of a train.

    Attributes
    ----------
    model : str
        Model name.
    method : str
        ``"eigen"`` (with the solver used), ``"holzer"`` or ``"tmm"``.
    stations : tuple of str
        Station names (rows of the shape arrays).
    elements : tuple of str
        Element names (rows of the element arrays).
    omega : numpy.ndarray
        Elastic natural frequencies, rad/s, rising.
    shapes : numpy.ndarray, shape (n_stations, n_modes)
        Station angles of each mode in each station's own rotation, scaled so the
        reference station is 1 (or, where it sits within 1 % of a node, so the largest
        amplitude is 1).
    modal_inertia : numpy.ndarray
        ``sum J theta^2`` of each scaled shape, kg*m^2.
    twist : numpy.ndarray, shape (n_elements, n_modes)
        Element twist of each scaled shape (referred to the ``from`` side), rad.
    strain_energy : numpy.ndarray, shape (n_elements, n_modes)
        Share of each element in the modal strain energy (columns sum to 1).
    kinetic_energy : numpy.ndarray, shape (n_stations, n_modes)
        Share of each station in the modal kinetic energy (columns sum to 1).
    sensitivity_stiffness : numpy.ndarray, shape (n_elements, n_modes)
        ``d f / d k`` of each frequency to each element stiffness, Hz per N*m/rad.
    sensitivity_inertia : numpy.ndarray, shape (n_stations, n_modes)
        ``d f / d J`` of each frequency to each station inertia, Hz per kg*m^2.
    nodes : tuple of tuple of Node
        Nodes of each mode.
    rigid_body_modes : int
        Number of rigid-body (zero-frequency) modes, not listed in ``omega``.
    damping_ratio : numpy.ndarray
        Damping ratio of the damped mode that matches each mode (0 if undamped; the
        modal approximation when complex modes were not computed, see
        :func:`natural_modes`).
    damped : DampedModes or None
        The complex modes, if the system has damping.
    element_ends : tuple of (str, str, float)
        ``(from, to, ratio)`` of each element, for plotting nodes.
    rigid_links : tuple of (str, str)
        ``(from, to)`` of each rigid mesh, for plotting.
    station_inertia : numpy.ndarray
        Inertia of each station, kg*m^2 (for the energies and sensitivities).
    element_stiffness : numpy.ndarray
        Stiffness of each element, N*m/rad.

    Notes
    -----
    ``strain_energy``, ``kinetic_energy``, ``sensitivity_stiffness`` and
    ``sensitivity_inertia`` are computed when first read.
    """

    model: str
    method: str
    stations: tuple[str, ...]
    elements: tuple[str, ...]
    omega: np.ndarray
    shapes: np.ndarray
    modal_inertia: np.ndarray
    twist: np.ndarray
    nodes: tuple
    rigid_body_modes: int
    damping_ratio: np.ndarray
    damped: DampedModes | None = None
    element_ends: tuple = field(default=(), repr=False)
    rigid_links: tuple = field(default=(), repr=False)
    station_inertia: np.ndarray = field(default=None, repr=False)
    element_stiffness: np.ndarray = field(default=None, repr=False)

    # Energies and sensitivities are n x n_modes arrays: computed on first use only
    # (for all modes of a long chain they cost more than the eigen-solution).
    @cached_property
    def strain_energy(self) -> np.ndarray:
        """Share of each element in the modal strain energy (columns sum to 1)."""
        se = self.element_stiffness[:, None] * self.twist**2
        total = se.sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(total > 0, se / np.where(total > 0, total, 1), 0.0)

    @cached_property
    def kinetic_energy(self) -> np.ndarray:
        """Share of each station in the modal kinetic energy (columns sum to 1)."""
        ke = self.station_inertia[:, None] * self.shapes**2
        return ke / ke.sum(axis=0)

    @property
    def _to_hz(self) -> np.ndarray:
        # d f / d(lambda) = 1 / (4 pi omega)  (f = sqrt(lambda) / 2 pi)
        w = self.omega
        return np.where(w > 0, 1.0 / (4 * np.pi * np.where(w > 0, w, 1)), 0.0)

    @cached_property
    def sensitivity_stiffness(self) -> np.ndarray:
        """``d f / d k`` of each frequency to each element stiffness, Hz per N*m/rad."""
        return self.twist**2 / self.modal_inertia * self._to_hz

    @cached_property
    def sensitivity_inertia(self) -> np.ndarray:
        """``d f / d J`` of each frequency to each station inertia, Hz per kg*m^2."""
        return -(self.omega**2) * self.shapes**2 / self.modal_inertia * self._to_hz

    @property
    def frequency_hz(self) -> np.ndarray:
        """Elastic natural frequencies, Hz."""
        return self.omega / (2 * np.pi)

    @property
    def frequency_rpm(self) -> np.ndarray:
        """Elastic natural frequencies in cycles per minute (1x critical speeds)."""
        return self.frequency_hz * 60.0

    @property
    def eigenvalues(self) -> np.ndarray:
        """``omega**2``, rad^2/s^2."""
        return self.omega**2

    def __len__(self) -> int:
        return len(self.omega)

    def shape(self, mode: int) -> dict[str, float]:
        """Station shape of one mode as a name -> value dict.

        Parameters
        ----------
        mode : int
            Mode number, 1-based (1 is the lowest elastic mode).

        Returns
        -------
        dict of str to float
            Station angle in its own rotation, scaled as :attr:`shapes`.
        """
        return dict(zip(self.stations, self.shapes[:, mode - 1].tolist(), strict=True))

    def to_dict(self, shapes: bool = True) -> dict:
        """Return the JSON-ready dict described in ``docs/cli.md``.

        Parameters
        ----------
        shapes : bool, optional
            Include the per-station and per-element entries of every mode (``shape``,
            ``strain_energy``, ``kinetic_energy`` and the sensitivities; default True).
            Without them each mode keeps its frequencies, damping ratio and nodes, so
            the dict of a long chain stays small.
        """
        modes = []
        for i in range(len(self.omega)):
            mode = {
                "number": i + 1,
                "frequency_hz": float(self.frequency_hz[i]),
                "omega_rad_s": float(self.omega[i]),
                "critical_speed_rpm": float(self.frequency_rpm[i]),
                "damping_ratio": float(self.damping_ratio[i]),
            }
            if not shapes:
                mode["nodes"] = [n.to_dict() for n in self.nodes[i]]
                modes.append(mode)
                continue
            modes.append({
                **mode,
                "shape": {s: float(v) for s, v in zip(self.stations, self.shapes[:, i],
                                                      strict=True)},
                "nodes": [n.to_dict() for n in self.nodes[i]],
                "strain_energy": {e: float(v) for e, v in
                                  zip(self.elements, self.strain_energy[:, i], strict=True)},
                "kinetic_energy": {s: float(v) for s, v in
                                   zip(self.stations, self.kinetic_energy[:, i], strict=True)},
                "sensitivity_hz_per_stiffness": {
                    e: float(v) for e, v in
                    zip(self.elements, self.sensitivity_stiffness[:, i], strict=True)},
                "sensitivity_hz_per_inertia": {
                    s: float(v) for s, v in
                    zip(self.stations, self.sensitivity_inertia[:, i], strict=True)},
            })
        d = {"model": self.model, "method": self.method,
             "rigid_body_modes": int(self.rigid_body_modes), "modes": modes}
        if self.damped is not None:
            d["damped_modes"] = self.damped.to_dict()["modes"]
        return d

    def to_json(self, **kw) -> str:
        """Return :meth:`to_dict` as a JSON string.

        Parameters
        ----------
        **kw
            Passed to :func:`json.dumps` (e.g. ``indent=2``).
        """
        return json.dumps(self.to_dict(), **kw)

    def plot(self, modes=None, ax=None, **kw):
        """Plot mode shapes with nodes marked; see :func:`torsion.plot.modes.plot_modes`.

        Parameters
        ----------
        modes : sequence of int, optional
            1-based mode numbers (default: up to the first four).
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.
        **kw
            Passed to :func:`~torsion.plot.modes.plot_modes`.

        Returns
        -------
        matplotlib.figure.Figure
        """
        from ..plot.modes import plot_modes

        return plot_modes(self, modes=modes, ax=ax, **kw)


def mode_result(system: System, omega: np.ndarray, theta: np.ndarray, *, method: str,
                damped: DampedModes | None = None, overwrite: bool = False) -> ModeResult:
    """Build a :class:`ModeResult` from frequencies and station shapes.

    Shared by every free-vibration method (eigen, Holzer, transfer matrices) so that
    scaling, nodes, energies and sensitivities are computed one way.

    Parameters
    ----------
    system : System
        The assembled system.
    omega : numpy.ndarray
        Elastic natural frequencies, rad/s.
    theta : numpy.ndarray, shape (n_stations, n_modes)
        Station angles of each mode (any scaling).
    method : str
        Label of the method.
    damped : DampedModes, optional
        Complex modes to match for damping ratios.
    overwrite : bool, optional
        ``theta`` may be scaled in place into the shapes (the caller gives it away; no
        second ``n x n_modes`` array).  Default False.

    Returns
    -------
    ModeResult
    """
    omega = np.asarray(omega, dtype=float)
    theta = np.real(np.asarray(theta, dtype=float)).reshape(len(system.stations), -1)
    ref = system.station_index(system.train.reference_station)
    J = system.station_inertia
    if use_kernel(theta):   # large: one compiled pass per mode, no n x n temporaries
        shapes = theta if overwrite else theta.copy(order="F")
        big, m_modal = scale_columns(shapes, ref, J)
        if np.any(big == 0):
            raise AnalysisError(f"mode {int(np.flatnonzero(big == 0)[0]) + 1} has a zero "
                                "shape")
        twist = csr_columns(system.B, shapes)
    else:
        shapes, m_modal, twist = _scaled(system, theta, ref, J, overwrite)
    nodes = _all_nodes(system, shapes)
    zeta = np.zeros(len(omega))
    if damped is not None:
        zeta = _match_damping(shapes, omega, damped)
    return ModeResult(
        model=system.train.name, method=method, stations=system.stations,
        elements=system.element_names, omega=omega, shapes=shapes, modal_inertia=m_modal,
        twist=twist, nodes=nodes, rigid_body_modes=system.rigid_body_count, damping_ratio=zeta,
        damped=damped,
        element_ends=tuple((e.from_, e.to, e.ratio) for e in system.elements),
        rigid_links=tuple((g.from_, g.to) for g in system.train.gears if g.rigid),
        station_inertia=J, element_stiffness=system.element_stiffness,
    )


def _scaled(system: System, theta: np.ndarray, ref: int, J: np.ndarray,
            overwrite: bool = False):
    """The shapes scaled as :attr:`ModeResult.shapes`, their modal inertias and element
    twists (numpy: the path below the compiled one's size).  No ``abs`` copy of the
    shapes; with ``overwrite`` they are scaled in place."""
    big = (np.maximum(theta.max(axis=0), -theta.min(axis=0)) if theta.size
           else np.zeros(theta.shape[1]))
    if np.any(big == 0):
        raise AnalysisError(f"mode {int(np.flatnonzero(big == 0)[0]) + 1} has a zero shape")
    at_ref = theta[ref]
    use_ref = np.abs(at_ref) > 0.01 * big
    peak = at_ref.copy()  # the largest entry, only of the modes that need it (an argmax
    cols = np.flatnonzero(~use_ref)  # down the columns of n x n shapes is slow)
    if cols.size:
        peak[cols] = theta[np.argmax(np.abs(theta[:, cols]), axis=0), cols]
    scale = np.where(use_ref, at_ref, peak)
    shapes = np.divide(theta, scale, out=theta) if overwrite else theta / scale
    return shapes, J @ shapes**2, _twist(system, shapes)


def _twist(system: System, shapes: np.ndarray) -> np.ndarray:
    """``B @ shapes``; for Fortran-ordered shapes from the element ends (``x_from -
    ratio x_to``, the same two products and sum as the sparse product), since scipy's
    product would first copy them into C order."""
    ea = system.element_arrays
    frm, to, ratio = ea["from"], ea["to"], ea["ratio"]
    if not shapes.flags.f_contiguous or shapes.flags.c_contiguous or np.any(frm < 0) \
            or np.any(to < 0):
        return system.B @ shapes
    out = np.empty((frm.size, shapes.shape[1]), order="F")
    np.multiply(-ratio[:, None], _rows(shapes, to), out=out)
    return np.add(_rows(shapes, frm), out, out=out)


def _rows(X: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """``X[idx]``, a slice (no copy) where ``idx`` is a run of consecutive rows."""
    if idx.size and np.all(np.diff(idx) == 1):
        return X[int(idx[0]):int(idx[-1]) + 1]
    return X[idx]


def _match_damping(shapes: np.ndarray, omega: np.ndarray, damped: DampedModes) -> np.ndarray:
    """Damping ratio of the damped mode that matches each undamped mode.

    Each undamped mode takes the oscillatory complex mode with the highest MAC that no
    other mode has taken.  A mode left without one is overdamped: its motion is a pair
    of real poles ``s1, s2`` (``s1 s2 = wn^2``, ``s1 + s2 = -2 zeta wn``), and it takes
    the unused pair whose ``sqrt(s1 s2)`` is closest to its undamped frequency, with
    ``zeta = -(s1 + s2) / (2 sqrt(s1 s2))`` (> 1).
    """
    psi = damped.shapes
    out = np.zeros(shapes.shape[1])
    used: set[int] = set()
    left = []
    if psi.shape[1]:
        num = np.abs(shapes.T @ psi) ** 2
        den = np.outer(np.sum(shapes**2, axis=0), np.sum(np.abs(psi) ** 2, axis=0))
        mac = num / den
        zeta = damped.damping_ratio
        for j in np.argsort(-mac.max(axis=1)):
            pick = next((int(i) for i in np.argsort(-mac[j]) if int(i) not in used), None)
            if pick is None:
                left.append(int(j))
                continue
            used.add(pick)
            out[j] = zeta[pick]
    else:
        left = list(range(shapes.shape[1]))
    if left:
        real = -np.asarray(damped.real_poles, dtype=float)
        scale = np.max(np.abs(real)) if real.size else 0.0
        free = [float(x) for x in real if x > 1e-9 * scale]   # drop rigid-body zeros
        for j in sorted(left, key=lambda j: omega[j]):
            best = None
            for a in range(len(free)):
                for b in range(a + 1, len(free)):
                    err = abs(0.5 * np.log(free[a] * free[b]) - np.log(omega[j]))
                    if best is None or err < best[0]:
                        best = (err, a, b)
            if best is None:
                out[j] = 1.0   # no pair left: at least critically damped
                continue
            _, a, b = best
            x, y = free[a], free[b]
            out[j] = (x + y) / (2.0 * np.sqrt(x * y))
            free = [v for k, v in enumerate(free) if k not in (a, b)]
    return out
