"""Helpers of the sweep tests: tiny sweep files on the bundled scenes, the CLI in process."""

from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "cases"
SLURM_SCRIPT = ROOT / "scripts" / "slurm-localhost.sh"

# The tiniest runs: settling column (MPPICFoam) to 5 ms in 9 steps with 200 parcels.
TINY_SET = """\
[set]
"run.end_time" = 0.005
"run.write_interval" = 0.005
"run.parcel_budget" = 200
"""
BOGUS = "foam:constant/kinematicCloudProperties:subModels/dispersionModel"


def write_sweep(path: Path, body: str, *, name: str = "tiny", scene: str | None = None,
                tiny: bool = True) -> Path:  # fmt: skip
    """A sweep file on the settling column; ``body`` holds its axes, metrics, ..."""
    scene = scene or str(CASES / "settling-column.toml")
    text = f'name = "{name}"\nscene = "{scene}"\n' + (TINY_SET if tiny else "")
    path.write_text(text + textwrap.dedent(body))
    return path


@dataclass
class Result:
    returncode: int
    stdout: str
    stderr: str


def lptfoam_sweep(*args: str, check: bool = False) -> Result:
    """``lptfoam sweep ARGS`` in this process (the workers it starts are processes anyway)."""
    from click.testing import CliRunner

    from lptfoam.sweep.cli import sweep

    r = CliRunner().invoke(sweep, list(args), catch_exceptions=False)
    res = Result(r.exit_code, r.stdout, r.stderr)
    if check and res.returncode != 0:
        raise AssertionError(f"rc {res.returncode}\n{res.stdout}\n{res.stderr}")
    return res
