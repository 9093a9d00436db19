"""System-level damping (the ``[damping]`` table): :class:`RayleighDamping` and
:class:`ModalDamping`.

Described in :mod:`torsion.assembly.damping`, which re-exports every name here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import AnalysisError, ModelError


@dataclass(frozen=True)
class RayleighDamping:
    """System damping ``C = alpha M + beta K``.

    Parameters
    ----------
    alpha : float
        Mass-proportional factor, 1/s.
    beta : float
        Stiffness-proportional factor, s.
    ratios : tuple of float, optional
        If the user gave two damping ratios ...
    frequencies : tuple of float, optional
        ... at two frequencies (rad/s), kept for saving the model back.
    """

    alpha: float
    beta: float
    ratios: tuple[float, ...] = ()
    frequencies: tuple[float, ...] = ()

    type = "rayleigh"

    @classmethod
    def from_ratios(cls, ratios, frequencies) -> RayleighDamping:
        """Rayleigh factors giving damping ratios ``ratios`` at ``frequencies``.

        Solves ``zeta_i = alpha / (2 w_i) + beta w_i / 2`` for the two frequencies.

        Parameters
        ----------
        ratios : sequence of two floats
            Damping ratios (dimensionless).
        frequencies : sequence of two floats
            Distinct positive frequencies, rad/s.

        Returns
        -------
        RayleighDamping
        """
        (z1, z2), (w1, w2) = ratios, frequencies
        if not (w1 > 0 and w2 > 0) or w1 == w2:
            raise ModelError("Rayleigh damping needs two distinct positive frequencies")
        a = np.array([[1 / (2 * w1), w1 / 2], [1 / (2 * w2), w2 / 2]])
        alpha, beta = np.linalg.solve(a, [z1, z2])
        if alpha < 0 or beta < 0:
            raise ModelError(
                f"the ratios {z1:g} and {z2:g} at {w1 / 2 / math.pi:g} and "
                f"{w2 / 2 / math.pi:g} Hz give a negative Rayleigh factor (alpha={alpha:g}, "
                f"beta={beta:g}), which would add energy; choose other ratios")
        return cls(float(alpha), float(beta), (float(z1), float(z2)), (float(w1), float(w2)))

    def ratio(self, omega):
        """Damping ratio ``alpha/(2 w) + beta w / 2`` of a mode.

        Parameters
        ----------
        omega : float or numpy.ndarray
            Natural frequency of the mode, rad/s.

        Returns
        -------
        float or numpy.ndarray
            Dimensionless ratio.
        """
        omega = np.asarray(omega, dtype=float)
        return self.alpha / (2 * omega) + self.beta * omega / 2


@dataclass(frozen=True)
class ModalDamping:
    """Damping ratios of the undamped elastic modes.

    Parameters
    ----------
    ratio : float or None
        The ratio of every elastic mode not listed in ``ratios``.
    ratios : tuple of float
        Ratios of the lowest elastic modes, in rising frequency.
    """

    ratio: float | None = None
    ratios: tuple[float, ...] = ()

    type = "modal"

    def __post_init__(self):
        if self.ratio is None and not self.ratios:
            raise ModelError("modal damping needs 'ratio' or 'ratios'")
        for z in ((self.ratio,) if self.ratio is not None else ()) + tuple(self.ratios):
            if not (0 <= z < 1):
                raise ModelError(f"modal damping ratios must be in [0, 1), got {z}")

    def ratios_for(self, n_modes: int) -> np.ndarray:
        """Ratio of each of ``n_modes`` elastic modes.

        Parameters
        ----------
        n_modes : int
            Number of elastic modes of the system.

        Returns
        -------
        numpy.ndarray
            Dimensionless ratios.
        """
        z = list(self.ratios[:n_modes])
        if len(z) < n_modes:
            if self.ratio is None:
                raise AnalysisError(
                    f"[damping] type='modal' lists {len(self.ratios)} ratios but the model "
                    f"has {n_modes} elastic modes: add 'ratio' for the remaining modes or "
                    "list them all")
            z += [self.ratio] * (n_modes - len(z))
        return np.asarray(z, dtype=float)


SystemDamping = RayleighDamping | ModalDamping
