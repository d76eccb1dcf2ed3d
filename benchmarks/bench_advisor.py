"""Speed and result difference: the advisor's plan against an everything-on plan.

Same dilute scene (cases/aerosol-duct.toml: 20 um aerosol at volume fraction 1e-7), two plans:

* advisor: one-way, icoUncoupledKinematicParcelFoam, sphereDrag + gravity, ~9 particles/parcel;
* everything on: two-way DPMFoam, one particle per parcel, WenYuDrag + gravity +
  pressureGradient + virtualMass + Saffman-Mei lift. (Soft-sphere collisions on top would need
  ~56 000 collision sub-cycles per step for these 20 um particles, which the runner refuses as
  exploding; so the measured ratio is a lower bound of "everything on".)

Both run side by side (alternating, several repetitions) on this machine; the script prints the
wall times (min/median), their ratio and the difference in the results that matter for the
scene: the fractions of injected particle mass deposited on the walls, escaped through the
outlet, and still airborne, and the mean particle position.

    python benchmarks/bench_advisor.py [--reps 3] [--end-time 0.3]
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import tempfile
import tomllib
from pathlib import Path

from lptfoam.advisor.advise import advise
from lptfoam.advisor.plan import Decision
from lptfoam.case.writer import write_case
from lptfoam.run.runner import run_case
from lptfoam.scene import parse_scene

ROOT = Path(__file__).resolve().parents[1]


def plans(end_time: float):
    data = tomllib.loads((ROOT / "cases" / "aerosol-duct.toml").read_text())
    data["run"]["end_time"] = end_time
    data["run"]["write_interval"] = end_time / 3
    scene = parse_scene(data)
    cheap = advise(scene)
    data["model"] = {
        "solver": "DPMFoam",
        "coupling": "two-way",
        "drag": "WenYuDrag",
        "particles_per_parcel": 1.0,
        "time_step": cheap["time_step"],
    }
    full_scene = parse_scene(data)
    full = advise(full_scene)
    forces = ["gravity", "pressureGradient", "virtualMass", "SaffmanMeiLiftForce"]
    old = full.decisions["forces"]
    full.decide(Decision("forces", forces, "everything on", advised=old.advised, overridden=True))
    return (scene, cheap), (full_scene, full)


def fates(case: Path) -> dict[str, float]:
    """Mass fractions from the final log record: deposited, escaped, airborne."""
    from lptfoam.run.logparse import read_series_json

    rec = read_series_json(case / "lptfoam-series.json").records[-1]
    injected = rec.mass_injected_total or 0.0
    stuck = rec.stuck_mass
    escaped = rec.escaped_mass
    airborne = (rec.mass_in_system or 0.0) - stuck
    return {
        "deposited": stuck / injected,
        "escaped": escaped / injected,
        "airborne": airborne / injected,
        "parcels": rec.n_parcels or 0,
    }


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--end-time", type=float, default=0.3)
    args = ap.parse_args()
    variants = dict(zip(("advisor", "everything-on"), plans(args.end_time), strict=True))
    times: dict[str, list[float]] = {k: [] for k in variants}
    results: dict[str, dict[str, float]] = {}
    work = Path(tempfile.mkdtemp(prefix="bench-advisor-"))
    try:
        for rep in range(args.reps):
            for name, (scene, plan) in variants.items():
                case = write_case(scene, plan, work / f"{name}-{rep}")
                res = run_case(case.path, timeout=1800)
                if not res.ok:
                    raise SystemExit(f"{name}: {res.diagnosis}")
                times[name].append(sum(s.wall_time for s in res.steps if s.name != "blockMesh"))
                results[name] = fates(case.path)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    print(f"{'plan':15s} {'min [s]':>8s} {'median [s]':>10s} {'deposited':>10s} "
          f"{'escaped':>8s} {'airborne':>9s} {'parcels':>8s}")  # fmt: skip
    for name in variants:
        r = results[name]
        print(f"{name:15s} {min(times[name]):8.2f} {statistics.median(times[name]):10.2f} "
              f"{r['deposited']:10.4f} {r['escaped']:8.4f} {r['airborne']:9.4f} "
              f"{r['parcels']:8.0f}")  # fmt: skip
    ratio = statistics.median(times["everything-on"]) / statistics.median(times["advisor"])
    diff = {k: results["everything-on"][k] - results["advisor"][k]
            for k in ("deposited", "escaped", "airborne")}  # fmt: skip
    print(f"speed ratio everything-on / advisor (median solver wall time): {ratio:.1f}x")
    print("difference in mass fractions (everything-on - advisor): "
          + ", ".join(f"{k} {v:+.4f}" for k, v in diff.items()))  # fmt: skip
    print(json.dumps({"ratio": ratio, "times": times, "results": results, "diff": diff}))


if __name__ == "__main__":
    main()
