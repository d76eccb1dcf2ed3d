"""Which sub-models the physics needs: the drag law, the other forces, turbulent dispersion."""

from __future__ import annotations

import math
from typing import Any

from lptfoam.advisor.plan import Decision, Plan, Quantity
from lptfoam.advisor.thresholds import (
    DEFAULT_ALPHA_PACKED,
    DENSE_MIN,
    DISPERSION_STOKES_MAX,
    LIFT_RATIO,
    LIGHT_FORCE_RATIO,
    SRC_DRW,
    SRC_KOCH_HILL,
    SRC_SAFFMAN,
    SRC_VM,
)
from lptfoam.models import registry
from lptfoam.models.base import ICO
from lptfoam.models.forces import drag_models
from lptfoam.physics import drag as drag_laws
from lptfoam.scene import Scene


def _comparable(law: drag_laws.DragLaw, re: float, alpha_c: float) -> float:
    """Drag-only factor F_D / (3 pi mu d slip), undoing OpenFOAM's 1/alpha_c convention."""
    f = float(law.drag_factor(re, alpha_c))
    return f * alpha_c if law.includes_pressure_gradient else f


def choose_drag(scene: Scene, plan: Plan, solver: str) -> None:
    """Drag law: the best-founded law for the regime, or its nearest OpenFOAM stand-in."""
    alpha = plan.q("volume_fraction")
    re = max(plan.q("particle_reynolds"), 1e-6)
    sphericity = scene.particles.sphericity
    alpha_c = 1.0 - min(alpha, 0.64)
    kw: dict[str, Any] = {}
    if sphericity < 0.99:
        drag = "nonSphereDrag"
        why = (f"non-spherical (sphericity {sphericity}): Haider-Levenspiel drag; it has no "
               "voidage correction")  # fmt: skip
        kw = {"basis": "sphericity", "basis_value": sphericity, "threshold": "< 0.99",
              "source": "Haider & Levenspiel (1989) Powder Technol. 58:63"}  # fmt: skip
    elif solver == ICO:
        dev = float(drag_laws.SphereDrag().drag_factor(re) /
                    drag_laws.SchillerNaumann().drag_factor(re)) - 1  # fmt: skip
        drag = "sphereDrag"
        why = ("one-way frozen carrier has no volume-fraction field, so no Wen-Yu; sphereDrag "
               f"deviates {dev:+.1%} from Schiller-Naumann at Re_p = {re:.3g}")  # fmt: skip
        kw = {
            "basis": "Re_p",
            "basis_value": re,
            "threshold": "single-particle law",
            "source": "OpenFOAM v1912 SphereDragForce.C; Schiller & Naumann (1933)",
        }
    elif alpha < DENSE_MIN:
        drag = "WenYuDrag"
        why = ("dilute: Schiller-Naumann with the Wen-Yu voidage correction (exactly "
               "Schiller-Naumann as alpha_p -> 0)")  # fmt: skip
        kw = {"basis": "alpha_p", "basis_value": alpha, "threshold": f"< {DENSE_MIN}",
              "source": "Wen & Yu (1966) Chem. Eng. Prog. Symp. Ser. 62:100"}  # fmt: skip
    else:
        # dense: Koch-Hill (lattice-Boltzmann fit) is the best-founded law, but v1912 lacks it;
        # choose the available dense law closest to it (RMS over the scene's initial and the
        # packed volume fraction, at the scene's particle Reynolds number).
        points = sorted({round(alpha_c, 6), round(1.0 - DEFAULT_ALPHA_PACKED, 6)}, reverse=True)
        cands = {c.of_type: c.law() for c in drag_models() if c.dense and c.law is not None}
        devs: dict[str, list[float]] = {}
        for name, law in cands.items():
            devs[name] = [_comparable(law, re, a) / _comparable(drag_laws.KochHill(), re, a) - 1
                          for a in points]  # fmt: skip
        rms = {n: math.sqrt(sum(v * v for v in d) / len(d)) for n, d in devs.items()}
        drag = min(rms, key=lambda n: rms[n])

        def show(n: str) -> str:
            return "/".join(f"{v:+.0%}" for v in devs[n])

        at = " and ".join(f"{a:.3g}" for a in points)
        others = ", ".join(f"{n} {show(n)}" for n in cands if n != drag)
        why = (
            f"dense: Koch-Hill is the reference but not in OpenFOAM v1912; {drag} is the "
            f"nearest at alpha_c = {at}, Re_p = {re:.3g} ({show(drag)}; {others})"
        )
        kw = {"basis": "RMS deviation from Koch-Hill", "basis_value": rms[drag],
              "threshold": "smallest", "source": SRC_KOCH_HILL}  # fmt: skip
    plan.choose("drag", drag, scene.model.drag, why, **kw)
    if solver not in registry.get("forces", plan["drag"]).solvers:  # the frozen carrier's
        usable = " or ".join(c.of_type for c in drag_models() if solver in c.solvers)
        raise ValueError(
            f"model.drag = {plan['drag']!r} needs a carrier volume-fraction field, "
            f"which {solver} does not have; use {usable}"
        )


