"""Hard- and soft-sphere collisions and OpenFOAM's pairSpringSliderDashpot."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from lptfoam.physics import collisions as co

# --- hard sphere: event time --------------------------------------------------------------


def test_collision_time_head_on_miss_recede_overlap():
    x1, x2 = np.zeros(3), np.array([1.0, 0.0, 0.0])
    v = np.array([1.0, 0.0, 0.0])
    # gap 1 - 0.2 closed at unit speed
    assert co.hard_sphere_collision_time(x1, v, x2, np.zeros(3), 0.1, 0.1) == pytest.approx(0.8)
    # grazing at an offset larger than r1 + r2 never touches
    x2_off = np.array([1.0, 0.25, 0.0])
    assert co.hard_sphere_collision_time(x1, v, x2_off, np.zeros(3), 0.1, 0.1) == math.inf
    assert co.hard_sphere_collision_time(x1, -v, x2, np.zeros(3), 0.1, 0.1) == math.inf
    assert co.hard_sphere_collision_time(x1, v, x2, v, 0.1, 0.1) == math.inf  # parallel
    assert co.hard_sphere_collision_time(x1, v, x2, np.zeros(3), 0.6, 0.6) == 0.0  # overlap


def test_collision_time_oblique_and_vectorised():
    # offset b = 0.1 with r1 + r2 = 0.2: contact when the x-gap is sqrt(0.04 - 0.01)
    x1 = np.zeros((2, 3))
    x2 = np.array([[1.0, 0.1, 0.0], [2.0, 0.0, 0.0]])
    v1 = np.array([[2.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    t = co.hard_sphere_collision_time(x1, v1, x2, np.zeros((2, 3)), 0.1, 0.1)
    assert t == pytest.approx([(1.0 - math.sqrt(0.03)) / 2.0, 1.8])


# --- hard sphere: impulses ----------------------------------------------------------------


def test_head_on_collision_matches_anchor_formula():
    # anchors 3.5: v1' = v1 - (1+e) m2/(m1+m2) [(v1 - v2).n] n
    m1, m2, e = 2.0, 3.0, 0.7
    v1, v2 = np.array([1.5, 0.0, 0.0]), np.array([-0.5, 0.0, 0.0])
    out = co.hard_sphere_collision(
        np.zeros(3), v1, np.zeros(3), m1, 0.1, [0.2, 0, 0], v2, np.zeros(3), m2, 0.1, e
    )
    vn = 2.0
    assert out.v1 == pytest.approx(v1 - (1 + e) * m2 / (m1 + m2) * vn * np.array([1, 0, 0]))
    assert out.v2 == pytest.approx(v2 + (1 + e) * m1 / (m1 + m2) * vn * np.array([1, 0, 0]))


def _kinetic(m, r, v, w):
    inertia = 0.4 * m * r**2
    return 0.5 * m * np.dot(v, v) + 0.5 * inertia * np.dot(w, w)


vec = st.tuples(*[st.floats(-10.0, 10.0)] * 3).map(np.array)
spin = st.tuples(*[st.floats(-100.0, 100.0)] * 3).map(np.array)
unit = (
    st.tuples(*[st.floats(-1.0, 1.0)] * 3)
    .map(np.array)
    .filter(lambda a: np.linalg.norm(a) > 0.1)
    .map(lambda a: a / np.linalg.norm(a))
)


@settings(max_examples=100, deadline=None)
@given(
    m1=st.floats(1e-3, 10.0),
    m2=st.floats(1e-3, 10.0),
    r1=st.floats(1e-3, 1.0),
    r2=st.floats(1e-3, 1.0),
    v1=vec,
    v2=vec,
    w1=spin,
    w2=spin,
    n=unit,
    x1=vec,
    e=st.floats(0.0, 1.0),
    mu=st.floats(0.0, 1.0),
    zeta=st.floats(-1.0, 1.0),
)
def test_hard_sphere_conservation_laws(m1, m2, r1, r2, v1, v2, w1, w2, n, x1, e, mu, zeta):
    x2 = x1 + (r1 + r2) * n
    v12 = (v1 - v2) + np.cross(r1 * w1 + r2 * w2, n)
    vn = float(np.dot(v12, n))
    assume(vn > 1e-6)
    out = co.hard_sphere_collision(x1, v1, w1, m1, r1, x2, v2, w2, m2, r2, e, mu, zeta)
    scale_p = m1 * np.linalg.norm(v1) + m2 * np.linalg.norm(v2) + 1.0
    # linear momentum
    p0, p1 = m1 * v1 + m2 * v2, m1 * out.v1 + m2 * out.v2
    assert np.allclose(p0, p1, atol=1e-10 * scale_p)
    # normal restitution exactly e
    v12_new = (out.v1 - out.v2) + np.cross(r1 * out.w1 + r2 * out.w2, n)
    assert float(np.dot(v12_new, n)) == pytest.approx(-e * vn, rel=1e-9, abs=1e-9)
    # angular momentum about the origin (hence about the contact point)
    i1, i2 = 0.4 * m1 * r1**2, 0.4 * m2 * r2**2

    def ang(v_a, w_a, v_b, w_b):
        return m1 * np.cross(x1, v_a) + i1 * w_a + m2 * np.cross(x2, v_b) + i2 * w_b

    scale_l = scale_p * (np.linalg.norm(x1) + np.linalg.norm(x2) + 1.0) + i1 * 100 + i2 * 100
    assert np.allclose(ang(v1, w1, v2, w2), ang(out.v1, out.w1, out.v2, out.w2),
                       atol=1e-9 * scale_l)  # fmt: skip
    # energy never created
    ke0 = _kinetic(m1, r1, v1, w1) + _kinetic(m2, r2, v2, w2)
    ke1 = _kinetic(m1, r1, out.v1, out.w1) + _kinetic(m2, r2, out.v2, out.w2)
    assert ke1 <= ke0 * (1.0 + 1e-10) + 1e-12
    # the impulse obeys the sliding or the sticking rule
    jn = -float(np.dot(out.impulse, n))
    jt = np.linalg.norm(out.impulse + jn * n)
    if out.sliding:
        assert jt == pytest.approx(mu * jn, rel=1e-9, abs=1e-12)
    else:
        assert jt <= mu * jn * (1 + 1e-9) + 1e-12
        vt, vt_new = v12 - vn * n, v12_new - np.dot(v12_new, n) * n
        assert np.allclose(vt_new, -zeta * vt, atol=1e-9 * (np.linalg.norm(vt) + 1.0))


@settings(max_examples=80, deadline=None)
@given(
    m=st.floats(1e-3, 10.0),
    r=st.floats(1e-3, 1.0),
    v=vec,
    w=spin,
    normal=unit,
    e=st.floats(0.0, 1.0),
    mu=st.floats(0.0, 1.0),
    zeta=st.floats(-1.0, 1.0),
)
def test_wall_collision_properties(m, r, v, w, normal, e, mu, zeta):
    vn = -float(np.dot(v, normal))  # approach speed towards the wall
    assume(vn > 1e-6)
    out = co.hard_sphere_wall_collision(v, w, m, r, normal, e, mu, zeta)
    assert -float(np.dot(out.v1, normal)) == pytest.approx(-e * vn, rel=1e-9, abs=1e-9)
    # angular momentum about the contact point is conserved (the impulse acts there)
    arm = r * normal  # contact point -> centre
    inertia = 0.4 * m * r**2
    l0 = m * np.cross(arm, v) + inertia * w
    l1 = m * np.cross(arm, out.v1) + inertia * out.w1
    assert np.allclose(l0, l1, atol=1e-9 * (np.linalg.norm(l0) + m * r + inertia * 100))
    assert _kinetic(m, r, out.v1, out.w1) <= _kinetic(m, r, v, w) * (1 + 1e-10) + 1e-12
    assert np.all(out.v2 == 0.0) and np.all(out.w2 == 0.0)


def test_sticking_wall_impact_ends_rolling():
    # rough floor, zeta = 0: the contact point stops sliding (v_t' = 0, pure rolling)
    m, r = 1.0, 0.1
    v, w = np.array([2.0, 0.0, -1.0]), np.zeros(3)
    out = co.hard_sphere_wall_collision(v, w, m, r, [0, 0, 1.0], e=0.5, mu=10.0, zeta=0.0)
    assert not out.sliding
    contact_velocity = out.v1 + np.cross(out.w1, np.array([0, 0, -r]))
    assert contact_velocity[0] == pytest.approx(0.0, abs=1e-12)
    assert out.v1[0] == pytest.approx(2.0 * 5.0 / 7.0)  # classic 5/7 rolling speed
    assert out.v1[2] == pytest.approx(0.5)


def test_invalid_coefficients_raise():
    with pytest.raises(ValueError):
        co.hard_sphere_impulse([1.0, 0, 0], [1.0, 0, 0], 1.0, 1.0, e=1.2)
    with pytest.raises(ValueError):
        co.hard_sphere_impulse([1.0, 0, 0], [1.0, 0, 0], 1.0, 1.0, e=0.5, zeta=2.0)


# --- linear spring-dashpot ----------------------------------------------------------------


def test_damping_ratio_reference_and_round_trip():
    # anchors 3.6: e = 0.9 -> zeta = 0.03352
    assert co.damping_ratio_from_restitution(0.9) == pytest.approx(0.03352, abs=5e-6)
    e = np.array([0.05, 0.3, 0.9, 0.999])
    zeta = co.damping_ratio_from_restitution(e)
    assert co.restitution_from_damping_ratio(zeta) == pytest.approx(e, rel=1e-12)
    assert co.damping_ratio_from_restitution(1.0) == 0.0
    assert co.damping_ratio_from_restitution(0.0) == 1.0
    assert co.restitution_from_damping_ratio(1.5) == 0.0


@pytest.mark.parametrize("e", [0.95, 0.7, 0.3])
def test_lsd_analytic_vs_numeric(e):
    m_eff, k_n, v = 2e-3, 5e4, 1.3
    eta = co.lsd_damping_coefficient(e, k_n, m_eff)
    res = co.integrate_normal_collision(m_eff, v, k_n, b=1.0, eta=eta)
    assert res.separated
    assert res.restitution == pytest.approx(e, rel=1e-2)
    assert res.contact_time == pytest.approx(co.lsd_contact_time(k_n, m_eff, eta), rel=1e-2)
    assert res.max_overlap == pytest.approx(co.lsd_max_overlap(v, k_n, m_eff, eta), rel=1e-2)
    # lecture bound delta_max <= v t_coll / pi
    assert res.max_overlap <= v * co.lsd_contact_time(k_n, m_eff, eta) / math.pi
    # anchors 3.6: t_c = pi / (omega0 sqrt(1 - zeta^2))
    zeta = co.damping_ratio_from_restitution(e)
    t_c = math.pi / (math.sqrt(k_n / m_eff) * math.sqrt(1 - zeta**2))
    assert co.lsd_contact_time(k_n, m_eff, eta) == pytest.approx(t_c, rel=1e-12)


def test_lsd_stiffness_for_overlap_inverts_max_overlap():
    k = co.lsd_stiffness_for_overlap(1e-3, 2.0, 1e-4)
    assert co.lsd_max_overlap(2.0, k, 1e-3) == pytest.approx(1e-4)


def test_overdamped_contact_time_is_infinite():
    assert co.lsd_contact_time(1.0, 1.0, eta=3.0) == math.inf


# --- Hertz and time steps -----------------------------------------------------------------

# Goldschmidt tutorial solids (anchors 3.7): d 2.5 mm, rho 2526, E 1e8, nu 0.35
D, RHO, E_MOD, NU = 2.5e-3, 2526.0, 1e8, 0.35
MASS = RHO * math.pi * D**3 / 6


def test_hertz_contact_time_vs_integration_and_anchor_formula():
    e_star = co.effective_modulus(E_MOD, NU)
    r_star = co.effective_radius(D / 2, D / 2)
    m_star = co.effective_mass(MASS, MASS)
    k = co.hertz_stiffness(e_star, r_star)
    t_lecture = co.hertz_contact_time(m_star, k, 1.0)
    res = co.integrate_normal_collision(m_star, 1.0, k, b=1.5)
    assert res.restitution == pytest.approx(1.0, abs=1e-6)
    assert res.contact_time == pytest.approx(t_lecture, rel=1e-2)
    exact = co.hertz_contact_time(m_star, k, 1.0, coeff=co.HERTZ_CONTACT_TIME_COEFF)
    assert res.contact_time == pytest.approx(exact, rel=1e-6)
    # anchors 3.7: dt_H = 2.87 (m*^2 / (R* E*^2 v))^(1/5) = 1.0e-4 s at 1 m/s
    dt_h = 2.87 * (m_star**2 / (r_star * e_star**2 * 1.0)) ** 0.2
    assert t_lecture == pytest.approx(dt_h, rel=1e-2)
    assert dt_h == pytest.approx(1.0e-4, rel=0.05)


def test_rayleigh_time_step_goldschmidt():
    # anchors 3.7: dt_R = 3.47e-5 s
    g = co.shear_modulus(E_MOD, NU)
    assert co.rayleigh_time_step(D / 2, RHO, g, NU) == pytest.approx(3.47e-5, rel=2e-3)


def test_effective_properties():
    assert co.effective_mass(2.0, 2.0) == pytest.approx(1.0)
    assert co.effective_mass(2.0) == pytest.approx(2.0)  # wall
    assert co.effective_radius(1.0) == pytest.approx(1.0)  # flat wall
    assert co.effective_modulus(1e9, 0.3, 2e9, 0.2) == pytest.approx(
        1 / ((1 - 0.09) / 1e9 + (1 - 0.04) / 2e9)
    )


def test_tangential_rule():
    # sticking: |k delta + eta v| <= f |F_n|
    f, slide = co.tangential_contact_force(10.0, [1e-4, 0, 0], [0.01, 0, 0], 1e3, 1.0, 0.5)
    assert not slide and f == pytest.approx([-0.11, 0.0, 0.0])
    # sliding: Coulomb force opposite to the slip velocity
    f, slide = co.tangential_contact_force(10.0, [1e-2, 0, 0], [0, -2.0, 0], 1e3, 1.0, 0.5)
    assert slide and f == pytest.approx([0.0, 5.0, 0.0])
    # OpenFOAM tests the spring part only: 1e3 * 4e-3 = 4 < 5 -> sticks despite the dashpot
    f, slide = co.tangential_contact_force(
        10.0, [4e-3, 0, 0], [3.0, 0, 0], 1e3, 1.0, 0.5, openfoam=True
    )
    assert not slide and f == pytest.approx([-7.0, 0.0, 0.0])


# --- OpenFOAM pairSpringSliderDashpot -----------------------------------------------------


def _integrate_openfoam_law(alpha, b, m_eff, r_eff, e_star, v0, n_steps=4000):
    """Independent check: explicit midpoint (RK2) on OpenFOAM's normal force, batched in v0."""
    v0 = np.atleast_1d(np.asarray(v0, dtype=float))
    k_n = 4.0 / 3.0 * math.sqrt(r_eff) * e_star
    scale = (m_eff * v0**2 / k_n) ** (1.0 / (b + 1.0)) / v0  # elastic time scale
    h = 4.0 * scale / n_steps

    def acc(x, v):
        xp = np.maximum(x, 0.0)
        f = k_n * xp**b + alpha * math.sqrt(m_eff * k_n) * xp**0.25 * v
        return np.where(x > 0.0, -f / m_eff, 0.0)

    x, v = np.zeros_like(v0), v0.copy()
    e_out = np.full_like(v0, np.nan)
    for _ in range(4 * n_steps):
        xm = x + 0.5 * h * v
        vm = v + 0.5 * h * acc(x, v)
        xn, vn = x + h * vm, v + h * acc(xm, vm)
        crossed = np.isnan(e_out) & (xn <= 0.0) & (x > 0.0)
        frac = np.where(crossed, x / np.where(crossed, x - xn, 1.0), 0.0)
        e_out = np.where(crossed, -(v + frac * (vn - v)) / v0, e_out)
        x, v = xn, vn
        if not np.any(np.isnan(e_out)):
            break
    return e_out


