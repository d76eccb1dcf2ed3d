"""'Model only what the scene needs', measured: the advisor's plan against an everything-on plan.

The idea of ``benchmarks/bench_advisor.py``, for one dilute and one dense bundled scene:

* dilute (cases/aerosol-duct.toml): the advisor runs one-way icoUncoupledKinematicParcelFoam
  with sphereDrag + gravity; everything on is two-way DPMFoam, one particle per parcel,
  WenYuDrag + gravity + pressure gradient + virtual mass + Saffman-Mei lift. Soft-sphere
  pairCollision would be on too, but 20 um glass (E = 1e8 Pa) needs ~56000 collision
  sub-cycles per step at this time step, which lptfoam's runner refuses (it stops above 1000):
  the measured ratio is a lower bound of the everything-on cost.
  Result: the fractions of injected mass deposited, escaped and still airborne.
* dense (cases/settling-column.toml): the advisor runs MPPICFoam with implicit packing and
  WenYuDrag (gravity inside the packing model); everything on adds gravity, pressure gradient
  and virtual mass as parcel forces and the analytical integration scheme (resolved collisions
  are out of reach there: 1.4 million particles). Result: the settled bed height.

Both plans of a scene use the same time step; the speed ratio is of solver wall times.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from lptfoam.advisor.plan import Decision
from lptfoam.scene import parse_scene
from lptfoam.verify.core import (
    Outcome,
    bundled_scene,
    clean,
    plan_scene,
    profile_front,
    read_history,
    run,
    write,
)

_TEMPLATES = Path(__file__).resolve().parents[2] / "templates" / "submodels" / "forces"


def _forces(extra: list[str]) -> list[str]:
    """Forces that have a template in this checkout (SaffmanMeiLiftForce may not)."""
    have = {p.stem for p in _TEMPLATES.glob("*.j2")} if _TEMPLATES.is_dir() else set(extra)
    return [f for f in extra if f in have]


def _everything_on(data: dict[str, Any], model: dict[str, Any], forces: list[str]):
    data = dict(data)
    data["model"] = {**data.get("model", {}), **model}
    scene = parse_scene(data)
    from lptfoam.advisor.advise import advise

    plan = advise(scene)
    old = plan.decisions["forces"]
    plan.decide(Decision("forces", forces, "everything on", advised=old.advised, overridden=True))
    return scene, plan


def _fates(h_last: Any) -> dict[str, float]:
    inj = h_last.mass_injected_total or 0.0
    stuck, esc = h_last.stuck_mass, h_last.escaped_mass
    air = (h_last.mass_in_system or 0.0) - stuck
    return {"deposited": stuck / inj, "escaped": esc / inj, "airborne": air / inj}


def dilute(work: Path, full: bool) -> dict[str, Any]:
    data = bundled_scene("aerosol-duct.toml")
    end = 0.3 if full else 0.15
    data["run"] = {**data["run"], "end_time": end, "write_interval": end / 3}
    s1, p1 = plan_scene(data)
    model = {
        "solver": "DPMFoam",
        "coupling": "two-way",
        "collisions": "none",
        "drag": "WenYuDrag",
        "particles_per_parcel": 1.0,
        "time_step": p1["time_step"],
    }
    s2, p2 = _everything_on(data, model, _forces(["gravity", "pressureGradient", "virtualMass",
                                                  "SaffmanMeiLiftForce"]))  # fmt: skip
    out: dict[str, Any] = {"scene": "aerosol-duct (dilute)", "plans": {}}
    for name, (sc, pl) in {"advisor": (s1, p1), "everything on": (s2, p2)}.items():
        case = write(sc, pl, work / name.replace(" ", "-"))
        res, wall = run(case)
        assert res.summary is not None  # a run that parsed its log
        rec = res.summary.records[-1]
        out["plans"][name] = {
            "wall_time": wall, "result": _fates(rec),
            "plan": f"{pl['solver']}, {pl['coupling']}, {pl['drag']}, "
                    f"{'+'.join(pl['forces'])}, collisions {pl['collisions']}, "
                    f"{pl['particles_per_parcel']:g} particles/parcel",
            "parcels": rec.n_parcels,
        }  # fmt: skip
        clean(case)
    a, b = out["plans"]["advisor"], out["plans"]["everything on"]
    out["speed_ratio"] = b["wall_time"] / a["wall_time"]
    out["difference"] = {k: b["result"][k] - a["result"][k] for k in a["result"]}
    out["summary"] = ", ".join(f"{k} {v:+.4f}" for k, v in out["difference"].items()) + \
        " (absolute difference of mass fractions)"  # fmt: skip
    out["end_time"] = end
    out["summary"] += "; everything on without pairCollision (see the note): a lower bound"
    return out


def dense(work: Path, full: bool) -> dict[str, Any]:
    from lptfoam.foam.casedir import list_times
    from lptfoam.results import read_cloud

    data = bundled_scene("settling-column.toml")
    s1, p1 = plan_scene(data)
    model = {"integration": "analytical", "time_step": p1["time_step"]}
    s2, p2 = _everything_on(data, model, _forces(["gravity", "pressureGradient", "virtualMass"]))
    out: dict[str, Any] = {"scene": "settling-column (dense)", "plans": {}}
    size = s1.domain.size
    assert size is not None  # a box domain
    area = size[0] * size[1]
    for name, (sc, pl) in {"advisor": (s1, p1), "everything on": (s2, p2)}.items():
        case = write(sc, pl, work / ("dense-" + name.replace(" ", "-")))
        res, wall = run(case)
        h = read_history(res)
        t_last = list_times(case)[-1][1]
        cl = read_cloud(case / t_last, fields=("positions", "d", "nParticle"))
        a_pack = pl["alpha_packed"]
        hb, _, _ = profile_front(cl, size[2], area, 0.5 * a_pack, 0.0025)
        n_p, d_p = np.asarray(cl["nParticle"]), np.asarray(cl["d"])
        v_p = float((n_p * math.pi * d_p**3 / 6).sum())
        out["plans"][name] = {
            "wall_time": wall,
            "result": {"bed_height": hb, "bed_height_expected": v_p / (area * a_pack),
                       "mass_change": float((h.mass[-1] - h.mass[0]) / h.mass[0])},
            "plan": f"{pl['solver']}, {pl['packing']} packing, {pl['drag']}, "
                    f"{'+'.join(pl['forces']) or 'gravity in packing'}, {pl['integration']}, "
                    f"{pl['particles_per_parcel']:g} particles/parcel",
        }  # fmt: skip
        clean(case)
    a, b = out["plans"]["advisor"], out["plans"]["everything on"]
    out["speed_ratio"] = b["wall_time"] / a["wall_time"]
    rel = (b["result"]["bed_height"] - a["result"]["bed_height"]) / a["result"]["bed_height"]
    out["difference"] = {"bed_height_relative": rel}
    out["summary"] = f"bed height {rel:+.2%}"
    return out


def advisor_vs_everything(work: Path, full: bool) -> Outcome:
    out = Outcome("advisor-vs-everything-on")
    for fn in (dilute, dense):
        out.comparisons.append(fn(work, full))
    out.series["compare"] = {"ratios": [c["speed_ratio"] for c in out.comparisons]}
    return out
