"""Speed against error: each case's error against the reference, the Pareto front, the cheapest
setting within a tolerance; the CSV export and the HTML report of a sweep.
"""

from __future__ import annotations

import csv
import datetime as _dt
import html
import io
import math
from pathlib import Path
from typing import Any

from lptfoam.sweep import expr as E
from lptfoam.sweep.cases import short

BASE_COLUMNS = ("index", "case_id", "status", "kind")
TAIL_COLUMNS = (
    "reference",
    "error",
    "cost",
    "pareto",
    "wall_time",
    "solver_time",
    "cpu_time",
    "n_procs",
    "attempts",
    "case_path",
    "message",
)


def _num(v: Any) -> float | None:
    if isinstance(v, bool) or not isinstance(v, int | float):
        return None
    return float(v) if math.isfinite(v) else None


def cost_of(row: dict[str, Any], cost: str) -> float | None:
    if cost == "core_time":
        w = _num(row.get("wall_time"))
        return None if w is None else w * int(row.get("n_procs") or 1)
    return _num(row.get(cost))


def select_reference_case(rows: list[dict[str, Any]], selector: dict[str, Any]) -> dict[str, Any]:
    """The row a ``{param: "min" | "max" | value}`` selector picks (ValueError unless one)."""
    cand = [
        r
        for r in rows
        if all(v in ("min", "max") or r["params"].get(k) == v for k, v in selector.items())
    ]
    for k, v in selector.items():
        if v in ("min", "max") and cand:
            vals = [r["params"].get(k) for r in cand if _num(r["params"].get(k)) is not None]
            if not vals:
                raise ValueError(f"reference.case: {k} has no numeric values to take the {v} of")
            best = min(vals) if v == "min" else max(vals)
            cand = [r for r in cand if r["params"].get(k) == best]
    if len(cand) != 1:
        shown = ", ".join(r["case_id"] for r in cand[:5]) or "none"
        raise ValueError(
            f"reference.case {selector} selects {len(cand)} case(s) ({shown}); "
            "it must select exactly one"
        )
    return cand[0]


def analyse(
    spec: dict[str, Any], rows: list[dict[str, Any]], tolerance: float | None = None
) -> dict[str, Any]:
    """Add ``reference``/``error``/``cost``/``pareto`` to each row; find front and cheapest."""
    ref = spec.get("reference")
    out: dict[str, Any] = {
        "rows": rows,
        "reference": ref,
        "front": [],
        "cheapest": None,
        "notes": [],
        "reference_case": None,
    }
    for r in rows:
        r.update(reference=None, error=None, cost=None, pareto=False)
    if not ref:
        return out
    metric, cost = ref["metric"], ref.get("cost") or "wall_time"
    tol = tolerance if tolerance is not None else ref.get("tolerance")
    out["tolerance"], out["cost_name"] = tol, cost
    ref_value: float | None = None
    if ref.get("value") is not None:
        ref_value = float(ref["value"])
    elif ref.get("case"):
        try:
            rc = select_reference_case(rows, ref["case"])
        except ValueError as exc:
            out["notes"].append(str(exc))
            return out
        out["reference_case"] = rc["case_id"]
        ref_value = _num((rc.get("metrics") or {}).get(metric))
        if rc["status"] != "ok" or ref_value is None:
            out["notes"].append(
                f"the reference case {rc['case_id']} is {rc['status']} "
                f"without {metric}: no errors can be computed"
            )
            return out
    for r in rows:
        r["cost"] = cost_of(r, cost) if r["status"] == "ok" else None
        if r["status"] != "ok":
            continue
        value = _num((r.get("metrics") or {}).get(metric))
        rv = ref_value
        if ref.get("expr"):
            try:
                rv = _num(
                    E.evaluate(
                        ref["expr"],
                        {**r["params"], **(r.get("metrics") or {}), "q": r.get("quantities") or {}},
                    )
                )
            except E.ExprError as exc:
                out["notes"].append(f"{r['case_id']}: reference.expr: {exc}")
                rv = None
        r["reference"] = rv
        if value is None or rv is None:
            continue
        if ref.get("error", "relative") == "relative":
            r["error"] = abs(value - rv) / abs(rv) if rv != 0 else abs(value - rv)
        else:
            r["error"] = abs(value - rv)
    scored = [r for r in rows if r["error"] is not None and r["cost"] is not None]
    scored.sort(key=lambda r: (r["cost"], r["error"]))
    best = math.inf
    for r in scored:
        if r["error"] < best:
            r["pareto"] = True
            best = r["error"]
            out["front"].append(r)
    if tol is not None:
        ok = [r for r in scored if r["error"] <= tol and r["case_id"] != out["reference_case"]]
        out["cheapest"] = min(ok, key=lambda r: r["cost"]) if ok else None
        if not ok:
            out["notes"].append(
                f"no case{' besides the reference' if out['reference_case'] else ''}"
                f" reaches the tolerance {tol:g}"
            )
    return out


