"""The mass matrix, forces and energies of a coupled rotor at one state (issue 14).

The equations are those of :mod:`torsion.rotor.coupled`:

    M(theta) Q'' = F(Q, Q') + f_ext,

    F_lat = -K q - C q' - sum_j theta_j' G_j q' - f_cubic(q) - theta_j'^2 dc/dpsi
    F_tors = -K_t u - C_t theta' - B^T (k3 x^3 + c3 v^3)

with ``u = theta - theta_ref`` (the angles relative to a reference rotation, so that
the twists ``x = B u`` are not differences of large angles) and ``v = B theta'``.
"""

from __future__ import annotations

import numpy as np


class CoupledForces:
    """Evaluates a :class:`~torsion.rotor.coupled.CoupledModel` at a state.

    Parameters
    ----------
    cm : CoupledModel
        The model.
    """

    def __init__(self, cm):
        self.cm = cm
        nl, nt = cm.nl, cm.nt
        # sum_j w_j G_j q' = Gcat @ (w outer q')
        self.Gcat = np.ascontiguousarray(cm.G.transpose(1, 0, 2).reshape(nl, nt * nl))
        # [K | Gcat] @ [q, w outer q']: stiffness and gyroscopic forces in one product
        self.KG = np.ascontiguousarray(np.hstack([cm.K_lat, self.Gcat]))
        self._z = np.empty(nl + nt * nl)
        self.rows = cm.cpl_k
        self.cols = nl + cm.cpl_j
        if len(set(zip(self.rows.tolist(), self.cols.tolist(), strict=True))) != self.rows.size:
            raise ValueError("two couplings on one entry")  # pragma: no cover
        self.has_cpl = cm.cpl_k.size > 0
        self.has_cub = cm.cub_k3.size > 0
        # the progressive beams' relative deflections d = D q (x), D q shifted (y)
        D = np.zeros((cm.cub_k3.size, nl))
        D[np.arange(cm.cub_k3.size), cm.cub_o] += 1.0
        D[np.arange(cm.cub_k3.size), cm.cub_i] -= 1.0
        self.Dx = D
        self.Dy = np.roll(D, 1, axis=1)
        self.has_tl = bool(np.any(cm.k3_el) or np.any(cm.c3_el))
        self.BT = np.ascontiguousarray(cm.B_el.T)
        # absolute damping: C_t times a uniform rotation (the twists' B 1 is 0: no gears)
        self.c_abs = cm.C_t.sum(axis=1)

    def couplings(self, theta):
        """``c_k`` and ``dc_k/dpsi`` of every coupling at the angles ``theta``.

        Parameters
        ----------
        theta : numpy.ndarray
            Absolute torsional angles, rad.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
        """
        cm = self.cm
        psi = theta[cm.cpl_j] + cm.cpl_b
        c, s = np.cos(psi), np.sin(psi)
        return cm.cpl_p * c + cm.cpl_s * s, -cm.cpl_p * s + cm.cpl_s * c

    def mass(self, theta, cval=None):
        """The mass matrix ``M(theta)``.

        Parameters
        ----------
        theta : numpy.ndarray
            Absolute torsional angles, rad.
        cval : numpy.ndarray, optional
            The couplings' ``c_k`` (computed when missing).

        Returns
        -------
        numpy.ndarray
        """
        M = self.cm.M0.copy()
        if self.has_cpl:
            if cval is None:
                cval = self.couplings(theta)[0]
            M[self.rows, self.cols] += cval
            M[self.cols, self.rows] += cval
        return M

    def forces(self, q, qd, u, ud, w_ref, dcval=None):
        """The forces ``F`` (without the external torques) and the dissipated power.

        Parameters
        ----------
        q, qd : numpy.ndarray
            Lateral coordinates and their speeds.
        u, ud : numpy.ndarray
            Torsional angles and speeds relative to the reference rotation (rad,
            rad/s): the damping and the twist rates act on these, so that a
            finite-difference Jacobian does not difference large absolute speeds.
        w_ref : float
            The reference speed, rad/s (absolute speeds ``w_ref + ud``).
        dcval : numpy.ndarray, optional
            The couplings' ``dc_k/dpsi``.

        Returns
        -------
        F : numpy.ndarray, shape (nl + nt,)
        power : float
            Dissipated power, W.
        """
        cm = self.cm
        nl = cm.nl
        F = np.empty(cm.n)
        omega = w_ref + ud
        cq = cm.C_lat @ qd
        z = self._z
        z[:nl] = q
        z[nl:] = (omega[:, None] * qd[None, :]).ravel()
        F[:nl] = -(self.KG @ z) - cq
        power = float(qd @ cq)
        if self.has_cub:
            d = self.Dx @ q
            e = self.Dy @ q
            f = cm.cub_k3 * (d * d + e * e)
            F[:nl] -= (f * d) @ self.Dx + (f * e) @ self.Dy
        if self.has_cpl and dcval is not None:
            w = omega[cm.cpl_j]
            F[cm.cpl_k] -= w * w * dcval
        ct = cm.C_t @ ud + self.c_abs * w_ref
        F[nl:] = -(cm.K_t @ u) - ct
        power += float(omega @ ct)
        if self.has_tl:
            x = cm.B_el @ u
            v = cm.B_el @ ud
            F[nl:] -= self.BT @ (cm.k3_el * x ** 3 + cm.c3_el * v ** 3)
            power += float(np.sum(cm.c3_el * v ** 4))
        return F, power

    def strain(self, q, u) -> float:
        """Strain energy, J: lateral, progressive beams, torsional and cubic springs.

        Parameters
        ----------
        q, u : numpy.ndarray
            Lateral coordinates; relative torsional angles.
        """
        cm = self.cm
        e = 0.5 * q @ (cm.K_lat @ q) + 0.5 * u @ (cm.K_t @ u)
        if self.has_cub:
            d = self.Dx @ q
            f = self.Dy @ q
            e += 0.25 * float(np.sum(cm.cub_k3 * (d * d + f * f) ** 2))
        if self.has_tl:
            x = cm.B_el @ u
            e += 0.25 * float(np.sum(cm.k3_el * x ** 4))
        return float(e)

    def kinetic(self, qd, theta, omega) -> float:
        """Kinetic energy ``1/2 Q'^T M(theta) Q'``, J.

        Parameters
        ----------
        qd : numpy.ndarray
            Lateral speeds.
        theta, omega : numpy.ndarray
            Absolute torsional angles and speeds.
        """
        v = np.concatenate([qd, omega])
        return float(0.5 * v @ (self.mass(theta) @ v))

    def element_torque(self, u, omega):
        """Torque of every torsional element (spring, damper and cubic terms), N*m.

        Parameters
        ----------
        u, omega : numpy.ndarray, shape (n_t, nt)
            Relative angles and absolute speeds (samples on the rows).

        Returns
        -------
        numpy.ndarray, shape (n_t, n_elements)
        """
        cm = self.cm
        x = u @ cm.B_el.T
        v = omega @ cm.B_el.T
        return cm.k_el * x + cm.c_el * v + cm.k3_el * x ** 3 + cm.c3_el * v ** 3
