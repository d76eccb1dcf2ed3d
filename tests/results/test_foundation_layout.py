"""Foundation output read through the same readers as ESI's, checked on a real v1912 run.

OpenFOAM Foundation (9 on) writes a cloud's places only as barycentric records, into a file
named ``positions`` (``src/lagrangian/basic/IOPosition/IOPosition.C@version-12``: object
``"positions"``; ``particleIO.C``: ``coordinates_ celli_ tetFacei_ tetPti_``), under
``lagrangian/cloud`` (``parcelCloudList.C``: ``defaultCloudName("cloud")``), with the cloud in
``constant/cloudProperties`` and the carrier's phase as ``continuousPhaseName`` in
``constant/physicalProperties`` (``denseParticleFoam/createFields.H@version-10``). v1912 writes
the same barycentric records as ``coordinates`` beside its Cartesian ``positions``: a copy of a
v1912 run rearranged into the Foundation layout must give back the positions v1912 wrote.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from lptfoam.cli import main
from lptfoam.foam.casedir import CaseDir
from lptfoam.results.case_results import load_results
from lptfoam.results.lagrangian import read_cloud_places

pytestmark = pytest.mark.openfoam


def _move(src: Path, dst: Path, obj: str) -> None:
    """Move an OpenFOAM file, renaming the ``object`` of its header."""
    new = rb"\g<1>" + obj.encode() + b";"
    data = re.sub(rb"(\bobject\s+)[^;\s]+;", new, src.read_bytes(), count=1)
    dst.write_bytes(data)
    src.unlink()


def foundation_copy(esi: Path, dst: Path) -> Path:
    """``esi`` (a serial v1912 MPPICFoam case with results) in the Foundation layout."""
    shutil.copytree(esi, dst, ignore=shutil.ignore_patterns("processor*", "log.*"))
    const = dst / "constant"
    _move(const / "kinematicCloudProperties", const / "cloudProperties", "cloudProperties")
    carrier = const / "transportProperties"
    text = carrier.read_text()
    assert re.search(r"(?m)^continuousPhase\s+air;", text), text
    carrier.write_text(re.sub(r"(?m)^continuousPhase(\s+)", r"continuousPhaseName ", text))
    _move(carrier, const / "physicalProperties", "physicalProperties")
    for _, name in CaseDir(dst).times():
        tdir = dst / name
        for f in tdir.glob("kinematicCloud:*"):
            new = f.name.replace("kinematicCloud:", "cloud:")
            _move(f, tdir / new, new)
        uniform = tdir / "uniform" / "lagrangian" / "kinematicCloud"
        if uniform.is_dir():
            uniform.rename(uniform.with_name("cloud"))
        cloud = tdir / "lagrangian" / "kinematicCloud"
        if cloud.is_dir():
            (cloud / "positions").unlink()
            _move(cloud / "coordinates", cloud / "positions", "positions")
            cloud.rename(cloud.with_name("cloud"))
    return dst


@pytest.fixture(scope="module")
def layouts(foam_runs, tmp_path_factory) -> tuple[Path, Path]:
    esi = foam_runs["column_binary"].case  # binary: the records hold every digit
    return esi, foundation_copy(esi, tmp_path_factory.mktemp("foundation") / "column")


def test_the_copy_has_the_foundation_layout(layouts):
    esi, foundation = layouts
    last = CaseDir(esi).times()[-1][1]
    assert read_cloud_places(esi / last / "lagrangian/kinematicCloud/positions")[0] == "cartesian"
    cloud = foundation / last / "lagrangian" / "cloud"
    assert not (cloud / "coordinates").exists()
    assert read_cloud_places(cloud / "positions")[0] == "barycentric"
    assert not (foundation / last / "lagrangian" / "kinematicCloud").exists()


def test_positions_from_the_foundation_layout_are_the_ones_v1912_wrote(layouts):
    esi, foundation = layouts
    want, got = load_results(esi), load_results(foundation)
    assert got.cloud_name == "cloud" and got.phase == "air" and not got.warnings
    assert [s.name for s in got.snapshots] == [s.name for s in want.snapshots]
    lo, hi = want.mesh.points.min(axis=0), want.mesh.points.max(axis=0)
    size = float(np.linalg.norm(hi - lo))
    compared = 0
    for a, b in zip(want.snapshots, got.snapshots, strict=True):
        assert set(a.cloud) == set(b.cloud), a.name
        if not a.n_parcels:
            continue
        err = np.abs(b.cloud["positions"] - a.cloud["positions"]).max()
        assert err <= 1e-9 * size, f"time {a.name}: {err:.3g} m off (domain {size:.3g} m)"
        np.testing.assert_array_equal(b.cloud["d"], a.cloud["d"])
        compared += a.n_parcels
    assert compared > 1000


def test_report_works_on_the_foundation_layout(layouts, tmp_path):
    esi, foundation = layouts
    for case, out in ((esi, tmp_path / "esi"), (foundation, tmp_path / "foundation")):
        result = CliRunner().invoke(main, ["report", str(case), "-o", str(out), "--no-pyvista"],
                                    catch_exceptions=False)  # fmt: skip
        assert result.exit_code == 0, result.output
        assert (out / "report.html").is_file()
    m_esi = json.loads(CaseDir(tmp_path / "esi").metrics_file.read_text())
    m_f = json.loads(CaseDir(tmp_path / "foundation").metrics_file.read_text())
    assert m_f.pop("case") != m_esi.pop("case")  # the one entry that names the folder
    _close(m_f, m_esi, "metrics")


def _close(a, b, where: str) -> None:
    """Metrics of the two layouts agree: numbers to 1e-9 relative, everything else exactly."""
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            _close(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{where}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-9, abs=1e-12), where
    else:
        assert a == b, where
