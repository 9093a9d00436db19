"""Dual-mass flywheel (``[[dmf]]``): primary and secondary masses joined by arc springs.

A dual-mass flywheel splits the flywheel into a primary mass on the crank and a
secondary mass carrying the clutch, joined by long arc springs in stages of rising
stiffness, with friction (hysteresis) in the spring channel and an end stop (Reik,
Fidlin and Seebacher, "Gute Schwingungen - schlechte Schwingungen", LuK Kolloquium
1998; Schaper, Sawodny, Mahl and Blessing, "Modeling and torque estimation of an
automotive dual mass flywheel", ACC 2009; seed 001, section 3.2, eqs. (11) and (15)).

The torsional law of the springs is a symmetric piecewise-linear characteristic: stage
``i`` has stiffness ``k_i`` up to the twist ``a_i`` at which it ends, so the torque at
the end of stage ``i`` is ``T_i = sum_j k_j (a_j - a_(j-1))`` (``a_0 = 0``); beyond
``stop_angle`` the springs are blocked and the steep ``stop_stiffness`` acts.  The
friction torque of the arc springs on their channel is a Coulomb element in parallel
(:class:`~torsion.model.parts.Shaft` ``friction_torque``).  The frequency-domain
analyses (modes, Campbell, forced response) see the slope at zero twist, ``k_1``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from ..errors import located
from .component_checks import _bad, _name, _number, _pre


class Stage(NamedTuple):
    """One arc-spring stage: its stiffness (N*m/rad) and the twist (rad) where it ends."""

    stiffness: float
    angle: float


@dataclass(frozen=True)
class DualMassFlywheel:
    """A dual-mass flywheel (the ``[[dmf]]`` table).

    Stations: ``NAME.primary`` (or the primary inertia lumped onto ``at``) and
    ``NAME.secondary``; spring ``NAME[springs]`` from the primary to the secondary.
    Connect your own shafts to them (the crank flange to ``NAME.primary`` unless
    ``at`` is given, the gearbox input to ``NAME.secondary``).

    Parameters
    ----------
    name : str
        Prefix of the generated parts.
    primary_inertia : float
        Primary mass (crank side, with the starter ring gear), kg*m^2 (> 0).
    secondary_inertia : float
        Secondary mass (clutch side), kg*m^2 (> 0).
    stages : sequence of (float, float)
        ``(stiffness, angle)`` per arc-spring stage, N*m/rad and rad: the stiffness of
        the stage and the twist at which it ends (angles strictly increasing).
    stop_angle : float, optional
        Twist at which the springs block, rad (default: the end of the last stage; a
        larger value lets the last stage run on to it).
    stop_stiffness : float, optional
        Stiffness beyond the stop, N*m/rad (default: no stop, the last stage runs on).
    friction_torque : float, optional
        Coulomb (hysteresis) torque of the springs in their channel, N*m.
    damping : float, optional
        Viscous damping in parallel, N*m*s/rad.
    at : str, optional
        The crank-side station the primary is bolted to: its inertia is added there
        and the springs run from it (no ``NAME.primary`` station).
    source : str, optional
        A note prefixed to the parts' sources.

    Examples
    --------
    >>> d = DualMassFlywheel("DMF", 0.08, 0.05, [(400.0, 0.5), (1200.0, 1.0)])
    >>> d.characteristic().torque[-3:]
    (0.0, 200.0, 800.0)
    """

    name: str
    primary_inertia: float
    secondary_inertia: float
    stages: tuple
    stop_angle: float | None = None
    stop_stiffness: float | None = None
    friction_torque: float = 0.0
    damping: float = 0.0
    at: str | None = None
    source: str | None = None

    table = "dmf"

    @located("dmf")
    def __post_init__(self):
        _name(self.name, "dmf")
        _number(self.primary_inertia, "primary_inertia", positive=True)
        _number(self.secondary_inertia, "secondary_inertia", positive=True)
        stages = self.stages
        if not isinstance(stages, list | tuple) or not stages:
            raise _bad("expected a non-empty list of {stiffness, angle}", "stages")
        out = []
        last = 0.0
        for i, st in enumerate(stages):
            if not isinstance(st, list | tuple) or len(st) != 2:
                raise _bad(f"stage {i + 1}: expected (stiffness, angle), got {st!r}",
                           "stages")
            k, a = st
            _number(k, "stages", positive=True)
            _number(a, "stages", positive=True)
            if not a > last:
                raise _bad(f"stage {i + 1}: the angles at which the stages end must "
                           f"increase, got {a:g} rad after {last:g} rad", "stages")
            last = a
            out.append(Stage(float(k), float(a)))
        object.__setattr__(self, "stages", tuple(out))
        _number(self.stop_angle, "stop_angle", positive=True, optional=True)
        if self.stop_angle is not None and self.stop_angle < last:
            raise _bad(f"must not be smaller than the end of the last stage ({last:g} rad), "
                       f"got {self.stop_angle:g} rad", "stop_angle")
        _number(self.stop_stiffness, "stop_stiffness", positive=True, optional=True)
        _number(self.friction_torque, "friction_torque")
        _number(self.damping, "damping")
        if self.at is not None and (not isinstance(self.at, str) or not self.at.strip()):
            raise _bad(f"must be a station name, got {self.at!r}", "at")

    @property
    def end_angle(self) -> float:
        """Twist at which the springs block (``stop_angle`` or the last stage's end), rad."""
        return self.stop_angle if self.stop_angle is not None else self.stages[-1][1]

    def characteristic(self):
        """The springs' torque against twist (symmetric, stages then the stop).

        Returns
        -------
        torsion.model.nonlinear.Characteristic
            Points at zero, at each stage end, at the stop and (with a stop stiffness)
            one stop-length further on the stop's slope; mirrored for negative twist.
        """
        from .nonlinear import Characteristic

        twist, torque = [0.0], [0.0]
        prev_a, t = 0.0, 0.0
        for k, a in self.stages:
            t += k * (a - prev_a)
            twist.append(a)
            torque.append(t)
            prev_a = a
        end = self.end_angle
        if end > prev_a:
            t += self.stages[-1][0] * (end - prev_a)
            twist.append(end)
            torque.append(t)
        if self.stop_stiffness is not None:
            twist.append(2.0 * end)
            torque.append(t + self.stop_stiffness * end)
        neg_x = [-x for x in reversed(twist[1:])]
        neg_t = [-x for x in reversed(torque[1:])]
        return Characteristic(tuple(neg_x + twist), tuple(neg_t + torque))

    def rigid(self):
        """The single-mass flywheel (SMF) equivalent: one station ``NAME``.

        Returns
        -------
        torsion.model.parts.Inertia
            Inertia ``primary_inertia + secondary_inertia``.
        """
        from .parts import Inertia

        j = self.primary_inertia + self.secondary_inertia
        return Inertia(self.name, j, source=_pre(self.source) + (
            f"single-mass equivalent of dual-mass flywheel {self.name!r}: "
            f"{self.primary_inertia:.6g} + {self.secondary_inertia:.6g} kg*m^2"))

    def parts(self):
        """The primary and secondary stations and the arc-spring shaft.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia, Shaft
        from .topology import Expansion

        name, pre, at = self.name, _pre(self.source), self.at
        sec = Inertia(f"{name}.secondary", self.secondary_inertia,
                      source=pre + "dual-mass flywheel secondary (clutch side)")
        stages = ", ".join(f"{k:.6g} N*m/rad to {a:.6g} rad" for k, a in self.stages)
        stop = ("" if self.stop_stiffness is None else
                f"; stop at {self.end_angle:.6g} rad, {self.stop_stiffness:.6g} N*m/rad")
        fric = (f"; friction {self.friction_torque:.6g} N*m" if self.friction_torque
                else "")
        txt = (f"dual-mass flywheel arc springs: stages {stages}{stop}{fric} (modal "
               f"analyses: first-stage slope {self.stages[0][0]:.6g} N*m/rad)")
        if at is None:
            prim = Inertia(f"{name}.primary", self.primary_inertia,
                           source=pre + "dual-mass flywheel primary (crank side)")
            inertias, lumps, start = (prim, sec), (), prim.name
        else:
            inertias, start = (sec,), at
            lumps = ((at, self.primary_inertia, f"primary of dual-mass flywheel {name!r}"),)
        springs = Shaft(f"{name}[springs]", start, sec.name, self.stages[0][0],
                        self.damping, source=pre + txt,
                        friction_torque=float(self.friction_torque),
                        characteristic=self.characteristic())
        return Expansion(inertias, (springs,), lumps, after=at, refs=(("at", at),))
