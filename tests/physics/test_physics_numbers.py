"""Dimensionless numbers and parcel bookkeeping (lptfoam.physics.numbers)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lptfoam.physics import numbers as nb

AIR_RHO, AIR_MU = 1.2, 1.8e-5


def test_response_time_glass_in_air():
    # anchors 3.1: 20 um glass (2500) in air, tau_p = 3.09e-3 s
    assert nb.particle_response_time(20e-6, 2500.0, AIR_MU) == pytest.approx(3.09e-3, rel=2e-3)


def test_stokes_settling_velocity_reference():
    # anchors 3.1: Stokes velocity of 20 um glass in air 0.03026 m/s
    u = nb.stokes_settling_velocity(20e-6, 2500.0, AIR_RHO, AIR_MU)
    assert u == pytest.approx(0.03026, rel=5e-4)


def test_particle_reynolds_matches_anchor():
    # anchors 3.1: 1 mm glass in water at 0.146 m/s -> Re 146; sign of the slip is ignored
    assert nb.particle_reynolds(1000.0, -0.146, 1e-3, 1e-3) == pytest.approx(146.0)


def test_archimedes_goldschmidt():
    # anchors 3.4: 2.5 mm glass (2526) in air -> Ar = 1.43e6
    assert nb.archimedes(2.5e-3, 2526.0, AIR_RHO, AIR_MU) == pytest.approx(1.43e6, rel=5e-3)


def test_mass_loading_and_density_ratio():
    # hand calculation: 0.01 * 2500 / (0.99 * 1.2)
    assert nb.mass_loading(0.01, 2500.0, 1.2) == pytest.approx(21.0438, rel=1e-5)
    assert nb.density_ratio(2500.0, 1.2) == pytest.approx(2083.33, rel=1e-5)


def test_time_scales():
    assert nb.flow_time_scale(0.3, -2.0) == pytest.approx(0.15)
    assert nb.kolmogorov_time_scale(1.5e-5, 0.15) == pytest.approx(1e-2)
    assert nb.eddy_turnover_time(0.6, 0.3) == pytest.approx(2.0)
    assert nb.stokes_number(1e-3, 1e-2) == pytest.approx(0.1)


def test_biot():
    # sphere: L_c = V/A = d/6
    assert nb.biot(100.0, 1e-3 / 6, 1.0) == pytest.approx(1e-3 / 6 * 100.0)


def test_parcel_relations_are_consistent():
    # lecture: d_eq = n^(1/3) d, V_parcel = n V_particle = pi d_eq^3 / 6, m = rho V
    n, d, rho = np.array([1.0, 8.0, 1000.0]), 1e-4, 2500.0
    d_eq = nb.parcel_equivalent_diameter(n, d)
    assert d_eq[1] == pytest.approx(2e-4)
    assert nb.parcel_volume(n, d) == pytest.approx(math.pi * d_eq**3 / 6)
    assert nb.parcel_mass(n, d, rho) == pytest.approx(rho * math.pi * d_eq**3 / 6)


def test_lecture_particle_count_example():
    # lecture: 1 m^3 vessel, 500 um particles, 50 % -> N_P ~ 1e10 (exactly 7.64e9)
    n = nb.particle_count(0.5, 1.0, 500e-6)
    assert n == pytest.approx(0.5 / (math.pi / 6 * (500e-6) ** 3))
    assert 1e9 < n < 2e10


def test_cost_estimate_normalisation():
    assert nb.cost_estimate(1e5) == pytest.approx(1.0)
    # N log N: ten times the particles costs 10 * 6/5 = 12 times as much
    assert nb.cost_estimate(1e6) == pytest.approx(12.0)


def test_moore_law_table_of_the_lecture():
    # lecture table: N log N = 5e5 2^(y/1.5); y = 5 -> 850 000
    assert nb.moore_law_particle_count(5) == pytest.approx(8.5e5, rel=2e-3)
    # the slide's 10 y (5e6) and 50 y (3.6e13) rows do not satisfy its own equation
    # (7.4e6 and 3.7e14 do); check the equation itself instead
    for years in (10.0, 50.0):
        n = nb.moore_law_particle_count(years)
        assert n * math.log10(n) == pytest.approx(5e5 * 2 ** (years / 1.5), rel=1e-10)


def test_turbulence_from_intensity_hand_values():
    # U = 10 m/s, I = 5 %, l = 0.01 m: k = 1.5 (0.5)^2 = 0.375 m2/s2,
    # epsilon = 0.09^0.75 0.375^1.5 / 0.01 = 3.7734 m2/s3, omega = sqrt(k)/(0.09^0.25 l) = 111.80
    from lptfoam.physics.numbers import turbulence_from_intensity

    k, eps, omega = turbulence_from_intensity(10.0, 0.05, 0.01)
    assert k == pytest.approx(0.375)
    assert eps == pytest.approx(3.7734, rel=1e-4)
    assert omega == pytest.approx(111.80, rel=1e-4)
