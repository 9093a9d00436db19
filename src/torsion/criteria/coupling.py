"""Flexible-coupling allowances: permissible vibratory torque and damping power.

Catalogue ratings of flexible couplings (definitions of DIN 740-2, used by coupling
makers): ``T_KW`` is the permissible amplitude of the continuously alternating torque,
``P_KW`` the permissible damping power (heat the elements can shed continuously) and
``T_Kmax`` the maximum torque.  Seed 002 section 4 ("The vibratory torque and heat
dissipation (for damped couplings) must be calculated and should also be reviewed by the
coupling manufacturer ... The allowable vibratory torque is typically 20% to 30% of the
coupling rated torque.  The heat dissipation ... is normally specified in terms of power
loss (Watts).").

Checked here: the synthesised vibratory torque amplitude against ``T_KW / S_t``; the
damping power summed over orders (powers at different frequencies add) against
``P_KW``; and the peak torque ``|mean| + amplitude`` against ``T_Kmax``.  DIN 740-2 (as
quoted in KTR's catalogue, "Coupling selection according to DIN 740 part II") defines
T_KW as the "torque amplitude of the permissible periodical torque fluctuation with a
frequency of 10 Hz"; with ``frequency_factor = true`` each order is also checked with the
frequency factor ``S_f = sqrt(f / 10 Hz)`` for f > 10 Hz (1 below):
``S_f |T_k| <= T_KW / S_t``.  ``S_t`` is the temperature factor (>= 1, default 1); the
P_KW given must be the one for the operating temperature.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ._common import bad_limit, index_of, rpm_window, synthesis_amplitude, window_extra
from .base import speed_mask, verdict_from_curve


def frequency_factor(frequency_hz):
    """DIN 740-2 frequency factor ``S_f = sqrt(f / 10 Hz)`` above 10 Hz, 1 below.

    Parameters
    ----------
    frequency_hz : float or array_like
        Frequency of the vibratory torque, Hz.

    Returns
    -------
    float or numpy.ndarray
    """
    f = np.asarray(frequency_hz, dtype=float)
    return np.sqrt(np.maximum(f, 10.0) / 10.0)


def coupling_verdicts(item: str, speeds_rpm, torque_amplitude, heat, mean_torque=None,
                      tkw=None, pkw=None, tkmax=None, window=None, per_order=None,
                      orders=None, temperature_factor: float = 1.0) -> list:
    """Coupling verdict rows from arrays.

    Parameters
    ----------
    item : str
        Coupling (element) name.
    speeds_rpm : array_like, shape (n_s,)
        Speeds, rpm.
    torque_amplitude : array_like, shape (n_s,)
        Synthesised vibratory torque amplitude, N*m.
    heat : array_like, shape (n_s,) or (n_s, n_o)
        Damping power, W (per order: summed).
    mean_torque : array_like, shape (n_s,), optional
        Mean transmitted torque, N*m (for T_Kmax).
    tkw, pkw, tkmax : float, optional
        Permissible vibratory torque (N*m), damping power (W), maximum torque (N*m).
    window : (float, float), optional
        Speeds (rpm) assessed.
    per_order : array_like, shape (n_s, n_o), optional
        Vibratory torque of each order, N*m (complex or magnitude); with ``orders``, a
        per-order row with the DIN 740-2 frequency factor.
    orders : array_like, shape (n_o,), optional
        The orders of ``per_order``.
    temperature_factor : float, optional
        S_t >= 1, dividing T_KW (default 1).

    Returns
    -------
    list of Verdict
    """
    from ..units import RPM

    mask = speed_mask(speeds_rpm, window)
    rows = []
    if tkw is not None:
        allowed = tkw / temperature_factor
        rows.append(verdict_from_curve(item, "coupling vibratory torque (T_KW)", "N*m",
                                       speeds_rpm, torque_amplitude, allowed, mask=mask,
                                       series_label="synthesised vibratory torque"))
        if per_order is not None:
            s = np.asarray(speeds_rpm, dtype=float)
            f_hz = np.outer(s * RPM, np.asarray(orders, dtype=float)) / (2 * np.pi)
            eq = np.abs(np.asarray(per_order)) * frequency_factor(f_hz)
            k = np.argmax(eq, axis=1)
            v = verdict_from_curve(item, "coupling vibratory torque per order x S_f (T_KW)",
                                   "N*m", s, eq.max(axis=1), allowed, mask=mask,
                                   series_label="max over orders of S_f |T_k|")
            if v.speed_rpm is not None:
                i = int(np.argmin(np.abs(s - v.speed_rpm)))
                v.extras["order"] = float(np.asarray(orders)[k[i]])
                v.extras["frequency_factor"] = float(frequency_factor(f_hz[i, k[i]]))
            rows.append(v)
    if pkw is not None:
        h = np.asarray(heat, dtype=float)
        if h.ndim == 2:
            h = h.sum(axis=1)
        rows.append(verdict_from_curve(item, "coupling damping power (P_KW)", "W",
                                       speeds_rpm, h, pkw, mask=mask,
                                       series_label="damping power, all orders"))
    if tkmax is not None:
        m = np.zeros(len(speeds_rpm)) if mean_torque is None else np.abs(mean_torque)
        rows.append(verdict_from_curve(item, "coupling maximum torque (T_Kmax)", "N*m",
                                       speeds_rpm, m + np.asarray(torque_amplitude), tkmax,
                                       mask=mask, series_label="|mean| + vibratory torque"))
    for r in rows:
        r.extras.update(window_extra(window))
    return rows


@dataclass(frozen=True)
class CouplingLimit:
    """Flexible-coupling ratings for one element.

    Parameters
    ----------
    element : str
        The coupling's element ([[shaft]]) name.
    tkw : float, optional
        Permissible vibratory torque amplitude T_KW, N*m.
    pkw : float, optional
        Permissible damping power P_KW, W.
    tkmax : float, optional
        Maximum torque T_Kmax, N*m.
    frequency_factor : bool, optional
        Also check each order with the DIN 740-2 frequency factor (default False).
    temperature_factor : float, optional
        S_t >= 1 dividing T_KW (default 1).
    range : (float, float), optional
        Speeds of the reference shaft (rad/s) assessed.
    speeds : str, optional
        Without ``range``: ``"operating"`` (default) judges the model's ``[operating]
        range`` (else the whole sweep); ``"sweep"``: every speed analysed.
    """

    element: str
    tkw: float | None = None
    pkw: float | None = None
    tkmax: float | None = None
    frequency_factor: bool = False
    temperature_factor: float = 1.0
    range: tuple | None = None
    speeds: str = "operating"
    type: ClassVar[str] = "coupling"

    def __post_init__(self):
        if self.tkw is None and self.pkw is None and self.tkmax is None:
            raise bad_limit(self, "tkw", "give at least one of 'tkw' (vibratory torque), "
                            "'pkw' (damping power), 'tkmax' (maximum torque)")

    def check(self, response, train) -> list:
        """Verdict rows for a forced response.

        Parameters
        ----------
        response : ResponseResult
            Needs ``synthesis("torque")``, ``heat`` and ``mean_torque``.
        train : Train
            The model\'s train (sections, SCFs).

        Returns
        -------
        list of Verdict
        """
        e = index_of(response.elements, self.element, "element")
        amp = synthesis_amplitude(response, "torque", e)
        heat = np.asarray(response.heat, dtype=float)[:, :, e]
        mean = np.asarray(response.mean_torque, dtype=float)[:, e]
        per = np.asarray(response.torque)[:, :, e] if self.frequency_factor else None
        return coupling_verdicts(self.element, response.speeds_rpm, amp, heat, mean,
                                 self.tkw, self.pkw, self.tkmax, rpm_window(self.range),
                                 per_order=per, orders=response.orders,
                                 temperature_factor=self.temperature_factor)
