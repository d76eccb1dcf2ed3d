"""Soft-sphere contacts: linear spring-dashpot and Hertz laws, their contact times and time
steps, the tangential spring-slider, and a reference integrator of one normal collision.

Sources: lecture 4 (damped oscillator and Hertz collision times, sliding/sticking rule);
anchors 3.5-3.7 (LSD damping ratio, Hertz effective properties, Rayleigh time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lptfoam.physics._arrays import Array, FloatLike, _a, _dot, _out

__all__ = [
    "HERTZ_CONTACT_TIME_COEFF",
    "NormalCollisionResult",
    "damping_ratio_from_restitution",
    "effective_mass",
    "effective_modulus",
    "effective_radius",
    "hertz_contact_time",
    "hertz_stiffness",
    "integrate_normal_collision",
    "lsd_contact_time",
    "lsd_damping_coefficient",
    "lsd_max_overlap",
    "lsd_stiffness_for_overlap",
    "rayleigh_time_step",
    "restitution_from_damping_ratio",
    "shear_modulus",
    "tangential_contact_force",
]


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
