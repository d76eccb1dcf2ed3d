"""Every type OpenFOAM v1912 lists for kinematic clouds is catalogued or left out with a reason.

The lists come from the reference catalogue made by running the solvers with bogus type names
(``shared/reference/openfoam-v1912.md``); ``lptfoam/foam/catalogues/openfoam-v1912-types.json``
is a snapshot of them for machines without that file, kept identical by a test.
"""

from __future__ import annotations

import json
import os
import re
import typing
from pathlib import Path

import pytest

from lptfoam.foam.versions import CATALOGUES
from lptfoam.models import EXCLUDED, REGISTRY, entries
from lptfoam.models.injection import ConeNozzleInjection
from lptfoam.models.registry import IMPLIED, covered

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
SNAPSHOT = CATALOGUES / "openfoam-v1912-types.json"

SLOT_FAMILY = {  # first cell of a reference table row (without backticks) -> catalogue family
    "subModels.particleForces": "forces",
    "injectionModels.<name>.type": "injection",
    "dispersionModel": "dispersion",
    "patchInteractionModel": "patchInteraction",
    "localInteraction per-patch type": "interactionResult",
    "standardWallInteractionCoeffs type": "interactionResult",
    "collisionModel": "collision",
    "pairCollisionCoeffs.pairModel": "pairModel",
    "pairCollisionCoeffs.wallModel": "wallModel",
    "packingModel": "packing",
    "dampingModel": "damping",
    "isotropyModel": "isotropy",
    "particleStressModel.type": "particleStress",
    "timeScaleModel.type": "timeScale",
    "correctionLimitingMethod.type": "correctionLimiting",
    "solution.averagingMethod": "averaging",
    "stochasticCollisionModel": "stochasticCollision",
    "surfaceFilmModel": "surfaceFilm",
    "heatTransferModel": "heatTransfer",
    "solution.integrationSchemes.U": "integration",
    "sizeDistribution.type": "sizeDistribution",
    "cloudFunctions.<name>.type": "cloudFunction",
    "solution.interpolationSchemes.<field>": "interpolation",
    "solution.sourceTerms.schemes.U": "sourceTerms",
    "parcelBasisType": "parcelBasis",
    "coneNozzleInjection injectionMethod": "coneNozzleMethod",
    "coneNozzleInjection flowType": "coneNozzleFlow",
    "decomposeParDict method": "decomposition",
}
LIST_RE = re.compile(r"\d+\(([^()]*)\)")


def reference_file() -> Path | None:
    for cand in (os.environ.get("LPTFOAM_REFERENCE"),
                 REPO.parent / "shared" / "reference" / "openfoam-v1912.md",
                 Path("/work/shared/reference/openfoam-v1912.md")):  # fmt: skip
        if cand and Path(cand).is_file():
            return Path(cand)
    return None


def parse_reference(text: str) -> dict[str, list[str]]:
    """family -> valid type names, from section 2 (type lists) and section 1 (carrier)."""
    out: dict[str, list[str]] = {}
    sec2 = text.split("## 2.", 1)[1].split("## 3.", 1)[0]
    for line in sec2.splitlines():
        if not line.startswith("| ") or line.startswith("| slot"):
            continue
        cells = [c.strip() for c in line.strip("|").split("|")]
        slot = re.sub(r"\s*\(.*?\)\s*", " ", cells[0].replace("`", "")).strip()
        family = SLOT_FAMILY[slot]
        body = cells[1]
        names: list[str] = []
        for m in LIST_RE.finditer(body):
            names += m.group(1).split()
        if not names and "Valid schemes are" in body:
            names = re.findall(r"\b(explicit|semiImplicit)\b", body)
        if not names and "parcelBasisType" in body:
            names = re.findall(r"'(\w+)'", body)
        if not names and family == "heatTransfer":
            names = ["*"]
        assert names, f"no type list parsed from {line!r}"
        out[family] = sorted(set(out.get(family, [])) | set(names))
    sec1 = text.split("## 1.", 1)[1].split("## 2.", 1)[0]
    turb = []
    for key in ("simulationType", "RASModel", "LESModel", "laminarModel"):
        m = re.search(rf"{key}`?: `(\d+\([^()]*\))`", sec1)
        assert m, key
        turb += LIST_RE.search(m.group(1)).group(1).split()  # type: ignore[union-attr]
    out["turbulence"] = sorted(set(turb))
    m = re.search(r"transportModel valid list: `(\d+\([^()]*\))`", sec1)
    assert m
    out["transportModel"] = sorted(LIST_RE.search(m.group(1)).group(1).split())  # type: ignore[union-attr]
    return out


def reference_types() -> dict[str, list[str]]:
    ref = reference_file()
    if ref is not None:
        return parse_reference(ref.read_text())
    return json.loads(SNAPSHOT.read_text())


REFERENCE = reference_types()
PAIRS = [(f, t) for f, names in sorted(REFERENCE.items()) for t in names]


@pytest.mark.parametrize(("family", "of_type"), PAIRS, ids=[f"{f}-{t}" for f, t in PAIRS])
def test_every_reference_type_is_covered_or_excluded(family, of_type):
    assert covered(family, of_type), (
        f"{family} type {of_type!r} is valid in OpenFOAM v1912 but has no catalogue entry and "
        "no reason in lptfoam.models.registry.EXCLUDED"
    )


def test_snapshot_matches_reference():
    ref = reference_file()
    if ref is None:
        pytest.skip("reference catalogue not on this machine; the snapshot stands in")
    assert json.loads(SNAPSHOT.read_text()) == parse_reference(ref.read_text())


def test_catalogue_has_nothing_openfoam_rejects():
    """Every catalogue type is in OpenFOAM's list for its family (no invented names)."""
    for family, of_type, _ in entries():
        if family in REFERENCE:
            assert of_type in REFERENCE[family], f"{family}.{of_type} is not an OpenFOAM type"


def test_exclusions_and_implied_have_reasons():
    for key, reason in {**EXCLUDED, **IMPLIED}.items():
        assert len(reason) > 20, key
    for family, of_type in EXCLUDED:
        assert of_type not in REGISTRY.get(family, {}), f"{family}.{of_type} is both"


def test_cone_nozzle_options_are_the_scene_choices():
    def literals(name: str) -> set[str]:
        return set(typing.get_args(ConeNozzleInjection.model_fields[name].annotation))

    assert literals("method") == set(REFERENCE["coneNozzleMethod"])
    assert literals("flow") == set(REFERENCE["coneNozzleFlow"])
