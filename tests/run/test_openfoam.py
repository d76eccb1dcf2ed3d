"""Finding OpenFOAM: flavour and version of fake ESI / Foundation installs, and the refusal."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from lptfoam.run import openfoam
from lptfoam.run.openfoam import (
    OpenFOAM,
    OpenFOAMNotFound,
    _flavour,
    bashrc_version,
    check_supported,
    find_openfoam,
)

ESI_BANNER = "Build  : _d6ac8d5c-20231221 OPENFOAM=2312 version=v2312"
FOUNDATION_BANNER = "Build  : 11-aaf3bf8c0ad4"


def fake_install(root: Path, name: str, version: str, banner: str) -> Path:
    """An install folder with etc/bashrc, etc/controlDict and a blockMesh printing ``banner``."""
    d = root / name
    (d / "etc").mkdir(parents=True)
    (d / "etc" / "controlDict").write_text("// fake\n")
    (d / "etc" / "bashrc").write_text(f"export WM_PROJECT_VERSION={version}\n")
    bindir = d / "platforms" / "linux64GccDPInt32Opt" / "bin"
    bindir.mkdir(parents=True)
    tool = bindir / "blockMesh"
    tool.write_text(f"#!/bin/sh\necho '{banner}'\nexit 1\n")
    tool.chmod(0o755)
    return d


@pytest.fixture
def no_default_install(monkeypatch, tmp_path):
    """Hide $WM_PROJECT_DIR and the Debian package so only the fake installs are found."""
    monkeypatch.delenv("WM_PROJECT_DIR", raising=False)
    monkeypatch.delenv("FOAM_APPBIN", raising=False)
    monkeypatch.setattr(openfoam, "_DEBIAN_DIR", tmp_path / "no-debian")
    monkeypatch.setenv("PATH", "/usr/bin:/bin")


@pytest.mark.parametrize(
    ("build", "bashrc", "expected"),
    [
        ("OPENFOAM=1912 patch=200626", "", ("openfoam.com", "v1912")),
        ("_d6ac8d5c-20231221 OPENFOAM=2312 version=v2312", "", ("openfoam.com", "v2312")),
        ("11-aaf3bf8c0ad4", "", ("openfoam.org", "11")),
        ("dev-5b2d1f", "", ("openfoam.org", "dev")),
        ("8-1c9b5879390b", "", ("openfoam.org", "8")),
        ("", "v1912", ("openfoam.com", "v1912")),
        ("", "10", ("openfoam.org", "10")),
        ("", "", ("unknown", "")),
    ],
)
def test_flavour(build, bashrc, expected):
    assert _flavour(build, bashrc) == expected


def test_esi_install_found_with_version(no_default_install, tmp_path):
    root = tmp_path / "opt"
    fake_install(root, "openfoam2312", "v2312", ESI_BANNER)
    of = find_openfoam(roots=(root,))
    assert (of.flavour, of.version) == ("openfoam.com", "v2312")
    assert of.project_dir == root / "openfoam2312"
    assert of.which("blockMesh") and "v2312" in of.description
    warnings = check_supported(of)  # accepted, with a warning (lptfoam writes v1912)
    assert warnings and "v1912" in warnings[0]


def test_foundation_install_refused(no_default_install, tmp_path):
    root = tmp_path / "opt"
    fake_install(root, "openfoam11", "11", FOUNDATION_BANNER)
    of = find_openfoam(roots=(root,))
    assert (of.flavour, of.version) == ("openfoam.org", "11")
    with pytest.raises(OpenFOAMNotFound, match="Foundation 11.*ESI.*v1912.*apt-get install"):
        check_supported(of)


def test_flavour_from_bashrc_without_probing(no_default_install, tmp_path):
    root = tmp_path / "home"
    d = fake_install(root, "OpenFOAM-11", "11", FOUNDATION_BANNER)
    assert bashrc_version(d) == "11"
    of = find_openfoam(probe=False, roots=(root,))
    assert (of.flavour, of.version, of.build) == ("openfoam.org", "11", "")


def test_newest_install_first(no_default_install, tmp_path):
    root = tmp_path / "usr-lib-openfoam"
    fake_install(root, "openfoam2306", "v2306", ESI_BANNER.replace("2312", "2306"))
    fake_install(root, "openfoam2312", "v2312", ESI_BANNER)
    assert find_openfoam(roots=(root,)).version == "v2312"


def test_nothing_found_says_how_to_install(no_default_install, tmp_path):
    with pytest.raises(OpenFOAMNotFound, match="apt-get install openfoam"):
        find_openfoam(roots=(tmp_path / "empty",))


def test_wm_project_dir_wins(monkeypatch, tmp_path):
    d = fake_install(tmp_path, "mine", "v1912", "Build  : OPENFOAM=1912 patch=200626")
    bindir = next(d.glob("platforms/*/bin"))
    monkeypatch.setenv("WM_PROJECT_DIR", str(d))
    monkeypatch.setenv("FOAM_APPBIN", str(bindir))
    monkeypatch.setenv("PATH", "/usr/bin:/bin")
    of = find_openfoam(roots=(tmp_path / "none",))
    assert of.project_dir == d and (of.flavour, of.version) == ("openfoam.com", "v1912")
    assert check_supported(of) == []


def test_env_sets_project_dir_and_mpi_root_flags():
    of = OpenFOAM(Path("/x/of"), (Path("/x/of/bin"),))
    env = of.env({"PATH": "/usr/bin"})
    assert env["WM_PROJECT_DIR"] == "/x/of"
    assert env["PATH"].split(os.pathsep)[0] == "/x/of/bin"
    assert env["OMPI_ALLOW_RUN_AS_ROOT"] == "1"


@pytest.mark.openfoam
def test_installed_debian_v1912(of_env):
    of = find_openfoam()
    assert (of.flavour, of.version) == ("openfoam.com", "v1912")
    assert check_supported(of) == []
    assert all(of.which(s) for s in openfoam.SOLVERS)
