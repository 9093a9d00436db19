"""Damping keys of a model file: ``[[shaft]]`` relative damping, ``[[inertia]]`` cylinder
damping and the system-level ``[damping]`` table.  Documented in
``docs/model-format-damping.md``; the models themselves live in
:mod:`torsion.model.damping`.

Conflicting inputs (two laws for one element, a key of the other ``[damping]`` type, a
reference frequency for a plain coefficient) are errors: nothing is guessed.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelFileError
from ..model.damping import (
    DampingLaw,
    DynamicTable,
    MaxwellElement,
    ModalDamping,
    PropellerDamping,
    RayleighDamping,
    cylinder_damping,
)
from ..model.schema.damping import (
    CYLINDER_DAMPING,
    DAMPING_SCHEMA,
    PROPELLER_DAMPING,
    SHAFT_DAMPING,
)
from ..units import si_text
from .schema import one_of, read_inline, read_source, together, write_source
from .tables import Table, call

_RATIO_LAWS = ("relative_damping", "dynamic_magnifier", "loss_factor")
_TABLE_DAMPING = {"table_damping": "damping", "table_relative_damping": "relative_damping",
                  "table_dynamic_magnifier": "dynamic_magnifier",
                  "table_loss_factor": "loss_factor"}

#: The damping keys a ``[[shaft]]`` may hold (for naming unknown keys first).
SHAFT_DAMPING_KEYS = frozenset(f.key for f in SHAFT_DAMPING)
#: The damping keys an ``[[inertia]]`` may hold.
INERTIA_DAMPING_KEYS = frozenset(("damping", "cylinder_damping", "propeller_damping"))


@dataclass(frozen=True)
class ShaftDamping:
    """What the damping keys of one ``[[shaft]]`` say.

    Attributes
    ----------
    coefficient : float
        Constant viscous coefficient for the assembled damping matrix, N*m*s/rad (a
        ratio law with a fixed reference frequency is resolved into it).
    law : DampingLaw or None
        The ratio law as given (kept for saving and for frequency-dependent use).
    table : DynamicTable or None
        Frequency-dependent stiffness/damping.
    """

    coefficient: float = 0.0
    law: DampingLaw | None = None
    table: DynamicTable | None = None

    @property
    def is_zero(self) -> bool:
        """True if the element has no damping of any kind."""
        law_zero = self.law is None or self.law.eta == 0
        tab_zero = self.table is None or getattr(self.table, "damping_kind", 1) is None
        return self.coefficient == 0 and law_zero and tab_zero


def shaft_damping(t: Table, stiffness: float) -> ShaftDamping:
    """Read the relative damping keys of a ``[[shaft]]`` (or coupling).

    Parameters
    ----------
    t : Table
        The ``[[shaft]]`` table being read.
    stiffness : float
        Its nominal stiffness, N*m/rad.

    Returns
    -------
    ShaftDamping
        Keys (:data:`~torsion.model.schema.damping.SHAFT_DAMPING`): ``damping``
        (N*m*s/rad), ``relative_damping`` (psi), ``dynamic_magnifier`` (M),
        ``loss_factor`` (eta) or one ``table_*`` damping -- at most one -- with
        ``damping_frequency`` (``"excitation"``, the default, or a frequency); the table
        keys ``table_frequency`` with ``table_stiffness`` and/or a table damping; or a
        Maxwell element ``maxwell_stiffness`` with ``maxwell_damping``.
    """
    given = one_of(t, ("damping", *_RATIO_LAWS, *_TABLE_DAMPING))
    key = given[0] if given else None
    table = None
    if t.has("table_frequency") or t.has("table_stiffness") or key in _TABLE_DAMPING:
        if not t.has("table_frequency"):
            raise t.error("is needed with the other table_* keys (the frequencies of the "
                          "table)", "table_frequency")
        if not (t.has("table_stiffness") or key in _TABLE_DAMPING):
            raise t.error("a table needs 'table_stiffness' and/or one table damping key",
                          "table_frequency")
        kw = read_source(t, SHAFT_DAMPING[5:10], None)
        kind = _TABLE_DAMPING.get(key)
        table = call(t, DynamicTable, kw["table_frequency"], kw.get("table_stiffness"),
                     kind, kw.get(key), at_key="table_frequency")
        key = None if kind else key
    if together(t, ("maxwell_stiffness", "maxwell_damping"),
                " (a spring in series with a dashpot)"):
        if table is not None:
            raise t.error("give a frequency table or a Maxwell element, not both",
                          "maxwell_stiffness")
        table = MaxwellElement(**read_source(t, SHAFT_DAMPING[10:], None))
    freq = None
    if t.has("damping_frequency"):
        if key in (None, "damping"):
            raise t.error("is only used with 'relative_damping', 'dynamic_magnifier' or "
                          "'loss_factor' (a damping coefficient needs no frequency)",
                          "damping_frequency")
        if t.raw("damping_frequency") != "excitation":
            freq = t.quantity("damping_frequency", "frequency", positive=True)
    if key is None:
        return ShaftDamping(0.0, None, table)
    value = read_source(t, SHAFT_DAMPING[:4], None)[key]
    if key == "damping":
        return ShaftDamping(value, None, table)
    law = call(t, DampingLaw, key, value, freq, at_key=key)
    if freq is None:
        return ShaftDamping(0.0, law, table)
    k_ref = stiffness
    if isinstance(table, DynamicTable) and table.stiffness is not None:
        k_ref = float(call(t, table.dynamic, [freq], stiffness, t.name or "shaft",
                           at_key="damping_frequency", catch=Exception)[0][0])
    return ShaftDamping(law.coefficient(k_ref), law, table)


def station_damping(t: Table) -> float:
    """Absolute damping of an ``[[inertia]]``: ``damping`` or ``cylinder_damping``.

    Parameters
    ----------
    t : Table
        The ``[[inertia]]`` table being read.

    Returns
    -------
    float
        N*m*s/rad.  ``cylinder_damping = {coefficient = "3.9e-8 N*m*s/rad/mm^3",
        bore = "86 mm", stroke = "86 mm"}`` gives ``coefficient * bore * stroke^2``
        (seed 001 Eq. 4; the coefficient is empirical and must carry its units).
    """
    given = one_of(t, ("damping", "cylinder_damping", "propeller_damping"))
    if given == ["propeller_damping"]:
        return 0.0
    if given == ["cylinder_damping"]:
        return cylinder_damping(**read_inline(t, "cylinder_damping", CYLINDER_DAMPING))
    return t.quantity("damping", "damping", 0.0, minimum=0.0)


def station_law(t: Table) -> PropellerDamping | None:
    """Speed-dependent absolute damping of an ``[[inertia]]``, if given.

    Parameters
    ----------
    t : Table
        The ``[[inertia]]`` table being read (after :func:`station_damping`).

    Returns
    -------
    PropellerDamping or None
        From ``propeller_damping = {torque = "120 kN*m", speed = "110 rpm",
        exponent = 2}`` (rated load torque and station speed; exponent default 2).
    """
    if not t.has("propeller_damping"):
        return None
    return read_inline(t, "propeller_damping", PROPELLER_DAMPING, PropellerDamping)


def write_station_damping(inertia) -> dict:
    """The speed-dependent damping keys of an Inertia (SI numbers).

    Parameters
    ----------
    inertia : Inertia
        The part.

    Returns
    -------
    dict
        ``{"propeller_damping": {...}}`` or ``{}``.
    """
    law = getattr(inertia, "damping_law", None)
    if law is None:
        return {}
    return {"propeller_damping": {"torque": law.torque, "speed": si_text(law.speed, "speed"),
                                  "exponent": law.exponent}}


# ------------------------------------------------------------------- [damping] table
_RAYLEIGH_KEYS = tuple(f.key for f in DAMPING_SCHEMA["damping.rayleigh"][1:])
_MODAL_KEYS = tuple(f.key for f in DAMPING_SCHEMA["damping.modal"][1:])
#: Every key the ``[damping]`` table may hold (declared in
#: :data:`torsion.model.schema.DAMPING_SCHEMA`).
DAMPING_TABLE_KEYS = frozenset(("type", *_RAYLEIGH_KEYS, *_MODAL_KEYS))


def read_damping(data: dict, source: str, lines) -> RayleighDamping | ModalDamping | None:
    """Read the ``[damping]`` table (system-level damping), if present.

    Parameters
    ----------
    data : dict
        The parsed model file.
    source : str
        File name for messages.
    lines : dict
        Header line numbers (from :func:`torsion.io.tables.header_lines`).

    Returns
    -------
    RayleighDamping, ModalDamping or None
    """
    if "damping" not in data:
        return None
    raw = data["damping"]
    if isinstance(raw, list):
        raise ModelFileError(f"{source}: 'damping' must be a single table: write "
                             "[damping], not [[damping]]")
    t = Table(raw, "damping", None, source, (lines.get("damping") or [None])[0],
              keys=DAMPING_TABLE_KEYS)
    kind = t.string("type", choices=("rayleigh", "modal"))
    other = _MODAL_KEYS if kind == "rayleigh" else _RAYLEIGH_KEYS
    mine = _RAYLEIGH_KEYS if kind == "rayleigh" else _MODAL_KEYS
    for key in t.data:
        if key in other and key not in mine:
            raise t.error(f"belongs to a [damping] of another type, not type={kind!r} "
                          f"(keys here: type, {', '.join(mine)})", key)
    if kind == "modal":
        empty = t.raw("ratios", None) == []     # accepted, with 'ratio'
        if not t.has("ratio") and (empty or not t.has("ratios")):
            raise t.error("type='modal' needs 'ratio' (every mode) and/or 'ratios' "
                          "(the lowest modes in rising frequency)", "ratio")
        kw = read_source(t, DAMPING_SCHEMA["damping.modal"], ModalDamping,
                         skip=("ratios",) if empty else ())
        out = call(t, ModalDamping, **kw)
    else:
        ab = [k for k in ("alpha", "beta") if t.has(k)]
        rf = [k for k in ("ratios", "frequencies") if t.has(k)]
        if ab and rf:
            raise t.error(f"give 'alpha'/'beta' or 'ratios'/'frequencies', not both "
                          f"({ab[0]!r} and {rf[0]!r})", rf[0])
        if together(t, ("ratios", "frequencies")):
            kw = read_source(t, DAMPING_SCHEMA["damping.rayleigh"], None)
            out = call(t, RayleighDamping.from_ratios, kw["ratios"], kw["frequencies"])
        elif not ab:
            raise t.error("type='rayleigh' needs 'alpha' and/or 'beta', or 'ratios' with "
                          "'frequencies'", "type")
        else:
            out = RayleighDamping(**{"alpha": 0.0, "beta": 0.0, **read_source(
                t, DAMPING_SCHEMA["damping.rayleigh"], None)})
    t.finish()
    return out


# ------------------------------------------------------------------------ writing
def write_shaft_damping(shaft) -> dict:
    """The damping keys of a Shaft as model-file values (SI numbers).

    Parameters
    ----------
    shaft : Shaft
        The part.

    Returns
    -------
    dict
        Keys to merge into its ``[[shaft]]`` table (empty for no damping).
    """
    out: dict = {}
    law = getattr(shaft, "damping_law", None)
    tab = getattr(shaft, "dynamic_table", None)
    if law is not None:
        out[law.kind] = law.value
        if law.frequency is not None:
            out["damping_frequency"] = si_text(law.frequency, "frequency")
    elif shaft.damping:
        out["damping"] = shaft.damping
    if isinstance(tab, MaxwellElement):
        out["maxwell_stiffness"] = tab.stiffness
        out["maxwell_damping"] = tab.damping
    elif tab is not None:
        out["table_frequency"] = [si_text(f, "frequency") for f in tab.frequency]
        if tab.stiffness is not None:
            out["table_stiffness"] = list(tab.stiffness)
        if tab.damping_kind is not None:
            key = {v: k for k, v in _TABLE_DAMPING.items()}[tab.damping_kind]
            out[key] = list(tab.damping)
    return out


def write_damping(damping) -> dict:
    """The ``[damping]`` table of a system-level damping model.

    Parameters
    ----------
    damping : RayleighDamping, ModalDamping or None
        The model's ``damping``.

    Returns
    -------
    dict
        ``{"damping": {...}}`` or ``{}``.
    """
    if damping is None:
        return {}
    if isinstance(damping, RayleighDamping):
        if damping.ratios:
            return {"damping": {"type": "rayleigh", "ratios": list(damping.ratios),
                                "frequencies": [si_text(f, "frequency")
                                                for f in damping.frequencies]}}
        return {"damping": {"type": "rayleigh", "alpha": damping.alpha,
                            "beta": damping.beta}}
    return {"damping": {"type": "modal",
                        **write_source(damping, DAMPING_SCHEMA["damping.modal"])}}
