"""Regime classification (lptfoam.physics.regime) and Richardson-Zaki."""

from __future__ import annotations

import dataclasses

import pytest

from lptfoam.physics import regime as rg
from lptfoam.physics import richardson_zaki as rz


@pytest.mark.parametrize(("phi", "verdict"), [(0.0, "one-way"), (1e-6, "one-way"),
                                               (1e-5, "two-way"), (1e-3, "two-way"),
                                               (2e-3, "four-way")])  # fmt: skip
def test_elghobashi_coupling(phi, verdict):
    check = rg.coupling_regime(phi)
    assert check.verdict == verdict
    assert check.threshold == (1e-6, 1e-3) and "Elghobashi" in check.source
    assert check.value == phi and check.detail


def test_turbulence_modulation():
    assert rg.turbulence_modulation(1e-4, 1e-4, 1.0).verdict == "enhances-dissipation"
    assert rg.turbulence_modulation(1e-4, 0.1, 1.0).verdict == "enhances-production"
    assert rg.turbulence_modulation(1e-7, 0.1, 1.0).verdict == "not-applicable"
    checks = rg.elghobashi_map(1e-4, 0.1, 1.0)
    assert [c.verdict for c in checks] == ["two-way", "enhances-production"]
    assert checks[1].value == pytest.approx(0.1) and checks[1].threshold == (1e-2,)
    assert len(rg.elghobashi_map(1e-4)) == 1


def test_tracking_and_collision_checks():
    assert rg.tracking_approach(0.05).verdict == "DPM"
    assert rg.tracking_approach(0.3).verdict == "MPPIC"
    assert rg.collision_dominated(0.005).verdict == "no-collisions"
    assert rg.collision_dominated(0.05).verdict == "collisions"
    assert rg.mass_loading_coupling(0.5).verdict == "two-way"
    assert rg.packing_limit(0.7).verdict == "over-packed"
    with pytest.raises(ValueError):
        rg.coupling_regime(1.2)


def test_collision_time_ratio():
    # f_c = n pi d^2 v = 6 phi v / d: phi 0.01, d 1e-4, v 0.1 -> tau_c = 1e-4/(6e-3) s
    assert rg.collision_time(0.01, 1e-4, 0.1) == pytest.approx(1e-4 / 6e-3)
    check = rg.collision_time_ratio(0.1, 0.01, 1e-4, 0.1)
    assert check.verdict == "collision-dominated" and check.value == pytest.approx(6.0)
    assert rg.collision_time_ratio(1e-4, 0.01, 1e-4, 0.1).verdict == "drag-dominated"
    assert rg.collision_time(0.0, 1e-4, 0.1) == float("inf")


def test_checks_are_frozen():
    check = rg.coupling_regime(1e-4)
    with pytest.raises(dataclasses.FrozenInstanceError):
        check.verdict = "x"  # type: ignore[misc]


@pytest.mark.parametrize(("re_t", "n"), [(0.1, 4.65), (1.0, 4.35), (100.0, 4.45 * 100**-0.1),
                                         (1000.0, 2.39), (0.5, 4.35 * 0.5**-0.03)])  # fmt: skip
def test_richardson_zaki_exponent(re_t, n):
    # Richardson & Zaki (1954) branches, anchors 3.2
    assert rz.richardson_zaki_exponent(re_t) == pytest.approx(n)


def test_hindered_settling_velocity():
    assert rz.hindered_settling_velocity(0.1, 0.5, n=4.65) == pytest.approx(0.1 * 0.5**4.65)
    assert rz.hindered_settling_velocity(0.1, 0.5, re_t=0.01) == pytest.approx(0.1 * 0.5**4.65)
    assert rz.hindered_settling_velocity(0.1, [1.0, 0.5], re_t=1000.0) == pytest.approx(
        [0.1, 0.1 * 0.5**2.39]
    )
    with pytest.raises(ValueError):
        rz.hindered_settling_velocity(0.1, 1.5, n=4.65)
    with pytest.raises(ValueError):
        rz.hindered_settling_velocity(0.1, 0.5)
