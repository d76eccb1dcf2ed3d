"""The sweep file: designs, derived parameters, names, and bad files refused before any write."""

from __future__ import annotations

import json

import pytest
from sweep_helpers import BOGUS, CASES, ROOT, lptfoam_sweep, write_sweep

from lptfoam.sweep import expr as E
from lptfoam.sweep.cases import build_cases
from lptfoam.sweep.design import design_points
from lptfoam.sweep.generate import write_variant
from lptfoam.sweep.paths import PathError, get_path, parse_path, set_path
from lptfoam.sweep.scenes import check_cases
from lptfoam.sweep.spec import SweepError, load_sweep


def _load(tmp_path, body, **kw):
    return load_sweep(write_sweep(tmp_path / "s.toml", body, **kw))


def _problems(tmp_path, body, **kw):
    with pytest.raises(SweepError) as ei:
        sw = _load(tmp_path, body, **kw)
        check_cases(sw, build_cases(sw))
    return ei.value


# ----------------------------------------------------------------------------- designs


def test_grid_zip_and_derived(tmp_path):
    sw = _load(
        tmp_path,
        """
        [axes.a]
        field = "particles.diameter"
        values = [1e-4, 2e-4, 3e-4]
        [axes.u]
        field = "injection[0].volume_fraction"
        values = [0.1, 0.2, 0.3]
        [axes.drag]
        field = "model.drag"
        values = ["WenYuDrag", "ErgunWenYuDrag"]
        [[design]]
        kind = "zip"
        axes = ["a", "u"]
        [derived.ratio]
        expr = "u / a"
        [derived.vec]
        expr = "[0, 0, -9.81 * u]"
        field = "fluid.gravity"
    """,
    )
    cases = build_cases(sw)
    assert len(cases) == 3 * 2  # zip(a, u) x grid(drag)
    assert [(c.params["a"], c.params["u"]) for c in cases[::2]] == [
        (1e-4, 0.1), (2e-4, 0.2), (3e-4, 0.3)]  # fmt: skip
    assert cases[0].params["ratio"] == pytest.approx(0.1 / 1e-4)
    assert ("fluid.gravity", [0, 0, pytest.approx(-0.981)], "derived 'vec' (fluid.gravity)") in [
        (p, v, o) for p, v, o in cases[0].scene_sets]  # fmt: skip
    check_cases(sw, cases)
    # names: readable prefix + hash, deterministic, unique
    again = build_cases(load_sweep(tmp_path / "s.toml"))
    assert [c.case_id for c in cases] == [c.case_id for c in again]
    assert len({c.case_id for c in cases}) == len(cases)
    assert cases[0].case_id.startswith("a0.0001_u0.1_dragWenYuDrag-")


def test_random_and_lhs_are_reproducible_and_stratified(tmp_path):
    body = """
        [axes.d]
        field = "particles.diameter"
        range = [1e-4, 1e-3]
        scale = "log"
        [axes.vf]
        field = "injection[0].volume_fraction"
        range = [0.1, 0.5]
        [[design]]
        kind = "{kind}"
        axes = ["d", "vf"]
        samples = 10
        seed = 3
    """
    for kind in ("lhs", "random"):
        a = design_points(_load(tmp_path, body.replace("{kind}", kind)))
        b = design_points(_load(tmp_path, body.replace("{kind}", kind)))
        assert a == b and len(a) == 10
        assert all(1e-4 <= p["d"] <= 1e-3 and 0.1 <= p["vf"] <= 0.5 for p in a)
    lhs = design_points(_load(tmp_path, body.replace("{kind}", "lhs")))
    strata = sorted(int((p["vf"] - 0.1) / 0.4 * 10) for p in lhs)
    assert strata == list(range(10))  # one sample in each tenth of the range


