"""Steady-state forced response to harmonic torques, by order and speed.

For every speed ``Omega_i`` and order ``n_k`` of a :class:`~torsion.excitation.base.
HarmonicLoad` the complex amplitudes solve, at ``w = n_k Omega_i``,

    ( K(w) - w^2 M + i w C(w) ) q = T^T F,        theta = T q,

where each element contributes its complex dynamic stiffness ``z_e(w) = k_e(w) + i
d_e(w)`` (``d_e = w c_e``, see :mod:`torsion.assembly.damping`).  All ``n_s x n_o``
frequencies form one flat array and are solved together:

* ``method="direct"`` (default): the dynamic-stiffness matrices of a block of
  frequencies are put side by side as ONE block-diagonal banded matrix and solved by a
  single LAPACK call -- ``zgtsv`` for a chain (tridiagonal), ``zgbsv`` for a tree after
  reverse Cuthill-McKee ordering, batched ``zgesv`` when the matrix is full (modal
  damping).  This is Gaussian elimination with partial pivoting of every frequency's
  own matrix: exact to round-off, and it needs no eigenvectors, so it is exact also for
  non-proportional and frequency-dependent damping, massless stations and rigid-body
  modes, with cost O(n) per frequency for a chain.
* ``method="modal"``: superposition of the undamped modes (massless coordinates
  condensed statically; a torque on a massless coordinate adds its exact static part
  ``K_mm^-1 F_m``).  With proportional damping (none, Rayleigh, modal ratios) the
  modal equations are uncoupled and solved by division; otherwise the projected
  ``n_m x n_m`` equations are solved.  With all modes it equals the direct solve to
  round-off (the cross-check); with ``modes=m < n`` it is truncated **without** a
  residual-flexibility correction (the static contribution of the omitted modes is
  lost; the error is of order ``|F| / (J w_{m+1}^2)`` below the omitted frequencies).

At ``w = 0`` a system with rigid-body modes has no bounded response: those entries are
NaN.  An undamped system driven exactly at a natural frequency gives inf/NaN there.

Outputs, per speed, order and part: the complex angle of every station (its own
rotation), the dynamic torque ``z_e tw_e`` of every shaft and flexible mesh (referred
to the ``from`` side), the shear stress ``T / Zp * scf`` of every shaft with a diameter
(NaN otherwise), the mean power dissipated ``1/2 w d_e |tw_e|^2`` in every element and
``1/2 w^2 c_s |theta_s|^2`` at every station, modal-damping heat apart, and the mesh
torque of every gear.  For a rigid mesh the torque is found from the equilibrium of the
part of the train on its ``to`` side (see :func:`_rigid_mesh_weights`).
"""

from __future__ import annotations

import threading

import numpy as np

from ..assembly.system import System
from ..errors import ModelError
from ..excitation.base import HarmonicLoad
from .forced_kernels import (  # noqa: F401  (re-exported: the kernels' home was here)
    _BAND_LIMIT,
    _CHUNK_UNKNOWNS,
    _gather,
    _modal_basis,
    _modal_damping_matrix,
    _ModalSolver,
    _Operator,
)
from .forced_post import (  # noqa: F401  (re-exported)
    _balanced,
    _load_index,
    _mean_torque,
    _mean_torque_stiffness,
    _mean_tree,
    _net_mean,
    _pendulum_pairs,
    _rigid_mesh_weights,
    _station_indices,
    _stress_factor,
    _subtree_sizes,
)
from .forced_result import (  # noqa: F401  (re-exported: public names of this module)
    _CSV_UNIT,
    Resonance,
    ResponseResult,
    Synthesis,
)

__all__ = ["Resonance", "ResponseResult", "Synthesis", "frequency_response",
           "harmonic_response"]


