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

import numpy as np

from ..assembly.damping import DampingAtFrequency
from ..assembly.system import System
from ..errors import AnalysisError
from .modal_damped import (  # noqa: F401  (re-exported: the solvers' home was here)
    _REFINE_MIN,
    _Fallback,
    _Pencil,
    _refined_modes,
    _refined_unsuitable,
)
from .modal_dense import _dense_modes
from .modal_kernel import quad_columns, use_kernel
from .modal_result import (  # noqa: F401  (re-exported: public names of this module)
    NODE_THRESHOLD,
    DampedModes,
    ModeResult,
    Node,
    _match_damping,
    mode_result,
)
from .modal_undamped import _DENSE_LIMIT, _golub_kahan, _solve  # noqa: F401  (re-exported)


# ============================================================================ solvers
def natural_modes(system: System, count: int | None = None, *, damped: bool | None = None,
                  solver: str = "auto", speed: float | None = None) -> ModeResult:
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
    speed : float, optional
        Reference speed, rad/s, at which speed-dependent stiffness (a pendulum
        absorber's, :mod:`torsion.assembly.speed`) is evaluated.  Default: the system as
        assembled, i.e. at standstill, where a pendulum swings freely (a zero-frequency
        mode counted with the rigid-body modes).  Ignored without such elements.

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
    if speed is not None:
        from ..assembly.speed import has_speed_stiffness, system_at_speed

        if has_speed_stiffness(system):
            result = natural_modes(system_at_speed(system, speed), count, damped=damped,
                                   solver=solver)
            return dataclasses.replace(result, method=result.method + (
                f"; speed-dependent stiffness at {speed * 30 / np.pi:.6g} rpm"))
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
    # referred angles of every coordinate, then station angles (skipped when the map
    # is the identity, as for a chain without massless stations or gears: each
    # product would copy n x count numbers)
    u = v if _is_identity(E_u) else E_u @ v
    q = u if np.all(ratio == 1.0) else ratio[:, None] * u
    theta = q if _is_identity(system.T) else system.T @ q
    dm = None
    if damped is None:
        damped = system.has_damping and system.n_dofs <= _DENSE_LIMIT
    if damped:
        dm = damped_modes(system)
    zeta = note = None
    if dm is None and system.has_damping:
        # No complex modes: the modal (diagonal) approximation of the damping ratio,
        # zeta = phi^T C phi / (2 omega phi^T M phi), exact for proportional damping
        # and first-order accurate for light damping (before the shapes are scaled:
        # mode_result may scale theta, which can be q, in place).
        zeta, note = _modal_damping(system, ratio, u, omega)
    # theta is ours (made afresh by the solver or the products above): scaled in place
    result = mode_result(system, omega, theta, method=f"eigen ({used})", damped=dm,
                         overwrite=True)
    if dm is not None and "held at" in dm.solver:
        result = dataclasses.replace(result, method=result.method + "; damping "
                                     + dm.solver.split("; ", 1)[1])
    if zeta is not None:
        result = dataclasses.replace(result, damping_ratio=zeta, method=result.method + note)
    return result


def _modal_damping(system: System, ratio: np.ndarray, u: np.ndarray, omega: np.ndarray):
    """``phi^T C phi / (2 omega phi^T M phi)`` of the referred shapes ``u`` (the
    laws at each mode's own frequency), and the note for the method label.  Large
    Fortran-ordered shapes take the compiled quadratic forms (no ``C @ q``)."""
    q = u if np.all(ratio == 1.0) else ratio[:, None] * u
    if use_kernel(q):
        num, den = quad_columns(system.C, q), quad_columns(system.M, q)
    else:   # (one C-ordered copy for both products: scipy would make one for each)
        qc = q if q.flags.c_contiguous else np.ascontiguousarray(q)
        num = np.einsum("ij,ij->j", q, system.C @ qc)
        den = np.einsum("ij,ij->j", q, system.M @ qc)
    laws = DampingAtFrequency(system, hold_tables=True)
    if laws.frequency_dependent:  # the laws at each mode's own frequency
        _, d = laws.element(omega)
        tw = (system.B @ (system.T @ q)).T
        num = num + np.einsum("je,je->j", d / omega[:, None] - laws.c0, tw * tw)
    zeta = num / (2.0 * omega * den)
    note = ", modal damping approximation"
    if laws.held:
        note += ("; frequency tables held at their end values beyond their range: "
                 + ", ".join(sorted(laws.held)))
    return zeta, note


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


def _is_identity(A) -> bool:
    """True if the sparse matrix ``A`` is the identity (square, ones on the diagonal)."""
    n = A.shape[0]
    if A.shape != (n, n) or A.nnz != n:
        return False
    A = A.tocsr()
    return bool(np.array_equal(A.indptr, np.arange(n + 1))
                and np.array_equal(A.indices, np.arange(n)) and np.all(A.data == 1.0))

