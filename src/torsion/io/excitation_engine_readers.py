"""The readers and writers of the ``engine`` and ``compressor`` excitation tables (with the
synthetic-pressure and tangential-effort sub-tables); re-exported by
:mod:`torsion.io.excitation_file`, which registers them."""

from __future__ import annotations

import math
from pathlib import Path

from ..errors import ModelError
from ..excitation.schema import SOURCE_SCHEMA, TANGENTIAL_EFFORT_SCHEMA
from ..units import short, si_text
from .excitation_tables import (
    _card,
    _coef,
    _numbers,
    _strings,
    _write_card,
)
from .schema import one_of, read_source, together, write_source
from .tables import SubTable, Table, call


def _synthetic(s: Table, crank, bore: float, period: float, cylinders: int = 1):
    from ..excitation.pressure import SyntheticPressure

    kw = read_source(s, SOURCE_SCHEMA["excitation.synthetic"], SyntheticPressure)
    imep = kw.pop("imep", None)
    rating = together(s, ("rated_power", "rated_speed"), " (the engine's rating, to "
                      "derive the IMEP)")
    power = s.quantity("rated_power", "power", None, positive=True)
    speed = s.quantity("rated_speed", "speed", None, positive=True)
    if s.has("mechanical_efficiency") and not rating:
        raise s.error("goes with the rating ('rated_power' and 'rated_speed')",
                      "mechanical_efficiency")
    eta = ({"mechanical_efficiency": s.number("mechanical_efficiency", positive=True)}
           if s.has("mechanical_efficiency") else {})
    cr = kw.pop("compression_ratio")
    s.finish()
    if not one_of(s, ("peak_pressure", "imep", "rated_power")):
        raise s.error("give exactly one of 'peak_pressure', 'imep' and the rating "
                      "('rated_power' with 'rated_speed')")
    if rating:
        p = call(s, SyntheticPressure.from_rating, crank, bore, cr, period,
                 rated_power=power, rated_speed=speed, cylinders=cylinders, **eta, **kw)
    else:
        p = call(s, SyntheticPressure, crank, bore, cr, period, imep=imep, **kw)
    call(s, p.heat)  # an unreachable peak pressure or IMEP is refused here, with its place
    return p


def _write_synthetic(p) -> dict:
    return write_source(p, SOURCE_SCHEMA["excitation.synthetic"])


def _tangential(s: Table, cycle: int):
    from ..excitation.engine import TangentialEffort

    kw = read_source(s, TANGENTIAL_EFFORT_SCHEMA, None)
    orders, pts, rel = kw.pop("orders"), kw.get("imep_points"), kw.get("relative", False)
    raw = s.raw("coefficients")
    if not isinstance(raw, list) or len(raw) != len(orders):
        raise s.error(f"expected one entry per order ({len(orders)}), got {short(raw)}",
                      "coefficients")
    coeffs = []
    for k, c in enumerate(raw):
        where = f"{s.where('coefficients')}[{k}]"
        if pts is not None:
            if not isinstance(c, list) or len(c) != len(pts):
                raise s.error(f"entry {k + 1}: expected {len(pts)} values (one per "
                              "imep_points)", "coefficients")
            coeffs.append([_coef(x, rel, where, s) for x in c])
        else:
            coeffs.append(_coef(c, rel, where, s))
    s.finish()
    return call(s, TangentialEffort.from_table, orders, coeffs, cycle, **kw)


def _write_tangential(te, cycle: int) -> dict:
    d: dict = {"orders": [float(x) for x in te.orders],
               "coefficients": [si_text(c, "pressure") for c in te.coefficients]}
    if te.imep is not None:
        d["imep"] = si_text(te.imep, "pressure")
    elif te.mean:  # built in Python with a mean and no IMEP: the IMEP that gives it
        d["imep"] = si_text(te.mean * (math.pi if cycle == 2 else 2 * math.pi), "pressure")
    if te.phases:
        d["phases"] = [si_text(x, "angle") for x in te.phases]
    return d


