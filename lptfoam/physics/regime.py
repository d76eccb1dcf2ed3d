"""Flow-regime classification for particle-laden flows, as structured, sourced checks.

Each function returns a :class:`RegimeCheck` (frozen): the quantity, its value, the
threshold(s) it was compared with, the verdict and the source, so an advisor can turn it
into a finding without re-deriving anything.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "CROWE",
    "ELGHOBASHI",
    "FLUENT_DPM",
    "LECTURE",
    "ONE_WAY_MASS_LOADING",
    "RegimeCheck",
    "collision_dominated",
    "collision_time",
    "collision_time_ratio",
    "coupling_regime",
    "elghobashi_map",
    "mass_loading_coupling",
    "packing_limit",
    "tracking_approach",
    "turbulence_modulation",
]

ELGHOBASHI = (
    "Elghobashi (1994) Appl. Sci. Res. 52:309-329, coupling map as commonly reproduced "
    "(anchors 3.8)"
)
FLUENT_DPM = (
    "Ansys Fluent user guide: DPM valid for dispersed volume fraction below ~10-12 % (anchors 3.8)"
)
LECTURE = "LPT lecture 4: particle-particle interactions matter above ~1 % volume fraction"
CROWE = (
    "Crowe, Schwarzkopf, Sommerfeld & Tsuji, Multiphase Flows with Droplets and Particles "
    "(2nd ed. 2011), dilute vs dense: tau_p / tau_c < 1 dilute (not checked against the text here)"
)
ONE_WAY_MASS_LOADING = (
    "textbook rule (fxsolver formula 1091, anchors 3.8): one-way needs mass loading < 1e-3 "
    "and volume fraction < 1e-2"
)

#: Elghobashi volume-fraction limits.
ONE_WAY_MAX = 1.0e-6
TWO_WAY_MAX = 1.0e-3
#: tau_p / tau_e separating enhanced dissipation from enhanced production (two-way band).
TURBULENCE_RATIO = 1.0e-2


@dataclass(frozen=True)
class RegimeCheck:
    """One classification: ``verdict`` from comparing ``value`` with ``threshold``."""

    quantity: str  #: symbol of the compared quantity, e.g. "alpha_p"
    value: float
    threshold: tuple[float, ...]  #: the limit(s) compared against
    verdict: str  #: short machine-friendly outcome, e.g. "two-way"
    source: str
    detail: str = ""  #: one human sentence


def _check_fraction(phi_p: float) -> float:
    phi = float(phi_p)
    if not 0.0 <= phi < 1.0:
        raise ValueError(f"particle volume fraction must lie in [0, 1), got {phi_p}")
    return phi


def coupling_regime(phi_p: float) -> RegimeCheck:
    """Elghobashi: one-way for phi_p <= 1e-6, two-way up to 1e-3, four-way above."""
    phi = _check_fraction(phi_p)
    if phi <= ONE_WAY_MAX:
        verdict, why = "one-way", "particles too sparse to affect the carrier"
    elif phi <= TWO_WAY_MAX:
        verdict, why = "two-way", "particles modify the carrier but rarely meet each other"
    else:
        verdict, why = "four-way", "dense suspension: particle-particle interaction matters"
    return RegimeCheck("alpha_p", phi, (ONE_WAY_MAX, TWO_WAY_MAX), verdict, ELGHOBASHI, why)


def turbulence_modulation(phi_p: float, tau_p: float, tau_e: float) -> RegimeCheck:
    """Elghobashi's two-way band: tau_p/tau_e < 1e-2 enhances dissipation, > 1e-2 production.

    ``tau_e`` is the large-eddy turnover time (k/epsilon).  Outside the two-way band the
    verdict is "not-applicable" (one-way: negligible; four-way: collisions dominate).
    """
    phi = _check_fraction(phi_p)
    ratio = float(tau_p) / float(tau_e)
    if not ONE_WAY_MAX < phi <= TWO_WAY_MAX:
        verdict, why = "not-applicable", "turbulence modulation is read only in the two-way band"
    elif ratio < TURBULENCE_RATIO:
        verdict, why = "enhances-dissipation", "small, fast particles add dissipation"
    else:
        verdict, why = "enhances-production", "large, slow particles enhance production"
    return RegimeCheck("tau_p/tau_e", ratio, (TURBULENCE_RATIO,), verdict, ELGHOBASHI, why)


def elghobashi_map(
    phi_p: float, tau_p: float | None = None, tau_e: float | None = None
) -> tuple[RegimeCheck, ...]:
    """Coupling regime plus, when both times are given, the turbulence-modulation check."""
    checks = [coupling_regime(phi_p)]
    if tau_p is not None and tau_e is not None:
        checks.append(turbulence_modulation(phi_p, tau_p, tau_e))
    return tuple(checks)


def mass_loading_coupling(phi_m: float, threshold: float = 1.0e-3) -> RegimeCheck:
    """Momentum coupling by mass: mass loading above ~1e-3 rules out one-way coupling.

    Elghobashi's map is in volume fraction only; heavy particles in a gas reach a large
    mass loading at a tiny volume fraction.
    """
    val = float(phi_m)
    verdict = "two-way" if val > threshold else "one-way"
    why = (
        "the dispersed mass is large enough to change the carrier momentum"
        if val > threshold
        else "the dispersed mass is negligible for the carrier momentum"
    )
    return RegimeCheck("Phi_m", val, (threshold,), verdict, ONE_WAY_MASS_LOADING, why)


def tracking_approach(phi_p: float, threshold: float = 0.1) -> RegimeCheck:
    """Dilute parcel tracking (DPM: DPMFoam / kinematic cloud) vs dense MPPIC packing.

    Fluent's DPM validity phi_p < ~0.1 (10-12 %); above it the volume of the particles and
    their packing must be represented (OpenFOAM: MPPICFoam with a packing model).
    """
    phi = _check_fraction(phi_p)
    if phi < threshold:
        verdict, why = "DPM", "dilute: point-particle parcel tracking is valid"
    else:
        verdict, why = "MPPIC", "dense: particle volume and packing stress must be modelled"
    return RegimeCheck("alpha_p", phi, (threshold,), verdict, FLUENT_DPM, why)


def collision_time(phi_p: float, d: float, v_rel: float) -> float:
    """Mean time between collisions tau_c = 1/f_c, f_c = n pi d^2 v_rel = 6 phi_p v_rel / d.

    Simple kinetic estimate (number density n = phi_p/(pi d^3/6), cross-section pi d^2),
    no radial-distribution enhancement; ``v_rel`` a typical relative (fluctuating) speed.
    """
    phi, vr = float(phi_p), abs(float(v_rel))
    if phi <= 0.0 or vr == 0.0:
        return float("inf")
    return float(d) / (6.0 * phi * vr)


def collision_time_ratio(tau_p: float, phi_p: float, d: float, v_rel: float) -> RegimeCheck:
    """Crowe et al.: tau_p/tau_c < 1 dilute (drag-controlled), > 1 collision-dominated."""
    tau_c = collision_time(phi_p, d, v_rel)
    ratio = float(tau_p) / tau_c
    if ratio > 1.0:
        verdict, why = "collision-dominated", "particles collide before they relax to the flow"
    else:
        verdict, why = "drag-dominated", "particles relax to the flow between collisions"
    return RegimeCheck("tau_p/tau_c", ratio, (1.0,), verdict, CROWE, why)


def collision_dominated(phi_p: float, threshold: float = 0.01) -> RegimeCheck:
    """Lecture criterion: particle-particle interactions matter above ~1 % volume fraction.

    Verdict "collisions" (model particle-particle interaction, four-way) or "no-collisions".
    Use :func:`collision_time_ratio` for the time-scale criterion as well.
    """
    phi = _check_fraction(phi_p)
    if phi > threshold:
        verdict, why = "collisions", "local volume fraction above 1 %: interactions matter"
    else:
        verdict, why = "no-collisions", "volume fraction below 1 %: interactions rare"
    return RegimeCheck("alpha_p", phi, (threshold,), verdict, LECTURE, why)


def packing_limit(phi_p: float, alpha_packed: float = 0.65) -> RegimeCheck:
    """Flag a volume fraction at or above the packing limit (0.6-0.65 in the MPPIC tutorials)."""
    phi = float(phi_p)
    over = phi >= alpha_packed
    return RegimeCheck(
        "alpha_p",
        phi,
        (alpha_packed,),
        "over-packed" if over else "below-packing",
        "OpenFOAM MPPICFoam tutorials: alphaPacked 0.6 (column), 0.65 (Goldschmidt)",
        "volume fraction reaches the packing limit" if over else "below the packing limit",
    )