def harmonic_response(system: System, load: HarmonicLoad, *, damping=None,
                      method: str = "direct", stations_out=None, modes: int | None = None,
                      model: str | None = None) -> ResponseResult:
    """Steady-state response of every order at every speed.

    Parameters
    ----------
    system : System
        ``assemble(train)``.
    load : HarmonicLoad
        Complex torques (N*m) by speed (rad/s) and order at stations.
    damping : RayleighDamping or ModalDamping, optional
        System-level damping (a model's ``damping``), added to the element and station
        damping of the train (default: ``system.damping``, the one given to
        :func:`~torsion.assembly.system.assemble`).
    method : str, optional
        ``"direct"`` (default, exact) or ``"modal"`` (superposition of undamped modes).
    stations_out : sequence of str, optional
        Stations reported in ``angle``/``station_heat`` (default all).
    modes : int, optional
        With ``method="modal"``: number of lowest modes kept (rigid-body modes
        included; default all).  Truncation has no residual-flexibility correction.
    model : str, optional
        Name for the result (default: the train's name).

    Returns
    -------
    ResponseResult

    Examples
    --------
    >>> import numpy as np, torsion
    >>> from torsion.excitation.base import HarmonicLoad
    >>> from torsion.analysis.forced import harmonic_response
    >>> tr = torsion.Train("sdof", [torsion.Inertia("J", 2.0)],
    ...                    [torsion.Shaft("k", "J", "ground", 800.0, damping=4.0)])
    >>> load = HarmonicLoad(np.array([20.0]), np.array([1.0]),
    ...                     np.ones((1, 1, 1), complex), ("J",))
    >>> r = harmonic_response(torsion.assemble(tr), load)
    >>> bool(np.isclose(r.angle[0, 0, 0], 1 / (800 - 2 * 400 + 4j * 20)))
    True
    """
    if method not in ("direct", "modal"):
        raise ModelError(f"method must be 'direct' or 'modal', got {method!r}")
    op = _Operator(system, damping if damping is not None else system.damping)
    speeds = np.asarray(load.speeds, dtype=float)
    orders = np.asarray(load.orders, dtype=float)
    ns, no = speeds.size, orders.size
    nst, ne = len(system.stations), len(system.elements)
    # map the load's stations onto the system's
    idx = _load_index(system, load)
    F = np.zeros((ns, no, nst), complex)
    F[:, :, idx] = load.torque
    if stations_out is None:
        out_idx = np.arange(nst)
    else:
        out_idx = _station_indices(system, stations_out)
    w_all = np.outer(speeds, orders).reshape(-1)
    sp_all = np.repeat(speeds, no)
    F_all = F.reshape(-1, nst)
    N = w_all.size
    torque = np.empty((N, ne), complex)
    heat = np.empty((N, ne))
    sheat = np.empty((N, out_idx.size))
    mheat = np.zeros(N)
    pin = np.empty(N)
    gear_names = tuple(g.name for g in system.train.gears)
    W_rigid, rigid_cols, flex_cols, flex_el = _rigid_mesh_weights(system)
    gtq = np.empty((N, len(gear_names)), complex)
    pend, p_hub, p_st, kappa = _pendulum_pairs(system)
    swing = np.empty((N, len(pend)), complex)
    if method == "modal":
        solver = _ModalSolver(op, modes)
        kind = "modal"
    else:
        solver = None
        kind = f"direct/{op.kind}"
    width = op.nq if not (op.dense or method == "modal") else op.nq * op.nq
    chunk = max(1, _CHUNK_UNKNOWNS // max(width, 1))
    sfac = _stress_factor(system)
    all_out = out_idx.size == nst and np.array_equal(out_idx, np.arange(nst))
    any_abs = bool(np.any(op.cabs != 0))
    cabs_o = op.cabs[out_idx]
    Tt = None if op.identity_T else system.T.T.tocsr()
    # work arrays of one block (and the band buffer), allocated once and kept for the
    # next call in this thread: a fresh temporary would be paged in again at every
    # block and every call (the allocator gives freed blocks of this size back to the
    # system), which took half the time of a 1,000-station response
    rows_max = min(chunk, N)
    Bt = None
    # one block, every station out, q the station angles: the solver's fresh q is the
    # output (no copy into a second array)
    q_is_angle = chunk >= N and all_out and op.identity_T
    angle = None if q_is_angle else np.empty((N, out_idx.size), complex)
    pool = _scratch_take()
    op._ab = pool.get("ab")

    def work(key, rows, cols, dtype=float):
        buf = pool.get(key)
        if buf is None or buf.shape != (rows_max, cols) or buf.dtype != dtype:
            buf = pool[key] = np.empty((rows_max, cols), dtype)
        return buf[:rows]

    for a in range(0, N, chunk):
        sl = slice(a, min(N, a + chunk))
        w = w_all[sl]
        r = w.size
        Fs = F_all[sl]
        Fq = Fs if op.identity_T else (Tt @ Fs.T).T
        k, d = op.element_z(w, out=work("d", r, ne), speed=sp_all[sl])
        cs_x, cq_x = op.station_extra(sp_all[sl])
        q = (solver.solve(w, Fq, k, d, cq_x) if solver is not None
             else op.solve(w, Fq, k, d, cq_x))
        theta = q if op.identity_T else q[:, op.col] * op.fac
        tw = op.twist(q, out=work("tw", r, ne, complex))
        if pend:
            swing[sl] = kappa * (theta[:, p_st] - theta[:, p_hub])
        tq = torque[sl]
        tq.real[...] = k        # z = k + 1j d, then z tw, in the output itself
        tq.imag[...] = d
        np.multiply(tq, tw, out=tq)
        # heat 0.5 w d |tw|^2: |tw|^2 formed in the output, one temporary
        e2 = work("e", r, max(ne, out_idx.size))[:, :ne]
        hs = heat[sl]
        np.multiply(tw.real, tw.real, out=hs)
        np.multiply(tw.imag, tw.imag, out=e2)
        np.add(hs, e2, out=hs)
        np.multiply((0.5 * w)[:, None], d, out=e2)
        np.multiply(e2, hs, out=hs)
        th_o = theta if all_out else theta[:, out_idx]
        if q_is_angle and th_o.flags.c_contiguous and th_o.dtype == complex:
            angle = th_o
        else:
            if angle is None:
                angle = np.empty((N, out_idx.size), complex)
            angle[sl] = th_o
        if cs_x is not None:
            c_o = cabs_o + cs_x[:, out_idx]
            sheat[sl] = (0.5 * (w * w)[:, None] * c_o) * (th_o.real**2 + th_o.imag**2)
        elif any_abs:
            # 0.5 w^2 c |theta|^2 the same way (|theta|^2 in the output)
            s1 = work("e", r, max(ne, out_idx.size))[:, :out_idx.size]
            ss = sheat[sl]
            np.multiply(th_o.real, th_o.real, out=ss)
            np.multiply(th_o.imag, th_o.imag, out=s1)
            np.add(ss, s1, out=ss)
            np.multiply((0.5 * (w * w))[:, None], cabs_o, out=s1)
            np.multiply(s1, ss, out=ss)
        else:
            sheat[sl] = 0.0
        if op.Cm is not None:
            qr, qi = q.real, q.imag  # q^H C q for a real symmetric C
            mheat[sl] = 0.5 * w * w * (np.einsum("ij,ij->i", qr @ op.Cm, qr)
                                       + np.einsum("ij,ij->i", qi @ op.Cm, qi))
        # Im(F conj(theta)) = F.imag theta.real - F.real theta.imag
        pin[sl] = 0.5 * w * (np.einsum("ij,ij->i", Fs.imag, theta.real)
                             - np.einsum("ij,ij->i", Fs.real, theta.imag))
        if gear_names:
            if rigid_cols:
                if Bt is None:
                    Bt = system.B.T.tocsr()
                c_st = op.cabs if cs_x is None else op.cabs + cs_x
                G = (Fs + (w * w)[:, None] * op.J * theta - 1j * w[:, None] * c_st * theta
                     - (Bt @ tq.T).T)
                gtq[sl, rigid_cols] = G.real @ W_rigid + 1j * (G.imag @ W_rigid)
            if flex_cols:
                gtq[sl, flex_cols] = tq[:, flex_el]
    pool["ab"] = op._ab
    op._ab = None
    _scratch_keep(pool)
    if angle is None:   # (no frequency at all)
        angle = np.empty((N, out_idx.size), complex)
    shape = (ns, no)
    mean, gmean = _mean_torque(system, op, load, W_rigid, rigid_cols, flex_cols, flex_el)
    name = model or system.train.name
    labels = tuple(load.labels) if len(load.labels) == no else tuple(f"{o:g}" for o in orders)
    return ResponseResult(
        model=name, speeds=speeds, orders=orders,
        stations=(tuple(system.stations) if all_out
                  else tuple(system.stations[i] for i in out_idx)),
        elements=system.element_names,
        angle=angle.reshape(shape + (out_idx.size,)),
        torque=torque.reshape(shape + (ne,)), stress_factor=sfac,
        heat=heat.reshape(shape + (ne,)), station_heat=sheat.reshape(shape + (out_idx.size,)),
        mean_torque=mean, gears=gear_names,
        gear_torque=gtq.reshape(shape + (len(gear_names),)), gear_mean_torque=gmean,
        modal_heat=mheat.reshape(shape), input_power=pin.reshape(shape),
        element_kinds=system.element_kinds, method=kind, labels=labels,
        net_mean_torque=_net_mean(system, load), pendulums=pend,
        swing=swing.reshape(shape + (len(pend),)))


_SCRATCH = threading.local()
_SCRATCH_MAX = 1 << 24   # bytes of work arrays kept per thread between calls (16 MB)


def _scratch_take() -> dict:
    """This thread's work arrays of the last call, taken out (a call made meanwhile, e.g.
    from a damping law, finds none and makes its own)."""
    pool = getattr(_SCRATCH, "pool", None)
    _SCRATCH.pool = None
    return pool if pool is not None else {}


def _scratch_keep(pool: dict):
    """Keep the work arrays for this thread's next call, if they are small (a
    million-station block is paged in once per block anyway)."""
    if sum(a.nbytes for a in pool.values() if a is not None) <= _SCRATCH_MAX:
        _SCRATCH.pool = {k: a for k, a in pool.items() if a is not None}


def frequency_response(system: System, omegas, station: str, amplitude: complex = 1.0, *,
                       damping=None, method: str = "direct",
                       modes: int | None = None) -> ResponseResult:
    """Response to one harmonic torque at one station over a list of frequencies.

    Parameters
    ----------
    system : System
        The assembled train.
    omegas : array_like
        Excitation frequencies, rad/s (they become the ``speeds`` of the result, with
        the single order 1).
    station : str
        The excited station.
    amplitude : complex, optional
        Torque amplitude, N*m (default 1: the result's ``angle`` is the receptance,
        rad/(N*m)).
    damping : RayleighDamping or ModalDamping, optional
        System-level damping.
    method : str, optional
        ``"direct"`` or ``"modal"``.
    modes : int, optional
        Modes kept by the modal method.

    Returns
    -------
    ResponseResult
        One order (1); ``speeds`` are the frequencies.
    """
    w = np.asarray(omegas, dtype=float).reshape(-1)
    j = system.station_index(station)
    tq = np.zeros((w.size, 1, len(system.stations)), complex)
    tq[:, 0, j] = amplitude
    load = HarmonicLoad(w, np.array([1.0]), tq, tuple(system.stations))
    return harmonic_response(system, load, damping=damping, method=method, modes=modes)
