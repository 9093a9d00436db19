"""Compiled (numba) Newmark steps of a chain: the loop of ``linear._fast_steps``.

Used when numba imports and ``TORSION_NO_NUMBA`` is not ``1``; otherwise
:data:`AVAILABLE` is False and the integrator keeps its Python loop.  The kernel does
exactly the operations of the Python loop (same order of the per-step energy sums), with
the banded Cholesky factor of LAPACK ``dpbtrf`` (upper storage) solved by hand and the
products by ``K`` and ``C`` in CSR form.
"""

from __future__ import annotations

from ..._numba import switched_off

AVAILABLE = False
_block = None

if not switched_off():
    try:
        import numba
    except ImportError:   # pragma: no cover - numba is a dependency
        numba = None
    if numba is not None:
        AVAILABLE = True

        @numba.njit(cache=True)
        def _pb_solve(cb, rd, lo, up, x):   # pragma: no cover - compiled
            """Solve ``U^T U x = b`` in place (``cb[ku + i - j, j] = U[i, j]``, ``rd`` the
            reciprocals of the diagonal: a product, not a division, on the chain of
            dependent operations)."""
            ku = cb.shape[0] - 1
            n = x.size
            if ku == 1:   # tridiagonal, the chain's case: lo[j] = U[j-1, j] / U[j, j],
                # up[i] = U[i, i+1] / U[i, i] (``linear._tri``), one product and one
                # difference on the chain of dependent operations
                for j in range(n):
                    x[j] *= rd[j]
                for j in range(1, n):
                    x[j] -= lo[j] * x[j - 1]
                for i in range(n):
                    x[i] *= rd[i]
                for i in range(n - 2, -1, -1):
                    x[i] -= up[i] * x[i + 1]
                return
            for j in range(n):
                s = x[j]
                for i in range(max(0, j - ku), j):
                    s -= cb[ku + i - j, j] * x[i]
                x[j] = s * rd[j]
            for i in range(n - 1, -1, -1):
                s = x[i]
                for j in range(i + 1, min(n, i + ku + 1)):
                    s -= cb[ku + i - j, j] * x[j]
                x[i] = s * rd[i]

        @numba.njit(cache=True)
        def _csr_mv(p, ix, d, x, out):   # pragma: no cover - compiled
            for i in range(out.size):
                s = 0.0
                for k in range(p[i], p[i + 1]):
                    s += d[k] * x[ix[k]]
                out[i] = s

        @numba.njit(cache=True)
        def _block(cb, rd, lo, up, Kp, Ki, Kx, Cp, Ci, Cx, m, z, w, acc, kz, cw, f_q, F, hh, n_sub,
                   k0, Qo, Vo, en, zp, wp):   # pragma: no cover - compiled
            """``F.shape[0]`` steps from global step ``k0``; the state arrays in place,
            ``en += (input, dissipated)``, the predicted end of the next step in
            ``zp``/``wp``, the state in ``Qo``/``Vo`` after each ``n_sub``-th step."""
            n = z.size
            a0 = 4.0 / (hh * hh)
            a1 = 2.0 / hh
            a2 = 4.0 / hh
            dz = z.copy()
            cw1 = z.copy()
            kdz = z.copy()
            for s in range(F.shape[0]):
                for i in range(n):
                    dz[i] = F[s, i] - kz[i] + m[i] * (a2 * w[i] + acc[i]) + cw[i]
                _pb_solve(cb, rd, lo, up, dz)
                for i in range(n):
                    acc[i] = a0 * dz[i] - a2 * w[i] - acc[i]
                    w[i] = a1 * dz[i] - w[i]
                _csr_mv(Cp, Ci, Cx, w, cw1)
                si = 0.0
                sd = 0.0
                for i in range(n):
                    si += dz[i] * (f_q[i] + F[s, i])
                    sd += dz[i] * (cw[i] + cw1[i])
                en[0] += 0.5 * si
                en[1] += 0.5 * sd
                _csr_mv(Kp, Ki, Kx, dz, kdz)
                for i in range(n):
                    z[i] += dz[i]
                    kz[i] += kdz[i]
                    cw[i] = cw1[i]
                    f_q[i] = F[s, i]
                k = k0 + s + 1
                if k % n_sub == 0:
                    r = k // n_sub - 1
                    for i in range(n):
                        Qo[r, i] = z[i]
                        Vo[r, i] = w[i]
            half = 0.5 * hh * hh
            for i in range(n):
                zp[i] = z[i] + hh * w[i] + half * acc[i]
                wp[i] = w[i] + hh * acc[i]
