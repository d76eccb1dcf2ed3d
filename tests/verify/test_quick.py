"""The quick verification set through real OpenFOAM: every quick check must pass."""

from __future__ import annotations

import pytest

from lptfoam.verify.cli import run_verification, selected

pytestmark = pytest.mark.openfoam


@pytest.fixture(scope="module")
def quick_outcomes(tmp_path_factory):
    return run_verification(selected(True, ()), full=False, jobs=2,
                            work=tmp_path_factory.mktemp("verify"))  # fmt: skip


@pytest.mark.parametrize("name", selected(True, ()))
def test_quick_case_passes(quick_outcomes, name):
    out = next(o for o in quick_outcomes if o.case == name)
    assert out.error is None, out.error
    assert out.rows, f"{name} produced no checks"
    bad = [f"{r.name}: {r.measured:.5g} vs {r.reference:.5g} ({r.error:.3g} > {r.tolerance})"
           for r in out.rows if not r.passed]  # fmt: skip
    assert not bad, "; ".join(bad)


@pytest.mark.slow
def test_full_verification(tmp_path):
    outcomes = run_verification(selected(False, ()), full=True, jobs=2, work=tmp_path)
    bad = [f"{o.case}/{r.name}" for o in outcomes for r in o.rows if not r.passed]
    assert not [o.case for o in outcomes if o.error]
    assert not bad, bad
