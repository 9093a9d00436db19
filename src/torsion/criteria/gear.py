"""Gear-mesh dynamic torque: against a fraction of the rated torque, and against the
transmitted torque (tooth separation, gear hammer).

Seed 002 section 7.1: "Several gearbox manufacturers recommend limiting the dynamic
torque at the gear mesh to 30% to 40% of the rated torque during steady-state operation.
To prevent backlash at low load conditions, the dynamic torque should not exceed the
transmitted torque."  Section 7: "If torque modulation is sufficient to unload the
teeth, then gear hammer will occur".

The dynamic torque is the synthesised amplitude of the mesh torque over all orders;
rated and transmitted torques are on the same side as the response's mesh torque (the
``from`` gear of the [[gear]], the side its ratio refers to).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import AnalysisError
from ._common import index_of, rpm_window, window_extra
from .base import speed_mask, synthesised_amplitude, verdict_from_curve

FRACTION_RANGE = (0.30, 0.40)
"""Seed 002 section 7.1: dynamic mesh torque 30-40 % of rated (default 0.35)."""


def gear_verdicts(item: str, speeds_rpm, dynamic, rated_torque: float, fraction: float,
                  transmitted=None, window=None) -> list:
    """Gear verdict rows from arrays.

    Parameters
    ----------
    item : str
        Gear name.
    speeds_rpm : array_like, shape (n_s,)
        Speeds, rpm.
    dynamic : array_like, shape (n_s,)
        Synthesised dynamic mesh torque amplitude, N*m.
    rated_torque : float
        Rated torque of the gearbox, N*m.
    fraction : float
        Allowed dynamic torque as a fraction of rated (0.30-0.40 typical).
    transmitted : float or array_like, shape (n_s,), optional
        Mean transmitted torque at each speed, N*m; if given, a tooth-separation row.
    window : (float, float), optional
        Speeds (rpm) assessed.

    Returns
    -------
    list of Verdict
    """
    mask = speed_mask(speeds_rpm, window)
    rows = [verdict_from_curve(item, f"gear dynamic torque <= {fraction:.0%} of rated",
                               "N*m", speeds_rpm, dynamic, fraction * rated_torque, mask=mask,
                               extras={"rated_torque": rated_torque, "fraction": fraction},
                               series_label="synthesised mesh torque amplitude")]
    if transmitted is not None:
        t = np.abs(np.broadcast_to(np.asarray(transmitted, dtype=float),
                                   np.shape(speeds_rpm)))
        rows.append(verdict_from_curve(item, "gear dynamic < transmitted (no tooth "
                                       "separation)", "N*m", speeds_rpm, dynamic, t,
                                       mask=mask, series_label="synthesised mesh torque "
                                       "amplitude"))
    for r in rows:
        r.extras.update(window_extra(window))
    return rows


@dataclass(frozen=True)
class GearLimit:
    """Dynamic-torque limits of one gear mesh.

    Parameters
    ----------
    gear : str
        [[gear]] name.
    rated_torque : float
        Rated torque on the ``from`` side, N*m.
    fraction : float, optional
        Allowed dynamic fraction of rated torque, default 0.35.
    transmitted_torque : float, optional
        Mean torque through the mesh, N*m; default the response's mean mesh torque if
        it has one (``gear_mean_torque``).
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) assessed.
    speeds : str, optional
        Without ``range``: ``"operating"`` (default) judges the model's ``[operating]
        range`` (else the whole sweep); ``"sweep"``: every speed analysed.
    """

    gear: str
    rated_torque: float
    fraction: float = 0.35
    transmitted_torque: float | None = None
    range: tuple | None = None
    speeds: str = "operating"
    type: ClassVar[str] = "gear"

    def check(self, response, train) -> list:
        """Verdict rows for a forced response.

        Parameters
        ----------
        response : ResponseResult
            Needs ``gear_torque`` (n_s, n_o, n_gears) and ``gears``.
        train : Train
            The model\'s train (sections, SCFs).

        Returns
        -------
        list of Verdict
        """
        g = index_of(response.gears, self.gear, "gear")
        if hasattr(response, "synthesis"):
            dyn = np.asarray(response.synthesis("gear_torque").amplitude, dtype=float)[:, g]
        else:
            gt = np.asarray(response.gear_torque)
            if gt.ndim != 3:
                raise AnalysisError(f"gear limit on {self.gear!r}: the response has no "
                                    "mesh torque")
            dyn = synthesised_amplitude(gt[:, :, g], response.orders)
        mean = self.transmitted_torque
        if mean is None:
            gm = getattr(response, "gear_mean_torque", None)
            if gm is not None:
                mean = np.asarray(gm, dtype=float)[:, g]
        return gear_verdicts(self.gear, response.speeds_rpm, dyn, self.rated_torque,
                             self.fraction, mean, rpm_window(self.range))
