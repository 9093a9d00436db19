"""Damping keys of a model file: ``[[shaft]]`` relative damping, ``[[inertia]]`` cylinder
damping and the system-level ``[damping]`` table.  Documented in
``docs/model-format-damping.md``; the models themselves live in
:mod:`torsion.model.damping`.

Conflicting inputs (two laws for one element, a key of the other ``[damping]`` type, a
reference frequency for a plain coefficient) are errors: nothing is guessed.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelError, ModelFileError
from ..model.damping import (
    DampingLaw,
    DynamicTable,
    MaxwellElement,
    ModalDamping,
    PropellerDamping,
    RayleighDamping,
    cylinder_damping,
)
from ..model.schema import DAMPING_SCHEMA
from ..units import si_text
from .schema import write_source
from .tables import Table

_RATIO_LAWS = ("relative_damping", "dynamic_magnifier", "loss_factor")
_TABLE_DAMPING = {"table_damping": "damping", "table_relative_damping": "relative_damping",
                  "table_dynamic_magnifier": "dynamic_magnifier",
                  "table_loss_factor": "loss_factor"}

#: The damping keys a ``[[shaft]]`` may hold (for naming unknown keys first).
SHAFT_DAMPING_KEYS = frozenset(("damping", "damping_frequency", "maxwell_stiffness",
                                "maxwell_damping", "table_frequency", "table_stiffness",
                                *_RATIO_LAWS, *_TABLE_DAMPING))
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
        Keys: ``damping`` (N*m*s/rad), ``relative_damping`` (psi),
        ``dynamic_magnifier`` (M), ``loss_factor`` (eta) -- at most one -- with
        ``damping_frequency`` (``"excitation"``, the default, or a frequency); and the
        table keys ``table_frequency`` with ``table_stiffness`` and/or one of
        ``table_damping``, ``table_relative_damping``, ``table_dynamic_magnifier``,
        ``table_loss_factor``.
    """
    given = [k for k in ("damping",) + _RATIO_LAWS if t.has(k)]
    tab_damp = [k for k in _TABLE_DAMPING if t.has(k)]
    if len(given) > 1:
        raise t.error(f"give one damping law, not {' and '.join(map(repr, given))}",
                      given[1])
    if given and tab_damp:
        raise t.error(f"the damping is given twice: by {given[0]!r} and by the table "
                      f"{tab_damp[0]!r}; keep one", tab_damp[0])
    if len(tab_damp) > 1:
        raise t.error(f"give one table damping, not {' and '.join(map(repr, tab_damp))}",
                      tab_damp[1])
    table = _table(t, tab_damp[0] if tab_damp else None)
    mx = [k for k in ("maxwell_stiffness", "maxwell_damping") if t.has(k)]
    if mx:
        if table is not None:
            raise t.error("give a frequency table or a Maxwell element, not both",
                          mx[0])
        if len(mx) != 2:
            other = ({"maxwell_stiffness", "maxwell_damping"} - set(mx)).pop()
            raise t.error(f"is needed with {mx[0]!r} (a spring in series with a dashpot)",
                          other)
        table = MaxwellElement(t.quantity("maxwell_stiffness", "stiffness", positive=True),
                               t.quantity("maxwell_damping", "damping", positive=True))
    freq = None
    if t.has("damping_frequency"):
        raw = t.raw("damping_frequency")
        if not given or given[0] == "damping":
            raise t.error("is only used with 'relative_damping', 'dynamic_magnifier' or "
                          "'loss_factor' (a damping coefficient needs no frequency)",
                          "damping_frequency")
        if raw != "excitation":
            freq = t.quantity("damping_frequency", "frequency", positive=True)
    if not given:
        return ShaftDamping(0.0, None, table)
    key = given[0]
    if key == "damping":
        return ShaftDamping(t.quantity("damping", "damping", minimum=0.0), None, table)
    value = t.number(key, positive=(key == "dynamic_magnifier"), minimum=0.0)
    try:
        law = DampingLaw(key, value, freq)
    except ModelError as exc:
        raise t.error(str(exc), key) from None
    if freq is None:
        return ShaftDamping(0.0, law, table)
    k_ref = stiffness
    if isinstance(table, DynamicTable) and table.stiffness is not None:
        try:
            k_ref = float(table.dynamic([freq], stiffness, t.name or "shaft")[0][0])
        except Exception as exc:  # frequency outside the table
            raise t.error(str(exc), "damping_frequency") from None
    return ShaftDamping(law.coefficient(k_ref), law, table)


