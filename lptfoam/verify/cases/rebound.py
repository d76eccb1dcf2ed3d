"""Case 3: rebound from a wall (localInteraction): the velocity ratios against e and 1 - mu."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from lptfoam.verify.cases.common import GLASS, run_single
from lptfoam.verify.core import (
    Outcome,
    Row,
    Study,
    box_scene,
    clean,
    rel_err,
    single_parcel_fill,
)

TOL_REBOUND = 0.01

#: a fluid so thin that drag is negligible over the run (tau_p ~ 1e5 s)
VOID = {"density": 1e-6, "viscosity": 1e-9}


def rebound_scene(e: float, mu: float, dt: float | None) -> dict[str, Any]:
    d, size = 1e-3, 0.02
    patches: list[dict[str, Any]] = [
        {"name": "floor", "faces": ["zmin"], "kind": "wall", "particles": "rebound",
         "e": e, "mu": mu},
        {"name": "walls", "faces": ["xmin", "xmax", "ymin", "ymax", "zmax"], "kind": "wall"},
    ]  # fmt: skip
    model: dict[str, Any] = {"solver": "icoUncoupledKinematicParcelFoam", "coupling": "one-way",
                             "particles_per_parcel": 1.0}  # fmt: skip
    if dt is not None:
        model["time_step"] = dt
    return box_scene(
        "rebound", [size] * 3, [1, 1, 1], {**VOID, "gravity": [0.0, 0.0, 0.0]},
        {"density": GLASS, "diameter": d},
        single_parcel_fill(d, (-0.005, 0.0, -0.005), velocity=(0.5, 0.0, -1.0)),
        {"end_time": 0.01}, model, patches=patches,
    )  # fmt: skip


def rebound(work: Path, full: bool) -> Outcome:
    """Rebound velocity ratios against e (normal) and 1 - mu (tangential)."""
    out = Outcome("rebound")
    st = Study("rebound", "rebound e = 0.9, mu = 0.1, time step", "dt [s]", TOL_REBOUND)
    for e, mu in ((0.9, 0.0), (0.9, 0.1), (0.5, 0.3)):
        if not full and (e, mu) == (0.5, 0.3):
            continue
        data = rebound_scene(e, mu, None)
        scene, plan, h, wall, case = run_single(data, work / f"e{e}-mu{mu}",
                                                 (-0.005, 0.0, -0.005))  # fmt: skip
        v0, v1 = h.velocity[0], h.velocity[-1]
        friction = "with" if mu > 0 else "without"
        out.rows.append(Row(
            "rebound", f"normal ratio e = {e:g}, mu = {mu:g}", "-U_n,after / U_n,before [-]",
            e, -v1[2] / v0[2], TOL_REBOUND, wall,
            setting=f"advisor: dt = {plan['time_step']:.3g} s",
            reference_source="e (localInteraction rebound: U_n -> -e U_n)",
            note=f"{friction} friction; icoUncoupledKinematicParcelFoam, 1 mm glass at 1.1 m/s",
        ))  # fmt: skip
        if mu > 0:
            out.rows.append(Row(
                "rebound", f"tangential ratio e = {e:g}, mu = {mu:g}", "U_t,after / U_t,before [-]",
                1 - mu, v1[0] / v0[0], TOL_REBOUND, wall,
                setting=f"advisor: dt = {plan['time_step']:.3g} s",
                reference_source="1 - mu (localInteraction rebound: U_t -> (1 - mu) U_t)",
                note="v1912 LocalInteraction.C: U -= (1 + e) U_n n; U -= mu U_t",
            ))  # fmt: skip
        if (e, mu) == (0.9, 0.1):
            st.add(f"dt = {plan['time_step']:.3g} s", plan["time_step"],
                   max(rel_err(-v1[2] / v0[2], e), rel_err(v1[0] / v0[0], 1 - mu)), wall,
                   default=True)  # fmt: skip
            for dt in (2e-3, 1e-4) if full else (2e-3,):
                data = rebound_scene(e, mu, dt)
                _, _, h2, w2, c2 = run_single(data, work / f"dt{dt}", (-0.005, 0.0, -0.005))
                a, b = h2.velocity[0], h2.velocity[-1]
                st.add(
                    f"dt = {dt:g} s",
                    dt,
                    max(rel_err(-b[2] / a[2], e), rel_err(b[0] / a[0], 1 - mu)),
                    w2,
                )
                clean(c2)
        clean(case)
    out.studies.append(st)
    return out
