"""Turbulent dispersion of particles: discrete random walk (DRW) and Taylor's theory.

Lecture (DRW / stochastic tracking): u_i = U_i + u_i', eddy lifetime tau_l = C_l k/epsilon,
u_i' = zeta sqrt(2k/3) with zeta a standard normal number (isotropy assumed).

OpenFOAM v1912 ``stochasticDispersionRAS`` (src/lagrangian/turbulence/submodels/Kinematic/
DispersionModel/StochasticDispersionRAS) differs from this textbook form in four ways:

1. interaction time t_turb = min(k/epsilon, c_ps k^(3/2) / (epsilon |U_rel|)) with
   c_ps = 0.16432 = C_mu^(3/4) (eddy length l_e = C_mu^(3/4) k^(3/2)/epsilon crossed at the
   slip |U - U_c - U_turb|): eddy lifetime with C_l = 1, or the eddy-crossing time;
2. the fluctuation is sqrt(2k/3) |zeta| times a *random unit vector*, so <|u'|^2> = 2k/3
   (one third of the textbook 2k; each component has variance 2k/9);
3. a parcel keeps its fluctuation until the accumulated time exceeds t_turb, then draws a
   new one (a new parcel starts with u' = 0 for its first interaction time);
4. if the flow time step dt >= t_turb the fluctuation is switched off (u' = 0).

``gradientDispersionRAS`` uses the same times but points u' along -grad(k); not modelled.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "OPENFOAM_CPS",
    "DRWResult",
    "drw_eddy_lifetime",
    "drw_fluctuation",
    "drw_integrate",
    "drw_lagrangian_time_scale",
    "openfoam_turbulent_interaction_time",
    "taylor_dispersion",
]

Array = NDArray[np.float64]
FloatLike = float | Array

#: C_mu^(3/4) for C_mu = 0.09, OpenFOAM's ``cps`` (StochasticDispersionRAS).
OPENFOAM_CPS = 0.16432
_SMALL = 1.0e-15
_ROOTVSMALL = 1.0e-150


def _out(x: Array) -> FloatLike:
    return x[()] if np.ndim(x) == 0 else x


def drw_eddy_lifetime(k: ArrayLike, epsilon: ArrayLike, c_l: float = 1.0) -> FloatLike:
    """Eddy lifetime tau_l = C_l k / epsilon (lecture).  OpenFOAM effectively uses C_l = 1."""
    return _out(c_l * np.asarray(k, dtype=float) / np.asarray(epsilon, dtype=float))


def openfoam_turbulent_interaction_time(
    k: ArrayLike, epsilon: ArrayLike, u_rel: ArrayLike
) -> FloatLike:
    """OpenFOAM's t_turb = min(k/eps, c_ps k^1.5 / (eps (|U_rel| + SMALL))), eps += ROOTVSMALL."""
    k_ = np.asarray(k, dtype=float)
    eps = np.asarray(epsilon, dtype=float) + _ROOTVSMALL
    ur = np.abs(np.asarray(u_rel, dtype=float))
    return _out(np.minimum(k_ / eps, OPENFOAM_CPS * k_**1.5 / eps / (ur + _SMALL)))


def drw_fluctuation(
    k: ArrayLike,
    rng: np.random.Generator,
    size: int | tuple[int, ...],
    scheme: Literal["textbook", "openfoam"] = "textbook",
) -> Array:
    """Random fluid-velocity fluctuation vectors, shape ``size + (3,)``.

    textbook: u_i' = zeta_i sqrt(2k/3), three independent standard normals (<|u'|^2> = 2k).
    openfoam: sqrt(2k/3) |zeta| times a uniform random direction (<|u'|^2> = 2k/3).
    """
    shape = (size,) if isinstance(size, int) else tuple(size)
    sigma = np.sqrt(2.0 * np.asarray(k, dtype=float) / 3.0)
    if scheme == "textbook":
        return sigma[..., None] * rng.standard_normal(shape + (3,))
    if scheme != "openfoam":
        raise ValueError(f"unknown scheme {scheme!r}")
    theta = rng.random(shape) * 2.0 * np.pi
    u = 2.0 * rng.random(shape) - 1.0
    a = np.sqrt(1.0 - u * u)
    direction = np.stack([a * np.cos(theta), a * np.sin(theta), u], axis=-1)
    return (sigma * np.abs(rng.standard_normal(shape)))[..., None] * direction


def drw_lagrangian_time_scale(
    k: ArrayLike, epsilon: ArrayLike, c_l: float = 1.0, lifetime: str = "random"
) -> FloatLike:
    """Lagrangian integral time T_L of the fluid velocity a tracer sees in the DRW.

    ``random`` (exponentially distributed lifetimes of mean tau_l, a Poisson renewal
    process): R(t) = exp(-t/tau_l), T_L = tau_l.  ``fixed`` lifetime tau_l: triangular
    R(t) = 1 - t/tau_l, T_L = tau_l / 2.
    """
    tau = np.asarray(drw_eddy_lifetime(k, epsilon, c_l))
    if lifetime == "random":
        return _out(tau)
    if lifetime == "fixed":
        return _out(tau / 2.0)
    raise ValueError(f"unknown lifetime model {lifetime!r}")


