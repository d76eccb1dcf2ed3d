"""ParaView-ready output of a case: a ``.foam`` opener file and VTK through foamToVTK."""

from __future__ import annotations

import subprocess
from dataclasses import dataclass
from pathlib import Path

from lptfoam.run.openfoam import OpenFOAM, find_openfoam


class ExportError(RuntimeError):
    """foamToVTK failed; the message carries the tail of its log."""


@dataclass(frozen=True)
class Export:
    foam_file: Path
    vtk_dir: Path | None
    series: list[Path]


def export_case(
    case: str | Path, *, vtk: bool = True, latest: bool = False, of: OpenFOAM | None = None
) -> Export:
    """Write ``<case>/<name>.foam`` and (``vtk``) ``<case>/VTK`` with foamToVTK.

    foamToVTK writes the clouds by default in v1912 (``.vtp`` per time, with a ``.vtp.series``
    file mapping time indices to times); ParaView opens either the ``.foam`` file or the series.
    """
    case = Path(case).resolve()
    if not (case / "system" / "controlDict").exists():
        raise FileNotFoundError(f"{case}: not an OpenFOAM case (no system/controlDict)")
    foam = case / f"{case.name}.foam"
    foam.touch()
    if not vtk:
        return Export(foam, None, [])
    of = of or find_openfoam()
    cmd = ["foamToVTK", "-case", str(case)] + (["-latestTime"] if latest else [])
    log = case / "log.foamToVTK"
    with open(log, "w") as fh:
        proc = subprocess.run(cmd, env=of.env(), stdout=fh, stderr=subprocess.STDOUT,
                              timeout=3600, check=False)  # fmt: skip
    if proc.returncode != 0:
        tail = "\n".join(log.read_text(errors="replace").splitlines()[-15:])
        raise ExportError(f"foamToVTK failed (exit {proc.returncode}), see {log}:\n{tail}")
    vtk_dir = case / "VTK"
    return Export(foam, vtk_dir, sorted(vtk_dir.rglob("*.series")))
