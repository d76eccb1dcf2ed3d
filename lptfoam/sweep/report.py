"""The HTML report of a sweep: the reference, the cheapest setting and the Pareto front, the
figures, every case and the failures."""

from __future__ import annotations

import datetime as _dt
import html
from typing import Any

from lptfoam.sweep.cases import short
from lptfoam.sweep.figures import _label, _metric_figures, _speed_error_figure
from lptfoam.sweep.table import columns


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
