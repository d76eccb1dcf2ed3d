"""The per-version OpenFOAM catalogues: regenerated from source, well formed, and true to v1912.

``scripts/openfoam_catalogue.py`` reads each version's source tree; its output is committed as
``openfoam-<version>-types.json`` and ``openfoam-<version>-keywords.json`` in
``lptfoam/foam/catalogues/`` (package data).
With a v1912 source tree on the machine the script must reproduce the committed v1912 files
byte for byte (and so the run-derived type lists, which ``test_coverage`` compares them with);
without one (CI) that test is skipped and the committed files are only checked for shape. The
v1912 keywords are also held against what running v1912 asked for (``openfoam-v1912.md``).
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from lptfoam.foam.versions import CATALOGUES

HERE = Path(__file__).resolve().parent
SCRIPT = HERE.parents[1] / "scripts" / "openfoam_catalogue.py"


def _script():
    spec = importlib.util.spec_from_file_location("openfoam_catalogue", SCRIPT)
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


CAT = _script()
VERSIONS = {v.version: v for v in CAT.VERSIONS}


def _load(version: str, kind: str) -> dict:
    return json.loads((CATALOGUES / f"openfoam-{version}-{kind}.json").read_text())


def _v1912_tree():
    """A v1912 source tree: $LPTFOAM_OPENFOAM_V1912 (a plain folder), or the ESI git mirror
    under $LPTFOAM_OPENFOAM_SOURCES or /work/.mirror (``<owner>+<name>/repo``) at the tag."""
    folder = os.environ.get("LPTFOAM_OPENFOAM_V1912")
    if folder and Path(folder, "src/lagrangian/intermediate").is_dir():
        return CAT.FolderTree(Path(folder)), None
    v = VERSIONS["v1912"]
    for root in (os.environ.get("LPTFOAM_OPENFOAM_SOURCES"), "/work/.mirror"):
        git_dir = Path(root or "/nonexistent") / v.repository.replace("/", "+") / "repo"
        if git_dir.is_dir():
            try:
                return CAT.GitTree(git_dir, v.ref), v.repository
            except subprocess.CalledProcessError:
                continue  # a mirror without that tag
    return None, None


def test_script_reproduces_the_committed_v1912_catalogue(tmp_path):
    tree, repository = _v1912_tree()
    if tree is None:
        pytest.skip(
            "no OpenFOAM v1912 source tree on this machine (set LPTFOAM_OPENFOAM_V1912 to an "
            "unpacked source folder, or LPTFOAM_OPENFOAM_SOURCES to a folder holding "
            f"{VERSIONS['v1912'].repository.replace('/', '+')}/repo with tag "
            f"{VERSIONS['v1912'].ref}); the committed files' shape is still checked"
        )
    try:
        fork, cat = CAT.build(tree)
    finally:
        tree.close()
    assert fork == "ESI"
    written = CAT.write("v1912", fork, tree, cat, tmp_path, repository)
    for path in written:
        committed = CATALOGUES / path.name
        if isinstance(tree, CAT.FolderTree):  # no tag or commit to name: compare the lists
            got, want = json.loads(path.read_text()), json.loads(committed.read_text())
            for meta in ("repository", "tag", "commit", "folder"):
                got.pop(meta, None), want.pop(meta, None)
            assert got == want, path.name
        else:
            assert path.read_text() == committed.read_text(), f"{path.name} differs"


# ------------------------------------------------------------------ shape of every version


@pytest.mark.parametrize("version", sorted(VERSIONS))
def test_committed_types_file_is_well_formed(version):
    types = _load(version, "types")
    assert types and list(types) == sorted(types)
    for family, names in types.items():
        assert names == sorted(set(names)) and all(isinstance(n, str) and n for n in names), family
    for family in ("forces", "injection", "sizeDistribution", "cloudFunction", "turbulence"):
        assert types[family], f"{version}: no {family} types"


@pytest.mark.parametrize("version", sorted(VERSIONS))
def test_committed_keywords_file_is_well_formed(version):
    source = VERSIONS[version]
    data = _load(version, "keywords")
    assert (data["version"], data["fork"], data["repository"], data["tag"]) == (
        version, source.fork, source.repository, source.ref,
    )  # fmt: skip
    assert re.fullmatch(r"[0-9a-f]{40}", data["commit"])
    assert data["solvers"] and data["patchFields"]
    types = _load(version, "types")
    for family, by_type in data["keywords"].items():
        for name, entry in by_type.items():
            if family in types:
                assert name in types[family], f"{version}: {family}.{name} not in types"
            kinds = [set(entry[k]) for k in ("required", "conditional", "optional")]
            assert not (kinds[0] & kinds[1] or kinds[0] & kinds[2] or kinds[1] & kinds[2])
            assert entry["sources"] and all(p.startswith(("src/", "applications/"))
                                            for p in entry["sources"])  # fmt: skip
    for name in ("noSlip", "fixedFluxPressure", "inletOutlet", "zeroGradient", "symmetry"):
        assert name in data["patchFields"], f"{version}: no {name} boundary condition"


# ------------------------------------------------------------------ v1912 keywords vs the run

#: What v1912 asked for when each keyword was removed, found by running MPPICFoam and DPMFoam
#: (shared/reference/openfoam-v1912.md, section 3 "Mandatory keywords"). Selector keys (type,
#: <x>Model) are not part of these lists.
V1912_MANDATORY = {
    ("injection", "manualInjection"):
        "massTotal SOI parcelBasisType positionsFile U0 sizeDistribution",
    ("injection", "patchInjection"): "massTotal SOI parcelBasisType patch duration "
        "parcelsPerSecond U0 flowRateProfile sizeDistribution",
    ("injection", "coneInjection"): "massTotal SOI parcelBasisType positionAxis duration "
        "parcelsPerInjector flowRateProfile Umag thetaInner thetaOuter sizeDistribution",
    ("injection", "coneNozzleInjection"): "massTotal SOI parcelBasisType injectionMethod "
        "flowType outerDiameter innerDiameter duration direction parcelsPerSecond "
        "flowRateProfile thetaInner thetaOuter sizeDistribution position",
    ("injection", "patchFlowRateInjection"): "massTotal SOI parcelBasisType patch duration "
        "concentration parcelConcentration sizeDistribution",
    ("injection", "cellZoneInjection"):
        "massTotal SOI parcelBasisType cellZone numberDensity U0 sizeDistribution",
    ("injection", "fieldActivatedInjection"): "massTotal SOI parcelBasisType factor "
        "referenceField thresholdField positionsFile parcelsPerInjector U0 sizeDistribution",
    ("forces", "ErgunWenYuDrag"): "alphac",
    ("forces", "WenYuDrag"): "alphac",
    ("forces", "PlessisMasliyahDrag"): "alphac",
    ("forces", "nonSphereDrag"): "phi",
    ("forces", "sphereDrag"): "",
    ("forces", "gravity"): "",
    ("forces", "TomiyamaLift"): "sigma",
    ("forces", "virtualMass"): "Cvm",
    ("forces", "interface"): "alpha C",
    ("sizeDistribution", "fixedValue"): "value",
    ("sizeDistribution", "uniform"): "minValue maxValue",
    ("sizeDistribution", "normal"): "minValue maxValue expectation variance",
    ("sizeDistribution", "RosinRammler"): "minValue maxValue d n",
    ("sizeDistribution", "massRosinRammler"): "minValue maxValue d n",
    ("sizeDistribution", "exponential"): "minValue maxValue lambda",
    ("sizeDistribution", "general"): "distribution",
    ("sizeDistribution", "binned"): "distribution",
    ("sizeDistribution", "multiNormal"): "minValue maxValue expectation variance strength",
    ("patchInteraction", "standardWallInteraction"): "type",
    ("patchInteraction", "rebound"): "UFactor",
    ("collision", "pairCollision"): "maxInteractionDistance",
    ("pairModel", "pairSpringSliderDashpot"):
        "alpha b mu cohesionEnergyDensity collisionResolutionSteps useEquivalentSize",
    ("wallModel", "wallSpringSliderDashpot"): "alpha b mu cohesionEnergyDensity "
        "collisionResolutionSteps useEquivalentSize poissonsRatio youngsModulus",
    ("wallModel", "wallLocalSpringSliderDashpot"): "collisionResolutionSteps "
        "useEquivalentSize poissonsRatio youngsModulus alpha b mu cohesionEnergyDensity",
    ("packing", "implicit"): "particleStressModel applyLimiting applyGravity alphaMin rhoMin",
    ("packing", "explicit"): "particleStressModel correctionLimitingMethod",
    ("damping", "relaxation"): "timeScaleModel",
    ("isotropy", "stochastic"): "timeScaleModel",
    ("particleStress", "HarrisCrighton"): "alphaPacked pSolid beta eps",
    ("particleStress", "Lun"): "alphaPacked e eps",
    ("particleStress", "exponential"): "alphaPacked preExp expMax g0",
    ("correctionLimiting", "absolute"): "e",
    ("correctionLimiting", "relative"): "e",
    ("timeScale", "isotropic"): "alphaPacked e",
    ("timeScale", "equilibrium"): "alphaPacked e",
    ("timeScale", "nonEquilibrium"): "alphaPacked e",
    ("cloudFunction", "patchPostProcessing"): "maxStoredParcels patches",
    ("cloudFunction", "particleTracks"): "trackInterval maxSamples resetOnWrite",
    ("cloudFunction", "particleCollector"): "removeCollected resetOnWrite log "
        "negateParcelsOppositeNormal surfaceFormat mode polygons normal",
    ("cloudFunction", "facePostProcessing"): "surfaceFormat resetOnWrite log faceZones",
    ("cloudFunction", "particleErosion"): "p patches",
    ("cloudFunction", "particleTrap"): "threshold",
    ("cloudFunction", "voidFraction"): "",
    ("cloudFunction", "patchCollisionDensity"): "",
    ("cloud", "solution"): "active coupled cellValueSourceCorrection sourceTerms "
        "integrationSchemes interpolationSchemes",
    ("cloud", "constantProperties"): "rho0",
    ("cloud", "collidingConstantProperties"): "poissonsRatio youngsModulus",
}  # fmt: skip


@pytest.mark.parametrize(("family", "name"), sorted(V1912_MANDATORY),
                         ids=[f"{f}-{t}" for f, t in sorted(V1912_MANDATORY)])  # fmt: skip
def test_v1912_keywords_agree_with_what_the_solvers_asked_for(family, name):
    entry = _load("v1912", "keywords")["keywords"][family][name]
    asked = set(V1912_MANDATORY[(family, name)].split())
    required, conditional = set(entry["required"]), set(entry["conditional"])
    missed = asked - required - conditional
    assert not missed, f"asked for by v1912, but read with a default or not at all: {missed}"
    assert required <= asked, f"required by the catalogue, never asked for: {required - asked}"
