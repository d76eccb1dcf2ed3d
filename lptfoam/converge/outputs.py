"""What a study writes: ``converge.json`` (every number), ``tuned.toml`` (the user's scene with
the chosen setting), ``converge.html`` (self-contained: tables and error-against-cost plots).
"""

from __future__ import annotations

import datetime as _dt
import html
import tomllib
from pathlib import Path
from typing import Any

from lptfoam.converge.ladders import Design
from lptfoam.converge.tomlout import dumps
from lptfoam.foam.atomic import write_json_atomic, write_text_atomic

__all__ = ["tuned_scene", "write_html", "write_json", "write_outputs", "write_tuned"]


def write_outputs(study: Any, result: dict[str, Any], **inputs: Any) -> Path:
    """converge.json, converge.html and (with a confirmed choice) tuned.toml into the study's
    folder; a tuned.toml of an earlier study is removed when no choice holds now. Returns
    the path of tuned.toml (which may not exist)."""
    out = Path(study.out)
    everything = {
        "scene": str(study.scene_path),
        "metrics": study.metrics,
        "archetype": study.archetype,
        **inputs,
        "design": study.design.to_dict(),
    }
    tuned = out / "tuned.toml"
    if result["chosen"] is not None:
        write_tuned(tuned, study.scene_text, study.scene_path, study.design, result)
    else:
        tuned.unlink(missing_ok=True)
    write_json(out / "converge.json", everything, result)
    write_html(out / "converge.html", f"Convergence study: {study.scene.name}", everything, result)
    return tuned


def write_json(path: Path, inputs: dict[str, Any], result: dict[str, Any]) -> None:
    write_json_atomic(path, {"inputs": inputs, **result})


# ------------------------------------------------------------------------------ tuned.toml


def _fmt(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, list):
        return "x".join(str(x) for x in v)
    return "" if v is None else str(v)


def tuned_scene(
    scene_text: str, scene_path: Path, design: Design, result: dict[str, Any]
) -> tuple[dict[str, Any], dict[tuple[str, str], str]]:
    """The user's scene with the chosen setting's [model]/[run]/[domain] values, and why."""
    data = tomllib.loads(scene_text)
    chosen = result["chosen"]
    default = result["default"]
    ratio = (
        chosen["cost"] / default["cost"]
        if default is not None and default.get("cost") and chosen.get("cost")
        else None
    )
    check = next(c for c in result["confirmations"] if c["confirmed"])
    why_total = (
        "; ".join(
            f"{m}: total error {e['total']:.3g} <= {result['metrics'][m]['tolerance_absolute']:.3g}"
            for m, e in check["metrics"].items()
        )
        + f"; confirmed by {len(check['runs'])} run(s) of it"
    )
    comments: dict[tuple[str, str], str] = {}
    for lad in design.ladders:
        table, key = lad.override
        value = chosen["setting"][lad.name]
        data.setdefault(table, {})[key] = value
        base = lad.levels[lad.base].value
        comments[(table, key)] = (
            f"converge: {lad.label} {_fmt(value)} (the plan's {_fmt(base)}); the cheapest "
            f"setting within the tolerance for every metric ({why_total})"
            + (f"; modelled cost {ratio:.2g} x the plan's" if ratio is not None else "")
            + ("; [model] time_step wins over [run] time_step" if key == "time_step" else "")
        )
    for path, value in design.pinned.items():
        table, key = path.split(".", 1)
        if key not in data.setdefault(table, {}):
            data[table][key] = value
            comments[(table, key)] = (
                f"converge: pinned to the plan's {key.replace('_', ' ')} (the ladders were "
                "measured with it)"
            )
    mesh = (data.get("domain") or {}).get("mesh")
    if isinstance(mesh, str) and not Path(mesh).expanduser().is_absolute():
        data["domain"]["mesh"] = str((scene_path.parent / mesh).resolve())
        comments[("domain", "mesh")] = "converge: the scene's mesh, as an absolute path"
    return data, comments


def write_tuned(
    path: Path, scene_text: str, scene_path: Path, design: Design, result: dict
) -> None:
    data, comments = tuned_scene(scene_text, scene_path, design, result)
    header = (
        f"lptfoam converge: {scene_path} with the cheapest setting whose estimated total error\n"
        "(discretisation bands and seed scatter, root sum of squares) is within the tolerance\n"
        "for every metric. The values changed are marked 'converge:'; everything else is the\n"
        "scene as given (its comments are not kept). Numbers: converge.json, converge.html."
    )
    write_text_atomic(path, dumps(data, comments, header=header))


# ---------------------------------------------------------------------------- converge.html


def _figure(result: dict[str, Any], m: str) -> str | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from lptfoam.sweep.figures import draw_pareto_front, png_base64

    cands = result["candidates"]
    pts = [
        (c["cost"], c["errors"][m]["total"], i)
        for i, c in enumerate(cands)
        if c["cost"] is not None and c["errors"][m]["total"] is not None
    ]
    if not pts:
        return None
    floor = min((e for _, e, _ in pts if e > 0), default=1e-12) / 3
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.scatter(
        [p[0] for p in pts],
        [max(p[1], floor) for p in pts],
        s=30,
        color="C0",
        label="settings (modelled cost)",
        zorder=3,
    )
    front = [cands[i] for i in result["metrics"][m]["front"]]
    draw_pareto_front(ax, [c["cost"] for c in front],
                      [max(c["errors"][m]["total"], floor) for c in front])  # fmt: skip
    tol = result["metrics"][m]["tolerance_absolute"]
    if tol is not None:
        ax.axhline(tol, color="C3", lw=1, label=f"tolerance {tol:.3g}")
    for c, style, label in (
        (result["default"], "s", "the plan's setting"),
        (result["chosen"], "*", "chosen"),
    ):
        if c is not None and c["cost"] is not None and c["errors"][m]["total"] is not None:
            ax.scatter(
                [c["cost"]],
                [max(c["errors"][m]["total"], floor)],
                marker=style,
                s=220 if style == "*" else 80,
                facecolor="none",
                edgecolor="C3" if style == "*" else "k",
                lw=1.5,
                label=label,
                zorder=4,
            )
    from matplotlib.ticker import NullFormatter

    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel(f"cost: {result['cost_name'].replace('_', ' ')} [s]")
    ax.set_ylabel(f"estimated total error of {m}")
    ax.set_title(m)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    return png_base64(fig)