@pytest.mark.parametrize("e", [0.97, 0.9, 0.7, 0.5])
def test_openfoam_alpha_reproduces_target_restitution(e):
    alpha = co.openfoam_alpha_for_restitution(e, b=1.5)
    e_star = co.openfoam_pair_moduli(E_MOD, NU)[0]
    r_eff = D * D / (2 * (D + D))  # OpenFOAM: R = 0.5 dA dB/(dA + dB)
    m_eff = MASS / 2
    e_num = _integrate_openfoam_law(alpha, 1.5, m_eff, r_eff, e_star, [0.1, 1.0, 5.0])
    assert e_num == pytest.approx(np.full(3, e), rel=1e-2)  # and independent of the speed


def test_openfoam_alpha_linear_variant_depends_on_impact():
    e_star = co.openfoam_pair_moduli(E_MOD, NU)[0]
    r_eff, m_eff = D / 4, MASS / 2
    k_n = 4.0 / 3.0 * math.sqrt(r_eff) * e_star
    alphas = []
    for v in (0.2, 2.0):
        a = co.openfoam_alpha_for_restitution(0.8, b=1.0, m_eff=m_eff, k_n=k_n, v_impact=v)
        assert _integrate_openfoam_law(a, 1.0, m_eff, r_eff, e_star, v)[0] == pytest.approx(
            0.8, rel=1e-2
        )
        alphas.append(a)
    assert alphas[0] != pytest.approx(alphas[1], rel=0.05)
    with pytest.raises(ValueError, match="impact"):
        co.openfoam_alpha_for_restitution(0.8, b=1.0)


