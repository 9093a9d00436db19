"""Holzer's method: the tabular residual-torque calculation, for chains and trees.

All inertias and stiffnesses are first *referred* to the speed of the reference
station (seed 003 section 3.1.3): a station turning ``r`` times as fast as the
reference has ``J' = r^2 J`` and angle ``Theta' = Theta / r``; a shaft on it has
``k' = r^2 k``; a flexible mesh (stiffness referred to its ``from`` side) has
``k' = r_from^2 k``; a rigid mesh becomes a rigid link (no twist).  The geared train
is then a plain train.

For a trial frequency ``w`` the table runs from a free end (seed 003 section 3.1.1)::

    Theta_1 = 1,   T_1 = w^2 J_1 Theta_1 (- k_g Theta_1 for a spring k_g to ground)
    Theta_i = Theta_{i-1} - T_{i-1} / k_{i-1}
    T_i     = T_{i-1} + w^2 J_i Theta_i (- k_g Theta_i)

and the torque left after the last station, ``R(w) = T_N``, is the residual: zero at a
natural frequency.  Fixed (built-in) ends are shafts to ground, so the residual is
always a torque in N*m (referred to the reference speed).  A branched train is the
same recursion from every free end towards the reference station, with the junction
rule of the transfer matrix method (:mod:`torsion.analysis.tmm`): branches arriving at
a junction are combined with their angle amplitudes made equal, which multiplies the
residual by the branches' junction angles (it is then a *scaled* residual, not N*m).

Roots are bracketed with the eigen estimates (see :mod:`torsion.analysis.roots`).

References
----------
.. [1] H. Holzer, *Die Berechnung der Drehschwingungen*, Springer 1921.
.. [2] W. Ker Wilson, *Practical Solution of Torsional Vibration Problems*, vol. 1,
   3rd ed. 1956, ch. 2 (the Holzer table).
.. [3] Seed 003, section 3.1 (worked residual 25,000 N*m at 100 rad/s).
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np

from ..assembly.system import System
from ..errors import AnalysisError
from .tmm import _GROUND, Tree, build_tree


@dataclass(frozen=True)
class HolzerRow:
    """One row of a Holzer table (SI, referred to the reference speed).

    Attributes
    ----------
    station : str
    inertia_kg_m2 : float
        Referred inertia ``J'``.
    w2j : float
        ``w^2 J'``, N*m/rad.
    angle_rad : float
        ``Theta'`` (the first station is 1).
    inertia_torque_n_m : float
        ``w^2 J' Theta'``.
    ground_torque_n_m : float
        ``-k_g Theta'`` from springs to ground at this station.
    torque_n_m : float
        Cumulative torque ``T`` after the station (in the next shaft).
    next : str or None
        The connection to the next station (None for the last).
    stiffness_n_m_per_rad : float or None
        Its referred stiffness (``inf`` for a rigid mesh).
    twist_rad : float or None
        ``T / k'``.
    """

    station: str
    inertia_kg_m2: float
    w2j: float
    angle_rad: float
    inertia_torque_n_m: float
    ground_torque_n_m: float
    torque_n_m: float
    next: str | None
    stiffness_n_m_per_rad: float | None
    twist_rad: float | None

    def to_dict(self) -> dict:
        """Return a JSON-ready dict."""
        d = dict(self.__dict__)
        if d["stiffness_n_m_per_rad"] is not None and np.isinf(d["stiffness_n_m_per_rad"]):
            d["stiffness_n_m_per_rad"] = None
        return d


@dataclass(frozen=True)
class HolzerTable:
    """A Holzer table at one trial frequency.

    Attributes
    ----------
    model : str
    omega : float
        Trial frequency, rad/s.
    rows : tuple of HolzerRow
        From the starting free end to the far end.
    residual_n_m : float
        Torque left after the last station, N*m (referred).
    reference : str
        The station whose speed everything is referred to.
    scaled : bool
        True if a connection has zero stiffness (a pure damper element): the part
        beyond it is then carried in the homogeneous (scaled) form, so torques past it
        are scaled values, not N*m; zeros are unchanged.
    """

    model: str
    omega: float
    rows: tuple
    residual_n_m: float
    reference: str
    scaled: bool = False

    def to_dict(self) -> dict:
        """Return a JSON-ready dict."""
        return {"model": self.model, "omega_rad_s": self.omega, "reference": self.reference,
                "residual_n_m": self.residual_n_m, "scaled": self.scaled,
                "rows": [r.to_dict() for r in self.rows]}

    def to_json(self, **kw) -> str:
        """Return :meth:`to_dict` as JSON text (``kw`` go to :func:`json.dumps`).

        Parameters
        ----------
        **kw
            Passed to :func:`json.dumps`.
        """
        return json.dumps(self.to_dict(), **kw)

    def to_text(self) -> str:
        """The table as a reviewer checks it by hand."""
        out = [f"Holzer table of {self.model!r} at w = {self.omega:.6g} rad/s "
               f"(w^2 = {self.omega**2:.6g}; referred to {self.reference!r})",
               f"{'station':<16}{'J kg m2':>12}{'w2J':>13}{'Theta':>12}{'w2 J Theta':>14}"
               f"{'sum T N m':>14}{'k N m/rad':>13}{'T/k rad':>12}"]
        for r in self.rows:
            k = "" if r.stiffness_n_m_per_rad is None else (
                "rigid" if np.isinf(r.stiffness_n_m_per_rad) else f"{r.stiffness_n_m_per_rad:.6g}")
            tw = "" if r.twist_rad is None else f"{r.twist_rad:.6g}"
            gt = f" (ground {r.ground_torque_n_m:.6g})" if r.ground_torque_n_m else ""
            out.append(f"{r.station:<16}{r.inertia_kg_m2:>12.6g}{r.w2j:>13.6g}"
                       f"{r.angle_rad:>12.6g}{r.inertia_torque_n_m:>14.6g}{r.torque_n_m:>14.6g}"
                       f"{k:>13}{tw:>12}{gt}")
        out.append(f"residual R = {self.residual_n_m:.6g} "
                   + ("(scaled: a zero-stiffness element splits the train)" if self.scaled
                      else "N*m"))
        return "\n".join(out)


@dataclass(frozen=True)
class HolzerCurve:
    """The residual curve ``R(w)`` and its zeros.

    Attributes
    ----------
    model : str
    omega : numpy.ndarray
        Trial frequencies, rad/s.
    residual : numpy.ndarray
        ``R(w)``: N*m for a chain, scaled (sign and zeros only) for a tree.
    roots : numpy.ndarray
        Natural frequencies found, rad/s.
    scaled : bool
        True if the residual is the scaled (tree) form.
    """

    model: str
    omega: np.ndarray
    residual: np.ndarray
    roots: np.ndarray
    scaled: bool

    def to_dict(self) -> dict:
        """Return a JSON-ready dict."""
        return {"model": self.model, "omega_rad_s": self.omega.tolist(),
                "residual": self.residual.tolist(), "roots_rad_s": self.roots.tolist(),
                "residual_unit": "scaled" if self.scaled else "N*m"}

    def plot(self, ax=None, **kw):
        """Plot the curve on ``ax``; ``kw`` go to :func:`torsion.plot.holzer.plot_residual`.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw in.
        **kw
            Passed to :func:`torsion.plot.holzer.plot_residual`.
        """
        from ..plot.holzer import plot_residual

        return plot_residual(self, ax=ax, **kw)


# ----------------------------------------------------------------- referral
@dataclass(frozen=True)
class _Referred:
    J: np.ndarray                 # referred inertias
    r: np.ndarray                 # speed ratio to the reference
    k: dict                       # branch name -> referred stiffness (inf rigid)


def _refer(system: System, tree: Tree) -> _Referred:
    r = system.speed_ratio
    J = system.station_inertia * r**2
    k: dict = {}
    for s in range(len(system.stations)):
        for b in tree.branches[s]:
            if np.isinf(b.stiffness):
                k[b.name] = np.inf
                continue
            # shaft: both ends same speed; mesh: referred to the 'from' side
            frm = b.child if b.child_is_from else b.parent
            if b.child == _GROUND:
                frm = b.parent
            k[b.name] = b.stiffness * r[frm] ** 2
    return _Referred(J, r, k)


def _is_chain(tree: Tree) -> bool:
    return all(sum(1 for b in bs if b.child != _GROUND) <= 1 for bs in tree.branches)


def _chain_tree(system: System) -> Tree:
    """Root a chain at its far end, so that the table starts at the first-listed end.

    A branched train is rooted at the reference station.
    """
    t = build_tree(system)
    n = len(system.stations)
    deg = [0] * n
    for s in range(n):
        for b in t.branches[s]:
            if b.child != _GROUND:
                deg[s] += 1
                deg[b.child] += 1
    if n > 1 and max(deg) <= 2:
        ends = [i for i, d in enumerate(deg) if d <= 1]
        t = build_tree(system, root=system.stations[ends[-1]])
    return t


def _residual(system, omega, tree: Tree, ref: _Referred, *, normalise: bool,
              record: bool = False, scale_at: float | None = None):
    from .tmm import _Scaler

    scaler = _Scaler()
    if normalise and scale_at is not None:
        rec = _Scaler()
        _holzer_sweep(np.array(float(scale_at)), tree, ref, True, False, rec)
        scaler = _Scaler([float(x) for x in rec.recorded])
    return _holzer_sweep(np.asarray(omega, dtype=float), tree, ref, normalise, record, scaler)


def _holzer_sweep(w, tree: Tree, ref: _Referred, normalise: bool, record: bool, scaler):
    lam, dlam = w * w, 2 * w
    one, zero = np.ones_like(w), np.zeros_like(w)
    st: dict = {}
    rows: list = []
    for s in reversed(tree.order):
        th, T, dth, dT = one, zero, zero, zero
        ground_t = zero
        for b in tree.branches[s]:
            kk = ref.k[b.name]
            if b.child == _GROUND:
                p, q, dp, dq = one, -kk * one, zero, zero   # (1, -k_g): Theta, ground torque
            else:
                tc, Tc, dtc, dTc = st[b.child]
                if np.isinf(kk):
                    p, q, dp, dq = tc, Tc, dtc, dTc
                elif kk == 0 or normalise:
                    # multiplied by k: (k Theta - T, k T); no division
                    p, q, dp, dq = kk * tc - Tc, kk * Tc, kk * dtc - dTc, kk * dTc
                else:
                    p, q, dp, dq = tc - Tc / kk, Tc, dtc - dTc / kk, dTc
            if b.child == _GROUND:
                ground_t = ground_t - kk
            th, T, dth, dT = (th * p, T * p + q * th, dth * p + th * dp,
                              dT * p + T * dp + dq * th + q * dth)
            if normalise:
                th, T, dth, dT = scaler(th, T, dth, dT)
        it = lam * ref.J[s] * th
        T = T + it
        dT = dT + dlam * ref.J[s] * th + lam * ref.J[s] * dth
        if normalise:
            th, T, dth, dT = scaler(th, T, dth, dT)
        st[s] = (th, T, dth, dT)
        if record:
            rows.append((s, th, it, ground_t * th, T))
    R, dR = st[tree.root][1], st[tree.root][3]
    return R, dR, st, rows


def holzer_table(system: System, omega: float) -> HolzerTable:
    """The Holzer table of a (geared) chain at trial frequency ``omega``.

    Parameters
    ----------
    system : System
        An assembled chain (each station joined to at most two others; springs to
        ground allowed anywhere).
    omega : float
        Trial frequency, rad/s.

    Returns
    -------
    HolzerTable
        Rows from the starting free end; ``residual_n_m`` is the torque left after
        the last station.

    Raises
    ------
    AnalysisError
        For a branched train (use :func:`holzer_modes`, which handles trees).

    Examples
    --------
    Seed 003 section 3.1.2: J = 10, 25, 15 kg*m^2, k = 1e5, 2e5 N*m/rad at 100 rad/s:

    >>> from torsion import Train, Inertia, Shaft, assemble
    >>> t = Train("3", [Inertia("1", 10.), Inertia("2", 25.), Inertia("3", 15.)],
    ...           [Shaft("a", "1", "2", 1e5), Shaft("b", "2", "3", 2e5)])
    >>> holzer_table(assemble(t), 100.0).residual_n_m
    25000.0
    """
    tree = _chain_tree(system)
    if not _is_chain(tree):
        raise AnalysisError("Holzer's table is for a chain; this train branches (its "
                            "modes are still available: holzer_modes uses the junction "
                            "rule of the transfer matrix method)")
    ref = _refer(system, tree)
    # The first row must start at a free leaf: the deepest station of the chain.
    R, _, st, rows = _residual(system, np.array(float(omega)), tree, ref, normalise=False,
                               record=True)
    rows_out = []
    for s, th, it, gt, T in rows:
        pb = tree.parent[s]
        nxt = kk = tw = None
        if pb is not None:
            nxt = pb.name
            kk = ref.k[pb.name]
            tw = 0.0 if np.isinf(kk) else (float(T) / kk if kk else None)
        rows_out.append(HolzerRow(
            station=system.stations[s], inertia_kg_m2=float(ref.J[s]),
            w2j=float(omega**2 * ref.J[s]), angle_rad=float(th), inertia_torque_n_m=float(it),
            ground_torque_n_m=float(gt), torque_n_m=float(T), next=nxt,
            stiffness_n_m_per_rad=None if kk is None else float(kk), twist_rad=tw))
    scaled = any(v == 0 for v in ref.k.values())
    return HolzerTable(model=system.train.name, omega=float(omega), rows=tuple(rows_out),
                       residual_n_m=float(R), reference=system.train.reference_station,
                       scaled=scaled)


def residual_curve(system: System, omega, roots: bool = True) -> HolzerCurve:
    """Holzer's residual ``R(w)`` over an array of trial frequencies (vectorised).

    Parameters
    ----------
    system : System
        The assembled system.
    omega : array_like
        Trial frequencies, rad/s.
    roots : bool, optional
        Also find the natural frequencies within the range (default True).

    Returns
    -------
    HolzerCurve
    """
    w = np.asarray(omega, dtype=float)
    tree = _chain_tree(system)
    chain = _is_chain(tree) and all(v != 0 for v in _refer(system, tree).k.values())
    ref = _refer(system, tree)
    R, _, _, _ = _residual(system, w, tree, ref, normalise=not chain)
    found = np.array([])
    if roots and w.size:
        res = holzer_modes(system)
        found = res.omega[(res.omega >= w.min()) & (res.omega <= w.max())]
    return HolzerCurve(system.train.name, w, np.asarray(R, dtype=float), found,
                       scaled=not chain)


def holzer_modes(system: System, count: int | None = None, *, damped: bool | None = None):
    """Natural modes by Holzer's method (trees through the TMM junction rule).

    Parameters
    ----------
    system : System
        The assembled system.
    count : int, optional
        Number of lowest elastic modes.
    damped : bool, optional
        Match complex (damped) modes for the damping ratios, as
        :func:`~torsion.analysis.modal.natural_modes` (default: when the system has
        damping and no more than 2,500 coordinates; otherwise the modal approximation).

    Returns
    -------
    ModeResult
        ``method = "holzer"``; shapes from the Holzer angles (converted back from
        referred to each station's own rotation), or from the null space where the
        propagation is singular (see :mod:`torsion.analysis.tmm`).
    """
    from .tmm import _modes

    tree = _chain_tree(system)
    ref = _refer(system, tree)

    def res(w, scale_at=None):
        R, dR, _, _ = _residual(system, w, tree, ref, normalise=True, scale_at=scale_at)
        return R, dR

    def shapes(w):
        return _propagate(system, w, tree, ref)

    return _modes(system, count, "holzer", res, shapes, damped=damped)


def _propagate(system, w, tree, ref):
    """Holzer angles of the modes at ``w`` (array), own rotation; and where reliable."""
    w = np.atleast_1d(np.asarray(w, dtype=float))
    _, _, st, _ = _residual(system, w, tree, ref, normalise=True)
    theta = np.zeros((len(system.stations), len(w)))
    theta[tree.root] = st[tree.root][0]
    ok = np.abs(theta[tree.root]) > 1e-9
    for s in tree.order:
        for b in tree.branches[s]:
            if b.child == _GROUND:
                continue
            kk = ref.k[b.name]
            tc, Tc = st[b.child][0], st[b.child][1]
            if np.isinf(kk):
                p, big, scale = tc, np.abs(tc), 1.0
            else:  # the branch angle is carried multiplied by k
                p, big, scale = kk * tc - Tc, np.maximum(np.abs(kk * tc), np.abs(Tc)), kk
            bad = np.abs(p) <= 1e-9 * big
            ok &= ~bad
            theta[b.child] = theta[s] * scale / np.where(bad, 1.0, p) * tc
    return theta * ref.r[:, None], ok  # referred -> own rotation
