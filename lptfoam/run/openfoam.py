"""Find an OpenFOAM installation and the environment its utilities need.

Looked for, in this order: ``$WM_PROJECT_DIR`` (an environment already set up by OpenFOAM's
``etc/bashrc``), the Debian/Ubuntu ``openfoam`` package (``/usr/share/openfoam`` with the
binaries in ``/usr/bin``), ESI-OpenCFD installs (``/usr/lib/openfoam/openfoam2312``,
``/opt/openfoam2312``, ``/opt/OpenFOAM-v2312``, ``~/openfoam/OpenFOAM-v2312`` ...) and
OpenFOAM Foundation installs (``/opt/openfoam11``, ``/opt/OpenFOAM-11``,
``~/OpenFOAM/OpenFOAM-11``).

The flavour comes from the ``Build :`` banner of a utility (``OPENFOAM=1912`` is ESI,
``11-a1b2c3`` is the Foundation) or, without probing, from ``WM_PROJECT_VERSION`` in
``etc/bashrc`` (``v1912`` is ESI, ``11`` / ``dev`` is the Foundation). lptfoam writes ESI v1912
dictionaries (MPPICFoam, DPMFoam); :func:`check_supported` refuses the Foundation's flavour,
whose solvers (``denseParticleFoam``) read different ones.
"""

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
SUPPORTED = "v1912"
INSTALL_HINT = (
    "Install OpenFOAM v1912 from Debian: `apt-get install openfoam` "
    "(then lptfoam finds it in /usr/share/openfoam; or set WM_PROJECT_DIR)."
)
_BUILD_RE = re.compile(r"^Build\s*:\s*(.+?)\s*$")
_BASHRC_VERSION_RE = re.compile(r"^\s*(?:export\s+)?WM_PROJECT_VERSION=([\w.+-]+)", re.M)
_DEBIAN_DIR = Path("/usr/share/openfoam")
_DEBIAN_TUTORIALS = Path("/usr/share/doc/openfoam-examples/examples")


class OpenFOAMNotFound(RuntimeError):
    """No usable OpenFOAM installation; the message says how to install one."""


@dataclass(frozen=True)
class OpenFOAM:
    """A located OpenFOAM installation."""

    project_dir: Path
    bin_dirs: tuple[Path, ...]
    build: str = ""
    flavour: str = "unknown"  # "openfoam.com" (ESI) or "openfoam.org" (Foundation)
    version: str = ""  # "v1912" (ESI) or "11" (Foundation)
    tools: dict[str, str] = field(default_factory=dict)
    base_env: dict[str, str] | None = field(default=None, repr=False, compare=False)

    def env(self, base: dict[str, str] | None = None) -> dict[str, str]:
        """Environment for running utilities: WM_PROJECT_DIR set, binaries on PATH."""
        env = dict(os.environ if base is None else base)
        if self.base_env:  # an install that needs its etc/bashrc (libraries, MPI)
            env.update(self.base_env)
        env["WM_PROJECT_DIR"] = str(self.project_dir)
        path = env.get("PATH", "/usr/bin:/bin")
        extra = [str(b) for b in self.bin_dirs if str(b) not in path.split(os.pathsep)]
        env["PATH"] = os.pathsep.join([*extra, path])
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
        env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        # what a tutorial's Allrun lines use ($FOAM_TUTORIALS/resources/...), as etc/bashrc
        # sets them; Debian's openfoam-examples puts the tutorials under /usr/share/doc
        env.setdefault("FOAM_ETC", str(self.project_dir / "etc"))
        if self.version:
            env.setdefault("WM_PROJECT_VERSION", self.version)
        if "FOAM_TUTORIALS" not in env:
            for d in (self.project_dir / "tutorials", _DEBIAN_TUTORIALS):
                if d.is_dir():
                    env["FOAM_TUTORIALS"] = str(d)
                    break
        return env

    def which(self, tool: str) -> str | None:
        return self.tools.get(tool)

    @property
    def description(self) -> str:
        name = {"openfoam.com": "OpenFOAM (ESI-OpenCFD)", "openfoam.org": "OpenFOAM Foundation"}
        return f"{name.get(self.flavour, 'OpenFOAM')} {self.version or '?'} at {self.project_dir}"


def _home() -> Path:
    return Path(os.environ.get("HOME") or "~").expanduser()


def _install_dirs(roots: tuple[Path, ...] | None = None) -> list[Path]:
    """ESI and Foundation install folders under the usual roots, newest name first."""
    if roots is None:
        home = _home()
        roots = (Path("/usr/lib/openfoam"), Path("/opt"), Path("/opt/OpenFOAM"),
                 Path("/usr/local"), home / "openfoam", home / "OpenFOAM")  # fmt: skip
    out: list[Path] = []
    for root in roots:
        if not root.is_dir():
            continue
        found = [d for pat in ("openfoam*", "OpenFOAM-*") for d in root.glob(pat) if d.is_dir()]
        out += sorted(set(found), key=lambda d: d.name, reverse=True)
    return out


def _candidates(roots: tuple[Path, ...] | None = None) -> list[tuple[Path, tuple[Path, ...]]]:
    out: list[tuple[Path, tuple[Path, ...]]] = []
    if os.environ.get("WM_PROJECT_DIR"):
        d = Path(os.environ["WM_PROJECT_DIR"])
        bins = [Path(p) for p in os.environ.get("FOAM_APPBIN", "").split(os.pathsep) if p]
        out.append((d, tuple(bins)))
    out.append((_DEBIAN_DIR, (Path("/usr/bin"),)))  # Debian/Ubuntu package
    for d in _install_dirs(roots):
        out.append((d, tuple(sorted(d.glob("platforms/*/bin")))))
    return out


