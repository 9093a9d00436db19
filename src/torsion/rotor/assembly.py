"""Lateral finite-element matrices of a rotor (issue 14).

Formulation: Timoshenko beam elements with bending in two planes, consistent mass with
rotary inertia and the gyroscopic matrix, after Nelson, "A finite rotating shaft element
using Timoshenko beam theory", J. Mech. Des. 102 (1980) 793-803 (and Nelson & McVaugh,
J. Eng. Ind. 98 (1976) 593-600, for the rigid disk), as written in Friswell, Penny,
Garvey & Lees, *Dynamics of Rotating Machines*, CUP 2010, ch. 5.

Coordinates: each node has four degrees of freedom ``[x, y, a, b]``: the displacements
x and y and the slopes ``a = dx/dz`` and ``b = dy/dz`` (the rotations are
``theta_y = a`` about y and ``theta_x = -b`` about x).  With slopes in both planes the
two bending planes have the same element matrices, and the gyroscopic matrix of a part
with polar inertia ``Ip`` is the skew coupling ``+Ip`` (a row, b column) and ``-Ip``
(b row, a column), so that the equations of motion are

    M q'' + (C + Omega G) q' + K q = f.

Element matrices come from the interdependent Timoshenko shape functions (Friswell et
al. eqs. 5.71-5.72, with Phi = 12 E I / (kappa G A L^2)) by four-point Gauss quadrature,
which integrates their (at most sixth-degree) products exactly.  A beam with
``elements = n`` adds n - 1 interior nodes.  A housing mass adds two degrees of freedom
(its x and y) after the node ones.  Beams run ``from`` -> ``to`` in the +z direction and
form one chain (each station starts at most one beam and ends at most one).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .parts import LateralRotor

_GX, _GW = np.polynomial.legendre.leggauss(4)
_GX = (_GX + 1) / 2
_GW = _GW / 2


def _shape(L: float, phi: float):
    """Displacement N, rotation P and their z-derivatives at the Gauss points."""
    x = _GX
    c = 1 / (1 + phi)
    N = c * np.array([1 - 3 * x**2 + 2 * x**3 + phi * (1 - x),
                      L * (x - 2 * x**2 + x**3 + phi / 2 * (x - x**2)),
                      3 * x**2 - 2 * x**3 + phi * x,
                      L * (-x**2 + x**3 - phi / 2 * (x - x**2))])
    dN = c / L * np.array([-6 * x + 6 * x**2 - phi + 0 * x,
                           L * (1 - 4 * x + 3 * x**2 + phi / 2 * (1 - 2 * x)),
                           6 * x - 6 * x**2 + phi + 0 * x,
                           L * (-2 * x + 3 * x**2 - phi / 2 * (1 - 2 * x))])
    P = c * np.array([6 / L * (-x + x**2),
                      1 - 4 * x + 3 * x**2 + phi * (1 - x),
                      6 / L * (x - x**2),
                      -2 * x + 3 * x**2 + phi * x])
    dP = c / L * np.array([6 / L * (-1 + 2 * x),
                           -4 + 6 * x - phi + 0 * x,
                           6 / L * (1 - 2 * x),
                           -2 + 6 * x + phi + 0 * x])
    return N, dN, P, dP


def beam_element(E: float, G: float, rho: float, A: float, I: float, kappa: float,
                 L: float):
    """The per-plane matrices of one Timoshenko element, DOFs ``[w1, s1, w2, s2]``.

    Parameters
    ----------
    E, G : float
        Young's and shear moduli, Pa.
    rho : float
        Density, kg/m^3.
    A, I : float
        Area and second moment of area.
    kappa : float
        Shear coefficient.
    L : float
        Element length, m.

    Returns
    -------
    K, Mt, Mr : ndarray
        4x4 stiffness, translational mass and rotary-inertia mass (the gyroscopic
        matrix of the element is ``2 Mr`` in the skew pattern of the module text).
    """
    phi = 12 * E * I / (kappa * G * A * L**2)
    N, dN, P, dP = _shape(L, phi)
    w = _GW * L
    gamma = dN - P  # shear strain per unit DOF
    K = E * I * (dP * w) @ dP.T + kappa * G * A * (gamma * w) @ gamma.T
    Mt = rho * A * (N * w) @ N.T
    Mr = rho * I * (P * w) @ P.T
    return K, Mt, Mr


@dataclass(frozen=True)
class LateralSystem:
    """The assembled lateral matrices of a rotor.

    Parameters
    ----------
    M, C, K, G : ndarray
        Mass, damping, stiffness and gyroscopic (per rad/s of speed) matrices.
    station_nodes : dict
        Station name -> node index (its DOFs ``4 i .. 4 i + 3``).
    node_z : ndarray
        Axial position of each node, m, the first station of the chain at 0.
    """

    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    G: np.ndarray
    station_nodes: dict
    node_z: np.ndarray


def _chain(rotor: LateralRotor) -> list:
    """The beams in axial order (one chain), or a located error."""
    starts, ends = {}, {}
    for b in rotor.beams:
        if b.from_ in starts:
            raise ModelError(f"beam {b.from_}-{b.to}: station {b.from_!r} starts two "
                             "beams; the lateral model is one chain, from -> to along +z")
        if b.to in ends:
            raise ModelError(f"beam {b.from_}-{b.to}: station {b.to!r} ends two beams; "
                             "the lateral model is one chain, from -> to along +z")
        starts[b.from_], ends[b.to] = b, b
    if not rotor.beams:
        raise ModelError("the lateral rotor has no [[beam]]")
    first = [b for b in rotor.beams if b.from_ not in ends]
    what = "the [[beam]] tables do not form one chain along the axis (each runs from -> to"
    if not first:
        raise ModelError(f"{what} along +z): they close a loop, no beam starts the chain")
    if len(first) > 1:
        raise ModelError(f"{what} along +z): {len(first)} chains start, at "
                         + ", ".join(repr(b.from_) for b in first))
    order, b = [], first[0]
    while b is not None:
        order.append(b)
        b = starts.get(b.to)
    if len(order) != len(rotor.beams):
        chain = " -> ".join([order[0].from_] + [c.to for c in order])
        kept = {id(c) for c in order}
        rest = ", ".join(f"{c.from_}-{c.to}" for c in rotor.beams if id(c) not in kept)
        raise ModelError(f"{what} along +z): the chain {chain} leaves out the beams "
                         f"{rest}")
    return order


def torsional_parts(rotor: LateralRotor, keep=()) -> tuple[list, list]:
    """The torsional stations and shafts of a lateral rotor.

    Each disk with a polar inertia is an :class:`~torsion.model.parts.Inertia`; the
    beams between two such disks are one :class:`~torsion.model.parts.Shaft` of
    stiffness ``1 / sum(L / (G J))`` (nodes of zero polar inertia in between are
    springs in series); beam pieces beyond the last disk carry no torque and are left
    out.

    Parameters
    ----------
    rotor : LateralRotor
        The rotor.
    keep : collection of str, optional
        Disks that are torsional stations even without a polar inertia (the disks a
        ``[[broadband_damper]]`` hub is attached to: the hub's inertia is added there).

    Returns
    -------
    inertias, shafts : list
        The torsional parts.
    """
    from ..model.parts import Inertia, Shaft

    keep = set(keep)
    polar = {d.name: (d.polar_inertia if d.polar_inertia > 0 or d.name not in keep
                      else -1.0) for d in rotor.disks}  # -1: a kept station
    inertias = [Inertia(d.name, d.polar_inertia, source="[[disk]] polar_inertia")
                for d in rotor.disks if polar[d.name] != 0]
    shafts, last, flex, names = [], None, 0.0, []
    for b in _chain(rotor):
        if last is None and polar[b.from_] != 0:
            last = b.from_
        if last is not None:
            flex += 1 / b.torsional_stiffness
            names.append(b.name or f"{b.from_}-{b.to}")
        if polar[b.to] != 0:
            if last is not None:
                shafts.append(Shaft("+".join(names), last, b.to, 1 / flex,
                                    source="[[beam]] G J / L"))
            last, flex, names = b.to, 0.0, []
    return inertias, shafts


def assemble(rotor: LateralRotor) -> LateralSystem:
    """Assemble the lateral M, C, K and G of a rotor.

    Parameters
    ----------
    rotor : LateralRotor
        Disks, beams and bearings.

    Returns
    -------
    LateralSystem
        The matrices and the node of each station.
    """
    order = _chain(rotor)
    station_nodes = {order[0].from_: 0}
    z = [0.0]
    elems = []  # (node1, node2, K, Mt, Mr)
    for b in order:
        n, L = int(b.elements), b.length / b.elements
        Ke, Mt, Mr = beam_element(b.youngs_modulus, b.shear_modulus, b.density, b.area,
                                  b.second_moment, b.shear_coefficient, L)
        start = station_nodes[b.from_]
        for i in range(n):
            nxt = len(z)
            z.append(z[-1] + L)
            elems.append((start if i == 0 else nxt - 1, nxt, Ke, Mt, Mr))
        station_nodes[b.to] = len(z) - 1
    missing = [d.name for d in rotor.disks if d.name not in station_nodes]
    if missing:
        raise ModelError(f"disk {missing[0]!r} is on no [[beam]]")
    housings = [br for br in rotor.bearings if br.housing_mass > 0]
    nn = len(z)
    ndof = 4 * nn + 2 * len(housings)
    M, C, K, G = (np.zeros((ndof, ndof)) for _ in range(4))
    for n1, n2, Ke, Mt, Mr in elems:
        for plane in (0, 1):  # x-plane: (x, a); y-plane: (y, b)
            idx = np.array([4 * n1 + plane, 4 * n1 + 2 + plane,
                            4 * n2 + plane, 4 * n2 + 2 + plane])
            ix = np.ix_(idx, idx)
            K[ix] += Ke
            M[ix] += Mt + Mr
        ia = np.array([4 * n1, 4 * n1 + 2, 4 * n2, 4 * n2 + 2])
        ib = ia + 1
        G[np.ix_(ia, ib)] += 2 * Mr
        G[np.ix_(ib, ia)] -= 2 * Mr
    for d in rotor.disks:
        i = 4 * station_nodes[d.name]
        M[i, i] += d.mass
        M[i + 1, i + 1] += d.mass
        M[i + 2, i + 2] += d.transverse_inertia
        M[i + 3, i + 3] += d.transverse_inertia
        G[i + 2, i + 3] += d.polar_inertia
        G[i + 3, i + 2] -= d.polar_inertia
    h = 4 * nn
    for br in rotor.bearings:
        i = 4 * station_nodes[br.at]
        for j, (k, c) in enumerate(((br.kxx, br.cxx), (br.kyy, br.cyy))):
            if br.housing_mass > 0:
                p = np.array([i + j, h + j])
                sign = np.array([[1.0, -1.0], [-1.0, 1.0]])
                K[np.ix_(p, p)] += k * sign
                C[np.ix_(p, p)] += c * sign
                K[h + j, h + j] += br.housing_stiffness
                C[h + j, h + j] += br.housing_damping
                M[h + j, h + j] += br.housing_mass
            else:
                K[i + j, i + j] += k
                C[i + j, i + j] += c
        C[i + 2, i + 2] += br.angular_damping[1]  # about y: slope a
        C[i + 3, i + 3] += br.angular_damping[0]  # about x: slope b
        if br.housing_mass > 0:
            h += 2
    return LateralSystem(M, C, K, G, station_nodes, np.array(z))
