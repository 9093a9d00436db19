"""The readers and writers of the ``engine`` and ``compressor`` excitation tables (with the
synthetic-pressure and tangential-effort sub-tables and the throws), registered by
:mod:`torsion.io.excitation_file`; their keys and rules are declared in
:mod:`torsion.excitation.schema`."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import ModelError
from ..excitation.schema import SOURCE_RULES, SOURCE_SCHEMA, TANGENTIAL_EFFORT_SCHEMA
from ..units import short, si_text
from .excitation_tables import _card, _coef, _write_card
from .key_rules import check_rules
from .schema import read_source, write_source
from .tables import SubTable, Table, call


def _synthetic(s: Table, crank, bore: float, period: float, cylinders: int):
    from ..excitation.pressure import SyntheticPressure

    check_rules(s, SOURCE_RULES["excitation.synthetic"])
    kw = read_source(s, SOURCE_SCHEMA["excitation.synthetic"], SyntheticPressure)
    s.finish()
    rated = {"cylinders": cylinders} if "rated_power" in kw else {}
    p = call(s, SyntheticPressure.from_rating if rated else SyntheticPressure,
             crank=crank, bore=bore, period=period, **rated, **kw)
    call(s, p.heat)  # an unreachable peak pressure or IMEP is refused here, with its place
    return p


def _tangential(s: Table, cycle: int):
    from ..excitation.engine import TangentialEffort

    kw = read_source(s, TANGENTIAL_EFFORT_SCHEMA, None)
    raw, rel = s.raw("coefficients"), kw.get("relative", False)
    if not isinstance(raw, list):
        raise s.error(f"expected one entry per order ({len(kw['orders'])}), got "
                      f"{short(raw)}", "coefficients")
    where = s.where("coefficients")
    coeffs = [[_coef(x, rel, f"{where}[{k}]") for x in c]
              if isinstance(c, list) and "imep_points" in kw
              else _coef(c, rel, f"{where}[{k}]") for k, c in enumerate(raw)]
    s.finish()
    return call(s, TangentialEffort.from_table, coefficients=coeffs, cycle=cycle, **kw)


def _write_tangential(te, cycle: int) -> dict:
    d = write_source(te, TANGENTIAL_EFFORT_SCHEMA)
    d["coefficients"] = [si_text(c, "pressure") for c in te.coefficients]
    if te.imep is None and te.mean:  # built in Python with a mean: the IMEP that gives it
        d["imep"] = si_text(te.mean * (math.pi if cycle == 2 else 2 * math.pi), "pressure")
    return d


def _read_engine(t: Table, base: Path):
    from ..excitation.engine import EngineSource, cycle_length
    from ..excitation.kinematics import SliderCrank

    fields = SOURCE_SCHEMA["excitation.engine"]
    kw = read_source(t, fields[:2], EngineSource)
    period = call(t, cycle_length, kw["cycle"])
    check_rules(t, SOURCE_RULES["excitation.engine"])
    order = t.has("firing_order")
    kw |= read_source(t, fields[2:], EngineSource, skip=("firing_angles",) if order else (),
                      given=kw)
    crank = call(t, SliderCrank, kw["stroke"] / 2, kw["rod"], kw.get("pin_offset", 0.0))
    card = _card(t, base, period)
    if card is not None:
        pressure = card
    elif t.has("synthetic"):
        pressure = _synthetic(SubTable(t.raw("synthetic"), t, "synthetic"), crank,
                              kw["bore"], period, len(kw["at"]))
    else:
        pressure = _tangential(SubTable(t.raw("tangential_effort"), t, "tangential_effort"),
                               kw["cycle"])
    return call(t, EngineSource.from_firing_order if order else EngineSource,
                pressure=pressure, **kw)


def _write_engine(e) -> dict:
    from ..excitation.engine import TangentialEffort
    from ..excitation.pressure import PressureCard, SyntheticPressure

    p = e.pressure
    same = e.compression_ratio == getattr(p, "compression_ratio", None)
    d = write_source(e, SOURCE_SCHEMA["excitation.engine"],
                     skip=("compression_ratio",) if same else ())
    if isinstance(p, PressureCard):
        d.update(_write_card(p))
    elif isinstance(p, SyntheticPressure):
        d["synthetic"] = write_source(p, SOURCE_SCHEMA["excitation.synthetic"])
    elif isinstance(p, TangentialEffort):
        d["tangential_effort"] = _write_tangential(p, e.cycle)
    else:
        raise ModelError(f"cannot save the engine's pressure model "
                         f"({type(p).__name__}): not a card, synthetic or "
                         "tangential-effort model")
    return d


#: The keys of a throw that the ``[[excitation]]`` table may give for every throw.
_SHARED = SOURCE_SCHEMA["excitation.throw"][7:10]


def _read_compressor(t: Table, base: Path):
    from ..excitation.compressor import CompressorSource, Throw

    shared = read_source(t, _SHARED, None)
    raw = t.raw("throw")
    if isinstance(raw, dict):
        raise t.error("write each throw as [[excitation.throw]] (an array of tables)",
                      "throw")
    if not isinstance(raw, list) or not raw:
        raise t.error("needs at least one [[excitation.throw]]", "throw")
    throws = []
    for k, item in enumerate(raw):
        s = Table(item, "excitation.throw", k, t.file, t.line)
        kw = {**shared, **read_source(s, _SHARED, None)}
        for f in _SHARED:
            if f.name not in kw:
                raise s.error("is missing (here or in the [[excitation]] table)", f.key)
        kw.update(read_source(s, SOURCE_SCHEMA["excitation.throw"], Throw,
                              skip=("crank_angle", *kw)))
        throws.append(call(s, Throw, crank_angle=s.quantity("crank_angle", "angle", 0.0),
                           head_card=_card(s, base, 2 * math.pi, "head_card"),
                           crank_card=_card(s, base, 2 * math.pi, "crank_card"), **kw))
        s.finish()
    return CompressorSource(throws=tuple(throws), **read_source(
        t, SOURCE_SCHEMA["excitation.compressor"], CompressorSource))


def _write_throw(th) -> dict:
    # the pressures are written on every throw (not as the compressor-level defaults)
    d = write_source(th, SOURCE_SCHEMA["excitation.throw"], skip=[f.key for f in _SHARED])
    d.update({f.key: si_text(getattr(th, f.name), f.kind) if f.kind != "number"
              else float(getattr(th, f.name)) for f in _SHARED})
    for key in ("head_card", "crank_card"):
        if getattr(th, key) is not None:
            d.update(_write_card(getattr(th, key), key))
    return d


def _write_compressor(src) -> dict:
    return write_source(src, SOURCE_SCHEMA["excitation.compressor"]) | {
        "throw": [_write_throw(th) for th in src.throws]}