def columns(spec: dict[str, Any], rows: list[dict[str, Any]]) -> tuple[list[str], list[str]]:
    params = list(spec.get("axes", {})) + list(spec.get("derived", {}))
    for r in rows:
        params += [k for k in r["params"] if k not in params]
    metrics = list(spec.get("metrics", {}))
    return params, metrics


def write_csv(spec: dict[str, Any], rows: list[dict[str, Any]], out: Path | io.StringIO) -> None:
    params, metrics = columns(spec, rows)
    header = [*BASE_COLUMNS, *params, *metrics, *TAIL_COLUMNS]

    def cell(v: Any) -> Any:
        if isinstance(v, str):
            return " ".join(v.split())  # one line per case, whatever the message holds
        if isinstance(v, list | dict):
            import json

            return json.dumps(v)
        return "" if v is None else v

    def emit(f: Any) -> None:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            m = r.get("metrics") or {}
            w.writerow(
                [
                    cell(r.get("idx")),
                    r["case_id"],
                    r["status"],
                    cell(r.get("kind")),
                    *[cell(r["params"].get(p)) for p in params],
                    *[cell(m.get(k)) for k in metrics],
                    *[cell(r.get(k)) for k in TAIL_COLUMNS],
                ]
            )

    if isinstance(out, io.StringIO):
        emit(out)
    else:
        with open(out, "w", newline="") as f:
            emit(f)


# ----------------------------------------------------------------------------- report


def _png(fig: Any) -> str:
    import base64

    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=90, bbox_inches="tight")
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def _label(r: dict[str, Any], axes: list[str]) -> str:
    return ", ".join(f"{a}={short(r['params'].get(a))}" for a in axes)


def _speed_error_figure(spec: dict[str, Any], a: dict[str, Any]) -> str | None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in a["rows"] if r["error"] is not None and r["cost"] is not None]
    if not rows:
        return None
    axes = list(spec.get("axes", {}))
    group_axis = next(
        (ax for ax in axes if any(isinstance(r["params"].get(ax), str) for r in rows)), None
    )
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    floor = min((r["error"] for r in rows if r["error"] > 0), default=1e-12) / 3
    groups: dict[str, list[dict[str, Any]]] = {}
    for r in rows:
        key = str(r["params"].get(group_axis)) if group_axis else "cases"
        groups.setdefault(key, []).append(r)
    for i, (key, rs) in enumerate(sorted(groups.items())):
        ax.scatter(
            [r["cost"] for r in rs],
            [max(r["error"], floor) for r in rs],
            s=36,
            color=f"C{i}",
            label=f"{group_axis} = {key}" if group_axis else key,
            zorder=3,
        )
    front = a["front"]
    if front:
        ax.step(
            [r["cost"] for r in front],
            [max(r["error"], floor) for r in front],
            where="post",
            color="k",
            lw=1,
            ls="--",
            label="Pareto front",
            zorder=2,
        )
    tol = a.get("tolerance")
    if tol is not None:
        ax.axhline(tol, color="C3", lw=1, label=f"tolerance {tol:g}")
    ch = a.get("cheapest")
    if ch is not None:
        ax.scatter(
            [ch["cost"]],
            [max(ch["error"], floor)],
            marker="*",
            s=260,
            facecolor="none",
            edgecolor="C3",
            lw=1.5,
            label="cheapest within tolerance",
            zorder=4,
        )
    rc = next((r for r in rows if r["case_id"] == a.get("reference_case")), None)
    if rc is not None:
        ax.scatter([rc["cost"]], [max(rc["error"], floor)], marker="s", s=70, facecolor="none",
                   edgecolor="k", label="reference case (error 0)", zorder=4)  # fmt: skip
    from matplotlib.ticker import NullFormatter

    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.xaxis.set_minor_formatter(NullFormatter())
    ref = spec["reference"]
    ax.set_xlabel(f"cost: {a.get('cost_name', 'wall_time').replace('_', ' ')} [s]")
    ax.set_ylabel(f"{ref.get('error', 'relative')} error of {ref['metric']}")
    ax.set_title("Error against cost")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    return _png(fig)


