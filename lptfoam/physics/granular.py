"""Bulk granular references: discharge through an orifice (Beverloo) and random packing.

Beverloo, Leniger & van de Velde (1961), Chem. Eng. Sci. 15:260, in the form of Nedderman
(1992), *Statics and Kinematics of Granular Materials*, ch. 10: for a circular orifice of
diameter D in a flat floor, W = C rho_b sqrt(g) (D - k d)^(5/2), C ~ 0.58, k ~ 1.5, rho_b the
bulk (poured) density, independent of the fill height and of the bin width once the bin is
wider than ~2.5 D.  Non-circular orifices (Nedderman, after Brown & Richards' "empty
annulus"): every edge is pulled in by k d/2, and W = (4 C / pi) rho_b sqrt(g) A_k sqrt(D_h,k)
with A_k and D_h,k = 4 A_k / P_k the area and hydraulic diameter of the reduced opening; it
gives the circle back exactly, (4 C/pi) (a - k d)^(5/2) for a square of side a, and
(4 sqrt(2) C / pi) (L - k d)(b - k d)^(3/2) = 1.04 (...) for a long slot, Nedderman's
2-D slot coefficient 1.03 within 2 %.  The correlation's scatter is about +-20 %.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "BEVERLOO_C",
    "BEVERLOO_K",
    "RANDOM_CLOSE_PACKING",
    "RANDOM_LOOSE_PACKING",
    "PackingBound",
    "beverloo",
    "beverloo_rectangular",
    "bulk_density",
]

#: Beverloo's discharge coefficient and empty-annulus factor (Nedderman 1992)
BEVERLOO_C = 0.58
BEVERLOO_K = 1.5


@dataclass(frozen=True)
class PackingBound:
    """A solid volume fraction of monodisperse spheres with its source."""

    fraction: float
    source: str


#: the loosest mechanically stable random packing (vanishing gravity in the limit)
RANDOM_LOOSE_PACKING = PackingBound(
    0.555, "Onoda & Liniger (1990), Phys. Rev. Lett. 64:2727: random loose packing 0.555"
)
#: dense random packing of vibrated spheres
RANDOM_CLOSE_PACKING = PackingBound(
    0.637, "Scott & Kilgour (1969), J. Phys. D 2:863: dense random packing 0.6366"
)


def bulk_density(solid_fraction: float, rho_p: float) -> float:
    """Bulk density rho_b = phi rho_p of a bed at solid fraction ``phi`` (interstitial gas
    neglected)."""
    if not 0.0 < solid_fraction < 1.0:
        raise ValueError(f"solid fraction must lie in (0, 1), got {solid_fraction}")
    return solid_fraction * rho_p


def _reduced(size: float, d: float, k: float) -> float:
    reduced = size - k * d
    if reduced <= 0:
        raise ValueError(
            f"orifice {size:g} m is not wider than k d = {k * d:g} m: Beverloo gives no flow"
        )
    return reduced


def beverloo(
    orifice: float, d: float, rho_b: float, c: float = BEVERLOO_C, k: float = BEVERLOO_K,
    g: float = 9.81,
) -> float:  # fmt: skip
    """Mass flow rate [kg/s] through a circular orifice of diameter ``orifice``."""
    return c * rho_b * math.sqrt(g) * _reduced(orifice, d, k) ** 2.5


def beverloo_rectangular(
    width: float, length: float, d: float, rho_b: float, c: float = BEVERLOO_C,
    k: float = BEVERLOO_K, g: float = 9.81,
) -> float:  # fmt: skip
    """Mass flow rate [kg/s] through a ``width`` x ``length`` rectangular orifice.

    Hydraulic-diameter form (module docstring): A_k = (a - kd)(b - kd), D_h,k = 2 A_k /
    ((a - kd) + (b - kd)), W = (4 C/pi) rho_b sqrt(g) A_k sqrt(D_h,k).
    """
    a, b = _reduced(width, d, k), _reduced(length, d, k)
    area = a * b
    d_h = 2.0 * area / (a + b)
    return 4.0 * c / math.pi * rho_b * math.sqrt(g) * area * math.sqrt(d_h)
