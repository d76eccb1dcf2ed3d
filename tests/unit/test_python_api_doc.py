"""docs/python-api.md: its worked example runs as written, with the real OpenFOAM solver, and
its table names every public name."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import lptfoam

DOC = Path(__file__).resolve().parents[2] / "docs" / "python-api.md"


def _blocks() -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", DOC.read_text(), re.S | re.M)


@pytest.mark.openfoam
def test_the_worked_example_runs(tmp_path, monkeypatch, capsys, of_env):
    monkeypatch.setenv("WM_PROJECT_DIR", of_env["WM_PROJECT_DIR"])
    monkeypatch.chdir(tmp_path)
    blocks = _blocks()
    assert len(blocks) >= 4
    ns: dict[str, object] = {}
    for i, code in enumerate(blocks):
        exec(compile(code, f"{DOC.name} block {i + 1}", "exec"), ns)
    out = capsys.readouterr().out
    run = ns["run"]
    assert isinstance(run, lptfoam.RunResult) and run.ok, run.diagnosis
    assert out.startswith("solver = MPPICFoam: ")
    case = tmp_path / "runs" / "column-short"
    assert ns["report"] == case / "report.html" and (case / "report.html").is_file()
    assert (case / "metrics.json").is_file()
    assert isinstance(ns["results"], lptfoam.Results) and len(ns["results"].snapshots) == 3
    assert "particles.diameter" in out  # the SceneError names the field


def test_the_table_names_every_public_name():
    text = DOC.read_text()
    listed = set(re.findall(r"^\| `(\w+)", text, re.M))
    assert listed == set(lptfoam.__all__) - {"__version__"}
