"""Case 6: the bubbling fluidized bed: pressure drop against the bed weight, U_mf against Wen-Yu."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from lptfoam.foam.dictionary import set_control
from lptfoam.physics import drag as dl
from lptfoam.verify.cases.common import G
from lptfoam.verify.core import (
    Outcome,
    Row,
    Study,
    bundled_scene,
    clean,
    plan_scene,
    read_history,
    rel_err,
    run,
    write,
)

TOL_DP = 0.05
TOL_UMF = 0.25  # not set by the issue: the Wen-Yu correlation itself scatters by +-34 %


def _bed_pressure(case: Path, t_min: float, rho_f: float, height: float) -> tuple[float, list]:
    """Time-averaged bed pressure drop: rho_f (p_inlet - p_outlet) - rho_f g H [Pa]."""
    from foamlib import FoamFieldFile

    from lptfoam.foam.casedir import list_times

    series = []
    for t, name in list_times(case):
        if t < t_min or t <= 0:
            continue
        p = FoamFieldFile(case / name / "p")
        val = p.boundary_field["bottom"]["value"]
        p_in = float(np.mean(val))
        series.append((t, rho_f * p_in - rho_f * G * height))
    return float(np.mean([s[1] for s in series])), series


#: the bubbling bed's pressure drop swings with a ~0.4 s period: average over ~4 periods
FB_END = 2.0
FB_AVG = 0.4


def _fb_scene(u: float | None = None, end: float | None = None) -> dict[str, Any]:
    data = bundled_scene("archetypes/fluidized-bed.toml")
    if u is not None:
        patches = [dict(p) for p in data["domain"]["patches"]]
        for p in patches:
            if p["name"] == "bottom":
                p["velocity"] = [0.0, 0.0, u]
        data["domain"] = {**data["domain"], "patches": patches}
    if end is not None:
        data["run"] = {**data["run"], "end_time": end, "write_interval": 0.1}
    return data


def superficial_inlet(case: Path, patch: str, phase: str = "air") -> None:
    """Make the inlet velocity superficial: interstitialInletVelocity, U = U_in / alpha_c.

    lptfoam writes an inlet as fixedValue U.<phase>, which MPPICFoam takes as the interstitial
    velocity, so a dense bed at the inlet lets in only alpha_c U_in (superficial); the
    Goldschmidt tutorial uses interstitialInletVelocity for that reason.
    """
    from foamlib import FoamFieldFile

    f = FoamFieldFile(case / "0" / f"U.{phase}")
    u_in = np.asarray(f.boundary_field[patch]["value"], dtype=float)
    f.boundary_field[patch] = {"type": "interstitialInletVelocity", "inletVelocity": u_in,
                               "alpha": f"alpha.{phase}", "value": u_in}  # fmt: skip


def _run_bed(data: dict[str, Any], dest: Path, write_every: float, t_avg: float):
    scene, plan = plan_scene(data)
    case = write(scene, plan, dest)
    superficial_inlet(case, "bottom", scene.fluid.name)
    set_control(case, writeInterval=write_every, writeFormat="ascii")
    res, wall = run(case)
    h = read_history(res)
    assert scene.domain.size is not None  # a box domain
    dp, series = _bed_pressure(case, t_avg, scene.fluid.density, scene.domain.size[2])
    # bed weight per area from the mass in the system over the same window
    mask = h.t >= t_avg
    m = float(np.mean(h.mass[mask]))
    p = scene.particles
    area = scene.domain.size[0] * scene.domain.size[1]
    w = m * G * (1 - scene.fluid.density / p.density) / area
    return scene, plan, dp, w, wall, series, case


def fluidized_bed(work: Path, full: bool) -> Outcome:
    out = Outcome("fluidized-bed")
    data = _fb_scene(None, FB_END)
    scene, plan, dp, w, wall, series, case = _run_bed(data, work / "default", 0.02, FB_AVG)
    out.rows.append(Row(
        "fluidized-bed", "time-averaged pressure drop", "pressure drop [Pa]", w, dp, TOL_DP, wall,
        setting=f"advisor: {plan['solver']} {plan['packing']} packing, {plan['drag']}, "
                f"dt = {plan['time_step']:.3g} s, 1.875 m/s",
        reference_source="bed weight / area, (1 - rho_f/rho_p) m g / A (m from the log)",
        note=f"cases/archetypes/fluidized-bed.toml (Goldschmidt set-up) run to {FB_END:g} s, "
        f"averaged over {FB_AVG:g}-{FB_END:g} s (the pressure drop swings +-20 % at ~2.5 Hz)",
    ))  # fmt: skip
    out.series["bed_pressure"] = {
        "x": [s[0] for s in series],
        "y": {"rho_f (p_in - p_out) - rho_f g H": [s[1] for s in series]},
        "lines": {"bed weight / area": [w, 0.0]},
        "xlabel": "t [s]", "ylabel": "pressure drop [Pa]",
    }  # fmt: skip
    clean(case)
    # U_mf: fixed-bed pressure drop below U_mf, fitted with a U + b U^2, meets the bed weight
    p, f = scene.particles, scene.fluid
    u_wy = float(dl.wen_yu_minimum_fluidization_velocity(p.mean_diameter, p.density, f.density,
                                                         f.viscosity, g=G))  # fmt: skip
    us, dps, walls = [], [], 0.0
    for frac in (0.25, 0.5, 0.75):
        u = round(frac * u_wy, 4)
        _, _, dp_u, w_u, w2, _, c2 = _run_bed(_fb_scene(u, 0.3), work / f"u{u}", 0.02, 0.15)
        us.append(u)
        dps.append(dp_u / w_u)  # normalised by the bed weight
        walls += w2
        clean(c2)
    a_mat = np.column_stack([us, np.square(us)])
    (a, b), *_ = np.linalg.lstsq(a_mat, np.array(dps), rcond=None)
    u_mf = (-a + math.sqrt(a * a + 4 * b)) / (2 * b) if b > 0 else 1.0 / a
    out.rows.append(Row(
        "fluidized-bed", "minimum fluidization velocity", "U_mf [m/s]", u_wy, u_mf, TOL_UMF, walls,
        setting=f"advisor: {plan['drag']}; fixed beds at U = {', '.join(f'{u:g}' for u in us)} m/s",
        reference_source="Wen & Yu (1966): Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7",
        note="U where the fixed-bed fit a U + b U^2 reaches the bed weight; tolerance is "
             "lptfoam's choice (the correlation scatters +-34 %)",
    ))  # fmt: skip
    out.series["umf"] = {"x": us, "y": {"fixed-bed dp / (W/A)": dps}, "fit": [a, b],
                         "u_mf": u_mf, "u_wy": u_wy,
                         "xlabel": "U [m/s]", "ylabel": "dp / (W/A) [-]"}  # fmt: skip
    st = Study("fluidized-bed", "pressure drop, time step", "dt [s]", TOL_DP)
    st.add(f"{plan['time_step']:.3g}", plan["time_step"], rel_err(dp, w), wall, default=True)
    if full:
        for fct in (2.0,):
            d2 = _fb_scene(None, FB_END)
            d2["model"] = {"time_step": plan["time_step"] * fct}
            _, p2, dp2, w2, wt2, _, c2 = _run_bed(d2, work / f"dt{fct}", 0.02, FB_AVG)
            st.add(f"{p2['time_step']:.3g}", p2["time_step"], rel_err(dp2, w2), wt2)
            clean(c2)
    out.studies.append(st)
    return out
