"""Oblique impact of an elastic sphere on a flat wall with friction (Hertz-Mindlin).

Two references for the tangential part of a contact:

* **Maw, Barber & Fawcett (1976)** (Wear 38:101), in the normalised form Di Renzo & Di Maio
  (2004, Chem. Eng. Sci. 59:525) give it.  With the Mindlin stiffness ratio
  kappa = k_t / k_n = 4 G*/E* (2(1 - nu)/(2 - nu) for one material) and the contact-point
  velocities before (V_s1, V_n1) and after (V_s2), the normalised incidence and reflection
  angles are Psi1 = kappa V_s1 / (mu V_n1) and Psi2 = kappa V_s2 / (mu V_n1); the problem has
  one parameter, chi = (kappa / 2)(1 + m R^2 / I) (= 7 kappa / 4 for a solid sphere).  For
  Psi1 >= 4 chi - 1 the contact slides throughout and Psi2 = Psi1 - 4 chi (elastic, e = 1);
  below that micro-slip sets in and Psi2 turns negative for small Psi1 (tangential
  reversal), which MBF computed numerically.  :func:`mbf_oblique_impact` computes the same
  problem with the method of dimensionality reduction (MDR), which is exact for
  Cattaneo-Mindlin contacts of axisymmetric bodies under any loading history (Popov & Hess
  2015, "Method of Dimensionality Reduction in Contact Mechanics and Friction", Springer, ch.
  5; oblique impact: Lyashenko & Popov 2015, Sci. Rep. 5:8479, who reproduce MBF).
* **OpenFOAM v1912's** ``WallSpringSliderDashpot`` (``wallLocalSpringSliderDashpot`` is the
  same law per patch): a tangential spring k_t = 8 G* sqrt(R delta) on the accumulated
  tangential displacement (no-slip Mindlin stiffness), the normal dashpot also in tangential
  direction, and a Coulomb test on the spring force alone, k_t |xi| > mu |F_n|; when it
  slides, the friction force is mu |F_n| and the stored displacement is *reset to zero*
  rather than held at the Coulomb limit (re-derived from ``WallSpringSliderDashpot.C``, not
  copied).  :func:`openfoam_wall_impact` integrates it with OpenFOAM's leap-frog sub-steps.

The reset makes the friction of a sliding contact a saw-tooth from 0 to mu |F_n| whenever the
spring needs several sub-steps to reach the limit (:func:`openfoam_sliding_friction`): finer
sub-steps give *less* sliding friction, down to half of Coulomb's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "SPHERE_INERTIA",
    "OpenFOAMImpact",
    "Rebound",
    "mbf_chi",
    "mbf_gross_slip",
    "mbf_oblique_impact",
    "mdr_tangential_loading",
    "mindlin_stiffness_ratio",
    "normalised_angle",
    "openfoam_sliding_friction",
    "openfoam_wall_impact",
    "rebound_from_psi",
]

#: I / (m R^2) of a solid sphere
SPHERE_INERTIA = 0.4


def mindlin_stiffness_ratio(
    e1: float, nu1: float, e2: float | None = None, nu2: float | None = None
) -> float:
    """kappa = k_t / k_n = 4 G*/E* of a Hertz-Mindlin contact (Mindlin 1949).

    1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2, 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 with
    G = E/(2(1 + nu)); k_n = 2 E* a is the incremental normal stiffness, k_t = 8 G* a.
    Without the second body the two are of one material: kappa = 2(1 - nu)/(2 - nu).
    ``e2 = inf`` is a rigid wall.
    """
    e2 = e1 if e2 is None else e2
    nu2 = nu1 if nu2 is None else nu2
    inv_e = (1 - nu1**2) / e1 + (0.0 if math.isinf(e2) else (1 - nu2**2) / e2)
    inv_g = 2 * (1 + nu1) * (2 - nu1) / e1 + (
        0.0 if math.isinf(e2) else 2 * (1 + nu2) * (2 - nu2) / e2
    )
    return 4.0 * inv_e / inv_g


def mbf_chi(kappa: float, inertia: float = SPHERE_INERTIA) -> float:
    """MBF's single parameter chi = (kappa/2)(1 + m R^2/I); 7 kappa/4 for a solid sphere.

    Maw, Barber & Fawcett (1976) write it (1 - nu)/(2 - nu) (1 + R^2/k^2), k the radius of
    gyration: 1.2558 for their thin disc (R^2/k^2 = 2) at nu = 0.28.
    """
    return 0.5 * kappa * (1.0 + 1.0 / inertia)


def normalised_angle(v_s: float, v_n: float, mu: float, kappa: float) -> float:
    """Psi = kappa V_s / (mu V_n): contact-point tangential over normal speed (DR&DM 2004)."""
    return kappa * v_s / (mu * v_n)


def mbf_gross_slip(psi1: float, chi: float, e: float = 1.0) -> float:
    """Psi2 of a contact that slides throughout: Psi1 - 2 chi (1 + e).

    Coulomb impulse mu (1 + e) m V_n changes the contact-point velocity by
    mu (1 + e) V_n (1 + m R^2/I); in normalised form that is 2 chi (1 + e).  MBF: for an
    elastic sphere (e = 1) this holds for Psi1 >= 4 chi - 1.
    """
    return psi1 - 2.0 * chi * (1.0 + e)


def _slip_springs(u: np.ndarray, z: np.ndarray, du: float, kappa: float) -> np.ndarray:
    """One MDR step of the tangential springs (units mu = E* = 1, spring stiffness kappa).

    Springs without normal deflection (z = 0) leave the contact with zero displacement; the
    others take the increment ``du`` and slide back to the Coulomb limit z / kappa.
    """
    u = np.where(z > 0.0, u + du, 0.0)
    cap = z / kappa
    return np.clip(u, -cap, cap)


def mdr_tangential_loading(
    delta: float, displacement: float, kappa: float, springs: int = 2000, increments: int = 400
) -> float:
    """F_t / (mu F_n) of a Hertz contact pushed tangentially by ``displacement`` at overlap delta.

    Quasi-static MDR (units R = E* = mu = 1) in ``increments`` equal steps: the test of the
    spring bed against Cattaneo-Mindlin, F_t / (mu F_n) = 1 - (1 - u/u_s)^(3/2) for u <= u_s =
    mu delta / kappa (Johnson 1985, Contact Mechanics, eq. 7.31 with a = sqrt(R delta)).
    """
    a = math.sqrt(delta)
    dx = a / springs
    x = (np.arange(springs) + 0.5) * dx
    z = np.maximum(delta - x * x, 0.0)
    u = np.zeros(springs)
    for _ in range(increments):
        u = _slip_springs(u, z, displacement / increments, kappa)
    f_t = 2.0 * kappa * float(np.sum(u)) * dx
    return f_t / (4.0 / 3.0 * delta**1.5)


def mbf_oblique_impact(
    psi1: float,
    kappa: float,
    inertia: float = SPHERE_INERTIA,
    springs: int = 600,
    steps: int = 6000,
) -> float:
    """Psi2 of an elastic Hertz-Mindlin sphere hitting a wall at Psi1 (MBF, computed by MDR).

    Dimensionless units R = m = E* = V_n1 = mu = 1.  MDR replaces the sphere by the 1-D
    profile g(x) = x^2/R on independent springs of normal stiffness E* dx and tangential
    stiffness 4 G* dx = kappa E* dx; each spring sticks until its force reaches mu times its
    normal force, then slides, and leaves the contact with zero displacement.  The normal
    force is Hertz's (4/3) E* sqrt(R) delta^(3/2); the sphere's centre and spin follow from
    the total forces (symplectic Euler, ``steps`` per elastic contact time).  Converged to
    1e-3 in Psi2 at the defaults.
    """
    if psi1 < 0 or kappa <= 0 or inertia <= 0:
        raise ValueError("need psi1 >= 0, kappa > 0 and inertia > 0")
    v_s = psi1 / kappa  # V_s1 = Psi1 mu V_n1 / kappa
    delta_max = (15.0 / 16.0) ** 0.4  # Hertz maximum overlap: m V^2 / 2 = (8/15) delta^(5/2)
    dx = 1.05 * math.sqrt(delta_max) / springs
    x = (np.arange(springs) + 0.5) * dx  # x >= 0, mirrored
    t_contact = 3.2181 * 0.75**0.4  # 3.2181 (m/k)^0.4 V^-0.2 with k = 4/3
    h = t_contact / steps
    u = np.zeros(springs)
    delta, v_n = 0.0, -1.0  # v_n < 0 approaching
    mobility = 1.0 + 1.0 / inertia  # d(V_s)/dt = F_t (1/m + R^2/I)
    for _ in range(4 * steps):
        delta -= v_n * h
        if delta <= 0.0 and v_n > 0.0:
            break
        z = np.maximum(delta - x * x, 0.0)
        u = _slip_springs(u, z, v_s * h, kappa)
        v_n += 4.0 / 3.0 * max(delta, 0.0) ** 1.5 * h
        v_s -= mobility * 2.0 * kappa * float(np.sum(u)) * dx * h
    return kappa * v_s


@dataclass(frozen=True)
class Rebound:
    """Centre and contact-point velocities after an oblique impact (no initial spin)."""

    tangential_ratio: float  #: V_t2 / V_t1 of the centre
    rebound_angle: float  #: atan(V_t2 / V_n2) of the centre, degrees from the normal
    contact_ratio: float  #: V_s2 / V_s1 of the contact point


def rebound_from_psi(
    angle: float, psi2: float, kappa: float, mu: float, e: float = 1.0,
    inertia: float = SPHERE_INERTIA,
) -> Rebound:  # fmt: skip
    """Translate Psi2 into the rebound of a non-spinning sphere that hits at ``angle`` (deg).

    Incidence V_t1 = V sin(angle), V_n1 = V cos(angle); the tangential impulse J changes the
    contact point by J (1/m + R^2/I) and the centre by J/m, so V_t2 = V_t1 + (V_s2 - V_s1) /
    (1 + 1/inertia); V_n2 = e V_n1.
    """
    th = math.radians(angle)
    v_t1, v_n1 = math.sin(th), math.cos(th)
    v_s2 = psi2 * mu * v_n1 / kappa
    v_t2 = v_t1 + (v_s2 - v_t1) / (1.0 + 1.0 / inertia)
    return Rebound(v_t2 / v_t1, math.degrees(math.atan2(v_t2, e * v_n1)), v_s2 / v_t1)


def openfoam_sliding_friction(mu_fn: float, k_t: float, slip: float, h: float) -> float:
    """Mean friction force of OpenFOAM v1912's reset law at constant load and slip speed.

    The stored displacement grows by slip h a sub-step; the force is k_t xi while
    k_t xi <= mu |F_n|; the first step beyond gives mu |F_n| and resets xi to 0.  With
    n = floor(mu |F_n| / (k_t slip h)) sticking steps a cycle of n + 1 steps averages
    (k_t slip h n (n + 1)/2 + mu |F_n|) / (n + 1): mu |F_n| for n = 0 (coarse steps), about
    half of it for n >> 1 (fine steps).
    """
    step = k_t * slip * h
    n = math.floor(mu_fn / step * (1 + 1e-12))
    return (step * n * (n + 1) / 2 + mu_fn) / (n + 1)


@dataclass(frozen=True)
class OpenFOAMImpact:
    """Outcome of :func:`openfoam_wall_impact` (velocities after the contact)."""

    v_t: float  #: centre tangential velocity
    v_n: float  #: centre normal velocity (positive away from the wall)
    v_s: float  #: contact-point tangential velocity
    omega: float  #: spin about the axis normal to the plane of impact
    steps: int  #: sub-steps in contact


def openfoam_wall_impact(
    d: float,
    rho: float,
    e_star: float,
    g_star: float,
    mu: float,
    v_t: float,
    v_n: float,
    h: float,
    alpha: float = 0.0,
    b: float = 1.5,
    phase: float = 0.5,
) -> OpenFOAMImpact:
    """One oblique impact under OpenFOAM v1912's ``WallSpringSliderDashpot`` with sub-step h.

    Leap-frog as ``CollidingCloud::moveCollide``: half-step velocity and angular momentum
    with the last forces, move, evaluate the contact at the new position with the half-step
    velocities, second half-step.  Contact law (``WallSpringSliderDashpot::evaluateWall``):
    k_N = (4/3) sqrt(r) E*, eta = alpha sqrt(m k_N) delta^(1/4), F_n = k_N delta^b + eta V_n
    (approach), xi += V_s h, k_t = 8 sqrt(r delta) G*; slide when k_t |xi| > mu |F_n|
    (F_t = -mu |F_n| V_s/|V_s|, xi = 0), else F_t = -k_t xi - eta V_s; a contact that ends
    loses its record (xi = 0).  ``v_n`` > 0 is the approach speed; ``phase`` places the first
    touch inside a sub-step.  ``e_star``, ``g_star`` as OpenFOAM's wall model computes them
    (:func:`lptfoam.physics.collisions.openfoam_wall_moduli`).
    """
    r = 0.5 * d
    m = rho * math.pi * d**3 / 6.0
    inertia = 0.1 * m * d * d
    k_n = 4.0 / 3.0 * math.sqrt(r) * e_star
    z = r + phase * v_n * h  # centre height above the wall
    u_t, u_n, spin = v_t, -v_n, 0.0  # spin: angular momentum about n x t
    f_t = f_n = torque = 0.0
    xi, touched, steps = 0.0, False, 0
    while True:
        u_t += 0.5 * h * f_t / m
        u_n += 0.5 * h * f_n / m
        spin += 0.5 * h * torque
        z += u_n * h
        delta = r - z
        omega = spin / inertia
        v_s = u_t - omega * r  # contact point at -r n: (omega (n x t)) x (-r n) = -omega r t
        if delta > 0.0:
            touched, steps = True, steps + 1
            eta = alpha * math.sqrt(m * k_n) * delta**0.25
            f_n = k_n * delta**b - eta * u_n
            xi += v_s * h
            k_t = 8.0 * math.sqrt(r * delta) * g_star
            if abs(xi) > 1e-300:
                if k_t * abs(xi) > mu * abs(f_n):
                    f_t = -mu * abs(f_n) * math.copysign(1.0, v_s) if v_s != 0.0 else 0.0
                    xi = 0.0
                else:
                    f_t = -k_t * xi - eta * v_s
            else:
                f_t = 0.0
            torque = -r * f_t  # (-r n) x (f_t t) = -r f_t (n x t)
        else:
            f_t = f_n = torque = 0.0
            xi = 0.0
            if touched:
                break
        u_t += 0.5 * h * f_t / m
        u_n += 0.5 * h * f_n / m
        spin += 0.5 * h * torque
    omega = spin / inertia
    return OpenFOAMImpact(u_t, u_n, u_t - omega * r, omega, steps)
