"""`lptfoam report` on a folder that is no OpenFOAM case: exit 2, one line, nothing written
(issue 15, item 6)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from lptfoam.foam.casedir import NotACase
from lptfoam.results.case_results import load_results

ROOT = Path(__file__).resolve().parents[2]


def test_load_results_refuses_a_folder_without_control_dict(tmp_path: Path) -> None:
    (tmp_path / "constant").mkdir()
    with pytest.raises(NotACase, match=r"not an OpenFOAM case \(no system/controlDict\)"):
        load_results(tmp_path)


def test_report_cli_exits_2_and_writes_nothing(tmp_path: Path) -> None:
    folder, out = tmp_path / "photos", tmp_path / "out"
    folder.mkdir()
    (folder / "holiday.jpg").write_bytes(b"\xff\xd8")
    r = subprocess.run(
        [sys.executable, "-m", "lptfoam.cli", "report", str(folder), "-o", str(out)],
        capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    assert r.returncode == 2, r.stdout + r.stderr
    assert r.stderr.strip() == f"{folder}: not an OpenFOAM case (no system/controlDict)"
    assert sorted(p.name for p in folder.iterdir()) == ["holiday.jpg"] and not out.exists()
