"""Component calculators: crank throws, rigid bodies, motor rotors, viscous dampers, couplings.

Each function takes SI floats and returns SI floats together with a text saying where
the number came from, so that ``torsion mass-elastic`` can show it.  The formulas,
their sources and the checks against seed 002 are in ``docs/theory-geometry.md``.

References
----------
.. [KW] W. Ker Wilson, *Practical Solution of Torsional Vibration Problems*, vol. 1,
   3rd ed., Chapman & Hall 1956 (crankshaft stiffness: Carter's formula and Ker
   Wilson's own; equivalent inertia of a crank throw).
.. [BICERA] A. J. Nestorides (ed.), *A Handbook on Torsional Vibration*, B.I.C.E.R.A.,
   Cambridge University Press 1958.
.. [DH] J. P. Den Hartog, *Mechanical Vibrations*, 4th ed., McGraw-Hill 1956, section
   on the untuned viscous (Lanchester/Houdaille) damper: optimum damping.
.. [S002] Seed 002 (torsional vibration guidelines for reciprocating machinery):
   eqs. (1)-(7), Figure 2, Table 1; sections on couplings and motor models.
.. [API684] API RP 684, *Rotordynamic Tutorial*, 2nd ed. 2005, torsional section
   (one-third penetration of a shaft into a shrink-fitted hub; dynamic magnifier).

The calculators live in :mod:`torsion.model.calculators` and
:mod:`torsion.model.drive_formulas`, the component dataclasses in
:mod:`torsion.model.crank` and :mod:`torsion.model.drive_components`; all their names
stay importable from here.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelError, located  # noqa: F401  (located: re-exported)
from .calculators import (  # noqa: F401  (re-exported)
    Body,
    CrankThrow,
    Value,
    _pos,
    block_inertia,
    disc_inertia,
    hub_penetration,
    parallel_axis,
    ring_inertia,
    series,
    stub_to_first_throw,
    throw_inertia,
)
from .clutch import BroadbandDamper, Clutch, DamperRing  # noqa: F401  (re-exported)
from .component_checks import (  # noqa: F401  (re-exported)
    _bad,
    _each,
    _name,
    _number,
    _per_throw,
    _pre,
)
from .crank import (  # noqa: F401  (re-exported)
    Crank,
    Stub,
    _dense_bodies,
    bodies_inertia,
)
from .dmf import DualMassFlywheel
from .drive_components import (  # noqa: F401  (re-exported)
    Coupling,
    MotorRotor,
    ViscousDamper,
)
from .drive_formulas import (  # noqa: F401  (re-exported)
    coupling_damping,
    damper_equivalent_inertia,
    damper_optimum_damping,
    rotor_masses,
    tolerance_band,
)
from .pendulum import PendulumAbsorber

#: The component classes by their model-file table.
COMPONENTS = {"crank": Crank, "coupling": Coupling, "damper": ViscousDamper,
              "rotor": MotorRotor, "dmf": DualMassFlywheel, "clutch": Clutch,
              "broadband_damper": BroadbandDamper, "pendulum_absorber": PendulumAbsorber}


@dataclass(frozen=True)
class BodyInertia:
    """A station whose inertia is the sum of rigid bodies (``[[inertia]] geometry``).

    Put it among a Train's ``inertias``: the Train replaces it by the
    :class:`~torsion.model.parts.Inertia` it yields and keeps it for saving.

    Parameters
    ----------
    name : str
        The station's name.
    bodies : tuple of Body
        The bodies, summed (each with its density or mass).
    material : torsion.model.geometry.Material, optional
        The material named on the station (shown in the source text; its density is
        given to the bodies without one).
    damping : float, optional
        Absolute damping, N*m*s/rad.
    damping_law : torsion.model.damping.PropellerDamping, optional
        Speed-dependent absolute damping.
    source : str, optional
        A note put before the bodies' description.

    Examples
    --------
    >>> BodyInertia("F", (Body("disc", density=7800.0, diameter=0.5, length=0.1),)
    ...             ).parts().inertias[0].inertia  # doctest: +ELLIPSIS
    4.786...
    """

    name: str
    bodies: tuple
    material: object = None
    damping: float = 0.0
    damping_law: object = None
    source: str | None = None

    table = "inertia"

    @located("inertia")
    def __post_init__(self):
        _name(self.name, "inertia")
        if not self.bodies:
            raise _bad("expected a table or a non-empty list of tables", "geometry")
        object.__setattr__(self, "bodies", _dense_bodies(self.bodies, self.material,
                                                        "geometry", "inertia"))
        _number(self.damping, "damping")

    def parts(self):
        """The station.

        Returns
        -------
        torsion.model.topology.Expansion
        """
        from .parts import Inertia
        from .topology import Expansion

        total, texts = bodies_inertia(self.bodies)
        mat = self.material
        dens = f" ({mat.label}, rho={mat.density:g} kg/m^3)" if mat is not None else ""
        src = _pre(self.source) + "geometry" + dens + ": " + "; ".join(texts)
        return Expansion(inertias=(Inertia(self.name, total, self.damping, source=src,
                                           damping_law=self.damping_law),))
