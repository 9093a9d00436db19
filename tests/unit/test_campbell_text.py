"""The Campbell text table marks margins that set no verdict (issue 9, item 5)."""

from pathlib import Path

from torsion.cli import main

F6 = Path(__file__).resolve().parents[1] / "data" / "F6_orders_typed_rounded.toml"


def test_not_significant_margins_do_not_read_as_failures(capsys):
    assert main(["campbell", "example:diesel-generator"]) == 0
    out = capsys.readouterr().out
    rows = [ln.split() for ln in out.splitlines()
            if ln.split()[-1:] in (["yes"], ["no"]) and len(ln.split()) == 7]
    assert rows, out
    for r in rows:
        result, significant = r[5], r[6]
        # a crossing that is not significant is listed in parentheses, never as FAIL
        assert (result in ("pass", "FAIL")) == (significant == "yes"), r
    assert any(r[5].startswith("(") for r in rows)
    assert "in parentheses: not significant" in out


def test_order_column_holds_a_typed_fraction(capsys):
    assert main(["campbell", str(F6)]) == 0
    out = capsys.readouterr().out
    row = next(ln for ln in out.splitlines() if ln.strip().startswith("2  3.33333"))
    assert row.split()[2] == "1679.89"
