"""Slipping friction clutch (``[[clutch]]``) and seed 004's broadband damper
(``[[broadband_damper]]``): components whose springs carry nonlinear laws.

A dry friction clutch transmits at most its capacity torque: while the torque it is
asked to carry stays below the capacity its plates stick, beyond it they slip with
the capacity (Coulomb) torque.  It is a :class:`~torsion.model.parts.Shaft` with
``friction_torque = capacity`` and no stiffness (a stuck friction element holds
exactly); the torsional spring of the clutch disc's damper, if given, is in *series*
with it, behind the friction facings (a disc station between the two), so an open
clutch transmits nothing.  In a transient scenario an event of kind ``"clutch"`` naming
the clutch's shaft ramps the engagement (the capacity) from 0 to 1 over its duration.

The broadband torsional vibration damper of seed 004, section 4, eqs. (2)-(3) (after
its reference [16]): a hub and up to three inertia rings; each ring is joined to the
hub or to an earlier ring by a spring with a cubic term and a damper with a cubic
term, ``M = k dphi + k3 dphi^3 + d dphi' + d3 dphi'^3``.  Ring 1 on the hub with
stiffness is the rubber damper; a viscous ring on the hub makes the *parallel*
broadband damper, a viscous ring on ring 1 the *serial* one.  Only the torsional
part is modelled (the 9-DOF flexural-torsional version is issue 14).  Seed 004's
eq. (3) lost its dots in extraction: the damping terms act on the relative *speed*
``dphi'``, and its second line holds for rings 2 and 3 (not "i = 1, 2").
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import located
from .component_checks import _bad, _name, _number, _pre


@dataclass(frozen=True)
class Clutch:
    """A slipping friction clutch (the ``[[clutch]]`` table).

    The friction shaft ``NAME`` (``friction_torque = capacity``, no stiffness) from
    ``from``; with a disc damper (``stiffness``) it ends at the disc station
    ``NAME.disc`` (inertia ``disc_inertia``) and the spring ``NAME[damper]`` joins the
    disc to ``to``; without one it ends at ``to``.  The frequency-domain analyses see
    the friction shaft as it is linearised at rest (no stiffness: the clutch open).

    Parameters
    ----------
    name : str
        The clutch shaft's name (scenario events of kind ``"clutch"`` name it).
    from_, to : str
        The stations it joins (engine side, gearbox side).
    capacity : float
        Torque capacity (slip torque) when fully engaged, N*m (> 0).
    stiffness : float, optional
        Torsional stiffness of the clutch disc's damper springs, N*m/rad, in series
        with the friction facings.
    disc_inertia : float, optional
        Inertia of the disc (facings side of the damper), kg*m^2 (> 0; required with
        ``stiffness``).
    damping : float, optional
        Viscous damping of the disc damper (with ``stiffness``) or, without it, a
        viscous drag in parallel with the friction, N*m*s/rad.
    source : str, optional
        A note prefixed to the parts' sources.
    """

    name: str
    from_: str
    to: str
    capacity: float
    stiffness: float | None = None
    disc_inertia: float | None = None
    damping: float = 0.0
    source: str | None = None

    table = "clutch"

    @located("clutch")
    def __post_init__(self):
        _name(self.name, "clutch")
        _number(self.capacity, "capacity", positive=True)
        _number(self.stiffness, "stiffness", positive=True, optional=True)
        _number(self.disc_inertia, "disc_inertia", positive=True, optional=True)
        _number(self.damping, "damping")
        if self.stiffness is not None and self.disc_inertia is None:
            raise _bad("needs 'disc_inertia': the disc damper's spring is in series with "
                       "the friction facings, on the disc", "stiffness")
        if self.stiffness is None and self.disc_inertia is not None:
            raise _bad("is only used with 'stiffness' (a disc damper)", "disc_inertia")

    def parts(self):
        """The clutch's friction shaft (and its disc and damper spring).

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia, Shaft
        from .topology import Expansion

        pre, name = _pre(self.source), self.name
        txt = f"friction clutch, capacity {self.capacity:.6g} N*m"
        refs = (("from", self.from_), ("to", self.to))
        if self.stiffness is None:
            shaft = Shaft(name, self.from_, self.to, 0.0, self.damping, source=pre + txt,
                          friction_torque=float(self.capacity))
            return Expansion(shafts=(shaft,), refs=refs)
        disc = Inertia(f"{name}.disc", self.disc_inertia,
                       source=pre + f"disc of clutch {name!r} (facings side of its damper)")
        fric = Shaft(name, self.from_, disc.name, 0.0, source=pre + txt,
                     friction_torque=float(self.capacity))
        spring = Shaft(f"{name}[damper]", disc.name, self.to, float(self.stiffness),
                       self.damping, source=pre + f"disc damper of clutch {name!r}, "
                       f"{self.stiffness:.6g} N*m/rad, in series with the facings")
        return Expansion((disc,), (fric, spring), after=self.from_, refs=refs)


