"""The README's quick start, `.ci/run` and pyproject.toml agree (issue 9, item 10)."""
import re
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _quick_start_commands() -> list[str]:
    text = (ROOT / "README.md").read_text()
    section = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    return [block.strip() for block in re.findall(r"```bash\n(.*?)```", section, re.S)]


def test_quick_start_has_exactly_two_commands_each_making_a_venv():
    cmds = _quick_start_commands()
    assert len(cmds) == 2, cmds
    for cmd in cmds:
        assert "\n" not in cmd, "each quick-start command is one line"
        # A stock Debian Python refuses a system-wide pip install
        # (externally-managed-environment): each command makes its own venv first.
        assert cmd.startswith("python3 -m venv .venv && . .venv/bin/activate && ")
    assert "torsion report example:" in cmds[0]
    assert cmds[1].endswith("python3 -m pytest")


def test_ci_runs_the_readme_test_command_last_and_runs_ruff():
    ci = (ROOT / ".ci" / "run").read_text().strip().splitlines()
    lines = [ln.strip() for ln in ci if ln.strip() and not ln.lstrip().startswith("#")]
    assert lines[-1] == _quick_start_commands()[1]
    assert any(ln.startswith("ruff check") for ln in lines)


def test_license_is_an_spdx_string():
    # The `license = {text = ...}` table is deprecated by setuptools and stops building
    # in February 2027; PEP 639 wants an SPDX expression.
    meta = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert isinstance(meta["project"]["license"], str)
    assert (ROOT / "LICENSE").is_file()
