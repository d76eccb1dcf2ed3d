"""OpenFOAM's soft-sphere law: pairSpringSliderDashpot / wallSpringSliderDashpot of v1912.

Its moduli, its normal force, the restitution a damping ``alpha`` gives (and back), and the
collision time step and sub-cycles it takes.  Source: OpenFOAM-v1912
``PairSpringSliderDashpot.C`` / ``WallSpringSliderDashpot.C`` (re-derived, not copied).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lptfoam.physics._arrays import FloatLike, _a, _out
from lptfoam.physics.collisions.soft_sphere import (
    HERTZ_CONTACT_TIME_COEFF,
    hertz_contact_time,
    hertz_stiffness,
    integrate_normal_collision,
)

__all__ = [
    "ImpactReference",
    "openfoam_alpha_for_restitution",
    "openfoam_collision_subcycles",
    "openfoam_impact_reference",
    "openfoam_min_collision_time",
    "openfoam_normal_force",
    "openfoam_pair_head_on",
    "openfoam_pair_moduli",
    "openfoam_restitution",
    "openfoam_restitution_estimate",
    "openfoam_wall_moduli",
]

_VSMALL = 1.0e-300  # OpenFOAM VSMALL (double)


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


@dataclass(frozen=True)
class ImpactReference:
    """References for one Hertzian normal impact under OpenFOAM's damped law."""

    m_eff: float  #: reduced mass [kg]
    r_eff: float  #: reduced radius [m]
    e_star: float  #: effective modulus of OpenFOAM's model [Pa]
    k_n: float  #: Hertz stiffness (4/3) E* sqrt(R) [N/m^1.5]
    t_hertz: float  #: elastic Hertz contact time 3.2181 (m*/k_N)^0.4 v^-0.2 [s]
    alpha: float  #: OpenFOAM damping lptfoam maps the restitution to
    restitution: float  #: restitution of OpenFOAM's law at that alpha (integrated)
    contact_time: float  #: contact time of OpenFOAM's damped law (integrated) [s]


def openfoam_impact_reference(
    m_eff: float, r_eff: float, e_star: float, v_impact: float, restitution: float
) -> ImpactReference:
    """Hertz contact time and OpenFOAM's damped-law restitution and contact time for one impact.

    ``alpha`` is :func:`openfoam_alpha_for_restitution` (b = 1.5), the mapping the advisor
    writes for both the pair and the wall model: both v1912 laws are F = k_N delta^1.5 +
    alpha sqrt(M k_N) delta^(1/4) d(delta)/dt with M, R the reduced mass and radius of the
    pair or the particle's own for a wall (``PairSpringSliderDashpot.C``,
    ``WallSpringSliderDashpot.C``).  The dashpot lengthens the contact: +1.1 % at e = 0.9,
    +9.3 % at e = 0.5 over the elastic Hertz time.
    """
    k_n = float(hertz_stiffness(e_star, r_eff))
    alpha = openfoam_alpha_for_restitution(restitution) if restitution < 1 else 0.0
    law = integrate_normal_collision(
        m_eff, v_impact, k_n, b=1.5, eta=alpha * math.sqrt(m_eff * k_n), eta_exponent=0.25,
        steps=4000,
    )  # fmt: skip
    t_h = float(hertz_contact_time(m_eff, k_n, v_impact, coeff=HERTZ_CONTACT_TIME_COEFF))
    return ImpactReference(m_eff, r_eff, e_star, k_n, t_h, alpha, law.restitution,
                           law.contact_time)  # fmt: skip


def openfoam_pair_head_on(
    d: float, rho: float, youngs_modulus: float, poissons_ratio: float, v_rel: float,
    restitution: float,
) -> ImpactReference:  # fmt: skip
    """:func:`openfoam_impact_reference` for two equal spheres meeting head-on at ``v_rel``.

    Equal spheres: M = m/2, R = d/4 (``PairSpringSliderDashpot::evaluatePair``: M = m_A m_B /
    (m_A + m_B), R = d_A d_B / (2 (d_A + d_B))) and OpenFOAM's one-material E* = E / (2 (1 -
    nu^2)) (:func:`openfoam_pair_moduli`).
    """
    m = rho * math.pi * d**3 / 6.0
    e_star, _ = openfoam_pair_moduli(youngs_modulus, poissons_ratio)
    return openfoam_impact_reference(m / 2.0, d / 4.0, float(e_star), v_rel, restitution)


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
