"""Every supported version that cannot run here, checked statically (issue 17).

For each version but v1912 (which runs its real solvers in the other tests): every bundled
scene and a scene for every catalogue type lptfoam writes are rendered for that version and
checked against that version's own catalogue (:mod:`static_conformance`): the files parse with
foamlib, only its type names are used, every keyword it reads without a default is present. A
type the version lacks must be refused at generate time, naming the type and the version.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "models"))
from conformance_scenes import plan_for, scene_with  # noqa: E402
from static_conformance import check_files  # noqa: E402
from test_conformance import VARIANTS  # noqa: E402

from lptfoam.advisor.advise import advise  # noqa: E402
from lptfoam.case.context import build_context  # noqa: E402
from lptfoam.case.dialect import ModelUnavailable  # noqa: E402
from lptfoam.case.writer import render_files  # noqa: E402
from lptfoam.foam.versions import VERSIONS, Version, parse_version, types  # noqa: E402
from lptfoam.models import entries  # noqa: E402
from lptfoam.scene import bundled_cases, load_scene  # noqa: E402

STATIC = [v for v in VERSIONS if not v.run_tested]
ENTRIES = [(f, t, c) for f, t, c in entries() if f != "shape"]


def _bundled() -> list[Path]:
    return sorted(p for p in bundled_cases().rglob("*.toml") if "sweeps" not in p.parts)


def _problems(version: Version, scene, plan) -> list[str]:
    return check_files(version, render_files(build_context(scene, plan, version=version))).problems


@pytest.mark.parametrize("version", STATIC, ids=lambda v: v.name)
def test_every_bundled_scene_conforms(version):
    problems = []
    for path in _bundled():
        scene = load_scene(path)
        problems += [f"{path.stem}: {p}" for p in _problems(version, scene, advise(scene))]
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("version", STATIC, ids=lambda v: v.name)
def test_every_catalogue_type_conforms_or_is_refused(version):
    problems, written = [], 0
    for family, of_type, cls in ENTRIES:
        scene = scene_with(cls.example, cls.example_solver)
        try:
            problems += [
                f"{family} {of_type}: {p}" for p in _problems(version, scene, plan_for(scene))
            ]
            written += 1
        except ModelUnavailable as err:
            # refused only where the version's own catalogue lacks lptfoam's name for it
            assert of_type not in types(version).get(family, ()), str(err)
            assert of_type in str(err) and f"OpenFOAM {version.label}" in str(err), str(err)
    assert not problems, "\n".join(problems)
    assert written >= 0.85 * len(ENTRIES), f"only {written} of {len(ENTRIES)} types written"


@pytest.mark.parametrize("version", STATIC, ids=lambda v: v.name)
def test_every_option_variant_conforms_or_is_refused(version):
    """The options inside types (nozzle methods and flows, several cone injectors, a parcel
    basis) that the real-solver tests run for v1912."""
    problems, refused = [], []
    for name, (fragment, solver, _) in VARIANTS.items():
        scene = scene_with(fragment, solver)
        try:
            problems += [f"{name}: {p}" for p in _problems(version, scene, plan_for(scene))]
        except ModelUnavailable as err:
            assert f"is not available in OpenFOAM {version.label}" in str(err), str(err)
            refused.append(name)
    assert not problems, "\n".join(problems)
    if version.fork == "ESI" and version.number >= 2112:  # movingPoint removed in v2112
        assert "cone_nozzle-movingPoint" in refused
    assert len(refused) < len(VARIANTS)


@pytest.mark.parametrize(("scene_name", "as_version"), [
    ("settling-column", "12"), ("spray-stream", "v2312"), ("channel-drw", "v2306"),
    ("collision-box", "10"),
])  # fmt: skip
def test_the_check_fails_a_v1912_case_read_as_another_version(scene_name, as_version):
    """The checker can fail: v1912's files, unchanged, do not suit these versions."""
    scene = load_scene(bundled_cases() / f"{scene_name}.toml")
    files = render_files(build_context(scene, advise(scene), version=parse_version("v1912")))
    assert check_files(parse_version(as_version), files).problems


def test_a_model_the_target_lacks_is_refused_naming_model_and_version():
    scene = scene_with({"fluid": {"turbulence": "realizableKE"}}, "MPPICFoam")
    with pytest.raises(ModelUnavailable, match=r"realizableKE is not available in OpenFOAM 12"):
        build_context(scene, plan_for(scene), version=parse_version("12"))
    build_context(scene, plan_for(scene), version=parse_version("v2312"))  # ESI has it
