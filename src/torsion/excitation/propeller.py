"""Propeller blade-pass excitation and electric-machine torque ripple.

``type = "propeller"``: a propeller of ``z`` blades in a non-uniform wake gives torque
fluctuations at the blade-pass order ``z`` and its multiples ``2z, 3z ...`` of the
propeller-shaft speed.  Their amplitudes are given as fractions of the mean propeller
torque, which follows the propeller law ``T = T_r (Omega / Omega_r)^2`` (exponent
adjustable).  Typical fractions for a single-screw merchant ship are 0.05-0.10 at
order z (class guidance, e.g. DNV Class Guideline CG-0038 "Calculation of shafts in
marine applications"; Ker Wilson vol. 5) -- the values are the user's input.

``type = "ripple"``: torque ripple of an electric machine (cogging, slot and
pole-pair harmonics, inverter-induced ripple of a PM machine): given orders of the
machine's speed with amplitudes in N*m or as fractions of a rated torque.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..errors import ModelError
from . import _common
from .base import HarmonicLoad
from .registry import register


@register
@dataclass(frozen=True)
class PropellerSource:
    """Blade-pass torque of a propeller.

    Parameters
    ----------
    at : str
        Propeller station.
    blades : int
        Number of blades ``z``.
    fractions : tuple of float
        Amplitude of orders ``z, 2z, ...`` as fractions of the mean torque.
    rated_torque : float
        Mean propeller torque at ``rated_speed``, N*m.
    rated_speed : float
        Propeller speed at which ``rated_torque`` holds, rad/s.
    exponent : float, optional
        Propeller law ``T ~ Omega^exponent`` (default 2).
    phases : tuple of float, optional
        Cosine phase of each order, rad.
    name : str, optional
        Label.
    """

    type: ClassVar[str] = "propeller"
    periodic: ClassVar[bool] = True
    mean_is_load: ClassVar[bool] = True  # a [[load]] at the station replaces the mean

    at: str
    blades: int
    fractions: tuple
    rated_torque: float
    rated_speed: float
    exponent: float = 2.0
    phases: tuple = ()
    name: str = ""

    @classmethod
    def from_power(cls, at: str, blades: int, fractions, rated_power: float,
                   rated_speed: float, **kw) -> PropellerSource:
        """A propeller whose mean torque at the rated speed follows from its power.

        Parameters
        ----------
        at : str
            Propeller station.
        blades : int
            Number of blades.
        fractions : sequence of float
            Amplitudes of orders ``z, 2z ...`` as fractions of the mean torque.
        rated_power : float
            Power absorbed at ``rated_speed``, W (> 0).
        rated_speed : float
            Propeller speed, rad/s (> 0).
        **kw
            ``exponent``, ``phases``, ``name``.

        Returns
        -------
        PropellerSource
            With ``rated_torque = rated_power / rated_speed``.
        """
        if not rated_power > 0:
            raise _common.invalid("rated_power", f"rated_power must be positive, got "
                                  f"{rated_power}")
        if not rated_speed > 0:
            raise _common.invalid("rated_speed", "rated_speed must be positive")
        return cls(at, blades, tuple(fractions), rated_power / rated_speed, rated_speed,
                   **kw)

    def __post_init__(self):
        if int(self.blades) != self.blades or self.blades < 1:
            raise ModelError(f"blades must be a whole number >= 1, got {self.blades}")
        if not self.fractions or any(f < 0 for f in self.fractions):
            raise ModelError("fractions must be a non-empty list of numbers >= 0")
        if self.phases and len(self.phases) != len(self.fractions):
            raise ModelError("give one phase per fraction (or none)")
        if not self.rated_speed > 0:
            raise ModelError("rated_speed must be positive")

    def station_names(self) -> tuple[str, ...]:
        """Stations this source acts on."""
        return (self.at,)

    @property
    def orders(self) -> np.ndarray:
        """Blade-pass orders ``k z`` of the propeller speed."""
        return self.blades * np.arange(1, len(self.fractions) + 1, dtype=float)

    def mean_torque(self, speed) -> np.ndarray:
        """Mean propeller torque by the propeller law, N*m.

        Parameters
        ----------
        speed : array_like
            Propeller speed, rad/s.

        Returns
        -------
        numpy.ndarray
        """
        return self.rated_torque * (np.asarray(speed, float) / self.rated_speed) ** \
            self.exponent

    def harmonics(self, system, speeds) -> HarmonicLoad:
        """Evaluate on ``system`` at reference speeds ``speeds`` (rad/s).

        Parameters
        ----------
        system : System
            The assembled system.
        speeds : array_like
            Reference-shaft speeds, rad/s.

        Returns
        -------
        HarmonicLoad
            Orders ``k z * speed_ratio[at]``; mean torque as ``-mean`` (a load).
        """
        speeds = _common.as_speeds(speeds)
        where = f"excitation {self.name or self.type!r}"
        i = _common.station_index(system, self.at, where)
        r = _common.own_ratio(system, i, where)
        tm = self.mean_torque(r * speeds)
        ph = np.exp(1j * np.asarray(self.phases if self.phases else
                                    np.zeros(len(self.fractions))))
        col = tm[:, None] * (np.asarray(self.fractions) * ph)[None, :]
        return _common.load(system, speeds, self.orders, {i: col}, r, {i: -tm})

    def time_torque(self, angle, speed, mean: bool = True) -> np.ndarray:
        """Blade-pass torque (and the propeller's resisting mean) in the time domain, N*m.

        ``T_m(|speed|) sum_k f_k cos(k z angle + phase_k) - sign(speed) T_m(|speed|)``
        with the propeller law ``T_m`` at the actual speed.

        Parameters
        ----------
        angle : array_like
            Propeller-shaft angle, rad.
        speed : array_like
            Propeller-shaft speed, rad/s.
        mean : bool, optional
            Include the resisting mean torque (False when a load at the station
            states it, as for the harmonic analysis).

        Returns
        -------
        numpy.ndarray
        """
        w = np.asarray(speed, float)
        tm = self.mean_torque(np.abs(w))
        ph = np.asarray(self.phases if self.phases else np.zeros(len(self.fractions)))
        wave = np.cos(np.multiply.outer(np.asarray(angle, float), self.orders) + ph) @ \
            np.asarray(self.fractions, float)
        out = tm * wave
        return out - np.sign(w) * tm if mean else out


@register
@dataclass(frozen=True)
class RippleSource:
    """Torque ripple of an electric machine at fixed orders of its speed.

    Parameters
    ----------
    at : str
        Rotor station.
    orders : tuple of float
        Orders of the machine's speed (e.g. ``6 p`` for a PM machine with ``p`` pole
        pairs, or the slot number).
    amplitudes : tuple of float
        Amplitude of each order, N*m (fractions already multiplied by the rated
        torque when read from a file).
    phases : tuple of float, optional
        Cosine phases, rad.
    name : str, optional
        Label.
    """

    type: ClassVar[str] = "ripple"
    periodic: ClassVar[bool] = True

    at: str
    orders: tuple
    amplitudes: tuple
    phases: tuple = ()
    name: str = ""

    @classmethod
    def from_rated(cls, at: str, orders, fractions, rated_torque: float,
                   **kw) -> RippleSource:
        """Ripple whose amplitudes are fractions of a rated torque.

        Parameters
        ----------
        at : str
            Rotor station.
        orders : sequence of float
            Orders of the machine's speed.
        fractions : sequence of float
            Amplitude of each order as a fraction of ``rated_torque``.
        rated_torque : float
            N*m (> 0).
        **kw
            ``phases``, ``name``.

        Returns
        -------
        RippleSource
            Amplitudes ``fraction * rated_torque``, N*m.
        """
        return cls(at, tuple(orders), _common.of_rated(fractions, rated_torque), **kw)

    def __post_init__(self):
        if not self.orders:
            raise ModelError("give one amplitude per order")
        if len(self.orders) != len(self.amplitudes):
            raise _common.invalid("amplitudes", f"expected {len(self.orders)} values (one "
                                  f"per order), got {len(self.amplitudes)}")
        if any(o <= 0 for o in self.orders) or any(a < 0 for a in self.amplitudes):
            raise ModelError("orders must be positive and amplitudes >= 0")
        if self.phases and len(self.phases) != len(self.orders):
            raise ModelError("give one phase per order (or none)")

    def station_names(self) -> tuple[str, ...]:
        """Stations this source acts on."""
        return (self.at,)

    def harmonics(self, system, speeds) -> HarmonicLoad:
        """Evaluate on ``system`` at reference speeds ``speeds`` (rad/s).

        Parameters
        ----------
        system : System
            The assembled system.
        speeds : array_like
            Reference-shaft speeds, rad/s.

        Returns
        -------
        HarmonicLoad
        """
        speeds = _common.as_speeds(speeds)
        where = f"excitation {self.name or self.type!r}"
        i = _common.station_index(system, self.at, where)
        r = _common.own_ratio(system, i, where)
        ph = np.asarray(self.phases) if self.phases else np.zeros(len(self.orders))
        c = np.asarray(self.amplitudes, float) * np.exp(1j * ph)
        col = np.tile(c, (len(speeds), 1))
        return _common.load(system, speeds, np.asarray(self.orders, float), {i: col}, r)

    def time_torque(self, angle) -> np.ndarray:
        """``sum_k a_k cos(n_k angle + phase_k)`` in the time domain, N*m.

        Parameters
        ----------
        angle : array_like
            Angle of the machine's shaft, rad.

        Returns
        -------
        numpy.ndarray
        """
        ph = np.asarray(self.phases) if self.phases else np.zeros(len(self.orders))
        return np.cos(np.multiply.outer(np.asarray(angle, float),
                                        np.asarray(self.orders, float)) + ph) @ \
            np.asarray(self.amplitudes, float)