def bashrc_version(project_dir: Path) -> str:
    """``WM_PROJECT_VERSION`` as set in ``etc/bashrc`` ("" if not found)."""
    try:
        text = (project_dir / "etc" / "bashrc").read_text(errors="replace")
    except OSError:
        return ""
    m = _BASHRC_VERSION_RE.search(text)
    return m.group(1) if m else ""


def _sourced_env(project_dir: Path) -> dict[str, str] | None:
    """The environment after ``. etc/bashrc`` (needed for installs outside /usr/bin)."""
    bashrc = project_dir / "etc" / "bashrc"
    if not bashrc.is_file() or not shutil.which("bash"):
        return None
    try:
        proc = subprocess.run(
            ["bash", "-c", f'. "{bashrc}" >/dev/null 2>&1; env -0'],
            capture_output=True, timeout=60, env={**os.environ, "FOAM_VERBOSE": ""},
        )  # fmt: skip
    except (OSError, subprocess.TimeoutExpired):
        return None
    if proc.returncode != 0:
        return None
    env = {}
    for item in proc.stdout.split(b"\0"):
        k, sep, v = item.decode(errors="replace").partition("=")
        if sep and k:
            env[k] = v
    keep = ("PATH", "LD_LIBRARY_PATH", "MPI_ARCH_PATH", "OPAL_PREFIX")
    return {k: v for k, v in env.items() if k.startswith(("WM_", "FOAM_")) or k in keep}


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


def _flavour(build: str, bashrc: str = "") -> tuple[str, str]:
    """(flavour, version) from a ``Build :`` value and/or ``WM_PROJECT_VERSION``.

    ``OPENFOAM=1912 patch=200626`` / ``_d6ac8d5c-20231221 OPENFOAM=2312 version=v2312`` -> ESI;
    ``11-aaf3bf8c`` / ``dev-5b2d1f`` / ``8-1c9b5879390b`` -> Foundation.
    """
    m = re.search(r"OPENFOAM=(\d+)", build)
    if m:
        return "openfoam.com", "v" + m.group(1)
    m = re.match(r"(\d+|dev)(?:\.\w+)?-", build)
    if m:
        return "openfoam.org", m.group(1)
    if re.fullmatch(r"v\d{4}\w*", bashrc):
        return "openfoam.com", bashrc
    if re.fullmatch(r"\d+(?:\.\w+)?|dev", bashrc):
        return "openfoam.org", bashrc
    return "unknown", build or bashrc


def find_openfoam(*, probe: bool = True, roots: tuple[Path, ...] | None = None) -> OpenFOAM:
    """Locate OpenFOAM, or raise :class:`OpenFOAMNotFound` with install instructions.

    ``roots`` replaces the folders searched for ESI / Foundation installs (tests).
    """
    tried = []
    for project_dir, bins in _candidates(roots):
        tried.append(str(project_dir))
        if not (project_dir / "etc" / "controlDict").is_file():
            continue
        base_env = None
        in_env = os.environ.get("WM_PROJECT_DIR") == str(project_dir)
        if not in_env and project_dir != _DEBIAN_DIR and bins:
            base_env = _sourced_env(project_dir)
        base = OpenFOAM(project_dir, bins, base_env=base_env)
        env = base.env()
        tools = {t: w for t in (*SOLVERS, *UTILITIES, "mpirun")
                 if (w := shutil.which(t, path=env["PATH"]))}  # fmt: skip
        if "blockMesh" not in tools:
            continue
        build = _probe_build(env) if probe else ""
        flavour, version = _flavour(build, bashrc_version(project_dir))
        return OpenFOAM(project_dir, bins, build, flavour, version, tools, base_env)
    raise OpenFOAMNotFound(
        f"OpenFOAM not found (looked in: {', '.join(dict.fromkeys(tried))}). {INSTALL_HINT}"
    )


def check_supported(of: OpenFOAM) -> list[str]:
    """Refuse a flavour whose dictionaries lptfoam does not write; return warnings.

    The Foundation's OpenFOAM is refused (its ``denseParticleFoam`` reads other dictionaries
    and has no MPPICFoam/DPMFoam). An ESI version other than v1912 or an unknown build is
    accepted with a warning.
    """
    if of.flavour == "openfoam.org":
        raise OpenFOAMNotFound(
            f"OpenFOAM Foundation {of.version} found at {of.project_dir}: lptfoam writes "
            "openfoam.com (ESI) v1912 dictionaries (MPPICFoam/DPMFoam); "
            "the Foundation's denseParticleFoam uses different ones. " + INSTALL_HINT
        )
    warnings = []
    if of.flavour == "unknown":
        warnings.append(
            f"could not tell the OpenFOAM flavour at {of.project_dir} (build {of.build!r});"
            f" lptfoam is tested with ESI {SUPPORTED}"
        )
    elif of.version and of.version != SUPPORTED:
        warnings.append(
            f"OpenFOAM {of.version} found; lptfoam writes and is tested with {SUPPORTED}"
            " dictionaries (newer ESI versions mostly read them)"
        )
    return warnings
