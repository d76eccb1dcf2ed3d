"""The verification table (terminal and Markdown), the plots and docs/verification.md."""

from __future__ import annotations

import json
import math
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from lptfoam.verify.core import Outcome, Row, Study

HEADER = ("case", "check", "reference", "measured", "error", "tolerance", "wall [s]", "result")


def _num(x: float) -> str:
    if x == 0:
        return "0"
    if not math.isfinite(x):
        return str(x)
    return f"{x:.4g}" if 1e-3 <= abs(x) < 1e5 else f"{x:.3e}"


def _pct(x: float, absolute: bool) -> str:
    return _num(x) if absolute else f"{100 * x:.3g} %"


def row_cells(r: Row) -> tuple[str, ...]:
    return (r.case, r.name, _num(r.reference), _num(r.measured), _pct(r.error, r.absolute),
            _pct(r.tolerance, r.absolute), f"{r.wall_time:.1f}",
            "pass" if r.passed else "FAIL")  # fmt: skip


def all_rows(outcomes: list[Outcome]) -> list[Row]:
    return [r for o in outcomes for r in o.rows]


def print_table(outcomes: list[Outcome], console: Any = None) -> None:
    from rich.console import Console
    from rich.table import Table

    console = console or Console()
    t = Table(title="lptfoam verify", show_lines=False)
    for h in HEADER:
        t.add_column(h, justify="right" if h not in ("case", "check") else "left")
    for r in all_rows(outcomes):
        cells = list(row_cells(r))
        cells[-1] = "[green]pass[/]" if r.passed else "[bold red]FAIL[/]"
        t.add_row(*cells)
    console.print(t)
    for o in outcomes:
        if o.error:
            console.print(f"[bold red]{o.case}: crashed: {o.error}[/]")
        for c in o.comparisons:
            a, b = c["plans"]["advisor"], c["plans"]["everything on"]
            console.print(
                f"{c['scene']}: advisor {a['wall_time']:.1f} s, everything on "
                f"{b['wall_time']:.1f} s, speed ratio {c['speed_ratio']:.1f}x; {c['summary']}"
            )
    for o in outcomes:
        for s in o.studies:
            ch = s.cheapest
            console.print(f"study {s.name}: cheapest within {100 * s.tolerance:g} %: "
                          + (f"{ch.label} ({ch.cost:.1f} s)" if ch else "none"))  # fmt: skip


def markdown_table(rows: list[Row]) -> str:
    lines = ["| " + " | ".join(HEADER) + " | setting | reference from |",
             "|" + "---|" * (len(HEADER) + 2)]  # fmt: skip
    for r in rows:
        cells = list(row_cells(r))
        cells[-1] = "pass" if r.passed else "**FAIL**"
        lines.append("| " + " | ".join(cells + [r.setting, r.reference_source]) + " |")
    return "\n".join(lines)


def studies_table(studies: list[Study]) -> str:
    lines = ["| study | parameter | settings: error (cost) | cheapest within tolerance |",
             "|---|---|---|---|"]  # fmt: skip
    for s in studies:
        pts = "; ".join(f"{p.label}{' (default)' if p.default else ''}: {100 * p.error:.3g} % "
                        f"({p.cost:.1f} s)" for p in s.points)  # fmt: skip
        ch = s.cheapest
        lines.append(f"| {s.name} | {s.parameter} | {pts} | "
                     + (f"{ch.label} ({ch.cost:.1f} s)" if ch else "**none**") + " |")  # fmt: skip
    return "\n".join(lines)


def comparison_table(comparisons: list[dict[str, Any]]) -> str:
    lines = ["| scene | plan | solver wall time [s] | speed ratio | result | difference |",
             "|---|---|---|---|---|---|"]  # fmt: skip
    for c in comparisons:
        for name, p in c["plans"].items():
            res = ", ".join(f"{k} {_num(v)}" for k, v in p["result"].items())
            first = name == "advisor"
            ratio = "" if first else f"{c['speed_ratio']:.1f}x"
            scene = c["scene"] if first else ""
            diff = "" if first else c["summary"]
            lines.append(f"| {scene} | {name}: {p['plan']} | {p['wall_time']:.1f} | {ratio} | "
                         f"{res} | {diff} |")  # fmt: skip
    return "\n".join(lines)