@pytest.mark.parametrize("b", [1.5, 1.0])
def test_openfoam_small_damping_analytic_estimate(b):
    # energy method: 1 - e^2 = 4 a I_b; cross-check the integrator at small alpha
    kw = {} if b == 1.5 else {"m_eff": 1e-3, "k_n": 2e3, "v_impact": 0.7}
    alpha = 1e-3
    e_num = co.openfoam_restitution(alpha, b=b, **kw)
    e_est = co.openfoam_restitution_estimate(alpha, b=b, **kw)
    assert 1 - e_num**2 == pytest.approx(1 - e_est**2, rel=1e-2)
    if b == 1.5:  # hand value: 4 * 0.4 sqrt(1.25) B(1/2, 3/2) = 2.8099
        assert 1 - e_est**2 == pytest.approx(2.8099e-3, rel=1e-4)


def test_openfoam_alpha_edge_cases():
    assert co.openfoam_alpha_for_restitution(1.0) == 0.0
    with pytest.raises(ValueError):
        co.openfoam_alpha_for_restitution(0.0)
    a1, a2 = co.openfoam_alpha_for_restitution(0.9), co.openfoam_alpha_for_restitution(0.5)
    assert 0.0 < a1 < a2


def test_openfoam_moduli_match_textbook():
    e_star, g_star = co.openfoam_pair_moduli(E_MOD, NU)
    assert e_star == pytest.approx(co.effective_modulus(E_MOD, NU))
    g = co.shear_modulus(E_MOD, NU)
    assert g_star == pytest.approx(1 / (2 * (2 - NU) / g))  # Mindlin, identical materials
    assert co.openfoam_wall_moduli(E_MOD, NU, E_MOD, NU) == pytest.approx((e_star, g_star))


