"""Speed-dependent stiffness: elements whose stiffness grows with the running speed.

A shaft with ``speed_stiffness`` (:class:`torsion.model.parts.Shaft`; the spring of a
centrifugal pendulum absorber, :mod:`torsion.model.pendulum`) has

    k(Omega) = stiffness + speed_stiffness * (r_from * Omega)^2,

``Omega`` the reference station's speed (rad/s) and ``r_from`` the speed ratio of its
``from`` station.  The assembled :class:`~torsion.assembly.system.System` holds the
standstill value ``stiffness``; the analyses that run at a speed evaluate the law:

* the forced response adds ``speed_stiffness (r Omega)^2`` to each speed's element
  stiffness (:func:`add_speed_stiffness`, vectorised over the speeds; the elements are
  among the forced response's frequency-dependent ones);
* the Campbell diagram and the natural modes at a speed solve the system linearised at
  that speed (:func:`system_at_speed`: the train re-assembled with the elements'
  stiffness frozen at ``k(Omega)``);
* :func:`modal_speed` is the speed at which a model's modes are reported;
* the time-domain integrator (method ``bdf``) does not use the law: it integrates a
  pendulum absorber's exact large-swing dynamics at the running speed
  (:mod:`torsion.analysis.transient.pendulum`; the linear methods refuse it).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..errors import ModelError


def has_speed_stiffness(train_or_system) -> bool:
    """True if any shaft has a speed-dependent stiffness.

    Parameters
    ----------
    train_or_system : Train or System
        A System answers from :func:`speed_elements` (found once per system); a Train
        looks at its shafts.

    Returns
    -------
    bool
    """
    if hasattr(train_or_system, "stations"):
        return bool(speed_elements(train_or_system))
    return any(getattr(s, "speed_stiffness", 0.0) for s in train_or_system.shafts)


def speed_elements(system) -> list[tuple[int, float]]:
    """``[(element index, speed_stiffness * r_from**2)]`` of the speed-dependent elements.

    Parameters
    ----------
    system : System

    Returns
    -------
    list of (int, float)
        ``k_e(Omega) = stiffness_e + coefficient * Omega**2`` with ``Omega`` the
        reference speed, rad/s (empty when there are none).  Found once per system (one
        pass over the shafts, kept with the system's element data).
    """
    made = system._element_data
    hit = made.get("speed_elements")
    if hit is not None and hit[0] is system.train:
        return hit[1]
    out = []
    for s in system.train.shafts:
        ks = getattr(s, "speed_stiffness", 0.0)
        if not ks:
            continue
        e = system.element_index(s.name)
        i = system.station_index(s.from_) if s.from_ != "ground" else \
            system.station_index(s.to)
        r = float(system.speed_ratio[i])
        out.append((e, float(ks) * r * r))
    made["speed_elements"] = (system.train, out)
    return out


def add_speed_stiffness(k: np.ndarray, elements, speed: np.ndarray) -> np.ndarray:
    """Element stiffness at each row's speed: ``k[:, e] += c_e * speed**2``.

    Parameters
    ----------
    k : numpy.ndarray, shape (N, n_elements)
        Element stiffness of each row (changed in place when writable).
    elements : list of (int, float)
        :func:`speed_elements`.
    speed : numpy.ndarray, shape (N,)
        Reference speed of each row, rad/s.

    Returns
    -------
    numpy.ndarray
        ``k`` with the speed terms.
    """
    if not elements:
        return k
    if not k.flags.writeable:
        k = k.copy()
    s2 = np.asarray(speed, float) ** 2
    for e, c in elements:
        k[:, e] += c * s2
    return k


def train_at_speed(train, speed: float, speed_ratio=None):
    """The train with every speed-dependent stiffness frozen at ``speed``.

    Parameters
    ----------
    train : Train
    speed : float
        Reference speed, rad/s (>= 0).
    speed_ratio : dict, optional
        Station -> speed ratio (default: from :func:`~torsion.assembly.system.assemble`).

    Returns
    -------
    Train
        The same train when it has no speed-dependent element.
    """
    if not has_speed_stiffness(train):
        return train
    s = float(speed)
    if not (np.isfinite(s) and s >= 0):
        raise ModelError(f"speed must be a finite speed >= 0 rad/s, got {speed!r}")
    if speed_ratio is None:
        from .system import assemble

        sy = assemble(train)
        speed_ratio = dict(zip(sy.stations, sy.speed_ratio, strict=True))
    shafts = list(train.shafts)
    for k, sh in enumerate(shafts):
        ks = getattr(sh, "speed_stiffness", 0.0)
        if ks:
            end = sh.from_ if sh.from_ != "ground" else sh.to
            w = float(speed_ratio[end]) * s
            shafts[k] = dataclasses.replace(sh, stiffness=sh.stiffness + ks * w * w,
                                            speed_stiffness=0.0)
    return train.replace(shafts=tuple(shafts))   # the parts as they are at that speed


def system_at_speed(system, speed: float):
    """The system linearised at one reference speed.

    Parameters
    ----------
    system : System
        ``assemble(train, damping)``.
    speed : float
        Reference speed, rad/s (>= 0; at 0 a pendulum absorber swings freely: a
        zero-frequency mode).

    Returns
    -------
    System
        ``system`` itself without speed-dependent elements; else the train re-assembled
        with their stiffness at ``speed`` (same system damping).
    """
    train = system.train
    if not has_speed_stiffness(system):
        return system
    from .system import assemble

    ratio = dict(zip(system.stations, system.speed_ratio, strict=True))
    return assemble(train_at_speed(train, speed, ratio), system.damping)


def modal_speed(model, operating=None, system=None) -> float | None:
    """The reference speed at which a model's natural modes are reported.

    Parameters
    ----------
    model : Model
    operating : Operating, optional
        Default ``model.operating``.
    system : System, optional
        ``assemble(model.train)``, if at hand (answers without a pass over the shafts).

    Returns
    -------
    float or None
        None when the train has no speed-dependent element (its modes do not depend
        on the speed); else the top of the operating range, or of the sweep without a
        range, or 0 (standstill) without ``[operating]``, rad/s.
    """
    if not has_speed_stiffness(model.train if system is None else system):
        return None
    op = model.operating if operating is None else operating
    if op is None:
        return 0.0
    if getattr(op, "range", None) is not None:
        return float(op.range[1])
    return float(op.sweep[1])


def at_speed_option(model, system, text=None):
    """The speed of ``torsion modes --speed`` and the system linearised there.

    Parameters
    ----------
    model : Model
    system : System
        ``assemble(model.train, damping)``.
    text : str, optional
        The option's value (rad/s, or with a unit: ``"3000 rpm"``).

    Returns
    -------
    speed : float or None
        rad/s; :func:`modal_speed` without ``text`` (None: nothing depends on it).
    system : System
        At that speed.

    Raises
    ------
    AnalysisError
        For ``text`` on a model whose torsional modes do not depend on the speed.
    """
    if text is None:
        speed = modal_speed(model, system=system)
    else:
        if not has_speed_stiffness(system):
            from ..errors import AnalysisError

            raise AnalysisError("--speed is for --lateral, or for a model with a "
                                "speed-dependent stiffness (a [[pendulum_absorber]]): the "
                                "torsional modes of this model do not depend on speed")
        from ..units import to_si

        speed = to_si(text, "speed", "--speed")
        if not speed >= 0.0 or speed == float("inf"):   # the option as typed, not in SI
            from ..errors import ModelError

            raise ModelError(f"--speed: must be a finite speed >= 0, got {text!r}")
    return speed, (system if speed is None else system_at_speed(system, speed))
