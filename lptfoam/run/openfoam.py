"""Find an OpenFOAM installation and the environment its utilities need."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

SOLVERS = ("MPPICFoam", "DPMFoam", "icoUncoupledKinematicParcelFoam")
UTILITIES = ("blockMesh", "decomposePar", "reconstructPar", "foamToVTK", "postProcess")
INSTALL_HINT = (
    "Install OpenFOAM v1912 from Debian: `apt-get install openfoam` "
    "(then lptfoam finds it in /usr/share/openfoam; or set WM_PROJECT_DIR)."
)
_BUILD_RE = re.compile(r"^Build\s*:\s*(\S+)")


class OpenFOAMNotFound(RuntimeError):
    """No usable OpenFOAM installation; the message says how to install one."""


@dataclass(frozen=True)
class OpenFOAM:
    """A located OpenFOAM installation."""

    project_dir: Path
    bin_dirs: tuple[Path, ...]
    build: str = ""
    flavour: str = "unknown"  # "openfoam.com" (ESI) or "openfoam.org" (Foundation)
    version: str = ""
    tools: dict[str, str] = field(default_factory=dict)

    def env(self, base: dict[str, str] | None = None) -> dict[str, str]:
        """Environment for running utilities: WM_PROJECT_DIR set, binaries on PATH."""
        env = dict(os.environ if base is None else base)
        env["WM_PROJECT_DIR"] = str(self.project_dir)
        path = env.get("PATH", "/usr/bin:/bin")
        extra = [str(b) for b in self.bin_dirs if str(b) not in path.split(os.pathsep)]
        env["PATH"] = os.pathsep.join([*extra, path])
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        return env

    def which(self, tool: str) -> str | None:
        return self.tools.get(tool)


def _candidates() -> list[tuple[Path, tuple[Path, ...]]]:
    out: list[tuple[Path, tuple[Path, ...]]] = []
    if os.environ.get("WM_PROJECT_DIR"):
        d = Path(os.environ["WM_PROJECT_DIR"])
        bins = [Path(p) for p in os.environ.get("FOAM_APPBIN", "").split(os.pathsep) if p]
        out.append((d, tuple(bins)))
    out.append((Path("/usr/share/openfoam"), (Path("/usr/bin"),)))  # Debian/Ubuntu package
    for root in (Path("/usr/lib/openfoam"), Path("/opt")):
        if root.is_dir():
            for d in sorted(root.glob("openfoam*"), reverse=True):
                bins = tuple(sorted(d.glob("platforms/*/bin")))
                out.append((d, bins))
    return out


def _probe_build(env: dict[str, str]) -> str:
    """Run blockMesh on an empty case and read its ``Build :`` banner line."""
    with tempfile.TemporaryDirectory() as tmp:
        try:
            proc = subprocess.run(
                ["blockMesh", "-case", tmp], env=env, capture_output=True, text=True, timeout=60
            )
        except (OSError, subprocess.TimeoutExpired):
            return ""
    for line in proc.stdout.splitlines():
        m = _BUILD_RE.match(line)
        if m:
            return m.group(1)
    return ""


def _flavour(build: str) -> tuple[str, str]:
    m = re.match(r"OPENFOAM=(\d+)", build)
    if m:
        return "openfoam.com", "v" + m.group(1)
    m = re.match(r"(\d+)(?:\.\w+)?-", build)
    if m:
        return "openfoam.org", m.group(1)
    return "unknown", build


def find_openfoam(*, probe: bool = True) -> OpenFOAM:
    """Locate OpenFOAM, or raise :class:`OpenFOAMNotFound` with install instructions."""
    tried = []
    for project_dir, bins in _candidates():
        tried.append(str(project_dir))
        if not (project_dir / "etc" / "controlDict").is_file():
            continue
        base = OpenFOAM(project_dir, bins)
        env = base.env()
        tools = {t: w for t in (*SOLVERS, *UTILITIES, "mpirun")
                 if (w := shutil.which(t, path=env["PATH"]))}  # fmt: skip
        if "blockMesh" not in tools:
            continue
        build = _probe_build(env) if probe else ""
        flavour, version = _flavour(build)
        return OpenFOAM(project_dir, bins, build, flavour, version, tools)
    raise OpenFOAMNotFound(
        f"OpenFOAM not found (looked in: {', '.join(dict.fromkeys(tried))}). {INSTALL_HINT}"
    )


def check_supported(of: OpenFOAM) -> None:
    """Refuse a flavour whose dictionaries lptfoam does not write."""
    if of.flavour == "openfoam.org":
        raise OpenFOAMNotFound(
            f"OpenFOAM Foundation {of.version} found at {of.project_dir}: lptfoam writes "
            "openfoam.com (ESI) v1912 dictionaries (MPPICFoam/DPMFoam); "
            "the Foundation's denseParticleFoam uses different ones. " + INSTALL_HINT
        )
