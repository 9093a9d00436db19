"""The coupled flexural-torsional model of a rotor (issue 14, seed 004).

Generalised coordinates ``Q = [q, theta]``: the lateral finite-element coordinates
``q`` of :mod:`torsion.rotor.assembly` (``x, y, a, b`` per node, then the housings'
``x, y``) and the absolute angle ``theta_j`` of every station of the rotor's torsional
train (the disks with a polar inertia, joined by the beams' ``G J / L`` in series as
:func:`torsion.rotor.assembly.torsional_parts` makes them, and the rings of the
``[[broadband_damper]]`` tables attached to a disk).  The equations come from the
Lagrangian ``L = T - V`` with

    T = 1/2 q'^T M q' + 1/2 sum_j J_j theta_j'^2
        + sum_disks theta_j' (c_x x' + c_y y' + c_a a' + c_b b') + 1/2 m eps^2 theta_j'^2

where a disk's static unbalance ``(e, m_u)`` puts its mass centre at
``eps = e m_u / m`` from the geometric centre at the angle ``psi = theta_j + p``
(``p`` its ``unbalance_phase``; the mass centre moves at
``(x - eps theta' sin psi, y + eps theta' cos psi)``):
``c_x = -m eps sin psi``, ``c_y = m eps cos psi``; and its skew ``(gamma, beta)`` tilts
the principal axis by gamma in the plane at ``psi = theta_j + beta``, which adds
``(J_p - J_t) gamma theta' (theta_x' cos psi + theta_y' sin psi)`` with
``theta_x = -b``, ``theta_y = a``: ``c_a = D sin psi``, ``c_b = -D cos psi``,
``D = (J_p - J_t) gamma``.  Each coupling ``c_k(psi)`` is a symmetric entry
``M[k, theta_j]`` of the mass matrix ``M(Q)`` and a force ``-theta_j'^2 dc_k/dpsi``
on ``k`` (the centrifugal force ``m eps theta'^2 (cos psi, sin psi)`` and the rotating
skew moment ``(J_p - J_t) gamma theta'^2``); the torque on ``theta_j`` is
``sum_k c_k q_k''`` (for the unbalance ``m eps (y'' cos psi - x'' sin psi)``), and
``m eps^2`` adds to the polar inertia (``J_p`` is about the mass centre).

The gyroscopic terms are ``-sum_j theta_j' G_j q'``: ``G_j`` holds the polar inertia of
station ``j`` (disk and attached hub, or a ring at its hub's node: seed 004 eq. 2's
``J_p^i phi_i'``) and the beams' rotary inertia, each beam element at the spin
interpolated along the torsional flexibility between the stations around it (exact for
the massless torsional springs of the train).  ``G_j`` is skew, so the gyroscopic
forces do no work; the second-order torques of seed 004's eqs. 1-2 (``J_p psi theta'``
on phi, ``J_t psi' theta'`` on the rings) are left out, which keeps the energy balance
exact (see docs/rotor.md).

Progressive shaft stiffness (``[[beam]] cubic_stiffness`` k3, N/m^3): a force
``k3 |d|^2 d`` on the relative lateral deflection ``d = r_to - r_from`` of the beam's
end stations (potential ``k3 |d|^4 / 4``), on top of the linear finite-element stiffness.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import ModelError
from .assembly import _chain, assemble, beam_element


@dataclass
class CoupledModel:
    """The matrices and coupling data of a coupled flexural-torsional rotor.

    Attributes
    ----------
    rotor : LateralRotor
        The rotor, its hub disks carrying the rings' masses and transverse inertias.
    system : torsion.assembly.System
        The assembled torsional train.
    lat : LateralSystem
        The lateral matrices (of ``rotor``).
    nl, nt : int
        Lateral and torsional coordinate counts.
    M0 : numpy.ndarray, shape (nl + nt, nl + nt)
        The constant part of the mass matrix (lateral with the rings' masses, torsional
        inertias with ``m eps^2``).
    K_lat, C_lat : numpy.ndarray
        Lateral stiffness and damping.
    K_t, C_t : numpy.ndarray
        Torsional stiffness and damping (the train's assembled matrices).
    G : numpy.ndarray, shape (nt, nl, nl)
        Gyroscopic matrix per rad/s of each torsional station's speed.
    cpl_k, cpl_j, cpl_p, cpl_s, cpl_b : numpy.ndarray
        Couplings ``c = p cos(theta_j + beta) + s sin(theta_j + beta)`` on lateral
        coordinate k.
    cub_i, cub_o, cub_k3 : numpy.ndarray
        The x coordinates of each progressive beam's from/to stations and its k3.
    B_el, k_el, c_el, k3_el, c3_el : numpy.ndarray
        Torsional elements: twists ``B theta`` and their laws.
    stations : tuple of str
        The torsional stations (the train's order).
    station_node : numpy.ndarray
        The lateral node of each torsional station (a ring: its hub's).
    disk_eps : dict
        ``{disk: eps}``: the mass centre's distance from the geometric centre, m.
    """

    rotor: object
    system: object
    lat: object
    nl: int
    nt: int
    M0: np.ndarray
    K_lat: np.ndarray
    C_lat: np.ndarray
    K_t: np.ndarray
    C_t: np.ndarray
    G: np.ndarray
    cpl_k: np.ndarray
    cpl_j: np.ndarray
    cpl_p: np.ndarray
    cpl_s: np.ndarray
    cpl_b: np.ndarray
    cub_i: np.ndarray
    cub_o: np.ndarray
    cub_k3: np.ndarray
    B_el: np.ndarray
    k_el: np.ndarray
    c_el: np.ndarray
    k3_el: np.ndarray
    c3_el: np.ndarray
    stations: tuple
    station_node: np.ndarray
    disk_eps: dict

    @property
    def n(self) -> int:
        """All coordinates."""
        return self.nl + self.nt

    def lateral_stations(self) -> list:
        """``(name, node)`` of every ``[[disk]]`` station, in file order."""
        return [(d.name, self.lat.station_nodes[d.name]) for d in self.rotor.disks]


def _rings(model, disk_names):
    """``{hub disk: [(ring station, DamperRing)]}`` of the attached broadband dampers."""
    out = {}
    for c in getattr(model.train, "components", ()) or ():
        if getattr(c, "table", "") != "broadband_damper":
            continue
        if c.attach not in disk_names:
            raise ModelError(f"broadband damper {c.name!r}: a coupled rotor needs its "
                             f"'attach' to name a [[disk]] (the hub), got {c.attach!r}")
        out.setdefault(c.attach, []).extend(
            (f"{c.name}.ring{i}", r) for i, r in enumerate(c.rings, start=1))
    return out


def build_coupled(model, damping_frequency=None) -> CoupledModel:
    """The coupled model of a :class:`~torsion.model.model.Model` with a lateral rotor.

    Parameters
    ----------
    model : torsion.Model
        Its ``rotor`` (``[[disk]]``, ``[[beam]]``, ``[[bearing]]``) and its train, which
        must be the rotor's own torsional train (no ``[[inertia]]`` tables), with
        ``[[broadband_damper]]`` tables attached to disks.
    damping_frequency : float, optional
        Reference frequency, Hz, of frequency-dependent torsional damping laws, made
        equivalent viscous coefficients as in the torsional transients
        (:func:`torsion.analysis.transient.equivalent.equivalent_system`).

    Returns
    -------
    CoupledModel

    Raises
    ------
    ModelError
        For a train that is not the rotor's, gears, friction/backlash/characteristic
        laws, an unbalance on a disk without mass or polar inertia.
    """
    from ..analysis.transient.elements import Laws
    from ..assembly import assemble as assemble_train

    rotor = model.rotor
    if rotor is None:
        raise ModelError("the model has no lateral rotor ([[disk]], [[beam]], [[bearing]])")
    disks = {d.name: d for d in rotor.disks}
    rings = _rings(model, disks)
    train = model.train
    if getattr(train, "gears", ()):
        raise ModelError("a coupled rotor transient has no gears: the torsional train "
                         "must be the rotor's own (docs/rotor.md)")
    system = assemble_train(train, damping=getattr(model, "damping", None))
    from ..analysis.transient.equivalent import equivalent_system

    system, _ = equivalent_system(system, damping_frequency)
    ring_of = {name: (hub, r) for hub, lst in rings.items() for name, r in lst}
    for s in system.stations:
        if s not in disks and s not in ring_of:
            raise ModelError(f"station {s!r} of the torsional train is neither a [[disk]] "
                             "nor a ring of a broadband damper attached to one: the "
                             "coupled transient needs the rotor's own torsional train "
                             "(leave out [[inertia]]/[[shaft]] tables)")
    if system.n_dofs != len(system.stations):
        raise ModelError("the rotor's torsional train has massless stations: give every "
                         "torsional station a polar inertia")
    laws = Laws(system)
    if laws.i_fric.size or laws.i_back.size or laws.i_char.size:
        raise ModelError("the coupled rotor transient takes cubic stiffness and damping "
                         "only (no friction, backlash or characteristic laws)")
    # lateral matrices with the rings moving with their hub (seed 004 eq. 2)
    new_disks = []
    for d in rotor.disks:
        extra = rings.get(d.name, [])
        if extra:
            d = replace(d, mass=d.mass + sum(r.mass for _, r in extra),
                        transverse_inertia=d.transverse_inertia
                        + sum(r.transverse_inertia for _, r in extra))
        new_disks.append(d)
    rot2 = replace(rotor, disks=tuple(new_disks))
    lat = assemble(rot2)
    nl = lat.M.shape[0]
    st = tuple(system.stations)
    nt = len(st)
    J = np.asarray(system.station_inertia, float)
    node_of = np.array([lat.station_nodes[s] if s in disks else
                        lat.station_nodes[ring_of[s][0]] for s in st])
    # gyroscopic matrices per station speed
    G = np.zeros((nt, nl, nl))
    for j in range(nt):
        i = 4 * node_of[j]
        G[j, i + 2, i + 3] += J[j]
        G[j, i + 3, i + 2] -= J[j]
    shaft_st = [j for j, s in enumerate(st) if s in disks]
    flex = [0.0]
    elems = []
    for b in _chain(rotor):
        n = int(b.elements)
        L = b.length / n
        _, _, Mr = beam_element(b.youngs_modulus, b.shear_modulus, b.density, b.area,
                                b.second_moment, b.shear_coefficient, L)
        for _ in range(n):
            flex.append(flex[-1] + 1.0 / (n * b.torsional_stiffness))
            elems.append(Mr)
    flex = np.array(flex)
    order = sorted(shaft_st, key=lambda j: flex[node_of[j]])
    pos = np.array([flex[node_of[j]] for j in order])
    W = np.zeros((flex.size, nt))
    for node, f in enumerate(flex):
        k = int(np.searchsorted(pos, f, side="right"))
        if k == 0:
            W[node, order[0]] = 1.0
        elif k >= len(order):
            W[node, order[-1]] = 1.0
        else:
            f0, f1 = pos[k - 1], pos[k]
            w = (f - f0) / (f1 - f0) if f1 > f0 else 0.0
            W[node, order[k - 1]] += 1 - w
            W[node, order[k]] += w
    for e, Mr in enumerate(elems):
        w = 0.5 * (W[e] + W[e + 1])
        ia = np.array([4 * e, 4 * e + 2, 4 * e + 4, 4 * e + 6])
        ib = ia + 1
        Ge = np.zeros((nl, nl))
        Ge[np.ix_(ia, ib)] += 2 * Mr
        Ge[np.ix_(ib, ia)] -= 2 * Mr
        G += w[:, None, None] * Ge[None]
    # couplings: unbalance and skew
    M0 = np.zeros((nl + nt, nl + nt))
    M0[:nl, :nl] = lat.M
    M0[nl:, nl:] = np.diag(J)
    ck, cj, cp, cs, cb = [], [], [], [], []
    eps = {}
    sidx = {s: j for j, s in enumerate(st)}
    for d in rotor.disks:
        i = 4 * lat.station_nodes[d.name]
        if d.unbalance is not None and d.unbalance[0] * d.unbalance[1] != 0:
            e, mu = d.unbalance
            if d.mass <= 0 or d.name not in sidx:
                raise ModelError(f"disk {d.name!r}: an unbalance needs the disk's mass and "
                                 "polar inertia (it turns with the disk)")
            U = e * mu
            eps[d.name] = U / d.mass
            j = sidx[d.name]
            M0[nl + j, nl + j] += U * U / d.mass
            ck += [i, i + 1]
            cj += [j, j]
            cp += [0.0, U]
            cs += [-U, 0.0]
            cb += [d.unbalance_phase, d.unbalance_phase]
        if d.skew is not None and d.skew[0] != 0:
            gam, beta = d.skew
            if d.name not in sidx:
                raise ModelError(f"disk {d.name!r}: a skew needs the disk's polar inertia")
            D = (d.polar_inertia - d.transverse_inertia) * gam
            j = sidx[d.name]
            ck += [i + 2, i + 3]
            cj += [j, j]
            cp += [0.0, -D]
            cs += [D, 0.0]
            cb += [beta, beta]
    cub = [(4 * lat.station_nodes[b.from_], 4 * lat.station_nodes[b.to], b.cubic_stiffness)
           for b in rotor.beams if b.cubic_stiffness > 0]
    ea = system.element_arrays
    parts_k3 = np.zeros(len(system.element_names))
    parts_c3 = np.zeros(len(system.element_names))
    parts_k3[laws.idx] = laws.k3
    parts_c3[laws.idx] = laws.c3
    return CoupledModel(
        rotor=rot2, system=system, lat=lat, nl=nl, nt=nt, M0=M0, K_lat=lat.K,
        C_lat=lat.C, K_t=system.K.toarray(), C_t=system.C.toarray(), G=G,
        cpl_k=np.array(ck, int), cpl_j=np.array(cj, int), cpl_p=np.array(cp, float),
        cpl_s=np.array(cs, float), cpl_b=np.array(cb, float),
        cub_i=np.array([c[0] for c in cub], int), cub_o=np.array([c[1] for c in cub], int),
        cub_k3=np.array([c[2] for c in cub], float),
        B_el=system.B.toarray(), k_el=np.asarray(ea["stiffness"], float),
        c_el=np.asarray(ea["damping"], float), k3_el=parts_k3, c3_el=parts_c3,
        stations=st, station_node=node_of, disk_eps=eps)
