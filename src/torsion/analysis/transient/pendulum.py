"""The exact (large-swing) centrifugal pendulum absorber in the time domain.

A ``[[pendulum_absorber]]`` (:mod:`torsion.model.pendulum`) is assembled as a station
``NAME.pendulum`` (angle ``beta``, inertia ``J_a = count b^2/d``) joined to its hub
(angle ``psi``) by a spring of zero standstill stiffness (its viscous ``damping``
only).  The swing is ``phi = kappa (beta - psi)``, ``kappa = b / d`` (``(R + r) / r``
for a point mass).  With ``u = psi'`` and ``w = psi' + phi'`` the exact kinetic energy
of the ``count`` pendulums (point mass ``m`` at ``r`` from a pivot at ``R``, rotary
inertia ``I`` about the mass centre; gravity neglected) is

    T = 1/2 count [m R^2 u^2 + (m r^2 + I) w^2 + 2 m R r u w cos(phi)]
      = T_lin + c u w (cos(phi) - 1),        c = count m R r,

where ``T_lin`` (``cos = 1``) is *exactly* what the assembled inertias hold (the hub's
``a - b^2/d`` and ``J_a`` at ``beta``, ``a = m (R + r)^2 + I``, ``b = m r (R + r) + I``,
``d = m r^2 + I``).  So the model's coordinates are kept and only the correction
``dT = c u w (cos(phi) - 1)`` is added.  Lagrange's equations of ``dT`` give, in the
station angles ``(psi, beta)``, a state-dependent inertia ``H`` and a force ``g``:

    (M + H) theta'' = F + g,   H = c (cos(phi) - 1) [[2 (1 - kappa), kappa], [kappa, 0]],
    g_psi  = c kappa u w sin(phi) + c sin(phi) phi' (w + (1 - kappa) u),
    g_beta = -c kappa u^2 sin(phi).

Linearised about ``phi = 0`` at ``u = Omega``: ``H = 0`` and ``g_beta = -c kappa^2
Omega^2 (beta - psi) = -g_psi``, the pend12 tuned absorber with ``k = speed_stiffness
Omega^2`` and order ``n = sqrt(R / r)`` (``sqrt(m R r / d)``); ``H`` and the ``phi
phi'`` terms are second order.  ``H`` couples only each hub to its pendulum stations, so
the integrator solves that small dense block per evaluation
(:class:`~torsion.analysis.transient.nonlinear._Segment`) and the rest of the train keeps
its diagonal inertia; ``g`` and ``H a`` are folded into the coordinate forces, so the
drive's work and the stuck-friction torques see the exact inertia.  The kinetic energy
of the energy balance adds ``dT`` (:meth:`Pendulums.energy`).  A rigid-arm pendulum
(``pendulum_inertia``) is the same with its ``kappa``; a bifilar one (``own_inertia``)
is a point mass on its path.
"""

from __future__ import annotations

import numpy as np

from ...errors import ModelError


