"""The readers and writers of the other excitation tables (``harmonic``, ``propeller``,
``ripple``, ``vfd``, ``cardan``, ``motor_startup``, ``short_circuit``); re-exported by
:mod:`torsion.io.excitation_file`, which registers them."""

from __future__ import annotations

from pathlib import Path

from .excitation_tables import (
    _amplitudes,
    _angle,
    _floats,
    _hz,
    _hz_text,
    _name,
    _numbers,
    _of,
    _opt,
    _plain,
    _positive,
    _put,
    _si,
    _text,
)
from .tables import Table


def _read_harmonic(t: Table, base: Path):
    from ..excitation.harmonic import HarmonicSource

    kw = _opt(t, phase=_angle, name=_name, speed_exponent=_plain,
              reference_speed=lambda t, k: t.quantity(k, "speed", positive=True))
    return HarmonicSource(at=t.string("at"), order=t.number("order", positive=True),
                          amplitude=t.quantity("amplitude", "torque", minimum=0.0), **kw)


def _write_harmonic(src) -> dict:
    d = {"at": src.at, "order": float(src.order), "amplitude": _si(src.amplitude, "torque")}
    _put(d, src, "phase", _text("angle"))
    _put(d, src, "name")
    _put(d, src, "speed_exponent")
    _put(d, src, "reference_speed", _text("speed"))
    return d


def _read_propeller(t: Table, base: Path):
    from ..excitation.propeller import PropellerSource

    at = t.string("at")
    blades = t.number("blades", integer=True, minimum=1)
    fr = _numbers(t, "fractions")
    if fr is None:
        raise t.error("is missing (amplitude of orders z, 2z ... as fractions of the "
                      "mean torque)", "fractions")
    tq = t.quantity("rated_torque", "torque", None, positive=True)
    pw = t.quantity("rated_power", "power", None, positive=True)
    sp = t.quantity("rated_speed", "speed", positive=True)
    if (tq is None) == (pw is None):
        raise t.error("give 'rated_torque' or 'rated_power' (with 'rated_speed')",
                      "rated_torque")
    kw = _opt(t, exponent=_plain, name=_name, phases=lambda t, k: tuple(
        t.quantity_list(k, "angle", length=len(fr))))
    if tq is None:
        return PropellerSource.from_power(at, blades, tuple(fr), pw, sp, **kw)
    return PropellerSource(at=at, blades=blades, fractions=tuple(fr), rated_torque=tq,
                           rated_speed=sp, **kw)


def _write_propeller(src) -> dict:
    d = {"at": src.at, "blades": int(src.blades), "fractions": _floats(src.fractions),
         "rated_torque": _si(src.rated_torque, "torque"),
         "rated_speed": _si(src.rated_speed, "speed")}
    _put(d, src, "exponent")
    _put(d, src, "phases", _text("angle"))
    _put(d, src, "name")
    return d


def _read_ripple(t: Table, base: Path):
    from ..excitation.propeller import RippleSource

    at = t.string("at")
    orders = _numbers(t, "orders", positive=True)
    if orders is None:
        raise t.error("is missing", "orders")
    rated = t.quantity("rated_torque", "torque", None, positive=True)
    amps = _amplitudes(t, "amplitudes", rated)
    if len(amps) != len(orders):
        raise t.error(f"expected {len(orders)} values (one per order)", "amplitudes")
    kw = _opt(t, name=_name, phases=lambda t, k: tuple(
        t.quantity_list(k, "angle", length=len(orders))))
    return RippleSource(at=at, orders=tuple(orders), amplitudes=tuple(amps), **kw)


def _write_ripple(src) -> dict:
    d = {"at": src.at, "orders": _floats(src.orders),
         "amplitudes": _text("torque")(src.amplitudes)}
    _put(d, src, "phases", _text("angle"))
    _put(d, src, "name")
    return d


def _read_vfd(t: Table, base: Path):
    from ..excitation.electric import VFDHarmonics

    at = t.string("at")
    pp = t.number("pole_pairs", integer=True, minimum=1)
    rated = t.quantity("rated_torque", "torque", None, positive=True)
    amps = _amplitudes(t, "amplitudes", rated)
    kw = _opt(t, pulse_number=lambda t, k: t.number(k, integer=True),
              slip=lambda t, k: t.number(k, minimum=0.0), line_frequency=_hz, name=_name)
    return VFDHarmonics(at=at, pole_pairs=pp, amplitudes=tuple(amps), **kw)


