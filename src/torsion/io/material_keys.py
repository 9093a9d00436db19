"""Model-file keys for materials and shaft pieces, and the shared readers of
:mod:`torsion.io.geometry_keys` (which re-exports every name here).
"""

from __future__ import annotations

from ..model.geometry import Material, Piece, material
from ..model.schema import PIECE_FIELDS
from .schema import read_fields
from .tables import SubTable, Table, call  # noqa: F401  (SubTable: re-exported)


# ------------------------------------------------------------------- materials
def read_material(t: Table, need_density: bool) -> Material | None:
    """``material`` or ``shear_modulus`` (+ ``density``) of a table, or None if absent.

    Parameters
    ----------
    t : Table
        The table.
    need_density : bool
        Refuse ``shear_modulus`` without ``density``.

    Returns
    -------
    Material or None
    """
    name = t.string("material", None)
    g = t.quantity("shear_modulus", "pressure", None, positive=True)
    rho = t.quantity("density", "density", None, positive=True)
    if name is not None:
        if g is not None:
            raise t.error("give 'material' or 'shear_modulus', not both", "shear_modulus")
        if rho is not None:
            raise t.error("'material' sets the density: give 'shear_modulus' and 'density' "
                          "instead of 'material' to use your own", "density")
        return call(t, material, name, at_key="material")
    if g is None:
        if rho is not None:
            raise t.error("needs 'shear_modulus' too (or use 'material')", "density")
        return None
    if need_density and rho is None:
        raise t.error("the shaft's own inertia needs 'density' (or use 'material', or set "
                      "'own_inertia = false')", "shear_modulus")
    return Material(g, rho, "given")


def _piece(t: Table) -> Piece:
    kw = read_fields(t, PIECE_FIELDS, None)
    kw.setdefault("end_diameter", kw["diameter"])
    kw.setdefault("end_inner_diameter", kw.get("inner_diameter", 0.0))
    return call(t, Piece, **kw)


def _make(t: Table, cls, kw: dict):
    """``cls(**kw)`` placed at ``t`` (:func:`~torsion.io.tables.call`, for the readers
    still calling it by this name)."""
    return call(t, cls, **kw)


def _need_material(t: Table, need_density: bool = False) -> Material:
    mat = read_material(t, need_density=need_density)
    if mat is None:
        raise t.error("needs 'material' or 'shear_modulus'", "material")
    return mat


def _write_piece(p: Piece) -> dict:
    out = {"length": p.length, "diameter": p.diameter}
    if p.inner_diameter:
        out["inner_diameter"] = p.inner_diameter
    if p.end_diameter != p.diameter:
        out["end_diameter"] = p.end_diameter
    if p.end_inner_diameter != p.inner_diameter:
        out["end_inner_diameter"] = p.end_inner_diameter
    return out
