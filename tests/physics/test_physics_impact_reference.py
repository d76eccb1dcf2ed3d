"""Head-on Hertzian impact references under OpenFOAM's damped law (collisions.py)."""

from __future__ import annotations

import math

import pytest

from lptfoam.physics import collisions as co

D, RHO, E, NU = 2e-3, 2500.0, 5e6, 0.35


def test_equal_spheres_reduced_mass_and_radius():
    # hand: m = 2500 pi (2e-3)^3 / 6 = 1.0472e-5 kg, M = m/2, R = d/4, E* = E/(2(1 - nu^2))
    ref = co.openfoam_pair_head_on(D, RHO, E, NU, 1.0, 0.9)
    assert ref.m_eff == pytest.approx(5.23599e-6, rel=1e-5)
    assert ref.r_eff == pytest.approx(5e-4)
    assert ref.e_star == pytest.approx(5e6 / (2 * (1 - 0.35**2)), rel=1e-12)
    assert ref.k_n == pytest.approx(4 / 3 * ref.e_star * math.sqrt(5e-4), rel=1e-12)


@pytest.mark.parametrize("v", [0.5, 1.0, 2.0])
def test_hertz_time_matches_the_textbook_form(v):
    # LIGGGHTS / anchors 3.7: t_H = 2.87 (m*^2 / (R* E*^2 v))^(1/5); the exact coefficient is
    # 3.2181 (3/4)^(2/5) = 2.8683
    ref = co.openfoam_pair_head_on(D, RHO, E, NU, v, 0.9)
    textbook = 2.8683 * (ref.m_eff**2 / (ref.r_eff * ref.e_star**2 * v)) ** 0.2
    assert ref.t_hertz == pytest.approx(textbook, rel=1e-4)


def test_equal_spheres_hertz_time_closed_form():
    # hand: with M = rho pi d^3 / 12, R = d/4, (M/k)^0.4 = (pi rho d^2.5 / (8 E*))^0.4, so
    # t_H = 3.2181 (pi/8)^0.4 d (rho/E*)^0.4 v^-0.2 = 2.2142 d (rho/E*)^0.4 v^-0.2
    ref = co.openfoam_pair_head_on(D, RHO, E, NU, 1.0, 0.9)
    assert ref.t_hertz == pytest.approx(2.2142 * D * (RHO / ref.e_star) ** 0.4, rel=1e-4)


@pytest.mark.parametrize("e", [0.5, 0.9])
def test_damped_law_gives_the_target_restitution(e):
    ref = co.openfoam_pair_head_on(D, RHO, E, NU, 1.0, e)
    assert ref.restitution == pytest.approx(e, abs=1e-5)
    # the dashpot lengthens the contact: never shorter than elastic Hertz
    assert ref.contact_time > ref.t_hertz


def test_elastic_impact_is_hertz():
    # e = 1: no dashpot; the integrated contact time is the elastic Hertz time
    ref = co.openfoam_pair_head_on(D, RHO, E, NU, 1.0, 1.0)
    assert ref.alpha == 0.0
    assert ref.restitution == pytest.approx(1.0, abs=1e-6)
    assert ref.contact_time == pytest.approx(ref.t_hertz, rel=1e-4)


def test_contact_time_scales_as_v_to_minus_one_fifth_for_any_alpha():
    # OpenFOAM's delta^(1/4) dashpot keeps the law self-similar (Tsuji et al. 1992): e and
    # t / t_H are the same at every speed
    a, b = (co.openfoam_pair_head_on(D, RHO, E, NU, v, 0.5) for v in (0.5, 2.0))
    assert a.restitution == pytest.approx(b.restitution, abs=1e-6)
    assert a.contact_time / b.contact_time == pytest.approx(4.0**0.2, rel=1e-4)