def test_list_design_and_name_selector(tmp_path):
    sw = _load(tmp_path, """
        [axes.u]
        field = "domain.patches[inlet].velocity"
        [[design]]
        kind = "list"
        points = [{ u = [0.5, 0, 0] }, { u = [2.0, 0, 0] }]
    """, scene=str(CASES / "aerosol-duct.toml"), tiny=False)  # fmt: skip
    cases = build_cases(sw)
    check_cases(sw, cases)
    assert [c.params["u"] for c in cases] == [[0.5, 0, 0], [2.0, 0, 0]]


def test_write_variant_applies_scene_and_raw_entries(tmp_path):
    sw = _load(
        tmp_path,
        """
        [axes.co]
        field = "foam:constant/kinematicCloudProperties:solution/maxCo"
        values = [0.25]
        [axes.dt]
        field = "foam:system/controlDict:deltaT"
        values = [2.5e-4]
        [execution]
        n_procs = 2
    """,
    )
    (case,) = build_cases(sw)
    path, _, plan = write_variant(sw.base, case, tmp_path / "case")
    from foamlib import FoamFile

    assert FoamFile(path / "constant/kinematicCloudProperties")["solution", "maxCo"] == 0.25
    assert FoamFile(path / "system/controlDict")["deltaT"] == 2.5e-4
    # one source of truth for the cores: the decomposition holds the case's n_procs
    assert FoamFile(path / "system/decomposeParDict")["numberOfSubdomains"] == 2
    rec = json.loads((path / "lptfoam-sweep.json").read_text())
    assert rec["case_id"] == case.case_id and rec["n_procs"] == 2
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no staging left


# ----------------------------------------------------------------------------- bad files


@pytest.mark.parametrize(
    ("body", "where", "words"),
    [
        (
            '[axes.d]\nfield = "particles.diamter"\nvalues = [1e-4]\n',
            "axis 'd' (particles.diamter)",
            ["unknown key", "did you mean 'diameter'"],
        ),
        (
            '[axes.d]\nfield = "particles.diameter"\nvalues = []\n',
            "axis 'd' (particles.diameter)",
            ["no values"],
        ),
        (
            '[axes.d]\nfield = "particles.diameter"\n',
            "axis 'd' (particles.diameter)",
            ["no values"],
        ),
        (
            '[axes.vf]\nfield = "injection[0].volume_fraction"\nvalues = [0.3, 0.9]\n',
            "axis 'vf' (injection[0].volume_fraction)",
            ["injection[0].volume_fraction = 0.9", "less than or equal to 0.64"],
        ),
        (
            '[axes.d]\nfield = "particles.diameter"\nvalues = [-1e-4]\n',
            "axis 'd' (particles.diameter)",
            ["particles.diameter = -0.0001", "greater than 0"],
        ),
        (
            '[axes.m]\nfield = "model.drag"\nvalues = ["stokesDrag"]\n',
            "axis 'm' (model.drag)",
            ["model.drag = stokesDrag"],
        ),
        (
            '[axes.i]\nfield = "injection[3].volume_fraction"\nvalues = [0.1]\n',
            "axis 'i' (injection[3].volume_fraction)",
            ["index 3 out of range"],
        ),
        (
            '[axes.x]\nfield = "foam:constant/kinematicCloudProperties:solution/maxCox"\n'
            "values = [0.3]\n",
            "axis 'x' (foam:constant/kinematicCloudProperties:solution/maxCox)",
            ["no entry 'solution/maxCox'", "did you mean 'solution/maxCo'"],
        ),
        (
            f'[axes.x]\nfield = "{BOGUS}"\nvalues = ["#codeStream"]\n',
            "axis 'x'",
            ["not an OpenFOAM word"],
        ),
        (
            '[axes.x]\nfield = "foam:../../etc/passwd:root"\nvalues = [1]\n',
            "axis 'x'",
            ["inside the case"],
        ),
        (
            '[axes.a]\nfield = "particles.diameter"\nvalues = [1e-4, 2e-4]\n'
            '[axes.b]\nfield = "particles.density"\nvalues = [2500.0]\n'
            '[[design]]\nkind = "zip"\naxes = ["a", "b"]\n',
            "design[0] (zip)",
            ["equal lengths", "a has 2", "b has 1"],
        ),
        (
            '[axes.a]\nfield = "particles.diameter"\nvalues = [1e-4]\n'
            '[[design]]\nkind = "grid"\naxes = ["aa"]\n',
            "design[0] (grid)",
            ["unknown axis 'aa'"],
        ),
        (
            '[axes.a]\nfield = "particles.diameter"\nvalues = [1e-4]\n'
            '[derived.b]\nexpr = "a * c"\nfield = "particles.density"\n',
            "derived 'b'",
            ["uses c"],
        ),
        (
            '[axes.a]\nfield = "particles.diameter"\nvalues = [1e-4]\n'
            "[derived.b]\nexpr = \"__import__('os')\"\n",
            "derived 'b'",
            ["only these functions"],
        ),
        (
            '[axes.a]\nfield = "particles.diameter"\nvalues = [1e-4]\n'
            '[derived.rho]\nexpr = "-1000 * a"\nfield = "particles.density"\n',
            "derived 'rho' (particles.density)",
            ["particles.density = -0.1", "greater than 0"],
        ),
        (
            '[axes.a]\nfield = "particles.diameter"\nrange = [1e-4, 2e-4]\n',
            "axis 'a' (particles.diameter)",
            ["'range' is for random and lhs"],
        ),
        ('[axs.a]\nfield = "particles.diameter"\n', "axs", ["did you mean 'axes'"]),
        (
            '[axes.a]\nfield = "particles.diameter"\nvalues = [1e-4, 1e-4]\n',
            "design",
            ["same settings"],
        ),
    ],
)
def test_bad_sweep_is_refused_naming_axis_and_field(tmp_path, body, where, words):
    err = _problems(tmp_path, body)
    text = str(err)
    hits = [(w, m) for w, m in err.problems if w.startswith(where)]
    assert hits, text
    msg = " ".join(m for _, m in hits) + " " + " ".join(w for w, _ in hits)
    for word in words:
        assert word in msg, text


