"""Particle-particle and particle-wall collisions: hard sphere, soft sphere, OpenFOAM's law.

Conventions (hard sphere): ``n`` is the unit vector from the centre of particle 1 to the
centre of particle 2, ``J`` the impulse on particle 1 (particle 2 receives -J), the
contact-point relative velocity is v12 = (v1 - v2) + (r1 w1 + r2 w2) x n, so the spheres
approach when v12 . n > 0.  Spheres are solid, I = (2/5) m r^2.  A wall is a particle of
infinite mass and zero radius (lecture, "walls as particles with ... infinite mass").

Sources: lecture 4 (hard-sphere event time, impulses for sliding and sticking, damped
oscillator and Hertz collision times, sliding/sticking rule); anchors 3.5-3.7 (LSD damping
ratio, Hertz effective properties, Rayleigh time); OpenFOAM-v1912
``PairSpringSliderDashpot.C`` / ``WallSpringSliderDashpot.C`` (re-derived, not copied).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "HERTZ_CONTACT_TIME_COEFF",
    "HardSphereOutcome",
    "NormalCollisionResult",
    "damping_ratio_from_restitution",
    "effective_mass",
    "effective_modulus",
    "effective_radius",
    "hard_sphere_collision",
    "hard_sphere_collision_time",
    "hard_sphere_impulse",
    "hard_sphere_wall_collision",
    "hertz_contact_time",
    "hertz_stiffness",
    "integrate_normal_collision",
    "lsd_contact_time",
    "lsd_damping_coefficient",
    "lsd_max_overlap",
    "lsd_stiffness_for_overlap",
    "openfoam_alpha_for_restitution",
    "openfoam_collision_subcycles",
    "openfoam_min_collision_time",
    "openfoam_normal_force",
    "openfoam_pair_moduli",
    "openfoam_restitution",
    "openfoam_restitution_estimate",
    "openfoam_wall_moduli",
    "rayleigh_time_step",
    "restitution_from_damping_ratio",
    "shear_modulus",
    "tangential_contact_force",
]

Array = NDArray[np.float64]
FloatLike = float | Array

_VSMALL = 1.0e-300  # OpenFOAM VSMALL (double)


def _out(x: Array) -> FloatLike:
    return x[()] if np.ndim(x) == 0 else x


def _a(x: ArrayLike) -> Array:
    return np.asarray(x, dtype=float)


def _dot(a: Array, b: Array) -> Array:
    return np.sum(a * b, axis=-1, keepdims=True)


# ======================================================================================
# hard sphere
# ======================================================================================


def hard_sphere_collision_time(
    x1: ArrayLike, v1: ArrayLike, x2: ArrayLike, v2: ArrayLike, r1: ArrayLike, r2: ArrayLike
) -> FloatLike:
    """Time until |x1 - x2| = r1 + r2 for straight-line motion; inf if they never meet.

    Lecture: (dx + dv t)^2 = (r1 + r2)^2, i.e. a t^2 + b t + c = 0 with a = |dv|^2,
    b = 2 dx.dv, c = |dx|^2 - (r1 + r2)^2; the event is the smaller root, (-b - sqrt(b^2 -
    4ac)) / 2a.  Uniform gravity cancels in the relative motion.  Returns 0 for spheres that
    already overlap while approaching, inf for receding, parallel or missing trajectories.
    Vectorised over leading axes (vectors on the last axis).
    """
    dx = _a(x1) - _a(x2)
    dv = _a(v1) - _a(v2)
    a = np.sum(dv * dv, axis=-1)
    b = 2.0 * np.sum(dx * dv, axis=-1)
    c = np.sum(dx * dx, axis=-1) - (_a(r1) + _a(r2)) ** 2
    disc = b * b - 4.0 * a * c
    with np.errstate(divide="ignore", invalid="ignore"):
        # stable smaller root: 2c / (-b + sqrt(disc)) (b < 0 when approaching)
        t = (2.0 * c) / (-b + np.sqrt(np.maximum(disc, 0.0)))
    hit = (a > 0.0) & (b < 0.0) & (disc >= 0.0)
    t = np.where(hit, np.where(c <= 0.0, 0.0, t), np.inf)
    return _out(np.asarray(t, dtype=float))


def hard_sphere_impulse(
    v12: ArrayLike,
    n: ArrayLike,
    m1: ArrayLike,
    m2: ArrayLike,
    e: ArrayLike,
    mu: ArrayLike = 0.0,
    zeta: ArrayLike = 0.0,
) -> tuple[Array, NDArray[np.bool_]]:
    """Impulse J on particle 1 for a hard-sphere collision, and whether the contact slides.

    With m* = (1/m1 + 1/m2)^-1, v_n = v12.n > 0, v_t = v12 - v_n n (lecture, signs for
    J on particle 1):
      sticking  J = -m* [(1 + e) v_n n + (2/7)(1 + zeta) v_t]     (n x v12' = -zeta n x v12)
      sliding   J = -m* (1 + e) v_n [n + mu t],  t = v_t/|v_t|      (|n x J| = mu n.J)
    Sticking is chosen when its tangential impulse is within the Coulomb cone,
    (2/7)(1 + zeta)|v_t| <= mu (1 + e) v_n.  ``zeta`` in [-1, 1] is the tangential
    restitution (0: rolling without slip afterwards, -1: smooth).  Receding contacts
    (v_n <= 0) get J = 0.  Solid spheres (I = 2/5 m r^2) give the 2/7.
    """
    v12_, n_ = _a(v12), _a(n)
    e_, mu_, z_ = (_a(x)[..., None] for x in (e, mu, zeta))
    if np.any((e_ < 0) | (e_ > 1)) or np.any(mu_ < 0) or np.any((z_ < -1) | (z_ > 1)):
        raise ValueError("need 0 <= e <= 1, mu >= 0 and -1 <= zeta <= 1")
    inv_m = np.where(np.isinf(_a(m1)), 0.0, 1.0 / _a(m1)) + np.where(
        np.isinf(_a(m2)), 0.0, 1.0 / _a(m2)
    )
    m_star = (1.0 / inv_m)[..., None]
    vn = _dot(v12_, n_)
    vt = v12_ - vn * n_
    vt_mag = np.sqrt(_dot(vt, vt))
    stick = 2.0 / 7.0 * (1.0 + z_) * vt_mag <= mu_ * (1.0 + e_) * vn
    with np.errstate(invalid="ignore", divide="ignore"):
        t_hat = np.where(vt_mag > 0.0, vt / np.where(vt_mag > 0.0, vt_mag, 1.0), 0.0)
    j_stick = -m_star * ((1.0 + e_) * vn * n_ + 2.0 / 7.0 * (1.0 + z_) * vt)
    j_slide = -m_star * (1.0 + e_) * vn * (n_ + mu_ * t_hat)
    j = np.where(stick, j_stick, j_slide)
    j = np.where(vn > 0.0, j, 0.0)
    sliding = (~stick[..., 0]) & (vn[..., 0] > 0.0)
    return j, sliding


@dataclass(frozen=True)
class HardSphereOutcome:
    """Post-collision state of a hard-sphere collision (impulse is the one on particle 1)."""

    v1: Array
    w1: Array
    v2: Array
    w2: Array
    impulse: Array
    sliding: NDArray[np.bool_]


def _hard_sphere_update(
    v1: Array,
    w1: Array,
    m1: Array,
    r1: Array,
    v2: Array,
    w2: Array,
    m2: Array,
    r2: Array,
    n: Array,
    e: ArrayLike,
    mu: ArrayLike,
    zeta: ArrayLike,
) -> HardSphereOutcome:
    v12 = (v1 - v2) + np.cross(r1[..., None] * w1 + r2[..., None] * w2, n)
    j, sliding = hard_sphere_impulse(v12, n, m1, m2, e, mu, zeta)
    inv_m1 = np.where(np.isinf(m1), 0.0, 1.0 / m1)[..., None]
    inv_m2 = np.where(np.isinf(m2), 0.0, 1.0 / m2)[..., None]
    nxj = np.cross(n, j)
    with np.errstate(divide="ignore", invalid="ignore"):
        rot1 = np.where(inv_m1 > 0.0, 2.5 * inv_m1 / r1[..., None], 0.0)  # r/I = 5/(2 m r)
        rot2 = np.where(inv_m2 > 0.0, 2.5 * inv_m2 / r2[..., None], 0.0)
    return HardSphereOutcome(
        v1=v1 + j * inv_m1,
        w1=w1 + rot1 * nxj,
        v2=v2 - j * inv_m2,
        w2=w2 + rot2 * nxj,
        impulse=j,
        sliding=sliding,
    )


def hard_sphere_collision(
    x1: ArrayLike,
    v1: ArrayLike,
    w1: ArrayLike,
    m1: ArrayLike,
    r1: ArrayLike,
    x2: ArrayLike,
    v2: ArrayLike,
    w2: ArrayLike,
    m2: ArrayLike,
    r2: ArrayLike,
    e: ArrayLike,
    mu: ArrayLike = 0.0,
    zeta: ArrayLike = 0.0,
) -> HardSphereOutcome:
    """Linear and angular velocities of two spheres after an instantaneous collision.

    Positions define n = (x2 - x1)/|x2 - x1| (the spheres are assumed in contact).  Impulse
    from :func:`hard_sphere_impulse`; m1 (v1' - v1) = J = -m2 (v2' - v2), I_i dw_i = r_i n x J
    (lecture).  ``m2 = inf`` makes particle 2 an immovable body.  Conserves linear momentum
    and angular momentum about any point; normal restitution is exactly e.
    """
    x1_, x2_ = _a(x1), _a(x2)
    dx = x2_ - x1_
    n = dx / np.sqrt(_dot(dx, dx))
    return _hard_sphere_update(
        _a(v1), _a(w1), _a(m1), _a(r1), _a(v2), _a(w2), _a(m2), _a(r2), n, e, mu, zeta
    )


def hard_sphere_wall_collision(
    v: ArrayLike,
    w: ArrayLike,
    m: ArrayLike,
    r: ArrayLike,
    wall_normal: ArrayLike,
    e: ArrayLike,
    mu: ArrayLike = 0.0,
    zeta: ArrayLike = 0.0,
    wall_velocity: ArrayLike = (0.0, 0.0, 0.0),
) -> HardSphereOutcome:
    """Sphere bouncing off a wall: infinite mass, zero radius, no spin (lecture).

    ``wall_normal`` points from the wall into the fluid (towards the particle).  Returns the
    particle's (v1, w1); v2, w2 are the unchanged wall velocity and zero spin.
    """
    nw = _a(wall_normal)
    n = -nw / np.sqrt(_dot(nw, nw))  # from the particle centre towards the wall
    v_ = _a(v)
    vw = np.broadcast_to(_a(wall_velocity), v_.shape)
    shape = np.shape(v_)[:-1]
    return _hard_sphere_update(
        v_,
        _a(w),
        np.broadcast_to(_a(m), shape),
        np.broadcast_to(_a(r), shape),
        vw,
        np.zeros_like(v_),
        np.full(shape, np.inf),
        np.zeros(shape),
        n,
        e,
        mu,
        zeta,
    )


# ======================================================================================
# soft sphere: linear spring-dashpot, Hertz, time steps
# ======================================================================================


def effective_mass(m1: ArrayLike, m2: ArrayLike = np.inf) -> FloatLike:
    """Reduced mass m* = m1 m2 / (m1 + m2); m2 = inf (wall) gives m1."""
    m1_, m2_ = _a(m1), _a(m2)
    inv = 1.0 / m1_ + np.where(np.isinf(m2_), 0.0, 1.0 / m2_)
    return _out(1.0 / inv)


def effective_radius(r1: ArrayLike, r2: ArrayLike = np.inf) -> FloatLike:
    """Effective radius 1/R* = 1/r1 + 1/r2; r2 = inf (flat wall) gives r1 (anchors 3.7)."""
    r1_, r2_ = _a(r1), _a(r2)
    inv = 1.0 / r1_ + np.where(np.isinf(r2_), 0.0, 1.0 / r2_)
    return _out(1.0 / inv)


def effective_modulus(
    e1: ArrayLike, nu1: ArrayLike, e2: ArrayLike | None = None, nu2: ArrayLike | None = None
) -> FloatLike:
    """Hertz effective modulus 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2 (anchors 3.7).

    Without the second material the two bodies are identical, E* = E / (2 (1 - nu^2)) --
    exactly OpenFOAM's pair-model E* (PairSpringSliderDashpot).
    """
    e2 = e1 if e2 is None else e2
    nu2 = nu1 if nu2 is None else nu2
    return _out(1.0 / ((1.0 - _a(nu1) ** 2) / _a(e1) + (1.0 - _a(nu2) ** 2) / _a(e2)))


def shear_modulus(e: ArrayLike, nu: ArrayLike) -> FloatLike:
    """Shear modulus G = E / (2 (1 + nu))."""
    return _out(_a(e) / (2.0 * (1.0 + _a(nu))))


def hertz_stiffness(e_star: ArrayLike, r_star: ArrayLike) -> FloatLike:
    """Hertz stiffness k = (4/3) E* sqrt(R*), F_n = k delta^(3/2) (anchors 3.7)."""
    return _out(4.0 / 3.0 * _a(e_star) * np.sqrt(_a(r_star)))


def damping_ratio_from_restitution(e: ArrayLike) -> FloatLike:
    """LSD damping ratio zeta = -ln e / sqrt(pi^2 + ln^2 e) (anchors 3.6; e = 0.9 -> 0.03352).

    e = 0 gives critical damping zeta = 1.
    """
    e_ = _a(e)
    if np.any((e_ < 0) | (e_ > 1)):
        raise ValueError(f"restitution must lie in [0, 1], got {e!r}")
    with np.errstate(divide="ignore", invalid="ignore"):
        ln_e = np.log(e_)
        z = np.where(e_ > 0.0, -ln_e / np.sqrt(np.pi**2 + ln_e**2), 1.0)
    return _out(z)


def restitution_from_damping_ratio(zeta: ArrayLike) -> FloatLike:
    """LSD restitution e = exp(-pi zeta / sqrt(1 - zeta^2)), 0 for zeta >= 1 (anchors 3.6)."""
    z = _a(zeta)
    if np.any(z < 0):
        raise ValueError(f"damping ratio must be >= 0, got {zeta!r}")
    under = z < 1.0
    zz = np.where(under, z, 0.0)
    return _out(np.where(under, np.exp(-np.pi * zz / np.sqrt(1.0 - zz**2)), 0.0))


def lsd_damping_coefficient(e: ArrayLike, k_n: ArrayLike, m_eff: ArrayLike) -> FloatLike:
    """Dashpot coefficient eta = 2 zeta sqrt(k m*) = -2 ln e sqrt(m* k)/sqrt(pi^2 + ln^2 e)."""
    return _out(2.0 * _a(damping_ratio_from_restitution(e)) * np.sqrt(_a(k_n) * _a(m_eff)))


def lsd_contact_time(k_n: ArrayLike, m_eff: ArrayLike, eta: ArrayLike = 0.0) -> FloatLike:
    """Damped-oscillator contact time t = pi (k/m* - (eta/2m*)^2)^(-1/2) (lecture).

    Equal to pi / (omega0 sqrt(1 - zeta^2)) (anchors 3.6); inf when over-damped.
    """
    m = _a(m_eff)
    w2 = _a(k_n) / m - (_a(eta) / (2.0 * m)) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(w2 > 0.0, np.pi / np.sqrt(np.where(w2 > 0.0, w2, 1.0)), np.inf)
    return _out(t)


def lsd_max_overlap(
    v_impact: ArrayLike, k_n: ArrayLike, m_eff: ArrayLike, eta: ArrayLike = 0.0
) -> FloatLike:
    """Maximum overlap of a linear spring-dashpot contact hit at normal speed ``v_impact``.

    delta(t) = v/omega_d exp(-zeta omega0 t) sin(omega_d t) peaks at
    delta_max = v/omega0 exp(-zeta atan2(sqrt(1 - zeta^2), zeta)/sqrt(1 - zeta^2)) (under-damped);
    it never exceeds the lecture's bound v t_coll / pi = v/omega_d.
    """
    k, m, eta_ = _a(k_n), _a(m_eff), _a(eta)
    w0 = np.sqrt(k / m)
    z = np.minimum(eta_ / (2.0 * np.sqrt(k * m)), 1.0 - 1e-12)
    s = np.sqrt(1.0 - z**2)
    return _out(np.abs(_a(v_impact)) / w0 * np.exp(-z * np.arctan2(s, z) / s))


def lsd_stiffness_for_overlap(
    m_eff: ArrayLike, v_max: ArrayLike, max_overlap: ArrayLike
) -> FloatLike:
    """Linear stiffness keeping the undamped overlap below ``max_overlap``: k = m* v^2/delta^2.

    The overlap-based choice of the Fluent DEM guide (anchors 3.6): pick an allowed overlap
    (a small fraction of d) at the largest expected relative speed.
    """
    return _out(_a(m_eff) * _a(v_max) ** 2 / _a(max_overlap) ** 2)


#: Exact coefficient of the elastic Hertz contact time, 2 (5/4)^(2/5) B(2/5, 1/2) / (5/2);
#: the lecture rounds it to 3.21.
HERTZ_CONTACT_TIME_COEFF = (
    0.8 * 1.25**0.4 * math.gamma(0.4) * math.gamma(0.5) / math.gamma(0.9)
)  # = 3.2181


def hertz_contact_time(
    m_eff: ArrayLike, k_hertz: ArrayLike, v_impact: ArrayLike, coeff: float = 3.21
) -> FloatLike:
    """Elastic Hertz contact time t = 3.21 (m*/k)^(2/5) v^(-1/5) (lecture).

    ``k_hertz`` = (4/3) E* sqrt(R*).  The slide prints v^(1/5); the dimensions (and the
    integral of m* delta'' = -k delta^(3/2)) require v^(-1/5).  Pass
    ``coeff=HERTZ_CONTACT_TIME_COEFF`` for the exact 3.2181.
    """
    return _out(coeff * (_a(m_eff) / _a(k_hertz)) ** 0.4 * np.abs(_a(v_impact)) ** -0.2)


def rayleigh_time_step(r: ArrayLike, rho: ArrayLike, g_mod: ArrayLike, nu: ArrayLike) -> FloatLike:
    """Rayleigh time dt_R = pi r sqrt(rho/G) / (0.1631 nu + 0.8766) (anchors 3.7, LIGGGHTS).

    ``g_mod`` is the shear modulus G = E / (2 (1 + nu)) (see :func:`shear_modulus`).
    """
    return _out(np.pi * _a(r) * np.sqrt(_a(rho) / _a(g_mod)) / (0.1631 * _a(nu) + 0.8766))


def tangential_contact_force(
    f_n: ArrayLike,
    delta_t: ArrayLike,
    v_t: ArrayLike,
    k_t: ArrayLike,
    eta_t: ArrayLike,
    friction: ArrayLike,
    openfoam: bool = False,
) -> tuple[Array, NDArray[np.bool_]]:
    """Soft-sphere tangential force and the sliding flag (lecture's sliding/sticking rule).

    Trial (sticking) force F_t = -k_t delta_t - eta_t v_t; if |F_t| > f |F_n| the contact
    slides with F_t = -f |F_n| v_t/|v_t|.  With ``openfoam=True`` the test uses the spring
    part only, k_t |delta_t| > f |F_n| (as pairSpringSliderDashpot, which also resets the
    stored tangential overlap to zero when sliding).  Vectors on the last axis.
    """
    dt_, vt = _a(delta_t), _a(v_t)
    fn = np.abs(_a(f_n))[..., None]
    kt, et, fr = (_a(x)[..., None] for x in (k_t, eta_t, friction))
    trial = -kt * dt_ - et * vt
    test = kt * np.sqrt(_dot(dt_, dt_)) if openfoam else np.sqrt(_dot(trial, trial))
    slide = test > fr * fn
    vt_mag = np.sqrt(_dot(vt, vt))
    with np.errstate(invalid="ignore", divide="ignore"):
        t_hat = np.where(vt_mag > 0.0, vt / np.where(vt_mag > 0.0, vt_mag, 1.0), 0.0)
    force = np.where(slide, -fr * fn * t_hat, trial)
    return force, slide[..., 0]


# ======================================================================================
# reference integrator for one normal collision
# ======================================================================================


@dataclass(frozen=True)
class NormalCollisionResult:
    """Outcome of :func:`integrate_normal_collision`."""

    restitution: float  #: -(separation speed) / (impact speed); 0 if it never separates
    contact_time: float  #: time from first touch to separation (inf if it never separates)
    max_overlap: float  #: largest overlap reached
    separated: bool  #: False if the overlap did not return to zero within the step budget


def integrate_normal_collision(
    m_eff: float,
    v_impact: float,
    k: float,
    b: float = 1.0,
    eta: float = 0.0,
    eta_exponent: float = 0.0,
    steps: int = 2000,
    max_contact_times: float = 50.0,
) -> NormalCollisionResult:
    """Integrate m* delta'' = -k delta^b - eta delta^p delta' from first touch (classic RK4).

    delta is the overlap, delta(0) = 0, delta'(0) = ``v_impact`` > 0; the contact ends when
    the overlap returns to zero (located by cubic Hermite interpolation inside the step).
    b = 1, p = 0: linear spring-dashpot; b = 3/2, p = 0: Hertz (+ linear dashpot);
    OpenFOAM's pairSpringSliderDashpot is k = k_N, eta = alpha sqrt(M k_N), p = 1/4.
    The step is (pi/steps) of the elastic time scale delta_0/v, delta_0 =
    ((b+1) m* v^2 / 2k)^(1/(b+1)) the elastic maximum overlap.  Scalar, pure Python floats.
    """
    if m_eff <= 0 or v_impact <= 0 or k <= 0 or b <= 0 or eta < 0:
        raise ValueError("need m_eff, v_impact, k, b > 0 and eta >= 0")
    m, v0, kk, bb, et, p = (float(x) for x in (m_eff, v_impact, k, b, eta, eta_exponent))
    delta0 = ((bb + 1.0) * m * v0 * v0 / (2.0 * kk)) ** (1.0 / (bb + 1.0))
    h = math.pi * delta0 / v0 / steps

    def acc(x: float, v: float) -> float:
        if x <= 0.0:
            return 0.0
        return -(kk * x**bb + et * x**p * v) / m

    x, v, t, xmax = 0.0, v0, 0.0, 0.0
    n_max = int(max_contact_times * steps)
    for _ in range(n_max):
        k1x, k1v = v, acc(x, v)
        k2x, k2v = v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v)
        k3x, k3v = v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v)
        k4x, k4v = v + h * k3v, acc(x + h * k3x, v + h * k3v)
        xn = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
        vn = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v)
        if xn <= 0.0 and t > 0.0:
            theta, v_sep = _hermite_zero(x, v, xn, vn, h)
            return NormalCollisionResult(-v_sep / v0, t + theta * h, xmax, True)
        x, v, t = xn, vn, t + h
        xmax = max(xmax, x)
    return NormalCollisionResult(0.0, math.inf, xmax, False)


def _hermite_zero(x0: float, v0: float, x1: float, v1: float, h: float) -> tuple[float, float]:
    """Zero of the cubic Hermite interpolant on one step, and its slope there."""

    def poly(s: float) -> tuple[float, float]:
        h00 = 2 * s**3 - 3 * s**2 + 1
        h10 = s**3 - 2 * s**2 + s
        h01 = -2 * s**3 + 3 * s**2
        h11 = s**3 - s**2
        val = h00 * x0 + h10 * h * v0 + h01 * x1 + h11 * h * v1
        d00 = 6 * s**2 - 6 * s
        d10 = 3 * s**2 - 4 * s + 1
        d11 = 3 * s**2 - 2 * s
        slope = (d00 * x0 - d00 * x1) / h + d10 * v0 + d11 * v1
        return val, slope

    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if poly(mid)[0] > 0.0:
            lo = mid
        else:
            hi = mid
    s = 0.5 * (lo + hi)
    return s, poly(s)[1]


# ======================================================================================
# OpenFOAM pairSpringSliderDashpot / wallSpringSliderDashpot
# ======================================================================================


def openfoam_pair_moduli(e: ArrayLike, nu: ArrayLike) -> tuple[FloatLike, FloatLike]:
    """(E*, G*) of OpenFOAM's pair model: E* = E/(2(1 - nu^2)), G* = G/(2(2 - nu)).

    G = E/(2(1 + nu)); one material for the whole cloud (constantProperties).
    """
    e_, nu_ = _a(e), _a(nu)
    g = e_ / (2.0 * (1.0 + nu_))
    return _out(e_ / (2.0 * (1.0 - nu_**2))), _out(g / (2.0 * (2.0 - nu_)))


def openfoam_wall_moduli(
    e_p: ArrayLike, nu_p: ArrayLike, e_w: ArrayLike, nu_w: ArrayLike
) -> tuple[FloatLike, FloatLike]:
    """(E*, G*) of OpenFOAM's wall model (textbook Hertz-Mindlin mix of particle and wall).

    1/E* = (1 - nu_p^2)/E_p + (1 - nu_w^2)/E_w,
    1/G* = 2 [(2 + nu_p - nu_p^2)/E_p + (2 + nu_w - nu_w^2)/E_w] = (2 - nu_p)/G_p + (2 - nu_w)/G_w.
    """
    ep, npp, ew, nw = (_a(x) for x in (e_p, nu_p, e_w, nu_w))
    e_star = 1.0 / ((1.0 - npp**2) / ep + (1.0 - nw**2) / ew)
    g_star = 1.0 / (2.0 * ((2.0 + npp - npp**2) / ep + (2.0 + nw - nw**2) / ew))
    return _out(e_star), _out(g_star)


def openfoam_normal_force(
    overlap: ArrayLike,
    approach_speed: ArrayLike,
    r_eff: ArrayLike,
    m_eff: ArrayLike,
    e_star: ArrayLike,
    alpha: ArrayLike,
    b: ArrayLike = 1.5,
) -> FloatLike:
    """Repulsive normal force of pairSpringSliderDashpot (positive pushes the pair apart).

    F = k_N delta^b + eta_N d(delta)/dt, k_N = (4/3) sqrt(R) E*, eta_N = alpha sqrt(M k_N)
    delta^(1/4) (OpenFOAM: fN = rHat_AB (k_N delta^b - eta_N U_AB.rHat_AB), rHat_AB from B to
    A, so -U_AB.rHat_AB is the approach speed).  OpenFOAM's definitions: delta =
    (d_A + d_B)/2 - |r_AB| (equivalent-size diameters if ``useEquivalentSize``),
    R = d_A d_B / (2 (d_A + d_B)) = r_A r_B/(r_A + r_B), M = m_A m_B/(m_A + m_B); for walls R =
    the particle radius and M its mass.  The delta^(1/4) in eta_N is used for any b, so the
    b = 1 ("linear") variant keeps k_N in N/m^(3/2) numerically.  Zero without overlap.
    """
    d = np.maximum(_a(overlap), 0.0)
    k_n = 4.0 / 3.0 * np.sqrt(_a(r_eff)) * _a(e_star)
    eta_n = _a(alpha) * np.sqrt(_a(m_eff) * k_n) * d**0.25
    f = k_n * d ** _a(b) + eta_n * _a(approach_speed)
    return _out(np.where(_a(overlap) > 0.0, f, 0.0))


def _alpha_scale(b: float, m_eff: float | None, k_n: float | None, v_impact: float | None) -> float:
    """Factor s with alpha_dimensionless = s alpha: sqrt(k/M) delta0^(5/4) / v.

    With delta0 = (M v^2/k)^(1/(b+1)) the law becomes x'' = -x^b - s alpha x^(1/4) x'; for the
    Hertz exponent b = 3/2, s = 1 exactly (restitution independent of speed and size).
    """
    if b == 1.5:
        return 1.0
    if m_eff is None or k_n is None or v_impact is None:
        raise ValueError(
            "for b != 1.5 the restitution of OpenFOAM's law depends on the impact: "
            "give m_eff, k_n and v_impact"
        )
    delta0 = (m_eff * v_impact**2 / k_n) ** (1.0 / (b + 1.0))
    return math.sqrt(k_n / m_eff) * delta0**1.25 / v_impact


@lru_cache(maxsize=512)
def _restitution_dimensionless(alpha_hat: float, b: float, steps: int) -> float:
    res = integrate_normal_collision(
        1.0, 1.0, 1.0, b=b, eta=alpha_hat, eta_exponent=0.25, steps=steps
    )
    return res.restitution


def openfoam_restitution(
    alpha: float,
    b: float = 1.5,
    m_eff: float | None = None,
    k_n: float | None = None,
    v_impact: float | None = None,
    steps: int = 2000,
) -> float:
    """Normal restitution produced by OpenFOAM's law for damping ``alpha`` (numerical).

    Integrates one head-on collision of OpenFOAM's force law in the dimensionless form of
    :func:`_alpha_scale`.  For b = 1.5 the result depends on alpha only (Tsuji et al. 1992
    scaling); for other b give the effective mass, k_N and the impact speed.
    """
    if alpha < 0:
        raise ValueError(f"alpha must be >= 0, got {alpha}")
    s = _alpha_scale(float(b), m_eff, k_n, v_impact)
    return _restitution_dimensionless(float(alpha) * s, float(b), int(steps))


def _beta(x: float, y: float) -> float:
    return math.gamma(x) * math.gamma(y) / math.gamma(x + y)


def openfoam_restitution_estimate(
    alpha: ArrayLike,
    b: float = 1.5,
    m_eff: float | None = None,
    k_n: float | None = None,
    v_impact: float | None = None,
) -> FloatLike:
    """First-order (small alpha) analytic restitution of OpenFOAM's law.

    Energy method on the undamped path x'' = -x^b, x = delta/delta0, delta0 =
    (M v^2/k)^(1/(b+1)): 1 - e^2 = 4 a I_b with a = s alpha (see :func:`_alpha_scale`) and
    I_b = int_0^xm x^(1/4) sqrt(1 - 2 x^(b+1)/(b+1)) dx = ((b+1)/2)^q B(q, 3/2) / (b+1),
    q = 5/(4(b+1)).
    b = 3/2: 1 - e^2 = 2.8099 alpha;  b = 1: 1 - e^2 = 2 B(5/8, 3/2) alpha delta0^(1/4)
    = 2.3999 alpha (v sqrt(M/k))^(1/4).  There is no exact closed form (the delta^(1/4)
    dashpot is not the classic LSD), so :func:`openfoam_alpha_for_restitution` integrates.
    """
    s = _alpha_scale(float(b), m_eff, k_n, v_impact)
    sp = 5.0 / (4.0 * (b + 1.0))
    i_b = ((b + 1.0) / 2.0) ** sp * _beta(sp, 1.5) / (b + 1.0)
    one_m_e2 = 4.0 * s * _a(alpha) * i_b
    return _out(np.sqrt(np.clip(1.0 - one_m_e2, 0.0, 1.0)))


def openfoam_alpha_for_restitution(
    e: float,
    b: float = 1.5,
    m_eff: float | None = None,
    k_n: float | None = None,
    v_impact: float | None = None,
    steps: int = 2000,
    tol: float = 1e-10,
) -> float:
    """OpenFOAM ``alpha`` (pairSpringSliderDashpot) giving normal restitution ``e``.

    Root-finds alpha (bracket + Illinois regula falsi) on :func:`openfoam_restitution`,
    i.e. on numerical integrations of OpenFOAM's own force law.  For b = 1.5 the answer is
    universal (e.g. e = 0.9 -> alpha ~ 0.07, e = 0.97 -> ~0.021); for b = 1 it depends on
    the impact speed, M and k_N, which must then be given.  e = 1 gives 0.
    """
    if not 0.0 < e <= 1.0:
        raise ValueError(f"restitution must lie in (0, 1], got {e}")
    if e == 1.0:
        return 0.0
    s = _alpha_scale(float(b), m_eff, k_n, v_impact)

    def f(a_hat: float) -> float:
        return _restitution_dimensionless(a_hat, float(b), int(steps)) - e

    # first-order guess from the energy estimate, then widen until bracketed
    sp = 5.0 / (4.0 * (b + 1.0))
    i_b = ((b + 1.0) / 2.0) ** sp * _beta(sp, 1.5) / (b + 1.0)
    guess = (1.0 - e * e) / (4.0 * i_b)
    lo, hi = 0.0, guess
    f_lo, f_hi = 1.0 - e, f(hi)
    while f_hi > 0.0:
        lo, f_lo = hi, f_hi
        hi *= 2.0
        f_hi = f(hi)
        if hi > 1e6:  # pragma: no cover
            raise RuntimeError("could not bracket alpha")
    side = 0
    for _ in range(100):
        mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        f_mid = f(mid)
        if abs(f_mid) < tol or (hi - lo) < tol * max(hi, 1e-12):
            return mid / s
        if f_mid > 0.0:
            lo, f_lo = mid, f_mid
            if side == -1:
                f_hi *= 0.5
            side = -1
        else:
            hi, f_hi = mid, f_mid
            if side == 1:
                f_lo *= 0.5
            side = 1
    return mid / s


def openfoam_min_collision_time(
    d_min: ArrayLike,
    rho_max: ArrayLike,
    e_star: ArrayLike,
    u_max: ArrayLike,
    wall: bool = False,
) -> FloatLike:
    """OpenFOAM's collision duration estimate 5.429675 R (rho/(E* sqrt(U)))^(2/5).

    5.429675 = pi^(7/5) (5/4)^(2/5).  Pair model: R = d_min/4 (effective radius of two
    smallest parcels) and U = 2 u_max (worst-case relative speed); wall model: R = d_min/2,
    U = u_max.  ``u_max`` is OpenFOAM's max over parcels of |U| + |omega| d/2, ``d_min`` the
    smallest (equivalent-size if useEquivalentSize) diameter, ``rho_max`` the largest density.
    """
    r = _a(d_min) / (2.0 if wall else 4.0)
    u = _a(u_max) * (1.0 if wall else 2.0)
    return _out(5.429675 * r * (_a(rho_max) / (_a(e_star) * np.sqrt(u) + _VSMALL)) ** 0.4)


def openfoam_collision_subcycles(
    delta_t: ArrayLike,
    d_min: ArrayLike,
    rho_max: ArrayLike,
    e_star: ArrayLike,
    u_max: ArrayLike,
    collision_resolution_steps: ArrayLike,
    wall: bool = False,
) -> int | NDArray[np.int64]:
    """Collision sub-cycles per flow step, ceil(delta_t / (t_min / collisionResolutionSteps)).

    Reproduces ``PairSpringSliderDashpot::nSubCycles`` (``wall=True``: the wall model's);
    the collision model uses the larger of the two.  Inputs as in
    :func:`openfoam_min_collision_time`.  Goldschmidt solids (d 2.5 mm, rho 2526, E 1e8,
    nu 0.35, u_max 1 m/s, 12 steps, delta_t 2e-4 s) give 45.
    """
    t_min = _a(openfoam_min_collision_time(d_min, rho_max, e_star, u_max, wall))
    n = np.ceil(_a(delta_t) / (t_min / _a(collision_resolution_steps))).astype(np.int64)
    return int(n) if n.ndim == 0 else n
