"""Helpers shared by the source modules: placing torques on stations of a system."""

from __future__ import annotations

import numpy as np

from ..errors import ModelError, did_you_mean
from .base import HarmonicLoad


def station_index(system, name: str, where: str) -> int:
    """Index of station ``name`` in ``system``, or a ModelError naming ``where``."""
    try:
        return system.stations.index(name)
    except ValueError:
        more = did_you_mean(name, system.stations)
        raise ModelError(f"{where}: no inertia is called {name!r}{more}") from None


def own_ratio(system, index: int, where: str) -> float:
    """Speed of station ``index`` over the reference speed (positive, finite)."""
    r = float(system.speed_ratio[index])
    if not np.isfinite(r) or r <= 0:
        raise ModelError(f"{where}: station {system.stations[index]!r} is not "
                         "connected to the reference shaft by shafts and gears, so its "
                         "speed is unknown")
    return r


def as_speeds(speeds) -> np.ndarray:
    """Speeds as a 1-D float array (rad/s); a ModelError for negative or NaN values."""
    s = np.atleast_1d(np.asarray(speeds, dtype=float))
    if s.ndim != 1:
        raise ModelError("speeds must be a 1-D array of rad/s")
    if not np.all(np.isfinite(s)) or np.any(s < 0):
        raise ModelError("speeds must be finite and not negative (rad/s)")
    return s


def load(system, speeds: np.ndarray, orders_own: np.ndarray, columns: dict,
         ratio: float, mean: dict | None = None, label: str = "") -> HarmonicLoad:
    """Build a HarmonicLoad from per-station amplitude arrays.

    Parameters
    ----------
    system : System
        The assembled system (its stations fix the last axis).
    speeds : numpy.ndarray, shape (n_s,)
        Reference speeds, rad/s.
    orders_own : numpy.ndarray, shape (n_o,)
        Orders of the speed of the shaft the source sits on.
    columns : dict
        Station index -> complex array (n_s, n_o), N*m; several entries for the same
        station are summed.
    ratio : float
        Speed of the source's shaft over the reference speed: reference orders are
        ``orders_own * ratio``.
    mean : dict, optional
        Station index -> mean torque array (n_s,), N*m.
    label : str, optional
        Unused (kept for symmetry with the result labels).

    Returns
    -------
    HarmonicLoad
    """
    n_st = len(system.stations)
    tq = np.zeros((len(speeds), len(orders_own), n_st), dtype=complex)
    for i, col in columns.items():
        tq[:, :, i] += col
    m = None
    if mean:
        m = np.zeros((len(speeds), n_st))
        for i, v in mean.items():
            m[:, i] += v
    return HarmonicLoad(np.asarray(speeds, float), np.asarray(orders_own, float) * ratio,
                        tq, tuple(system.stations), m)


def invalid(key: str, message: str) -> ModelError:
    """A ModelError about the field ``key`` (the file reader names that key).

    Parameters
    ----------
    key : str
        The field (and model-file key) at fault.
    message : str
        What is wrong.

    Returns
    -------
    ModelError
        With ``key`` as an attribute.
    """
    err = ModelError(message)
    err.key = key
    return err


def of_rated(values, rated: float) -> tuple[float, ...]:
    """Fractions of a rated value as absolute values: ``fraction * rated``.

    Parameters
    ----------
    values : sequence of float
        Fractions (1 = the rated value).
    rated : float
        The rated value (e.g. a rated torque, N*m), > 0.

    Returns
    -------
    tuple of float
    """
    if not rated > 0:
        raise invalid("rated_torque", f"rated_torque must be positive, got {rated}")
    return tuple(float(v) * rated for v in values)