def test_openfoam_normal_force():
    kw = {"r_eff": 1e-3, "m_eff": 1e-5, "e_star": 5e7, "alpha": 0.1, "b": 1.5}
    k_n = 4 / 3 * math.sqrt(1e-3) * 5e7
    assert co.openfoam_normal_force(1e-5, 0.0, **kw) == pytest.approx(k_n * 1e-5**1.5)
    assert co.openfoam_normal_force(1e-5, 1.0, **kw) > co.openfoam_normal_force(1e-5, -1.0, **kw)
    assert co.openfoam_normal_force(-1e-5, 1.0, **kw) == 0.0


def test_openfoam_subcycles_goldschmidt():
    # anchors 3.7: estimate 5.4e-5 s, /12 steps, Delta t 2e-4 s -> about 45 sub-cycles
    e_star = co.openfoam_pair_moduli(E_MOD, NU)[0]
    t_min = co.openfoam_min_collision_time(D, RHO, e_star, 1.0)
    assert t_min == pytest.approx(5.4e-5, rel=1e-2)
    assert co.openfoam_collision_subcycles(2e-4, D, RHO, e_star, 1.0, 12) == 45
    # wall model: R = d/2 and U = u_max -> 2 * 2^(1/5) times longer
    t_wall = co.openfoam_min_collision_time(D, RHO, e_star, 1.0, wall=True)
    assert t_wall == pytest.approx(t_min * 2 * 2**0.2)
    assert co.openfoam_collision_subcycles(1e-7, D, RHO, e_star, 1.0, 12) == 1
    n = co.openfoam_collision_subcycles([2e-4, 4e-4], D, RHO, e_star, 1.0, 12)
    assert list(n) == [45, 90]