def _write_vfd(src) -> dict:
    d = {"at": src.at, "pole_pairs": int(src.pole_pairs),
         "amplitudes": _text("torque")(src.amplitudes)}
    _put(d, src, "pulse_number", int)
    _put(d, src, "slip")
    _put(d, src, "line_frequency", _hz_text)
    _put(d, src, "name")
    return d


def _read_cardan(t: Table, base: Path):
    from ..excitation.cardan import CardanSource

    kw = _opt(t, torque=_of("torque"), driven_inertia=_of("inertia", minimum=0.0),
              phase=_angle, max_order=_positive, name=_name)
    return CardanSource(at=t.string("at"), angle=t.quantity("angle", "angle"), **kw)


def _write_cardan(src) -> dict:
    d = {"at": src.at, "angle": _si(src.angle, "angle")}
    _put(d, src, "torque", _text("torque"))
    _put(d, src, "driven_inertia", _text("inertia"))
    _put(d, src, "phase", _text("angle"))
    _put(d, src, "max_order")
    _put(d, src, "name")
    return d


def _read_motor_startup(t: Table, base: Path):
    from ..excitation.electric import MotorStartup

    at = t.string("at")
    f = _hz(t, "line_frequency")
    pp = t.number("pole_pairs", integer=True, minimum=1)
    slip = _numbers(t, "slip")
    if slip is None:
        raise t.error("is missing (slip points, 1 = standstill)", "slip")
    rated = t.quantity("rated_torque", "torque", None, positive=True)
    avg = _amplitudes(t, "average", rated)
    pul = _amplitudes(t, "pulsating", rated)
    return MotorStartup(at=at, line_frequency=f, pole_pairs=pp, slip=tuple(slip),
                        average=tuple(avg), pulsating=tuple(pul), **_opt(t, name=_name))


def _write_motor_startup(src) -> dict:
    d = {"at": src.at, "line_frequency": _hz_text(src.line_frequency),
         "pole_pairs": int(src.pole_pairs), "slip": _floats(src.slip),
         "average": _text("torque")(src.average),
         "pulsating": _text("torque")(src.pulsating)}
    _put(d, src, "name")
    return d


def _read_short_circuit(t: Table, base: Path):
    from ..excitation.electric import ShortCircuit

    at = t.string("at")
    kind = t.string("kind")
    f = _hz(t, "line_frequency")
    base_t = t.quantity("base_torque", "torque", None, positive=True)
    s_rated = t.quantity("rated_apparent_power", "power", None, positive=True)
    pp = t.number("pole_pairs", None, integer=True, minimum=1)
    kw = _opt(t, voltage=_positive, start=_of("time", minimum=0.0), name=_name)
    xd = t.number("x_subtransient", positive=True)
    ta = t.quantity("armature_time_constant", "time", positive=True)
    if base_t is None:
        if s_rated is None or pp is None:
            raise t.error("give 'base_torque', or 'rated_apparent_power' and "
                          "'pole_pairs' (base torque = S / synchronous speed)",
                          "base_torque")
        return ShortCircuit.from_rating(at, kind, xd, s_rated, pp, f, ta, **kw)
    if s_rated is not None or pp is not None:
        raise t.error("give 'base_torque' or 'rated_apparent_power' + 'pole_pairs', "
                      "not both", "base_torque")
    return ShortCircuit(at=at, kind=kind, x_subtransient=xd, base_torque=base_t,
                        line_frequency=f, armature_time_constant=ta, **kw)


def _write_short_circuit(src) -> dict:
    d = {"at": src.at, "kind": src.kind, "x_subtransient": float(src.x_subtransient),
         "base_torque": _si(src.base_torque, "torque"),
         "line_frequency": _hz_text(src.line_frequency),
         "armature_time_constant": _si(src.armature_time_constant, "time")}
    _put(d, src, "voltage")
    _put(d, src, "start", _text("time"))
    _put(d, src, "name")
    return d
