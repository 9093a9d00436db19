r"""Shaft fatigue: shear endurance limit from the ultimate tensile strength, derated for
the mean stress with a Goodman line.

Method (seed 002 section 6.2 names it: "Shigley [24] and ASME [25] ... convert the
ultimate tensile strength (UTS) to an endurance limit and include fatigue factors such as
surface, size, and reliability.  Mean stress is subsequently considered using a Goodman
diagram"), with the numbers of Shigley's *Mechanical Engineering Design* (Budynas &
Nisbett, 9th ed., section 6-7 to 6-9):

* rotating-beam endurance limit of steel ``Se' = 0.5 UTS`` (UTS <= 1400 MPa), else
  700 MPa (Shigley eq. 6-8);
* shear endurance by the distortion-energy relation ``tau_e' = 0.577 Se'``
  (0.577 = 1/sqrt(3); Shigley's load factor for torsion, eq. 6-26, is k_c = 0.59 --
  the von Mises value used here is 2 % lower, i.e. conservative);
* Marin factors ``tau_e = k_a k_b k_e k_d tau_e'``: surface
  ``k_a = a UTS[MPa]^b`` (Shigley eq. 6-19, Table 6-2: ground a = 1.58, b = -0.085; machined or
  cold-drawn 4.51, -0.265; hot-rolled 57.7, -0.718; as-forged 272, -0.995); size
  ``k_b = 1.24 d^-0.107`` for 2.79 <= d <= 51 mm, ``1.51 d^-0.157`` for
  51 < d <= 254 mm (Shigley eq. 6-20), taken as 0.6 above 254 mm (Shigley's note
  that k_b lies between 0.6 and 0.75 for large sections in bending and torsion; the
  low end is used); reliability ``k_e = 1 - 0.08 z_a`` (Shigley Table 6-5:
  0.814 at 99 %);
* Goodman line in shear: the allowed alternating stress at mean stress ``tau_m`` is
  ``tau_a = tau_e (1 - |tau_m| / tau_u) / SF`` (Shigley eq. 6-46 in shear) with the
  ultimate shear strength ``tau_u = 0.67 UTS`` (Shigley eq. 6-54, Ssu = 0.67 Sut) and
  a safety factor SF (1 in seed 002's Figure 10).

Cross-check against the seed: with typical factors (machined, 100 mm, 99 % reliability)
and 3,000 psi mean stress this gives about 12-13 % of UTS (0-peak), as seed 002 section
6.2 says ("roughly 12% (0-pk) of the UTS"); see tests/verification.

The alternating stress compared is the synthesised (combined) amplitude *including* the
stress-concentration factor -- seed 002: "the combined intensified shaft shear stress
(total stress amplitude including any stress concentration factor)".  The mean stress is
the nominal mean torque divided by the section modulus (seed 002 Figure 10 notes: mean
stress = 320984 HP / (d^3 RPM), no SCF).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import AnalysisError
from ._common import bad_limit, index_of, rpm_window, window_extra
from .base import speed_mask, verdict_from_curve
from .stress import stress_arrays

#: Shigley Table 6-2, surface factor k_a = a * UTS[MPa]**b.
SURFACE_FINISH = {
    "ground": (1.58, -0.085),
    "machined": (4.51, -0.265),
    "cold-drawn": (4.51, -0.265),
    "hot-rolled": (57.7, -0.718),
    "forged": (272.0, -0.995),
}

SHEAR_ULTIMATE_RATIO = 0.67
"""Ultimate shear strength / UTS for steel (Shigley eq. 6-54)."""


def rotating_beam_endurance(uts: float) -> float:
    """Shigley's ``Se' = 0.5 UTS`` for UTS <= 1400 MPa, else 700 MPa; Pa in, Pa out.

    Parameters
    ----------
    uts : float
        Ultimate tensile strength, Pa.

    Returns
    -------
    float
        Rotating-beam endurance limit, Pa.
    """
    return min(0.5 * uts, 700e6)


def surface_factor(uts: float, finish: str) -> float:
    """Marin surface factor ``k_a = a UTS^b`` (Shigley Table 6-2; UTS in MPa).

    Parameters
    ----------
    uts : float
        Ultimate tensile strength, Pa.
    finish : str
        One of :data:`SURFACE_FINISH`.

    Returns
    -------
    float
        k_a (capped at 1).
    """
    a, b = SURFACE_FINISH[finish]
    return min(1.0, a * (uts / 1e6) ** b)


def size_factor(diameter: float) -> float:
    """Marin size factor in torsion (Shigley eq. 6-20), diameter in m.

    Parameters
    ----------
    diameter : float
        Shaft diameter, m.

    Returns
    -------
    float
        1 below 2.79 mm; ``1.24 d^-0.107`` to 51 mm; ``1.51 d^-0.157`` to 254 mm;
        0.6 above (d in mm).
    """
    d = diameter * 1e3
    if d < 2.79:
        return 1.0
    if d <= 51.0:
        return 1.24 * d ** -0.107
    if d <= 254.0:
        return 1.51 * d ** -0.157
    return 0.6


def reliability_factor(reliability: float) -> float:
    """Marin reliability factor ``k_e = 1 - 0.08 z`` (Shigley Table 6-5).

    Parameters
    ----------
    reliability : float
        Probability of survival, 0.5 <= R < 1 (e.g. 0.99).

    Returns
    -------
    float
        k_e (0.814 at 0.99).
    """
    # The standard library's normal quantile: importing scipy.stats for one ppf costs
    # about 0.4 s of start-up on every command.
    from statistics import NormalDist

    return 1.0 - 0.08 * NormalDist().inv_cdf(reliability)


def shear_endurance(uts: float, ka: float = 1.0, kb: float = 1.0, ke: float = 1.0,
                    kd: float = 1.0) -> float:
    """Corrected shear endurance limit ``tau_e = ka kb ke kd 0.577 Se'(UTS)``, Pa.

    Parameters
    ----------
    uts : float
        Ultimate tensile strength, Pa.
    ka, kb, ke, kd : float, optional
        Surface, size, reliability and miscellaneous factors.

    Returns
    -------
    float
        Fully reversed shear endurance limit, Pa (0-peak).
    """
    return ka * kb * ke * kd * 0.577 * rotating_beam_endurance(uts)


def goodman_allowable(tau_e: float, tau_m, tau_u: float, safety_factor: float = 1.0):
    """Allowed alternating shear stress on the Goodman line, Pa.

    Parameters
    ----------
    tau_e : float
        Shear endurance limit (fully reversed), Pa.
    tau_m : float or array_like
        Mean shear stress, Pa (its magnitude is used).
    tau_u : float
        Ultimate shear strength, Pa.
    safety_factor : float, optional
        Divides the allowable (default 1).

    Returns
    -------
    float or numpy.ndarray
        ``tau_e (1 - |tau_m| / tau_u) / SF``, not below 0.
    """
    tm = np.abs(np.asarray(tau_m, dtype=float))
    return np.maximum(tau_e * (1.0 - tm / tau_u), 0.0) / safety_factor


@dataclass(frozen=True)
class GoodmanLimit:
    """Shaft endurance from UTS with a Goodman mean-stress correction.

    Parameters
    ----------
    element : str
        Shaft name (with a ``diameter``).
    uts : float
        Ultimate tensile strength, Pa.
    finish : str, optional
        Surface finish for k_a (:data:`SURFACE_FINISH`), default ``"machined"``;
        ignored if ``surface_factor`` is given.
    surface_factor : float, optional
        k_a given directly.
    size_factor : float, optional
        k_b given directly; default from the shaft's diameter (:func:`size_factor`).
    reliability : float, optional
        For k_e, default 0.99.
    misc_factor : float, optional
        k_d, default 1.
    safety_factor : float, optional
        Default 1.
    mean_stress : float, optional
        Mean shear stress, Pa; default the response's mean torque over the section
        modulus at each speed.
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) where the limit applies.
    speeds : str, optional
        Without ``range``: ``"operating"`` (default) judges the model's ``[operating]
        range`` (else the whole sweep); ``"sweep"``: every speed analysed.
    """

    element: str
    uts: float
    finish: str = "machined"
    surface_factor: float | None = None
    size_factor: float | None = None
    reliability: float = 0.99
    misc_factor: float = 1.0
    safety_factor: float = 1.0
    mean_stress: float | None = None
    range: tuple | None = None
    speeds: str = "operating"
    type: ClassVar[str] = "uts_goodman"

    def __post_init__(self):
        if not 0.5 <= self.reliability < 1.0:
            raise bad_limit(self, "reliability", "expected a probability 0.5 <= R < 1 (e.g. "
                            f"0.99), got {self.reliability!r}")

    def factors(self, diameter: float | None) -> dict:
        """The Marin factors and endurance limit used.

        Parameters
        ----------
        diameter : float or None
            Shaft diameter, m (for the size factor unless ``size_factor`` is given).

        Returns
        -------
        dict
            ``ka``, ``kb``, ``ke``, ``kd``, ``tau_e`` (Pa) and ``tau_u`` (Pa).
        """
        ka = (self.surface_factor if self.surface_factor is not None
              else surface_factor(self.uts, self.finish))
        if self.size_factor is not None:
            kb = self.size_factor
        elif diameter is not None:
            kb = size_factor(diameter)
        else:
            raise AnalysisError(f"uts_goodman limit on {self.element!r}: no diameter for "
                                "the size factor; give 'size_factor' or the shaft's "
                                "'diameter'")
        ke = reliability_factor(self.reliability)
        tau_e = shear_endurance(self.uts, ka, kb, ke, self.misc_factor)
        return {"ka": ka, "kb": kb, "ke": ke, "kd": self.misc_factor,
                "tau_e": tau_e, "tau_u": SHEAR_ULTIMATE_RATIO * self.uts}

    def check(self, response, train) -> list:
        """Verdict row for a forced response.

        Parameters
        ----------
        response : ResponseResult
            Needs ``stress``, ``synthesis("stress")`` and ``mean_torque``.
        train : Train
            The model\'s train (sections, SCFs).

        Returns
        -------
        list of Verdict
        """
        shaft = next((s for s in train.shafts if s.name == self.element),
                     None)
        diameter = shaft.diameter if shaft is not None else None
        f = self.factors(diameter)
        _, comb = stress_arrays(response, train, self.element, nominal=False)
        if self.mean_stress is not None:
            tau_m = np.full(comb.shape, self.mean_stress)
        else:
            e = index_of(response.elements, self.element, "element")
            zp = shaft.polar_modulus if shaft is not None else None
            if zp is None:
                raise AnalysisError(f"uts_goodman limit on {self.element!r}: no section "
                                    "modulus for the mean stress")
            tau_m = np.asarray(response.mean_torque, dtype=float)[:, e] / zp
        allow = goodman_allowable(f["tau_e"], tau_m, f["tau_u"], self.safety_factor)
        v = verdict_from_curve(self.element, "endurance (UTS, Goodman)", "Pa",
                               response.speeds_rpm, comb, allow,
                               mask=speed_mask(response.speeds_rpm, rpm_window(self.range)),
                               series_label="synthesised stress amplitude (with SCF)")
        i = None if v.speed_rpm is None else int(np.argmin(
            np.abs(np.asarray(response.speeds_rpm) - v.speed_rpm)))
        v.extras.update({"endurance_limit": f["tau_e"], "ka": f["ka"], "kb": f["kb"],
                         "ke": f["ke"], "kd": f["kd"], "safety_factor": self.safety_factor,
                         "mean_stress": None if i is None else float(tau_m[i])})
        v.extras.update(window_extra(rpm_window(self.range)))
        return [v]


def seed002_mean_stress_psi(hp: float, rpm: float, d_in: float) -> float:
    """Seed 002 Figure 10: mean stress = 320984 HP / (d^3 RPM), psi (d in inches).

    Parameters
    ----------
    hp : float
        Rated power, horsepower.
    rpm : float
        Rated speed, rpm.
    d_in : float
        Shaft diameter, inches.

    Returns
    -------
    float
        Nominal mean shear stress, psi (= 16 T / (pi d^3) with T = 63025 HP / RPM lbf*in).
    """
    return 320984.0 * hp / (d_in**3 * rpm)

