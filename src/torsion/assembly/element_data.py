"""What :func:`torsion.assembly.system.assemble` makes of the elements once, with the
matrices: their arrays, names and kinds, the stress factors, and the parts with damping
laws (``System._element_data``), so that no analysis passes over the ``Element``
objects or the parts again."""

from __future__ import annotations

import math

import numpy as np


def make_element_data(train, elements, frm, to, k, c_rel) -> dict:
    """The element data of :func:`~torsion.assembly.system.assemble`.

    Parameters
    ----------
    train : Train
        The model.
    elements : list of Element
        Its elements (shafts first, in model order, then flexible meshes).
    frm, to : list of int
        Station index of each element's ends (-1: ground).
    k, c_rel : numpy.ndarray
        Element stiffness (N*m/rad) and relative damping (N*m*s/rad).

    Returns
    -------
    dict
        ``"arrays"`` (as ``System.element_arrays``), ``"names"``, ``"kinds"``,
        ``"station_laws"``, ``"law_shafts"`` and ``"stress_factor"``.
    """
    ne = len(elements)
    return {
        "arrays": {"from": np.array(frm, dtype=int), "to": np.array(to, dtype=int),
                   "ratio": np.fromiter((e.ratio for e in elements), float, ne),
                   "stiffness": k.copy(), "damping": c_rel.copy()},
        "names": tuple(e.name for e in elements),
        "kinds": tuple(e.kind for e in elements),
        # what the forced response reads off the parts (once here, not per analysis):
        # the stations with a damping law, the shafts with a law or a dynamic table
        # (the candidates for frequency-dependent elements) and the stress factors
        "station_laws": tuple((i, p.damping_law) for i, p in enumerate(train.inertias)
                              if getattr(p, "damping_law", None) is not None),
        "law_shafts": tuple(p for p in train.shafts
                            if p.damping_law is not None or p.dynamic_table is not None),
        "stress_factor": _stress_factors(train.shafts, ne)}


def _stress_factors(shafts, ne: int) -> np.ndarray:
    """``scf / Zp`` of every element, 1/m^3 (NaN for meshes and shafts without
    diameter): the shafts are the first elements, in model order.  Zp as
    ``Shaft.polar_modulus`` computes it, pi (D^4 - d^4) / (16 D), written out (scalar
    pow, so the same numbers; no property call per shaft)."""
    factor = np.full(ne, np.nan)
    nan, pi = float("nan"), math.pi
    factor[:len(shafts)] = [
        nan if (d := p.diameter) is None
        else p.scf / (pi * (d**4 - p.inner_diameter**4) / (16.0 * d)) for p in shafts]
    return factor


def derived(system, name: str, deps: tuple, make, key=None):
    """A value derived from parts of a system, made once and kept with it.

    Kept in ``system._element_data["derived"]`` (a copy made by
    :func:`dataclasses.replace` shares it) together with the objects it was made from
    (``deps``, compared by identity) and ``key`` (compared by equality): a system whose
    matrices or element arrays are other objects (a changed copy) makes its own.

    Parameters
    ----------
    system : System
        The assembled system.
    name : str
        What the value is.
    deps : tuple
        The objects it is made from (arrays, matrices, the train), by identity.
    make : callable
        ``make()`` makes the value (not to be changed by its users).
    key : hashable, optional
        Further inputs, by equality.
    """
    store = system._element_data.setdefault("derived", {})
    got = store.get(name)
    if (got is not None and got[1] == key and len(got[0]) == len(deps)
            and all(a is b for a, b in zip(got[0], deps, strict=True))):
        return got[2]
    value = make()
    store[name] = (tuple(deps), key, value)
    return value
