"""Shear-stress limits per order and combined, e.g. DEMA's 5,000 / 7,000 psi.

Source: seed 002 (torsional vibration guidelines for reciprocating machinery, case
history of section 11, quoting its reference [30], the Diesel Engine Manufacturers
Association): "DEMA recommended levels for engines have been given as 7,000 psi for
overall combined stress and 5,000 psi for individual orders."  Combined is taken as the
amplitude of the synthesised stress waveform (all orders with their phases, half the
peak-to-peak), which is what "overall" means for a measured or synthesised signal.

The stress checked is the response's section stress, which includes the section's
stress-concentration factor; with ``nominal = true`` it is divided by the SCF (the
nominal stress of the plain section).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import AnalysisError
from ._common import (
    bad_limit,
    index_of,
    per_order_verdict,
    rpm_window,
    synthesis_amplitude,
    window_extra,
)
from .base import speed_mask, verdict_from_curve

PSI = 6894.757293168361
"""One pound-force per square inch in Pa (0.45359237 kg * 9.80665 m/s^2 / 0.0254^2 m^2)."""

DEMA_PER_ORDER = 5000.0 * PSI
"""DEMA single-order limit, 5,000 psi = 34.47 MPa (seed 002, ref. [30])."""

DEMA_COMBINED = 7000.0 * PSI
"""DEMA combined (synthesised) limit, 7,000 psi = 48.26 MPa (seed 002, ref. [30])."""


def element_scf(train, name: str) -> float:
    """Stress-concentration factor of a shaft.

    Parameters
    ----------
    train : Train
        The train.
    name : str
        Shaft name.

    Returns
    -------
    float
        Its ``scf`` (1 if it is not a shaft of the train).
    """
    for s in train.shafts:
        if s.name == name:
            return float(s.scf)
    return 1.0


def stress_arrays(response, train, element: str, nominal: bool):
    """Per-order and synthesised shear-stress amplitudes of one element.

    Parameters
    ----------
    response : ResponseResult
        Forced response.
    train : Train
        Its train (for the SCF).
    element : str
        Shaft name.
    nominal : bool
        Divide by the shaft's SCF.

    Returns
    -------
    per_order : numpy.ndarray, shape (n_s, n_o)
        ``|stress|`` of each order, Pa.
    combined : numpy.ndarray, shape (n_s,)
        Synthesised amplitude, Pa.
    """
    e = index_of(response.elements, element, "element")
    per = np.abs(np.asarray(response.stress)[:, :, e])
    comb = synthesis_amplitude(response, "stress", e)
    if np.all(np.isnan(per)):
        raise AnalysisError(f"stress limit on {element!r}: the element has no section "
                            "(give 'diameter' in its [[shaft]])")
    if nominal:
        scf = element_scf(train, element)
        per, comb = per / scf, comb / scf
    return per, comb


@dataclass(frozen=True)
class StressLimit:
    """Shear-stress amplitude limits for one element, per order and/or combined.

    Parameters
    ----------
    element : str
        Shaft name (it needs a section: ``diameter``).
    per_order : float, optional
        Largest single-order amplitude, Pa.
    combined : float, optional
        Largest synthesised amplitude, Pa.
    nominal : bool, optional
        Check the nominal stress (without the SCF); default False (with the SCF).
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) where the limit applies.
    label : str, optional
        Name of the rule, shown in the verdict table (e.g. ``"DEMA"``).
    speeds : str, optional
        Without ``range``: ``"operating"`` (default) judges the model's ``[operating]
        range`` (else the whole sweep); ``"sweep"``: every speed analysed.
    """

    element: str
    per_order: float | None = None
    combined: float | None = None
    nominal: bool = False
    range: tuple | None = None
    label: str = ""
    speeds: str = "operating"
    type: ClassVar[str] = "stress"

    def __post_init__(self):
        if self.per_order is None and self.combined is None:
            raise bad_limit(self, "per_order", "give 'per_order' and/or 'combined' (a "
                            "stress, e.g. \"5000 psi\")")

    def check(self, response, train) -> list:
        """Verdict rows (one per given limit) for a forced response.

        Parameters
        ----------
        response : ResponseResult
            Forced response with ``stress`` and ``synthesis("stress")``.
        train : Train
            The model\'s train (sections, SCFs).

        Returns
        -------
        list of Verdict
        """
        per, comb = stress_arrays(response, train, self.element, self.nominal)
        tag = f" ({self.label})" if self.label else ""
        kind = "nominal " if self.nominal else ""
        rows = []
        if self.per_order is not None:
            rows.append(per_order_verdict(self.element, f"{kind}stress per order{tag}", "Pa",
                                          response.speeds_rpm, response.orders, per,
                                          self.per_order, rpm_window(self.range)))
        if self.combined is not None:
            rows.append(verdict_from_curve(
                self.element, f"{kind}stress combined{tag}", "Pa", response.speeds_rpm,
                comb, self.combined, mask=speed_mask(response.speeds_rpm, rpm_window(self.range)),
                series_label="synthesised stress amplitude"))
        for r in rows:
            r.extras.update(window_extra(rpm_window(self.range)))
        return rows


def dema(element: str, range: tuple | None = None) -> StressLimit:
    """DEMA's engine limits: 5,000 psi per order, 7,000 psi combined (seed 002 ref. [30]).

    Parameters
    ----------
    element : str
        Shaft name.
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) where the limit applies.

    Returns
    -------
    StressLimit
    """
    return StressLimit(element, DEMA_PER_ORDER, DEMA_COMBINED, range=range, label="DEMA")
