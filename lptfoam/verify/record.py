"""The verification record: ``verification.json`` (the outcomes and the run's meta), written
and read back so that the report can be rewritten without running OpenFOAM again."""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path
from typing import Any

from lptfoam.verify.core import Outcome, Row, Study


def write_results(outcomes: list[Outcome], out: Path, meta: dict[str, Any]) -> Path:
    out.mkdir(parents=True, exist_ok=True)
    path = out / "verification.json"
    path.write_text(json.dumps({"meta": meta, "outcomes": [o.to_dict() for o in outcomes]},
                               indent=1, default=float))  # fmt: skip
    return path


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
