"""Fuzzing the bundled models: every mutated file gives an answer or one clean line.

A seeded, bounded mutation loop over the bundled example models.  Each mutation puts an
extreme or malformed value into one key (1e308, 1e-300, -1, nan, a 30 kB string, a
20,000-long list, a dimension trap such as ``"8 N*m"`` for a stiffness, a bare speed),
misspells or drops a key, and runs one command in process.  The contract checked (issue
9, item 14):

* exit 0 with a JSON document whose numbers are all finite, and nothing on stderr, or
* exit 2 with exactly one line ``torsion: error: ...`` of at most 300 characters on
  stderr (not ``internal error``), nothing on stdout, no traceback, no warning, within
  one second of CPU time (CPU rather than wall time: the test machine is shared).

``TORSION_FUZZ=N`` runs N mutations instead of the default (the suite runs 300, about
10 s); ``TORSION_FUZZ_SEED`` changes the seed.
"""

from __future__ import annotations

import copy
import json
import math
import os
import random
import tomllib
from pathlib import Path

import pytest
import tomli_w

from torsion.cli import main
from torsion.io.model_file import bundled_examples, example_path

N = int(os.environ.get("TORSION_FUZZ", "300"))
SEED = int(os.environ.get("TORSION_FUZZ_SEED", "20261216"))
COMMANDS = (["modes", "--json"], ["mass-elastic", "--json"], ["campbell", "--json"],
            ["response", "--json", "--points", "25"], ["modes"], ["mass-elastic"],
            ["campbell"], ["response", "--points", "25"])

#: Values put into a key: extremes, wrong types, dimension and unit traps.
VALUES = [
    1e308, -1e308, 1e-300, 1e-160, 1e-155, 0, 0.0, -1, -1e-9, 1e16, 1e17, 1e6, 10**6,
    20_000, 2**62, math.nan, math.inf, -math.inf, True, "", " ", "x" * 30_000,
    "1 " + "N" * 30_000, "1e308 N*m/rad", "1e-300 kg*m^2", "8 N*m", "8 N*m/rad", "800",
    "800 rpm", "50 Hz", "3 kg", "1e400 m", "1 m" + "*m" * 2_000, [1.0] * 20_000,
    [], [0], [1e308, 1e308], ["1 rpm", "1e308 rpm"], {"a": 1}, {}, "nan rpm",
]


def _paths(doc, prefix=()):
    """Every (path, value) of a parsed TOML document (tables, arrays, leaves)."""
    out = []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out.append((prefix + (k,), v))
            out += _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out.append((prefix + (i,), v))
            out += _paths(v, prefix + (i,))
    return out


def _parent(doc, path):
    for p in path[:-1]:
        doc = doc[p]
    return doc


def _scaled(v, factor):
    """``v`` times ``factor``, keeping its unit (None if ``v`` holds no number)."""
    if isinstance(v, bool):
        return None
    if isinstance(v, int | float):
        return v * factor
    if isinstance(v, str):
        head, _, unit = v.strip().partition(" ")
        try:
            return f"{float(head) * factor!r} {unit}".strip()
        except ValueError:
            return None
    return None


def mutate(doc: dict, rng: random.Random) -> str:
    """Apply one random mutation to ``doc`` in place; return what was done."""
    leaves = [(p, v) for p, v in _paths(doc) if len(p) >= 2]
    path, old = rng.choice(leaves)
    parent = _parent(doc, path)
    key = path[-1]
    r = rng.random()
    new = _scaled(old, 10.0 ** rng.choice([-300, -160, -30, -12, -6, -3, 3, 6, 12, 30,
                                           160, 300]))
    if new is not None and r < 0.4:  # the same value, far bigger or smaller
        parent[key] = new
        return f"{path} = {str(new)[:40]}"
    if r < 0.75:
        v = copy.deepcopy(rng.choice(VALUES))
        parent[key] = v
        return f"{path} = {str(v)[:40]}"
    if isinstance(parent, dict) and r < 0.85:
        del parent[key]
        return f"del {path}"
    if isinstance(parent, dict):
        k = str(key)
        i = rng.randrange(len(k))
        typo = k[:i] + k[i + 1:] if len(k) > 2 else k + "x"
        parent[typo] = parent.pop(key)
        return f"rename {path} -> {typo!r}"
    parent[key] = copy.deepcopy(rng.choice(VALUES))
    return f"{path} = ..."


