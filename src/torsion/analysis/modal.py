"""Free vibration: natural frequencies, mode shapes, nodes, modal energies, damped modes.

The undamped problem is the generalised symmetric eigenproblem ``K phi = w^2 M phi``.
It is solved on the *referred spring graph* of the system
(:mod:`torsion.assembly.graph`): every station referred to the reference speed, rigid
meshes merged, massless stations removed by Kron reduction (exact static condensation
without cancellation).  With ``D`` the signed edge-node incidence, ``w`` the referred
edge stiffnesses and ``m`` the referred node inertias, ``M^-1/2 K M^-1/2 = G^T G`` with
the factor ``G = diag(sqrt w) D diag(m^-1/2)``, and the natural frequencies (rad/s) are
the singular values of ``G``.  Working with ``G`` instead of ``K`` halves the digits lost
to a wide stiffness spread; three solvers are chosen automatically:

* ``tridiagonal`` -- a plain chain (fixed ends only at its ends): ``G`` is bidiagonal,
  and bisection on its Golub-Kahan matrix (LAPACK ``stebz``/``stein`` through
  :func:`scipy.linalg.eigh_tridiagonal`, ``abstol`` at the underflow threshold) gives
  every frequency to high *relative* accuracy (Demmel and Kahan 1990); O(n) per mode;
* ``dense`` -- up to 2,500 coordinates, or when more than half the modes are asked
  for: SVD of ``G`` (LAPACK ``gesdd``);
* ``sparse`` -- larger trees, the lowest k by shift-invert Lanczos on ``G^T G``
  (:func:`scipy.sparse.linalg.eigsh`, ARPACK) about a small negative shift, so that the
  rigid-body modes at zero do not make the factorised matrix singular; each frequency is
  then the Rayleigh quotient ``||G v|| / ||v||`` evaluated in factored form.

Rigid-body modes are counted from the topology (stiffness-connected groups that touch
no ground), reported apart, and never listed among the elastic modes.

Damped modes come from the first-order pencil
``[[0, I], [-K, -C]] x = s [[I, 0], [0, M]] x`` solved densely (QZ); a singular ``M``
(massless stations) gives infinite eigenvalues, which are dropped.  See
``docs/theory-modal.md``.
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..assembly.damping import DampingAtFrequency
from ..assembly.system import System
from ..errors import AnalysisError
from ..model.parts import GROUND

_DENSE_LIMIT = 2500

#: Relative amplitude (to the mode's largest) at or below which a station counts as
#: standing still in node detection.  The eigensolvers give shapes with an absolute
#: error of about ``1e-16 * ||A|| / gap`` relative to the largest amplitude (1e-12 to
#: 1e-9 for closely spaced or localised modes), so the sign of smaller amplitudes is
#: noise; 1e-6 sits well above that noise and well below any amplitude that matters
#: in practice (a millionth of the largest angle, twist or torque of the mode).
NODE_THRESHOLD = 1e-6


# ============================================================================ results
@dataclass(frozen=True)
class Node:
    """A point of zero amplitude in a mode.

    Attributes
    ----------
    element : str or None
        The shaft or mesh it lies in (``None`` if exactly at a station).
    fraction : float
        Position along the element from its ``from`` end (0..1), assuming a linear
        twist distribution (massless shaft).
    station : str or None
        The station, if the node is exactly at a station.
    """

    element: str | None
    fraction: float
    station: str | None = None

    def to_dict(self) -> dict:
        """Return a JSON-ready dict."""
        d: dict = {"element": self.element, "fraction": round(float(self.fraction), 6)}
        if self.station is not None:
            d["station"] = self.station
        return d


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


# ============================================================================ solvers
def natural_modes(system: System, count: int | None = None, *, damped: bool | None = None,
                  solver: str = "auto") -> ModeResult:
    """Undamped natural frequencies and modes of an assembled system.

    Parameters
    ----------
    system : System
        From :func:`torsion.assemble`.
    count : int, optional
        Number of lowest elastic modes wanted.  Default: all of them for systems up
        to 2,500 coordinates, else the lowest 20.
    damped : bool, optional
        Also compute damped complex modes (default: when the system has damping and
        no more than 2,500 coordinates).  Without them, a damped system's
        ``damping_ratio`` is the modal approximation
        ``phi^T C phi / (2 omega phi^T M phi)`` (exact for proportional damping, first
        order in the damping otherwise) and ``method`` says so.
    solver : {"auto", "tridiagonal", "dense", "sparse"}
        Force a solver (see the module notes).

    Returns
    -------
    ModeResult
        Frequencies in rad/s (``frequency_hz`` in Hz), shapes, nodes, energies and
        sensitivities.

    Raises
    ------
    AnalysisError
        If the model has no elastic mode.

    Examples
    --------
    >>> from torsion import Train, Inertia, Shaft, assemble, natural_modes
    >>> t = Train("2", [Inertia("A", 1.0), Inertia("B", 1.0)], [Shaft("s", "A", "B", 2.0)])
    >>> round(float(natural_modes(assemble(t)).omega[0]), 12)  # sqrt(k (1/J_A + 1/J_B))
    2.0
    """
    graph, ratio = system.graph
    reduced, keep, E_u = system.reduced_graph
    n = reduced.n_nodes
    n_rb = system.rigid_body_count
    n_el = n - n_rb
    if n_el <= 0:
        raise AnalysisError("the model has no elastic mode (every part moves as a rigid body)")
    if count is None:
        count = n_el if n <= _DENSE_LIMIT else min(20, n_el)
    if count < 1:
        raise AnalysisError(f"count must be at least 1, got {count}")
    count = min(count, n_el)
    omega, v, used = _solve(reduced, count, n_rb, solver)
    u = E_u @ v                       # referred angles of every coordinate
    theta = system.T @ (ratio[:, None] * u)
    dm = None
    if damped is None:
        damped = system.has_damping and system.n_dofs <= _DENSE_LIMIT
    if damped:
        dm = damped_modes(system)
    result = mode_result(system, omega, theta, method=f"eigen ({used})", damped=dm)
    if dm is not None and "held at" in dm.solver:
        result = dataclasses.replace(result, method=result.method + "; damping "
                                     + dm.solver.split("; ", 1)[1])
    if dm is None and system.has_damping:
        # No complex modes: the modal (diagonal) approximation of the damping ratio,
        # zeta = phi^T C phi / (2 omega phi^T M phi), exact for proportional damping
        # and first-order accurate for light damping.
        q = ratio[:, None] * u
        num = np.einsum("ij,ij->j", q, system.C @ q)
        laws = DampingAtFrequency(system, hold_tables=True)
        if laws.frequency_dependent:  # the laws at each mode's own frequency
            _, d = laws.element(omega)
            tw = (system.B @ (system.T @ q)).T
            num = num + np.einsum("je,je->j", d / omega[:, None] - laws.c0, tw * tw)
        den = 2.0 * omega * np.einsum("ij,ij->j", q, system.M @ q)
        zeta = num / den
        note = ", modal damping approximation"
        if laws.held:
            note += ("; frequency tables held at their end values beyond their range: "
                     + ", ".join(sorted(laws.held)))
        result = dataclasses.replace(result, damping_ratio=zeta, method=result.method + note)
    return result


_TINY = 2.0 * np.finfo(float).tiny  # LAPACK's abstol for the highest relative accuracy
_HYBRID_MIN = 64  # from this many chain modes on, MRRR + bisection of the lowest ones


def _solve(graph, count: int, n_rb: int, solver: str):
    """Lowest ``count`` elastic frequencies (rad/s) and mass-scaled shapes ``u``.

    Returns ``(omega, u, solver)`` with ``u`` of shape (n_nodes, count) in referred
    angles (any scaling).
    """
    n = graph.n_nodes
    sq = np.sqrt(graph.mass)
    n_el = n - n_rb
    path = None
    if solver in ("auto", "tridiagonal"):
        path = graph.path_order()
        if solver == "tridiagonal" and path is None:
            raise AnalysisError("solver 'tridiagonal' needs a plain chain (every station "
                                "joined to at most two others, fixed ends only at the "
                                "ends); use solver 'dense' or 'sparse'")
    if solver == "auto":
        if path is not None and n > 2:
            solver = "tridiagonal"
        elif n <= _DENSE_LIMIT or count > n // 2:
            solver = "dense"
        else:
            solver = "sparse"
    if solver == "tridiagonal":
        omega, w = _golub_kahan(graph, path, count, n_el)
    elif solver == "dense":
        G = graph.factor().toarray()
        _, sig, vt = sla.svd(G, full_matrices=False, lapack_driver="gesdd")
        # Elastic modes are the n_el largest singular values (the rest are rigid-body
        # zeros); take the lowest `count` of those, rising.
        sel = np.arange(n_el - 1, n_el - 1 - count, -1)
        omega, w = sig[sel], vt[sel].T
    elif solver == "sparse":
        from scipy.sparse.linalg import eigsh

        G = graph.factor()
        A = (G.T @ G).tocsc()
        want = count + n_rb
        if want >= n:
            raise AnalysisError(f"solver 'sparse' finds fewer than all {n_el} modes; ask "
                                f"for fewer (count < {n - n_rb}) or use solver 'dense'")
        scale = float(np.max(np.abs(A.diagonal())))
        sigma = -1e-9 * scale
        lam, w = eigsh(A, k=want, sigma=sigma, which="LM")
        order = np.argsort(lam)[n_rb:want]
        w = w[:, order]
        # Rayleigh quotient in factored form, ||G w||^2 / ||w||^2: no cancellation.
        omega = np.linalg.norm(G @ w, axis=0) / np.linalg.norm(w, axis=0)
        s = np.argsort(omega)
        omega, w = omega[s], w[:, s]
    else:
        raise ValueError(f"unknown solver {solver!r}; use auto, tridiagonal, dense or sparse")
    return omega, w / sq[:, None], solver


def _golub_kahan(graph, path, count: int, n_el: int, hybrid: bool = True):
    """Lowest singular values of the bidiagonal factor of a chain, by bisection.

    The chain's factor ``G`` (edges x nodes) is bidiagonal in chain order.  The
    Golub-Kahan matrix ``[[0, G^T], [G, 0]]``, ordered node, edge, node, ..., is
    tridiagonal with a zero diagonal and eigenvalues ``+-sigma``; bisection on it
    (LAPACK ``stebz`` with ``abstol`` at the underflow threshold) gives every singular
    value to high *relative* accuracy whatever the spread of stiffnesses (Demmel and
    Kahan 1990).  Eigenvectors by inverse iteration (``stein``).  For many modes
    (``count >= max(_HYBRID_MIN, n_el / 4)``) the upper part of the spectrum comes from MRRR on the
    formed matrix instead (see the comment in the code); ``hybrid=False`` forces
    bisection throughout.
    """
    order, w_in, g0, g1 = path
    m = graph.mass[order]
    n = len(order)
    off = []
    if g0 > 0:
        off.append(np.sqrt(g0 / m[:1]))
    inner = np.empty(2 * (n - 1))
    inner[0::2] = np.sqrt(w_in / m[:-1])
    inner[1::2] = -np.sqrt(w_in / m[1:])   # G[e, k+1] = -sqrt(w / m_k+1)
    off.append(inner)
    if g1 > 0:
        off.append(np.sqrt(g1 / m[-1:]))
    e = np.concatenate(off)
    size = e.size + 1
    lo = size - n_el           # index of the smallest positive eigenvalue
    start = 1 if g0 > 0 else 0  # position of the first node in the interleaving
    w = np.empty((graph.n_nodes, count))
    if hybrid and count >= max(_HYBRID_MIN, n_el // 4):
        # Many modes: bisection costs O(n) per mode, so O(n^2) for all of them.  The
        # MRRR solver (LAPACK stemr) on the formed matrix A = M^-1/2 K M^-1/2 takes
        # O(n^2) in all but with a tiny constant; its eigenvalues have an absolute
        # error ~ eps * lambda_max, so they are kept only where lambda >= 1e-3 *
        # lambda_max (relative error <= ~1e-13 in omega) and the lower modes are
        # recomputed by bisection on the Golub-Kahan matrix, as for a few modes.
        d = np.zeros(n)
        d[:-1] += w_in / m[:-1]
        d[1:] += w_in / m[1:]
        d[0] += g0 / m[0]
        d[-1] += g1 / m[-1]
        offd = -w_in / np.sqrt(m[:-1] * m[1:])
        first = n - n_el
        lam_a, vec_a = sla.eigh_tridiagonal(d, offd)  # all of them: fastest in MRRR
        lam_a = np.maximum(lam_a[first:first + count], 0.0)
        vec_a = vec_a[:, first:first + count]
        bound = np.max(np.abs(d)) + 2.0 * (np.max(np.abs(offd)) if offd.size else 0.0)
        low = int(np.searchsorted(lam_a, 1e-3 * bound))
        omega = np.sqrt(lam_a)
        vec_nodes = vec_a
        if low:
            lam_b, vec_b = sla.eigh_tridiagonal(np.zeros(size), e, select="i",
                                                select_range=(lo, lo + low - 1), tol=_TINY)
            omega = np.concatenate([lam_b, omega[low:]])
            vec_nodes = np.concatenate([vec_b[start::2][:n], vec_a[:, low:]], axis=1)
        w[order] = vec_nodes
        return omega, w
    lam, vec = sla.eigh_tridiagonal(np.zeros(size), e, select="i",
                                    select_range=(lo, lo + count - 1), tol=_TINY)
    w[order] = vec[start::2][:n]
    return lam, w


def damped_modes(system: System, *, solver: str = "auto") -> DampedModes:
    """Complex modes of the damped system, with every damping model.

    Parameters
    ----------
    system : System
        The assembled system: damping of inertias, shafts and meshes, the system damping
        (``assemble(train, damping)``: Rayleigh or modal) and the element laws evaluated
        at each mode's own frequency (dynamic magnifier, loss factor, tables, Maxwell
        elements; see :class:`torsion.assembly.damping.DampingAtFrequency`).
    solver : {"auto", "refined", "dense"}
        ``"refined"``: each undamped mode refined into its complex mode by Newton
        (nonlinear inverse) iteration on ``(s^2 M + s C + K) x = 0`` with banded
        factors, O(n) per step; ``"dense"``: QZ on the 2n first-order pencil, O(n^3).
        ``"auto"`` (default) takes ``"refined"`` above 60 coordinates where it applies
        (no massless coordinate, no modal-damping matrix, banded structure) and falls
        back to ``"dense"`` if any refined mode fails its checks.

    Returns
    -------
    DampedModes
        Oscillatory poles (``Im s > 0``) in rising ``|s|``, their station shapes, and
        the real poles.

    Notes
    -----
    With frequency-dependent laws the problem is nonlinear: each pole ``s`` satisfies
    ``det(s^2 M + s C(|s|) + K(|s|)) = 0`` with the laws at ``|s|`` (a loss stiffness
    ``d`` becomes the viscous coefficient ``d / |s|``); both solvers iterate each mode to
    that consistency.  Real (overdamped) poles of the dense solver take the laws at the
    median undamped frequency.  See ``docs/theory-modal.md``.
    """
    if solver not in ("auto", "refined", "dense"):
        raise ValueError(f"unknown solver {solver!r}; use auto, refined or dense")
    laws = DampingAtFrequency(system, hold_tables=True)
    if solver == "auto" and system.n_dofs <= _REFINE_MIN:
        solver = "dense"   # small: QZ is faster than the batched iteration's overhead
    out = None
    if solver in ("auto", "refined"):
        why = _refined_unsuitable(system, laws)
        if why is None:
            try:
                out = _refined_modes(system, laws)
            except _Fallback as exc:
                why = str(exc)
        if out is None and solver == "refined":
            raise AnalysisError(f"solver 'refined' does not apply: {why}; use 'dense'")
        if out is None:
            out = dataclasses.replace(_dense_modes(system, laws), solver=f"dense ({why})")
    else:
        out = _dense_modes(system, laws)
    if laws.held:
        out = dataclasses.replace(out, solver=out.solver + "; frequency tables held at "
                                  "their end values beyond their range: "
                                  + ", ".join(sorted(laws.held)))
    return out


class _Fallback(Exception):
    """The refined damped-mode solver gave up (the reason is the message)."""


_REFINE_ZETA = 0.9    # estimated damping ratio above which the dense solver is used
_REFINE_MIN = 60      # up to this many coordinates "auto" uses QZ
_COUPLED = 0.05       # modal damping coupling that makes neighbours a cluster
_HEAVY = 0.2          # the modes up to the last one damped more start projected
_CLUSTER_MAX = 400    # largest cluster projected (beyond it: the dense solver)
_REFINE_TOL = 1e-13   # relative Newton step at which a pole counts as converged
_REFINE_ITER = 40
_RESIDUAL = 1e-10     # relative residual accepted for a returned mode


def _refined_unsuitable(system: System, laws) -> str | None:
    if system.n_dofs < 2:
        return "fewer than two coordinates"
    if np.any(system.M.diagonal() <= 0):
        return "massless coordinates"
    if laws.modal is not None:
        return "modal damping (a full damping matrix)"
    return None


class _Pencil:
    """``Q(s) = s^2 M + s C(w) + K(w)`` of the system in a banded ordering, batched."""

    def __init__(self, system: System, laws):
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        self.laws = laws
        n = system.n_dofs
        BT = (system.B @ system.T).tocsr()
        self.BT = BT
        coo = BT.tocoo()
        e_of, q_of, v_of = coo.row, coo.col, coo.data
        # element stiffness pattern: entries (i, j, e, u_i u_j)
        order = np.argsort(e_of, kind="stable")
        e_of, q_of, v_of = e_of[order], q_of[order], v_of[order]
        starts = np.searchsorted(e_of, np.arange(BT.shape[0] + 1))
        rows, cols, eidx, vals = [], [], [], []
        for e in range(BT.shape[0]):
            qs, us = q_of[starts[e]:starts[e + 1]], v_of[starts[e]:starts[e + 1]]
            for a in range(qs.size):
                for b in range(qs.size):
                    rows.append(qs[a])
                    cols.append(qs[b])
                    eidx.append(e)
                    vals.append(us[a] * us[b])
        r = np.asarray(rows, int)
        c = np.asarray(cols, int)
        perm = np.arange(n)
        bw0 = int(np.max(np.abs(r - c))) if r.size else 0
        if bw0 > 1:
            A = sp.csr_matrix((np.ones(r.size), (r, c)), shape=(n, n))
            p = np.asarray(reverse_cuthill_mckee(A, symmetric_mode=True))
            pos = np.empty(n, int)
            pos[p] = np.arange(n)
            if np.max(np.abs(pos[r] - pos[c])) < bw0:
                perm = p
        pos = np.empty(n, int)
        pos[perm] = np.arange(n)
        self.perm, self.pos = perm, pos
        pr, pc = pos[r], pos[c]
        self.bw = max(1, int(np.max(np.abs(pr - pc))) if pr.size else 1)
        if self.bw > max(1, int(0.4 * n)):
            raise _Fallback("no banded structure")
        # unique band entries (permuted i, j) and the map element value -> entry
        key = pr * n + pc
        uniq, inv = np.unique(key, return_inverse=True)
        self.ui, self.uj = uniq // n, uniq % n
        self.S = sp.csr_matrix((np.asarray(vals, float), (inv, np.asarray(eidx, int))),
                               shape=(uniq.size, BT.shape[0]))
        self.diag_entry = np.searchsorted(uniq, np.arange(n) * n + np.arange(n))
        self.m = system.M.diagonal()[perm]
        cq = (system.T.T @ sp.diags(laws.c_station) @ system.T).diagonal()
        self.cq = cq[perm]
        self.BTp = BT[:, perm].tocsr()
        self.BTpT = self.BTp.T.tocsr()
        self.n = n
        self.varying = laws.frequency_dependent
        # constant laws: the band entries of K and C, and C itself, once
        self.Kb = self.S @ laws.k0
        self.Cb = self.S @ laws.c0
        self.Cb[self.diag_entry] += self.cq
        self.Mb = np.zeros(uniq.size)
        self.Mb[self.diag_entry] = self.m
        self.Cp = (self.BTpT @ sp.diags(laws.c0) @ self.BTp + sp.diags(self.cq)).tocsr()
        self.up = np.flatnonzero(self.uj == self.ui + 1)
        self.dg = np.flatnonzero(self.ui == self.uj)
        if self.bw == 1:   # chain: the three diagonals of K, C, M by position
            self.tri = {}
            for name, b in (("K", self.Kb), ("C", self.Cb), ("M", self.Mb)):
                d = np.zeros(n)
                du = np.zeros(n)
                d[self.ui[self.dg]] = b[self.dg]
                du[self.ui[self.up]] = b[self.up]
                self.tri[name] = (d, du)
            self.c_off = bool(np.any(self.tri["C"][1] != 0))   # C not diagonal

    def coefficients(self, w):
        """Element stiffness (R, ne) and viscous coefficient (R, ne) at frequencies w;
        None, None for constant laws."""
        if not self.varying:
            return None, None
        k, d = self.laws.element(w)
        return k, d / w[:, None]

    def entries(self, s, k, c):
        """Band entries of Q(s) for each row: (R, n_uniq) complex."""
        if k is None:
            if self.bw == 1:  # (d, du) of every row directly
                (kd, ku), (cd, cu), (md, _) = self.tri["K"], self.tri["C"], self.tri["M"]
                sc = s[:, None]
                d = sc * md           # ((s m + c) s + k), in place
                d += cd
                d *= sc
                d += kd
                if self.c_off:
                    du = sc * cu
                    du += ku
                else:
                    du = np.broadcast_to(ku.astype(complex), d.shape)
                return ("tri", d, du)
            return (self.Kb[None, :] + s[:, None] * self.Cb[None, :]
                    + (s * s)[:, None] * self.Mb[None, :])
        v = (self.S @ (k + s[:, None] * c).T).T.astype(complex)
        v[:, self.diag_entry] += (s * s)[:, None] * self.m + s[:, None] * self.cq
        return v

    @staticmethod
    def _tri_mul(d, du, x):
        """Symmetric tridiagonal (diagonal d, superdiagonal du[:-1]) times each row."""
        y = d * x
        y[:, :-1] += du[..., :-1] * x[:, 1:]
        y[:, 1:] += du[..., :-1] * x[:, :-1]
        return y

    def apply_dq(self, s, c, x):
        """``Q'(s) x = (2 s M + C) x`` for each row (x: (R, n) in permuted order)."""
        if c is None:
            if self.bw == 1:
                cd, cu = self.tri["C"]
                t = s[:, None] * (2 * self.m)
                t += cd
                t *= x
                if self.c_off:
                    t[:, :-1] += cu[:-1] * x[:, 1:]
                    t[:, 1:] += cu[:-1] * x[:, :-1]
                return t
            return 2 * s[:, None] * self.m * x + (self.Cp @ x.T).T
        tw = (self.BTp @ x.T).T
        return 2 * s[:, None] * self.m * x + (self.BTpT @ (c * tw).T).T + self.cq * x

    def apply_q(self, s, k, c, x):
        """``Q(s) x`` for each row."""
        if k is None and self.bw == 1:
            _, d, du = self.entries(s, None, None)
            return self._tri_mul(d, du, x)
        if k is None:
            k = np.broadcast_to(self.laws.k0, (s.size, self.laws.k0.size))
            c = np.broadcast_to(self.laws.c0, (s.size, self.laws.c0.size))
        tw = (self.BTp @ x.T).T
        kx = (self.BTpT @ ((k + s[:, None] * c) * tw).T).T
        return (s * s)[:, None] * self.m * x + s[:, None] * self.cq * x + kx

    def max_coefficients(self, k, c):
        """Largest |k| and |c| (for the residual scale)."""
        if k is None:
            return np.max(np.abs(self.laws.k0)), np.max(np.abs(self.laws.c0), initial=0.0)
        return np.max(np.abs(k)), np.max(np.abs(c), initial=0.0)

    def solve(self, vals, rhs):
        """Solve Q x = rhs for every row: one LAPACK call on the block-diagonal band."""
        from scipy.linalg import lapack

        R, n = rhs.shape
        if self.bw == 1:
            if isinstance(vals, tuple):
                _, d, du = vals
                du = np.array(du, dtype=complex)   # a fresh, writable copy
            else:
                d = np.zeros((R, n), complex)
                du = np.zeros((R, n), complex)
                d[:, self.ui[self.dg]] = vals[:, self.dg]
                du[:, self.ui[self.up]] = vals[:, self.up]  # du[i] = Q[i, i+1]
            du[:, -1] = 0.0                                 # no coupling between rows
            du = du.reshape(-1)[:-1]
            _, _, _, x, info = lapack.zgtsv(du.copy(), d.reshape(-1), du,
                                            rhs.reshape(-1), overwrite_d=1, overwrite_du=1,
                                            overwrite_dl=1, overwrite_b=1)
        else:
            b = self.bw
            ab = np.zeros((3 * b + 1, R, n), complex)
            ab[2 * b + self.ui - self.uj, :, self.uj] = vals.T
            _, _, x, info = lapack.zgbsv(b, b, ab.reshape(3 * b + 1, R * n),
                                         rhs.reshape(-1))
        if info < 0:
            raise _Fallback(f"LAPACK argument error {info}")
        return np.asarray(x).reshape(R, n)


