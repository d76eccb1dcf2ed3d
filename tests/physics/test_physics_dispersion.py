"""Discrete random walk vs Taylor's dispersion theory (lptfoam.physics.dispersion)."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from lptfoam.physics import dispersion as dp

K, EPS = 1.5, 1.0  # u'^2 = 2k/3 = 1 per component, k/eps = 1.5 s
U_RMS = math.sqrt(2 * K / 3)


def test_openfoam_constants_and_interaction_time():
    assert abs(dp.OPENFOAM_CPS - 0.09**0.75) < 2e-5  # C_mu^(3/4)
    assert dp.drw_eddy_lifetime(K, EPS, c_l=0.3) == pytest.approx(0.45)
    # slow slip: eddy lifetime k/eps; fast slip: crossing time c_ps k^1.5/(eps |U_rel|)
    assert dp.openfoam_turbulent_interaction_time(K, EPS, 0.0) == pytest.approx(1.5)
    t_cross = dp.openfoam_turbulent_interaction_time(K, EPS, 10.0)
    assert t_cross == pytest.approx(0.16432 * K**1.5 / (EPS * 10.0), rel=1e-12)


def test_fluctuation_statistics():
    rng = np.random.default_rng(0)
    u = dp.drw_fluctuation(K, rng, 40000, "textbook")
    assert np.var(u, axis=0) == pytest.approx(np.full(3, 2 * K / 3), rel=0.03)  # lecture
    u = dp.drw_fluctuation(K, rng, 40000, "openfoam")
    # OpenFOAM: sqrt(2k/3)|N| times a random direction -> <|u'|^2> = 2k/3, not 2k
    assert np.mean(np.sum(u**2, axis=1)) == pytest.approx(2 * K / 3, rel=0.03)
    assert np.var(u, axis=0) == pytest.approx(np.full(3, 2 * K / 9), rel=0.05)


def test_taylor_limits():
    t_l = 2.0
    assert dp.taylor_dispersion(1e-4, 3.0, t_l) == pytest.approx(9.0 * 1e-8, rel=1e-3)
    t = 1e3
    assert dp.taylor_dispersion(t, 3.0, t_l) == pytest.approx(2 * 9.0 * t_l * (t - t_l))


@pytest.mark.parametrize(("tau_p", "lifetime"), [(0.0, "random"), (0.3, "random"),
                                                 (0.0, "fixed")])  # fmt: skip
def test_drw_matches_taylor_at_long_times(tau_p, lifetime):
    start = time.perf_counter()
    t_l = dp.drw_lagrangian_time_scale(K, EPS, lifetime=lifetime)
    res = dp.drw_integrate(2000, tau_p, K, EPS, dt=0.1, t_end=40 * 1.5, seed=3, lifetime=lifetime)
    msd = res.mean_square_displacement()
    taylor = dp.taylor_dispersion(res.t, U_RMS, t_l)
    late = res.t > 20 * t_l
    assert msd[late] == pytest.approx(taylor[late], rel=0.1)
    assert time.perf_counter() - start < 2.0


def test_drw_short_time_is_ballistic():
    res = dp.drw_integrate(4000, 0.0, K, EPS, dt=0.01, t_end=0.05, seed=4)
    # Taylor: <x^2> = u'^2 t^2 for t << T_L
    assert res.mean_square_displacement()[-1] == pytest.approx(U_RMS**2 * 0.05**2, rel=0.1)


def test_drw_openfoam_scheme():
    # fluid velocity seen carries 2k/3 of kinetic energy; a new parcel starts unperturbed
    res = dp.drw_integrate(3000, 0.0, K, EPS, dt=0.05, t_end=6.0, seed=5, scheme="openfoam")
    assert np.all(res.u_fluid[1] == 0.0)
    energy = np.mean(np.sum(res.u_fluid[-1] ** 2, axis=1))
    assert energy == pytest.approx(2 * K / 3, rel=0.05)
    # time step >= k/eps: OpenFOAM switches the fluctuation off
    off = dp.drw_integrate(50, 0.0, K, EPS, dt=2.0, t_end=10.0, seed=6, scheme="openfoam")
    assert np.all(off.u_fluid == 0.0) and np.all(off.x == 0.0)


def test_drw_shapes_and_errors():
    res = dp.drw_integrate(7, 0.1, K, EPS, dt=0.1, t_end=1.0, seed=1, record_every=2)
    assert res.x.shape == (6, 7, 3) and res.t[-1] == pytest.approx(1.0)
    with pytest.raises(ValueError):
        dp.drw_integrate(7, 0.1, K, EPS, dt=0.0, t_end=1.0)
    with pytest.raises(ValueError):
        dp.drw_integrate(7, 0.1, K, EPS, dt=0.1, t_end=1.0, scheme="fluent")  # type: ignore[arg-type]
