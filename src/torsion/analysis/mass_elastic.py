"""The resolved mass-elastic table: every inertia and connection in SI, with sources."""

from __future__ import annotations

import json
from dataclasses import dataclass

from ..assembly.system import System
from ..model.parts import Gear


@dataclass(frozen=True)
class MassElasticTable:
    """Inertias and connections of a train, resolved to SI.

    Attributes
    ----------
    model : str
        Model name.
    reference : str
        Reference station.
    inertias : list of dict
        ``name``, ``inertia_kg_m2``, ``damping_n_m_s_per_rad``, ``speed_ratio`` (to
        the reference), ``referred_inertia_kg_m2`` (``J * ratio^2``), ``source``,
        ``damping_law`` (``None``, or the speed-dependent propeller law).
    connections : list of dict
        ``name``, ``type`` (shaft/gear), ``from``, ``to``, ``stiffness_n_m_per_rad``
        (``None`` for a rigid mesh), ``damping_n_m_s_per_rad``, ``ratio`` (gears),
        ``referred_stiffness_n_m_per_rad``, ``source``, ``damping_law`` (``None``, or
        the loss-factor law, frequency table or Maxwell element of a shaft; see
        :func:`damping_law_dict`).
    """

    model: str
    reference: str
    inertias: list
    connections: list

    def to_dict(self) -> dict:
        """Return a JSON-ready dict with keys ``model``, ``inertias``, ``connections``."""
        return {"model": self.model, "reference": self.reference,
                "inertias": self.inertias, "connections": self.connections}

    def to_json(self, **kw) -> str:
        """Return :meth:`to_dict` as JSON text.

        Parameters
        ----------
        **kw
            Passed to :func:`json.dumps` (e.g. ``indent=2``).
        """
        return json.dumps(self.to_dict(), **kw)

    def to_text(self) -> str:
        """A fixed-width table for the terminal."""
        out = [f"Mass-elastic data of {self.model!r} (SI; referred to the speed of "
               f"{self.reference!r})", "", "Inertias"]
        out.append(f"  {'name':<20}{'J kg*m^2':>14}{'c N*m*s/rad':>14}{'ratio':>9}"
                   f"{'J ref kg*m^2':>15}  source")
        for r in self.inertias:
            out.append(f"  {r['name']:<20}{r['inertia_kg_m2']:>14.6g}"
                       f"{_c_text(r):>14}{r['speed_ratio']:>9.4g}"
                       f"{r['referred_inertia_kg_m2']:>15.6g}  {r['source']}")
        out += ["", "Connections"]
        out.append(f"  {'name':<20}{'type':<7}{'from':<14}{'to':<14}{'k N*m/rad':>13}"
                   f"{'c N*m*s/rad':>13}{'ratio':>8}  source")
        for r in self.connections:
            k = r["stiffness_n_m_per_rad"]
            ks = "rigid" if k is None else f"{k:.6g}"
            ratio = "" if r.get("ratio") is None else f"{r['ratio']:.4g}"
            out.append(f"  {r['name']:<20}{r['type']:<7}{r['from']:<14}{r['to']:<14}"
                       f"{ks:>13}{_c_text(r):>13}{ratio:>8}"
                       f"  {r['source']}")
        laws = [r for r in self.inertias + self.connections if r.get("damping_law")]
        if laws:
            out += ["", "Damping laws (c above: the constant coefficient, or the law where "
                    "it depends on frequency or speed)"]
            out += [f"  {r['name']:<20}{r['damping_law']['text']}" for r in laws]
        return "\n".join(out)


def _c_text(row: dict) -> str:
    """The damping column: the coefficient, or the law when no constant one exists."""
    law = row.get("damping_law")
    if law is not None and law.get("coefficient_n_m_s_per_rad") is None:
        return law["short"]
    return f"{row['damping_n_m_s_per_rad']:.6g}"


_LAW_SYMBOL = {"loss_factor": "eta", "relative_damping": "psi", "dynamic_magnifier": "M"}


