"""A measured record named by a model file (``[[measurement]]``), compared with the model
in the report (docs/measurements.md), and the keys of its table (:data:`MEASUREMENT_FIELDS`,
read and written by :mod:`torsion.io.measurement_file`)."""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelError
from .schema.field import SourceField as F


@dataclass(frozen=True)
class Measurement:
    """A measured record named by the model file, compared in the report.

    Parameters
    ----------
    file : str
        The record, as written (relative to the model file's folder).
    station : str
        The station measured.
    orders : tuple of float
        Orders compared.
    signal : str
        The angle column.
    speed : str or None
        The speed column.
    tacho : str or None
        A tacho pulse column (instead of ``speed``; give one of them).
    pulses_per_rev : int
        Tacho pulses per revolution.
    signal_unit, speed_unit : str or None
        Units overriding the file's.
    label : str
        A name for the report.
    """

    file: str
    station: str
    orders: tuple
    signal: str
    speed: str | None = None
    tacho: str | None = None
    pulses_per_rev: int = 1
    signal_unit: str | None = None
    speed_unit: str | None = None
    label: str = ""

    def __post_init__(self):
        if (self.speed is None) == (self.tacho is None):
            msg = "give the speed as 'speed' (a column) or 'tacho' (a pulse column), one of them"
            exc = ModelError(f"measurement {self.file!r}, key 'speed': {msg}")
            exc.key, exc.bare = "speed", msg
            raise exc


#: The keys of a ``[[measurement]]`` table.
MEASUREMENT_FIELDS = (
    F("file", "string", "the record: CSV, WAV, TDMS or UFF 58, relative to the model "
      "file (read when the report is made, not when the model is loaded)"),
    F("station", "string", "a station of the model (checked when the model is loaded)"),
    F("orders", "numbers", "the orders compared", positive=True),
    F("signal", "string", "the measured angle's column (its unit must be an angle)"),
    F("speed", "string", "the speed column (with a unit); this or `tacho`",
      default_doc="none"),
    F("tacho", "string", "instead of `speed`: a tacho pulse column", default_doc="none"),
    F("pulses_per_rev", "integer", "the tacho's pulses per revolution", minimum=1),
    F("signal_unit", "string", "the signal's unit, overriding the file's",
      default_doc="the file's"),
    F("speed_unit", "string", "the speed's unit, overriding the file's",
      default_doc="the file's"),
    F("label", "string", "a name for the report section", default_doc="none"),
)
