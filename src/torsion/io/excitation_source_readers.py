"""The readers and writers of the other excitation tables (``harmonic``, ``propeller``,
``ripple``, ``vfd``, ``cardan``, ``motor_startup``, ``short_circuit``); re-exported by
:mod:`torsion.io.excitation_file`, which registers them.

Every plain key is declared once in :data:`torsion.excitation.schema.SOURCE_SCHEMA`
and read and written from there; only the alternatives a class has no field for
(``rated_power`` for ``rated_torque``, a rating for a base torque) are read here.
"""

from __future__ import annotations

from pathlib import Path

from ..excitation.schema import SOURCE_SCHEMA
from .excitation_tables import _call
from .schema import read_source, write_source
from .tables import Table


def _rated(t: Table):
    return t.quantity("rated_torque", "torque", None, positive=True)


def _read_harmonic(t: Table, base: Path):
    from ..excitation.harmonic import HarmonicSource

    return HarmonicSource(**read_source(t, SOURCE_SCHEMA["excitation.harmonic"],
                                        HarmonicSource))


def _write_harmonic(src) -> dict:
    return write_source(src, SOURCE_SCHEMA["excitation.harmonic"])


def _read_propeller(t: Table, base: Path):
    from ..excitation.propeller import PropellerSource

    kw = read_source(t, SOURCE_SCHEMA["excitation.propeller"], PropellerSource,
                     skip=("rated_torque",))
    tq = t.quantity("rated_torque", "torque", None, positive=True)
    pw = t.quantity("rated_power", "power", None, positive=True)
    if (tq is None) == (pw is None):
        raise t.error("give 'rated_torque' or 'rated_power' (with 'rated_speed')",
                      "rated_torque")
    if tq is None:
        at, blades, fr, sp = (kw.pop(k) for k in ("at", "blades", "fractions",
                                                  "rated_speed"))
        return PropellerSource.from_power(at, blades, fr, pw, sp, **kw)
    return PropellerSource(rated_torque=tq, **kw)


def _write_propeller(src) -> dict:
    return write_source(src, SOURCE_SCHEMA["excitation.propeller"])


def _read_ripple(t: Table, base: Path):
    from ..excitation.propeller import RippleSource

    kw = read_source(t, SOURCE_SCHEMA["excitation.ripple"], RippleSource, rated=_rated(t))
    if len(kw["amplitudes"]) != len(kw["orders"]):
        raise t.error(f"expected {len(kw['orders'])} values (one per order)", "amplitudes")
    return RippleSource(**kw)


def _write_ripple(src) -> dict:
    return write_source(src, SOURCE_SCHEMA["excitation.ripple"])


def _read_vfd(t: Table, base: Path):
    from ..excitation.electric import VFDHarmonics

    return VFDHarmonics(**read_source(t, SOURCE_SCHEMA["excitation.vfd"], VFDHarmonics,
                                      rated=_rated(t)))


def _write_vfd(src) -> dict:
    return write_source(src, SOURCE_SCHEMA["excitation.vfd"])


def _read_cardan(t: Table, base: Path):
    from ..excitation.cardan import CardanSource

    return CardanSource(**read_source(t, SOURCE_SCHEMA["excitation.cardan"], CardanSource))


def _write_cardan(src) -> dict:
    return write_source(src, SOURCE_SCHEMA["excitation.cardan"])


def _read_motor_startup(t: Table, base: Path):
    from ..excitation.electric import MotorStartup

    return MotorStartup(**read_source(t, SOURCE_SCHEMA["excitation.motor_startup"],
                                      MotorStartup, rated=_rated(t)))


def _write_motor_startup(src) -> dict:
    return write_source(src, SOURCE_SCHEMA["excitation.motor_startup"])


def _read_short_circuit(t: Table, base: Path):
    from ..excitation.electric import ShortCircuit

    kw = read_source(t, SOURCE_SCHEMA["excitation.short_circuit"], ShortCircuit,
                     skip=("base_torque",))
    base_t = t.quantity("base_torque", "torque", None, positive=True)
    s_rated = t.quantity("rated_apparent_power", "power", None, positive=True)
    pp = t.number("pole_pairs", None, integer=True, minimum=1)
    if base_t is None:
        if s_rated is None or pp is None:
            raise t.error("give 'base_torque', or 'rated_apparent_power' and "
                          "'pole_pairs' (base torque = S / synchronous speed)",
                          "base_torque")
        args = [kw.pop(k) for k in ("at", "kind", "x_subtransient")]
        f, ta = kw.pop("line_frequency"), kw.pop("armature_time_constant")
        return _call(t, ShortCircuit.from_rating, *args, s_rated, pp, f, ta, **kw)
    if s_rated is not None or pp is not None:
        raise t.error("give 'base_torque' or 'rated_apparent_power' + 'pole_pairs', "
                      "not both", "base_torque")
    return ShortCircuit(base_torque=base_t, **kw)


def _write_short_circuit(src) -> dict:
    return write_source(src, SOURCE_SCHEMA["excitation.short_circuit"])