def _metric_figures(spec: dict[str, Any], rows: list[dict[str, Any]]) -> list[str]:
    """Without a reference: each metric against the first numeric axis."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [r for r in rows if r["status"] == "ok"]
    axes = list(spec.get("axes", {}))
    x_axis = next(
        (ax for ax in axes if all(_num(r["params"].get(ax)) is not None for r in ok)), None
    )
    if x_axis is None or not ok:
        return []
    others = [ax for ax in axes if ax != x_axis]
    figs = []
    for name in list(spec.get("metrics", {}))[:6]:
        pts = [(r["params"][x_axis], _num((r.get("metrics") or {}).get(name)), r) for r in ok]
        pts = [p for p in pts if p[1] is not None]
        if not pts:
            continue
        fig, ax = plt.subplots(figsize=(5.2, 3.4))
        groups: dict[str, list[Any]] = {}
        for x, y, r in pts:
            groups.setdefault(_label(r, others) or name, []).append((x, y))
        for key, g in sorted(groups.items()):
            g.sort()
            ax.plot([p[0] for p in g], [p[1] for p in g], "o-", label=key)
        xs = [p[0] for p in pts]
        if min(xs) > 0 and max(xs) / min(xs) > 20:
            ax.set_xscale("log")
        ax.set_xlabel(spec["axes"][x_axis].get("label") or x_axis)
        ax.set_ylabel(spec["metrics"][name].get("label") or name)
        if len(groups) > 1 and len(groups) <= 8:
            ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
        figs.append(_png(fig))
    return figs


def _fmt(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.4g}"
    return html.escape(short(v))


def render_report(spec: dict[str, Any], a: dict[str, Any], counts: dict[str, int]) -> str:
    rows = a["rows"]
    params, metrics = columns(spec, rows)
    has_ref = bool(spec.get("reference"))
    figs = []
    if has_ref:
        f = _speed_error_figure(spec, a)
        if f:
            figs.append(f)
    figs += _metric_figures(spec, rows)
    order = sorted(rows, key=lambda r: (r["cost"] is None, r["cost"] or 0, r.get("idx") or 0))
    h: list[str] = []
    esc = html.escape
    h.append(f"<h1>Sweep {esc(spec['name'])}</h1>")
    if spec.get("description"):
        h.append(f"<p>{esc(spec['description'])}</p>")
    h.append("<p>" + ", ".join(f"{k}: <b>{v}</b>" for k, v in counts.items() if v) + "</p>")
    if has_ref:
        ref = spec["reference"]
        src = (
            f"value {ref['value']:g}"
            if ref.get("value") is not None
            else f"formula {ref['expr']}"
            if ref.get("expr")
            else f"the case {a.get('reference_case')} ({ref.get('case')})"
        )
        h.append(
            f"<h2>Speed against error</h2><p>Reference for <b>{esc(ref['metric'])}</b>: "
            f"{esc(src)}{' - ' + esc(ref['label']) if ref.get('label') else ''}. "
            f"Error: {esc(ref.get('error', 'relative'))}; cost: "
            f"{esc(a.get('cost_name', 'wall_time'))}.</p>"
        )
        ch = a.get("cheapest")
        tol = a.get("tolerance")
        axes = list(spec.get("axes", {})) or params
        if ch is not None:
            h.append(
                f"<p class='best'>Cheapest setting within the tolerance {tol:g}: "
                f"<b>{esc(_label(ch, axes))}</b> (error {ch['error']:.3g}, cost "
                f"{ch['cost']:.3g} s, case {esc(ch['case_id'])}).</p>"
            )
        for n in a.get("notes", []):
            h.append(f"<p class='note'>{esc(n)}</p>")
        if a["front"]:
            h.append(
                "<p>Pareto front (no case is both cheaper and more accurate): "
                + "; ".join(
                    f"{esc(_label(r, axes))} ({r['cost']:.3g} s, {r['error']:.3g})"
                    for r in a["front"]
                )
                + "</p>"
            )
    for f in figs:
        h.append(f"<img alt='figure' src='data:image/png;base64,{f}'>")
    h.append(
        "<h2>Cases</h2><table><tr><th>#</th>"
        + "".join(f"<th>{esc(p)}</th>" for p in params)
        + "<th>status</th>"
        + "".join(f"<th>{esc(m)}</th>" for m in metrics)
        + ("<th>error</th><th>cost [s]</th><th>front</th>" if has_ref else "")
        + "<th>wall [s]</th><th>case</th></tr>"
    )
    for r in order:
        m = r.get("metrics") or {}
        cls = "failed" if r["status"] == "failed" else ""
        star = "yes" if r.get("pareto") else ""
        if a.get("reference_case") == r["case_id"]:
            star = "reference"
        h.append(
            f"<tr class='{cls}'><td>{_fmt(r.get('idx'))}</td>"
            + "".join(f"<td>{_fmt(r['params'].get(p))}</td>" for p in params)
            + f"<td>{esc(r['status'])}{_kind_note(r)}</td>"
            + "".join(f"<td>{_fmt(m.get(k))}</td>" for k in metrics)
            + (
                f"<td>{_fmt(r.get('error'))}</td><td>{_fmt(r.get('cost'))}</td><td>{star}</td>"
                if has_ref
                else ""
            )
            + f"<td>{_fmt(r.get('wall_time'))}</td><td><code>{esc(r['case_id'])}</code></td>"
            "</tr>"
        )
    h.append("</table>")
    failed = [r for r in rows if r["status"] == "failed"]
    if failed:
        h.append("<h2>Failures</h2><ul>")
        for r in failed:
            d = r.get("diagnosis") or {}
            extra = "".join(
                f"<br><i>{k}:</i> {esc(str(d[k]))}" for k in ("cause", "suggestion") if d.get(k)
            )
            h.append(
                f"<li><code>{esc(r['case_id'])}</code> ({esc(_label(r, params))}): "
                f"<b>{esc(str(r.get('kind')))}</b> {esc(str(r.get('message')))}{extra}</li>"
            )
        h.append("</ul>")
    stamp = _dt.datetime.now().strftime("%Y-%m-%d %H:%M")
    style = (
        "body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
        "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;"
        "padding:2px 6px}tr.failed{background:#fde}p.best{background:#efe;padding:6px}"
        "p.note{color:#a40}img{max-width:100%}"
    )
    return (
        f"<!doctype html><html><head><meta charset='utf-8'><title>Sweep {esc(spec['name'])}"
        f"</title><style>{style}</style></head><body>{''.join(h)}"
        f"<p style='color:#888'>lptfoam sweep report, {stamp}</p></body></html>"
    )


def _kind_note(row: dict) -> str:
    """`` (kind)`` for a failed run or a doubted one (e.g. under_resolved), else nothing."""
    kind = row.get("kind")
    if row.get("status") == "failed" or (kind and kind != "success"):
        return f" ({html.escape(str(kind))})"
    return ""
