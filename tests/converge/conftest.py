"""The converge tests share the sweep tests' Slurm fixture (the one-node cluster, started if
none answers): it is loaded from tests/sweep/conftest.py, not copied."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

_SWEEP_TESTS = Path(__file__).resolve().parents[1] / "sweep"
if str(_SWEEP_TESTS) not in sys.path:  # its conftest imports sweep_helpers from its folder
    sys.path.insert(0, str(_SWEEP_TESTS))
_spec = importlib.util.spec_from_file_location("_sweep_conftest", _SWEEP_TESTS / "conftest.py")
assert _spec is not None and _spec.loader is not None
_sweep_conftest = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_sweep_conftest)
slurm_cluster = _sweep_conftest.slurm_cluster
