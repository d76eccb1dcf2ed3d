"""Fixtures for the sweep tests: a real one-node Slurm cluster (started here if none answers)."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest
from sweep_helpers import SLURM_SCRIPT


def _cluster_ok() -> bool:
    """The controller answers (``scontrol ping`` is instant when it is down; sinfo is not)
    and the node takes jobs."""
    if shutil.which("scontrol") is None or shutil.which("sinfo") is None:
        return False
    try:
        ping = subprocess.run(["scontrol", "ping"], capture_output=True, text=True, timeout=20)
        if "is UP" not in ping.stdout:
            return False
        p = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return p.returncode == 0 and any(
        s.strip().rstrip("*~#") in ("idle", "mixed", "allocated", "completing")
        for s in p.stdout.split()
    )


@pytest.fixture(scope="session")
def slurm_cluster() -> None:
    """A Slurm cluster that takes jobs: the one answering, or a one-node one started here
    with ``scripts/slurm-localhost.sh start`` (which installs the Debian packages if needed).

    Never skips: if the cluster cannot be started the test fails with the start log.
    """
    if _cluster_ok():
        return
    try:
        cmd = ["bash", str(SLURM_SCRIPT), "start"]
        if os.geteuid() != 0 and shutil.which("sudo"):
            cmd = ["sudo", "-n", *cmd]  # the daemons and apt-get need root
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired as exc:
        pytest.fail(f"{SLURM_SCRIPT} start timed out: {exc}")
    tail = "\n".join((p.stdout + p.stderr).strip().splitlines()[-40:])
    if p.returncode != 0 or not _cluster_ok():
        pytest.fail(f"could not start the one-node Slurm cluster ({SLURM_SCRIPT} start, "
                    f"rc {p.returncode}):\n{tail}")  # fmt: skip