def taylor_dispersion(t: ArrayLike, u_rms: ArrayLike, t_l: ArrayLike) -> FloatLike:
    """Taylor (1921) mean-square displacement per component for R(t) = exp(-t/T_L).

    <x^2> = 2 u'^2 T_L (t - T_L (1 - exp(-t/T_L))): u'^2 t^2 at short, 2 u'^2 T_L t at long
    times.  ``u_rms`` is the rms of one velocity component.
    """
    t_ = np.asarray(t, dtype=float)
    tl = np.asarray(t_l, dtype=float)
    u2 = np.asarray(u_rms, dtype=float) ** 2
    return _out(2.0 * u2 * tl * (t_ + tl * np.expm1(-t_ / tl)))


@dataclass(frozen=True)
class DRWResult:
    """Particle histories from :func:`drw_integrate` (index order: time, particle, xyz)."""

    t: Array  #: recorded times, shape (n_t,)
    x: Array  #: positions, shape (n_t, n_particles, 3), all start at the origin
    u: Array  #: particle velocities, same shape
    u_fluid: Array  #: fluid velocity seen, same shape

    def mean_square_displacement(self) -> Array:
        """<x_i^2> averaged over particles and the three components, shape (n_t,)."""
        return np.mean(self.x**2, axis=(1, 2))


def drw_integrate(
    n_particles: int,
    tau_p: ArrayLike,
    k: float,
    epsilon: float,
    dt: float,
    t_end: float,
    seed: int | None = None,
    c_l: float = 1.0,
    lifetime: Literal["random", "fixed"] = "random",
    scheme: Literal["textbook", "openfoam"] = "textbook",
    record_every: int = 1,
) -> DRWResult:
    """Discrete-random-walk tracking in homogeneous isotropic turbulence, zero mean flow.

    Particles obey du_p/dt = (u_f' - u_p)/tau_p (Stokes drag, no gravity); u_f' is piecewise
    constant and integrated exactly over each step (exponential update), tau_p = 0 gives
    tracers.  Start: x = 0, u_p = u_f' (equilibrium with the first eddy).

    ``scheme="textbook"`` (lecture): u' = zeta sqrt(2k/3) per component, new eddy after each
    lifetime; ``lifetime="random"`` draws lifetimes from an exponential of mean
    tau_l = c_l k/eps (per step with probability 1 - exp(-dt/tau_l), so T_L = tau_l exactly
    on the step grid), ``"fixed"`` uses tau_l itself (T_L = tau_l/2).

    ``scheme="openfoam"`` replays stochasticDispersionRAS (module docstring): interaction
    time min(k/eps, c_ps k^1.5/(eps |u_p - u'|)), random-direction fluctuation, accumulated
    eddy age, u' = 0 when dt >= interaction time; ``c_l`` and ``lifetime`` are ignored.
    """
    if dt <= 0 or t_end <= 0 or n_particles < 1:
        raise ValueError("need dt > 0, t_end > 0 and n_particles >= 1")
    rng = np.random.default_rng(seed)
    n_steps = int(round(t_end / dt))
    n = int(n_particles)
    tau = np.broadcast_to(np.asarray(tau_p, dtype=float), (n,))[:, None]
    with np.errstate(divide="ignore"):
        decay = np.exp(-dt / tau)  # 0 for tracers
        gain = np.where(tau > 0.0, tau * (1.0 - decay), 0.0)

    x = np.zeros((n, 3))
    if scheme == "openfoam":
        uf = np.zeros((n, 3))  # a new parcel starts without a fluctuation
        t_turb = np.zeros(n)
    elif scheme == "textbook":
        uf = drw_fluctuation(k, rng, n, "textbook")
        tau_l = float(drw_eddy_lifetime(k, epsilon, c_l))
        age = np.zeros(n)
        p_new = -np.expm1(-dt / tau_l)
    else:
        raise ValueError(f"unknown scheme {scheme!r}")
    u = uf.copy()

    n_rec = n_steps // record_every + 1
    ts = np.empty(n_rec)
    xs, us, ufs = (np.empty((n_rec, n, 3)) for _ in range(3))
    ts[0], xs[0], us[0], ufs[0] = 0.0, x, u, uf
    rec = 1
    for step in range(1, n_steps + 1):
        if scheme == "textbook":
            if lifetime == "random":
                renew = rng.random(n) < p_new
            elif lifetime == "fixed":
                age += dt
                renew = age >= tau_l * (1.0 - 1e-12)
                age[renew] = 0.0
            else:
                raise ValueError(f"unknown lifetime model {lifetime!r}")
        else:
            u_rel = np.linalg.norm(u - uf, axis=1)
            t_loc = np.asarray(openfoam_turbulent_interaction_time(k, epsilon, u_rel))
            off = dt >= t_loc
            t_turb = np.where(off, 1e300, t_turb + dt)
            renew = (~off) & (t_turb > t_loc)
            t_turb[renew] = 0.0
            uf[off] = 0.0
        n_new = int(np.count_nonzero(renew))
        if n_new:
            uf[renew] = drw_fluctuation(k, rng, n_new, scheme)
        x = x + uf * dt + (u - uf) * gain
        u = uf + (u - uf) * decay
        if step % record_every == 0:
            ts[rec], xs[rec], us[rec], ufs[rec] = step * dt, x, u, uf
            rec += 1
    return DRWResult(t=ts[:rec], x=xs[:rec], u=us[:rec], u_fluid=ufs[:rec])
