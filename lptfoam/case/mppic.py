"""The MPPIC sub-models (MPPICFoam): packing, particle stress, limiter, damping, isotropy,
time scale and averaging."""

from __future__ import annotations

from typing import Any

from lptfoam.advisor.plan import Plan
from lptfoam.models import registry
from lptfoam.models.mppic import (
    AbsoluteLimiting,
    ImplicitPacking,
    IsotropicTimeScale,
    _Stress,
)
from lptfoam.scene import Scene
from lptfoam.scene.checks import MOMENT_STOCHASTIC


def mppic_models(scene: Scene, plan: Plan, force_names: list[str]) -> dict[str, Any]:
    """The MPPIC entries; ``force_names`` decide whether implicit packing applies gravity."""
    m = scene.model
    packing = plan.get("packing", "none")
    alpha_packed = float(plan.get("alpha_packed", 0.6))
    stress = m.particle_stress
    if stress is None:
        name = plan.get("particle_stress", "HarrisCrighton")
        params: dict[str, Any] = {}
        if name == "HarrisCrighton" and plan.get("p_solid") is not None:
            params["p_solid"] = plan["p_solid"]  # the advisor's bed-weight scaling
        stress = _Stress.create(name, **params)
    if packing == "implicit" and stress.of_type == "Lun":
        raise ValueError(
            "particle_stress Lun with implicit packing: OpenFOAM aborts (Lun::dTaudTheta is "
            "not implemented); use model.packing = 'explicit'"
        )
    extra = {"alpha_packed": alpha_packed, **stress.packing_values(packing)}
    limiter = m.correction_limiting or AbsoluteLimiting(type="absolute")
    # rhoMin floors the cell-averaged particle density, and cells without parcels take it:
    # OpenFOAM's default of 1 gives them a gravity factor 1 - rho_c/rhoMin, -999 in water
    # (the implicit alpha solve diverges in the first step) and -0.2 in air; the particles'
    # own density makes the floor exact for a one-material cloud
    implicit = ImplicitPacking(
        apply_gravity="gravity" not in force_names, rho_min=scene.particles.density
    )
    ts = m.time_scale or IsotropicTimeScale(type="isotropic")
    e = ts.e if ts.e is not None else scene.particles.restitution
    damping = m.damping or plan.get("damping", "none")
    isotropy = m.isotropy or plan.get("isotropy", "none")
    averaging = m.averaging or plan.get("averaging", "dual")
    if averaging == "moment" and isotropy == "stochastic":
        raise ValueError(MOMENT_STOCHASTIC)
    return {
        "packing": registry.get("packing", packing).template_entry(
            **(implicit.model_dump() if packing == "implicit" else {})
        ),
        "stress": stress.as_template(**extra),
        "limiter": limiter.as_template(),
        "alpha_packed": alpha_packed,
        "damping": registry.get("damping", damping).template_entry(),
        "isotropy": registry.get("isotropy", isotropy).template_entry(),
        "time_scale": ts.as_template(e=e, alpha_packed=alpha_packed),
        "averaging": registry.get("averaging", averaging).template_entry(),
    }