# ----------------------------------------------------------------------------------------------
# plots


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_studies(outcomes: list[Outcome], path: Path) -> Path | None:
    studies = [s for o in outcomes for s in o.studies if len(s.points) > 1]
    if not studies:
        return None
    plt = _plt()
    from matplotlib.ticker import NullFormatter

    n = len(studies)
    cols = 3
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(10, 2.6 * rows), squeeze=False)
    for ax, s in zip(axes.flat, studies, strict=False):
        cost = np.array([p.cost for p in s.points])
        err = np.array([max(p.error, 1e-9) for p in s.points])
        ax.loglog(cost, err, "o-", ms=4)
        for p, c, e in zip(s.points, cost, err, strict=True):
            ax.annotate(p.label.replace("dt = ", ""), (c, e), fontsize=6,
                        xytext=(2, 2), textcoords="offset points")  # fmt: skip
            if p.default:
                ax.plot([c], [e], "s", mfc="none", mec="r", ms=8)
        ax.axhline(s.tolerance, color="k", ls="--", lw=0.8)
        ax.set_title(s.name, fontsize=7)
        ax.set_xlabel("solver wall time [s]", fontsize=7)
        ax.set_ylabel("relative error", fontsize=7)
        ax.tick_params(labelsize=6)
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.yaxis.set_minor_formatter(NullFormatter())
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    fig.suptitle("error against cost (dashed: tolerance, red square: advisor default)", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def plot_series(outcomes: list[Outcome], folder: Path) -> list[Path]:
    plt = _plt()
    out = []
    series = {k: v for o in outcomes for k, v in o.series.items()}
    if "stokes_history" in series:
        s = series["stokes_history"]
        fig, ax = plt.subplots(figsize=(4.5, 3))
        x = np.array(s["reference"]["x"])
        ax.plot(x, -np.expm1(-x), "k-", lw=1, label="1 - exp(-t/tau_p)")
        for name, y in s["y"].items():
            ax.plot(s["x"], y, "o", ms=3, label=name)
        ax.set_xlabel(s["xlabel"])
        ax.set_ylabel(s["ylabel"])
        ax.legend(fontsize=7)
        out.append(_save(fig, folder / "stokes_history.png", plt))
    if "settling_front" in series:
        s = series["settling_front"]
        fig, ax = plt.subplots(figsize=(4.5, 3))
        ax.plot(s["x"], s["y"]["front (OpenFOAM)"], "o", ms=3, label="suspension top, OpenFOAM")
        t = np.array(s["x"])
        for name, (_z0, slope) in s["lines"].items():
            z_fit = np.interp(0.15, t, s["y"]["front (OpenFOAM)"])
            ax.plot(t, z_fit + slope * (t - 0.15), "--", lw=1, label=f"{name} ({-slope:.3g} m/s)")
        ax.set_xlabel(s["xlabel"])
        ax.set_ylabel(s["ylabel"])
        ax.legend(fontsize=7)
        out.append(_save(fig, folder / "settling_front.png", plt))
    if "bed_pressure" in series:
        s = series["bed_pressure"]
        fig, ax = plt.subplots(figsize=(4.5, 3))
        for name, y in s["y"].items():
            ax.plot(s["x"], y, "-", lw=1, label=name)
        ax.axhline(s["lines"]["bed weight / area"][0], color="k", ls="--", label="W / A")
        ax.set_xlabel(s["xlabel"])
        ax.set_ylabel(s["ylabel"])
        ax.legend(fontsize=7)
        out.append(_save(fig, folder / "bed_pressure.png", plt))
    if "umf" in series:
        s = series["umf"]
        fig, ax = plt.subplots(figsize=(4.5, 3))
        a, b = s["fit"]
        u = np.linspace(0, max(s["u_wy"], s["u_mf"]) * 1.2, 100)
        ax.plot(s["x"], s["y"]["fixed-bed dp / (W/A)"], "o", label="fixed bed, OpenFOAM")
        ax.plot(u, a * u + b * u * u, "-", lw=1, label="fit a U + b U^2")
        ax.axhline(1.0, color="k", ls="--", lw=0.8)
        ax.axvline(s["u_wy"], color="g", ls=":", label=f"Wen-Yu U_mf {s['u_wy']:.3g} m/s")
        ax.axvline(s["u_mf"], color="r", ls=":", label=f"measured U_mf {s['u_mf']:.3g} m/s")
        ax.set_ylim(0, 1.5)
        ax.set_xlabel(s["xlabel"])
        ax.set_ylabel(s["ylabel"])
        ax.legend(fontsize=6)
        out.append(_save(fig, folder / "umf.png", plt))
    if "dispersion" in series:
        s = series["dispersion"]
        fig, ax = plt.subplots(figsize=(4.5, 3))
        ax.plot(s["x"], s["y"]["OpenFOAM (advisor default)"], "o", ms=3, label="OpenFOAM DRW")
        ax.plot(s["ref"]["x"], s["ref"]["y"], "-", lw=1, label="lptfoam numpy DRW")
        t = np.array(s["ref"]["x"])
        te = s["taylor"]["t_e"]
        ax.plot(t, np.maximum(s["taylor"]["slope"] * (t - te), 0), "k--", lw=1,
                label="Taylor long-time slope")  # fmt: skip
        ax.set_xlabel(s["xlabel"])
        ax.set_ylabel(s["ylabel"])
        ax.legend(fontsize=7)
        out.append(_save(fig, folder / "dispersion.png", plt))
    return out


def _save(fig: Any, path: Path, plt: Any) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------------------------
# docs/verification.md


def write_results(outcomes: list[Outcome], out: Path, meta: dict[str, Any]) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    path = out / "verification.json"
    path.write_text(json.dumps({"meta": meta, "outcomes": [o.to_dict() for o in outcomes]},
                               indent=1, default=float))  # fmt: skip
    return path


def write_markdown(outcomes: list[Outcome], out: Path, meta: dict[str, Any]) -> Path:
    """``out/verification.md`` with the table and plots under ``out/verification/``."""
    figs = out / "verification"
    figs.mkdir(parents=True, exist_ok=True)
    pics = [p for p in [plot_studies(outcomes, figs / "error_vs_cost.png")] if p]
    pics += plot_series(outcomes, figs)
    rows = all_rows(outcomes)
    studies = [s for o in outcomes for s in o.studies]
    comps = [c for o in outcomes for c in o.comparisons]
    failed = [r for r in rows if not r.passed]
    crashed = [o for o in outcomes if o.error]
    lines = [
        "# Verification",
        "",
        "Generated by `lptfoam verify` (`lptfoam/verify/`) from a real run of OpenFOAM "
        "v" + str(meta.get("openfoam", "1912")).lstrip("v") + "; do not edit by hand.",
        "",
        f"Run: {meta.get('mode', 'full')} set, {meta.get('date', '')}, "
        f"{meta.get('machine', '')}, {meta.get('jobs', 1)} job(s), total wall time "
        f"{meta.get('wall_time', 0.0) / 60:.1f} min. Every check's first setting is the "
        "advisor's default for its scene; `wall` is the solver wall time of that run.",
        *([f"{meta['note']}", ""] if meta.get("note") else [""]),
        f"**{len(rows) - len(failed)} of {len(rows)} checks pass.**",
        "",
        "## Table",
        "",
        markdown_table(rows),
        "",
    ]
    if failed or crashed:
        lines += ["## Not passing", ""]
        for r in failed:
            why = next((v for k, v in EXPLAIN.items() if r.name.startswith(k)), r.note)
            lines.append(f"* {r.case} / {r.name}: error {_pct(r.error, r.absolute)} against "
                         f"{_pct(r.tolerance, r.absolute)}. {why}")  # fmt: skip
        for o in crashed:
            lines.append(f"* {o.case}: crashed: {o.error}")
        lines.append("")
    notes = [f"* {r.case} / {r.name}: {r.note}" for r in rows if r.note]
    if notes:
        lines += ["## Notes per check", "", *notes, ""]
    if comps:
        lines += ["## Advisor against everything on", "",
                  "\"Model only what the scene needs\", measured: the advisor's plan against an "
                  "everything-on plan on the same scene and time step.", "",
                  comparison_table(comps), ""]  # fmt: skip
    if studies:
        lines += ["## Convergence studies", "",
                  "Error against a numerical setting and against cost; the cheapest setting "
                  "within tolerance is listed last.", "", studies_table(studies), ""]  # fmt: skip
    if pics:
        lines += ["## Plots", ""]
        for p in pics:
            lines.append(f"![{p.stem}](verification/{p.name})")
            lines.append("")
    lines += ["## How the cases are built", "", METHODS, ""]
    path = out / "verification.md"
    path.write_text("\n".join(lines))
    return path


#: why a check is known not to pass (shown under "Not passing" when it fails)
EXPLAIN = {
    "settling-front speed": (
        "MPPICFoam's settling front in the 1 x 1 x N column falls far below the closure's "
        "hindered velocity of 0.83 m/s, and scatters between runs of one set-up (the "
        "stochastic isotropy model draws new random numbers each run): 0.21, 0.50 and 0.42 "
        "m/s for the default (1916 particles per parcel) in three runs, 0.41-0.59 m/s at 479 "
        "and 120 particles per parcel. The last of those runs has pSolid scaled with the bed "
        "(40 Pa, the advisor's rule since), the others the tutorial's 10 Pa: inside the "
        "scatter. Found and fixed on the way: the implicit packing model gives cells without "
        "parcels the density floor rhoMin in its gravity term "
        "deltaT (g & Sf) (1 - rho_c/rho); with the tutorials' rhoMin = 1 that factor is -0.2 "
        "in air and -999 in water (the first alpha solve raised SIGFPE); lptfoam now writes "
        "the particles' density. Its effect on this front is inside the scatter (0.35 m/s "
        "before, one run). What the parcels show: the bulk falls uniformly at 0.6 m/s at "
        "t = 0.1 s (still accelerating), then breaks into slabs (alpha_p 0.1-0.5 cell to "
        "cell), slows to 0.2-0.4 m/s by 0.3 s, and parcels at the top are thrown upward: "
        "concentration waves. A uniform suspension of heavy particles in a gas is unstable "
        "(Jackson 1963; Anderson & Jackson 1968), a one-cell-wide column can only hold that "
        "instability as horizontal slabs, and Richardson-Zaki correlates liquid systems. The "
        "same column in water (1 mm beads, rho_p/rho_c = 2.5, one hand run with dt = 2 ms) "
        "shows no such collapse, but its front fitted over 0.6-2.4 s is 16 % above "
        "Richardson-Zaki and 32 % above WenYuDrag's hindered velocity. Neither the isotropy "
        "model nor the averaging changes the gas front beyond the scatter (0.46, 0.47 m/s "
        "without them), and explicit packing over-packs the bed. Next: a 3-D column wide "
        "enough for the instability to take its real form, averaged over several seeds. "
        "Against Richardson-Zaki even a perfect run would sit at the edge: the closure itself "
        "implies a hindered velocity about 10 % below R-Z at Re_t = 78."
    ),
}

METHODS = """\
* **Single parcel.** A fill injection sized to hold one particle (one particle per parcel),
  then `constant/kinematicCloudPositions` overwritten with the exact start point (foamlib).
  Velocities come from the solver log: lptfoam's log parser gives the mass per step, the
  momentum *vector* is read from the same `Linear momentum = (...)` lines (v = p / m).
* **Settling.** sphereDrag runs on icoUncoupledKinematicParcelFoam with a frozen, zero carrier;
  WenYuDrag on DPMFoam with coupling off in one large cell (the particle's own alpha_p is
  given in the note). Gravity includes buoyancy, (1 - rho_c/rho_p) g, in OpenFOAM and in the
  reference force balance (`lptfoam.physics.drag.terminal_velocity`). One-cell DPMFoam cases
  use PCG for p (GAMG cannot coarsen one cell).
* **Age of an injected parcel.** OpenFOAM v1912 moves a parcel injected at SOI = 0 in the
  injection step and again in the first time step: at the log's Time = t its age is t + dt
  (measured: the analytical scheme then matches 1 - exp(-t/tau_p) to 1e-4).
* **Rebound.** No gravity and a fluid of density 1e-6 kg/m3 (drag negligible); v1912
  `LocalInteraction.C` applies U_n -> -e U_n and U_t -> (1 - mu) U_t.
* **Soft sphere.** DPMFoam, pairCollision, wallSpringSliderDashpot; one 2 mm glass particle
  (E = 5 MPa) thrown at 1 m/s at a wall, no gravity. e from the velocities before and after;
  the contact time from the steps whose acceleration departs from free flight, with flow
  steps of t_Hertz/100 (the advisor's default sub-cycles inside one flow step).
* **Columns.** The bundled settling column for the bed height and the mass; a 0.9 m column
  filled to 0.8 m (same particles, same advisor rules) for the settling front, whose top
  (alpha_p = alpha_0/2 over 2 cm slabs) is followed at 0.01 s intervals.
* **Fluidized bed.** The archetype scene, with the inlet made superficial
  (`interstitialInletVelocity`, as in the Goldschmidt tutorial): lptfoam writes inlets as
  fixedValue, which MPPICFoam takes as the interstitial velocity, so a dense bed at the inlet
  lets in only alpha_c U (the unedited archetype at 1.875 m/s stays a fixed bed with about a
  third of the bed weight as pressure drop). The pressure drop is rho_f (p_inlet - p_outlet)
  - rho_f g H from the written fields (p is kinematic and includes the fluid's weight); the
  bed weight uses the mass in the system from the log. U_mf: fixed beds at 1/4, 1/2, 3/4 of
  the Wen-Yu value, fitted with a U + b U^2 and met with the bed weight.
* **Dispersion.** DPMFoam one-way in a uniform 1 m/s stream with symmetry sides, kEpsilon with
  `turbulence off` so that k and epsilon keep their uniform values (checked after the run):
  homogeneous stationary turbulence. 3000 parcels released at one point; the per-component
  variance of their positions against time. Taylor's long-time limit for the OpenFOAM walk:
  per component u'^2 = 2k/9 (|u'| = sqrt(2k/3) |zeta| in a random direction) and a fixed
  eddy lifetime k/eps for tracers (tau_p << k/eps), i.e. a triangular autocorrelation,
  T_L = k/(2 eps).
* **Everything on.** The idea of `benchmarks/bench_advisor.py`, with the same time step in
  both plans."""


def meta_info(mode: str, jobs: int, wall: float) -> dict[str, Any]:
    info = {"mode": mode, "jobs": jobs, "wall_time": wall,
            "date": time.strftime("%Y-%m-%d"),
            "machine": f"{platform.machine()}, {_cpus()} cores"}  # fmt: skip
    try:
        from lptfoam.run.openfoam import find_openfoam

        of = find_openfoam()
        info["openfoam"] = "v" + str(getattr(of, "version", "1912")).lstrip("v")
    except Exception:  # pragma: no cover - informational only
        info["openfoam"] = "v1912"
    return info


def _cpus() -> int:
    import os

    return os.cpu_count() or 1


def load_results(path: Path) -> tuple[list[Outcome], dict[str, Any]]:
    """Outcomes and meta back from a ``verification.json`` written by :func:`write_results`."""
    from lptfoam.verify.core import StudyPoint

    data = json.loads(Path(path).read_text())
    outcomes = []
    for o in data["outcomes"]:
        rows = [Row(**{k: v for k, v in r.items() if k not in ("error", "passed")})
                for r in o["rows"]]  # fmt: skip
        studies = []
        for s in o["studies"]:
            st = Study(s["case"], s["name"], s["parameter"], s["tolerance"], log_x=s["log_x"])
            st.points = [StudyPoint(**p) for p in s["points"]]
            studies.append(st)
        outcomes.append(Outcome(o["case"], rows, studies, o["series"], o["comparisons"],
                                o["wall_time"], o["error"]))  # fmt: skip
    return outcomes, data["meta"]


def main(argv: list[str] | None = None) -> None:
    """``python -m lptfoam.verify.report RESULTS.json OUT_DIR``: rewrite the Markdown and plots."""
    import sys

    args = sys.argv[1:] if argv is None else argv
    outcomes, meta = load_results(Path(args[0]))
    print(write_markdown(outcomes, Path(args[1]), meta))


if __name__ == "__main__":
    main()
