"""Beverloo discharge and random packing bounds (lptfoam.physics.granular)."""

from __future__ import annotations

import math

import pytest

from lptfoam.physics import granular as gr


def test_beverloo_circular_by_hand():
    # 0.58 * 1500 * sqrt(9.81) * (0.024 - 1.5 * 0.004)^2.5 = 870 * 3.13209 * 4.34691e-5
    assert gr.beverloo(0.024, 0.004, 1500.0) == pytest.approx(0.118450, rel=1e-5)


def test_beverloo_square_is_4_over_pi_of_the_circle():
    # reduced square: A = (a - kd)^2, D_h = a - kd -> (4 C/pi) rho_b sqrt(g) (a - kd)^2.5
    assert gr.beverloo_rectangular(0.024, 0.024, 0.004, 1500.0) == pytest.approx(
        4 / math.pi * 0.118450, rel=1e-5
    )


def test_beverloo_long_slot_matches_nedderman_slot_form():
    # Nedderman (1992): slot W = 1.03 rho_b sqrt(g) (L - kd)(b - kd)^1.5; the hydraulic form
    # tends to 4 sqrt(2) C/pi = 1.0444 (within 2 %)
    L, b, d, rho_b = 10.0, 0.024, 0.004, 1500.0
    slot = 1.03 * rho_b * math.sqrt(9.81) * (L - 1.5 * d) * (b - 1.5 * d) ** 1.5
    assert gr.beverloo_rectangular(b, L, d, rho_b) == pytest.approx(slot, rel=0.02)


def test_beverloo_refuses_an_orifice_below_k_d():
    with pytest.raises(ValueError, match="no flow"):
        gr.beverloo(0.005, 0.004, 1500.0)


def test_packing_bounds_and_bulk_density():
    # Onoda & Liniger (1990) 0.555; Scott & Kilgour (1969) 0.6366
    assert gr.RANDOM_LOOSE_PACKING.fraction == pytest.approx(0.555)
    assert gr.RANDOM_CLOSE_PACKING.fraction == pytest.approx(0.637, abs=1e-3)
    assert "Onoda" in gr.RANDOM_LOOSE_PACKING.source and "Scott" in gr.RANDOM_CLOSE_PACKING.source
    assert gr.bulk_density(0.6, 2500.0) == pytest.approx(1500.0)
    with pytest.raises(ValueError):
        gr.bulk_density(1.2, 2500.0)
