"""Drag laws, terminal and minimum-fluidisation velocities (lptfoam.physics.drag)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from lptfoam.physics import drag as dl
from lptfoam.physics.numbers import stokes_settling_velocity

AIR = {"rho_f": 1.2, "mu": 1.8e-5}
WATER = {"rho_f": 1000.0, "mu": 1.0e-3}

ALL_LAWS = [
    dl.SchillerNaumann(),
    dl.SphereDrag(),
    dl.NonSphereDrag(),
    dl.NonSphereDrag(sphericity=0.3),
    dl.TranCongDrag(),
    dl.TranCongDrag(area_ratio=1.2, circularity=0.7),
    dl.WenYu(),
    dl.ErgunWenYu(),
    dl.PlessisMasliyah(),
    dl.Ergun(),
    dl.KochHill(),
]
SN = dl.SchillerNaumann()


# --- single-sphere terminal velocity, anchors 3.1 (independent published numbers) -----------


@pytest.mark.parametrize(
    ("d", "rho_p", "fluid", "u_ref", "rel"),
    [
        (20e-6, 2500.0, AIR, 0.02978, 3e-4),  # 20 um glass in air
        (100e-6, 2500.0, AIR, 0.553, 1e-3),  # 100 um glass in air
        (1e-3, 2500.0, WATER, 0.146, 3e-3),  # 1 mm glass in water
        # Lethe single-particle sedimentation: d 2 mm, 1200 in 1115.6, nu 1.77e-6
        (2e-3, 1200.0, {"rho_f": 1115.6, "mu": 1.77e-6 * 1115.6}, 0.0332, 2e-3),
    ],
)
def test_schiller_naumann_terminal_velocity(d, rho_p, fluid, u_ref, rel):
    u = dl.terminal_velocity(SN, d, rho_p, fluid["rho_f"], fluid["mu"])
    assert u == pytest.approx(u_ref, rel=rel)


def test_terminal_velocity_vectorised_and_signs():
    u = dl.terminal_velocity(SN, [20e-6, 100e-6], 2500.0, 1.2, 1.8e-5)
    assert u == pytest.approx([0.02978, 0.553], rel=1e-3)
    assert dl.terminal_velocity(SN, 1e-3, 1000.0, 1000.0, 1e-3) == 0.0  # neutral
    assert dl.terminal_velocity(SN, 1e-4, 1.2, 1000.0, 1e-3) < 0.0  # a rising bubble


@pytest.mark.parametrize(
    "law",
    [SN, dl.SphereDrag(), dl.NonSphereDrag(), dl.TranCongDrag(), dl.WenYu(), dl.KochHill()],
)
def test_stokes_limit(law):
    # 1 um glass in air: Re ~ 5e-6, every dilute sphere law reduces to Stokes drag
    u = dl.terminal_velocity(law, 1e-6, 2500.0, 1.2, 1.8e-5)
    assert u == pytest.approx(stokes_settling_velocity(1e-6, 2500.0, 1.2, 1.8e-5), rel=1e-4)


@settings(max_examples=60, deadline=None)
@given(
    law=st.sampled_from(ALL_LAWS),
    d=st.floats(1e-6, 1e-2),
    ratio=st.floats(1.5, 8000.0),
    alpha_c=st.floats(0.3, 1.0),
)
def test_terminal_velocity_satisfies_force_balance(law, d, ratio, alpha_c):
    rho_f, mu, g = 1.2, 1.8e-5, 9.81
    rho_p = ratio * rho_f
    u = float(dl.terminal_velocity(law, d, rho_p, rho_f, mu, g=g, alpha_c=alpha_c))
    drho = (rho_p - rho_f) * (1.0 if law.includes_pressure_gradient else alpha_c)
    weight = drho * g * math.pi * d**3 / 6
    assert float(law.force(d, rho_f, mu, u, alpha_c)) == pytest.approx(weight, rel=1e-9)


# --- OpenFOAM's own definitions ---------------------------------------------------------


def test_sphere_drag_is_openfoams_law_not_schiller_naumann():
    # OpenFOAM SphereDragForce.C: CdRe = 24 (1 + Re^(2/3)/6), 0.424 Re above 1000
    sd = dl.SphereDrag()
    assert sd.name == "sphereDrag" and SN.name is None
    assert sd.cd_re(10.0) == pytest.approx(24 * (1 + 10 ** (2 / 3) / 6))
    assert sd.cd_re(2000.0) == pytest.approx(0.424 * 2000.0)
    assert sd.cd_re(1000.0) == pytest.approx(424.0)  # both branches meet at 1000
    assert abs(sd.cd(10.0) / SN.cd(10.0) - 1.0) > 0.02


def test_sp_matches_openfoam_expression():
    # Sp = mass 0.75 mu CdRe / (rho_p d^2), mass = rho_p pi d^3/6 (SphereDragForce.C)
    d, rho_p, mu, re = 3e-4, 2500.0, 1.8e-5, 7.0
    mass = rho_p * math.pi * d**3 / 6
    cdre = 24 * (1 + re ** (2 / 3) / 6)
    assert dl.SphereDrag().sp(d, mu, re) == pytest.approx(mass * 0.75 * mu * cdre / (rho_p * d**2))
    # WenYuDragForce.C: (mass/rho) 0.75 CdRe(alpha Re) mu alpha^-2.65 / (alpha d^2)
    a = 0.7
    cdre_a = 24 * (1 + 0.15 * (a * re) ** 0.687)
    sp_of = (mass / rho_p) * 0.75 * cdre_a * mu * a**-2.65 / (a * d**2)
    assert dl.WenYu().sp(d, mu, re, a) == pytest.approx(sp_of)


def test_force_cd_and_drag_factor_agree():
    # F = C_d (pi d^2/4) rho v^2/2 = 3 pi mu d v f
    d, rho, mu, v = 1e-3, 1000.0, 1e-3, 0.05
    re = rho * v * d / mu
    for law in ALL_LAWS:
        f = law.force(d, rho, mu, v, 0.8)
        assert f == pytest.approx(law.cd(re, 0.8) * math.pi * d**2 / 4 * rho * v**2 / 2)
        assert f == pytest.approx(3 * math.pi * mu * d * v * law.drag_factor(re, 0.8))


def test_wen_yu_is_schiller_naumann_at_unit_alpha():
    re = np.logspace(-3, 4, 50)
    assert dl.WenYu().cd_re(re, 1.0) == pytest.approx(SN.cd_re(re), rel=1e-12)


def test_ergun_wen_yu_switch():
    law, re = dl.ErgunWenYu(), 5.0
    # alpha_c >= 0.8: Wen-Yu; below: (150 alpha_p/alpha_c + 1.75 Re) / (18 alpha_c)
    assert law.drag_factor(re, 0.85) == pytest.approx(dl.WenYu().drag_factor(re, 0.85))
    a = 0.5
    assert law.drag_factor(re, a) == pytest.approx((150 * 0.5 / a + 1.75 * re) / (18 * a))
    assert law.drag_factor(re, a) == pytest.approx(dl.Ergun().drag_factor(re, a) / a)


def test_plessis_masliyah_matches_openfoam_expression():
    # PlessisMasliyahDragForce.C (v1912), written out naively
    re = 3.0
    for a in (0.35, 0.5, 0.8, 0.99):
        c = (1 - a) ** (1 / 3)
        big_a = 26.8 * a**3 / (c**2 * (1 - c) * (1 - c**2) ** 2 + 1e-15)
        big_b = a**2 / (1 - c**2) ** 2
        f_of = (big_a * (1 - a) / a + big_b * re) / (a * 18.0)
        assert dl.PlessisMasliyah().drag_factor(re, a) == pytest.approx(f_of, rel=1e-11)
    # porous-medium law: no Stokes limit, f -> B Re / 18 = Re / 18 at alpha_c = 1
    assert dl.PlessisMasliyah().drag_factor(1e-3, 1.0) == pytest.approx(1e-3 / 18)


def test_non_sphere_drag_haider_levenspiel():
    # Haider & Levenspiel's general fit at phi = 1, coefficients evaluated by hand:
    # a 0.1862, b 0.6529, c 0.4373, d 7185
    re = np.array([0.1, 10.0, 100.0, 1e4])
    expect = 24 / re * (1 + 0.1862 * re**0.6529) + 0.4373 / (1 + 7185 / re)
    assert dl.NonSphereDrag(1.0).cd(re) == pytest.approx(expect, rel=1e-3)
    # standard drag curve C_d(100) = 1.09; the general phi fit lies ~5 % above it
    assert dl.NonSphereDrag(1.0).cd(100.0) == pytest.approx(1.09, rel=0.06)
    cds = [dl.NonSphereDrag(phi).cd(100.0) for phi in (1.0, 0.8, 0.6, 0.3)]
    assert all(a < b for a, b in zip(cds, cds[1:], strict=False))  # less spherical, more drag
    assert dl.NonSphereDrag(0.8).openfoam_coeffs() == {"phi": 0.8}
    with pytest.raises(ValueError, match="sphericity"):
        dl.NonSphereDrag(1.2).cd(10.0)


def test_tran_cong_lecture_form():
    law = dl.TranCongDrag(area_ratio=1.0, circularity=1.0)
    re = 1e12  # Newton range: C_d -> 0.42 (d_A/d_n)^2 / sqrt(c)
    assert law.cd(re) == pytest.approx(0.42, rel=5e-3)
    r, c, re = 1.3, 0.64, 50.0  # full expression of the lecture
    expect = 24 / re * r * (1 + 0.15 / math.sqrt(c) * (r * re) ** 0.687) + 0.42 * r**2 / (
        math.sqrt(c) * (1 + 4.2e4 * (r * re) ** -1.16)
    )
    assert dl.TranCongDrag(r, c).cd(re) == pytest.approx(expect)


def test_koch_hill_branches_and_b_coefficient():
    law = dl.KochHill()
    # dense branch, A = 180: f = (180 alpha_p/alpha_f + B Re)/18, at Re = 0: 10 for alpha 0.5
    assert law.drag_factor(0.0, 0.5) == pytest.approx(10.0)
    # the two A branches nearly meet at alpha_p = 0.4 (Koch & Hill fit)
    lo, hi = law.drag_factor(0.0, 0.6 + 1e-12), law.drag_factor(0.0, 0.6 - 1e-12)
    assert lo == pytest.approx(hi, rel=0.02)
    # B = 9 alpha_f^2 F3, F3 = 0.0673 + 0.212 alpha_p + 0.0232/alpha_f^5 (Koch & Hill; Lethe)
    for af in (0.45, 0.7, 0.95):
        ap = 1 - af
        slope = (law.drag_factor(10.0, af) - law.drag_factor(0.0, af)) * 18 / 10.0
        assert slope == pytest.approx(9 * af**2 * (0.0673 + 0.212 * ap + 0.0232 / af**5), 1e-3)


# --- alpha validation -------------------------------------------------------------------------


@pytest.mark.parametrize("bad", [0.0, -0.1, 1.0 + 1e-9, float("nan"), 2.0])
def test_alpha_c_outside_unit_interval_raises(bad):
    for law in ALL_LAWS:
        with pytest.raises(ValueError, match="alpha_c"):
            law.cd_re(1.0, bad)
    with pytest.raises(ValueError):
        dl.terminal_velocity(SN, 1e-4, 2500.0, 1.2, 1.8e-5, alpha_c=bad)


def test_clip_alpha_c_is_explicit():
    assert dl.clip_alpha_c([1.0000001, 0.5, -1.0]) == pytest.approx([1.0, 0.5, 1e-6])
    with pytest.raises(ValueError):
        SN.cd_re(-1.0)


# --- property tests ---------------------------------------------------------------------------


# alpha_c in (0, 1]: the lower end stops at 1e-12 because alpha_c^-3.65 (Wen-Yu) overflows
# double precision below ~1e-84 -- a property of the law, in OpenFOAM too.
@settings(max_examples=300, deadline=None)
@given(
    law=st.sampled_from(ALL_LAWS),
    re=st.floats(1e-6, 1e5),
    alpha_c=st.floats(1e-12, 1.0),
)
def test_every_law_finite_and_positive(law, re, alpha_c):
    for value in (law.cd_re(re, alpha_c), law.cd(re, alpha_c), law.drag_factor(re, alpha_c)):
        assert np.isfinite(value) and value > 0.0


@settings(max_examples=200, deadline=None)
@given(re=st.floats(1e-6, 1e5))
def test_dilute_limits(re):
    alpha_c = 1.0 - 1e-9
    assume(not 999.0 < re < 1001.0)  # the Newton switch sits at alpha_c Re = 1000
    for law in (dl.WenYu(), dl.ErgunWenYu()):
        assert law.dilute_limit == "SchillerNaumann"
        assert law.drag_factor(re, alpha_c) == pytest.approx(SN.drag_factor(re), rel=1e-7)
    for law in (dl.SphereDrag(), dl.NonSphereDrag(0.7), SN, dl.TranCongDrag()):
        assert law.dilute_limit == "self"
        assert law.drag_factor(re, 0.4) == law.drag_factor(re, 1.0)


def test_koch_hill_stokes_limit():
    assert dl.KochHill().dilute_limit == "Stokes"
    assert dl.KochHill().drag_factor(1e-9, 1.0 - 1e-10) == pytest.approx(1.0, rel=1e-4)


# --- packed and fluidised beds ----------------------------------------------------------------

# CFDEM ErgunTestMPI (anchors 3.3): d 1 mm, eps 0.451335, L 0.0156 m, nu 1.5e-4, rho 10
ERGUN = {"d": 1e-3, "eps": 0.451335, "L": 0.0156, "rho_f": 10.0, "mu": 1.5e-4 * 10.0}


def test_ergun_pressure_drop_reference_numbers():
    e = ERGUN
    for u, dp in ((0.01, 115.1), (0.02, 230.5)):
        grad = dl.ergun_pressure_gradient(u, e["d"], e["eps"], e["rho_f"], e["mu"])
        assert grad * e["L"] == pytest.approx(dp, abs=0.1)
    u_mf = dl.ergun_minimum_fluidization_velocity(
        e["d"], 2000.0, e["rho_f"], e["mu"], e["eps"], inertia=False
    )
    assert u_mf == pytest.approx(0.01454, rel=3e-4)
    # anchors: dP(U_mf) = 167.4 Pa, about the buoyant bed weight 167.1 Pa
    dp_mf = dl.ergun_pressure_gradient(u_mf, e["d"], e["eps"], e["rho_f"], e["mu"]) * e["L"]
    assert dp_mf == pytest.approx(167.4, abs=0.1)


def test_ergun_drag_laws_reproduce_the_packed_bed():
    e = ERGUN
    eps, u_sup = e["eps"], 0.01
    u_int = u_sup / eps  # interstitial slip, as OpenFOAM's Re uses
    re = e["rho_f"] * u_int * e["d"] / e["mu"]
    # lecture Ergun (drag only, carrier sees alpha_f grad p): -dp/dx = beta u_int / alpha_f
    beta = dl.Ergun().beta(e["d"], e["mu"], re, eps)
    assert beta * u_int / eps * e["L"] == pytest.approx(115.1, abs=0.1)
    # OpenFOAM ErgunWenYuDrag (total force, carrier sees grad p): -dp/dx = n F
    n = (1 - eps) / (math.pi * e["d"] ** 3 / 6)
    force = dl.ErgunWenYu().force(e["d"], e["rho_f"], e["mu"], u_int, eps)
    assert n * force * e["L"] == pytest.approx(115.1, abs=0.1)
    # and the suspension force balance is the Ergun minimum fluidisation
    u_mf = dl.ergun_minimum_fluidization_velocity(e["d"], 2000.0, e["rho_f"], e["mu"], eps)
    for law in (dl.Ergun(), dl.ErgunWenYu()):
        slip = dl.terminal_velocity(law, e["d"], 2000.0, e["rho_f"], e["mu"], alpha_c=eps)
        assert slip * eps == pytest.approx(u_mf, rel=1e-9)


def test_wen_yu_minimum_fluidization_goldschmidt():
    # anchors 3.4: 2.5 mm glass (2526) in air (1.2, 1.8e-5) -> U_mf ~ 1.26 m/s
    u = dl.wen_yu_minimum_fluidization_velocity(2.5e-3, 2526.0, 1.2, 1.8e-5)
    assert u == pytest.approx(1.26, abs=0.01)


def test_wen_yu_hindered_settling_is_richardson_zaki():
    # Stokes regime: batch settling u_s = alpha_c u_slip; Wen-Yu gives alpha_c^4.65 u_t,
    # the Richardson & Zaki (1954) exponent for Re_t < 0.2 (independent experiment)
    args = (2e-6, 2500.0, 1000.0, 1e-3)  # Re_t ~ 1e-5
    u_t = dl.terminal_velocity(dl.WenYu(), *args)
    for a in (0.6, 0.8, 0.95):
        u_s = a * dl.terminal_velocity(dl.WenYu(), *args, alpha_c=a)
        assert u_s / u_t == pytest.approx(a**4.65, rel=1e-4)


# --- polydispersity ---------------------------------------------------------------------------


def test_polydisperse_mean_diameter_is_sauter():
    # d = (1, 2), N = (8, 1): chi = (1/2, 1/2), 1/<d> = 1/2 + 1/4 -> 4/3 = sum N d^3/sum N d^2
    assert dl.mass_fractions([1.0, 2.0], [8, 1]) == pytest.approx([0.5, 0.5])
    assert dl.polydisperse_mean_diameter([1.0, 2.0], [8, 1]) == pytest.approx(4.0 / 3.0)


def test_polydisperse_corrections():
    assert dl.polydisperse_correction(1.0, 0.6) == pytest.approx(1.0)
    assert dl.polydisperse_correction(1.0, 0.6, cubic=True) == pytest.approx(1.036)
    p = 1.5
    assert dl.polydisperse_correction(p, 0.6) == pytest.approx(0.6 * p + 0.4 * p**2)
    f = dl.polydisperse_drag_factors(dl.WenYu(), [1e-4, 2e-4], [8, 1], 0.6, 0.1, 1.2, 1.8e-5)
    d_mean = 4.0 / 3.0 * 1e-4
    f_mean = dl.WenYu().drag_factor(1.2 * 0.1 * d_mean / 1.8e-5, 0.6)
    p_i = np.array([1e-4, 2e-4]) / d_mean
    assert f == pytest.approx(f_mean * (0.6 * p_i + 0.4 * p_i**2))


def test_openfoam_registry():
    assert set(dl.OPENFOAM_DRAG_LAWS) == {
        "sphereDrag", "nonSphereDrag", "WenYuDrag", "ErgunWenYuDrag", "PlessisMasliyahDrag"
    }  # fmt: skip
    for name, cls in dl.OPENFOAM_DRAG_LAWS.items():
        assert cls.name == name
    assert dl.drag_law_from_openfoam("nonSphereDrag", {"phi": 0.8}) == dl.NonSphereDrag(0.8)
    with pytest.raises(ValueError, match="unknown"):
        dl.drag_law_from_openfoam("SchillerNaumannDrag")
    for law in (SN, dl.Ergun(), dl.KochHill(), dl.TranCongDrag()):
        assert law.name is None
