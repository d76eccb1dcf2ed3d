"""`lptfoam export --vtk`: a ParaView opener and foamToVTK output including the cloud."""

import json
import tomllib
from pathlib import Path

import pytest

from lptfoam.advisor.advise import advise
from lptfoam.case.writer import write_case
from lptfoam.report.export import export_case
from lptfoam.run.runner import run_case
from lptfoam.scene import parse_scene

CASES = Path(__file__).resolve().parents[2] / "cases"
pytestmark = pytest.mark.openfoam


def test_export_vtk_writes_cloud_series(tmp_path, of_env):
    data = tomllib.loads((CASES / "settling-column.toml").read_text())
    data["run"]["end_time"], data["run"]["write_interval"] = 0.01, 0.005
    scene = parse_scene(data)
    case = write_case(scene, advise(scene), tmp_path / "col")
    assert run_case(case.path, timeout=300).ok
    out = export_case(case.path)
    assert out.foam_file.exists()
    cloud_series = [p for p in out.series if "lagrangian" in str(p)]
    assert cloud_series, out.series
    entries = json.loads(cloud_series[0].read_text())["files"]
    assert [e["time"] for e in entries][-1] == pytest.approx(0.01)
    vtp = cloud_series[0].parent / entries[-1]["name"]
    assert "NumberOfPoints" in vtp.read_text(errors="replace")[:5000]