class Pendulums:
    """The pendulum absorbers of an assembled system, as arrays over the pendulums.

    Parameters
    ----------
    system : torsion.assembly.System
        The assembled system (its train keeps the ``[[pendulum_absorber]]`` components).

    Attributes
    ----------
    names : tuple of str
        The absorbers' names.
    coords : numpy.ndarray of int
        The coordinates their hub and pendulum stations move (the local set).
    c, kappa : numpy.ndarray
        ``count m R r`` and ``b / d`` of each absorber.
    th, tb : numpy.ndarray, shape (n_pendulums, n_local)
        Rows of ``T`` on the local coordinates: hub and pendulum station angles.

    Raises
    ------
    ModelError
        For a shaft with ``speed_stiffness`` that no pendulum absorber made (its
        geometry is unknown), or a pendulum on a massless coordinate.
    """

    def __init__(self, system):
        from ...model.pendulum import PendulumAbsorber

        train = system.train
        comps = {f"{p.name}[pendulum]": p for p in getattr(train, "components", ())
                 if isinstance(p, PendulumAbsorber)}
        hits = []
        for sh in getattr(train, "shafts", ()):
            if not getattr(sh, "speed_stiffness", 0.0):
                continue
            p = comps.get(sh.name)
            if p is None:
                raise ModelError(
                    f"shaft {sh.name!r} has a speed_stiffness but is not the spring of a "
                    "[[pendulum_absorber]]: the time-domain simulation needs the "
                    "pendulum's geometry (model it as a [[pendulum_absorber]])")
            hits.append((p, system.station_index(p.attach),
                         system.station_index(f"{p.name}.pendulum")))
        self.n = len(hits)
        self.names = tuple(p.name for p, _, _ in hits)
        if not self.n:
            return
        T = system.T.tocsr()
        rows = _rows(T, [h for _, h, _ in hits] + [b for _, _, b in hits])
        self.coords = np.unique(np.concatenate([r[0] for r in rows]))
        loc = {int(j): i for i, j in enumerate(self.coords)}
        full = np.zeros((2 * self.n, self.coords.size))
        for i, (cols, vals) in enumerate(rows):
            for j, a in zip(cols, vals, strict=True):
                full[i, loc[int(j)]] = a
        self.th, self.tb = full[:self.n], full[self.n:]
        m_diag = np.asarray(system.M.diagonal(), float)[self.coords]
        if np.any(m_diag <= 0):
            bad = system.dofs[int(self.coords[np.flatnonzero(m_diag <= 0)[0]])]
            raise ModelError(f"the pendulum absorber's hub {bad!r} has no inertia: give it "
                             "an inertia for the time-domain simulation")
        self.c = np.array([p.count * p.mass * p.radius * p.path_length for p, _, _ in hits])
        self.kappa = np.array([p.swing_ratio for p, _, _ in hits])

    def __bool__(self) -> bool:
        return self.n > 0

    def _kin(self, ql, vl):
        """Swing, its rate, hub speed and ``w`` (pendulums on axis 0)."""
        psi, beta = self.th @ ql, self.tb @ ql
        u, vb = self.th @ vl, self.tb @ vl
        k = self.kappa.reshape((-1,) + (1,) * (np.ndim(ql) - 1))
        phi = k * (beta - psi)
        dphi = k * (vb - u)
        return phi, dphi, u, u + dphi

    def terms(self, ql, vl):
        """The exact extra force ``g`` and inertia ``H`` on the local coordinates.

        Parameters
        ----------
        ql, vl : numpy.ndarray, shape (n_local,)
            Local coordinates and speeds.

        Returns
        -------
        g : numpy.ndarray, shape (n_local,)
        H : numpy.ndarray, shape (n_local, n_local)
        """
        phi, dphi, u, w = self._kin(ql, vl)
        c, k = self.c, self.kappa
        s, f = np.sin(phi), np.cos(phi) - 1.0
        g_h = c * k * u * w * s + c * s * dphi * (w + (1.0 - k) * u)
        g_b = -c * k * u * u * s
        g = self.th.T @ g_h + self.tb.T @ g_b
        hh, hb = 2.0 * c * f * (1.0 - k), c * f * k
        H = (self.th.T * hh) @ self.th + (self.th.T * hb) @ self.tb
        H = H + (self.tb.T * hb) @ self.th
        return g, H

    def force_jacobian(self, ql, vl):
        """``dg/dq`` and ``dg/dv`` on the local coordinates (forward differences: the
        Newton iteration's matrix only).

        Parameters
        ----------
        ql, vl : numpy.ndarray, shape (n_local,)

        Returns
        -------
        gq, gv : numpy.ndarray, shape (n_local, n_local)
        """
        g0, _ = self.terms(ql, vl)
        nl = ql.size
        gq = np.empty((nl, nl))
        gv = np.empty((nl, nl))
        for j in range(nl):
            h = 1e-7 * (1.0 + abs(ql[j]))
            dq = ql.copy()
            dq[j] += h
            gq[:, j] = (self.terms(dq, vl)[0] - g0) / h
            h = 1e-7 * (1.0 + abs(vl[j]))
            dv = vl.copy()
            dv[j] += h
            gv[:, j] = (self.terms(ql, dv)[0] - g0) / h
        return gq, gv

    def energy(self, Q, V):
        """``dT = c u w (cos(phi) - 1)`` summed over the absorbers, J.

        Parameters
        ----------
        Q, V : numpy.ndarray, shape (n_dofs,) or (n_t, n_dofs)
            Coordinates and speeds.

        Returns
        -------
        float or numpy.ndarray
        """
        Q, V = np.asarray(Q, float), np.asarray(V, float)
        phi, _, u, w = self._kin(Q[..., self.coords].T, V[..., self.coords].T)
        return np.sum(self.c.reshape((-1,) + (1,) * (phi.ndim - 1)) * u * w
                      * (np.cos(phi) - 1.0), axis=0)

    def swing(self, Q):
        """The swing ``phi`` of each absorber, rad, shape (n_pendulums, n_t).

        Parameters
        ----------
        Q : numpy.ndarray, shape (n_t, n_dofs)
        """
        ql = np.asarray(Q, float)[:, self.coords].T
        return self.kappa[:, None] * (self.tb @ ql - self.th @ ql)