@dataclass(frozen=True)
class DamperRing:
    """One inertia ring of a :class:`BroadbandDamper`.

    Parameters
    ----------
    inertia : float
        The ring's inertia, kg*m^2 (> 0).
    on : int, optional
        What the ring is joined to: 0 the hub (default), ``i`` ring ``i`` (1-based,
        an earlier ring).
    stiffness : float, optional
        Linear stiffness k, N*m/rad.
    cubic_stiffness : float, optional
        k3, N*m/rad^3.
    damping : float, optional
        Linear damping d, N*m*s/rad.
    cubic_damping : float, optional
        d3, N*m*s^3/rad^3.
    mass : float, optional
        The ring's mass, kg: moves laterally with the hub in the coupled
        flexural-torsional transients (seed 004 eq. 2; :mod:`torsion.rotor.coupled`).
    transverse_inertia : float, optional
        The ring's transverse (diametral) inertia, kg*m^2 (tilts with the hub).
    """

    inertia: float
    on: int = 0
    stiffness: float = 0.0
    cubic_stiffness: float = 0.0
    damping: float = 0.0
    cubic_damping: float = 0.0
    mass: float = 0.0
    transverse_inertia: float = 0.0


@dataclass(frozen=True)
class BroadbandDamper:
    """Seed 004's broadband torsional vibration damper (``[[broadband_damper]]``).

    Stations ``NAME`` (the hub; or the hub lumped onto ``attach``) and ``NAME.ring1``
    ... ``NAME.ring<n>``; shafts ``NAME[ring<i>]`` from the hub (or the ring it is
    joined to) to ring ``i``, carrying ``cubic_stiffness`` and ``cubic_damping``.

    Parameters
    ----------
    name : str
        Prefix of the generated parts.
    hub_inertia : float
        Hub inertia, kg*m^2 (>= 0; > 0 without ``attach``).
    rings : sequence of DamperRing
        One to three rings.
    attach : str, optional
        The station the hub is fixed to (its inertia is added there).
    source : str, optional
        A note prefixed to the parts' sources.

    Examples
    --------
    Seed 004, Table 2: the parallel broadband damper (rubber ring 1, viscous ring 2):

    >>> d = BroadbandDamper("TVD", 0.0017, [DamperRing(0.0034, stiffness=52.0,
    ...                     damping=0.025), DamperRing(0.0008, damping=0.1)])
    >>> [s.name for s in d.parts().shafts]
    ['TVD[ring1]', 'TVD[ring2]']
    """

    name: str
    hub_inertia: float
    rings: tuple
    attach: str | None = None
    source: str | None = None

    table = "broadband_damper"

    @located("broadband_damper")
    def __post_init__(self):
        _name(self.name, "broadband_damper")
        _number(self.hub_inertia, "hub_inertia", positive=self.attach is None)
        rings = self.rings
        if not isinstance(rings, list | tuple) or not 1 <= len(rings) <= 3:
            raise _bad("expected one to three rings", "rings")
        out = []
        for i, r in enumerate(rings):
            if isinstance(r, dict):
                r = DamperRing(**r)
            if not isinstance(r, DamperRing):
                raise _bad(f"ring {i + 1}: expected a DamperRing, got {r!r}", "rings")
            _number(r.inertia, "rings", positive=True)
            for key in ("stiffness", "cubic_stiffness", "damping", "cubic_damping", "mass",
                        "transverse_inertia"):
                v = getattr(r, key)
                if isinstance(v, bool) or not isinstance(v, int | float) or v < 0:
                    raise _bad(f"ring {i + 1}: '{key}' must be a number >= 0, got {v!r}",
                               "rings")
            if isinstance(r.on, bool) or not isinstance(r.on, int) or not 0 <= r.on <= i:
                raise _bad(f"must be 0 (the hub) or an earlier ring: at most {i}, got "
                           f"{r.on!r}", f"rings[{i}].on")
            if not (r.stiffness > 0 or r.damping > 0):
                raise _bad("needs a linear 'stiffness' or 'damping' (the linearised damper "
                           "must join the ring)", f"rings[{i}]")
            out.append(r)
        object.__setattr__(self, "rings", tuple(out))
        if self.attach is not None and (not isinstance(self.attach, str)
                                        or not self.attach.strip()):
            raise _bad(f"must be a station name, got {self.attach!r}", "attach")

    def parts(self):
        """The hub and ring stations and the ring shafts.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia, Shaft
        from .topology import Expansion

        name, pre, attach = self.name, _pre(self.source), self.attach
        hub = attach if attach is not None else name
        inertias, lumps = [], []
        if attach is None:
            inertias.append(Inertia(name, self.hub_inertia,
                                    source=pre + "broadband damper hub (seed 004)"))
        elif self.hub_inertia:
            lumps.append((attach, self.hub_inertia, f"hub of broadband damper {name!r}"))
        shafts = []
        for i, r in enumerate(self.rings, start=1):
            ring = f"{name}.ring{i}"
            carrier = hub if r.on == 0 else f"{name}.ring{r.on}"
            inertias.append(Inertia(ring, r.inertia, source=pre + f"broadband damper ring "
                                    f"{i} (seed 004 eq. 2)"))
            shafts.append(Shaft(
                f"{name}[ring{i}]", carrier, ring, float(r.stiffness), float(r.damping),
                source=pre + f"broadband damper ring {i} on "
                f"{'the hub' if r.on == 0 else f'ring {r.on}'}: M = {r.stiffness:.6g} dphi "
                f"+ {r.cubic_stiffness:.6g} dphi^3 + {r.damping:.6g} dphi' + "
                f"{r.cubic_damping:.6g} dphi'^3 (seed 004 eq. 3)",
                cubic_stiffness=float(r.cubic_stiffness),
                cubic_damping=float(r.cubic_damping)))
        return Expansion(tuple(inertias), tuple(shafts), tuple(lumps), after=attach,
                         refs=(("attach", attach),))
