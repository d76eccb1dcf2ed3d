"""docs/advisor.md is current, and every archetype's plan runs in the real OpenFOAM solver."""

import tomllib
from pathlib import Path

import pytest

from lptfoam.advisor.advise import advise
from lptfoam.advisor.archetypes import ARCHETYPES, markdown
from lptfoam.case.writer import write_case
from lptfoam.run.runner import run_case
from lptfoam.scene import parse_scene

ROOT = Path(__file__).resolve().parents[2]


def test_advisor_doc_is_current():
    doc = (ROOT / "docs" / "advisor.md").read_text()
    assert doc == markdown(), "run: python -m lptfoam.advisor.archetypes > docs/advisor.md"


def test_eight_distinct_archetypes():
    assert len(ARCHETYPES) == 8
    assert len({p for _, p in ARCHETYPES}) == 8


@pytest.mark.openfoam
@pytest.mark.parametrize(("title", "rel"), ARCHETYPES, ids=[t for t, _ in ARCHETYPES])
def test_archetype_plan_runs(title, rel, tmp_path, of_env):
    """Ten solver steps at the advisor's own time step, diagnosed as a success."""
    data = tomllib.loads((ROOT / rel).read_text())
    full = advise(parse_scene(data, base_dir=(ROOT / rel).parent))
    dt = full["time_step"]
    data["run"]["end_time"] = 10 * dt
    data["run"]["write_interval"] = 5 * dt
    # keep the full scene's decisions: a shorter run injects fewer particles, which could
    # otherwise change the parcel budget arithmetic and with it the model set
    data.setdefault("model", {}).update({
        key: full[key] for key in ("solver", "coupling", "collisions", "packing",
                                   "particles_per_parcel", "integration", "drag")
        if full[key] != "none"  # 'none' is the solver's default (and refused where moot)
    })  # fmt: skip
    data["model"]["time_step"] = dt
    scene = parse_scene(data, base_dir=(ROOT / rel).parent)
    plan = advise(scene)
    case = write_case(scene, plan, tmp_path / "case")
    result = run_case(case.path, timeout=300)
    assert result.ok, result.diagnosis
    assert result.summary.records[-1].n_parcels > 0
    log = Path(result.steps[-1].log).read_text()
    assert f"Selecting particle force {plan['drag']}" in log
