r"""Classification-society limits for propulsion shafting: IACS UR M68.

IACS Unified Requirement M68 ("Dimensions of propulsion shafts and their permissible
torsional vibration stresses"), adopted in the rules of the member societies (e.g.
Lloyd's Register, Rules for Naval Ships Vol 2 Pt 5 Ch 1 Sec 3 and Rules for Ships
Pt 5 Ch 8 2.5; DNV Pt 4 Ch 4), gives for intermediate, thrust and propeller shafts
(not crankshafts, gearing, motor, generator or turbine rotor shafts -- UR M68.1):

continuous operation
    ``tau_C = (sigma_B + 160) / 18 * C_K * C_D * (3 - 2 lambda^2)``  for lambda < 0.9,
    ``tau_C = (sigma_B + 160) / 18 * C_K * C_D * 1.38``              for 0.9 <= lambda <= 1.05;
transient operation (passing through a barred speed range)
    ``tau_T = 1.7 tau_C / sqrt(C_K)``;
size factor
    ``C_D = 0.35 + 0.93 d^-0.2``;

with tau in N/mm^2, sigma_B the specified minimum tensile strength in N/mm^2, d the
shaft diameter in mm and lambda = speed / rated speed.  (At lambda = 0.9 the two
branches meet: 3 - 2 * 0.81 = 1.38.)  The stresses compared are the *nominal* stresses of
the plain section, neglecting stress raisers (their effect is in C_K), as half-range
amplitudes of the synthesis of all orders (LR Naval Ships Pt 5 Ch 1 3.1.2-3.1.3).
Where tau_C is exceeded a barred (restricted) speed range is imposed, to be passed
rapidly; stresses in it must stay below tau_T, and barred ranges at lambda >= 0.8 are not
acceptable for normal operation (UR M68).

C_K, the factor for design features (UR M68 Table 1), see :data:`CK_FACTORS`.  The rows
for intermediate shafts with an integral coupling flange and straight sections (1.0), a
shrink-fit coupling (1.0) and a keyway in a tapered connection (0.60) were checked
against the text of LR Rules for Naval Ships Vol 2 Pt 5 Ch 1 Table 1.3.1; the other rows
are as published in UR M68 Table 1 and could not be checked against a retrieved rule
text -- confirm them against the rule edition you sign off to, or give ``ck`` as a
number.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import did_you_mean
from ..units import RPM
from ._common import bad_limit, index_of, rpm_window, window_extra
from .base import Verdict, exceedance_intervals, speed_mask, verdict_from_curve
from .stress import element_scf

#: UR M68 Table 1, C_K by design feature (see the module notes on what was checked).
CK_FACTORS = {
    "integral_flange": 1.0,           # intermediate shaft, integral coupling flange, straight
    "shrink_fit": 1.0,                # intermediate shaft, shrink-fit coupling
    "keyway_tapered": 0.60,           # intermediate shaft, keyway, tapered connection
    "keyway_cylindrical": 0.45,       # intermediate shaft, keyway, cylindrical connection
    "radial_hole": 0.50,              # intermediate shaft, radial hole
    "longitudinal_slot": 0.30,        # intermediate shaft, longitudinal slot
    "thrust_collar": 0.85,            # thrust shaft, on both sides of the thrust collar
    "thrust_roller_bearing": 0.85,    # thrust shaft, in way of a roller thrust bearing
    "propeller_flange_keyless": 0.55,  # propeller shaft, flange-mounted or keyless taper
    "propeller_keyed": 0.55,          # propeller shaft, key-fitted propeller
    "propeller_stern_tube": 0.80,     # propeller shaft, aft bearing to forward stern seal
}


def m68_size_factor(diameter: float) -> float:
    """UR M68 size factor ``C_D = 0.35 + 0.93 d^-0.2`` (d in mm).

    Parameters
    ----------
    diameter : float
        Shaft diameter, m.

    Returns
    -------
    float
        C_D (0.7206 at 100 mm).
    """
    return 0.35 + 0.93 * (diameter * 1e3) ** -0.2


def m68_tau_c(sigma_b: float, ck: float, cd: float, lam):
    """UR M68 permissible stress for continuous operation, Pa.

    Parameters
    ----------
    sigma_b : float
        Specified minimum tensile strength, Pa.
    ck : float
        Design-feature factor C_K.
    cd : float
        Size factor C_D (:func:`m68_size_factor`).
    lam : float or array_like
        Speed ratio lambda = speed / rated speed.

    Returns
    -------
    float or numpy.ndarray
        tau_C in Pa; NaN where lambda > 1.05 (outside the rule).
    """
    lam = np.asarray(lam, dtype=float)
    base = (sigma_b / 1e6 + 160.0) / 18.0 * ck * cd  # N/mm^2
    f = np.where(lam < 0.9, 3.0 - 2.0 * lam**2, 1.38)
    f = np.where(lam <= 1.05 + 1e-12, f, np.nan)
    out = base * f * 1e6
    return float(out) if out.ndim == 0 else out


def m68_tau_t(tau_c, ck: float):
    """UR M68 permissible stress for transient operation ``1.7 tau_C / sqrt(C_K)``, Pa.

    Parameters
    ----------
    tau_c : float or array_like
        tau_C, Pa.
    ck : float
        C_K.

    Returns
    -------
    float or numpy.ndarray
        tau_T, Pa.
    """
    return 1.7 * np.asarray(tau_c, dtype=float) / np.sqrt(ck)


def m68_verdicts(item: str, speeds_rpm, nominal_amplitude, sigma_b: float, ck: float,
                 diameter: float, rated_rpm: float, window=None) -> list[Verdict]:
    """UR M68 verdict rows from a synthesised nominal stress curve.

    Parameters
    ----------
    item : str
        Element name.
    speeds_rpm : array_like, shape (n_s,)
        Increasing speeds of the reference shaft, rpm.
    nominal_amplitude : array_like, shape (n_s,)
        Synthesised nominal shear-stress amplitude (half range), Pa.
    sigma_b : float
        Specified minimum tensile strength, Pa.
    ck : float
        C_K.
    diameter : float
        Shaft diameter, m.
    rated_rpm : float
        Rated speed, rpm of the reference shaft.
    window : (float, float), optional
        Speeds (rpm) assessed.

    Returns
    -------
    list of Verdict
        ``continuous (tau_C)`` with extra ``barred_ranges_rpm`` (the speed intervals where
        tau_C is exceeded); if there are barred ranges, also ``transient (tau_T)`` (the
        stress within them against tau_T) and ``barred range below 0.8 rated`` (their
        upper ends against 0.8 x rated speed).
    """
    s = np.asarray(speeds_rpm, dtype=float)
    amp = np.asarray(nominal_amplitude, dtype=float)
    lam = s / rated_rpm
    cd = m68_size_factor(diameter)
    tc = m68_tau_c(sigma_b, ck, cd, lam)
    tc = np.where(speed_mask(s, window), tc, np.nan)
    tt = m68_tau_t(tc, ck)
    barred = exceedance_intervals(s, amp, tc)
    extras = {"sigma_b": sigma_b, "ck": ck, "cd": cd, "rated_speed_rpm": rated_rpm,
              "barred_ranges_rpm": [[lo, hi] for lo, hi in barred],
              "not_assessed_above_rpm": 1.05 * rated_rpm}
    extras.update(window_extra(window))
    rows = [verdict_from_curve(item, "IACS UR M68 continuous (tau_C)", "Pa", s, amp, tc,
                               extras=extras, series_label="nominal synthesised stress")]
    if barred:
        inside = np.zeros(s.shape, dtype=bool)
        for lo, hi in barred:
            inside |= (s >= lo) & (s <= hi)
        rows.append(verdict_from_curve(item, "IACS UR M68 transient in barred range (tau_T)",
                                       "Pa", s, amp, tt, mask=inside,
                                       extras={"barred_ranges_rpm": extras["barred_ranges_rpm"]},
                                       series_label="nominal synthesised stress"))
        top = max(hi for _, hi in barred)
        lim = 0.8 * rated_rpm
        rows.append(Verdict(item, "IACS UR M68 barred range below 0.8 rated", lim, top, "rpm",
                            top, bool(top < lim), 100.0 * (1.0 - top / lim),
                            {"barred_ranges_rpm": extras["barred_ranges_rpm"]}))
    return rows


@dataclass(frozen=True)
class IacsM68Limit:
    """IACS UR M68 permissible torsional vibration stress of a propulsion shaft.

    Parameters
    ----------
    element : str
        Shaft name.
    sigma_b : float
        Specified minimum tensile strength, Pa.
    ck : float or str
        Design-feature factor C_K, 0 < C_K <= 1, or a :data:`CK_FACTORS` name (its value
        is taken and ``feature`` set to the name).
    rated_speed : float
        Rated speed of the reference shaft, rad/s (lambda = speed / rated speed).
    diameter : float, optional
        Shaft diameter for C_D and the nominal stress, m; default the shaft's.
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) assessed.
    feature : str, optional
        The :data:`CK_FACTORS` key ``ck`` came from (for the report and round trip).
    speeds : str, optional
        Without ``range``: ``"sweep"`` (default for UR M68, which bounds the speeds
        itself: up to 1.05 rated, barred ranges below) or ``"operating"``.
    """

    element: str
    sigma_b: float
    ck: float
    rated_speed: float
    diameter: float | None = None
    range: tuple | None = None
    feature: str | None = None
    speeds: str = "sweep"
    type: ClassVar[str] = "iacs_m68"

    def __post_init__(self):
        if not 400e6 <= self.sigma_b <= 1100e6:
            raise bad_limit(self, "sigma_b", "UR M68 applies to shaft steels of 400-1100 "
                            "N/mm^2 specified tensile strength (alloy intermediate shafts at "
                            f"most 800); got {self.sigma_b / 1e6:g} N/mm^2")
        ck = self.ck
        if isinstance(ck, str):   # a design feature
            if ck not in CK_FACTORS:
                raise bad_limit(self, "ck", f"unknown design feature {ck!r}"
                                f"{did_you_mean(ck, CK_FACTORS)}; give a number or one of "
                                + ", ".join(CK_FACTORS))
            object.__setattr__(self, "feature", ck)
            ck = CK_FACTORS[ck]
        if isinstance(ck, bool) or not isinstance(ck, int | float) or not 0 < ck <= 1:
            raise bad_limit(self, "ck", f"expected a number > 0 and at most 1, or a design "
                            f"feature, got {ck!r}")
        object.__setattr__(self, "ck", float(ck))

    def check(self, response, train) -> list:
        """Verdict rows for a forced response.

        Parameters
        ----------
        response : ResponseResult
            Needs ``torque``/``synthesis("torque")`` and the shaft's section.
        train : Train
            The model\'s train (sections, SCFs).

        Returns
        -------
        list of Verdict
        """
        from ..errors import AnalysisError

        e = index_of(response.elements, self.element, "element")
        shaft = next((s for s in train.shafts if s.name == self.element),
                     None)
        d = self.diameter if self.diameter is not None else (shaft.diameter if shaft else None)
        if d is None:
            raise AnalysisError(f"iacs_m68 limit on {self.element!r}: no shaft diameter; "
                                "give 'diameter' in the [[limit]] or the [[shaft]]")
        if self.diameter is not None or shaft is None or shaft.polar_modulus is None:
            torque = np.asarray(response.synthesis("torque").amplitude, dtype=float)[:, e]
            inner = shaft.inner_diameter if shaft is not None else 0.0
            zp = np.pi * (d**4 - inner**4) / (16 * d)
            nominal = torque / zp
        else:
            stress = np.asarray(response.synthesis("stress").amplitude, dtype=float)[:, e]
            nominal = stress / element_scf(train, self.element)
        rows = m68_verdicts(self.element, response.speeds_rpm, nominal, self.sigma_b,
                            self.ck, d, self.rated_speed / RPM, rpm_window(self.range))
        if self.feature:
            rows[0].extras["feature"] = self.feature
        return rows
