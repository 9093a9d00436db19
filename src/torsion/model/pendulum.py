"""The centrifugal pendulum vibration absorber (CPVA), the ``[[pendulum_absorber]]`` table.

A pendulum of mass ``m`` hangs from a pivot at radius ``R`` from the shaft axis, its mass
centre at distance ``r`` from the pivot, on a hub spinning at ``Omega`` with a small
torsional vibration ``theta``; ``phi`` is its swing relative to the radius through the
pivot.  The mass centre's speed squared is ``R^2 psi'^2 + r^2 (psi' + phi')^2 +
2 R r psi' (psi' + phi') cos(phi)`` with ``psi = Omega t + theta``.  To second order in
the small quantities (the terms linear in ``theta'`` are a total derivative):

    T = 1/2 m (R + r)^2 (theta' + r phi' / (R + r))^2,     V = 1/2 m R r Omega^2 phi^2

(the potential is the ``cos(phi) - 1`` part of the kinetic energy: the centrifugal
field).  With the absorber coordinate ``beta = theta + r phi / (R + r)`` this is
*exactly* a tuned absorber: inertia ``J_a = m (R + r)^2`` on a spring to the hub of

    k(Omega) = m R (R + r)^2 Omega^2 / r,

so its natural frequency on a fixed hub is ``sqrt(k / J_a) = Omega sqrt(R / r)``: it is
tuned to the *order* ``n = sqrt(R / r)`` at every speed (Den Hartog, *Mechanical
Vibrations*, 4th ed. 1956, on the centrifugal pendulum absorber; Ker Wilson,
*Practical Solution of Torsional Vibration Problems*, 3rd ed., vol. 4, on vibration
dampers and absorbers).  ``count`` identical pendulums swinging together
add their masses.  A *bifilar* pendulum (the mass on two rollers or pins) translates
along its path without turning relative to the hub, so its own rotary inertia is a part
of the hub's (``own_inertia``, added to ``attach``) and the formulas above hold with
``r`` the effective length of the path.

A rigid-arm (compound) pendulum turns with its swing: its rotary inertia ``I`` about its
mass centre adds ``1/2 I (theta' + phi')^2``.  The kinetic energy is then the form
``1/2 [a theta'^2 + 2 b theta' phi' + d phi'^2]`` (plus the hub's) with ``a = m (R + r)^2
+ I``, ``b = m r (R + r) + I``, ``d = m r^2 + I``; with ``beta = theta + (d / b) phi`` the
cross term vanishes and, exactly,

    T = 1/2 (a - b^2/d) theta'^2 + 1/2 (b^2/d) beta'^2,   a - b^2/d = m I R^2 / d,
    V = 1/2 k (beta - theta)^2,   k = m R r Omega^2 b^2 / d^2,

an absorber ``J_a = b^2 / d`` on ``k`` with the order ``n = sqrt(m R r / (m r^2 + I))``,
and ``m I R^2 / d`` more on the hub (``pendulum_inertia``; ``I = 0`` gives the formulas
above).  Given ``order``, ``r`` is the larger root of ``n^2 m r^2 - m R r + n^2 I = 0``
(the one that tends to ``R / n^2`` as ``I -> 0``); no ``r`` reaches an order above
``(m R^2 / (4 I))^(1/4)``.

The parts: a station ``NAME.pendulum`` (``J_a`` of all pendulums) and a spring
``NAME[pendulum]`` from the hub to it with ``stiffness = 0`` at standstill,
``speed_stiffness = count m R (R + r)^2 / r`` (``k = speed_stiffness Omega_hub^2``, see
:attr:`torsion.model.parts.Shaft.speed_stiffness`) and the absorber's viscous ``damping``.
The hub's inertia given in the model excludes the pendulums (their ``J_a`` is the
pendulum station's).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import located
from .component_checks import _bad, _name, _number, _pre


@dataclass(frozen=True)
class PendulumAbsorber:
    """A centrifugal pendulum absorber tuned to an order (the ``[[pendulum_absorber]]``
    table).

    Parameters
    ----------
    name : str
        Its name: station ``NAME.pendulum``, spring ``NAME[pendulum]``.
    attach : str
        The hub station the pendulums hang from.
    mass : float
        Mass of one pendulum, kg (> 0).
    radius : float
        R, radius of the pivot (the centre of the pendulum's path) from the shaft axis,
        m (> 0).
    length : float, optional
        r, distance of the mass centre from the pivot (the path's radius), m (> 0);
        this or ``order``.
    order : float, optional
        The tuning order ``n = sqrt(R / r)`` (> 0), so ``r = R / n^2``; this or
        ``length``.
    damping : float, optional
        Viscous damping of the absorber coordinate relative to the hub (all pendulums
        together), N*m*s/rad (>= 0).
    count : int, optional
        Number of identical pendulums (>= 1): their masses add.
    own_inertia : float, optional
        Rotary inertia of one (bifilar) pendulum about its mass centre, kg*m^2 (>= 0):
        it turns with the hub, so it is added to ``attach``.
    pendulum_inertia : float, optional
        Rotary inertia of one rigid-arm (compound) pendulum about its mass centre,
        kg*m^2 (>= 0): it turns with the swing (the exact reduction above).
    source : str, optional
        A note prefixed to the parts' sources.

    Examples
    --------
    >>> p = PendulumAbsorber("P", "HUB", mass=0.5, radius=0.1, order=2.0)
    >>> round(p.path_length, 6), round(p.absorber_inertia, 6)
    (0.025, 0.007812)
    >>> round(p.speed_stiffness / p.absorber_inertia, 6)   # = n^2
    4.0
    """

    name: str
    attach: str
    mass: float
    radius: float
    length: float | None = None
    order: float | None = None
    damping: float = 0.0
    count: int = 1
    own_inertia: float = 0.0
    pendulum_inertia: float = 0.0
    source: str | None = None

    table = "pendulum_absorber"

    @located("pendulum_absorber")
    def __post_init__(self):
        _name(self.name, "pendulum_absorber")
        if not isinstance(self.attach, str) or not self.attach.strip() or \
                self.attach == "ground":
            raise _bad(f"must name the hub station the pendulums hang from, got "
                       f"{self.attach!r}", "attach")
        _number(self.mass, "mass", positive=True)
        _number(self.radius, "radius", positive=True)
        if (self.length is None) == (self.order is None):
            raise _bad("give exactly one of 'length' (r, the pendulum's length) and "
                       "'order' (the tuning order n = sqrt(radius / length))",
                       "order" if self.order is not None else "length")
        _number(self.length, "length", positive=True, optional=True)
        _number(self.order, "order", positive=True, optional=True)
        _number(self.damping, "damping")
        _number(self.own_inertia, "own_inertia")
        _number(self.pendulum_inertia, "pendulum_inertia")
        if self.order is not None and self.pendulum_inertia:
            top = (self.mass * self.radius**2 / (4 * self.pendulum_inertia)) ** 0.25
            if self.order > top:
                raise _bad(f"a pendulum of this mass, radius and pendulum_inertia reaches "
                           f"at most order {top:.6g} (n^2 = m R r / (m r^2 + I)), got "
                           f"{self.order:g}", "order")
        if isinstance(self.count, bool) or not isinstance(self.count, int) or \
                self.count < 1:
            raise _bad(f"must be a whole number >= 1, got {self.count!r}", "count")

    @property
    def path_length(self) -> float:
        """r, m: ``length``, or the ``r`` that gives ``order``."""
        if self.length is not None:
            return float(self.length)
        m, R, n2, i = self.mass, self.radius, float(self.order) ** 2, self.pendulum_inertia
        if not i:
            return float(R) / n2
        # n^2 m r^2 - m R r + n^2 I = 0, the larger root (-> R / n^2 as I -> 0), written
        # to avoid cancellation in the smaller one
        disc = math.sqrt(max(m * m * R * R - 4.0 * n2 * n2 * m * i, 0.0))
        return (m * R + disc) / (2.0 * n2 * m)

    def _abd(self) -> tuple[float, float, float]:
        m, R, r, i = self.mass, self.radius, self.path_length, self.pendulum_inertia
        return m * (R + r) ** 2 + i, m * r * (R + r) + i, m * r * r + i

    @property
    def swing_ratio(self) -> float:
        """kappa = b / d (``(R + r) / r`` for a point mass): the swing ``phi = kappa
        (theta_pendulum - theta_hub)``."""
        _, b, d = self._abd()
        return b / d

    @property
    def tuning_order(self) -> float:
        """n = sqrt(m R r / (m r^2 + I)) (``sqrt(R / r)`` for a point mass)."""
        if self.order is not None:
            return float(self.order)
        m, R, r = self.mass, self.radius, self.path_length
        return math.sqrt(m * R * r / (m * r * r + self.pendulum_inertia))

    @property
    def absorber_inertia(self) -> float:
        """J_a = count b^2 / d (= count m (R + r)^2 for a point mass), kg*m^2."""
        _, b, d = self._abd()
        return self.count * b * b / d

    @property
    def hub_inertia(self) -> float:
        """What the pendulums add to the hub, kg*m^2: ``count (own_inertia + m I R^2 /
        d)`` (0 for point masses)."""
        _, _, d = self._abd()
        i = self.pendulum_inertia
        return self.count * (self.own_inertia + self.mass * i * self.radius**2 / d)

    @property
    def speed_stiffness(self) -> float:
        """count m R r b^2 / d^2 (= count m R (R + r)^2 / r for a point mass),
        N*m*s^2/rad: ``k(Omega) = speed_stiffness Omega^2``."""
        _, b, d = self._abd()
        m, R, r = self.mass, self.radius, self.path_length
        return self.count * m * R * r * b * b / (d * d)

    def parts(self):
        """The pendulum station and its centrifugal spring to the hub.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia, Shaft
        from .topology import Expansion

        pre = _pre(self.source)
        n, r, ja, ks = self.tuning_order, self.path_length, self.absorber_inertia, \
            self.speed_stiffness
        many = f"{self.count} x " if self.count != 1 else ""
        if self.pendulum_inertia:
            st_txt = (f"J_a = {many}b^2/d, b = m r (R + r) + I, d = m r^2 + I (rigid arm, "
                      f"m = {self.mass:.6g}, R = {self.radius:.6g}, r = {r:.6g}, I = "
                      f"{self.pendulum_inertia:.6g})")
            k_txt = (f"k = {many}m R r b^2/d^2 Omega^2 = {ks:.6g} Omega^2 (order n = "
                     f"sqrt(m R r / d) = {n:.6g})")
        else:
            st_txt = (f"J_a = {many}m (R + r)^2 = {many}{self.mass:.6g} x "
                      f"({self.radius:.6g} + {r:.6g})^2")
            k_txt = (f"k = {many}m R (R + r)^2 Omega^2 / r = {ks:.6g} Omega^2 (order n = "
                     f"sqrt(R/r) = {n:.6g})")
        st = Inertia(f"{self.name}.pendulum", ja, source=f"{pre}pendulum absorber: {st_txt}")
        spring = Shaft(f"{self.name}[pendulum]", self.attach, st.name, 0.0,
                       float(self.damping), speed_stiffness=ks,
                       source=f"{pre}centrifugal: {k_txt}")
        lumps = ()
        if self.own_inertia or self.pendulum_inertia:
            lumps = ((self.attach, self.hub_inertia,
                      f"rotary inertia of the pendulums of {self.name!r} on the hub"),)
        return Expansion((st,), (spring,), lumps, after=self.attach,
                         refs=(("attach", self.attach),))
