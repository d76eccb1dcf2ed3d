"""The one-way solver's frozen carrier comes from a steady single-phase precursor run."""

from __future__ import annotations

import subprocess
import tomllib
from pathlib import Path

import pytest
from foamlib import FoamFile

from lptfoam.advisor.advise import advise
from lptfoam.case.writer import write_case
from lptfoam.scene import parse_scene

CASES = Path(__file__).resolve().parents[2] / "cases"
pytestmark = pytest.mark.openfoam


def test_precursor_flow_becomes_the_frozen_carrier(tmp_path):
    data = tomllib.loads((CASES / "aerosol-duct.toml").read_text())
    data["run"].update(end_time=0.02, write_interval=0.01)
    data["fluid"].update(precursor=True, precursor_iterations=400)
    scene = parse_scene(data)
    plan = advise(scene)
    assert plan["solver"] == "icoUncoupledKinematicParcelFoam"
    case = write_case(scene, plan, tmp_path / "duct").path
    assert (case / "precursor" / "system" / "controlDict").exists()
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}  # plain OpenFOAM, no lptfoam
    proc = subprocess.run(["./Allrun"], cwd=case, env=env, capture_output=True, text=True,
                          timeout=300)  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    pre_log = (case / "precursor" / "log.simpleFoam").read_text()
    assert "SIMPLE solution converged" in pre_log
    u = FoamFile(case / "0" / "U")["internalField"]
    speeds = (u**2).sum(axis=1) ** 0.5  # a developing duct flow, not the uniform start value
    assert speeds.max() > 1.01 and speeds.min() < 0.9
    assert (case / "0" / "phi").exists()
    log = (case / "log.icoUncoupledKinematicParcelFoam").read_text()
    assert "Reading/calculating face flux field phi" in log and log.rstrip().endswith("End")
    assert "Current number of parcels" in log