def _table(t: Table, damp_key: str | None) -> DynamicTable | None:
    has_f = t.has("table_frequency")
    has_k = t.has("table_stiffness")
    if not (has_f or has_k or damp_key):
        return None
    if not has_f:
        raise t.error("is needed with the other table_* keys (the frequencies of the "
                      "table)", "table_frequency")
    if not (has_k or damp_key):
        raise t.error("a table needs 'table_stiffness' and/or one table damping key",
                      "table_frequency")
    f = t.quantity_list("table_frequency", "frequency")
    n = len(f)
    k = t.quantity_list("table_stiffness", "stiffness", length=n) if has_k else None
    kind, vals = None, None
    if damp_key:
        kind = _TABLE_DAMPING[damp_key]
        if kind == "damping":
            vals = t.quantity_list(damp_key, "damping", length=n)
        else:
            vals = t.quantity_list(damp_key, "dimensionless", length=n)
    try:
        return DynamicTable(tuple(f), None if k is None else tuple(k), kind,
                            None if vals is None else tuple(vals))
    except ModelError as exc:
        raise t.error(str(exc), "table_frequency") from None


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
    given = [k for k in ("damping", "cylinder_damping", "propeller_damping") if t.has(k)]
    if len(given) > 1:
        raise t.error(f"give one of 'damping', 'cylinder_damping', 'propeller_damping', "
                      f"not {given[0]!r} and {given[1]!r}", given[1])
    if given == ["propeller_damping"]:
        return 0.0
    if not t.has("cylinder_damping"):
        return t.quantity("damping", "damping", 0.0, minimum=0.0)
    from .tables import SubTable

    sub = SubTable(_inline(t, "cylinder_damping", ("coefficient", "bore", "stroke"),
                           "{coefficient = ..., bore = ..., stroke = ...}"),
                   t, "cylinder_damping")
    a = sub.quantity("coefficient", "damping_per_volume")
    bore = sub.quantity("bore", "length", positive=True)
    stroke = sub.quantity("stroke", "length", positive=True)
    if a < 0:
        raise t.error("its coefficient must not be negative", "cylinder_damping")
    return cylinder_damping(a, bore, stroke)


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
    spec = _inline(t, "propeller_damping", ("torque", "speed"),
                   "{torque = ..., speed = ..., exponent = 2}", optional=("exponent",))
    sub = Table(dict(spec), t.section, t.index, t.file, t.line)
    try:
        law = PropellerDamping(sub.quantity("torque", "torque", positive=True),
                               sub.quantity("speed", "speed", positive=True),
                               sub.number("exponent", 2.0))
    except ModelError as exc:
        if isinstance(exc, ModelFileError):
            raise
        raise t.error(str(exc), "propeller_damping") from None
    return law


def _inline(t: Table, key: str, required, shape: str, optional=()) -> dict:
    """The inline table ``key = {...}`` of ``t``, its keys checked (before reading)."""
    spec = t.raw(key)
    if not isinstance(spec, dict):
        raise t.error(f"expected an inline table {shape}", key)
    unknown = set(spec) - {*required, *optional}
    if unknown:
        raise t.error(f"unknown key {sorted(unknown)[0]!r}; valid keys: "
                      + ", ".join(sorted((*required, *optional))), key)
    for k in required:
        if k not in spec:
            raise t.error(f"is missing {k!r}", key)
    return spec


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
    try:
        if kind == "rayleigh":
            out = _rayleigh(t)
        else:
            ratio = t.number("ratio", None, minimum=0.0)
            ratios = t.raw("ratios", ())
            if not isinstance(ratios, list | tuple) or any(
                    isinstance(z, bool) or not isinstance(z, int | float) for z in ratios):
                raise t.error("expected a list of numbers", "ratios")
            if not ratios and ratio is None:
                raise t.error("type='modal' needs 'ratio' (every mode) and/or 'ratios' "
                              "(the lowest modes in rising frequency)", "ratio")
            out = ModalDamping(ratio, tuple(float(z) for z in ratios))
    except ModelError as exc:
        if isinstance(exc, ModelFileError):
            raise
        raise t.error(str(exc)) from None
    t.finish()
    return out


def _rayleigh(t: Table) -> RayleighDamping:
    ab = [k for k in ("alpha", "beta") if t.has(k)]
    rf = [k for k in ("ratios", "frequencies") if t.has(k)]
    if ab and rf:
        raise t.error(f"give 'alpha'/'beta' or 'ratios'/'frequencies', not both "
                      f"({ab[0]!r} and {rf[0]!r})", rf[0])
    if rf:
        if len(rf) != 2:
            missing = ({"ratios", "frequencies"} - set(rf)).pop()
            raise t.error(f"is needed with {rf[0]!r}", missing)
        z = t.quantity_list("ratios", "dimensionless", length=2)
        w = t.quantity_list("frequencies", "frequency", length=2)
        return RayleighDamping.from_ratios(z, w)
    if not ab:
        raise t.error("type='rayleigh' needs 'alpha' and/or 'beta', or 'ratios' with "
                      "'frequencies'", "type")
    alpha = 0.0
    if t.has("alpha"):
        alpha = t.quantity("alpha", "rate")
    beta = t.quantity("beta", "time", 0.0)
    for key, v in (("alpha", alpha), ("beta", beta)):
        if v < 0:
            raise t.error(f"must not be negative, got {v:g}", key)
    return RayleighDamping(alpha, beta)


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
