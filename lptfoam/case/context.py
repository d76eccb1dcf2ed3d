"""Scene + Plan -> the values the templates render (and nothing else reaches a template)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from lptfoam.advisor.plan import Plan
from lptfoam.case.positions import fill_box
from lptfoam.scene import FillInjection, PatchInjection, Scene

CLOUD = "kinematicCloud"
ICO = "icoUncoupledKinematicParcelFoam"

# blockMesh hex vertex numbering: 0..3 at zmin (x0y0, x1y0, x1y1, x0y1), 4..7 the same at zmax.
FACE_VERTICES = {
    "xmin": (0, 4, 7, 3),
    "xmax": (1, 2, 6, 5),
    "ymin": (0, 1, 5, 4),
    "ymax": (3, 7, 6, 2),
    "zmin": (0, 3, 2, 1),
    "zmax": (4, 5, 6, 7),
}
MESH_PATCH_TYPE = {
    "wall": "wall",
    "inlet": "patch",
    "outlet": "patch",
    "symmetry": "symmetry",
    "empty": "empty",
}
CMU = 0.09


@dataclass
class CaseContext:
    """Everything a case needs: template variables plus the arrays written beside them."""

    variables: dict[str, Any]
    fields: list[dict[str, Any]]
    positions: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def solver(self) -> str:
        return self.variables["solver"]


def _vertices(scene: Scene) -> list[tuple[float, float, float]]:
    (x0, y0, z0), (sx, sy, sz) = scene.domain.origin, scene.domain.size
    x1, y1, z1 = x0 + sx, y0 + sy, z0 + sz
    return [
        (x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0),
        (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1),
    ]  # fmt: skip


def particle_mass(d: float, rho: float) -> float:
    return rho * math.pi * d**3 / 6.0


def _size_dict(scene: Scene) -> dict[str, Any]:
    sd = scene.particles.distribution
    return sd.model_dump()


def _turbulence(scene: Scene, solver: str) -> dict[str, Any]:
    model = scene.fluid.turbulence
    ras = model != "laminar"
    fields = []
    if ras:
        fields = ["k", "omega"] if model == "kOmegaSST" else ["k", "epsilon"]
    return {
        "ras": ras,
        "model": model,
        "fields": fields,
        "object": "turbulenceProperties"
        if solver == ICO
        else f"turbulenceProperties.{scene.fluid.name}",
    }


def _turbulence_values(scene: Scene) -> dict[str, float]:
    """Initial/inlet k, epsilon, omega from intensity and length scale (standard estimates)."""
    u_ref = max(
        [math.hypot(*scene.fluid.velocity)]
        + [math.hypot(*p.velocity) for p in scene.domain.patches if p.velocity is not None]
        + [1e-3]
    )
    k = 1.5 * (scene.fluid.turbulence_intensity * u_ref) ** 2
    length = scene.fluid.mixing_length or 0.07 * min(scene.domain.size)
    eps = CMU**0.75 * k**1.5 / length
    omega = math.sqrt(k) / (CMU**0.25 * length)
    return {"k": k, "epsilon": eps, "omega": omega}


def _fields(scene: Scene, solver: str, turb: dict[str, Any]) -> list[dict[str, Any]]:
    ph = scene.fluid.name
    ico = solver == ICO
    u_name = "U" if ico else f"U.{ph}"
    zero = (0.0, 0.0, 0.0)
    u_patches, p_patches = [], []
    tv = _turbulence_values(scene)
    turb_patches: dict[str, list[dict[str, Any]]] = {f: [] for f in turb["fields"]}
    nut_patches: list[dict[str, Any]] = []
    for p in scene.domain.patches:
        if p.kind in ("symmetry", "empty"):
            for lst in (u_patches, p_patches, nut_patches, *turb_patches.values()):
                lst.append({"name": p.name, "type": p.kind, "entries": []})
            continue
        if p.kind == "wall":
            u_patches.append({"name": p.name, "type": "noSlip", "entries": []})
            p_patches.append(
                {"name": p.name, "type": "fixedFluxPressure", "entries": [("value", 0, True)]}
            )
            wf = {"k": "kqRWallFunction", "epsilon": "epsilonWallFunction",
                  "omega": "omegaWallFunction"}  # fmt: skip
            for f, lst in turb_patches.items():
                lst.append({"name": p.name, "type": wf[f], "entries": [("value", tv[f], True)]})
            nut_patches.append(
                {"name": p.name, "type": "nutkWallFunction", "entries": [("value", 0, True)]}
            )
        elif p.kind == "inlet":
            u_patches.append(
                {"name": p.name, "type": "fixedValue", "entries": [("value", p.velocity, True)]}
            )
            p_patches.append(
                {"name": p.name, "type": "fixedFluxPressure", "entries": [("value", 0, True)]}
            )
            for f, lst in turb_patches.items():
                lst.append(
                    {"name": p.name, "type": "fixedValue", "entries": [("value", tv[f], True)]}
                )
            nut_patches.append(
                {"name": p.name, "type": "calculated", "entries": [("value", 0, True)]}
            )
        else:  # outlet
            phi = "phi" if ico else f"phi.{ph}"
            u_patches.append({
                "name": p.name, "type": "inletOutlet",
                "entries": [("phi", phi, False), ("inletValue", zero, True), ("value", zero, True)],
            })  # fmt: skip
            p_patches.append(
                {"name": p.name, "type": "fixedValue", "entries": [("value", 0, True)]}
            )
            for f, lst in turb_patches.items():
                lst.append({
                    "name": p.name, "type": "inletOutlet",
                    "entries": [("phi", phi, False), ("inletValue", tv[f], True),
                                ("value", tv[f], True)],
                })  # fmt: skip
            nut_patches.append(
                {"name": p.name, "type": "calculated", "entries": [("value", 0, True)]}
            )
    out = [{
        "cls": "volVectorField", "object": u_name, "dimensions": (0, 1, -1, 0, 0, 0, 0),
        "internal": scene.fluid.velocity, "patches": u_patches,
    }]  # fmt: skip
    if not ico:
        out.append({
            "cls": "volScalarField", "object": "p", "dimensions": (0, 2, -2, 0, 0, 0, 0),
            "internal": 0, "patches": p_patches,
        })  # fmt: skip
        dims = {"k": (0, 2, -2, 0, 0, 0, 0), "epsilon": (0, 2, -3, 0, 0, 0, 0),
                "omega": (0, 0, -1, 0, 0, 0, 0)}  # fmt: skip
        for f, lst in turb_patches.items():
            out.append({
                "cls": "volScalarField", "object": f"{f}.{ph}", "dimensions": dims[f],
                "internal": tv[f], "patches": lst,
            })  # fmt: skip
        if turb["ras"]:
            out.append({
                "cls": "volScalarField", "object": f"nut.{ph}",
                "dimensions": (0, 2, -1, 0, 0, 0, 0), "internal": 0, "patches": nut_patches,
            })  # fmt: skip
    return out


def build_context(scene: Scene, plan: Plan, n_procs: int = 1) -> CaseContext:
    """Assemble template variables from a validated scene and its plan."""
    solver = plan["solver"]
    ph = scene.fluid.name
    ico = solver == ICO
    turb = _turbulence(scene, solver)
    ppp = float(plan["particles_per_parcel"])
    size = _size_dict(scene)
    d_mean = scene.particles.mean_diameter
    m_particle = particle_mass(d_mean, scene.particles.density)

    injections: list[dict[str, Any]] = []
    positions: dict[str, np.ndarray] = {}
    for i, inj in enumerate(scene.injection):
        name = f"injection{i}"
        if isinstance(inj, FillInjection):
            n_particles = inj.volume_fraction * inj.region.volume / (math.pi * d_mean**3 / 6)
            n_parcels = max(1, round(n_particles / ppp))
            file = "kinematicCloudPositions" if i == 0 else f"kinematicCloudPositions{i}"
            positions[file] = fill_box(
                inj.region.min, inj.region.max, n_parcels, inj.arrangement, inj.seed
            )
            injections.append({
                "name": name, "type": "manualInjection", "n_particle": ppp, "soi": 0,
                "mass_total": n_parcels * ppp * m_particle, "positions_file": file,
                "U0": inj.velocity, "size": size,
            })  # fmt: skip
        elif isinstance(inj, PatchInjection):
            duration = inj.duration or max(scene.run.end_time - inj.start, 1e-12)
            pps = inj.mass_flow_rate / (m_particle * ppp)
            injections.append({
                "name": name, "type": "patchInjection", "n_particle": ppp, "soi": inj.start,
                "mass_total": inj.mass_flow_rate * duration, "patch": inj.patch,
                "duration": duration, "parcels_per_second": pps, "U0": inj.velocity,
                "size": size,
            })  # fmt: skip

    forces = [{"type": plan["drag"], "sphericity": scene.particles.sphericity}]
    u_field = "U" if ico else f"U.{ph}"
    for f in plan.get("forces", []):
        forces.append({"type": f, "U": u_field, "Cvm": 0.5})
    interp = (
        [("rho", "cell"), ("U", "cellPoint"), ("mu", "cell")]
        if ico
        else [(f"rho.{ph}", "cell"), (f"U.{ph}", "cellPoint"), (f"mu.{ph}", "cell")]
    )
    if any(f["type"] in ("pressureGradient", "virtualMass") for f in forces):
        interp.append(("DUcDt", "cellPoint"))

    patch_interaction = [
        {"name": p.name, "type": p.particle_interaction, "e": p.e, "mu": p.mu}
        for p in scene.domain.patches
        if p.kind != "empty"
    ]
    alpha_packed = float(plan.get("alpha_packed", 0.6))
    packing = {
        "type": plan.get("packing", "none"),
        "alpha_packed": alpha_packed,
        "p_solid": 10.0,
        "beta": 2.0,
        "eps": 1e-2 if plan.get("packing") == "implicit" else 1e-7,
        "apply_gravity": "gravity" not in plan.get("forces", []),
    }
    cloud = {
        "coupled": plan["coupling"] != "one-way",
        "max_co": plan.get("max_co", 0.3),
        "interpolation": interp,
        "averaging": "dual",
        "integration": plan["integration"],
        "rho0": scene.particles.density,
        "alpha_max": 0.9,
        "collisions": plan.get("collisions", "none"),
        "youngs_modulus": scene.particles.youngs_modulus,
        "poissons_ratio": scene.particles.poissons_ratio,
        "forces": forces,
        "injections": injections,
        "dispersion": plan.get("dispersion", "none"),
        "patch_interaction": patch_interaction,
        "packing": packing,
        "isotropy": {
            "type": plan.get("isotropy", "none"),
            "alpha_packed": alpha_packed,
            "e": scene.particles.restitution,
        },  # fmt: skip
        "pair": plan.get("pair", {}),
    }
    mesh = {
        "vertices": _vertices(scene),
        "cells": scene.domain.cells,
        "patches": [
            {"name": p.name, "type": MESH_PATCH_TYPE[p.kind],
             "faces": [FACE_VERTICES[f] for f in p.faces]}
            for p in scene.domain.patches
        ],
    }  # fmt: skip
    control = {
        "end_time": scene.run.end_time,
        "delta_t": plan["time_step"],
        "write_control": "runTime",
        "write_interval": scene.run.write_every,
        "write_format": scene.run.write_format,
        "write_precision": 10,
        "time_precision": 8,
    }
    split = _split(n_procs, scene.domain.cells)
    variables = {
        "scene_name": scene.name.replace(".", "_").replace("-", "_"),
        "solver": solver,
        "phase": ph,
        "cloud_name": CLOUD,
        "packing": packing["type"] if solver == "MPPICFoam" else "none",
        "turbulence": turb,
        "gravity": scene.fluid.gravity,
        "fluid": {"rho": scene.fluid.density, "nu": scene.fluid.kinematic_viscosity},
        "mesh": mesh,
        "control": control,
        "cloud": cloud,
        "decomposition": {"n": n_procs, "split": split},
    }
    return CaseContext(variables, _fields(scene, solver, turb), positions)


def _split(n: int, cells: tuple[int, int, int]) -> tuple[int, int, int]:
    """Split ``n`` subdomains along the longest cell directions (for method simple)."""
    split = [1, 1, 1]
    remaining = n
    while remaining > 1:
        for p in (2, 3, 5, 7, 11, 13):
            if remaining % p == 0:
                break
        else:
            p = remaining
        i = int(np.argmax([c / s for c, s in zip(cells, split, strict=True)]))
        split[i] *= p
        remaining //= p
    return (split[0], split[1], split[2])
