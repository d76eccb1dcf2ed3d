"""A liquid carrier under MPPICFoam's implicit packing model (real OpenFOAM).

PackingModels::Implicit gives cells without parcels the density floor rhoMin in its gravity
term deltaT (g & Sf) (1 - rho_c/rho). With OpenFOAM's rhoMin = 1 that factor is -999 in water,
and the alpha solve of the first time step ends in a floating-point exception (seen with
lptfoam's cases before rhoMin was set to the particles' density).
"""

import math
import tomllib
from pathlib import Path

import pytest
from foamlib import FoamFile

from lptfoam.advisor.advise import advise
from lptfoam.case.writer import write_case
from lptfoam.run.runner import run_case
from lptfoam.scene import parse_scene

pytestmark = pytest.mark.openfoam

CASES = Path(__file__).resolve().parents[2] / "cases"


def water_column(end: float) -> dict:
    """The bundled settling column with 1 mm glass beads in water instead of 0.3 mm in air."""
    data = tomllib.loads((CASES / "settling-column.toml").read_text())
    data["name"] = "water-column"
    data["fluid"] = {**data["fluid"], "name": "water", "density": 1000.0, "viscosity": 1e-3}
    data["particles"] = {**data["particles"], "diameter": 1e-3}
    data["run"] = {**data["run"], "end_time": end, "write_interval": end}
    return data


def test_water_column_runs_with_implicit_packing(tmp_path, of_env):
    scene = parse_scene(water_column(0.05), "water-column")
    plan = advise(scene)
    assert (plan["solver"], plan["packing"]) == ("MPPICFoam", "implicit")
    case = write_case(scene, plan, tmp_path / "water").path
    coeffs = FoamFile(case / "constant" / "kinematicCloudProperties")["subModels", "implicitCoeffs"]
    assert coeffs["rhoMin"] == pytest.approx(2526.0) and coeffs["applyGravity"] is True
    result = run_case(case, timeout=300)
    assert result.ok, result.diagnosis
    last = result.summary.records[-1]
    assert last.n_parcels == 3000 and math.isclose(
        last.mass_in_system, result.summary.records[0].mass_in_system, rel_tol=1e-9
    )
    assert result.summary.last_time == pytest.approx(0.05)