def _e(v: Any) -> str:
    return html.escape(_fmt(v))


def _metric_section(m: str, d: dict[str, Any], result: dict[str, Any]) -> list[str]:
    s = d["seeds"]
    h = [f"<h2>{html.escape(m)}</h2>"]
    tol = d["tolerance_absolute"]
    h.append(
        f"<p>Reference value {_e(d['reference_value'])}; tolerance {_e(d['tolerance'])} "
        f"({d['tolerance_kind']}) = {_e(tol)} absolute.</p>"
    )
    interval = s["interval"]
    h.append(
        f"<p>Seeds: n = {s['n']}, mean {_e(s['mean'])}, standard error "
        f"{_e(s['standard_error'])}, Student-t 95 % interval of the mean "
        + (f"[{_e(interval[0])}, {_e(interval[1])}]" if interval else "none")
        + f"; one run's band {_e(s['single_run_half_width'])}. {html.escape(s['note'])}</p>"
    )
    for lad in d["ladders"]:
        est = lad["estimate"]
        h.append(f"<h3>{html.escape(lad['ladder'])}: {html.escape(est['kind'])}</h3>")
        h.append(f"<p>{html.escape(est['note'])}</p>")
        h.append(
            "<table><tr><th>setting</th><th>run</th><th>status</th><th>value</th>"
            "<th>error estimate (band)</th><th>cost [s]</th></tr>"
        )
        for r in lad["levels"]:
            cls = " class='bad'" if r["status"] != "ok" else (" class='base'" if r["base"] else "")
            msg = f" ({html.escape(r['message'][:200])})" if r["message"] else ""
            h.append(
                f"<tr{cls}><td>{_e(r['setting'])}{' (plan)' if r['base'] else ''}</td>"
                f"<td>{html.escape(r['run'])}</td><td>{html.escape(r['status'])}{msg}</td>"
                f"<td>{_e(r['value'])}</td><td>{_e(r['band'])}</td><td>{_e(r['cost'])}</td></tr>"
            )
        h.append("</table>")
    fig = _figure(result, m)
    if fig:
        h.append(
            f"<img alt='error against cost of {html.escape(m)}' src='data:image/png;base64,{fig}'>"
        )
    return h


def write_html(path: Path, title: str, inputs: dict[str, Any], result: dict[str, Any]) -> None:
    ch = result["chosen"]
    h = [
        "<!doctype html><html><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title><style>body{{font-family:sans-serif;max-width:"
        "60em;margin:auto}table{border-collapse:collapse}td,th{border:1px solid #bbb;"
        "padding:2px 6px}tr.bad{background:#fdd}tr.base{background:#eef}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
        f"<p>Generated {_dt.datetime.now():%Y-%m-%d %H:%M}. Scene {html.escape(inputs['scene'])};"
        f" metrics {html.escape(', '.join(inputs['metrics']))} ({html.escape(inputs['archetype'])}"
        f"); cost = {html.escape(result['cost_name'])}. Method: docs/converge.md.</p>",
    ]
    if ch is not None:
        h.append(
            f"<p><b>Chosen setting</b>: {_e(ch['setting'])}, modelled cost "
            f"{_e(ch['cost'])} s (written to tuned.toml).</p>"
        )
    else:
        h.append("<p><b>No setting within the tolerance</b>: no tuned.toml.</p>")
    if result["confirmations"]:
        h.append(
            "<h2>Confirmation runs</h2><p>The candidates tried, cheapest first, each with "
            "its own seeds: their measured scatter replaces the modelled seed band and "
            "their distance from the one-at-a-time prediction is added (interaction).</p>"
            "<table><tr><th>setting</th><th>runs</th><th>metric</th><th>mean</th>"
            "<th>predicted</th><th>total error</th><th>verdict</th></tr>"
        )
        for c in result["confirmations"]:
            for m, d in c["metrics"].items():
                verdict = "confirmed" if c["confirmed"] else ("within" if d["within"] else "out")
                h.append(
                    f"<tr><td>{_e(c['setting'])}</td><td>{html.escape(', '.join(c['runs']))}"
                    f"</td><td>{html.escape(m)}</td><td>{_e(d['mean'])}</td>"
                    f"<td>{_e(d['predicted'])}</td><td>{_e(d['total'])}</td>"
                    f"<td>{verdict}</td></tr>"
                )
        h.append("</table>")
    if result["failed"]:
        h.append("<h2>Failed runs (left out of every fit)</h2><ul>")
        h += [
            f"<li>{html.escape(f['run'])} ({html.escape(f['case_id'])}): "
            f"{html.escape(f['status'])} {html.escape(f['kind'])}: "
            f"{html.escape(f['message'][:300])}</li>"
            for f in result["failed"]
        ]
        h.append("</ul>")
    h.append(
        "<h2>Notes</h2><ul>"
        + "".join(f"<li>{html.escape(n)}</li>" for n in result["notes"])
        + "</ul>"
    )
    for m, d in result["metrics"].items():
        h += _metric_section(m, d, result)
    h.append("</body></html>")
    write_text_atomic(path, "\n".join(h))
