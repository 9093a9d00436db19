"""The quick reader of large model files gives what the full readers give.

``torsion.io.fast_toml.parse`` against :mod:`tomllib` (the reference parser) on every
model file shipped and on generated ones; the quick part builder of
``torsion.io.model_file`` against the table readers; and bad values in a large file get
the same located message as in a small one.
"""

import tomllib
from pathlib import Path

import numpy as np
import pytest

import torsion
from torsion.io import model_file
from torsion.io.fast_toml import parse
from torsion.io.tables import header_lines

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted(str(p.relative_to(ROOT)) for d in ("src/torsion/data", "tests/data",
                                                   "tests/bad_models", "examples")
               for p in (ROOT / d).glob("*.toml"))


def chain_text(n: int, seed: int = 0, extra: str = "") -> str:
    rng = np.random.default_rng(seed)
    out = ['[model]\nname = "chain"  # a comment\n']
    for i in range(n):
        out.append(f'[[inertia]]\nname = "d{i}"\ninertia = {float(rng.uniform(0.5, 2))!r}\n'
                   + ("damping = 5\n" if i % 3 == 0 else "") + "\n")
    for i in range(n - 1):
        out.append(f'[[ shaft ]]\nname = "s{i}"\nfrom = "d{i}"\nto = "d{i + 1}"\n'
                   f"stiffness = {float(rng.uniform(1e5, 1e6)):.6e}\n"
                   + ('source = "drawing 7"\n' if i % 5 == 0 else "") + "\n")
    return "".join(out) + extra


@pytest.mark.parametrize("path", FILES)
def test_shipped_files_parse_as_tomllib_does(path):
    text = (ROOT / path).read_text(encoding="utf-8")
    got = parse(text)
    if got is None:
        return  # outside the plain subset: tomllib reads it
    assert got == (tomllib.loads(text), header_lines(text))


@pytest.mark.parametrize("seed", range(5))
def test_generated_plain_files_parse_as_tomllib_does(seed):
    text = chain_text(50, seed)
    got = parse(text)
    assert got is not None
    assert got == (tomllib.loads(text), header_lines(text))


@pytest.mark.parametrize("line", [
    "x = [1, 2]", "x = {a = 1}", "a.b = 1", '"a" = 1', "x = 'lit'", 'x = "esc\\n"',
    "x = +1", "x = 1_000", "x = inf", "x = nan", "x = 01", "x = 1.", "x = 1979-05-27",
    'x = """m"""', "x = 0x1f", "[a.b]", "[[a.b]]", "x = 1\nx = 2", "[t]\n[t]",
    "[[t]]\n[t]", "x = 1\n[[x]]", "x =", "x = \"\\u00e9\"", "x = 1 # c\x01",
])
def test_anything_outside_the_subset_is_left_to_tomllib(line):
    assert parse(line + "\n") is None


def test_quick_parts_equal_the_table_readers(monkeypatch):
    text = chain_text(300, 3)
    quick = torsion.loads(text)
    monkeypatch.setattr(model_file, "_quick", lambda *a: None)
    slow = torsion.loads(text)
    assert quick == slow
    assert [p.source for p in quick.train.inertias] == [p.source for p in slow.train.inertias]


@pytest.mark.parametrize("bad,pattern", [
    ("inertia = -1.0", r"m.toml:\d+: \[\[inertia\]\] #100 'd99', key 'inertia': must not be "
                       r"negative"),
    ("inertia = 1e300", r"key 'inertia': 1e\+300 is outside the range"),
    ("inertia = true", r"key 'inertia': expected a mass moment of inertia"),
    ('inertia = "3 kg"', r"key 'inertia': expected a mass moment of inertia \(kg\*m\^2\)"),
    ("inertia = 1.0\ndampng = 2.0", r"key 'dampng': unknown key \(did you mean 'damping'\?\)"),
])
def test_bad_value_in_a_large_file_is_located(bad, pattern):
    text = chain_text(200, 1).replace('name = "d99"\ninertia = ', 'name = "d99"\nX = ')
    i = text.index("X = ")
    j = text.index("\n", i)
    text = text[:i] + bad + text[j:]
    with pytest.raises(torsion.ModelError, match=pattern):
        torsion.loads(text, source="m.toml")


def test_saved_large_file_is_in_the_quick_subset():
    m = torsion.loads(chain_text(100, 2))
    text = torsion.dumps(m)
    assert parse(text) is not None
    assert torsion.loads(text) == m


def _with_sections(text: str, inner: str) -> str:
    """Every 7th shaft of a chain with a stress section (and one bore)."""
    parts = text.split("[[ shaft ]]\n")
    for i in range(1, len(parts), 7):
        parts[i] = f"diameter = 0.1\ninner_diameter = {inner}\nscf = 1.5\n" + parts[i]
    return "[[ shaft ]]\n".join(parts)


def test_quick_shafts_with_sections_equal_the_table_readers(monkeypatch):
    """The array-level checks of the quick path take the same parts as the readers: some
    shafts with a section and some without (the diameters line up with their bores)."""
    text = _with_sections(chain_text(300, 4), "0.05")
    calls = []
    real = model_file._quick
    monkeypatch.setattr(model_file, "_quick", lambda *a: calls.append(r := real(*a)) or r)
    quick = torsion.loads(text)
    assert all(r is not None for r in calls) and len(calls) == 2   # both lists taken quick
    monkeypatch.setattr(model_file, "_quick", lambda *a: None)
    assert torsion.loads(text) == quick
    assert sum(s.diameter is not None for s in quick.train.shafts) == 43


def test_a_bore_too_large_in_a_large_file_gets_the_readers_message():
    with pytest.raises(torsion.ModelError, match=r"\[\[shaft\]\] #1 's0', key "
                                                 r"'inner_diameter': must be smaller"):
        torsion.loads(_with_sections(chain_text(300, 4), "0.1"), source="m.toml")
