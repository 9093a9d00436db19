"""``[[measurement]]`` tables (docs/measurements.md), declared in ``MEASUREMENT_FIELDS`` of
:mod:`torsion.model.measurement`; the record itself is read when the report is made."""

from __future__ import annotations

from ..errors import did_you_mean
from ..model.measurement import MEASUREMENT_FIELDS, Measurement
from .schema import read_table, write_fields
from .tables import Table


def _read_measurement(t: Table, train) -> Measurement:
    """A ``[[measurement]]`` table (its station checked in ``train``)."""
    m = read_table(t, MEASUREMENT_FIELDS, Measurement)
    if m.station not in train.station_names:
        raise t.error(f"no station {m.station!r}"
                      f"{did_you_mean(m.station, train.station_names)}", "station")
    return m


def _write_measurements(measurements) -> list[dict]:
    """The ``[[measurement]]`` tables of Measurements."""
    return [{**write_fields(m, MEASUREMENT_FIELDS),    # whole orders as integers
             "orders": [int(o) if float(o).is_integer() else o for o in m.orders]}
            for m in measurements]
