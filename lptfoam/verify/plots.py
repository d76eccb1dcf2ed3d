"""The plots of the verification: error against cost of the studies, and the time series of
the cases that have one (PNG files next to docs/verification.md)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from lptfoam.verify.core import Outcome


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
