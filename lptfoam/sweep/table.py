"""The table of a sweep: its columns, and the CSV export (one line per case)."""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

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
