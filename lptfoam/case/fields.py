"""The initial and boundary fields in ``0/``: carrier velocity, pressure and RAS fields.

Each patch kind gets the condition the solver needs (``interstitialInletVelocity`` for the
coupled solvers' superficial inlet velocity, wall functions on RAS walls); the precursor's
single-phase fields follow the same patches.
"""

from __future__ import annotations

from typing import Any

from lptfoam.models.base import ICO
from lptfoam.scene import Scene


def _turbulence_values(scene: Scene) -> dict[str, float]:
    """Initial/inlet k, epsilon, omega of the carrier (see :meth:`Scene.carrier_turbulence`)."""
    k, eps, omega = scene.carrier_turbulence()
    return {"k": k, "epsilon": eps, "omega": omega}


def carrier_fields(scene: Scene, solver: str, turb: dict[str, Any]) -> list[dict[str, Any]]:
    """0/U (and, coupled, p and the RAS fields) of the carrier, one condition per patch."""
    ph = scene.fluid.name
    ico = solver == ICO
    u_name = "U" if ico else f"U.{ph}"
    zero = (0.0, 0.0, 0.0)
    u_patches: list[dict[str, Any]] = []
    p_patches: list[dict[str, Any]] = []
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
            if ico:
                u_patches.append({"name": p.name, "type": "fixedValue",
                                  "entries": [("value", p.velocity, True)]})  # fmt: skip
            else:
                # the scene's inlet velocity is superficial: the carrier enters at U / alpha_c,
                # as in OpenFOAM's Goldschmidt tutorial (a dense bed at the inlet would
                # otherwise let in only alpha_c U)
                u_patches.append({
                    "name": p.name, "type": "interstitialInletVelocity",
                    "entries": [("inletVelocity", p.velocity, True),
                                ("alpha", f"alpha.{ph}", False), ("value", p.velocity, True)],
                })  # fmt: skip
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
    out: list[dict[str, Any]] = [{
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


def precursor_fields(scene: Scene) -> list[dict[str, Any]]:
    """0/U and 0/p of the single-phase simpleFoam precursor (kinematic pressure)."""
    u_patches: list[dict[str, Any]] = []
    p_patches: list[dict[str, Any]] = []
    zero = (0.0, 0.0, 0.0)
    for p in scene.domain.patches:
        if p.kind in ("symmetry", "empty"):
            u_patches.append({"name": p.name, "type": p.kind, "entries": []})
            p_patches.append({"name": p.name, "type": p.kind, "entries": []})
        elif p.kind == "wall":
            u_patches.append({"name": p.name, "type": "noSlip", "entries": []})
            p_patches.append({"name": p.name, "type": "zeroGradient", "entries": []})
        elif p.kind == "inlet":
            u_patches.append(
                {"name": p.name, "type": "fixedValue", "entries": [("value", p.velocity, True)]}
            )
            p_patches.append({"name": p.name, "type": "zeroGradient", "entries": []})
        else:
            u_patches.append({
                "name": p.name, "type": "inletOutlet",
                "entries": [("phi", "phi", False), ("inletValue", zero, True),
                            ("value", zero, True)],
            })  # fmt: skip
            p_patches.append(
                {"name": p.name, "type": "fixedValue", "entries": [("value", 0, True)]}
            )
    return [
        {"cls": "volVectorField", "object": "U", "dimensions": (0, 1, -1, 0, 0, 0, 0),
         "internal": scene.fluid.velocity, "patches": u_patches},
        {"cls": "volScalarField", "object": "p", "dimensions": (0, 2, -2, 0, 0, 0, 0),
         "internal": 0, "patches": p_patches},
    ]  # fmt: skip
