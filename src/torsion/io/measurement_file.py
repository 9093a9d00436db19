"""``[[measurement]]`` tables: measured records the report compares with the model.

The keys are declared in :data:`torsion.model.measurement.MEASUREMENT_FIELDS` (an example
table in docs/measurements.md); the record itself is read when the report is made, not
when the model is loaded: the checks here are the keys, their types, the station and
the orders.
"""

from __future__ import annotations

from ..errors import did_you_mean
from ..model.measurement import MEASUREMENT_FIELDS, Measurement  # noqa: F401  (re-exported)
from .schema import keys, read_table, write_fields
from .tables import Table

#: Every key of a ``[[measurement]]`` table.
MEASUREMENT_KEYS = keys(MEASUREMENT_FIELDS)


def read_measurements(tables: list[Table], train) -> tuple:
    """The ``[[measurement]]`` tables of a model file.

    Parameters
    ----------
    tables : list of Table
        The tables.
    train : Train
        The model's train (its stations are checked).
    """
    out = []
    for t in tables:
        m = read_table(t, MEASUREMENT_FIELDS, Measurement)
        if m.station not in train.station_names:
            raise t.error(f"no station {m.station!r}"
                          f"{did_you_mean(m.station, train.station_names)}", "station")
        out.append(m)
    return tuple(out)


def write_measurements(measurements) -> list[dict]:
    """``[[measurement]]`` tables of the model writer.

    Parameters
    ----------
    measurements : sequence of Measurement
        The measurements.
    """
    return [{**write_fields(m, MEASUREMENT_FIELDS),    # whole orders as integers
             "orders": [int(o) if float(o).is_integer() else o for o in m.orders]}
            for m in measurements]
