"""The report's Accuracy section names the nearest verification case (issue 14, item 3)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from lptfoam.advisor.advise import advise
from lptfoam.report.accuracy import accuracy, nearest_case, verification_results
from lptfoam.scene import load_scene

CASES = Path(__file__).resolve().parents[2] / "cases"


@pytest.mark.parametrize(
    ("scene", "case"),
    [("settling-column", "column"), ("aerosol-duct", "settling"),
     ("collision-box", "pair-contact"), ("channel-drw", "dispersion"),
     ("archetypes/fluidized-bed", "fluidized-bed")],
)  # fmt: skip
def test_nearest_case_follows_the_plan(scene, case):
    plan = advise(load_scene(CASES / f"{scene}.toml")).to_dict()
    decisions = {d["key"]: d["value"] for d in plan["decisions"]}
    assert nearest_case(decisions).case == case


def test_section_rows_are_the_verification_results():
    path = verification_results()
    assert path is not None
    data = json.loads(path.read_text())
    plan = advise(load_scene(CASES / "settling-column.toml")).to_dict()
    acc = accuracy(plan)
    assert acc is not None and acc.case == "column"
    (column,) = [o for o in data["outcomes"] if o["case"] == "column"]
    assert [r["name"] for r in acc.rows] == [r["name"] for r in column["rows"]]
    assert "OpenFOAM v1912" in acc.run


def test_no_section_without_plan_or_results(tmp_path):
    assert accuracy(None) is None
    plan = advise(load_scene(CASES / "settling-column.toml")).to_dict()
    assert accuracy(plan, tmp_path / "missing.json") is None
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert accuracy(plan, bad) is None


def test_a_plan_file_of_another_shape_is_left_out():
    # a review found a hand-edited lptfoam-plan.json (a number among the decisions) breaking
    # `lptfoam report` with a TypeError
    from lptfoam.report.metrics import _checked_plan

    assert accuracy({"decisions": [1]}) is None or accuracy({"decisions": [1]}).case == "settling"
    assert accuracy({"decisions": "x"}) is None
    assert _checked_plan({"decisions": [7]}) is None
    assert _checked_plan([1, 2]) is None  # type: ignore[arg-type]
    plan = advise(load_scene(CASES / "settling-column.toml")).to_dict()
    assert _checked_plan(plan) == plan
