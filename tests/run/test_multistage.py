"""Folders of several cases (the hopper tutorial), and a cloud that ends empty."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from lptfoam.run.allrun import _plan_steps
from lptfoam.run.errors import RunRefused
from lptfoam.run.multistage import stage_cases
from lptfoam.run.runner import run_case

HOPPER = Path("/usr/share/doc/openfoam-examples/examples/lagrangian/"
              "icoUncoupledKinematicParcelFoam/hopper")  # fmt: skip


def test_the_hoppers_stages_in_the_order_of_its_allrun():
    assert stage_cases(HOPPER) == [HOPPER / "hopperInitialState", HOPPER / "hopperEmptying"]
    case = HOPPER / "hopperInitialState"
    assert stage_cases(case) == [case]


def test_a_stage_takes_its_steps_from_its_block_of_the_parents_allrun():
    plan = _plan_steps(HOPPER / "hopperEmptying", "icoUncoupledKinematicParcelFoam")
    # decomposePar, runParallel and reconstructPar are lptfoam's own (--np)
    assert [s.command for s in plan.pre] == [
        ("restore0Dir",),
        ("blockMesh",),
        ("mapFields", "../hopperInitialState", "-sourceTime", "latestTime"),
    ]
    assert "../hopperInitialState" in plan.pre[2].inputs  # a rerun of stage 1 remaps
    assert plan.parallel  # runParallel $(getApplication): said, lptfoam runs serially
    plan = _plan_steps(HOPPER / "hopperInitialState", "icoUncoupledKinematicParcelFoam")
    assert [s.command for s in plan.pre] == [("blockMesh",)] and plan.post == []
    assert not plan.not_run  # rm -f log.reconstructPar is the Allrun's own bookkeeping


def test_folders_that_are_not_cases_are_refused_with_what_they_hold(tmp_path):
    with pytest.raises(RunRefused, match="not an OpenFOAM case"):
        stage_cases(tmp_path)
    for name in ("b", "a"):
        shutil.copytree(HOPPER / "hopperInitialState", tmp_path / name)
    with pytest.raises(RunRefused, match=r"holds 2 \(a, b\), but no Allrun gives their order"):
        stage_cases(tmp_path)
    p = subprocess.run([sys.executable, "-m", "lptfoam.cli", "run", str(tmp_path)],
                       capture_output=True, text=True, timeout=60)  # fmt: skip
    assert p.returncode == 2 and "holds 2 (a, b)" in p.stderr, p.stderr


@pytest.mark.openfoam
def test_a_cloud_that_ends_empty_with_no_injection_ahead_warns(tmp_path, of_env):
    """hopperEmptying alone (its mapFields step, in the parent's Allrun, does not come with it):
    it finishes cleanly with 0 parcels, a success that says so."""
    case = tmp_path / "hopperEmptying"
    shutil.copytree(HOPPER / "hopperEmptying", case)
    control = case / "system" / "controlDict"
    control.write_text(re.sub(r"(?m)^endTime\s+[^;]+;", "endTime 2e-4;", control.read_text()))
    r = run_case(case, timeout=300)
    assert r.ok and r.diagnosis.severity == "warning", r.diagnosis
    assert [s.name for s in r.steps] == ["blockMesh", "icoUncoupledKinematicParcelFoam"]
    assert any(n.startswith("the cloud has 0 parcels at the end and it has no injection model")
               for n in r.diagnosis.notes)  # fmt: skip


def test_a_block_that_leaves_the_folder_is_no_stage(tmp_path):
    # a review found `( cd .. || exit 1 ... )` taken as a stage: the parent case would run
    from lptfoam.run.allrun import allrun_stages

    folder = tmp_path / "F"
    folder.mkdir()
    allrun = "#!/bin/sh\n(\n    cd .. || exit 1\n    runApplication blockMesh\n)\n"
    (folder / "Allrun").write_text(allrun)
    assert allrun_stages(folder) == []
