"""The readers and writers of the other excitation tables (``harmonic``, ``propeller``,
``ripple``, ``vfd``, ``cardan``, ``motor_startup``, ``short_circuit``), registered by
:mod:`torsion.io.excitation_file`: :func:`reader` / :func:`writer` for a type whose keys
are all declared, a function of its own for the rest.

Every plain key is declared once in :data:`torsion.excitation.schema.SOURCE_SCHEMA`
and read and written from there; only the alternatives a class has no field for
(``rated_power`` for ``rated_torque``, a rating for a base torque) are read here.
"""

from __future__ import annotations

from pathlib import Path

from ..excitation.schema import SOURCE_SCHEMA
from .schema import one_of, read_source, together, write_source
from .tables import Table, call


def _rated(t: Table):
    return t.quantity("rated_torque", "torque", None, positive=True)


def reader(kind: str):
    """The reader of a type whose keys are all declared (``excitation.KIND``): the class
    called with the declared keys (torque lists as fractions of ``rated_torque`` if the
    type has that key).

    Parameters
    ----------
    kind : str
        The excitation type.
    """
    from ..excitation.registry import source_entry

    fields = SOURCE_SCHEMA[f"excitation.{kind}"]
    rated = any(f.key == "rated_torque" for f in fields)

    def read(t: Table, base: Path):
        cls = source_entry(kind).cls
        return cls(**read_source(t, fields, cls, rated=_rated(t) if rated else None))
    return read


def writer(kind: str):
    """The writer of a type whose fields are all declared: the fields, defaults left out.

    Parameters
    ----------
    kind : str
        The excitation type.
    """
    return lambda src: write_source(src, SOURCE_SCHEMA[f"excitation.{kind}"])


def _read_propeller(t: Table, base: Path):
    from ..excitation.propeller import PropellerSource

    kw = read_source(t, SOURCE_SCHEMA["excitation.propeller"], PropellerSource,
                     skip=("rated_torque",))
    if not one_of(t, ("rated_torque", "rated_power")):
        raise t.error("give 'rated_torque' or 'rated_power' (with 'rated_speed')",
                      "rated_torque")
    tq = t.quantity("rated_torque", "torque", None, positive=True)
    pw = t.quantity("rated_power", "power", None, positive=True)
    if tq is None:
        at, blades, fr, sp = (kw.pop(k) for k in ("at", "blades", "fractions",
                                                  "rated_speed"))
        return PropellerSource.from_power(at, blades, fr, pw, sp, **kw)
    return PropellerSource(rated_torque=tq, **kw)


def _read_ripple(t: Table, base: Path):
    from ..excitation.propeller import RippleSource

    kw = read_source(t, SOURCE_SCHEMA["excitation.ripple"], RippleSource, rated=_rated(t))
    if len(kw["amplitudes"]) != len(kw["orders"]):
        raise t.error(f"expected {len(kw['orders'])} values (one per order)", "amplitudes")
    return RippleSource(**kw)


def _read_short_circuit(t: Table, base: Path):
    from ..excitation.electric import ShortCircuit

    kw = read_source(t, SOURCE_SCHEMA["excitation.short_circuit"], ShortCircuit,
                     skip=("base_torque",))
    rating = together(t, ("rated_apparent_power", "pole_pairs"),
                      " (base torque = S / synchronous speed)")
    if not one_of(t, ("base_torque", "rated_apparent_power")):
        raise t.error("give 'base_torque', or 'rated_apparent_power' and 'pole_pairs' "
                      "(base torque = S / synchronous speed)", "base_torque")
    if rating:
        s_rated = t.quantity("rated_apparent_power", "power", positive=True)
        pp = t.number("pole_pairs", integer=True, minimum=1)
        args = [kw.pop(k) for k in ("at", "kind", "x_subtransient")]
        f, ta = kw.pop("line_frequency"), kw.pop("armature_time_constant")
        return call(t, ShortCircuit.from_rating, *args, s_rated, pp, f, ta, **kw)
    return ShortCircuit(base_torque=t.quantity("base_torque", "torque", positive=True), **kw)