def _read_engine(t: Table, base: Path):
    from ..excitation.engine import EngineSource, cycle_length
    from ..excitation.kinematics import SliderCrank

    fields = SOURCE_SCHEMA["excitation.engine"]
    kw = read_source(t, fields[:2], EngineSource)
    at, cycle = kw.pop("at"), kw.pop("cycle")
    n = len(at)
    period = call(t, cycle_length, cycle)
    kw = read_source(t, fields[2:], EngineSource, given={"at": at})
    bore, stroke, rod = (kw.pop(k) for k in ("bore", "stroke", "rod"))
    crank = call(t, SliderCrank, stroke / 2, rod, kw.get("pin_offset", 0.0))
    fo = _numbers(t, "firing_order", None, integer=True)
    fa = t.quantity_list("firing_angles", "angle", None, length=n)
    ca = t.quantity_list("crank_angles", "angle", None, length=n)
    bank = _strings(t, "bank", None)
    bank_angle = t.quantity("bank_angle", "angle", None)
    if not one_of(t, ("firing_order", "firing_angles")):
        raise t.error("give 'firing_order' (cylinder numbers) or 'firing_angles', one of "
                      "them", "firing_order")
    if fa is not None and (ca is not None or bank is not None):
        raise t.error("'crank_angles'/'bank' go with 'firing_order'; 'firing_angles' "
                      "already fixes every cylinder", "firing_angles")
    together(t, ("bank", "bank_angle"), " (a V engine)")
    if not one_of(t, ("card", "card_angle", "synthetic", "tangential_effort")):
        raise t.error("give exactly one pressure input: 'card' (CSV), 'card_angle' + "
                      "'card_pressure', [excitation.synthetic] or "
                      "[excitation.tangential_effort]", "card")
    card = _card(t, base, period)
    syn, te = (SubTable(t.raw(k), t, k) if t.has(k) else None
               for k in ("synthetic", "tangential_effort"))
    if card is not None:
        pressure = card
    elif syn is not None:
        pressure = _synthetic(syn, crank, bore, period, n)
    else:
        pressure = _tangential(te, cycle)
    if fo is not None:
        return call(t, EngineSource.from_firing_order, at, cycle, bore, stroke, rod, fo,
                    pressure, crank_angles=ca, bank=bank, bank_angle=bank_angle, **kw)
    return call(t, EngineSource, at=at, cycle=cycle, bore=bore, stroke=stroke, rod=rod,
                firing=tuple(fa), pressure=pressure, **kw)


def _write_engine(e) -> dict:
    from ..excitation.engine import TangentialEffort
    from ..excitation.pressure import PressureCard, SyntheticPressure

    d = write_source(e, SOURCE_SCHEMA["excitation.engine"], skip=("compression_ratio",))
    d["firing_angles"] = [si_text(x, "angle") for x in e.firing]
    p = e.pressure
    if e.compression_ratio != getattr(p, "compression_ratio", None):
        d.update(write_source(e, [f for f in SOURCE_SCHEMA["excitation.engine"]
                                  if f.key == "compression_ratio"]))
    if isinstance(p, PressureCard):
        d.update(_write_card(p))
    elif isinstance(p, SyntheticPressure):
        d["synthetic"] = _write_synthetic(p)
    elif isinstance(p, TangentialEffort):
        d["tangential_effort"] = _write_tangential(p, e.cycle)
    else:
        raise ModelError(f"cannot save the engine's pressure model "
                         f"({type(p).__name__}): not a card, synthetic or "
                         "tangential-effort model")
    return d


#: The keys of a throw that the ``[[excitation]]`` table may give for every throw.
_THROW_SHARED = tuple(f.key for f in SOURCE_SCHEMA["excitation.throw"][7:10])


def _read_compressor(t: Table, base: Path):
    from ..excitation.compressor import CompressorSource, Throw

    shared = read_source(t, SOURCE_SCHEMA["excitation.throw"][7:10], None)
    raw = t.raw("throw")
    if isinstance(raw, dict):
        raise t.error("write each throw as [[excitation.throw]] (an array of tables)",
                      "throw")
    if not isinstance(raw, list) or not raw:
        raise t.error("needs at least one [[excitation.throw]]", "throw")
    throws = []
    for k, item in enumerate(raw):
        s = Table(item, "excitation.throw", k, t.file, t.line)
        kw = {**shared, **read_source(s, SOURCE_SCHEMA["excitation.throw"][7:10], None)}
        for key in _THROW_SHARED:
            if key not in kw:
                raise s.error("is missing (here or in the [[excitation]] table)", key)
        kw.update(read_source(s, SOURCE_SCHEMA["excitation.throw"], Throw,
                              skip=("crank_angle", *_THROW_SHARED)))
        th = call(s, Throw, crank_angle=s.quantity("crank_angle", "angle", 0.0),
                  head_card=_card(s, base, 2 * math.pi, "head_card"),
                  crank_card=_card(s, base, 2 * math.pi, "crank_card"), **kw)
        s.finish()
        throws.append(th)
    return CompressorSource(throws=tuple(throws), **read_source(
        t, SOURCE_SCHEMA["excitation.compressor"], CompressorSource))


def _write_throw(th) -> dict:
    d = write_source(th, SOURCE_SCHEMA["excitation.throw"], skip=_THROW_SHARED)
    # the pressures are written on every throw (not as the compressor-level defaults)
    d.update({"suction_pressure": si_text(th.suction_pressure, "pressure"),
              "discharge_pressure": si_text(th.discharge_pressure, "pressure"),
              "exponent": float(th.exponent)})
    if th.head_card is not None:
        d.update(_write_card(th.head_card, "head_card"))
    if th.crank_card is not None:
        d.update(_write_card(th.crank_card, "crank_card"))
    return d


def _write_compressor(src) -> dict:
    d = write_source(src, SOURCE_SCHEMA["excitation.compressor"])
    d["throw"] = [_write_throw(th) for th in src.throws]
    return d
