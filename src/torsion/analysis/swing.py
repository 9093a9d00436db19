"""The swing of the pendulum absorbers in the forced response, and the note that flags a
swing beyond the small-swing model's range.

The forced response models a ``[[pendulum_absorber]]`` by its linearisation about
``phi = 0`` (:mod:`torsion.model.pendulum`): the swing is ``phi = kappa (theta_pendulum
- theta_hub)``, ``kappa`` = :attr:`~torsion.model.pendulum.PendulumAbsorber.swing_ratio`.
On a hub at constant speed ``Omega`` the exact absorber obeys ``phi'' + n^2 Omega^2
sin(phi) = 0``, the large-amplitude pendulum, whose frequency falls with the amplitude
``A`` as ``omega(A) ~ omega_0 (1 - A^2 / 16)`` (the expansion of its elliptic-integral
period; Den Hartog, *Mechanical Vibrations*, 4th ed. 1956, on systems with non-linear
characteristics).  So the order the linear model tunes to is ``A^2 / 16`` high: 1 %
at :data:`SMALL_SWING` = 0.4 rad.  Beyond it the response's figures (and the verdicts
on them) are outside the model's range, and a real absorber may reach its stops.
"""

from __future__ import annotations

import math

import numpy as np

from ..units import RPM

#: Largest swing amplitude, rad, within the small-swing model's range: there the true
#: tuning order is ``A^2 / 16`` = 1 % below the linear one.
SMALL_SWING = 0.4


def pendulum_swing(result) -> dict:
    """Swing amplitude of every pendulum absorber over speed.

    The swing of all orders summed with their phases, as the response sums twists
    (:meth:`~torsion.analysis.forced.ResponseResult.synthesis`), but its *peak*
    ``max |phi|`` over the cycle, not half the peak-to-peak: the pendulum's frequency
    and its stops depend on how far it swings from its radius.  When the orders have
    no common cycle (``synthesis("swing").bounded``) the peak is the upper bound
    ``sum_k |phi_k|``, the sum of the order amplitudes.

    Parameters
    ----------
    result : ResponseResult
        The forced response (its ``pendulums`` and per-order ``swing``).

    Returns
    -------
    dict
        Absorber name -> numpy.ndarray of the swing amplitude at every speed, rad (NaN
        where the response is not bounded).
    """
    if not getattr(result, "pendulums", ()):
        return {}
    peak = result.synthesis("swing").peak
    return {n: np.asarray(peak[:, i], dtype=float) for i, n in enumerate(result.pendulums)}


def swing_peaks(result) -> dict:
    """The largest swing of every pendulum absorber and the speed where it occurs.

    Parameters
    ----------
    result : ResponseResult
        The forced response.

    Returns
    -------
    dict
        Absorber name -> ``(peak rad, speed rpm)`` over every speed of the response
        (``(nan, nan)`` when no speed has a finite swing).
    """
    out = {}
    rpm = np.asarray(result.speeds, dtype=float) / RPM
    for name, a in pendulum_swing(result).items():
        a = np.where(np.isfinite(a), a, -np.inf)
        i = int(np.argmax(a)) if a.size else 0
        out[name] = ((float(a[i]), float(rpm[i])) if a.size and np.isfinite(a[i])
                     else (math.nan, math.nan))
    return out


def swing_notes(result) -> tuple[str, ...]:
    """A note for every pendulum absorber whose swing exceeds :data:`SMALL_SWING`.

    Parameters
    ----------
    result : ResponseResult
        The forced response.

    Returns
    -------
    tuple of str
        E.g. "pendulum absorber 'CPVA' swings up to 0.62 rad (35.5 deg) at 2400 rpm:
        beyond 0.4 rad the small-swing model's tuning order is more than 1 % high
        (A^2/16 = 2.4 %); check with `torsion simulate` (the exact large-swing
        pendulum)".
    """
    notes = []
    for name, (a, rpm) in swing_peaks(result).items():
        if a > SMALL_SWING:
            notes.append(f"pendulum absorber {name!r} swings up to {a:.3g} rad "
                         f"({math.degrees(a):.1f} deg) at {rpm:.5g} rpm: beyond "
                         f"{SMALL_SWING:g} rad the small-swing model's tuning order is "
                         f"more than 1 % high (A^2/16 = {100 * a * a / 16:.2g} %); check "
                         "with `torsion simulate` (the exact large-swing pendulum)")
    return tuple(notes)


def swing_json(result) -> dict:
    """The JSON key of the swing: ``pendulum_swing_rad`` (the notes are the result's
    ``notes``, :func:`swing_notes` among them).

    Parameters
    ----------
    result : ResponseResult
        The forced response.

    Returns
    -------
    dict
        ``pendulum_swing_rad``: absorber name -> ``{"peak": rad, "speed_rpm": rpm}``
        (the largest swing, see :func:`pendulum_swing`; null if not finite).
    """
    def num(v):
        return v if math.isfinite(v) else None

    return {"pendulum_swing_rad": {n: {"peak": num(a), "speed_rpm": num(s)}
                                   for n, (a, s) in swing_peaks(result).items()}}
