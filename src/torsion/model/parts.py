"""The parts of a shaft train: inertias, shafts and gears.

All values are SI floats: kg*m^2, N*m/rad, N*m*s/rad, m.  Parts are frozen
dataclasses with names; connections name the parts they join.  ``GROUND`` as an end
of a shaft means a fixed (built-in) end.

Sign convention: each station's angle is positive in its own sense of rotation, so a
gear mesh does not flip signs; the twist of a shaft is ``theta(from) - theta(to)``
and its torque is ``stiffness * twist`` (positive when the ``from`` end leads).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ModelError

GROUND = "ground"
"""The name that stands for a fixed end in ``Shaft.from_`` / ``Shaft.to``."""


@dataclass(frozen=True)
class Inertia:
    """A rigid disc (station) of the train.

    Parameters
    ----------
    name : str
        Unique name; it labels the station in every result.
    inertia : float
        Mass moment of inertia about the shaft axis, kg*m^2 (>= 0; zero is allowed
        where the station can be eliminated, e.g. a flange between two springs).
    damping : float, optional
        Absolute (to-ground) viscous damping, N*m*s/rad (>= 0).
    source : str, optional
        Where the number came from (shown by ``torsion mass-elastic``).
    damping_law : torsion.assembly.damping.PropellerDamping, optional
        Speed-dependent absolute damping (used by the forced response only).
    """

    name: str
    inertia: float
    damping: float = 0.0
    source: str = "given"
    damping_law: Any = None


@dataclass(frozen=True)
class Shaft:
    """A torsional spring (with optional relative damping) between two stations.

    Parameters
    ----------
    name : str
        Unique name among connections.
    from_ : str
        Inertia name at the ``from`` end, or ``"ground"``.
    to : str
        Inertia name at the ``to`` end, or ``"ground"``.
    stiffness : float
        Torsional stiffness, N*m/rad (>= 0; zero only for a pure damper element).
    damping : float, optional
        Relative viscous damping, N*m*s/rad (>= 0).
    diameter : float, optional
        Outer diameter of the critical section for shear stress, m.
    inner_diameter : float, optional
        Bore of the critical section, m (0 for solid).
    scf : float, optional
        Stress-concentration factor applied to the nominal shear stress (>= 1).
    source : str, optional
        Where the stiffness came from.
    damping_law : torsion.assembly.damping.DampingLaw, optional
        Relative damping given as psi, dynamic magnifier or loss factor (see
        :mod:`torsion.assembly.damping`).  With a fixed reference frequency its constant
        coefficient ``eta k / w_ref`` is put in ``damping`` (whatever ``damping`` was
        given, so that an edited stiffness keeps the law); at the excitation frequency
        ``damping`` is 0 and the forced response evaluates the law at each frequency.
    dynamic_table : torsion.assembly.damping.DynamicTable or MaxwellElement, optional
        Frequency-dependent stiffness and/or damping (used by the forced response;
        ``stiffness`` stays the nominal value used by the modal analysis): a table
        over frequency, or a Maxwell element (spring and dashpot in series) in
        parallel with the shaft.
    friction_torque : float, optional
        Coulomb friction capacity in parallel with the spring, N*m (>= 0; time domain
        only): the element sticks (holds its twist exactly) while the torque needed is
        within the capacity and slips with ``friction_torque`` against the relative
        motion otherwise.
    cubic_stiffness : float, optional
        ``k3`` of ``T = k x + k3 x**3``, N*m/rad^3 (time domain only).
    cubic_damping : float, optional
        ``c3`` of ``T += c3 v**3``, N*m*s^3/rad^3 (>= 0; time domain only).
    characteristic : torsion.model.nonlinear.Characteristic, optional
        A piecewise-linear torque-twist curve that replaces ``stiffness * twist`` in the
        time domain; ``stiffness`` is then its slope at zero twist (the linearisation
        the frequency-domain analyses use).
    speed_stiffness : float, optional
        A stiffness that grows with the square of the running speed, N*m*s^2/rad:
        ``k(Omega) = stiffness + speed_stiffness * Omega**2`` with ``Omega`` the angular
        speed (rad/s) of the ``from`` station -- the centrifugal restoring stiffness of
        a pendulum absorber (:class:`torsion.model.pendulum.PendulumAbsorber`).  The
        analyses that run at a speed evaluate it there
        (:mod:`torsion.assembly.speed`); ``stiffness`` is the value at standstill.
    """

    name: str
    from_: str
    to: str
    stiffness: float
    damping: float = 0.0
    diameter: float | None = None
    inner_diameter: float = 0.0
    scf: float = 1.0
    source: str = "given"
    damping_law: Any = None
    dynamic_table: Any = None
    friction_torque: float = 0.0
    cubic_stiffness: float = 0.0
    cubic_damping: float = 0.0
    characteristic: Any = None
    speed_stiffness: float = 0.0

    def __post_init__(self):
        if self.diameter is not None and not self.inner_diameter < self.diameter:
            msg = "must be smaller than 'diameter'"
            exc = ModelError(f"shaft {self.name!r}: inner_diameter: {msg}")
            exc.key, exc.bare = "inner_diameter", msg
            raise exc
        if (self.friction_torque or self.cubic_stiffness or self.cubic_damping
                or self.characteristic is not None):
            from .nonlinear import check_shaft_laws

            check_shaft_laws(self.name, self.stiffness, self.friction_torque,
                             self.cubic_stiffness, self.cubic_damping, self.characteristic)
            if self.characteristic is not None:
                object.__setattr__(self, "stiffness", self.characteristic.slope_at_zero)
        law = self.damping_law
        if law is not None and getattr(law, "frequency", None) is not None:
            # A ratio law at a fixed reference frequency is a constant coefficient:
            # eta * k(w_ref) / w_ref, with k from the dynamic table if it has one.
            k = self.stiffness
            tab = self.dynamic_table
            if getattr(tab, "frequency", None) is not None and getattr(
                    tab, "stiffness", None) is not None:
                k = float(tab.dynamic([law.frequency], k, self.name)[0][0])
            object.__setattr__(self, "damping", law.coefficient(k))

    @property
    def polar_modulus(self) -> float | None:
        """Torsional section modulus ``Zp = pi (D^4 - d^4) / (16 D)``, m^3, if known."""
        if self.diameter is None:
            return None
        d, di = self.diameter, self.inner_diameter
        return math.pi * (d**4 - di**4) / (16.0 * d)


@dataclass(frozen=True)
class Gear:
    """A gear mesh between two stations on different shafts.

    Parameters
    ----------
    name : str
        Unique name among connections.
    from_ : str
        Inertia (gear) on the faster side.
    to : str
        Inertia (gear) on the slower side.
    ratio : float
        Speed ratio ``speed(from) / speed(to)`` (> 0).  A step-up is < 1.
    mesh_stiffness : float, optional
        Mesh stiffness referred to the ``from`` shaft, N*m/rad.  ``None`` (default)
        makes the mesh rigid: a constraint ``theta(to) = theta(from) / ratio``.
        A linear mesh stiffness k (N/m) on the line of action with base radius r of
        the ``from`` gear is ``k * r**2``.
    mesh_damping : float, optional
        Mesh damping referred to the ``from`` shaft, N*m*s/rad (with backlash it acts
        only in contact).
    source : str, optional
        Where the data came from.
    backlash : float, optional
        Total circumferential play at the ``from`` gear, rad (>= 0; needs
        ``mesh_stiffness``): no torque while ``|twist| <= backlash / 2`` (time domain;
        the frequency-domain analyses take the mesh in contact).
    """

    name: str
    from_: str
    to: str
    ratio: float
    mesh_stiffness: float | None = None
    mesh_damping: float = 0.0
    source: str = "given"
    backlash: float = 0.0

    def __post_init__(self):
        b = self.backlash
        if b:
            msg = None
            if not (isinstance(b, int | float) and np.isfinite(b) and b >= 0):
                msg = f"must be a non-negative angle, got {b!r}"
            elif self.mesh_stiffness is None:
                msg = ("needs 'mesh_stiffness' (a rigid mesh has no play): give the mesh "
                       "stiffness referred to the 'from' shaft")
            if msg is not None:
                exc = ModelError(f"gear {self.name!r}: backlash: {msg}")
                exc.key, exc.bare = "backlash", msg
                raise exc

    @classmethod
    def from_linear_mesh(cls, *args, mesh_stiffness_linear: float | None = None,
                         base_radius: float | None = None, **kw) -> Gear:
        """A gear whose mesh stiffness is given on the line of action.

        Parameters
        ----------
        *args, **kw
            As for :class:`Gear`.
        mesh_stiffness_linear : float, optional
            Mesh stiffness on the line of action, N/m (instead of ``mesh_stiffness``):
            ``mesh_stiffness = mesh_stiffness_linear * base_radius**2``.
        base_radius : float, optional
            Base radius of the ``from`` gear, m (needed with it).
        """
        kl, rb = mesh_stiffness_linear, base_radius
        if kl is None or rb is None or "mesh_stiffness" in kw:
            if kl is None and rb is None:
                return cls(*args, **kw)
            key, msg = (("base_radius", "is only used with 'mesh_stiffness_linear'")
                        if kl is None else ("mesh_stiffness_linear", "give 'mesh_stiffness'"
                                            " or 'mesh_stiffness_linear', not both")
                        if rb is not None else ("base_radius", "is needed with "
                                                "'mesh_stiffness_linear'"))
            exc = ModelError(f"gear: {key}: {msg}")
            exc.key, exc.bare = key, msg
            raise exc
        kw["source"] = (f"{kw.get('source', 'given')}; mesh {kl:g} N/m x base radius "
                        f"{rb:g} m squared")
        return cls(*args, **kw, mesh_stiffness=kl * rb**2)

    @property
    def rigid(self) -> bool:
        """True if the mesh is a rigid constraint."""
        return self.mesh_stiffness is None


Connection = Shaft | Gear
