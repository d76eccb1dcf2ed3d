"""A tiny scene (2 x 2 x 4 cells) and a hand-made plan for proving one sub-model at a time."""

from __future__ import annotations

import copy
from typing import Any

from lptfoam.advisor.plan import Decision, Plan, Quantity
from lptfoam.scene import Scene, parse_scene

ICO = "icoUncoupledKinematicParcelFoam"

BASE: dict[str, Any] = {
    "name": "conformance",
    "domain": {
        "size": [0.02, 0.02, 0.04],
        "cells": [2, 2, 4],
        "patches": [
            {"name": "inlet", "faces": ["zmin"], "kind": "inlet", "velocity": [0.0, 0.0, 0.1]},
            {"name": "outlet", "faces": ["zmax"], "kind": "outlet"},
            {
                "name": "walls",
                "faces": ["xmin", "xmax", "ymin", "ymax"],
                "kind": "wall",
                "e": 0.9,
                "mu": 0.1,
            },
        ],  # fmt: skip
    },
    "fluid": {"density": 1.2, "viscosity": 1.8e-5, "velocity": [0.0, 0.0, 0.1]},
    "particles": {"density": 2500.0, "diameter": 1e-4},
    "injection": [
        {
            "kind": "fill",
            "region": {"min": [0.0, 0.0, 0.005], "max": [0.02, 0.02, 0.02]},
            "volume_fraction": 1e-3,
        }
    ],  # fmt: skip
    "run": {"end_time": 2e-4, "write_interval": 2e-4},  # two steps of 1e-4 s
    "model": {},
}


def merge(base: Any, fragment: Any) -> Any:
    """Deep-merge ``fragment`` into ``base``: dicts merge, lists replace, ``None`` deletes.

    A dict merged into a list of named tables (patches) updates the tables by name.
    """
    if isinstance(base, dict) and isinstance(fragment, dict):
        out = dict(base)
        for k, v in fragment.items():
            if v is None:
                out.pop(k, None)
            elif k in out:
                out[k] = merge(out[k], v)
            else:
                out[k] = copy.deepcopy(v)
        return out
    if isinstance(base, list) and isinstance(fragment, dict):
        return [merge(item, fragment.get(item.get("name"), {})) for item in base]
    return copy.deepcopy(fragment)


def scene_with(fragment: dict[str, Any], solver: str) -> Scene:
    data = merge(BASE, fragment)
    data.setdefault("model", {})
    data["model"] = {"solver": solver, **data["model"]}
    return parse_scene(data, "conformance")


def plan_for(scene: Scene) -> Plan:
    """What the advisor would decide, with every [model] override honoured (no physics)."""
    m = scene.model
    solver = m.solver or "DPMFoam"
    packing = m.packing or ("implicit" if solver == "MPPICFoam" else "none")
    collisions = m.collisions or "none"
    d = scene.particles.mean_diameter
    values = {
        "solver": solver,
        "coupling": "one-way" if solver == ICO else "two-way",
        "drag": m.drag or ("sphereDrag" if solver == ICO else "WenYuDrag"),
        "forces": ["gravity"] if packing != "implicit" else [],
        "packing": packing,
        "alpha_packed": m.alpha_packed or 0.6,
        "isotropy": "stochastic" if packing != "none" else "none",
        "collisions": collisions,
        "dispersion": m.dispersion or "none",
        "particles_per_parcel": 1.0 if collisions != "none" else (m.particles_per_parcel or 100.0),
        "time_step": 1e-4,
        "integration": m.integration or "Euler",
        "max_co": 0.3,
    }
    if collisions != "none":
        values["pair"] = {
            "alpha": 0.075, "b": 1.5, "mu": 0.1, "resolution_steps": 12, "wall_alpha": 0.075,
            "wall_mu": 0.1, "max_interaction_distance": 2 * d,
        }  # fmt: skip
    plan = Plan()
    for k, v in values.items():
        plan.decide(Decision(k, v, "conformance test"))
    plan.note(Quantity("reference_velocity", "U_ref", 0.1, "m/s"))
    return plan
