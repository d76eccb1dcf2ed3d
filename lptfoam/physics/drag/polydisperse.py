"""Polydisperse drag (lecture): mass fractions, the mean diameter and the size correction of
each species' drag."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from lptfoam.physics._arrays import Array, FloatLike, _out
from lptfoam.physics.drag.base import DragLaw, check_alpha_c

__all__ = [
    "mass_fractions",
    "polydisperse_correction",
    "polydisperse_drag_factors",
    "polydisperse_mean_diameter",
]


def mass_fractions(d: ArrayLike, counts: ArrayLike) -> Array:
    """Mass (volume) fractions chi_i = N_i d_i^3 / sum_j N_j d_j^3 (lecture)."""
    d_, n = np.asarray(d, dtype=float), np.asarray(counts, dtype=float)
    w = n * d_**3
    return w / np.sum(w)


def polydisperse_mean_diameter(d: ArrayLike, counts: ArrayLike) -> float:
    """Mean diameter 1/<d> = sum_i chi_i / d_i (lecture) -- the Sauter mean d_32."""
    return float(1.0 / np.sum(mass_fractions(d, counts) / np.asarray(d, dtype=float)))


def polydisperse_correction(p: ArrayLike, alpha_f: ArrayLike, cubic: bool = False) -> FloatLike:
    """Size correction of the lecture's polydisperse drag, F_i / F(alpha_f, <Re>).

    alpha_f p + (1 - alpha_f) p^2 (van der Hoef et al. 2005 form), or with ``cubic`` the
    variant alpha_f p + (1 - alpha_f) p^2 + 0.06 alpha_f p^3; p = d_i/<d>.  Note the cubic
    form as printed on the slide gives 1 + 0.06 alpha_f (not 1) for a monodisperse bed.
    """
    p_ = np.asarray(p, dtype=float)
    a = check_alpha_c(alpha_f)
    corr = a * p_ + (1.0 - a) * p_**2
    if cubic:
        corr = corr + 0.06 * a * p_**3
    return _out(corr)


def polydisperse_drag_factors(
    law: DragLaw,
    d: ArrayLike,
    counts: ArrayLike,
    alpha_f: float,
    slip: float,
    rho_f: float,
    mu: float,
    cubic: bool = False,
) -> Array:
    """Per-species dimensionless drag F_i = F(alpha_f, <Re>) correction(p_i) (lecture).

    F is ``law.drag_factor`` at <Re> = rho_f U <d> / mu (U = ``slip``) and p_i = d_i/<d>.
    F_i is in the normalisation of ``law.drag_factor`` (the slide leaves it open).
    """
    d_ = np.asarray(d, dtype=float)
    d_mean = polydisperse_mean_diameter(d_, counts)
    re_mean = rho_f * abs(slip) * d_mean / mu
    f_mean = float(law.drag_factor(re_mean, alpha_f))
    return np.asarray(f_mean * np.asarray(polydisperse_correction(d_ / d_mean, alpha_f, cubic)))
