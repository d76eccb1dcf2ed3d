"""Force balances with a drag law: the terminal (slip) velocity, the minimum fluidisation
velocity (Wen & Yu; Ergun) and the Ergun packed-bed pressure gradient."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from lptfoam.physics._arrays import Array, FloatLike, _out
from lptfoam.physics.drag.base import DragLaw, check_alpha_c

__all__ = [
    "ergun_minimum_fluidization_velocity",
    "ergun_pressure_gradient",
    "terminal_velocity",
    "wen_yu_minimum_fluidization_velocity",
]


def terminal_velocity(
    law: DragLaw,
    d: ArrayLike,
    rho_p: ArrayLike,
    rho_f: ArrayLike,
    mu: ArrayLike,
    g: ArrayLike = 9.81,
    alpha_c: ArrayLike = 1.0,
) -> FloatLike:
    """Steady slip velocity where gravity minus buoyancy equals drag, for any drag law.

    Solves 3 pi mu d u f(Re(u), alpha_c) = drho g pi d^3/6, i.e. Re f(Re) = Ar_eff / 18, by
    bracketing plus bisection in log Re (robust for discontinuous laws, vectorised).  At
    alpha_c = 1 drho = rho_p - rho_f (single particle, anchors 3.1).  For alpha_c < 1 the
    result is the slip velocity of a uniform steady suspension: laws giving the drag alone
    use the mixture buoyancy drho = alpha_c (rho_p - rho_f); OpenFOAM's dense laws
    (``includes_pressure_gradient``) use rho_p - rho_f, as OpenFOAM's gravity force does.
    The hindered settling velocity relative to the vessel is alpha_c times the slip.
    Returns a negative velocity for rho_p < rho_f (rising), 0 for neutral buoyancy.
    """
    a = check_alpha_c(alpha_c)
    d_, rp, rf, mu_, g_, a = np.broadcast_arrays(
        *(np.asarray(x, dtype=float) for x in (d, rho_p, rho_f, mu, g)), a
    )
    drho = (rp - rf) * (1.0 if law.includes_pressure_gradient else a)
    sign = np.sign(drho * g_)
    target = rf * np.abs(drho * g_) * d_**3 / (18.0 * mu_**2)  # Re f(Re) at equilibrium
    active = target > 0.0
    tgt = np.where(active, target, 1.0)

    def resid(re: Array) -> Array:
        return re * np.asarray(law.drag_factor(re, a), dtype=float) - tgt

    lo = tgt.copy()
    hi = tgt.copy()
    for _ in range(700):  # widen the bracket by decades until it straddles the root
        low_bad = resid(lo) >= 0.0
        high_bad = resid(hi) <= 0.0
        if not (np.any(low_bad) or np.any(high_bad)):
            break
        lo = np.where(low_bad, lo / 10.0, lo)
        hi = np.where(high_bad, hi * 10.0, hi)
    else:  # pragma: no cover - only for pathological laws
        raise RuntimeError("terminal_velocity: could not bracket the force balance")
    llo, lhi = np.log(lo), np.log(hi)
    for _ in range(100):  # the log-bracket shrinks 2^100-fold: far below double precision
        mid = 0.5 * (llo + lhi)
        pos = resid(np.exp(mid)) > 0.0
        lhi = np.where(pos, mid, lhi)
        llo = np.where(pos, llo, mid)
    re = np.exp(0.5 * (llo + lhi))
    u = np.where(active, sign * re * mu_ / (rf * d_), 0.0)
    return _out(u)


def wen_yu_minimum_fluidization_velocity(
    d: ArrayLike, rho_p: ArrayLike, rho_f: ArrayLike, mu: ArrayLike, g: ArrayLike = 9.81
) -> FloatLike:
    """Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7, U_mf = Re_mf mu/(rho_f d).

    Evaluated as 0.0408 Ar / (sqrt(33.7^2 + 0.0408 Ar) + 33.7) (no cancellation).  Anchors 3.4:
    2.5 mm glass (2526) in air (1.2, 1.8e-5) gives about 1.26 m/s.
    """
    d_, rp, rf, mu_, g_ = (np.asarray(x, dtype=float) for x in (d, rho_p, rho_f, mu, g))
    ar = rf * (rp - rf) * g_ * d_**3 / mu_**2
    re_mf = 0.0408 * ar / (np.sqrt(33.7**2 + 0.0408 * ar) + 33.7)
    return _out(re_mf * mu_ / (rf * d_))


def ergun_pressure_gradient(
    u: ArrayLike,
    d: ArrayLike,
    eps: ArrayLike,
    rho_f: ArrayLike,
    mu: ArrayLike,
    sphericity: ArrayLike = 1.0,
) -> FloatLike:
    """Ergun packed-bed pressure gradient -dP/dx [Pa/m] for superficial velocity ``u``.

    -dP/dx = 150 mu (1-eps)^2 U / (eps^3 (phi d)^2) + 1.75 rho_f (1-eps) U |U| / (eps^3 phi d)
    (anchors 3.3).
    """
    u_, d_, e, rf, mu_, phi = (
        np.asarray(x, dtype=float) for x in (u, d, eps, rho_f, mu, sphericity)
    )
    visc = 150.0 * mu_ * (1.0 - e) ** 2 * u_ / (e**3 * (phi * d_) ** 2)
    inert = 1.75 * rf * (1.0 - e) * u_ * np.abs(u_) / (e**3 * phi * d_)
    return _out(visc + inert)


def ergun_minimum_fluidization_velocity(
    d: ArrayLike,
    rho_p: ArrayLike,
    rho_f: ArrayLike,
    mu: ArrayLike,
    eps_mf: ArrayLike,
    sphericity: ArrayLike = 1.0,
    g: ArrayLike = 9.81,
    inertia: bool = True,
) -> FloatLike:
    """Superficial U_mf where the Ergun pressure drop carries the buoyant bed weight.

    (1 - eps)(rho_p - rho_f) g = ergun_pressure_gradient(U_mf); with ``inertia=False`` the
    viscous term alone, U_mf = d^2 (rho_p - rho_f) g eps^3 phi^2 / (150 mu (1 - eps)) (the
    CFDEM ErgunTestMPI script's formula, anchors 3.3: 0.01454 m/s).
    """
    d_, rp, rf, mu_, e, phi, g_ = (
        np.asarray(x, dtype=float) for x in (d, rho_p, rho_f, mu, eps_mf, sphericity, g)
    )
    c = (1.0 - e) * (rp - rf) * g_
    b = 150.0 * mu_ * (1.0 - e) ** 2 / (e**3 * (phi * d_) ** 2)
    if not inertia:
        return _out(c / b)
    a = 1.75 * rf * (1.0 - e) / (e**3 * phi * d_)
    return _out(2.0 * c / (b + np.sqrt(b**2 + 4.0 * a * c)))
