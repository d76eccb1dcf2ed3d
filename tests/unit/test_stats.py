"""Particle statistics against direct (independent) computations on synthetic clouds."""

import math

import numpy as np
import pytest

from lptfoam.results.stats import (
    bed_height,
    cloud_stats,
    residence_time,
    segregation_index,
    size_stats,
    slip_velocity,
    up_direction,
    volume_fraction_profile,
    weighted_quantile,
)


def cloud(n=1000, seed=0, d=None):
    rng = np.random.default_rng(seed)
    return {
        "positions": rng.random((n, 3)),
        "U": rng.normal(size=(n, 3)),
        "d": d if d is not None else np.full(n, 1e-3),
        "nParticle": rng.integers(1, 10, n).astype(float),
        "rho": np.full(n, 2500.0),
        "age": rng.random(n),
        "cell": rng.integers(0, 10, n),
    }


def test_mass_and_counts():
    c = cloud()
    st = cloud_stats(c, up_direction((0, 0, -9.81)))
    expected = sum(n * 2500 * math.pi / 6 * 1e-9 for n in c["nParticle"])
    assert st.mass == pytest.approx(expected, rel=1e-12)
    assert st.n_particles == c["nParticle"].sum()
    w = c["nParticle"] / c["nParticle"].sum()  # equal d and rho: mass weights = number weights
    assert st.mean_height == pytest.approx(float((w * c["positions"][:, 2]).sum()))


def test_sauter_and_quantiles_of_two_sizes():
    # 900 particles of 1 mm and 100 of 2 mm
    d = np.r_[np.full(900, 1e-3), np.full(100, 2e-3)]
    c = cloud(n=1000, d=d)
    c["nParticle"] = np.ones(1000)
    s = size_stats(c)
    d32 = (900 * 1e-9 + 100 * 8e-9) / (900 * 1e-6 + 100 * 4e-6)  # sum d^3 / sum d^2
    assert s.sauter == pytest.approx(d32)
    assert s.d50 == pytest.approx(1e-3)
    # mass: 900 units in the small ones, 800 in the large: the mass median is small, d90 large
    assert s.mass_d50 == pytest.approx(1e-3)
    assert s.mass_d90 == pytest.approx(2e-3)
    assert s.mean == pytest.approx(1.1e-3)


def test_weighted_quantile_matches_sorted_sample():
    v = np.arange(1.0, 102.0)
    assert weighted_quantile(v, np.ones_like(v), 0.5) == pytest.approx(51.0)


def test_profile_integrates_to_particle_volume():
    c = cloud()
    centres, alpha = volume_fraction_profile(c, np.array([0, 0, 1.0]), 0.0, 1.0, 1.0, 20)
    vol = (c["nParticle"] * math.pi / 6 * c["d"] ** 3).sum()
    assert (alpha * (1.0 / 20)).sum() == pytest.approx(vol)


def test_bed_height_of_a_step_profile():
    z = np.linspace(0.005, 0.995, 100)
    alpha = np.where(z < 0.4, 0.6, 0.0)
    h = bed_height(z, alpha, 0.3, 0.0)
    assert 0.39 <= h <= 0.41


def test_segregation_sign():
    n = 1000
    d = np.r_[np.full(n // 2, 1e-3), np.full(n // 2, 2e-3)]
    c = cloud(n=n, d=d)
    c["positions"][: n // 2, 2] += 1.0  # small ones on top
    assert segregation_index(c, np.array([0, 0, 1.0])) > 0
    assert segregation_index(cloud(), np.array([0, 0, 1.0])) is None  # monodisperse


def test_slip_and_residence():
    c = cloud()
    carrier = np.zeros((10, 3))
    s = slip_velocity(c, carrier)
    m = c["nParticle"]  # equal d and rho
    assert s == pytest.approx(np.average(np.linalg.norm(c["U"], axis=1), weights=m))
    mean, mx = residence_time(c)
    assert mx == c["age"].max() and mean == pytest.approx(np.average(c["age"], weights=m))
