"""The MPPIC settling column settles into a packed bed of the expected height, conserving mass.

Reference: a bed of particle volume V_p over a cross-section A packed at alpha_packed has the
height H = V_p / (A alpha_packed) (mass balance; Snider 2001, OpenFOAM MPPICFoam column tutorial).
"""

import tomllib
from pathlib import Path

import pytest

from lptfoam.advisor.advise import advise
from lptfoam.case.writer import write_case
from lptfoam.report.metrics import compute_metrics
from lptfoam.results.case_results import load_results
from lptfoam.run.runner import run_case
from lptfoam.scene import parse_scene

CASES = Path(__file__).resolve().parents[2] / "cases"
pytestmark = pytest.mark.openfoam


@pytest.fixture(scope="module")
def settled(tmp_path_factory):
    data = tomllib.loads((CASES / "settling-column.toml").read_text())
    data["run"]["end_time"] = 0.6  # the bed is formed by 0.6 s (about 15 s of wall time)
    data["run"]["write_interval"] = 0.1
    scene = parse_scene(data)
    plan = advise(scene)
    case = write_case(scene, plan, tmp_path_factory.mktemp("column") / "column")
    result = run_case(case.path, timeout=600)
    assert result.ok, result.diagnosis
    return scene, plan, compute_metrics(load_results(case.path))


def test_bed_height_matches_packing(settled):
    scene, plan, m = settled
    # independent expected height from the scene alone: V_p = alpha V_region
    inj = scene.injection[0]
    v_p = inj.volume_fraction * inj.region.volume
    area = scene.domain.size[0] * scene.domain.size[1]
    expected = v_p / (area * plan["alpha_packed"])
    # parcel rounding changes V_p by < 0.1 %
    assert m["bed_height_expected"] == pytest.approx(expected, rel=2e-3)
    assert m["bed_height"] == pytest.approx(expected, rel=0.05)


def test_particle_mass_is_conserved(settled):
    _, _, m = settled
    masses = m["series"]["mass"]
    assert len(masses) >= 6
    assert max(masses) - min(masses) <= 1e-9 * masses[0]
    assert m["series"]["parcels"][0] == m["series"]["parcels"][-1]


def test_bed_is_at_rest_and_not_overpacked(settled):
    _, plan, m = settled
    speed = sum(u * u for u in m["series"]["mean_velocity"][-1]) ** 0.5
    assert speed < 0.01  # m/s: settled
    assert m["alpha_p_max_cell"] <= plan["alpha_packed"] * 1.02
