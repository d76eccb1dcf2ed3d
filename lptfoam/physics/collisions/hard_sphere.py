"""Hard-sphere collisions: the event time of two spheres and the impulse that resolves it.

Conventions: ``n`` is the unit vector from the centre of particle 1 to the centre of particle
2, ``J`` the impulse on particle 1 (particle 2 receives -J), the contact-point relative
velocity is v12 = (v1 - v2) + (r1 w1 + r2 w2) x n, so the spheres approach when v12 . n > 0.
Spheres are solid, I = (2/5) m r^2.  A wall is a particle of infinite mass and zero radius
(lecture, "walls as particles with ... infinite mass").

Sources: lecture 4 (hard-sphere event time, impulses for sliding and sticking, the
sliding/sticking rule).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from lptfoam.physics._arrays import Array, FloatLike, _a, _dot, _out

__all__ = [
    "HardSphereOutcome",
    "hard_sphere_collision",
    "hard_sphere_collision_time",
    "hard_sphere_impulse",
    "hard_sphere_wall_collision",
]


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
