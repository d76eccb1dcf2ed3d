"""The drag laws, one frozen dataclass each (single-particle and dense), and OpenFOAM's names.

Sources are named per class.  OpenFOAM formulas were re-derived from OpenFOAM-v1912
``src/lagrangian/intermediate/submodels/Kinematic/ParticleForces/Drag/*/*DragForce.C``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from lptfoam.physics._arrays import Array
from lptfoam.physics.drag.base import DragLaw

__all__ = [
    "OPENFOAM_DRAG_LAWS",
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
    "drag_law_from_openfoam",
]

#: OpenFOAM's ``SMALL`` and ``ROOTVSMALL`` for double precision.
_OF_SMALL = 1.0e-15
_OF_ROOTVSMALL = 1.0e-150


def _schiller_naumann_cd_re(re: Array) -> Array:
    """24 (1 + 0.15 Re^0.687), 0.44 Re in the Newton range (above Re 1000)."""
    return np.where(re > 1000.0, 0.44 * re, 24.0 * (1.0 + 0.15 * re**0.687))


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