def damping_law_dict(part) -> dict | None:
    """The damping law of a part as a JSON-ready dict, or ``None`` (a plain coefficient).

    Parameters
    ----------
    part : Inertia or Shaft or Gear
        A part of the train.

    Returns
    -------
    dict or None
        ``kind`` (``"loss_factor"``, ``"relative_damping"``, ``"dynamic_magnifier"``,
        ``"table"``, ``"maxwell"`` or ``"propeller"``), its values in SI,
        ``coefficient_n_m_s_per_rad`` (the constant viscous coefficient, or ``None``
        where it depends on frequency or speed), ``short`` (for the table's c column)
        and ``text`` (one line).  A ratio law also gives ``value``, ``loss_factor``
        (``eta``) and ``frequency_rad_s`` (its fixed reference, or ``None``: at the
        excitation frequency of each solve, ``c = eta k / w``).
    """
    import math

    law = getattr(part, "damping_law", None)
    table = getattr(part, "dynamic_table", None)
    if law is None and table is None:
        return None
    if law is not None and hasattr(law, "eta"):        # DampingLaw of a shaft
        sym = _LAW_SYMBOL.get(law.kind, law.kind)
        d = {"kind": law.kind, "value": float(law.value), "loss_factor": float(law.eta),
             "frequency_rad_s": None if law.frequency is None else float(law.frequency)}
        if law.frequency is None:
            d["coefficient_n_m_s_per_rad"] = None
            d["short"] = f"{sym} {law.value:.4g}"
            d["text"] = (f"{law.kind} {sym} = {law.value:.4g} (eta = {law.eta:.4g}) at the "
                         "excitation frequency: c = eta k / w at each frequency w of the "
                         "forced response (c = 0 in the damping ratios of 'torsion modes')")
        else:
            c = float(law.coefficient(part.stiffness))
            hz = law.frequency / (2 * math.pi)
            d["coefficient_n_m_s_per_rad"] = c
            d["short"] = f"{c:.6g}"
            d["text"] = (f"{law.kind} {sym} = {law.value:.4g} (eta = {law.eta:.4g}) at "
                         f"{hz:.4g} Hz: constant c = eta k / w_ref = {c:.6g} N*m*s/rad")
    elif law is not None and hasattr(law, "exponent"):  # PropellerDamping of a station
        d = {"kind": "propeller", "torque_n_m": float(law.torque),
             "speed_rad_s": float(law.speed), "exponent": float(law.exponent),
             "coefficient_n_m_s_per_rad": None, "short": "propeller",
             "text": (f"propeller law Q = Q_r (n / n_r)^p, Q_r = {law.torque:.6g} N*m, "
                      f"n_r = {law.speed * 60 / (2 * math.pi):.6g} rpm, p = "
                      f"{law.exponent:g}: c = p Q_r / n_r (n / n_r)^(p - 1) at each speed "
                      "of the forced response")}
    else:
        d = {"kind": type(law).__name__, "coefficient_n_m_s_per_rad": None,
             "short": "law", "text": repr(law)}
    if table is not None:
        if hasattr(table, "frequency"):            # DynamicTable
            t = {"kind": "table", "frequency_rad_s": [float(x) for x in table.frequency],
                 "damping_kind": table.damping_kind,
                 "stiffness_given": table.stiffness is not None}
            what = " and ".join(x for x in (
                "stiffness" if table.stiffness is not None else "",
                f"{table.damping_kind}" if table.damping_kind else "") if x)
            lo, hi = (table.frequency[0] / (2 * math.pi), table.frequency[-1] / (2 * math.pi))
            ttext = f"table of {what} over {lo:.4g}..{hi:.4g} Hz (forced response only)"
        else:                                      # MaxwellElement
            t = {"kind": "maxwell", "stiffness_n_m_per_rad": float(table.stiffness),
                 "damping_n_m_s_per_rad": float(table.damping)}
            ttext = (f"Maxwell element k_m = {table.stiffness:.6g} N*m/rad in series with "
                     f"c_m = {table.damping:.6g} N*m*s/rad, in parallel (forced response "
                     "only)")
        if law is None:
            d = {**t, "coefficient_n_m_s_per_rad": None, "short": t["kind"], "text": ttext}
        else:
            d["table"] = t
            d["text"] += "; " + ttext
    return d


def _with_law(row: dict, part) -> dict:
    law = damping_law_dict(part)
    row["damping_law"] = law
    if law is not None:
        row["source"] = f"{row['source']}; damping: {law['kind']}"
    return row


def mass_elastic(system: System) -> MassElasticTable:
    """Tabulate the resolved mass-elastic data of an assembled system.

    Parameters
    ----------
    system : System
        From :func:`torsion.assemble`.

    Returns
    -------
    MassElasticTable
    """
    train = system.train
    ratio = dict(zip(system.stations, system.speed_ratio, strict=True))
    inertias = [_with_law({
        "name": p.name, "inertia_kg_m2": p.inertia, "damping_n_m_s_per_rad": p.damping,
        "speed_ratio": float(ratio[p.name]),
        "referred_inertia_kg_m2": float(p.inertia * ratio[p.name] ** 2),
        "source": p.source}, p) for p in train.inertias]
    conns = []
    for c in train.connections:
        end = c.from_ if c.from_ in ratio else c.to
        r = float(ratio[end])
        if isinstance(c, Gear):
            k = c.mesh_stiffness
            conns.append({"name": c.name, "type": "gear", "from": c.from_, "to": c.to,
                          "stiffness_n_m_per_rad": k,
                          "damping_n_m_s_per_rad": c.mesh_damping, "ratio": c.ratio,
                          "referred_stiffness_n_m_per_rad": None if k is None else k * r**2,
                          "source": c.source, "damping_law": None})
        else:
            conns.append(_with_law({
                "name": c.name, "type": "shaft", "from": c.from_, "to": c.to,
                "stiffness_n_m_per_rad": c.stiffness, "damping_n_m_s_per_rad": c.damping,
                "ratio": None, "referred_stiffness_n_m_per_rad": c.stiffness * r**2,
                "source": c.source}, c))
    return MassElasticTable(model=train.name, reference=train.reference_station,
                            inertias=inertias, connections=conns)
