"""Drag laws for Lagrangian particles, written so that each can be compared with OpenFOAM.

Design: one small frozen dataclass per law holding only its parameters (scikit-learn
style, ``NonSphereDrag(sphericity=0.8)``).  Every law answers, for the slip Reynolds number
``re = rho_f |u_f - u_p| d / mu`` (OpenFOAM's ``KinematicParcel::Re``: carrier density,
carrier viscosity, interstitial carrier velocity, *no* alpha_c factor) and the carrier
volume fraction ``alpha_c`` in (0, 1]:

``cd_re(re, alpha_c)``
    the effective product C_d Re of one particle.  For an OpenFOAM law this is OpenFOAM's
    private ``CdRe`` *including every alpha_c factor that OpenFOAM multiplies into*
    ``forceSuSp::Sp``, so that ``Sp = (pi/8) mu d cd_re`` exactly (OpenFOAM:
    ``Sp = mass 0.75 mu CdRe / (rho_p d^2)`` with mass = rho_p pi d^3 / 6).
``cd(re, alpha_c)``
    C_d = cd_re / re, defined by F_D = C_d (pi d^2 / 4) rho_f |slip|^2 / 2 (lecture).
``drag_factor(re, alpha_c)``
    f = F_D / (3 pi mu d |slip|) = cd_re / 24; Stokes drag in the dilute limit gives 1.
``sp(d, mu, re, alpha_c)``
    OpenFOAM's implicit coefficient Sp [kg/s] of one particle, F_D = Sp (u_f - u_p).
``beta(d, mu, re, alpha_c)``
    interphase momentum-exchange coefficient per unit volume, beta = alpha_p F_D /
    (V_p |slip|) = 18 mu alpha_p f / d^2, in the law's own pressure convention (below).

Pressure-gradient convention (``includes_pressure_gradient``): OpenFOAM's dense laws
(WenYuDrag, ErgunWenYuDrag, PlessisMasliyahDrag) carry an extra 1/alpha_c relative to the
textbook "drag only" closures (OpenFOAM commit "fixed definition of lagrangian dense drag
models to account for pressure gradient", 2014): DPMFoam/MPPICFoam put grad(p), not
alpha_c grad(p), into the carrier momentum equation and give the parcels no
pressure-gradient force, so the particle-side force must be the total fluid-particle
force F_drag / alpha_c.  The lecture's Ergun and Koch-Hill beta are used with
alpha_f grad(p) (drag only).  Both give the same fixed-bed pressure drop.

Sources are named per class.  OpenFOAM formulas were re-derived from OpenFOAM-v1912
``src/lagrangian/intermediate/submodels/Kinematic/ParticleForces/Drag/*/*DragForce.C``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "OPENFOAM_DRAG_LAWS",
    "DragLaw",
    "Ergun",
    "ErgunWenYu",
    "HaiderLevenspiel",
    "IrregularParticleDrag",
    "KochHill",
    "NonSphereDrag",
    "PlessisMasliyah",
    "SchillerNaumann",
    "SphereDrag",
    "TranCongDrag",
    "WenYu",
    "check_alpha_c",
    "clip_alpha_c",
    "drag_law_from_openfoam",
    "ergun_minimum_fluidization_velocity",
    "ergun_pressure_gradient",
    "mass_fractions",
    "polydisperse_correction",
    "polydisperse_drag_factors",
    "polydisperse_mean_diameter",
    "terminal_velocity",
    "wen_yu_minimum_fluidization_velocity",
]

Array = NDArray[np.float64]
FloatLike = float | Array

#: OpenFOAM's ``SMALL`` and ``ROOTVSMALL`` for double precision.
_OF_SMALL = 1.0e-15
_OF_ROOTVSMALL = 1.0e-150


def _out(x: Array) -> FloatLike:
    return x[()] if np.ndim(x) == 0 else x


def check_alpha_c(alpha_c: ArrayLike) -> Array:
    """Return ``alpha_c`` as an array after checking 0 < alpha_c <= 1 (finite).

    Raises ``ValueError`` naming the offending values: a carrier fraction above 1 (e.g. from
    interpolation) makes terms like log(1 - eps) NaN in other codes (Lethe issue #734);
    clip deliberately with :func:`clip_alpha_c` instead.
    """
    a = np.asarray(alpha_c, dtype=float)
    bad = ~np.isfinite(a) | (a <= 0.0) | (a > 1.0)
    if np.any(bad):
        raise ValueError(
            "carrier volume fraction alpha_c must lie in (0, 1]; got "
            f"{np.unique(a[bad])[:5].tolist()} (use clip_alpha_c to clamp on purpose)"
        )
    return a


def clip_alpha_c(alpha_c: ArrayLike, alpha_min: float = 1.0e-6) -> FloatLike:
    """Clamp a carrier volume fraction into [alpha_min, 1] (explicit, never silent)."""
    return _out(np.clip(np.asarray(alpha_c, dtype=float), alpha_min, 1.0))


def _check_re(re: ArrayLike) -> Array:
    r = np.asarray(re, dtype=float)
    if np.any(~np.isfinite(r) | (r < 0.0)):
        raise ValueError(f"Reynolds number must be finite and >= 0, got {re!r}")
    return r


def _schiller_naumann_cd_re(re: Array) -> Array:
    """24 (1 + 0.15 Re^0.687), 0.44 Re in the Newton range (above Re 1000)."""
    return np.where(re > 1000.0, 0.44 * re, 24.0 * (1.0 + 0.15 * re**0.687))


@dataclass(frozen=True)
class DragLaw:
    """Base class: subclasses implement ``_cd_re(re, alpha_c)`` on validated arrays."""

    #: OpenFOAM v1912 ``particleForces`` type name, or None if v1912 has no such law.
    name: ClassVar[str | None] = None
    #: What the law tends to as alpha_p -> 0: "SchillerNaumann", "self" (alpha-independent
    #: single-particle law), "Stokes" (f -> 1 only as Re -> 0) or "none" (not a dilute law).
    dilute_limit: ClassVar[str] = "self"
    #: True if the force is the total fluid-particle force (OpenFOAM's 1/alpha_c convention).
    includes_pressure_gradient: ClassVar[bool] = False

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:  # pragma: no cover - abstract
        raise NotImplementedError

    def cd_re(self, re: ArrayLike, alpha_c: ArrayLike = 1.0) -> FloatLike:
        """Effective C_d Re of one particle (OpenFOAM's CdRe with its alpha_c factors)."""
        r, a = np.broadcast_arrays(_check_re(re), check_alpha_c(alpha_c))
        return _out(np.asarray(self._cd_re(r, a), dtype=float))

    def cd(self, re: ArrayLike, alpha_c: ArrayLike = 1.0) -> FloatLike:
        """Drag coefficient C_d = cd_re / re (infinite at re = 0)."""
        r = _check_re(re)
        with np.errstate(divide="ignore", invalid="ignore"):
            return _out(np.asarray(self.cd_re(r, alpha_c)) / r)

    def drag_factor(self, re: ArrayLike, alpha_c: ArrayLike = 1.0) -> FloatLike:
        """f = F_D / (3 pi mu d |slip|) = cd_re / 24 (1 for Stokes drag)."""
        return _out(np.asarray(self.cd_re(re, alpha_c)) / 24.0)

    def sp(self, d: ArrayLike, mu: ArrayLike, re: ArrayLike, alpha_c: ArrayLike = 1.0) -> FloatLike:
        """OpenFOAM's ``forceSuSp::Sp`` of one particle, (pi/8) mu d cd_re [kg/s]."""
        cdre = np.asarray(self.cd_re(re, alpha_c))
        return _out(np.pi / 8.0 * np.asarray(mu, dtype=float) * np.asarray(d, dtype=float) * cdre)

    def force(
        self,
        d: ArrayLike,
        rho_f: ArrayLike,
        mu: ArrayLike,
        slip: ArrayLike,
        alpha_c: ArrayLike = 1.0,
    ) -> FloatLike:
        """Drag force magnitude F_D = 3 pi mu d |slip| f(Re) on one particle [N]."""
        d_, mu_, s = (np.asarray(x, dtype=float) for x in (d, mu, slip))
        re = np.asarray(rho_f, dtype=float) * np.abs(s) * d_ / mu_
        return _out(3.0 * np.pi * mu_ * d_ * np.abs(s) * np.asarray(self.drag_factor(re, alpha_c)))

    def beta(
        self, d: ArrayLike, mu: ArrayLike, re: ArrayLike, alpha_c: ArrayLike = 1.0
    ) -> FloatLike:
        """Momentum-exchange coefficient per unit volume, 18 mu alpha_p f / d^2 [kg/(m^3 s)]."""
        a = check_alpha_c(alpha_c)
        f = np.asarray(self.drag_factor(re, a))
        d_ = np.asarray(d, dtype=float)
        return _out(18.0 * np.asarray(mu, dtype=float) * (1.0 - a) * f / d_**2)

    def openfoam_coeffs(self) -> dict[str, float]:
        """Law-specific entries of the OpenFOAM ``<name>Coeffs`` dictionary (alphac aside)."""
        return {}


# --------------------------------------------------------------------------------------
# single-particle laws
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SchillerNaumann(DragLaw):
    """Schiller & Naumann (1933): C_d = 24/Re (1 + 0.15 Re^0.687) for Re <= 1000, else 0.44.

    Not an OpenFOAM v1912 law: ``sphereDrag`` is a different fit (see :class:`SphereDrag`);
    ``WenYuDrag`` at alpha_c = 1 reproduces it (anchors 3.1).  alpha_c is ignored.
    """

    name: ClassVar[str | None] = None
    dilute_limit: ClassVar[str] = "self"

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        return _schiller_naumann_cd_re(re)


@dataclass(frozen=True)
class SphereDrag(DragLaw):
    """OpenFOAM ``sphereDrag``: CdRe = 24 (1 + Re^(2/3) / 6), 0.424 Re above Re 1000.

    Source: OpenFOAM-v1912 SphereDragForce.C (Putnam-type fit, "AOB Eq. 35"); it is *not*
    Schiller-Naumann (about 5-10 % different at Re 1..100).  alpha_c is ignored.
    """

    name: ClassVar[str | None] = "sphereDrag"
    dilute_limit: ClassVar[str] = "self"

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        return np.where(re > 1000.0, 0.424 * re, 24.0 * (1.0 + re ** (2.0 / 3.0) / 6.0))


@dataclass(frozen=True)
class NonSphereDrag(DragLaw):
    """Haider & Levenspiel (1989) as OpenFOAM ``nonSphereDrag`` (dictionary entry ``phi``).

    CdRe = 24 (1 + a Re^b) + Re c / (1 + d / (Re + ROOTVSMALL)) with
    a = exp(2.3288 - 6.4581 phi + 2.4486 phi^2), b = 0.0964 + 0.5565 phi,
    c = exp(4.9050 - 13.8944 phi + 18.4222 phi^2 - 10.2599 phi^3),
    d = exp(1.4681 + 12.2584 phi - 20.7322 phi^2 + 15.8855 phi^3);
    phi = sphericity = (surface of the volume-equivalent sphere) / (particle surface),
    0 < phi <= 1.  Source: OpenFOAM-v1912 NonSphereDragForce.C.  alpha_c is ignored.
    """

    sphericity: float = 1.0

    name: ClassVar[str | None] = "nonSphereDrag"
    dilute_limit: ClassVar[str] = "self"

    def coefficients(self) -> tuple[float, float, float, float]:
        """Haider-Levenspiel coefficients (a, b, c, d) for this sphericity."""
        phi = float(self.sphericity)
        if not 0.0 < phi <= 1.0:
            raise ValueError(f"sphericity phi must lie in (0, 1], got {phi}")
        a = np.exp(2.3288 - 6.4581 * phi + 2.4486 * phi**2)
        b = 0.0964 + 0.5565 * phi
        c = np.exp(4.9050 - 13.8944 * phi + 18.4222 * phi**2 - 10.2599 * phi**3)
        d = np.exp(1.4681 + 12.2584 * phi - 20.7322 * phi**2 + 15.8855 * phi**3)
        return float(a), float(b), float(c), float(d)

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        a, b, c, d = self.coefficients()
        return 24.0 * (1.0 + a * re**b) + re * c / (1.0 + d / (re + _OF_ROOTVSMALL))

    def openfoam_coeffs(self) -> dict[str, float]:
        return {"phi": float(self.sphericity)}


HaiderLevenspiel = NonSphereDrag


@dataclass(frozen=True)
class TranCongDrag(DragLaw):
    """Irregular particles (lecture; Tran-Cong, Gay & Michaelides 2004 form).

    C_d = 24/Re r [1 + 0.15/sqrt(c) (r Re)^0.687] + 0.42 r^2 / (sqrt(c) [1 + 4.2e4 (r Re)^-1.16])
    with r = d_A / d_n (projected-area over volume-equivalent diameter, ``area_ratio``) and
    c the surface circularity; Re is based on d_n.  Not in OpenFOAM.  alpha_c is ignored.
    """

    area_ratio: float = 1.0
    circularity: float = 1.0

    name: ClassVar[str | None] = None
    dilute_limit: ClassVar[str] = "self"

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        r, c = float(self.area_ratio), float(self.circularity)
        if r <= 0.0 or not 0.0 < c <= 1.0:
            raise ValueError(f"need d_A/d_n > 0 and 0 < circularity <= 1, got {r}, {c}")
        x = r * re
        sc = np.sqrt(c)
        x116 = x**1.16
        newton = 0.42 * r**2 * re * x116 / (sc * (x116 + 4.2e4))
        return 24.0 * r * (1.0 + 0.15 / sc * x**0.687) + newton


IrregularParticleDrag = TranCongDrag


# --------------------------------------------------------------------------------------
# dense (alpha-dependent) laws
# --------------------------------------------------------------------------------------


@dataclass(frozen=True)
class WenYu(DragLaw):
    """OpenFOAM ``WenYuDrag`` (Wen & Yu 1966 as used by Gidaspow), v1912.

    OpenFOAM: Sp = V_p 0.75 CdRe(alpha_c Re) mu alpha_c^-2.65 / (alpha_c d^2), CdRe(x) =
    24 (1 + 0.15 x^0.687) (0.44 x above x = 1000), i.e. cd_re = CdRe(alpha_c Re) alpha_c^-3.65.
    The textbook per-particle drag (beta = 3/4 C_d alpha_c alpha_p rho |slip| alpha_c^-2.65/d)
    gives alpha_c^-2.65; the extra 1/alpha_c is OpenFOAM's pressure-gradient convention.
    Tends to Schiller-Naumann at alpha_c = 1.
    """

    name: ClassVar[str | None] = "WenYuDrag"
    dilute_limit: ClassVar[str] = "SchillerNaumann"
    includes_pressure_gradient: ClassVar[bool] = True

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        return _schiller_naumann_cd_re(alpha_c * re) * alpha_c**-3.65


@dataclass(frozen=True)
class ErgunWenYu(DragLaw):
    """OpenFOAM ``ErgunWenYuDrag`` (Gidaspow 1994 blend), v1912.

    alpha_c < 0.8 (Ergun): Sp = V_p (150 (1 - alpha_c)/alpha_c + 1.75 Re) mu / (alpha_c d^2),
    i.e. f = (150 alpha_p/alpha_c + 1.75 Re) / (18 alpha_c) -- the lecture's Ergun divided by
    alpha_c; alpha_c >= 0.8: :class:`WenYu`.  The switch is discontinuous at 0.8.
    """

    name: ClassVar[str | None] = "ErgunWenYuDrag"
    dilute_limit: ClassVar[str] = "SchillerNaumann"
    includes_pressure_gradient: ClassVar[bool] = True

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        ergun = 4.0 / 3.0 * (150.0 * (1.0 - alpha_c) / alpha_c + 1.75 * re) / alpha_c
        return np.where(alpha_c < 0.8, ergun, WenYu()._cd_re(re, alpha_c))


@dataclass(frozen=True)
class PlessisMasliyah(DragLaw):
    """OpenFOAM ``PlessisMasliyahDrag`` (du Plessis & Masliyah 1988), v1912.

    With c = alpha_p^(1/3): A = 26.8 alpha_c^3 / (c^2 (1 - c)(1 - c^2)^2 + SMALL),
    B = alpha_c^2 / (1 - c^2)^2, Sp = V_p (A (1 - alpha_c)/alpha_c + B Re) mu / (alpha_c d^2),
    i.e. f = (A alpha_p/alpha_c + B Re) / (18 alpha_c).  A porous-medium law: as alpha_p -> 0
    the viscous term vanishes (f -> Re/18), so it has *no* Stokes/Schiller-Naumann limit and
    should only be used for dense beds (it is the MPPICFoam Goldschmidt tutorial's choice).
    """

    name: ClassVar[str | None] = "PlessisMasliyahDrag"
    dilute_limit: ClassVar[str] = "none"
    includes_pressure_gradient: ClassVar[bool] = True

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        alpha_p = 1.0 - alpha_c
        c = np.cbrt(alpha_p)
        with np.errstate(divide="ignore"):
            ln_ap = np.log1p(-alpha_c)  # ln(alpha_p); -inf at alpha_c = 1
        one_m_c = -np.expm1(ln_ap / 3.0)  # 1 - c without cancellation as alpha_c -> 0
        one_m_c2 = -np.expm1(2.0 * ln_ap / 3.0)  # 1 - c^2
        a_term = 26.8 * alpha_c**3 * alpha_p / (c**2 * one_m_c * one_m_c2**2 + _OF_SMALL)
        b = (alpha_c / one_m_c2) ** 2
        return 4.0 / 3.0 * (a_term / alpha_c + b * re) / alpha_c


@dataclass(frozen=True)
class Ergun(DragLaw):
    """Ergun (1952) in the lecture's form: beta d^2/mu = 150 alpha_p^2/alpha_f + 1.75 alpha_p Re.

    f = (150 alpha_p/alpha_f + 1.75 Re) / 18, drag only (used with alpha_f grad p).  With
    Re built on the interstitial slip, -dp/dx = beta u_slip / alpha_f is Ergun's packed-bed
    law (anchors 3.3).  No dilute limit (f -> 1.75 Re/18).  Not an OpenFOAM v1912 law on its
    own (only inside ``ErgunWenYuDrag``, with OpenFOAM's 1/alpha_c).
    """

    name: ClassVar[str | None] = None
    dilute_limit: ClassVar[str] = "none"

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        return 4.0 / 3.0 * (150.0 * (1.0 - alpha_c) / alpha_c + 1.75 * re)


@dataclass(frozen=True)
class KochHill(DragLaw):
    """Koch & Hill (2001) lattice-Boltzmann fit in the lecture's form (drag only).

    beta d^2/mu = A alpha_p^2/alpha_f + B alpha_p Re, i.e. f = (A alpha_p/alpha_f + B Re)/18,
    A = 180 for alpha_p >= 0.4, otherwise A = 18 alpha_f^3/alpha_p (1 + 3/sqrt(2) sqrt(alpha_p)
    + 135/64 alpha_p ln alpha_p + 16.1 alpha_p) / (1 + 0.681 alpha_p - 8.48 alpha_p^2 +
    8.16 alpha_p^3); B = 0.6057 alpha_f^2 + 1.908 alpha_p alpha_f^2 + 0.209 alpha_f^-3.
    The slide prints the last term of B as 0.209 alpha_f^3; B = 9 alpha_f^2 F3 with Koch &
    Hill's F3 = 0.0673 + 0.212 alpha_p + 0.0232/alpha_f^5 (also Lethe's table) fixes the
    exponent to -3 (0.6057 = 9 * 0.0673, 1.908 = 9 * 0.212, 0.209 = 9 * 0.0232).
    Stokes (f -> 1) as alpha_p -> 0 and Re -> 0.  Not an OpenFOAM law.
    """

    name: ClassVar[str | None] = None
    dilute_limit: ClassVar[str] = "Stokes"

    def _cd_re(self, re: Array, alpha_c: Array) -> Array:
        ap, af = 1.0 - alpha_c, alpha_c
        ap_ln_ap = np.where(ap > 0.0, ap * np.log(np.where(ap > 0.0, ap, 1.0)), 0.0)
        f0 = (1.0 + 3.0 / np.sqrt(2.0) * np.sqrt(ap) + 135.0 / 64.0 * ap_ln_ap + 16.1 * ap) / (
            1.0 + 0.681 * ap - 8.48 * ap**2 + 8.16 * ap**3
        )
        a_ap_over_af = np.where(ap < 0.4, 18.0 * af**2 * f0, 180.0 * ap / af)  # A alpha_p/alpha_f
        b = 0.6057 * af**2 + 1.908 * ap * af**2 + 0.209 * af**-3.0
        return 4.0 / 3.0 * (a_ap_over_af + b * re)


#: OpenFOAM v1912 drag type names -> classes.
OPENFOAM_DRAG_LAWS: dict[str, type[DragLaw]] = {
    "sphereDrag": SphereDrag,
    "nonSphereDrag": NonSphereDrag,
    "WenYuDrag": WenYu,
    "ErgunWenYuDrag": ErgunWenYu,
    "PlessisMasliyahDrag": PlessisMasliyah,
}


def drag_law_from_openfoam(name: str, coeffs: dict[str, float] | None = None) -> DragLaw:
    """Build the law for an OpenFOAM ``particleForces`` entry (e.g. ``nonSphereDrag``, phi)."""
    try:
        cls = OPENFOAM_DRAG_LAWS[name]
    except KeyError:
        raise ValueError(
            f"unknown OpenFOAM v1912 drag law {name!r}; known: {sorted(OPENFOAM_DRAG_LAWS)}"
        ) from None
    coeffs = coeffs or {}
    if cls is NonSphereDrag:
        return NonSphereDrag(sphericity=float(coeffs["phi"]))
    return cls()


# --------------------------------------------------------------------------------------
# force balances
# --------------------------------------------------------------------------------------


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


# --------------------------------------------------------------------------------------
# polydispersity (lecture)
# --------------------------------------------------------------------------------------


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
