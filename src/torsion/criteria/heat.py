"""Heat limit: the mean power a damping element dissipates (a viscous damper's fluid, a
rubber coupling, an absolute damper at a station) must not exceed what it can shed.

The dissipated power of each order is ``1/2 w c |twist|^2`` (the response's ``heat``
and ``station_heat``); powers at different frequencies add over a cycle, so the heat
checked at a speed is the sum over orders.  Seed 002 section 4: "The heat dissipation
(for damped couplings) ... is normally specified in terms of power loss (Watts)"; a
viscous damper maker gives the allowable heat of the damper in the same way.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import AnalysisError
from ._common import bad_limit, index_of, rpm_window, window_extra
from .base import speed_mask, verdict_from_curve


@dataclass(frozen=True)
class HeatLimit:
    """Maximum dissipated power of an element or at a station.

    Parameters
    ----------
    max : float
        Largest allowed mean power, W.
    element : str, optional
        Element name: a [[shaft]], a flexible [[gear]] mesh or the element a
        [[damper]] makes (``"<damper>[fluid]"``).
    at : str, optional
        Station name (the power of its absolute ``damping``); give exactly one of
        ``element`` and ``at``.
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) where the limit applies.
    speeds : str, optional
        ``"operating"`` (default) or ``"sweep"``, as for :class:`AngleLimit`.
    """

    max: float
    element: str | None = None
    at: str | None = None
    range: tuple | None = None
    speeds: str = "operating"
    type: ClassVar[str] = "heat"

    def __post_init__(self):
        if (self.element is None) == (self.at is None):
            raise bad_limit(self, "element" if self.element is None else "at",
                            "give exactly one of 'element' (a [[shaft]], flexible [[gear]] "
                            "or [[damper]] element) and 'at' (a station with damping)")

    def check(self, response, train) -> list:
        """Verdict rows for a forced response.

        Parameters
        ----------
        response : ResponseResult
            Needs ``heat`` (elements) or ``station_heat`` (stations), W.
        train : Train
            The model's train (unused; the common signature).

        Returns
        -------
        list of Verdict
        """
        if (self.element is None) == (self.at is None):
            raise AnalysisError("heat limit: give exactly one of 'element' and 'at'")
        if self.element is not None:
            i = index_of(response.elements, self.element, "element")
            h = np.asarray(response.heat, dtype=float)[:, :, i]
            item = self.element
        else:
            i = index_of(response.stations, self.at, "station")
            h = np.asarray(response.station_heat, dtype=float)[:, :, i]
            item = self.at
        total = np.nansum(h, axis=1) if h.shape[1] else np.zeros(h.shape[0])
        window = rpm_window(self.range)
        v = verdict_from_curve(item, "heat (dissipated power)", "W", response.speeds_rpm,
                               total, self.max, mask=speed_mask(response.speeds_rpm, window),
                               series_label="dissipated power, all orders")
        v.extras.update(window_extra(window))
        return [v]
