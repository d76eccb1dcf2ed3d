"""Richardson-Zaki hindered settling (anchors 3.2).

u_s / u_t = eps^n with eps = 1 - alpha_p the carrier volume fraction, u_t the terminal
velocity of a single particle in unbounded fluid and u_s the settling velocity of the
suspension relative to the vessel (batch settling).  The slip between particles and
fluid in batch settling is u_s / eps.

Exponent: Richardson & Zaki (1954), Trans. IChemE 32:35, unbounded d/D -> 0 branches.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["hindered_settling_velocity", "richardson_zaki_exponent"]


def richardson_zaki_exponent(re_t: ArrayLike) -> float | NDArray[np.float64]:
    """Richardson-Zaki exponent n(Re_t), Re_t the single-particle terminal Reynolds number.

    Re_t <= 0.2: 4.65; 0.2 < Re_t <= 1: 4.35 Re_t^-0.03; 1 < Re_t <= 500: 4.45 Re_t^-0.1;
    Re_t > 500: 2.39 (Richardson & Zaki 1954, d/D -> 0; anchors 3.2).  The published
    branches are not continuous at 0.2 (4.65 vs 4.57); they are reproduced as published.
    """
    re = np.asarray(re_t, dtype=float)
    if np.any(re < 0) or not np.all(np.isfinite(re)):
        raise ValueError(f"Re_t must be finite and >= 0, got {re_t!r}")
    safe = np.maximum(re, 1e-300)
    n = np.where(
        re <= 0.2,
        4.65,
        np.where(re <= 1.0, 4.35 * safe**-0.03, np.where(re <= 500.0, 4.45 * safe**-0.1, 2.39)),
    )
    return n[()] if n.ndim == 0 else n


def hindered_settling_velocity(
    u_t: ArrayLike, eps: ArrayLike, n: ArrayLike | None = None, re_t: ArrayLike | None = None
) -> float | NDArray[np.float64]:
    """Hindered (batch) settling velocity u_s = u_t eps^n (Richardson & Zaki 1954).

    Give either the exponent ``n`` or the terminal Reynolds number ``re_t`` (then
    n = richardson_zaki_exponent(re_t)).  ``eps`` is the carrier volume fraction in (0, 1].
    """
    e = np.asarray(eps, dtype=float)
    if np.any(e <= 0) or np.any(e > 1):
        raise ValueError(f"carrier volume fraction eps must lie in (0, 1], got {eps!r}")
    if n is None:
        if re_t is None:
            raise ValueError("give the exponent n or the terminal Reynolds number re_t")
        n = richardson_zaki_exponent(re_t)
    out = np.asarray(u_t, dtype=float) * e ** np.asarray(n, dtype=float)
    return out[()] if out.ndim == 0 else out
