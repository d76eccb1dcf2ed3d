"""Warnings for physics a kinematic cloud leaves out, where the scene's numbers say it matters.

A kinematic cloud tracks rigid, inert, smooth spheres in a continuum. The lecture's status
table lists what that leaves open; :mod:`lptfoam.physics.unmodelled` gives the deciding number
of each piece with its threshold and source. Here the advisor evaluates those a scene can
decide (a gas carrier: slip and Brownian motion; a dense fine powder in a gas: cohesion; bubbles:
deformation is warned about in :func:`lptfoam.advisor.advise`), notes the numbers in the plan
and warns where a threshold is crossed. Heat transfer, phase change and break-up need
temperatures or a surface tension, which a scene does not hold: they cannot be decided.
"""

from __future__ import annotations

from lptfoam.advisor.plan import Plan, Quantity, Warning_
from lptfoam.advisor.quantities import REFERENCE_VELOCITY_FLOOR
from lptfoam.physics import unmodelled as um
from lptfoam.physics.regime import RegimeCheck
from lptfoam.scene import Scene

__all__ = ["GAS_DENSITY_MAX", "warn_unmodelled"]

#: carrier density [kg/m3] below which the carrier is taken to be a gas (air at 1 bar: 1.2;
#: the lightest common liquids are above 600)
GAS_DENSITY_MAX = 100.0
#: volume fraction above which particles touch often enough for cohesion to act
#: (the collision-dominated limit of Elghobashi 1994)
CONTACT_ALPHA_MIN = 1e-3
#: particle diameter [m] below which a powder in a gas is cohesive, Geldart's group C. The
#: smooth-sphere Bond number is no criterion: asperities lower the real van der Waals force by
#: orders of magnitude (Castellanos 2005), so it exceeds 1 even for 0.3 mm glass beads
GELDART_C_DIAMETER = 30e-6
SRC_GELDART = (
    "Geldart (1973) Powder Technol. 7:285, group C below ~20-30 um; Castellanos (2005) "
    "Adv. Phys. 54:263 on the granular Bond number of real powders"
)


def warn_unmodelled(scene: Scene, plan: Plan) -> None:
    """Note the deciding numbers of missing physics in ``plan`` and warn where they matter."""
    f, p = scene.fluid, scene.particles
    d = p.mean_diameter
    gas = f.density < GAS_DENSITY_MAX  # a liquid: no rarefaction, no dry-powder cohesion
    if gas:
        slip = um.slip_check(d, f.viscosity, f.density)
        plan.note(Quantity("cunningham_slip", "C_c", slip.value, "-", slip.source))
        if slip.verdict == "slip":
            _warn(plan, "slip", slip, "drag without the Cunningham correction")
    brown = um.brownian_check(d, f.viscosity, f.density, _transport_velocity(plan), gas=gas)
    plan.note(Quantity("brownian_peclet", "Pe", brown.value, "-", brown.source))
    if brown.verdict == "brownian":
        _warn(plan, "brownian", brown, "no Brownian force in the cloud")
    if not gas:
        return
    if plan.q("volume_fraction") > CONTACT_ALPHA_MIN:
        bond = um.bond_check(d, p.density)
        plan.note(Quantity("granular_bond", "Bo_g", bond.value, "-", bond.source))
        if d < GELDART_C_DIAMETER:
            plan.warnings.append(
                Warning_(
                    "cohesion",
                    f"d = {d * 1e6:.3g} um is below {GELDART_C_DIAMETER * 1e6:.0f} um, "
                    f"Geldart's group C in a gas: a cohesive powder (smooth-sphere van der Waals "
                    f"Bo_g = {bond.value:.3g}); the contact model has no cohesion",
                    SRC_GELDART,
                )
            )


def _transport_velocity(plan: Plan) -> float:
    """The speed Brownian motion competes with: settling, the carrier or the injection
    (the plan's reference velocity, without its 1 um/s floor)."""
    u_ref = plan.q("reference_velocity")
    if u_ref > REFERENCE_VELOCITY_FLOOR:
        return u_ref
    return max(plan.q("flow_velocity"), plan.q("fall_velocity"))


def _warn(plan: Plan, topic: str, check: RegimeCheck, missing: str) -> None:
    limit = check.threshold[0]
    plan.warnings.append(
        Warning_(
            topic,
            f"{check.detail} ({check.quantity} threshold {limit:.3g}; {missing})",
            check.source,
        )  # fmt: skip
    )
