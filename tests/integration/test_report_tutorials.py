"""`lptfoam report` on untouched OpenFOAM tutorials (run briefly by lptfoam's runner)."""

import json
import re
import shutil
from pathlib import Path

import pytest

from lptfoam.report.cloud3d import render_cloud
from lptfoam.report.html import write_report
from lptfoam.run.runner import run_case

pytestmark = pytest.mark.openfoam


def shortened(tutorials: Path, rel: str, dest: Path, end: float = 0.01) -> Path:
    case = dest / Path(rel).name
    shutil.copytree(tutorials / rel, case)
    cd = case / "system" / "controlDict"
    text = re.sub(r"(?m)^endTime\s+\S+;", f"endTime {end};", cd.read_text())
    cd.write_text(re.sub(r"(?m)^writeInterval\s+\S+;", f"writeInterval {end / 2};", text))
    return case


@pytest.mark.parametrize("rel", ["MPPICFoam/column", "MPPICFoam/Goldschmidt"])
def test_report_on_tutorial(rel, tutorials, tmp_path, of_env):
    case = shortened(tutorials, rel, tmp_path)
    result = run_case(case, timeout=300)
    assert result.ok, result.diagnosis
    report = write_report(case, pyvista=False)
    html = report.read_text()
    m = json.loads((case / "metrics.json").read_text())
    # parcel count read from the written cloud equals the solver's own last log line
    log = Path(result.steps[-1].log).read_text()
    last_count = int(re.findall(r"Current number of parcels\s+=\s+(\d+)", log)[-1])
    assert m["series"]["parcels"][-1] == last_count
    assert m["mass_final"] > 0 and abs(m["mass_change_relative"]) < 1e-6
    for section in ("Run health", "Key numbers", "Cloud over time", "Parcel fates",
                    "The cloud in 3-D", "Profiles"):  # fmt: skip
        assert section in html, section
    assert html.count("data:image/png;base64,") >= 5
    assert "http://" not in html and "https://" not in html  # self-contained


def test_pyvista_renders_off_screen():
    import numpy as np

    pts = np.random.default_rng(0).random((200, 3))
    pic = render_cloud(pts, pts, np.zeros(3), np.ones(3))
    assert pic.renderer == "pyvista", pic.renderer
    import base64

    assert base64.b64decode(pic.png_base64)[:8] == b"\x89PNG\r\n\x1a\n"
