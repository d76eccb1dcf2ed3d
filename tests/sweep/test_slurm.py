"""Slurm backend end to end on a real one-node cluster (started by the fixture if needed)."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest
from sweep_helpers import BOGUS, lptfoam_sweep, write_sweep

from lptfoam.sweep.store import Store

pytestmark = [pytest.mark.slurm, pytest.mark.openfoam]

BODY = f"""
[axes.vf]
field = "injection[0].volume_fraction"
values = [0.1, 0.3]

[axes.disp]
field = "{BOGUS}"
values = ["none", "bogusModel"]

[[design]]
kind = "list"
points = [{{ vf = 0.1, disp = "none" }}, {{ vf = 0.3, disp = "none" }},
          {{ vf = 0.3, disp = "bogusModel" }}]

[metrics]
mass = "mass_final"

[slurm]
time = "00:05:00"
throttle = 2
"""


def _squeue_states(job_id: str) -> dict[int, str]:
    p = subprocess.run(["squeue", "-h", "-r", "-j", job_id, "-t", "all", "-o", "%i|%T"],
                       capture_output=True, text=True, timeout=30)  # fmt: skip
    out = {}
    for line in p.stdout.split():
        task, state = line.split("|")
        out[int(task.split("_")[1])] = state
    return out


def test_slurm_sweep_end_to_end_with_a_failing_task(tmp_path, of_env, slurm_cluster):
    sweep = write_sweep(tmp_path / "s.toml", BODY, name="slurm-e2e")
    out = tmp_path / "out"

    dry = lptfoam_sweep("run", str(sweep), "-o", str(out), "--backend", "slurm", "--dry-run",
                        check=True)  # fmt: skip
    script = dry.stdout
    assert "#SBATCH --array=0-2%2" in script and "#SBATCH --ntasks=1" in script
    assert "#SBATCH --cpus-per-task=1" in script and "#SBATCH --time=00:05:00" in script
    assert "-m lptfoam.sweep.task" in script and "CASES=(0 1 2)" in script
    assert not (out / "cases").exists()  # a dry run writes no case and submits nothing

    proc = lptfoam_sweep("run", str(sweep), "-o", str(out), "--backend", "slurm", "--poll",
                         "0.5")  # fmt: skip
    assert proc.returncode == 1, proc.stdout + proc.stderr  # one task failed
    job = re.search(r"job array\(s\) (\d+)", proc.stdout).group(1)
    with Store(out / "results.sqlite") as s:
        rows = {(r["params"]["vf"], r["params"]["disp"]): r for r in s.rows()}
        jobs = s.jobs(active_only=False)
    assert len(rows) == 3 and [j["job_id"] for j in jobs] == [job]
    for key in ((0.1, "none"), (0.3, "none")):
        r = rows[key]
        assert r["status"] == "ok" and r["backend"] == "slurm" and r["metrics"]["mass"] > 0, r
        assert r["job_id"].startswith(f"{job}_")
    bad = rows[(0.3, "bogusModel")]
    assert bad["status"] == "failed" and bad["kind"] == "fatal_error", bad
    assert "bogusModel" in bad["message"]
    # Slurm agrees: the failing array task is FAILED, the others COMPLETED (squeue, no sacct)
    states = _squeue_states(job)
    assert sorted(states.values()) == ["COMPLETED", "COMPLETED", "FAILED"], states
    # each array task wrote its own status file and its own output file
    for r in rows.values():
        st = json.loads((Path(r["case_path"]) / "status.json").read_text())
        assert st["job_id"] == r["job_id"] and st["status"] == r["status"]
    assert len(list((out / "slurm" / "logs").glob(f"{job}_*.out"))) == 3

    # results survive the orchestrator: a lost store is rebuilt from the status files
    for f in out.glob("results.sqlite*"):
        f.unlink()
    lptfoam_sweep("collect", str(out), check=True)
    with Store(out / "results.sqlite") as s:
        assert sorted(r["status"] for r in s.rows()) == ["failed", "ok", "ok"]

    # rerun: nothing to submit; --retry-failed resubmits only the failed task
    again = lptfoam_sweep("run", str(sweep), "-o", str(out), "--backend", "slurm", "--dry-run")
    assert "nothing to submit" in again.stdout
    retry = lptfoam_sweep("run", str(sweep), "-o", str(out), "--backend", "slurm",
                          "--retry-failed", "--poll", "0.5")  # fmt: skip
    assert retry.returncode == 1, retry.stdout + retry.stderr
    job2 = re.search(r"submitted 1 case\(s\) as Slurm job array\(s\) (\d+)", retry.stdout)
    assert job2 and job2.group(1) != job, retry.stdout
    with Store(out / "results.sqlite") as s:
        bad = [r for r in s.rows() if r["status"] == "failed"]
        assert len(bad) == 1 and bad[0]["job_id"] == f"{job2.group(1)}_0"
        assert bad[0]["attempts"] == 2 and bad[0]["kind"] == "fatal_error"
        assert s.counts()["ok"] == 2


def test_slurm_request_and_decomposition_come_from_one_number(tmp_path):
    """n_procs = 2: the sbatch request and the case's decomposeParDict agree."""
    from foamlib import FoamFile

    from lptfoam.sweep.generate import write_variant
    from lptfoam.sweep.sweepdir import SweepDir

    sweep = write_sweep(tmp_path / "s.toml", BODY + "\n[execution]\nn_procs = 2\n", name="np2")
    out = tmp_path / "out"
    dry = lptfoam_sweep("run", str(sweep), "-o", str(out), "--backend", "slurm", "--dry-run",
                        check=True)  # fmt: skip
    assert "#SBATCH --ntasks=2" in dry.stdout and "#SBATCH --nodes=1" in dry.stdout
    sd = SweepDir(out)
    case = sd.cases()[0]
    assert case.n_procs == 2
    path, _, _ = write_variant(sd.manifest()["base"], case, tmp_path / "c")
    assert FoamFile(path / "system" / "decomposeParDict")["numberOfSubdomains"] == 2