class PendulumBlock:
    """A segment's pendulum inertia block: the unknowns the pendulums couple.

    Parameters
    ----------
    pend : Pendulums
    red : Reduction
        The segment's unknowns (:class:`~torsion.analysis.transient.reduce.Reduction`).
    """

    def __init__(self, pend, red):
        self.pend = pend
        A = red.A_m[pend.coords]
        A = A.toarray() if hasattr(A, "toarray") else np.asarray(A, float)
        self.P = np.flatnonzero(np.any(A != 0, axis=0))
        self.Ap = A[:, self.P]
        self.ad = np.asarray(red.a_d, float)[pend.coords]
        self.mP = np.asarray(red.m, float)[self.P]

    def solve(self, F, rhs, q, v, ad):
        """Accelerations of the coupled unknowns and the effective coordinate forces.

        Parameters
        ----------
        F : numpy.ndarray
            Coordinate forces without the pendulums (changed: ``+ g - H a`` on the
            local coordinates, so that ``M a = F`` holds on every coordinate).
        rhs : numpy.ndarray
            ``G F`` (changed: the coupled unknowns' rows).
        q, v : numpy.ndarray
            Coordinates and speeds.
        ad : float
            The drive's acceleration.

        Returns
        -------
        acc_P : numpy.ndarray
            Accelerations of the unknowns :attr:`P`.
        Minv : numpy.ndarray
            Inverse of their inertia block (for the Jacobian).
        """
        c = self.pend.coords
        g, H = self.pend.terms(q[c], v[c])
        Ap = self.Ap
        M = np.diag(self.mP) + Ap.T @ H @ Ap
        r = rhs[self.P] + Ap.T @ (g - H @ (self.ad * ad))
        Minv = np.linalg.inv(M)
        acc = Minv @ r
        F[c] += g - H @ (Ap @ acc + self.ad * ad)
        return acc, Minv

    def jacobian(self, q, v):
        """``dg/dz`` and ``dg/dw`` on the coupled unknowns.

        Parameters
        ----------
        q, v : numpy.ndarray
            Coordinates and speeds.

        Returns
        -------
        gz, gw : numpy.ndarray, shape (|P|, |P|)
        """
        c = self.pend.coords
        gq, gv = self.pend.force_jacobian(q[c], v[c])
        return self.Ap.T @ gq @ self.Ap, self.Ap.T @ gv @ self.Ap


def _rows(T, stations):
    """``(columns, values)`` of the rows of a CSR matrix."""
    out = []
    for i in stations:
        lo, hi = T.indptr[i], T.indptr[i + 1]
        out.append((T.indices[lo:hi], T.data[lo:hi]))
    return out


__all__ = ["Pendulums", "PendulumBlock"]