def choose_forces(scene: Scene, plan: Plan) -> None:
    ratio = plan.q("density_ratio")
    light = 1.0 / ratio
    forces: list[str] = []
    in_packing = plan["packing"] == "implicit"
    if not in_packing:
        forces.append("gravity")
    reasons = ["gravity" + (" (applied inside the implicit packing model, applyGravity)"
                            if in_packing else "")]  # fmt: skip
    if light > LIGHT_FORCE_RATIO:
        forces += ["pressureGradient", "virtualMass"]
        reasons.append(f"light particles (rho_f/rho_p = {light:.3g} > {LIGHT_FORCE_RATIO}): "
                       "pressure gradient and virtual mass matter")  # fmt: skip
    else:
        reasons.append(f"rho_f/rho_p = {light:.3g} <= {LIGHT_FORCE_RATIO}: pressure gradient "
                       "and virtual mass negligible")  # fmt: skip
    user_forces = None
    if scene.model.forces is not None:
        user_forces = [f if isinstance(f, str) else f.of_type for f in scene.model.forces]
    plan.choose(
        "forces",
        forces,
        user_forces,
        "; ".join(reasons),
        basis="rho_f/rho_p",
        basis_value=light,
        threshold=f"> {LIGHT_FORCE_RATIO} adds them",
        source=SRC_VM,
    )
    if "shear_reynolds" in plan.quantities:
        lift = 0.171 * math.sqrt(plan.q("shear_reynolds"))
        plan.note(Quantity("lift_to_drag", "F_L/F_D", lift, "-",
                           "Saffman: 0.171 sqrt(Re_G)"))  # fmt: skip
        dense = plan.q("volume_fraction") >= DENSE_MIN
        if lift > LIFT_RATIO and not dense:
            forces.append("SaffmanMeiLiftForce")
            plan.decide(Decision("forces", forces, plan.decisions["forces"].reason
                                 + f"; shear lift {lift:.2g} of drag: Saffman-Mei lift",
                                 basis="F_L/F_D", basis_value=lift,
                                 threshold=f"> {LIFT_RATIO}", source=SRC_SAFFMAN,
                                 advised=list(forces)))  # fmt: skip
        else:
            why = (f"shear lift estimate {lift:.2g} of drag dropped: drag and particle stress "
                   "dominate dense flow" if dense else
                   f"shear lift {lift:.2g} of drag <= {LIFT_RATIO}: dropped")  # fmt: skip
            old = plan.decisions["forces"]
            plan.decide(Decision("forces", forces, old.reason + "; " + why, basis=old.basis,
                                 basis_value=old.basis_value, threshold=old.threshold,
                                 source=old.source, advised=old.advised))  # fmt: skip


def choose_dispersion(scene: Scene, plan: Plan, turbulent: bool) -> None:
    if not turbulent:
        plan.choose("dispersion", "none", scene.model.dispersion,
                "laminar carrier: no turbulent dispersion (OpenFOAM's models need k, epsilon)",
                source=SRC_DRW)  # fmt: skip
        return
    st_e = plan.q("eddy_stokes_number")
    if st_e < DISPERSION_STOKES_MAX:
        disp = "stochasticDispersionRAS"
        why = f"particles respond to the eddies (St_e = {st_e:.3g}): discrete random walk"
    else:
        disp = "none"
        why = f"particles too inert to follow the eddies (St_e = {st_e:.3g}): dispersion dropped"
    plan.choose(
        "dispersion",
        disp,
        scene.model.dispersion,
        why,
        basis="St_e = tau_v/tau_e",
        basis_value=st_e,
        threshold=f"< {DISPERSION_STOKES_MAX}",
        source=SRC_DRW,
    )