def test_bad_sweep_writes_nothing(tmp_path):
    sweep = write_sweep(tmp_path / "bad.toml", """
        [axes.vf]
        field = "injection[0].volume_fraction"
        values = [0.1, 0.9]
    """)  # fmt: skip
    out = tmp_path / "out"
    proc = lptfoam_sweep("run", str(sweep), "-o", str(out))
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "axis 'vf' (injection[0].volume_fraction)" in proc.stderr
    assert "0.9" in proc.stderr and "0.64" in proc.stderr
    assert not out.exists()


def test_bundled_sweeps_are_valid():
    files = sorted((ROOT / "cases" / "sweeps").glob("*.toml"))
    assert len(files) >= 2
    for f in files:
        sw = load_sweep(f)
        cases = build_cases(sw)
        check_cases(sw, cases)
        assert sw.reference is not None and len(cases) >= 6


# ----------------------------------------------------------------------------- helpers


def test_expressions_are_safe():
    assert E.evaluate("2 * pi * r**2", {"r": 1.0}) == pytest.approx(2 * 3.141592653589793)
    assert E.evaluate("[u, 0, 0] * 2", {"u": 1.5}) == [3.0, 0, 0]
    assert E.evaluate("q.tau / 2", {"q": {"tau": 4.0}}) == 2.0
    assert E.evaluate("'a' if x > 1 else 'b'", {"x": 2}) == "a"
    for bad in ("__import__('os').system('true')", "(1).__class__", "x[0]", "lambda: 1",
                "10 ** 10 ** 10", "open('f')", "{1: 2}"):  # fmt: skip
        with pytest.raises(E.ExprError):
            E.evaluate(bad, {"x": [1]})
    assert E.names("a * exp(b) + q.c + pi") == {"a", "b", "q"}


