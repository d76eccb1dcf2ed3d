"""Bad input: a clear message naming the field, exit code 2, and no case folder left behind."""

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
import tomli_w

CASES = Path(__file__).resolve().parents[2] / "cases"


def write_scene(tmp_path: Path, edit) -> Path:
    data = tomllib.loads((CASES / "settling-column.toml").read_text())
    edit(data)
    path = tmp_path / "scene.toml"
    path.write_bytes(tomli_w.dumps(data).encode())
    return path


def lptfoam(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "lptfoam.cli", *args], capture_output=True, text=True, timeout=120
    )


def _set(path, value):
    def edit(d):
        node = d
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value

    return edit


def _delete(key):
    def edit(d):
        del d[key]

    return edit


BAD = {
    "wrong type": (_set(("particles", "diameter"), "fine"), "particles.diameter"),
    "negative density": (_set(("particles", "density"), -1.0), "particles.density"),
    "unknown key": (_set(("fluid", "viscosty"), 1e-5), "did you mean 'viscosity'"),
    "missing section": (_delete("particles"), "particles: required field is missing"),
    "codeStream in patch name": (
        _set(
            ("domain", "patches"),
            [
                {
                    "name": "#codeStream",
                    "faces": ["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"],
                    "kind": "wall",
                }
            ],
        ),  # fmt: skip
        "domain.patches[0].name",
    ),
    "codeStream in scene name": (_set(("name",), "#codeStream{}"), "name"),
}


@pytest.mark.parametrize("case", sorted(BAD))
@pytest.mark.parametrize("command", ["generate", "run"])
def test_bad_scene_exit_2_and_no_case(tmp_path, case, command):
    edit, expected = BAD[case]
    scene = write_scene(tmp_path, edit)
    out = tmp_path / "case"
    proc = lptfoam(command, str(scene), "-o", str(out))
    assert proc.returncode == 2, proc.stderr
    assert expected in proc.stderr
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".case.")]


def test_existing_case_is_not_overwritten(tmp_path):
    out = tmp_path / "case"
    out.mkdir()
    (out / "keep").write_text("precious")
    proc = lptfoam("generate", str(CASES / "settling-column.toml"), "-o", str(out))
    assert proc.returncode == 2
    assert "--force" in proc.stderr
    assert (out / "keep").read_text() == "precious"


def test_force_replaces_whole_case(tmp_path):
    out = tmp_path / "case"
    out.mkdir()
    (out / "stale").write_text("old")
    proc = lptfoam("generate", str(CASES / "settling-column.toml"), "-o", str(out), "--force")
    assert proc.returncode == 0, proc.stderr
    assert not (out / "stale").exists()
    assert (out / "constant" / "kinematicCloudProperties").exists()


def test_help_is_fast_and_lazy():
    code = (
        "import sys, lptfoam.cli; "
        "heavy = [m for m in ('numpy', 'pydantic', 'foamlib', 'matplotlib') if m in sys.modules]; "
        "print(heavy)"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.stdout.strip() == "[]"
    assert lptfoam("--help").returncode == 0
