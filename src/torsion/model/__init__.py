"""Model layer: parts, components and the Train."""

from .clutch import BroadbandDamper, Clutch, DamperRing
from .components import (
    Body,
    BodyInertia,
    Coupling,
    Crank,
    MotorRotor,
    Stub,
    ViscousDamper,
)
from .dmf import DualMassFlywheel
from .geometry import GeometricShaft, Material, Piece, ShaftGeometry, material
from .model import FORMAT_VERSION, Model
from .parts import GROUND, Gear, Inertia, Shaft
from .pendulum import PendulumAbsorber
from .train import Train

__all__ = ["FORMAT_VERSION", "GROUND", "Body", "BodyInertia", "Coupling", "Crank", "Gear",
           "GeometricShaft", "Inertia", "Material", "Model", "MotorRotor", "Piece", "Shaft",
           "ShaftGeometry", "Stub", "Train", "ViscousDamper", "material",
           # components with nonlinear laws (issue 11)
           "BroadbandDamper", "Clutch", "DamperRing", "DualMassFlywheel",
           "PendulumAbsorber"]
