"""Dimensionless numbers, time scales and parcel bookkeeping for particle-laden flows.

Pure numpy, no I/O.  Every function accepts scalars or numpy arrays (broadcasting) and
returns a numpy float/array.  Units are SI throughout.

Sources: "Multiscale Modelling of Multiphase Flows: Lagrangian Particle Tracking", lecture 4
(cited as *lecture*), and the benchmark notes of the project (``anchors.md`` section 3).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "archimedes",
    "biot",
    "cost_estimate",
    "density_ratio",
    "eddy_turnover_time",
    "flow_time_scale",
    "kolmogorov_time_scale",
    "mass_loading",
    "moore_law_particle_count",
    "parcel_equivalent_diameter",
    "parcel_mass",
    "parcel_volume",
    "particle_count",
    "particle_response_time",
    "particle_reynolds",
    "sphere_volume",
    "stokes_number",
    "stokes_settling_velocity",
]

FloatLike = float | NDArray[np.float64]


def _f(x: ArrayLike) -> NDArray[np.float64]:
    return np.asarray(x, dtype=float)


def sphere_volume(d: ArrayLike) -> FloatLike:
    """Volume of a sphere of diameter ``d``: pi d^3 / 6."""
    return np.pi * _f(d) ** 3 / 6.0


def particle_response_time(d: ArrayLike, rho_p: ArrayLike, mu: ArrayLike) -> FloatLike:
    """Stokes momentum response time tau_p = rho_p d^2 / (18 mu).

    Source: Stokes drag, anchors 3.1 (velocity relaxes as 1 - exp(-t/tau_p)).
    """
    return _f(rho_p) * _f(d) ** 2 / (18.0 * _f(mu))


def stokes_number(tau_p: ArrayLike, tau_f: ArrayLike) -> FloatLike:
    """Stokes number St = tau_p / tau_f (particle over flow time scale)."""
    return _f(tau_p) / _f(tau_f)


def flow_time_scale(length: ArrayLike, velocity: ArrayLike) -> FloatLike:
    """Convective flow time scale tau_f = L / U."""
    return _f(length) / np.abs(_f(velocity))


def kolmogorov_time_scale(nu: ArrayLike, epsilon: ArrayLike) -> FloatLike:
    """Kolmogorov time scale tau_K = sqrt(nu / epsilon)."""
    return np.sqrt(_f(nu) / _f(epsilon))


def eddy_turnover_time(k: ArrayLike, epsilon: ArrayLike) -> FloatLike:
    """Large-eddy turnover time tau_e = k / epsilon (the time scale of Elghobashi's map)."""
    return _f(k) / _f(epsilon)


def particle_reynolds(rho_f: ArrayLike, slip: ArrayLike, d: ArrayLike, mu: ArrayLike) -> FloatLike:
    """Particle (slip) Reynolds number Re_p = rho_f |u_f - u_p| d / mu.

    ``slip`` is the slip speed (a magnitude; its sign is ignored).  This is also the
    definition used by OpenFOAM's ``KinematicParcel::Re`` (carrier density and viscosity,
    interstitial carrier velocity, no alpha_c factor).
    """
    return _f(rho_f) * np.abs(_f(slip)) * _f(d) / _f(mu)


def archimedes(
    d: ArrayLike, rho_p: ArrayLike, rho_f: ArrayLike, mu: ArrayLike, g: ArrayLike = 9.81
) -> FloatLike:
    """Archimedes number Ar = rho_f (rho_p - rho_f) g d^3 / mu^2 (anchors 3.4)."""
    return _f(rho_f) * (_f(rho_p) - _f(rho_f)) * _f(g) * _f(d) ** 3 / _f(mu) ** 2


def stokes_settling_velocity(
    d: ArrayLike, rho_p: ArrayLike, rho_f: ArrayLike, mu: ArrayLike, g: ArrayLike = 9.81
) -> FloatLike:
    """Stokes terminal velocity u_t = (rho_p - rho_f) g d^2 / (18 mu), valid for Re << 1."""
    return (_f(rho_p) - _f(rho_f)) * _f(g) * _f(d) ** 2 / (18.0 * _f(mu))


def mass_loading(alpha_p: ArrayLike, rho_p: ArrayLike, rho_f: ArrayLike) -> FloatLike:
    """Mass loading Phi_m = alpha_p rho_p / ((1 - alpha_p) rho_f) (dispersed / carrier mass)."""
    a = _f(alpha_p)
    return a * _f(rho_p) / ((1.0 - a) * _f(rho_f))


def density_ratio(rho_p: ArrayLike, rho_f: ArrayLike) -> FloatLike:
    """Density ratio rho_p / rho_f."""
    return _f(rho_p) / _f(rho_f)


def biot(h: ArrayLike, length: ArrayLike, k: ArrayLike) -> FloatLike:
    """Biot number Bi = h L_c / k_b (lecture: one temperature per particle needs Bi << 1).

    ``h`` convective heat-transfer coefficient, ``length`` characteristic length L_c of the
    particle (e.g. V/A = d/6 for a sphere), ``k`` thermal conductivity of the particle.
    """
    return _f(h) * _f(length) / _f(k)


def parcel_equivalent_diameter(n_particles: ArrayLike, d: ArrayLike) -> FloatLike:
    """Equivalent parcel diameter d_eq = (6 n V_particle / pi)^(1/3) = n^(1/3) d (lecture)."""
    return np.cbrt(_f(n_particles)) * _f(d)


def parcel_volume(n_particles: ArrayLike, d: ArrayLike) -> FloatLike:
    """Parcel volume V_parcel = n V_particle = pi d_eq^3 / 6 (lecture)."""
    return _f(n_particles) * sphere_volume(d)


def parcel_mass(n_particles: ArrayLike, d: ArrayLike, rho_p: ArrayLike) -> FloatLike:
    """Parcel mass m_parcel = rho_p pi d_eq^3 / 6 (lecture; no voids inside the parcel)."""
    return _f(rho_p) * parcel_volume(n_particles, d)


def particle_count(alpha_p: ArrayLike, volume: ArrayLike, d: ArrayLike) -> FloatLike:
    """Number of particles N = alpha_p V / (pi d^3 / 6) in a volume V.

    Lecture example: 1 m^3 at alpha_p = 0.5 with d = 500 um gives N ~ 1e10.
    """
    return _f(alpha_p) * _f(volume) / sphere_volume(d)


#: Particle count the lecture says can be solved "at present" (~100 000).
PARTICLES_SOLVED_AT_PRESENT = 1.0e5


def cost_estimate(n: ArrayLike, n_ref: float = PARTICLES_SOLVED_AT_PRESENT) -> FloatLike:
    """Relative cost of tracking ``n`` particles, cost ~ N log N (lecture).

    Normalised so that ``cost_estimate(n_ref) == 1``; ``n_ref`` defaults to the lecture's
    "~100 000 particles solved at present".  The lecture uses log10 (N log N = 5e5 for
    N = 1e5); the base cancels in the ratio except through n_ref, so log10 is used here.
    """
    n = _f(n)
    return n * np.log10(n) / (n_ref * np.log10(n_ref))


def moore_law_particle_count(
    years: ArrayLike,
    n_now: float = PARTICLES_SOLVED_AT_PRESENT,
    doubling_time: float = 1.5,
) -> FloatLike:
    """Particles affordable after ``years`` if compute doubles every ``doubling_time`` years.

    Solves N log10 N = n_now log10(n_now) 2^(years / doubling_time) by Newton iteration on
    ln N.  Reproduces the lecture's 5 y -> 8.5e5; its 10 y (5e6) and 50 y (3.6e13) rows do
    not satisfy the slide's own equation (7.4e6 and 3.7e14 do).
    """
    rhs = n_now * np.log10(n_now) * 2.0 ** (_f(years) / doubling_time)
    x = np.log(np.maximum(rhs, 10.0))  # ln N, initial guess N = rhs
    for _ in range(60):
        f = np.exp(x) * x / np.log(10.0) - rhs
        df = np.exp(x) * (x + 1.0) / np.log(10.0)
        x = x - f / df
    return np.exp(x)


def turbulence_from_intensity(
    velocity: float, intensity: float, length: float, c_mu: float = 0.09
) -> tuple[float, float, float]:
    """Standard inlet estimates (k, epsilon, omega) from a turbulence intensity and length scale.

    k = 1.5 (I U)^2, epsilon = C_mu^(3/4) k^(3/2) / l, omega = sqrt(k) / (C_mu^(1/4) l)
    (e.g. Versteeg & Malalasekera, An Introduction to CFD, 2nd ed., section 3.7.5).
    """
    k = 1.5 * (intensity * velocity) ** 2
    return k, c_mu**0.75 * k**1.5 / length, math.sqrt(k) / (c_mu**0.25 * length)