def _refined_modes(system: System, laws) -> DampedModes:
    """Every complex mode by Newton iteration from the undamped modes (banded solves)."""
    graph, ratio = system.graph
    reduced, keep, E_u = system.reduced_graph
    n_rb = system.rigid_body_count
    n_el = reduced.n_nodes - n_rb
    if n_el < 1:
        raise _Fallback("no elastic mode")
    omega, v = _starts(reduced, n_el, n_rb)
    q0 = ratio[:, None] * (E_u @ v)                    # (n_dofs, n_el)
    P = _Pencil(system, laws)
    x0 = np.ascontiguousarray(q0[P.perm].T)            # (n_el, n)
    m = P.m
    k, c = P.coefficients(omega)
    if c is None:   # constant C: C x of every mode by one sparse product
        Cx = np.asarray(P.Cp @ x0.T).T

        def coupling(j):
            return np.einsum("ri,ri->r", x0[:-j], Cx[j:])
        num = np.einsum("ri,ri->r", x0, Cx)
    else:           # the laws at each mode's frequency
        tw = (P.BTp @ x0.T).T

        def coupling(j):
            return (np.einsum("re,re,re->r", c[:-j], tw[:-j], tw[j:])
                    + (P.cq * x0[:-j] * x0[j:]).sum(axis=1))
        num = np.einsum("re,re->r", c, tw * tw) + (P.cq * x0 * x0).sum(axis=1)
    den = 2 * omega * np.einsum("ri,i,ri->r", x0, m, x0)
    zeta = num / den
    if np.any(zeta > _REFINE_ZETA):
        raise _Fallback(f"strongly damped (estimated zeta up to {zeta.max():.2g})")
    s0 = omega * (-zeta + 1j * np.sqrt(np.maximum(1 - zeta**2, 0.0)))
    x0 = x0.astype(complex)
    del q0
    # Modes that non-proportional damping couples strongly -- neighbours whose modal
    # damping coupling |s C_rs| is not small against |w_r^2 - w_s^2|, and the lowest,
    # heavily damped modes -- could run from one undamped start to a neighbour's pole:
    # they start from the Ritz pairs of the problem projected on their group and two
    # neighbours each side (QZ, 2m x 2m).
    flag = np.zeros(n_el, bool)
    for j in (1, 2):
        if n_el > j:
            crs = coupling(j)
            gamma = np.abs(crs) * omega[j:] / np.abs(omega[j:]**2 - omega[:-j]**2)
            hit = ~(gamma < _COUPLED)
            for i in range(j + 1):
                flag[i:n_el - j + i] |= hit
    heavy = np.flatnonzero(zeta > _HEAVY)
    if heavy.size:
        flag[:heavy.max() + 1] = True
    edges = np.flatnonzero(np.diff(np.r_[0, flag.astype(int), 0]))
    for a, b in zip(edges[0::2], edges[1::2], strict=True):   # modes a..b-1
        if b - a > _CLUSTER_MAX:
            raise _Fallback(f"{b - a} modes coupled by the damping")
        lo, hi = max(0, a - 2), min(n_el, b + 2)
        ritz_s, ritz_x = _ritz_starts(P, omega[lo:hi], x0[lo:hi].real)
        s0[a:b], x0[a:b] = ritz_s[a - lo:b - lo], ritz_x[a - lo:b - lo]
    chunk = max(1, (1 << 17) // P.n)
    poles = np.empty(n_el, complex)
    X = np.empty((n_el, P.n), complex)
    for a in range(0, n_el, chunk):
        sl = slice(a, min(n_el, a + chunk))
        poles[sl], X[sl] = _newton(P, s0[sl], x0[sl])
    real = np.zeros(0)
    if n_rb:
        real = _rigid_poles(P, system, P.n, n_rb, float(np.median(omega)))
    # completeness: n_el distinct poles with Im s > 0 are all of them (the 2n eigenvalues
    # of a real quadratic pencil come in conjugate pairs, n_rb of them at s = 0)
    if np.any(poles.imag <= 0):
        raise _Fallback("a mode converged to a real pole (overdamped)")
    o = np.argsort(np.abs(poles))
    ps = poles[o]
    gap = np.abs(np.diff(ps))
    if np.any(gap <= 1e-8 * np.abs(ps[1:])):
        raise _Fallback("two modes converged to the same pole")
    T = system.T
    ident = (T.shape[0] == T.shape[1] == T.nnz and np.all(T.data == 1.0)
             and np.array_equal(T.indices, np.arange(T.shape[0])))
    if ident:  # scale the rows (contiguous), then one transpose into station order
        Xo = X[o][:, P.pos]
        ref = system.station_index(system.train.reference_station)
        mag2 = Xo.real**2 + Xo.imag**2
        big = np.argmax(mag2, axis=1)
        rows = np.arange(n_el)
        use_ref = mag2[:, ref] > 1e-4 * mag2[rows, big]
        piv = np.where(use_ref, Xo[:, ref], Xo[rows, big])
        shapes = (Xo / piv[:, None]).T
    else:
        q = np.empty((P.n, n_el), complex)
        q[P.perm] = X[o].T
        shapes = _scale_shapes(system, T @ q)
    return DampedModes(poles=ps, shapes=shapes, real_poles=real,
                       stations=system.stations, solver="refined")


def _starts(graph, n_el: int, n_rb: int):
    """Undamped modes as starting points (mass-scaled shapes ``u``).

    A chain takes MRRR on its formed tridiagonal ``M^-1/2 K M^-1/2`` (LAPACK ``stemr``,
    absolute accuracy ~ eps lambda_max: enough for a start, Newton gives the accuracy);
    other graphs the undamped solver.
    """
    path = graph.path_order()
    if path is None or graph.n_nodes <= 2:
        omega, v, _ = _solve(graph, n_el, n_rb, "auto")
        return omega, v
    order, w_in, g0, g1 = path
    m = graph.mass[order]
    n = len(order)
    d = np.zeros(n)
    d[:-1] += w_in / m[:-1]
    d[1:] += w_in / m[1:]
    d[0] += g0 / m[0]
    d[-1] += g1 / m[-1]
    offd = -w_in / np.sqrt(m[:-1] * m[1:])
    lam, vec = sla.eigh_tridiagonal(d, offd)
    first = n - n_el
    u = np.empty((graph.n_nodes, n_el))
    u[order] = vec[:, first:] / np.sqrt(m)[:, None]
    return np.sqrt(np.maximum(lam[first:], 0.0)), u


def _ritz_starts(P: _Pencil, omega: np.ndarray, V: np.ndarray):
    """Ritz values and vectors of the quadratic problem on the span of modes ``V``.

    ``V`` (m, n): undamped shapes (rows).  The laws are taken at each mode's own
    frequency, symmetrised (only a start: Newton makes it consistent).  Returns the m
    oscillatory Ritz pairs of lowest ``|s|``.
    """
    m = V.shape[0]
    k, c = P.coefficients(omega)
    if c is None:
        c = np.broadcast_to(P.laws.c0, (m, P.laws.c0.size))
    tw = (P.BTp @ V.T)                        # (ne, m)
    cm = np.sqrt(c.T[:, :, None] * c.T[:, None, :].clip(min=0))  # (ne, m, m) geometric
    Cm = np.einsum("ea,eab,eb->ab", tw, cm, tw) + (V * P.cq) @ V.T
    Km = np.diag(omega**2 * np.einsum("ai,i,ai->a", V, P.m, V))
    Mm = (V * P.m) @ V.T
    Z, I = np.zeros((m, m)), np.eye(m)
    s, X = sla.eig(np.block([[Z, I], [-Km, -Cm]]), np.block([[I, Z], [Z, Mm]]))
    osc = np.flatnonzero(np.isfinite(s) & (s.imag > 0))
    if osc.size < m:
        raise _Fallback("the projected problem has overdamped modes")
    osc = osc[np.argsort(np.abs(s[osc]))][:m]
    return s[osc], (X[:m, osc].T @ V)


def _newton(P: _Pencil, s: np.ndarray, x: np.ndarray, w_fixed: float | None = None):
    """Nonlinear inverse iteration (Newton on ``Q(s) x = 0``, ``u x = 1``), batched.

    ``y = Q(s)^-1 Q'(s) x``, ``s <- s - x^H x / x^H y``, ``x <- y / ||y||``: quadratic
    convergence to the pole nearest the start.  The laws are re-evaluated at ``|s|``
    every step, so the limit is consistent with them (or at ``w_fixed`` if given).
    Converged rows leave the batch.
    """
    s = np.asarray(s, complex).copy()
    x = np.asarray(x, complex).copy()
    x /= np.linalg.norm(x, axis=1)[:, None]   # ||x|| = 1 throughout: x^H x = 1
    done = np.zeros(s.size, bool)
    act = np.arange(s.size)
    prev = np.zeros(s.size)
    kmax, cmax = P.max_coefficients(None, None)
    mmax = float(np.max(P.m))
    cmax = max(cmax, float(np.max(P.cq, initial=0.0)))

    def floor(sv):
        # round-off floor of a pole: eps ||Q(s)|| / ||Q'(s)|| (a low pole of a stiff
        # train cannot be resolved below it)
        a = np.abs(sv)
        return 64 * np.finfo(float).eps * (4 * kmax + a * cmax + a * a * mmax) / (
            2 * a * mmax + cmax)

    for _ in range(_REFINE_ITER):
        sa, xa = s[act], x[act]
        k, c = P.coefficients(np.abs(sa) if w_fixed is None else np.full(act.size, w_fixed))
        y = P.solve(P.entries(sa, k, c), P.apply_dq(sa, c, xa))
        uy = np.vecdot(xa, y)   # x^H y (u = x^H of the current iterate), no copy
        uy = np.where(uy == 0, 1.0, uy)
        step = 1.0 / uy
        s[act] = sa - step
        x[act] = y / np.sqrt(np.vecdot(y, y).real)[:, None]
        a_new = np.abs(s[act])
        h = np.abs(step)
        # in the quadratic regime the error left after this step is ~ h^3 / h_prev^2
        # (e_k+1 = C e_k^2 with C = h / h_prev^2): accept when that is below the tolerance
        pa = prev[act]
        pred = np.full(h.shape, np.inf)
        np.divide(h**3, pa * pa, out=pred, where=pa * pa > 0)
        small = ((h <= np.maximum(_REFINE_TOL * a_new, floor(s[act])))
                 | ((pred <= 0.01 * _REFINE_TOL * a_new) & (h <= 1e-6 * a_new)))
        prev[act] = h
        done[act[small]] = True
        act = act[~small]
        if not act.size:
            break
    # round-off may keep the last steps just above the tolerance: the residual decides
    if act.size:
        done[act[np.abs(step[~small]) <= 1e-10 * np.abs(s[act])]] = True
    k, c = P.coefficients(np.abs(s) if w_fixed is None else np.full(s.size, w_fixed))
    r = P.apply_q(s, k, c, x)
    kmax, cmax = P.max_coefficients(k, c)
    a = np.abs(s)
    scale = a**2 * np.max(P.m) + a * (4 * cmax + np.max(P.cq, initial=0.0)) + 4 * kmax
    res = np.sqrt(np.vecdot(r, r).real) / (scale * np.sqrt(np.vecdot(x, x).real))
    if not np.all(done) or np.any(~np.isfinite(res)) or np.any(res > _RESIDUAL):
        raise _Fallback(f"a mode did not converge (relative residual {np.nanmax(res):.1e})")
    return s, x


def _rigid_poles(P: _Pencil, system: System, n: int, n_rb: int,
                 w_ref: float) -> np.ndarray:
    """Real poles of the rigid-body modes: ``0`` each, and the decay pole if damped."""
    from scipy.sparse.csgraph import connected_components

    # rigid-body shapes: the speed ratios over each stiffness-connected group that no
    # spring ties to ground (every twist is then zero)
    _, ratio = system.graph
    K = system.K.tocsr()
    ncomp, label = connected_components(abs(K) + sp.eye(n), directed=False)
    phis = []
    for g in range(ncomp):
        z = np.where(label == g, ratio, 0.0)
        z = z / np.linalg.norm(z)
        if np.linalg.norm(K @ z) <= 1e-9 * abs(K).max():
            phis.append(z)
    if len(phis) != n_rb:
        raise _Fallback("rigid-body modes not found")
    Phi = np.array(phis)[:, P.perm]
    c0 = np.einsum("ri,ri->r", Phi, P.apply_dq(np.zeros(n_rb, complex),
                                               P.coefficients(np.ones(n_rb))[1], Phi).real)

    mm = (P.m * Phi * Phi).sum(axis=1)
    s0 = -c0 / mm
    out = [0.0] * n_rb
    damped = np.abs(s0) > 0
    if np.any(damped):
        # a decay has no frequency: the laws at the median undamped frequency, as QZ
        s, _ = _newton(P, s0[damped].astype(complex), Phi[damped].astype(complex),
                       w_fixed=w_ref)
        if (np.any(np.abs(s.imag) > 1e-9 * np.abs(s))
                or np.any(np.abs(s) < 1e-3 * np.abs(s0[damped]))):
            raise _Fallback("rigid-body decay pole not real")
        out += list(s.real)
    return np.sort(np.asarray(out, float))


def _scale_shapes(system: System, theta: np.ndarray) -> np.ndarray:
    ref = system.station_index(system.train.reference_station)
    mag = np.abs(theta)
    big = mag.max(axis=0)
    at_ref = theta[ref]
    peak = theta[np.argmax(mag, axis=0), np.arange(theta.shape[1])]
    return theta / np.where(np.abs(at_ref) > 0.01 * big, at_ref, peak)


def _dense_modes(system: System, laws) -> DampedModes:
    """QZ on the first-order pencil; frequency-dependent laws by per-mode iteration."""
    n = system.n_dofs
    M = system.M.toarray()
    Tq = system.T
    BT = (system.B @ Tq).toarray()
    c_st = np.diag((Tq.T @ sp.diags(laws.c_station) @ Tq).toarray()).copy()
    Cm = (system.C.toarray() - (BT.T * system.element_damping) @ BT
          - np.diag((Tq.T @ sp.diags(system.station_damping) @ Tq).diagonal())
          if laws.modal is not None else None)

    def matrices(w):
        k, d = laws.element(np.array([w]))
        K = (BT.T * k[0]) @ BT
        C = (BT.T * (d[0] / w)) @ BT + np.diag(c_st)
        if Cm is not None:
            C = C + Cm
        return K, C

    if laws.frequency_dependent:
        try:
            w_ref = float(np.median(natural_modes(system, damped=False).omega))
        except AnalysisError:
            w_ref = 1.0
        K, C = matrices(w_ref)
    else:
        K, C = system.K.toarray(), system.C.toarray()
    Z = np.zeros((n, n))
    I = np.eye(n)
    A = np.block([[Z, I], [-K, -C]])
    B = np.block([[I, Z], [Z, M]])
    s, X = sla.eig(A, B)
    finite = np.isfinite(s)
    s, X = s[finite], X[:, finite]
    scale = np.max(np.abs(s)) if s.size else 1.0
    tol = 1e-9 * scale
    osc = s.imag > tol
    real = np.abs(s.imag) <= tol
    order = np.argsort(np.abs(s[osc]))
    poles = s[osc][order]
    q = X[:n, osc][:, order]
    if laws.frequency_dependent and poles.size:
        # each oscillatory pole iterated to consistency with the laws at |s|
        for j in range(poles.size):
            sj, xj = poles[j], q[:, j]
            for _ in range(_REFINE_ITER):
                K, C = matrices(abs(sj))
                Q = sj * sj * M + sj * C + K
                try:
                    y = np.linalg.solve(Q, (2 * sj * M + C) @ xj)
                except np.linalg.LinAlgError:   # exactly singular: s is the pole
                    break
                u = q[:, j].conj()
                uy = u @ y
                step = (u @ xj) / uy
                sj, xj = sj - step, y / uy
                if abs(step) <= _REFINE_TOL * abs(sj):
                    break
            poles[j], q[:, j] = sj, xj
        order = np.argsort(np.abs(poles))
        poles, q = poles[order], q[:, order]
    theta = system.T @ q
    return DampedModes(poles=poles, shapes=_scale_shapes(system, theta),
                       real_poles=np.sort(s[real].real), stations=system.stations)


def modal_damping_ratio(system: System, shapes: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """Modal approximation of the damping ratios, ``phi^T C phi / (2 omega phi^T M phi)``.

    Exact for proportional damping, first order in the damping otherwise; what
    :func:`natural_modes` gives when it does not solve for complex modes.

    Parameters
    ----------
    system : System
        The assembled system.
    shapes : numpy.ndarray, shape (n_stations, n_modes)
        Station angles of each mode (own rotation, any scaling).
    omega : numpy.ndarray
        Natural frequencies, rad/s.

    Returns
    -------
    numpy.ndarray
        Damping ratio of each mode.
    """
    index = {s: i for i, s in enumerate(system.stations)}
    q = np.asarray(shapes, dtype=float)[[index[d] for d in system.dofs]]
    num = np.einsum("ij,ij->j", q, system.C @ q)
    den = 2.0 * np.asarray(omega, dtype=float) * np.einsum("ij,ij->j", q, system.M @ q)
    return num / den


def mode_result(system: System, omega: np.ndarray, theta: np.ndarray, *, method: str,
                damped: DampedModes | None = None) -> ModeResult:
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

    Returns
    -------
    ModeResult
    """
    omega = np.asarray(omega, dtype=float)
    theta = np.real(np.asarray(theta, dtype=float)).reshape(len(system.stations), -1)
    ref = system.station_index(system.train.reference_station)
    mag = np.abs(theta)
    big = mag.max(axis=0) if theta.size else np.zeros(theta.shape[1])
    if np.any(big == 0):
        raise AnalysisError(f"mode {int(np.flatnonzero(big == 0)[0]) + 1} has a zero shape")
    at_ref = theta[ref]
    peak = theta[np.argmax(mag, axis=0), np.arange(theta.shape[1])]
    shapes = theta / np.where(np.abs(at_ref) > 0.01 * big, at_ref, peak)
    J = system.station_inertia
    twist = system.B @ shapes
    m_modal = J @ shapes**2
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


def _all_nodes(system: System, shapes: np.ndarray) -> _NodeTable:
    """Nodes of every mode: stations at zero, and sign changes along each element.

    A node lies in an element where its two ends, referred to its ``from`` side
    (``a = phi_from``, ``b = ratio * phi_to``), have opposite signs; assuming a linear
    twist distribution it sits at the fraction ``a / (a - b)`` from the ``from`` end.
    Elements to ground are skipped (a fixed end is a node by definition).  A station
    whose amplitude is at most :data:`NODE_THRESHOLD` (1e-6) of the mode's largest is
    taken as standing still: it is no end of a sign change (so rounding noise about
    an exact zero, or in a part of the train the mode does not reach, makes no
    nodes), and it counts as a node only if a spring (k > 0) joins it to a moving
    station.
    The nodes of a mode are found when that mode is first read (see
    :class:`_NodeTable`).
    """
    idx = {n: i for i, n in enumerate(system.stations)}
    els = [e for e in system.elements if GROUND not in (e.from_, e.to)]
    ia = np.array([idx[e.from_] for e in els], dtype=int)
    ib = np.array([idx[e.to] for e in els], dtype=int)
    ratio = np.array([e.ratio for e in els], dtype=float)
    names = [e.name for e in els]
    stiff = np.array([e.stiffness > 0 for e in els], dtype=bool)
    return _NodeTable(system.stations, ia, ib, ratio, names, stiff, shapes)


class _NodeTable(Sequence):
    """The nodes of every mode: ``table[j]`` is the tuple of :class:`Node` of mode j+1.

    Behaves as a read-only tuple of tuples (indexing, slicing, iteration, ``len``,
    ``==``), but finds the nodes of a mode only when that mode is first read, and keeps
    them: all modes of a 1,000-station chain have ~500,000 nodes, whose Python objects
    cost more than the eigensolution and are rarely all read.
    """

    def __init__(self, stations, ia, ib, ratio, names, stiff, shapes):
        self._stations, self._ia, self._ib = stations, ia, ib
        self._ratio, self._names, self._stiff = ratio, names, stiff
        self._shapes = shapes
        self._n = shapes.shape[1]
        self._cache: dict[int, tuple[Node, ...]] = {}

    def _build(self, j: int) -> tuple[Node, ...]:
        ia, ib, stiff = self._ia, self._ib, self._stiff
        phi = self._shapes[:, j]
        # Amplitudes below NODE_THRESHOLD of the mode's largest are taken as zero: their
        # sign is rounding noise, and sign changes between them are not nodes.
        tiny = NODE_THRESHOLD * np.max(np.abs(phi))
        zero = np.abs(phi) <= tiny
        # A station at zero is a node only where a spring ties it to moving stations:
        # a part held by a pure damper (a viscous-damper ring, k = 0) stands still in
        # the undamped modes without being a node of the elastic line.
        tied = np.zeros(len(phi), dtype=bool)
        np.logical_or.at(tied, ia[stiff], ~zero[ib[stiff]])
        np.logical_or.at(tied, ib[stiff], ~zero[ia[stiff]])
        nodes = [Node(element=None, fraction=0.0, station=self._stations[i])
                 for i in np.flatnonzero(zero & tied)]
        a = phi[ia]
        b = self._ratio * phi[ib]
        cross = (a * b < 0) & ~zero[ia] & ~zero[ib]
        for e in np.flatnonzero(cross):
            nodes.append(Node(element=self._names[e], fraction=float(a[e] / (a[e] - b[e]))))
        return tuple(nodes)

    def __len__(self) -> int:
        return self._n

    def __getitem__(self, j):
        if isinstance(j, slice):
            return tuple(self[k] for k in range(*j.indices(self._n)))
        j = int(j)
        if j < 0:
            j += self._n
        if not 0 <= j < self._n:
            raise IndexError("mode index out of range")
        got = self._cache.get(j)
        if got is None:
            got = self._cache[j] = self._build(j)
        return got

    def __eq__(self, other) -> bool:
        if isinstance(other, Sequence):
            return tuple(self) == tuple(other)
        return NotImplemented

    __hash__ = None

    def __repr__(self) -> str:
        return f"<nodes of {self._n} modes>"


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