def test_expression_limits_leave_ordinary_formulas_alone():
    # the bounded cost (tests/security/test_sweep_expressions.py) refuses no plain formula
    assert E.evaluate("2**62 + (2**62 - 1)", {}) == 2**63 - 1  # the largest 64-bit label
    assert E.evaluate("'%05.2f' % x", {"x": 3.14159}) == "03.14"
    assert E.evaluate("'ab' * 3", {}) == "ababab"
    assert E.evaluate("10.0**300", {}) == 1e300


def test_paths():
    assert parse_path("injection[0].region.min") == ("injection", 0, "region", "min")
    assert parse_path("domain.patches[inlet].velocity")[2] == "[inlet]"
    for bad in ("", ".a", "a..b", "a[", "[0]", "a b"):
        with pytest.raises(PathError):
            parse_path(bad)
    data = {"domain": {"patches": [{"name": "w"}, {"name": "inlet", "velocity": [1, 0, 0]}]}}
    resolved = set_path(data, parse_path("domain.patches[inlet].velocity"), [2, 0, 0])
    assert resolved == ("domain", "patches", 1, "velocity")
    assert get_path(data, parse_path("domain.patches[-1].velocity[0]")) == 2
    set_path(data, parse_path("model.drag"), "WenYuDrag")  # missing tables are created
    assert data["model"] == {"drag": "WenYuDrag"}


def test_relative_mesh_paths_resolve_from_the_file_that_names_them(tmp_path, monkeypatch):
    # the base scene's mesh is relative to the scene file, an axis's mesh to the sweep file;
    # neither depends on where lptfoam runs from, and the stored values (case ids, digest)
    # stay as written
    import shutil

    scene_dir, sweep_dir = tmp_path / "scenes", tmp_path / "sweeps"
    (scene_dir / "meshes").mkdir(parents=True)
    (sweep_dir / "alt").mkdir(parents=True)
    shutil.copy(CASES / "meshes" / "step-duct.msh", scene_dir / "meshes" / "step-duct.msh")
    shutil.copy(CASES / "meshes" / "step-duct.msh", sweep_dir / "alt" / "duct-copy.msh")
    shutil.copy(CASES / "imported-mesh.toml", scene_dir / "imported-mesh.toml")
    body = """
        [axes.mesh]
        field = "domain.mesh"
        values = ["alt/duct-copy.msh"]
        [axes.d]
        field = "particles.diameter"
        values = [1e-4, 2e-4]
        [[design]]
        kind = "list"
        points = [{ mesh = "alt/duct-copy.msh", d = 1e-4 }]
    """
    path = write_sweep(sweep_dir / "s.toml", body, scene="../scenes/imported-mesh.toml")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    sw = load_sweep(path)
    assert sw.base["domain"]["mesh"] == "meshes/step-duct.msh"  # as written
    cases = build_cases(sw)
    check_cases(sw, cases)  # every case's scene validates: the mesh is found
    for case in cases:
        assert "tmp" not in case.case_id  # no folder names in the ids
        _, scene, _ = write_variant(sw.base, case, tmp_path / case.case_id,
                                    mesh_dirs=sw.mesh_dirs)  # fmt: skip
        assert scene.domain.mesh == str((sweep_dir / "alt" / "duct-copy.msh").resolve())
    # the base scene's own mesh, found from its folder (no axis sets domain.mesh)
    body2 = """
        [axes.d]
        field = "particles.diameter"
        values = [1e-4]
    """
    sw2 = load_sweep(write_sweep(sweep_dir / "s2.toml", body2,
                                 scene="../scenes/imported-mesh.toml"))  # fmt: skip
    (case,) = build_cases(sw2)
    _, scene, _ = write_variant(sw2.base, case, tmp_path / "base-mesh", mesh_dirs=sw2.mesh_dirs)
    assert scene.domain.mesh == str((scene_dir / "meshes" / "step-duct.msh").resolve())