def test_overdamped_lsd_never_separates():
    res = co.integrate_normal_collision(1.0, 1.0, 1.0, b=1.0, eta=3.0)  # zeta = 1.5
    assert not res.separated and res.restitution == 0.0 and res.contact_time == math.inf


def test_hard_sphere_batch_equals_single_calls():
    rng = np.random.default_rng(7)
    n = 5
    x1 = rng.normal(size=(n, 3))
    nrm = rng.normal(size=(n, 3))
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    r1, r2 = rng.uniform(0.1, 1, n), rng.uniform(0.1, 1, n)
    x2 = x1 + (r1 + r2)[:, None] * nrm
    v1, v2, w1, w2 = (rng.normal(size=(n, 3)) for _ in range(4))
    m1, m2 = rng.uniform(0.5, 2, n), rng.uniform(0.5, 2, n)
    batch = co.hard_sphere_collision(x1, v1, w1, m1, r1, x2, v2, w2, m2, r2, 0.8, 0.3, 0.2)
    for i in range(n):
        one = co.hard_sphere_collision(
            x1[i], v1[i], w1[i], m1[i], r1[i], x2[i], v2[i], w2[i], m2[i], r2[i], 0.8, 0.3, 0.2
        )
        assert batch.v1[i] == pytest.approx(one.v1) and batch.w2[i] == pytest.approx(one.w2)
        assert bool(batch.sliding[i]) == bool(one.sliding)