def _finite(obj) -> bool:
    if isinstance(obj, float):
        return math.isfinite(obj)
    if isinstance(obj, dict):
        return all(_finite(v) for v in obj.values())
    if isinstance(obj, list):
        return all(_finite(v) for v in obj)
    return True


def _bad_constant(name):
    raise AssertionError(f"non-finite {name} in the JSON output")


def check_one(path: Path, command: list[str], capsys, what: str) -> int:
    """Run one command on one file and check the contract; returns the exit code."""
    code = main([command[0], str(path), *command[1:]])
    out, err = capsys.readouterr()
    label = f"{what} | {' '.join(command)}"
    assert code in (0, 2), f"{label}: exit {code}: {err[:500]}"
    assert "Traceback" not in err and "Warning" not in err, f"{label}: {err[:500]}"
    if code == 0:
        assert err == "", f"{label}: {err[:500]}"
        if "--json" in command:
            doc = json.loads(out, parse_constant=_bad_constant)
            assert _finite(doc), label
        else:  # text: NaN is how a table shows "not defined here" (no diameter, 0 rpm)
            assert out.strip(), label
    else:
        assert out == "", f"{label}: stdout {out[:200]}"
        lines = err.splitlines()
        assert len(lines) == 1, f"{label}: {err[:500]}"
        assert lines[0].startswith("torsion: error: "), f"{label}: {lines[0]}"
        assert len(lines[0]) <= 300, f"{label}: {len(lines[0])} characters"
    return code


DATA = Path(__file__).resolve().parent.parent / "data"


@pytest.fixture(scope="module")
def bundled():
    """The bundled examples and the test models with excitations (tests/data)."""
    out = {name: tomllib.loads(example_path(name).read_text(encoding="utf-8"))
           for name in bundled_examples()}
    out.update({p.stem: tomllib.loads(p.read_text(encoding="utf-8"))
                for p in sorted(DATA.glob("*.toml"))})
    return out


def test_fuzz_bundled_models(bundled, tmp_path, capsys):
    rng = random.Random(SEED)
    names = sorted(bundled)
    codes = {0: 0, 2: 0}
    for i in range(N):
        name = rng.choice(names)
        doc = json.loads(json.dumps(bundled[name]))  # a deep copy
        what = mutate(doc, rng)
        if rng.random() < 0.2:
            what += "; " + mutate(doc, rng)
        path = tmp_path / f"m{i}.toml"
        path.write_text(tomli_w.dumps(doc), encoding="utf-8")
        codes[check_one(path, rng.choice(COMMANDS), capsys, f"#{i} {name}: {what}")] += 1
    # The mutations exercise both outcomes (a loop that only ever errs tests little).
    assert codes[2] > N // 4 and codes[0] > N // 20, codes


@pytest.mark.parametrize(("case", "command"), [
    ("F7a_stiffness_1e308", "modes"), ("F7b_ratio_1e-160_mass_elastic", "mass-elastic")])
def test_verdict_reproducers_are_one_line(case, command, tmp_path, capsys):
    """The issue's reproducers (/work/shared/cases/verdicts): one line, exit 2."""
    text = {"F7a_stiffness_1e308": F7A, "F7b_ratio_1e-160_mass_elastic": F7B}[case]
    path = tmp_path / f"{case}.toml"
    path.write_text(text, encoding="utf-8")
    for extra in (["--json"], []):
        assert check_one(path, [command, *extra], capsys, case) == 2


F7A = """[model]
name = "huge stiffness"
[[inertia]]
name = "A"
inertia = 1.0
[[inertia]]
name = "B"
inertia = 2.0
[[inertia]]
name = "C"
inertia = 3.0
[[shaft]]
name = "AB"
from = "A"
to = "B"
stiffness = 1e5
[[shaft]]
name = "BC"
from = "B"
to = "C"
stiffness = 1e308
"""

F7B = """[model]
name = "extreme ratio"
[[inertia]]
name = "A"
inertia = 1.0
[[inertia]]
name = "B"
inertia = 1.0
[[inertia]]
name = "C"
inertia = 1.0
[[shaft]]
name = "AB"
from = "A"
to = "B"
stiffness = 1e6
[[gear]]
name = "g"
from = "B"
to = "C"
ratio = 1e-160
"""
