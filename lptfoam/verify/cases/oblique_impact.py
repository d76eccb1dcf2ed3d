"""Case 9: oblique impact of a sphere on a wall with friction (wallSpringSliderDashpot).

The bundled scene ``cases/verification/oblique-impact.toml``: twelve 2 mm glass spheres, one
per lane, hit the floor at 1 m/s and 5-85 degrees from the normal; friction 0.3, restitution 1,
no spin, no gravity, a near-vacuum carrier. Two references
(:mod:`lptfoam.physics.oblique_impact`):

* **Maw, Barber & Fawcett (1976)**, the elastic Hertz-Mindlin solution in Di Renzo & Di Maio's
  (2004) normalised form, for the tangential velocity ratio V_t2/V_t1 of the centre at the
  advisor's defaults. OpenFOAM's tangential law is not Mindlin's (no micro-slip, and a spring
  reset to zero when it slides), so this row measures how far v1912 departs from the physics.
* **v1912's own law re-derived** (``openfoam_wall_impact``), at one contact step of 10 us
  (``collisionResolutionSteps 1``): the velocities after the impact must agree to 1e-6 m/s.
  This checks that lptfoam writes what it means (moduli, friction, restitution).

Closest MFiX V&V case: DEM05 (oblique impact).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from lptfoam.foam.casedir import list_times
from lptfoam.physics import collisions as coll
from lptfoam.physics import oblique_impact as ob
from lptfoam.results.lagrangian import read_cloud
from lptfoam.verify.core import (
    Outcome,
    Row,
    Study,
    bundled_scene,
    clean,
    plan_scene,
    run,
    set_resolution_steps,
    write,
)

#: on V_t2/V_t1 against MBF, lptfoam's choice: what a faithful Hertz-Mindlin law should meet
#: (v1912's is not one: this row fails, and says by how much)
TOL_MBF = 0.05
TOL_LAW = 1e-6  # m/s, absolute: the law is re-derived from the source, so only round-off
LAW_STEP = 1e-5  # s: one contact step (the scene's start heights put the first touch mid-step)


def scene_data() -> dict[str, Any]:
    return bundled_scene("verification/oblique-impact.toml")


def incidence(data: dict[str, Any]) -> list[tuple[float, float, float]]:
    """(angle from the normal [deg], V_t1, V_n1) of each sphere, in lane order (y)."""
    out = []
    for inj in sorted(data["injection"], key=lambda i: i["region"]["min"][1]):
        v_t, v_n = inj["velocity"][0], -inj["velocity"][2]
        out.append((math.degrees(math.atan2(v_t, v_n)), v_t, v_n))
    return out


def _rebounds(data: dict[str, Any], dest: Path, steps: int | None = None):
    """Run the scene; (plan, velocities after the impacts in lane order, solver wall time)."""
    scene, plan = plan_scene(data)
    case = write(scene, plan, dest)
    if steps is not None:
        set_resolution_steps(case, steps)
    _, wall = run(case)
    last = list_times(case)[-1][1]
    c = read_cloud(case / last, fields=("positions", "U"))
    pos, u = np.asarray(c["positions"]), np.asarray(c["U"])
    if len(pos) != len(data["injection"]):
        raise ValueError(f"{case.name}: {len(pos)} parcels at the end, expected "
                         f"{len(data['injection'])}")  # fmt: skip
    u = u[np.argsort(pos[:, 1])]
    clean(case)
    return plan, u, wall


def mbf_ratios(data: dict[str, Any]) -> np.ndarray:
    """MBF's V_t2/V_t1 of the centre for each sphere of the scene."""
    p = data["particles"]
    kappa = ob.mindlin_stiffness_ratio(p["youngs_modulus"], p["poissons_ratio"])
    out = []
    for angle, v_t, v_n in incidence(data):
        psi1 = ob.normalised_angle(v_t, v_n, p["friction"], kappa)
        psi2 = ob.mbf_oblique_impact(psi1, kappa)
        out.append(ob.rebound_from_psi(angle, psi2, kappa, p["friction"]).tangential_ratio)
    return np.array(out)


def _worst(ratios: np.ndarray, ref: np.ndarray) -> int:
    return int(np.argmax(np.abs(ratios / ref - 1.0)))


def oblique_impact(work: Path, full: bool) -> Outcome:
    out = Outcome("oblique-impact")
    data = scene_data()
    inc = incidence(data)
    v_t1 = np.array([v for _, v, _ in inc])
    ref = mbf_ratios(data)
    plan, u, wall = _rebounds(data, work / "default")
    ratios = u[:, 0] / v_t1
    w = _worst(ratios, ref)
    per_angle = ", ".join(f"{a:.0f} deg {r / m - 1:+.1%}"
                          for (a, _, _), r, m in zip(inc, ratios, ref, strict=True))  # fmt: skip
    pair = plan["pair"]
    out.rows.append(Row(
        "oblique-impact", "tangential ratio vs MBF, worst of 5-85 deg", "V_t2 / V_t1 [-]",
        float(ref[w]), float(ratios[w]), TOL_MBF, wall,
        setting=f"advisor: dt = {plan['time_step']:.3g} s, {pair['resolution_steps']} "
                f"steps/contact; worst at {inc[w][0]:.0f} deg",
        reference_source="Maw, Barber & Fawcett (1976) by MDR; Di Renzo & Di Maio (2004)",
        note=f"v1912 against MBF per angle: {per_angle}; MFiX DEM05",
    ))  # fmt: skip

    p = data["particles"]
    e, nu = p["youngs_modulus"], p["poissons_ratio"]
    e_star, g_star = coll.openfoam_wall_moduli(e, nu, e, nu)
    one = {**data, "model": {**data["model"], "time_step": LAW_STEP}}
    _, u1, wall1 = _rebounds(one, work / "one-step", steps=1)
    diffs = []
    for (_, v_t, v_n), vel in zip(inc, u1, strict=True):
        law = ob.openfoam_wall_impact(p["diameter"], p["density"], float(e_star), float(g_star),
                                      p["friction"], v_t, v_n, LAW_STEP)  # fmt: skip
        diffs.append(max(abs(vel[0] - law.v_t), abs(vel[2] - law.v_n)))
    out.rows.append(Row(
        "oblique-impact", "v1912 against its re-derived wall law", "max |U - U_law| [m/s]",
        0.0, float(max(diffs)), TOL_LAW, wall1, absolute=True,
        setting="dt = 1e-5 s, collisionResolutionSteps 1 (one contact step)",
        reference_source="WallSpringSliderDashpot of v1912 re-derived "
                         "(lptfoam.physics.oblique_impact.openfoam_wall_impact)",
        note="twelve angles, 5-85 deg; checks the moduli, friction and damping lptfoam writes",
    ))  # fmt: skip

    if full:
        st = Study("oblique-impact", "tangential ratio vs MBF, collisionResolutionSteps",
                   "collisionResolutionSteps", TOL_MBF)  # fmt: skip
        for steps in (6, 12, 24, 48):
            pl, us, ws = _rebounds(data, work / f"steps{steps}", steps)
            r = us[:, 0] / v_t1
            k = _worst(r, ref)
            st.add(f"{steps} steps", steps, abs(r[k] / ref[k] - 1.0), ws,
                   default=steps == pl["pair"]["resolution_steps"])  # fmt: skip
        out.studies.append(st)
    return out
