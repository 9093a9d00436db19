"""Operating conditions of a model: the ``[operating]`` table.

``sweep`` is the speed range analysed (Campbell diagram, forced response), ``range``
the continuous operating range the separation margins are measured from, ``margin``
the required separation in percent.  All speeds are of the reference shaft, rad/s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError

#: Default number of speeds in the sweep grid.
DEFAULT_POINTS = 601

#: Default required separation margin, percent (API 617/618/684 practice).
DEFAULT_MARGIN = 10.0


@dataclass(frozen=True)
class Operating:
    """Speeds analysed and the operating range.

    Parameters
    ----------
    sweep : tuple of float
        ``(lo, hi)`` reference-shaft speeds analysed, rad/s.
    range : tuple of float or None
        ``(lo, hi)`` continuous operating range, rad/s (``lo == hi`` for a
        constant-speed machine); ``None`` if not given.
    margin : float
        Required separation margin, percent.
    points : int
        Number of speeds in :meth:`speed_grid`.
    orders : tuple of float or None
        Orders to show and check (of the reference speed); ``None``: the orders the
        excitation sources produce.
    """

    sweep: tuple[float, float]
    range: tuple[float, float] | None = None
    margin: float = DEFAULT_MARGIN
    points: int = DEFAULT_POINTS
    orders: tuple[float, ...] | None = None

    def __post_init__(self):
        from ._common import invalid

        lo, hi = (float(x) for x in self.sweep)
        if not (np.isfinite(lo) and np.isfinite(hi)) or lo < 0 or hi <= lo:
            raise invalid("sweep", f"expected [low, high] with 0 <= low < high, got "
                          f"{_rpm(self.sweep)}")
        object.__setattr__(self, "sweep", (lo, hi))
        if self.range is not None:
            a, b = (float(x) for x in self.range)
            if not (np.isfinite(a) and np.isfinite(b)) or a <= 0 or b < a:
                raise invalid("range", f"expected [low, high] with 0 < low <= high, got "
                              f"{_rpm(self.range)}")
            object.__setattr__(self, "range", (a, b))
        if not np.isfinite(self.margin) or self.margin < 0:
            raise invalid("margin", f"operating margin must be a percentage >= 0, got "
                          f"{self.margin}")
        object.__setattr__(self, "margin", float(self.margin))
        if int(self.points) != self.points or self.points < 2:
            raise ModelError(f"operating points must be a whole number >= 2, got "
                             f"{self.points}")
        object.__setattr__(self, "points", int(self.points))
        if self.orders is not None:
            o = tuple(float(x) for x in self.orders)
            if not o or any(not np.isfinite(x) or x <= 0 for x in o):
                raise ModelError(f"operating orders must be positive numbers, got "
                                 f"{self.orders}")
            object.__setattr__(self, "orders", o)

    def speed_grid(self) -> np.ndarray:
        """The sweep as ``points`` evenly spaced speeds, rad/s.

        Returns
        -------
        numpy.ndarray, shape (points,)
            Reference-shaft speeds from ``sweep[0]`` to ``sweep[1]``, rad/s.
        """
        return np.linspace(self.sweep[0], self.sweep[1], self.points)

    def replace(self, **changes) -> Operating:
        """A copy with some fields changed.

        Parameters
        ----------
        **changes
            Field values to change (``sweep``, ``range``, ``margin``, ``points``,
            ``orders``).

        Returns
        -------
        Operating
        """
        from dataclasses import replace

        return replace(self, **changes)


def _rpm(pair) -> str:
    """A pair of speeds (rad/s) as text in rpm, for messages."""
    return " to ".join(f"{float(x) * 30 / np.pi:g}" for x in pair) + " rpm"
