"""``--openfoam VERSION`` on generate and run, and what ``check`` says (issue 17)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner
from static_conformance import check_files

from lptfoam.cli import main
from lptfoam.foam.versions import parse_version
from lptfoam.scene import bundled_cases

COLUMN = str(bundled_cases() / "settling-column.toml")


def _invoke(*args: str):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def _files(case: Path) -> dict[str, str]:
    return {
        p.relative_to(case).as_posix(): p.read_text()
        for p in sorted(case.rglob("*"))
        if p.is_file() and not p.name.startswith("lptfoam-") and p.suffix != ".foam"
    }


@pytest.mark.parametrize(("version", "cloud", "application"), [
    ("12", "cloudProperties", "foamRun"), ("v2312", "kinematicCloudProperties", "MPPICFoam"),
])  # fmt: skip
def test_generate_writes_a_complete_case_for_the_target(version, cloud, application, tmp_path):
    out = tmp_path / "case"
    result = _invoke("generate", COLUMN, "--openfoam", version, "-o", str(out))
    assert result.exit_code == 0, result.output
    files = _files(out)
    for rel in (
        "Allrun",
        "Allpre",
        "system/controlDict",
        "system/fvSchemes",
        "system/fvSolution",
        "system/blockMeshDict",
        "constant/g",
        f"constant/{cloud}",
        "0/U.air",
        "0/p",
    ):
        assert rel in files, f"{rel} missing from the {version} case"  # fmt: skip
    assert re.search(rf"^application\s+{application};", files["system/controlDict"], re.M)
    assert f"OpenFOAM {parse_version(version).label}." in files["system/controlDict"]
    problems = check_files(parse_version(version), files).problems
    assert not problems, "\n".join(problems)


def test_a_version_outside_the_range_is_refused_on_one_line(tmp_path):
    result = _invoke("generate", COLUMN, "--openfoam", "v1806", "-o", str(tmp_path / "c"))
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1, lines
    assert "v1806 is not supported; supported: v1912, v2006," in lines[0]
    assert lines[0].endswith("v2412, 9, 10, 11, 12")
    assert not (tmp_path / "c").exists()


def test_run_refuses_a_version_other_than_the_installed_one(tmp_path, monkeypatch):
    monkeypatch.setenv("WM_PROJECT_DIR", "/usr/share/openfoam")
    result = _invoke("run", COLUMN, "--openfoam", "12", "-o", str(tmp_path / "c"))
    assert result.exit_code == 2
    assert "cannot run OpenFOAM 12 here" in result.output
    assert "lptfoam generate --openfoam 12" in result.output
    assert not (tmp_path / "c").exists()


def test_generate_refuses_a_model_the_target_lacks(tmp_path):
    text = (bundled_cases() / "channel-drw.toml").read_text()
    assert 'turbulence = "kEpsilon"' in text
    scene = tmp_path / "rke.toml"
    scene.write_text(text.replace('turbulence = "kEpsilon"', 'turbulence = "realizableKE"'))
    result = _invoke("generate", str(scene), "--openfoam", "12", "-o", str(tmp_path / "c"))
    assert result.exit_code == 2
    assert "realizableKE is not available in OpenFOAM 12" in result.output
    assert not (tmp_path / "c").exists()
    ok = _invoke("generate", str(scene), "--openfoam", "v2312", "-o", str(tmp_path / "esi"))
    assert ok.exit_code == 0, ok.output


@pytest.mark.openfoam
def test_check_names_version_fork_dialect_and_status(of_env, monkeypatch):
    monkeypatch.setenv("WM_PROJECT_DIR", of_env["WM_PROJECT_DIR"])
    result = _invoke("check")
    text = " ".join(result.output.split())
    assert "writes cases for OpenFOAM v1912 (ESI) with dialect esi-v1912 (run-tested)" in text
    assert "v1912 run-tested; v2006-v2412, 9-12 statically checked" in text
