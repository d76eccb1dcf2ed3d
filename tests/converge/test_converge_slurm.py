"""``lptfoam converge --backend slurm``: the same study as job arrays on the real one-node
cluster gives the same estimate as the local run (the runs are bit-identical on v1912)."""

from __future__ import annotations

import json
import sqlite3
from pathlib import Path

import pytest
from click.testing import CliRunner

from lptfoam.cli import main

pytestmark = [pytest.mark.slurm, pytest.mark.openfoam]

SCENE = Path(__file__).resolve().parents[2] / "cases" / "converge" / "settling-particle.toml"


def _study(out: Path, *backend: str) -> dict:
    args = ["converge", str(SCENE), "-o", str(out), "--seeds", "2", "-q", *backend]
    res = CliRunner().invoke(main, args, catch_exceptions=False)
    assert res.exit_code == 0, res.output
    return json.loads((out / "converge.json").read_text())


def test_slurm_study_matches_the_local_one(tmp_path: Path, slurm_cluster: None, of_env: dict):
    slurm = _study(tmp_path / "slurm", "--backend", "slurm")
    with sqlite3.connect(tmp_path / "slurm" / "sweep" / "results.sqlite") as db:
        backends = {b for (b,) in db.execute("SELECT backend FROM cases")}
        jobs = db.execute("SELECT COUNT(*) FROM jobs").fetchone()[0]
    assert backends == {"slurm"} and jobs >= 1  # the runs were array tasks
    local = _study(tmp_path / "local", "-j", "2")
    for data in (slurm, local):
        assert data["chosen"] is not None
    est = [d["metrics"]["settling_velocity"]["ladders"][0]["estimate"] for d in (slurm, local)]
    assert est[0]["kind"] == est[1]["kind"] == "monotonic"
    assert est[0]["order"] == pytest.approx(est[1]["order"], rel=1e-9)
