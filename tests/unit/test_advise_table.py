"""`lptfoam advise` fits the terminal: one line per decision by default, the basis, threshold
and source with --explain, everything in --json (issue 15, item 7)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def advise(*args: str, columns: int = 80) -> str:
    env = {**os.environ, "COLUMNS": str(columns)}
    r = subprocess.run([sys.executable, "-m", "lptfoam.cli", "advise", *args],
                       capture_output=True, text=True, cwd=ROOT, env=env)  # fmt: skip
    assert r.returncode == 0, r.stderr
    return r.stdout


@pytest.mark.parametrize("scene", ["settling-column", "collision-box", "channel-drw"])
def test_compact_plan_fits_80_columns(scene):
    out = advise(f"cases/{scene}.toml")
    lines = out.splitlines()
    assert max(len(line) for line in lines) <= 80
    assert len(lines) <= 60, len(lines)  # 155 lines when every cell wrapped
    plan = json.loads(advise("--json", f"cases/{scene}.toml"))
    for d in plan["decisions"]:  # one table row per decision
        assert sum(line.startswith(f"│ {d['key']} ") for line in lines) == 1, d["key"]


def test_explain_adds_basis_threshold_and_source():
    out = advise("--explain", "cases/settling-column.toml", columns=200)
    header = next(line for line in out.splitlines() if "decision" in line)
    for col in ("basis", "threshold", "reason", "source"):
        assert col in header
    assert "Snider (2001)" in out  # the packing decision's source
