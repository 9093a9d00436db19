"""Component calculators: viscous dampers, couplings, tolerance bands, motor-rotor masses.

Moved from :mod:`torsion.model.components`, which re-exports them.  The formulas and
checks against seed 002 are in ``docs/theory-geometry.md``.

The literature cited ([KW] Ker Wilson, [BICERA], [DH] Den Hartog, [S002] seed 002,
[API684]) is listed once, in :mod:`torsion.model.components`.
"""

from __future__ import annotations

import math

from ..errors import ModelError
from .calculators import (
    Value,
    _pos,
)


# ================================================================== viscous damper
def damper_optimum_damping(ring_inertia: float, omega: float) -> float:
    """Den Hartog's optimum for an untuned viscous damper: ``c_opt = I_d w``, N*m*s/rad.

    [DH]; seed 002 eq. (5) as corrected in ERRATA (``c_opt = I_d * w``).

    Parameters
    ----------
    ring_inertia : float
        Inertia of the seismic ring (flywheel) I_d, kg*m^2.
    omega : float
        The frequency the damper is tuned for, rad/s.

    Returns
    -------
    float
    """
    _pos("ring inertia", ring_inertia)
    _pos("frequency", omega)
    return ring_inertia * omega


def damper_equivalent_inertia(housing_inertia: float, ring_inertia: float,
                              damping: float, omega: float) -> float:
    """Lumped inertia of a viscous damper at frequency ``w``, kg*m^2.

    ``I_eqv = I_d / (1 + (I_d w / c)^2) + I_h``; with ``c = c_opt = I_d w`` this is
    ``I_d / 2 + I_h`` (seed 002 eqs. (6), (7) as corrected in ERRATA).  It is the real
    part of the dynamic inertia ``I_h + I_d c / (c + j w I_d)`` of the ring driven
    through the fluid (the imaginary part is the damping).

    Parameters
    ----------
    housing_inertia, ring_inertia : float
        I_h and I_d, kg*m^2.
    damping : float
        Fluid damping c, N*m*s/rad.
    omega : float
        Frequency, rad/s.

    Returns
    -------
    float
        kg*m^2.
    """
    _pos("ring inertia", ring_inertia)
    _pos("housing inertia", housing_inertia, zero_ok=True)
    _pos("damping", damping)
    _pos("frequency", omega)
    return ring_inertia / (1.0 + (ring_inertia * omega / damping) ** 2) + housing_inertia


# ======================================================================= couplings
def coupling_damping(stiffness: float, *, relative_damping: float | None = None,
                     dynamic_magnifier: float | None = None,
                     omega: float | None = None) -> Value:
    """Viscous damping coefficient of a coupling from catalogue data, N*m*s/rad.

    Catalogues give the damping as the relative damping ``psi`` (damping energy per
    cycle over the elastic energy at peak, DIN 740-2 / Vulkan / Geislinger use) or as
    the dynamic magnifier ``M``.  For a Kelvin-Voigt element ``k + j w c`` the loss
    factor is ``eta = w c / k``, and ``psi = 2 pi eta``, ``M = 1 / eta``, so
    ``psi = 2 pi / M`` and ``c = k / (M w) = psi k / (2 pi w)``, exact at the stated
    frequency ``w`` (hysteretic damping is frequency-independent, a viscous model only
    matches it at one frequency: choose the resonance of interest).

    Parameters
    ----------
    stiffness : float
        Dynamic torsional stiffness, N*m/rad.
    relative_damping : float, optional
        psi (dimensionless).
    dynamic_magnifier : float, optional
        M (dimensionless, > 0).
    omega : float
        The frequency the equivalence holds at, rad/s.

    Returns
    -------
    Value
    """
    if (relative_damping is None) == (dynamic_magnifier is None):
        raise ModelError("give exactly one of relative_damping (psi) and "
                         "dynamic_magnifier (M)")
    if omega is None:
        raise ModelError("a coupling's psi or M needs the frequency it applies at")
    _pos("frequency", omega)
    if dynamic_magnifier is not None:
        _pos("dynamic_magnifier", dynamic_magnifier)
        c = stiffness / (dynamic_magnifier * omega)
        psi = 2 * math.pi / dynamic_magnifier
        return Value(c, f"dynamic magnifier M={dynamic_magnifier:g}: c = k/(M w) at "
                        f"w={omega:.6g} rad/s (psi = 2 pi/M = {psi:.4g})")
    _pos("relative_damping", relative_damping)
    c = relative_damping * stiffness / (2.0 * math.pi * omega)
    return Value(c, f"relative damping psi={relative_damping:g}: c = psi k/(2 pi w) at "
                    f"w={omega:.6g} rad/s (M = 2 pi/psi = {2 * math.pi / relative_damping:.4g})")


def tolerance_band(nominal: float, minus: float, plus: float, use: str = "nominal") -> Value:
    """A catalogue stiffness with its tolerance band, N*m/rad.

    Parameters
    ----------
    nominal : float
        Catalogue stiffness, N*m/rad.
    minus, plus : float
        Tolerance below and above, percent (e.g. 15 and 15; seed 002 warns of up to
        35 % for rubber couplings).
    use : {"nominal", "min", "max"}
        Which end of the band the model uses (min/max studies).

    Returns
    -------
    Value
    """
    _pos("stiffness", nominal)
    if minus < 0 or plus < 0 or minus >= 100:
        raise ModelError("tolerance must be given as non-negative percentages (minus < 100)")
    lo, hi = nominal * (1 - minus / 100.0), nominal * (1 + plus / 100.0)
    k = {"nominal": nominal, "min": lo, "max": hi}.get(use)
    if k is None:
        raise ModelError(f"'use' must be 'nominal', 'min' or 'max', got {use!r}")
    return Value(k, f"coupling catalogue {nominal:.6g} N*m/rad -{minus:g}/+{plus:g} % "
                    f"(band {lo:.6g}..{hi:.6g}), using {use}")


# ===================================================================== motor rotor
def rotor_masses(inertia: float, masses: int, core_length: float, shaft_stiffness_per_length:
                 float, stiffening: float = 1.0) -> tuple[list[float], list[float]]:
    """Split a motor/generator core into ``masses`` equal slices with springs between.

    The core inertia is shared equally among ``masses`` stations at the centres of
    equal slices of the core; the springs between neighbouring slice centres have
    length ``core_length / masses`` and the base-shaft stiffness multiplied by the
    stiffening factor (webbed or spider cores: typically 1.1 to 1.4 over the base
    shaft, seed 002 section 5.1; keyed laminations about 1).

    Parameters
    ----------
    inertia : float
        Total core inertia, kg*m^2.
    masses : int
        Number of masses (>= 1).
    core_length : float
        m.
    shaft_stiffness_per_length : float
        ``G Jp`` of the base shaft, N*m^2/rad.
    stiffening : float, optional
        Factor (>= 1 usually) on the base-shaft stiffness within the core; an
        equivalent diameter D_eq gives ``(D_eq/D)^4``.

    Returns
    -------
    inertias : list of float
        kg*m^2 per mass.
    springs : list of float
        N*m/rad between consecutive masses.
    """
    if masses < 1:
        raise ModelError(f"'masses' must be at least 1, got {masses}")
    _pos("inertia", inertia)
    _pos("core_length", core_length)
    _pos("stiffening", stiffening)
    pitch = core_length / masses
    k = stiffening * shaft_stiffness_per_length / pitch
    return [inertia / masses] * masses, [k] * (masses - 1)
