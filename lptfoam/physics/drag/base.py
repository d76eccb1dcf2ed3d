"""The drag-law interface: what every law answers, and the checks of its arguments.

Drag laws for Lagrangian particles are written so that each can be compared with OpenFOAM.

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
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike

from lptfoam.physics._arrays import Array, FloatLike, _out

__all__ = ["DragLaw", "check_alpha_c", "clip_alpha_c"]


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
