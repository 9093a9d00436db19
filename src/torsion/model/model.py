"""A Model: the Train plus what a model file says about how to analyse it."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .train import Train

FORMAT_VERSION = 1
"""The model-file format version this code writes and reads."""


@dataclass(frozen=True)
class Model:
    """What one model file holds.

    Parameters
    ----------
    train : Train
        The mass-elastic model.
    operating : object, optional
        Speeds analysed, operating range and required margin (``[operating]``);
        see :mod:`torsion.excitation`.
    excitations : tuple, optional
        Excitation sources (``[[excitation]]``).
    damping : object, optional
        System-level damping model (``[damping]``): Rayleigh or modal ratios.
    limits : tuple, optional
        Acceptance criteria (``[[limit]]``).
    source : str, optional
        The file it was read from (not part of equality).
    loads : tuple, optional
        Steady load torques (``[[load]]``): :class:`torsion.excitation.load.Load`.
    """

    train: Train
    operating: Any = None
    excitations: tuple = ()
    damping: Any = None
    limits: tuple = ()
    source: str | None = field(default=None, compare=False)
    loads: tuple = ()

    @property
    def name(self) -> str:
        """The model's name."""
        return self.train.name
