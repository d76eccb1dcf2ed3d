"""Case 8: two-particle head-on contact (DPMFoam, pairCollision, pairSpringSliderDashpot).

Two equal 2 mm glass spheres meet head-on in still air without gravity, at restitution 0.5 and
0.9 and relative speeds of 0.5 and 2 m/s. Measured from the written clouds (one before the
contact, one after): the restitution -(u_B - u_A) after / before, and the contact time from the
free-flight lines before and after (the centres are one diameter apart at each end of the
contact), exact for straight-line motion at any time step. The references
(:func:`lptfoam.physics.collisions.openfoam_pair_head_on`): the target restitution lptfoam maps
to OpenFOAM's damping, and the contact time of OpenFOAM's damped Hertz law integrated
(reduced mass m/2, reduced radius d/4, E* = E / (2 (1 - nu^2))). The full study varies
collisionResolutionSteps. Closest MFiX V&V case: DEM03 (particle-particle normal contact).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from lptfoam.foam.casedir import list_times
from lptfoam.physics import collisions as coll
from lptfoam.results.lagrangian import read_cloud
from lptfoam.verify.cases.common import AIR, GLASS
from lptfoam.verify.core import (
    Outcome,
    Row,
    Study,
    box_scene,
    clean,
    plan_scene,
    rel_err,
    run,
    set_resolution_steps,
    write,
)

TOL_E = 0.03  # the tolerances
TOL_CONTACT_TIME = 0.05

SPHERE = {"density": GLASS, "diameter": 2e-3, "youngs_modulus": 5e6, "poissons_ratio": 0.35,
          "friction": 0.0}  # fmt: skip
#: first touch at this time [s]: after the cloud written at 1 ms, contacts end before 2 ms
T_TOUCH = 1.5e-3
SETTINGS = ((0.5, 2.0), (0.9, 2.0), (0.5, 0.5), (0.9, 0.5))  # (restitution, relative speed)


def pair_scene(restitution: float, v_rel: float) -> dict[str, Any]:
    """Two spheres whose centres close from d + T_TOUCH v_rel apart at ``v_rel``."""
    d = SPHERE["diameter"]
    x0 = 0.5 * (d + T_TOUCH * v_rel)  # each centre's distance from the middle
    half = 0.501 * d  # a fill region of one particle: its lattice point is the region's centre

    def sphere(sign: float) -> dict[str, Any]:
        c = sign * x0
        return {"kind": "fill", "particle_count": 1, "arrangement": "lattice",
                "region": {"min": [c - half, -half, -half], "max": [c + half, half, half]},
                "velocity": [-sign * 0.5 * v_rel, 0.0, 0.0]}  # fmt: skip

    model = {"solver": "DPMFoam", "coupling": "one-way", "collisions": "pairCollision"}
    return box_scene(
        "pair-contact", [0.02, 0.01, 0.01], [8, 4, 4], {**AIR, "gravity": [0.0, 0.0, 0.0]},
        {**SPHERE, "restitution": restitution}, [sphere(-1.0), sphere(1.0)],
        {"end_time": 3e-3, "write_interval": 1e-3}, model,
    )  # fmt: skip


def measure_contact(case: Path, d: float) -> tuple[float, float]:
    """(restitution, contact time) from the clouds written at 1 ms (before) and 2 ms (after)."""
    lines = []
    for t, name in list_times(case):
        if not np.isclose(t, 1e-3) and not np.isclose(t, 2e-3):
            continue
        c = read_cloud(case / name, fields=("positions", "U"))
        pos, u = np.asarray(c["positions"]), np.asarray(c["U"])
        if len(pos) != 2:
            raise ValueError(f"{case.name} at t = {name}: {len(pos)} parcels, expected 2")
        a, b = np.argsort(pos[:, 0])
        lines.append((t, pos[b, 0] - pos[a, 0], u[b, 0] - u[a, 0]))
    if len(lines) != 2:
        raise ValueError(f"{case.name}: the clouds at 1 ms and 2 ms were not both written")
    (t1, s1, w1), (t2, s2, w2) = lines
    t_in = t1 + (d - s1) / w1  # separation s(t) = s1 + w1 (t - t1) reaches d
    t_out = t2 + (d - s2) / w2
    return -w2 / w1, t_out - t_in


def _run(e: float, v_rel: float, dest: Path, steps: int | None = None):
    scene, plan = plan_scene(pair_scene(e, v_rel))
    case = write(scene, plan, dest)
    if steps is not None:
        set_resolution_steps(case, steps)
    _, wall = run(case)
    e_m, t_m = measure_contact(case, SPHERE["diameter"])
    return plan, e_m, t_m, wall, case


def reference(e: float, v_rel: float) -> coll.ImpactReference:
    s = SPHERE
    return coll.openfoam_pair_head_on(s["diameter"], s["density"], s["youngs_modulus"],
                                      s["poissons_ratio"], v_rel, e)  # fmt: skip


def pair_contact(work: Path, full: bool) -> Outcome:
    out = Outcome("pair-contact")
    for e, v_rel in SETTINGS:
        ref = reference(e, v_rel)
        plan, e_m, t_m, wall, case = _run(e, v_rel, work / f"e{e}-v{v_rel}")
        pair = plan["pair"]
        setting = (f"advisor: dt = {plan['time_step']:.3g} s, "
                   f"{pair['resolution_steps']} steps/contact")  # fmt: skip
        label = f"e = {e}, v_rel = {v_rel} m/s"
        out.rows.append(Row(
            "pair-contact", f"pair restitution, {label}", "-(u_B - u_A) after / before [-]",
            e, e_m, TOL_E, wall, setting=setting,
            reference_source=f"target e mapped to alpha = {ref.alpha:.4g} (OpenFOAM's law "
                             f"integrated: e = {ref.restitution:.4f})",
            note="DPMFoam pairSpringSliderDashpot, 2 mm glass, E = 5 MPa; MFiX DEM03",
        ))  # fmt: skip
        out.rows.append(Row(
            "pair-contact", f"pair contact time, {label}", "contact time [s]",
            ref.contact_time, t_m, TOL_CONTACT_TIME, wall, setting=setting,
            reference_source="OpenFOAM's damped Hertz law integrated (M = m/2, R = d/4)",
            note=f"the elastic Hertz time {ref.t_hertz:.4g} s is "
                 f"{ref.t_hertz / ref.contact_time - 1:+.1%} off it",
        ))  # fmt: skip
        clean(case)
    if full:
        e, v_rel = SETTINGS[0]
        ref = reference(e, v_rel)
        st_e = Study("pair-contact", "pair restitution, collisionResolutionSteps",
                     "collisionResolutionSteps", TOL_E)  # fmt: skip
        st_t = Study("pair-contact", "pair contact time, collisionResolutionSteps",
                     "collisionResolutionSteps", TOL_CONTACT_TIME)  # fmt: skip
        for steps in (4, 12, 24, 48, 96):
            plan, e_m, t_m, wall, case = _run(e, v_rel, work / f"steps{steps}", steps)
            default = steps == plan["pair"]["resolution_steps"]
            st_e.add(f"{steps} steps", steps, rel_err(e_m, e), wall, default=default)
            st_t.add(f"{steps} steps", steps, rel_err(t_m, ref.contact_time), wall,
                     default=default)  # fmt: skip
            clean(case)
        out.studies += [st_e, st_t]
    return out
