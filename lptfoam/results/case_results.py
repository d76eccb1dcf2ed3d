"""All written times of a case, read into numpy: the cloud and the carrier's Eulerian fields."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lptfoam.results.fields import read_internal_field
from lptfoam.results.lagrangian import list_cloud_fields, read_cloud
from lptfoam.results.mesh import Mesh, read_mesh
from lptfoam.results.times import list_times

CLOUD_FIELDS = ("d", "U", "nParticle", "rho", "age")


@dataclass
class Snapshot:
    """One written time: cloud arrays (may be empty) and carrier fields (may be missing)."""

    time: float
    name: str
    cloud: dict[str, np.ndarray] = field(default_factory=dict)
    eulerian: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def n_parcels(self) -> int:
        pos = self.cloud.get("positions")
        return 0 if pos is None else len(pos)


@dataclass
class Results:
    """A case's output: mesh plus one :class:`Snapshot` per written time."""

    case: Path
    mesh: Mesh | None
    snapshots: list[Snapshot]
    phase: str | None = None
    cloud_name: str = "kinematicCloud"

    @property
    def times(self) -> np.ndarray:
        return np.array([s.time for s in self.snapshots])


def detect_phase(case: Path) -> str | None:
    """The continuous phase name from transportProperties (``None`` for single-phase cases)."""
    tp = case / "constant" / "transportProperties"
    if not tp.exists():
        return None
    from foamlib import FoamFile

    try:
        value = FoamFile(tp).get("continuousPhase")
    except Exception:  # a dictionary foamlib cannot parse: fall back to no phase
        return None
    return str(value) if value else None


def _rho0(case: Path, cloud: str) -> float | None:
    """``constantProperties.rho0`` of the cloud (used when a case writes no ``rho`` field)."""
    path = case / "constant" / f"{cloud}Properties"
    if not path.exists():
        return None
    from foamlib import FoamFile

    try:
        return float(FoamFile(path)["constantProperties", "rho0"])
    except Exception:  # unparsable or absent: the cloud must then carry rho
        return None


def _complete(cloud: dict, rho0: float | None) -> dict[str, np.ndarray]:
    """Fill fields some clouds do not write: nParticle = 1, rho = rho0."""
    n = len(cloud["positions"])
    if "nParticle" not in cloud:
        cloud["nParticle"] = np.ones(n)
    if "rho" not in cloud and rho0 is not None:
        cloud["rho"] = np.full(n, rho0)
    return cloud


def load_results(case: str | Path, cloud: str = "kinematicCloud") -> Results:
    """Read every time directory of ``case`` (serial layout)."""
    case = Path(case)
    mesh = read_mesh(case) if (case / "constant" / "polyMesh" / "owner").exists() else None
    phase = detect_phase(case)
    rho0 = _rho0(case, cloud)
    names = [f"alpha.{phase}", f"U.{phase}"] if phase else ["U"]
    names += [f"{cloud}:UTrans", f"{cloud}:UCoeff"]
    snaps = []
    for t, name in list_times(case):
        tdir = case / name
        snap = Snapshot(t, name)
        cdir = tdir / "lagrangian" / cloud
        if cdir.is_dir():
            available = set(list_cloud_fields(cdir))
            want = [f for f in (*CLOUD_FIELDS, "positions") if f in available]
            if "positions" in want:
                snap.cloud = _complete(read_cloud(tdir, cloud, fields=want), rho0)
        for fname in names:
            path = tdir / fname
            if path.exists():
                n = mesh.n_cells if mesh is not None else None
                snap.eulerian[fname] = read_internal_field(path, n_cells=n)
        snaps.append(snap)
    return Results(case, mesh, snaps, phase, cloud)
