"""Compiled (numba) right-hand side of a coupled rotor run (:mod:`.coupled_sim`).

The same operations as :meth:`torsion.rotor.coupled_sim._Run.evaluate` with
:class:`torsion.rotor.coupled_forces.CoupledForces` (the Python path, kept for
``TORSION_NO_NUMBA=1`` and as the reference of the tests): the mass matrix of the free
coordinates with the couplings, the forces, a Cholesky solve, the drive's reaction and
the powers, in one compiled call (the Python path spends most of its time in the
overhead of some forty small numpy calls).
"""

from __future__ import annotations

import numpy as np

from .._numba import switched_off

AVAILABLE = False
rhs = None

if not switched_off():
    try:
        import numba
    except ImportError:   # pragma: no cover - numba is a dependency
        numba = None
    if numba is not None:
        AVAILABLE = True

        @numba.njit(cache=True)
        def rhs(y, th_r, w_r, a_r, tau, nl, nt, free, fpos, fi, d, M0, KG, C_lat,
                K_t, C_t, c_abs, ck, cj, cp, cs, cb, cub_i, cub_o, cub_k3, B, k3e,
                c3e, out):   # pragma: no cover - compiled
            """Fill ``out`` (the state derivative) and return (reaction, p_in, p_d)."""
            nf = free.size
            n = nl + nt
            m = nl + nf
            u = np.zeros(nt)
            ud = np.zeros(nt)
            for i in range(nf):
                u[free[i]] = y[nl + i]
                ud[free[i]] = y[2 * nl + nf + i]
            q = y[:nl]
            qd = y[nl + nf:2 * nl + nf]
            theta = th_r + u
            omega = w_r + ud
            F = np.zeros(n)
            p_d = 0.0
            for r in range(nl):
                acc = 0.0
                cq = 0.0
                for c in range(nl):
                    acc += KG[r, c] * q[c]
                    cq += C_lat[r, c] * qd[c]
                for j in range(nt):
                    w = omega[j]
                    if w != 0.0:
                        base = nl + j * nl
                        s = 0.0
                        for c in range(nl):
                            s += KG[r, base + c] * qd[c]
                        acc += w * s
                F[r] = -acc - cq
                p_d += qd[r] * cq
            for b in range(cub_k3.size):
                i1 = cub_i[b]
                i2 = cub_o[b]
                dx = q[i2] - q[i1]
                dy = q[i2 + 1] - q[i1 + 1]
                f = cub_k3[b] * (dx * dx + dy * dy)
                F[i2] -= f * dx
                F[i1] += f * dx
                F[i2 + 1] -= f * dy
                F[i1 + 1] += f * dy
            ncp = ck.size
            cval = np.empty(ncp)
            for c in range(ncp):
                psi = theta[cj[c]] + cb[c]
                co = np.cos(psi)
                si = np.sin(psi)
                cval[c] = cp[c] * co + cs[c] * si
                w = omega[cj[c]]
                F[ck[c]] -= w * w * (-cp[c] * si + cs[c] * co)
            for i in range(nt):
                acc = 0.0
                ct = c_abs[i] * w_r
                for j in range(nt):
                    acc += K_t[i, j] * u[j]
                    ct += C_t[i, j] * ud[j]
                F[nl + i] = -acc - ct + tau[i]
                p_d += omega[i] * ct
            ne = k3e.size
            for e in range(ne):
                if k3e[e] != 0.0 or c3e[e] != 0.0:
                    x = 0.0
                    v = 0.0
                    for j in range(nt):
                        x += B[e, j] * u[j]
                        v += B[e, j] * ud[j]
                    te = k3e[e] * x * x * x + c3e[e] * v * v * v
                    for j in range(nt):
                        F[nl + j] -= B[e, j] * te
                    p_d += c3e[e] * v * v * v * v
            # the free coordinates' mass matrix and right-hand side
            A = np.empty((m, m))
            for i in range(m):
                for j in range(m):
                    A[i, j] = M0[fi[i], fi[j]]
            mfd = np.zeros(m)
            if d >= 0:
                for i in range(m):
                    mfd[i] = M0[fi[i], nl + d]
            for c in range(ncp):
                k = ck[c]
                p = fpos[cj[c]]
                if p >= 0:
                    A[k, nl + p] += cval[c]
                    A[nl + p, k] += cval[c]
                else:
                    mfd[k] += cval[c]
            x = np.empty(m)
            for i in range(m):
                x[i] = F[fi[i]] - mfd[i] * a_r if d >= 0 else F[fi[i]]
            # Cholesky A = L L^T (in the lower triangle), then the two solves
            for j in range(m):
                s = A[j, j]
                for k in range(j):
                    s -= A[j, k] * A[j, k]
                if s <= 0.0:
                    return np.nan, np.nan, np.nan
                ljj = np.sqrt(s)
                A[j, j] = ljj
                for i in range(j + 1, m):
                    s = A[i, j]
                    for k in range(j):
                        s -= A[i, k] * A[j, k]
                    A[i, j] = s / ljj
            for i in range(m):
                s = x[i]
                for k in range(i):
                    s -= A[i, k] * x[k]
                x[i] = s / A[i, i]
            for i in range(m - 1, -1, -1):
                s = x[i]
                for k in range(i + 1, m):
                    s -= A[k, i] * x[k]
                x[i] = s / A[i, i]
            p_in = 0.0
            for i in range(nt):
                p_in += tau[i] * omega[i]
            reaction = 0.0
            if d >= 0:
                dd = nl + d
                reaction = M0[dd, dd] * a_r - F[dd]
                for i in range(m):
                    reaction += mfd[i] * x[i]
                p_in += reaction * omega[d]
            for i in range(m):
                out[i] = y[m + i]
            for i in range(nl):
                out[m + i] = x[i]
            for i in range(nf):
                out[m + nl + i] = x[nl + i] - a_r
            out[2 * m] = p_in
            out[2 * m + 1] = p_d
            return reaction, p_in, p_d
