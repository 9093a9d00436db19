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
    scenarios : tuple, optional
        Transient scenarios (``[[scenario]]``), each of its own name:
        :class:`torsion.model.scenario.Scenario`.
    measurements : tuple, optional
        Measured records compared in the report (``[[measurement]]``):
        :class:`torsion.io.measurement_file.Measurement`.
    rotor : object, optional
        The lateral rotor (``[[disk]]``, ``[[beam]]``, ``[[bearing]]``):
        :class:`torsion.rotor.parts.LateralRotor`, or None.
    """

    train: Train
    operating: Any = None
    excitations: tuple = ()
    damping: Any = None
    limits: tuple = ()
    source: str | None = field(default=None, compare=False)
    loads: tuple = ()
    scenarios: tuple = ()
    measurements: tuple = ()
    rotor: Any = None

    def __post_init__(self):
        names = [getattr(sc, "name", None) for sc in self.scenarios or ()]
        for j, n in enumerate(names):
            if n in names[:j]:
                from ..errors import ModelError

                msg = (f"a second scenario called {n!r} (the first is scenario "
                       f"#{names.index(n) + 1})")
                err = ModelError(msg)
                err.key, err.bare, err.index = "name", msg, ("scenario", j)
                raise err

    @property
    def name(self) -> str:
        """The model's name."""
        return self.train.name

    def scenario(self, name: str):
        """The scenario called ``name``.

        Parameters
        ----------
        name : str
            A ``[[scenario]]`` name.

        Returns
        -------
        torsion.model.scenario.Scenario

        Raises
        ------
        ModelError
            If there is no such scenario (with a did-you-mean and the list).
        """
        from ..errors import ModelError, did_you_mean

        for sc in self.scenarios:
            if sc.name == name:
                return sc
        names = [sc.name for sc in self.scenarios]
        if not names:
            raise ModelError(f"model {self.name!r} has no [[scenario]]: add one "
                             "(docs/model-format-scenario.md)")
        raise ModelError(f"model {self.name!r} has no scenario {name!r}"
                         f"{did_you_mean(name, names)}; scenarios: {', '.join(names)}")
