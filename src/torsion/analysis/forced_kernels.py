"""The numerical kernels of the forced response (see :mod:`torsion.analysis.forced`).

:class:`_Operator` holds the dynamic stiffness of a system in banded (or dense) form and
solves a block of frequencies by one stacked LAPACK call (``zgtsv``, ``zgbsv`` or
batched ``zgesv``); :class:`_ModalSolver` is the superposition of undamped modes
(``method="modal"``); :func:`_modal_damping_matrix` forms a modal damping matrix.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..assembly.element_data import derived
from ..assembly.system import System
from ..errors import AnalysisError, ModelError
from ..model.damping import ModalDamping, RayleighDamping

_CHUNK_UNKNOWNS = 1 << 17  # unknowns per LAPACK call (keeps the block in cache)
_BAND_LIMIT = 0.4  # banded storage while bandwidth <= this fraction of n

_MARK_MAX = 8  # band positions found by marking (not sorting) up to this many per entry

class _Operator:
    """The dynamic stiffness of a system with a damping model, in banded form."""

    def __init__(self, system: System, damping=None):
        self.system = system
        nq = system.n_dofs
        self.nq = nq
        ea = system.element_arrays
        # the structure (coordinates of the stations and of the element ends) is made
        # once per system (kept with it while its T and element ends are the same)
        ends = derived(system, "forced_ends", (system.T, ea["from"], ea["to"], ea["ratio"]),
                       lambda: _ends(system.T, ea["from"], ea["to"], ea["ratio"], nq))
        self.col, self.fac, self.identity_T = ends["col"], ends["fac"], ends["identity_T"]
        J = np.asarray(system.station_inertia, float)
        cabs = np.asarray(system.station_damping, float).copy()
        self.k0 = ea["stiffness"].copy()
        self.c0 = ea["damping"].copy()
        self.modal = None
        if isinstance(damping, RayleighDamping):
            cabs = cabs + damping.alpha * J
            self.c0 = self.c0 + damping.beta * self.k0
        elif isinstance(damping, ModalDamping):
            self.modal = damping
        elif damping is not None:
            raise ModelError(f"unknown system damping {damping!r}: expected "
                             "RayleighDamping or ModalDamping")
        self.cabs = cabs
        self.J = J
        made = system._element_data         # what assemble() read off the parts
        self.prop = (list(made["station_laws"]) if "station_laws" in made else
                     [(i, p.damping_law) for i, p in enumerate(system.train.inertias)
                      if getattr(p, "damping_law", None) is not None])
        self.speed_ratio = np.abs(np.asarray(system.speed_ratio, float))
        # element vectors in q: twist = ua q[ia] + ub q[ib] (index nq = ground)
        self.sa, self.sb = ea["from"], ea["to"]
        self.ia, self.ib, self.ua, self.ub = ends["ia"], ends["ib"], ends["ua"], ends["ub"]
        # frequency-dependent elements
        varying = [p for p in made.get("law_shafts", system.train.shafts)
                   if (p.damping_law is not None and p.damping_law.frequency is None)
                   or p.dynamic_table is not None]
        self.varying = sorted(((system.element_index(p.name), p) for p in varying),
                              key=lambda v: v[0]) if varying else []
        # speed-dependent stiffness (pendulum absorbers): per-row elements too
        from ..assembly.speed import speed_elements

        self.speed = speed_elements(system)
        if self.speed:
            seen = {e for e, _ in self.varying}
            shafts = {p.name: p for p in system.train.shafts}
            self.varying = sorted(self.varying + [
                (e, shafts[system.element_names[e]]) for e, _ in self.speed
                if e not in seen], key=lambda v: v[0])
        # station-coordinate inertia and damping (diagonal in q)
        self.mq = np.bincount(self.col, J * self.fac**2, minlength=nq)
        self.cq = np.bincount(self.col, cabs * self.fac**2, minlength=nq)
        self.Cm = None
        if self.modal is not None:
            self.Cm = _modal_damping_matrix(system, self.modal)
        self.rigid = system.rigid_body_count > 0
        self._pattern()

    # ------------------------------------------------------------------ pattern
    def _pattern(self):
        ea = self.system.element_arrays
        st = derived(self.system, "forced_band",
                     (self.system.T, ea["from"], ea["to"], ea["ratio"]),
                     lambda: _band_structure(self.nq, len(self.k0), self.ia, self.ib,
                                             self.ua, self.ub, self.Cm is not None),
                     key=self.Cm is not None)
        for name in ("perm", "pos", "bw", "dense", "kind", "size", "S", "perm_identity",
                     "_unit_ends"):
            setattr(self, name, st[name])
        self._ga = _gather(self.ia, self.nq)   # (closures: not kept with the system, which
        self._gb = _gather(self.ib, self.nq)   # stays picklable)
        self.flat = uniq = st["flat"]
        ne, size, dpos, perm = len(self.k0), self.size, st["dpos"], self.perm
        self.m_entries = np.zeros(uniq.size)
        self.c_entries = np.zeros(uniq.size)
        # one diagonal entry per coordinate (distinct positions): a plain assignment
        self.m_entries[dpos] = self.mq
        self.c_entries[dpos] = self.cq
        var = np.zeros(ne, bool)
        var[[e for e, _ in self.varying]] = True
        self.var_mask = var
        const = ~var
        Sc = self.S if not self.varying else self.S[:, const]
        self.Kb = np.zeros(size)
        self.Cb = np.zeros(size)
        self.Mb = np.zeros(size)
        self.Kb[uniq] = Sc @ self.k0[const]
        self.Cb[uniq] = Sc @ self.c0[const] + self.c_entries
        self.Mb[uniq] = self.m_entries
        self.var_entries = []
        Scsc = self.S.tocsc() if self.varying else None
        for e in np.flatnonzero(var):
            lo, hi = Scsc.indptr[e], Scsc.indptr[e + 1]
            self.var_entries.append((int(e), uniq[Scsc.indices[lo:hi]], Scsc.data[lo:hi]))
        if self.Cm is not None:
            self.Cb = self.Cb + self.Cm[np.ix_(perm, perm)].reshape(-1)

    # ------------------------------------------------------------ station values
    def station_extra(self, speed: np.ndarray):
        """Speed-dependent absolute damping: (N, n_stations) and in q (N, nq), or None."""
        if not self.prop:
            return None, None
        cs = np.zeros((speed.size, len(self.J)))
        for i, law in self.prop:
            cs[:, i] = law.coefficient(self.speed_ratio[i] * speed)
        cq = np.zeros((speed.size, self.nq))
        np.add.at(cq.T, self.col, (cs * self.fac**2).T)
        return cs, cq

    # ------------------------------------------------------------ element values
    def element_z(self, w: np.ndarray, out: np.ndarray | None = None, speed=None):
        """Stiffness k (N, n_e) and loss stiffness d = w c (N, n_e) at frequencies w
        (``d`` written into ``out`` if given), with the speed-dependent stiffness at
        each row's reference ``speed`` (N,) when given."""
        from ..assembly.damping import element_values
        from ..assembly.speed import add_speed_stiffness

        k, d = element_values(w, self.k0, self.c0, self.varying, out=out)
        if self.speed and speed is not None:
            k = add_speed_stiffness(k, self.speed, speed)
        return k, d

    # ------------------------------------------------------------------- solve
    def solve(self, w: np.ndarray, Fq: np.ndarray, k: np.ndarray, d: np.ndarray,
              cq_extra: np.ndarray | None = None):
        """Coordinates q (N, nq) for frequencies w (N,) and loads Fq (N, nq); ``cq_extra``
        is speed-dependent absolute damping on the coordinates (N, nq)."""
        nq = self.nq
        N = w.size
        bad = (w == 0) if self.rigid else np.zeros(N, bool)
        rhs = Fq if self.perm_identity else Fq[:, self.perm]
        if self.dense:
            A = np.empty((N, nq, nq), complex)
            np.subtract(self.Kb.reshape(1, nq, nq),
                        (w * w)[:, None, None] * self.Mb.reshape(1, nq, nq), out=A.real)
            np.multiply(w[:, None, None], self.Cb.reshape(1, nq, nq), out=A.imag)
            Af = A.reshape(N, -1)
            for e, flat, coef in self.var_entries:
                z = k[:, e] + 1j * d[:, e]
                Af[:, flat] += z[:, None] * coef[None, :]
            if cq_extra is not None:
                ii = np.arange(nq)
                A[:, ii, ii] += 1j * w[:, None] * cq_extra[:, self.perm]
            if np.any(bad):
                A[bad] = np.eye(nq)
            try:
                x = np.linalg.solve(A, rhs[..., None])[..., 0]
            except np.linalg.LinAlgError:
                x = np.empty(rhs.shape, complex)
                for i in range(N):  # only when some matrix is exactly singular
                    try:
                        x[i] = np.linalg.solve(A[i], rhs[i])
                    except np.linalg.LinAlgError:
                        x[i] = np.nan
        else:
            x = self._banded(w, rhs, k, d, bad, cq_extra)
        x[bad] = np.nan
        return x if self.perm_identity else x[:, self.pos]

    def _banded(self, w, rhs, k, d, bad, cq_extra=None):
        """One LAPACK call for the block-diagonal band matrix of all frequencies."""
        from scipy.linalg import lapack

        nq = self.nq
        N = w.size
        b = max(self.bw, 1)
        nb = 2 * b + 1
        top = 0 if self.kind == "tridiagonal" else b  # gbsv needs b rows of fill-in
        # the band of a block, kept between blocks (paged in once, not per block)
        buf = getattr(self, "_ab", None)
        if buf is None or buf.shape != (top + nb, N, nq):
            buf = self._ab = np.empty((top + nb, N, nq), complex)
        ab = buf
        if top:
            ab[:top] = 0.0
        D = ab[top:]
        Kb, Mb, Cb = (x.reshape(nb, 1, nq) for x in (self.Kb, self.Mb, self.Cb))
        D.real[...] = Kb
        Di = D.imag   # w^2 M formed in the imaginary part first (no temporary)
        np.multiply((w * w)[:, None], Mb[b, 0][None, :], out=Di[b])
        D.real[b] -= Di[b]
        np.multiply(w[None, :, None], Cb, out=Di)
        for e, flat, coef in self.var_entries:
            z = k[:, e] + 1j * d[:, e]
            for f, cf in zip(flat, coef, strict=True):
                r, c = divmod(int(f), nq)
                D[r, :, c] += cf * z
        if cq_extra is not None:
            D[b] += 1j * w[:, None] * cq_extra[:, self.perm]
        if np.any(bad):
            D[:, bad, :] = 0.0
            D[b, bad, :] = 1.0
        if nq == 1:
            with np.errstate(divide="ignore", invalid="ignore"):
                return rhs / D[b]
        while True:
            if self.kind == "tridiagonal":
                flat_d = D.reshape(nb, N * nq)
                du, dd, dl = flat_d[0, 1:], flat_d[1], flat_d[2, :-1]
                _, _, _, x, info = lapack.zgtsv(dl, dd, du, rhs.reshape(-1, 1), 1, 1, 1, 0)
            else:
                _, _, x, info = lapack.zgbsv(b, b, ab.reshape(top + nb, N * nq),
                                             rhs.reshape(-1, 1), 1, 0)
            if info == 0:
                return x.reshape(N, nq)
            if info < 0:  # pragma: no cover - argument error
                raise AnalysisError(f"internal: LAPACK argument error {info}")
            # an exactly singular frequency (undamped resonance): NaN it and redo the
            # block (LAPACK overwrote the factors, so rebuild from scratch)
            i = (info - 1) // nq
            bad = bad.copy()
            bad[i] = True
            return self._banded(w, rhs, k, d, bad, cq_extra)

    # -------------------------------------------------------------- projections
    def twist(self, q: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Element twists (N, n_e) from coordinates (N, nq) (into ``out`` if given)."""
        if self._unit_ends:  # every element 1:1 between two coordinates (a plain chain)
            return np.subtract(self._ga(q), self._gb(q), out=out)
        tw = self.ua * self._ga(q) + self.ub * self._gb(q)
        if out is None:
            return tw
        out[...] = tw
        return out


def _ends(T, sa, sb, ratio, nq: int) -> dict:
    """Coordinate and factor of every station (``col``, ``fac``: ``T`` has one entry per
    row) and of both ends of every element (``ia``, ``ib``: index ``nq`` for ground;
    ``ua``, ``ub``: twist ``= ua q[ia] + ub q[ib]``)."""
    T = T.tocsr()
    if np.any(np.diff(T.indptr) != 1):
        raise AnalysisError("internal: every station must map to one coordinate")
    col = T.indices.astype(int)
    fac = T.data.astype(float)
    col_g = np.append(col, nq)   # index -1 (ground) -> coordinate nq
    fac_g = np.append(fac, 0.0)  # ... with a zero factor
    return {"col": col, "fac": fac, "ia": col_g[sa], "ib": col_g[sb],
            "ua": fac_g[sa] + 0.0, "ub": -ratio * fac_g[sb] + 0.0,  # + 0.0: no -0
            "identity_T": bool(np.array_equal(col, np.arange(nq)) and np.all(fac == 1.0)
                               and len(col) == nq)}


def _band_structure(nq: int, ne: int, ia, ib, ua, ub, dense: bool) -> dict:
    """Where every element's entries go in the (banded or dense) dynamic stiffness: the
    ordering (``perm``, ``pos``: reverse Cuthill-McKee where it narrows the band), the
    band width ``bw`` and ``kind``, the stored positions ``flat`` of the distinct
    entries, the map ``S`` (entries x elements) of element values onto them, the
    entries ``dpos`` of the diagonal.  Depends on the structure only (made once per
    system)."""
    # the entries u_i u_j of every element on its ends (i, j) in q, element by
    # element in the order (a, a), (a, b), (b, a), (b, b); an end at ground or
    # with a zero factor has none
    va = (ia < nq) & (ua != 0)
    vb = (ib < nq) & (ub != 0)
    keep = np.stack([va, va & vb, va & vb, vb], axis=1).ravel()
    rows = np.stack([ia, ia, ib, ib], axis=1).ravel()[keep]
    cols = np.stack([ia, ib, ia, ib], axis=1).ravel()[keep]
    vals = np.stack([ua * ua, ua * ub, ub * ua, ub * ub], axis=1).ravel()[keep]
    eidx = np.repeat(np.arange(ne), 4)[keep]
    diag = np.arange(nq)
    r = np.concatenate([rows, diag])
    c = np.concatenate([cols, diag])
    perm = np.arange(nq)
    if not dense and nq > 2:
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        bw0 = int(np.max(np.abs(r - c))) if r.size else 0
        if bw0 > 1:   # (a chain in station order is banded already: no graph)
            A = sp.csr_matrix((np.ones(r.size), (r, c)), shape=(nq, nq))
            p = np.asarray(reverse_cuthill_mckee(A, symmetric_mode=True))
            pos = np.empty(nq, int)
            pos[p] = np.arange(nq)
            if np.max(np.abs(pos[r] - pos[c])) < bw0:
                perm = p
    pos = np.empty(nq, int)
    pos[perm] = np.arange(nq)
    pr, pc = pos[r], pos[c]
    bw = int(np.max(np.abs(pr - pc))) if pr.size else 0
    if not dense and bw > max(1, int(_BAND_LIMIT * nq)):
        dense = True
    if dense:
        kind = "dense"
        flat = pr * nq + pc
        size = nq * nq
    else:
        kind = "tridiagonal" if bw <= 1 else "banded"
        b = max(bw, 1)
        flat = (b + pr - pc) * nq + pc
        size = (2 * b + 1) * nq
    if not dense and size <= _MARK_MAX * flat.size:
        # the band is a small table: mark and count instead of sorting (np.unique's
        # answer -- sorted distinct positions and the inverse -- in O(size))
        mark = np.zeros(size, bool)
        mark[flat] = True
        uniq = np.flatnonzero(mark)
        rank = np.cumsum(mark) - 1
        inv = rank[flat]
        del mark, rank
    else:
        uniq, inv = np.unique(flat, return_inverse=True)
    n_el = len(rows)
    return {
        "perm": perm, "pos": pos, "bw": bw, "dense": dense, "kind": kind, "size": size,
        "flat": uniq, "dpos": inv[n_el:],
        "S": sp.csr_matrix((vals, (inv[:n_el], eidx)), shape=(uniq.size, ne)),
        "perm_identity": bool(np.array_equal(perm, np.arange(nq))),
        "_unit_ends": bool(np.all(ua == 1.0) and np.all(ub == -1.0))}


def _gather(idx: np.ndarray, nq: int):
    """A fast ``q[:, idx]`` (index ``nq`` = ground, reads 0): a slice when possible."""
    idx = np.asarray(idx)
    if idx.size and np.all(idx < nq) and np.all(np.diff(idx) == 1):
        lo, hi = int(idx[0]), int(idx[-1]) + 1
        return lambda q: q[:, lo:hi]
    if idx.size and np.all(idx < nq):
        return lambda q: q[:, idx]
    ground = idx >= nq
    safe = np.where(ground, 0, idx)

    def take(q):
        out = q[:, safe]
        out[:, ground] = 0.0
        return out

    return take


def _modal_basis(system: System, count: int | None = None):
    """Mass-normalised undamped modes in q (n_q x n_m), frequencies (rad/s), rigid count.

    The modal analysis' own dense solver (:func:`~torsion.analysis.modal_undamped.
    all_modes`): one modal solver family for the modes and the forced response.
    """
    from ..assembly.modal_basis import all_modes

    return all_modes(system, count)


def _modal_damping_matrix(system: System, modal: ModalDamping) -> np.ndarray:
    """``C = M Phi diag(2 zeta_r w_r) Phi^T M`` over the elastic modes, in q
    (:func:`torsion.assembly.modal_basis.modal_damping_matrix`)."""
    from ..assembly.modal_basis import modal_damping_matrix

    return modal_damping_matrix(system, modal)


class _ModalSolver:
    """Superposition of undamped modes (condensed)."""

    def __init__(self, op: _Operator, modes: int | None):
        sysm = op.system
        massless = op.mq == 0
        if np.any(massless):
            touched = np.zeros(op.nq + 1, bool)
            var = np.zeros(op.k0.size, bool)
            var[[e for e, _ in op.varying]] = True
            damped = (op.c0 != 0) | var
            touched[op.ia[damped]] = True
            touched[op.ib[damped]] = True
            prop_q = np.zeros(op.nq, bool)
            prop_q[op.col[[i for i, _ in op.prop]]] = True
            if (np.any(touched[:-1] & massless) or np.any(op.cq[massless] != 0)
                    or np.any(prop_q & massless)):
                raise AnalysisError(
                    "method='modal' condenses massless stations statically, which is exact "
                    "only when no damping or frequency-dependent element is attached to "
                    "them; use method='direct'")
        Phi, om, _ = _modal_basis(sysm, modes)
        self.op, self.Phi, self.om = op, Phi, om
        # Static part of a torque on a massless coordinate: the modes span only the
        # condensed motion q = E q_kept, in which a massless coordinate follows its
        # neighbours; a torque acting on it also twists its own springs by
        # K_mm^-1 F_m (masters held).  Exact: no inertia or damping acts there.
        self.mless = np.flatnonzero(massless)
        self.lu = None
        if self.mless.size:
            from scipy.sparse.linalg import splu

            K = sp.csc_matrix(sysm.K)
            self.lu = splu(sp.csc_matrix(K[self.mless][:, self.mless]))
        Phi_p = np.concatenate([Phi, np.zeros((1, Phi.shape[1]))], axis=0)
        self.V = op.ua[:, None] * Phi_p[op.ia] + op.ub[:, None] * Phi_p[op.ib]  # (ne, nm)
        Cs = (Phi * op.cq[:, None]).T @ Phi
        if op.Cm is not None:
            Cs = Cs + Phi.T @ op.Cm @ Phi
        self.Cs = Cs
        const = ~op.var_mask
        Vc = self.V[const]
        self.Kp = (Vc * op.k0[const, None]).T @ Vc  # projected constant stiffness
        Cel = (Vc * op.c0[const, None]).T @ Vc
        self.Cp = Cs + Cel  # projected constant damping (stations, modal, elements)
        self.Vvar = [(e, self.V[e]) for e in np.flatnonzero(op.var_mask)]
        Ctot = Cs + (self.V * op.c0[:, None]).T @ self.V
        off = Ctot - np.diag(np.diag(Ctot))
        scale = max(np.abs(Ctot).max(), 1e-300)
        self.diagonal = (not op.varying and not op.prop
                         and np.abs(off).max() <= 1e-12 * scale)
        self.cdiag = np.diag(Ctot)

    def solve(self, w, Fq, k, d, cq_extra=None):
        # real @ real products: numpy's complex @ float matmul does not use BLAS
        f = Fq.real @ self.Phi + 1j * (Fq.imag @ self.Phi)  # (N, nm)
        if self.diagonal:
            den = self.om**2 - (w * w)[:, None] + 1j * w[:, None] * self.cdiag
            with np.errstate(divide="ignore", invalid="ignore"):
                y = f / den
        else:
            nm = self.Phi.shape[1]
            A = np.empty((w.size, nm, nm), complex)
            np.subtract(self.Kp[None], (w * w)[:, None, None] * np.eye(nm)[None], out=A.real)
            np.multiply(w[:, None, None], self.Cp[None], out=A.imag)
            for e, v in self.Vvar:
                z = k[:, e] + 1j * d[:, e]
                A += z[:, None, None] * np.outer(v, v)[None]
            if cq_extra is not None:
                wc = w[:, None] * cq_extra  # (N, nq)
                A += 1j * ((self.Phi.T[None] * wc[:, None, :]) @ self.Phi[None])
            if self.op.rigid:
                A[w == 0] = np.eye(self.Phi.shape[1])
            y = np.linalg.solve(A, f[..., None])[..., 0]
        if self.op.rigid:
            y[w == 0] = np.nan
        q = y.real @ self.Phi.T + 1j * (y.imag @ self.Phi.T)
        if self.lu is not None:
            Fm = Fq[:, self.mless]
            if np.any(Fm != 0):
                q[:, self.mless] += (self.lu.solve(np.ascontiguousarray(Fm.real.T))
                                     + 1j * self.lu.solve(np.ascontiguousarray(Fm.imag.T))).T
        return q
