"""The undamped modal basis of an assembled system, for the damping models that are
defined on the modes (:class:`~torsion.assembly.damping.ModalDamping`) and for modal
superposition.  A kernel on the system's reduced spring graph (numpy and LAPACK only),
so that :func:`~torsion.assembly.system.assemble` can form a modal damping matrix
without reaching up into the analysis layer; :mod:`torsion.analysis.modal_undamped`
re-exports it.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla


def all_modes(system, count: int | None = None):
    """Every undamped mode, rigid-body ones first, as the forced response uses them.

    The same dense solver as ``solver="dense"`` of :func:`~torsion.analysis.modal.
    natural_modes` (SVD of the factor ``G`` of the reduced spring graph, full matrices so
    that the rigid-body null space is included), returned in the coordinates ``q``.

    Parameters
    ----------
    system : System
        The assembled system.
    count : int, optional
        Keep only the lowest ``count`` modes (rigid-body modes included).

    Returns
    -------
    Phi : numpy.ndarray, shape (n_q, n_m)
        Mode shapes in ``q``, mass-normalised (``Phi^T M Phi = I``).
    omega : numpy.ndarray, shape (n_m,)
        Natural frequencies, rad/s, rising (0 for the rigid-body modes).
    n_rb : int
        Number of rigid-body modes.
    """
    reduced, _, E_u = system.reduced_graph
    ratio = system.graph[1]
    n = reduced.n_nodes
    n_rb = system.rigid_body_count
    G = reduced.factor().toarray()
    if G.shape[0]:
        _, sig, vt = sla.svd(G, full_matrices=True, lapack_driver="gesdd")
    else:  # no spring at all: every node is a rigid body
        sig, vt = np.zeros(0), np.eye(n)
    s = np.zeros(n)
    s[:min(sig.size, n)] = sig[:n]
    omega, w = s[::-1].copy(), vt[::-1].T  # rising
    omega[:n_rb] = 0.0
    v = w / np.sqrt(reduced.mass)[:, None]
    Phi = ratio[:, None] * np.asarray(E_u @ v)
    if count is not None:
        Phi, omega = Phi[:, :count], omega[:count]
    return Phi, omega, n_rb


def modal_damping_matrix(system, modal) -> np.ndarray:
    """``C = M Phi diag(2 zeta_r w_r) Phi^T M`` over the elastic modes, in q.

    Parameters
    ----------
    system : System
        The assembled system (its undamped modes, :func:`all_modes`).
    modal : ModalDamping
        The modal damping ratios (``ratios_for(n_elastic)``).

    Returns
    -------
    numpy.ndarray, shape (n_q, n_q)
        The damping matrix in the coordinates ``q``, N*m*s/rad.
    """
    Phi, om, nrb = all_modes(system)
    zeta = modal.ratios_for(len(om) - nrb)
    diag = np.zeros(len(om))
    diag[nrb:] = 2 * zeta * om[nrb:]
    Mq = system.M.diagonal()
    MP = Phi * Mq[:, None]
    return (MP * diag) @ MP.T
