"""Case 4: soft-sphere wall contact (DPMFoam, pairCollision, wallSpringSliderDashpot).

The restitution against the target e (mapped to OpenFOAM's damping alpha) and the contact time
against Hertz; studies of the flow time step and collisionResolutionSteps.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Any

import numpy as np

from lptfoam.physics import collisions as coll
from lptfoam.verify.cases.common import AIR, GLASS, run_single
from lptfoam.verify.core import (
    Outcome,
    Row,
    Study,
    box_scene,
    clean,
    rel_err,
    set_resolution_steps,
    single_parcel_fill,
)

TOL_SOFT = 0.03
TOL_CONTACT_TIME = 0.05  # not set by the issue: lptfoam's choice (Hertz time, damping aside)

SOFT = {"density": GLASS, "diameter": 2e-3, "youngs_modulus": 5e6, "poissons_ratio": 0.35,
        "restitution": 0.9, "friction": 0.1}  # fmt: skip
V_IMPACT = 1.0


def soft_scene(dt: float | None) -> dict[str, Any]:
    d, size = SOFT["diameter"], 0.01
    model: dict[str, Any] = {
        "solver": "DPMFoam",
        "coupling": "one-way",
        "collisions": "pairCollision",
        "particles_per_parcel": 1.0,
    }
    if dt is not None:
        model["time_step"] = dt
    z0 = -0.5 * size + 0.5 * d + 2e-4
    return box_scene(
        "soft-sphere", [size] * 3, [1, 1, 1], {**AIR, "gravity": [0.0, 0.0, 0.0]}, dict(SOFT),
        single_parcel_fill(d, (0.0, 0.0, z0), velocity=(0.0, 0.0, -V_IMPACT)),
        {"end_time": 1.2e-3}, model,
    )  # fmt: skip


def soft_sphere_reference() -> dict[str, float]:
    """Target e, alpha lptfoam maps it to, OpenFOAM's damped-law e and contact time, Hertz time."""
    d, rho = SOFT["diameter"], SOFT["density"]
    e_p, nu_p = SOFT["youngs_modulus"], SOFT["poissons_ratio"]
    e_star, _ = coll.openfoam_wall_moduli(e_p, nu_p, e_p, nu_p)
    r, m = d / 2, rho * math.pi * d**3 / 6
    k_n = 4.0 / 3.0 * math.sqrt(r) * float(e_star)
    alpha = coll.openfoam_alpha_for_restitution(SOFT["restitution"], b=1.5)
    damped = coll.integrate_normal_collision(
        m, V_IMPACT, k_n, b=1.5, eta=alpha * math.sqrt(m * k_n), eta_exponent=0.25
    )
    t_h = float(coll.hertz_contact_time(m, k_n, V_IMPACT, coeff=coll.HERTZ_CONTACT_TIME_COEFF))
    return {"e": SOFT["restitution"], "alpha": alpha, "e_law": damped.restitution,
            "t_damped": damped.contact_time, "t_hertz": t_h}  # fmt: skip


def _contact(h) -> tuple[float, float]:
    """(restitution, contact time) from the per-step velocity of one parcel."""
    vz = h.velocity[:, 2]
    e = -vz[-1] / vz[0]
    dt = np.diff(np.concatenate([[0.0], h.t]))
    acc = np.abs(np.diff(vz)) / dt[1:]
    contact = acc > 0.01 * V_IMPACT / 3e-4  # far above drag, far below the contact force
    n = int(np.count_nonzero(contact))
    # the first and last contact steps are partly in free flight: on average one step in all
    t_c = (n - 1) * float(np.median(dt)) if n > 1 else float("nan")
    return float(e), t_c


def soft_sphere(work: Path, full: bool) -> Outcome:
    out = Outcome("soft-sphere")
    ref = soft_sphere_reference()
    data = soft_scene(None)
    scene, plan, h, wall, case = run_single(data, work / "default", (0, 0, _z0(data)))
    e_m, _ = _contact(h)
    pair = plan["pair"]
    out.rows.append(Row(
        "soft-sphere", "wall restitution", "-U_after / U_before [-]", ref["e"], e_m, TOL_SOFT,
        wall, setting=f"advisor: dt = {plan['time_step']:.3g} s, "
                      f"{plan.q('collision_subcycles'):.0f} sub-cycles, "
                      f"{pair['resolution_steps']} steps/contact",
        reference_source=f"target e mapped to alpha = {pair['wall_alpha']:.4g} "
                         f"(OpenFOAM's law integrated: e = {ref['e_law']:.4f})",
        note="DPMFoam pairCollision, wallSpringSliderDashpot; 2 mm glass, E = 5 MPa, 1 m/s",
    ))  # fmt: skip
    clean(case)
    # resolved contact: flow steps much shorter than the contact
    st_dt = Study("soft-sphere", "wall restitution, flow time step", "t_Hertz / dt", TOL_SOFT)
    st_steps = Study("soft-sphere", "wall restitution, collisionResolutionSteps",
                     "collisionResolutionSteps", TOL_SOFT)  # fmt: skip
    st_tc = Study("soft-sphere", "contact time, flow time step", "t_Hertz / dt", TOL_CONTACT_TIME)
    best = None
    for n_per in (25, 50, 100, 200) if full else (100,):
        dt = float(f"{ref['t_hertz'] / n_per:.3g}")
        data = soft_scene(dt)
        _, _, h, w, c = run_single(data, work / f"dt{n_per}", (0, 0, _z0(data)))
        e_i, tc_i = _contact(h)
        st_dt.add(f"dt = t_H/{n_per}", n_per, rel_err(e_i, ref["e"]), w)
        st_tc.add(f"dt = t_H/{n_per}", n_per, rel_err(tc_i, ref["t_hertz"]), w)
        best = (n_per, e_i, tc_i, w, dt)
        clean(c)
    assert best is not None
    n_per, e_i, tc_i, w, dt = best
    out.rows.append(Row(
        "soft-sphere", "wall contact time", "contact time [s]", ref["t_hertz"], tc_i,
        TOL_CONTACT_TIME, w, setting=f"dt = t_H/{n_per} = {dt:.3g} s (resolved contact)",
        reference_source="Hertz: 3.218 (m/k_N)^0.4 v^-0.2, k_N = 4/3 sqrt(R) E*",
        note=f"OpenFOAM's damped law gives {ref['t_damped']:.4g} s "
             f"({ref['t_damped'] / ref['t_hertz'] - 1:+.1%}); tolerance is lptfoam's choice",
    ))  # fmt: skip
    for steps in (6, 12, 24, 48) if full else (24,):
        data = soft_scene(None)
        _, p2, h, w, c = run_single(
            data, work / f"steps{steps}", (0, 0, _z0(data)),
            edit=functools.partial(set_resolution_steps, steps=steps))  # fmt: skip
        st_steps.add(f"{steps} steps", steps, rel_err(_contact(h)[0], ref["e"]), w,
                     default=steps == p2["pair"]["resolution_steps"])  # fmt: skip
        clean(c)
    out.studies += [st_dt, st_tc, st_steps]
    return out


def _z0(data: dict[str, Any]) -> float:
    reg = data["injection"][0]["region"]
    return 0.5 * (reg["min"][2] + reg["max"][2])
