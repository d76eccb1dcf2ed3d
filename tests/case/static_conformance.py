"""Static conformance of a generated case to one OpenFOAM version, from its catalogue alone.

For the versions that cannot run here: every dictionary parses with foamlib; every type name in
the cloud dictionary, the turbulence dictionary, ``0/`` boundary conditions, decomposeParDict
and controlDict is one that version has (``openfoam-<version>-types.json``, the ``solvers`` and
``patchFields`` of ``-keywords.json``); every typed dictionary (merged with its ``<type>Coeffs``
/ ``<type>Distribution``) holds every keyword its type reads without a default, and no keyword
its type does not read at all. The facts on file names below are the version's own (the source
files are named in docs/openfoam-versions.md), written here independently of the case writer.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from functools import lru_cache
from typing import Any

from foamlib import FoamFile

from lptfoam.foam.versions import ESI, Version, keywords, types

#: keywords a type reads that the catalogue's lexical scan does not attribute to it, each with
#: the source line that reads it
READ_BY_MEMBERS = {
    # collector_(coeffDict(), mesh): dict.readIfPresent("patches", ...), else "faceZones"
    ("cloudFunction", "particlePostProcessing"): {"patches", "faceZones"},  # v2306+
}  # cloudFunctionObjectTools.C@OpenFOAM-v2306
#: keywords written though never read, kept on purpose: v1912 ... v2106 cases keep the
#: ``alphaMax`` icoUncoupledKinematicParcelFoam never reads, so that v1912's output stays as
#: it was (lptfoam.case.dialect); a harmless extra, not a missing keyword
KEPT_UNREAD = {
    ("icoUncoupledKinematicParcelFoam", "alphaMax"): ("v1912", "v2006", "v2012", "v2106"),
}

#: choices inside an injection type that the catalogues list as families of their own
_OPTIONS = (("coneNozzleMethod", "injectionMethod"), ("coneNozzleFlow", "flowType"))
_SLOTS = {
    "dispersionModel": "dispersion", "patchInteractionModel": "patchInteraction",
    "stochasticCollisionModel": "stochasticCollision", "surfaceFilmModel": "surfaceFilm",
    "packingModel": "packing", "dampingModel": "damping", "isotropyModel": "isotropy",
    "collisionModel": "collision",
}  # fmt: skip


def cloud_file(v: Version) -> str:
    """ESI: ``<cloud>Properties`` of the solver's default cloud; Foundation: ``cloudProperties``
    (``parcelCloudList.C@version-12``: ``defaultCloudName("cloud")``)."""
    return "kinematicCloudProperties" if v.fork == ESI else "cloudProperties"


def turbulence_file(v: Version) -> str:
    """``turbulenceModel.C@OpenFOAM-v2412``; ``momentumTransportModel.C@version-9..12``."""
    return "turbulenceProperties" if v.fork == ESI else "momentumTransport"


def carrier_file(v: Version) -> str:
    """``DPMFoam/createFields.H@ESI``; ``denseParticleFoam/createFields.H@version-9`` reads
    transportProperties, 10 on physicalProperties."""
    return "physicalProperties" if v.fork != ESI and v.number >= 10 else "transportProperties"


def _coeff_dicts(v: Version, name: str) -> tuple[str, ...]:
    """The sub-dictionaries a type's keywords may sit in. decomposeParDict: ESI reads
    ``coeffs`` or ``<method>Coeffs``, the Foundation only ``<method>Coeffs``."""
    extra = ("coeffs",) if v.fork == ESI else ()
    return (f"{name}Coeffs", f"{name}Distribution", *extra)


class Checker:
    """The problems of one case against one version (``problems`` empty: conformant)."""

    def __init__(self, version: Version) -> None:
        self.v = version
        self.types = types(version)
        kw = keywords(version)
        self.kw = kw["keywords"]
        self.patch_fields = set(kw["patchFields"])
        self.solvers = set(kw["solvers"])
        self.selectors = kw["selectors"]
        self.problems: list[str] = []
        self.names_checked = 0

    def bad(self, where: str, msg: str) -> None:
        self.problems.append(f"{self.v.name}: {where}: {msg}")

    # ------------------------------------------------------------------ typed dictionaries

    def known_type(self, where: str, family: str, name: Any) -> bool:
        self.names_checked += 1
        if str(name) not in self.types.get(family, ()):
            self.bad(where, f"{family} type {name!r} is not in OpenFOAM {self.v.label}")
            return False
        return True

    def typed(self, where: str, family: str, name: str, node: Any, extra: set[str] = frozenset()):
        """``node`` is a ``family`` dictionary of type ``name``: its name and its keywords."""
        if family != "cloud" and not self.known_type(where, family, name):
            return
        entry = self.kw.get(family, {}).get(name)
        if entry is None or not isinstance(node, Mapping):
            return
        merged = dict(node)
        subs = _coeff_dicts(self.v, name)
        for sub in subs:
            if isinstance(node.get(sub), Mapping):
                merged.update(node[sub])
        known = {*entry["required"], *entry["conditional"], *entry["optional"], "type", *subs}
        known |= extra | READ_BY_MEMBERS.get((family, name), set())
        for sel in self.selectors.values():  # keys of the models this one selects
            for key in (*sel["required"], *sel["conditional"], *sel["optional"]):
                if key in merged and key != "type":
                    known |= {key, f"{merged[key]}Coeffs"}
        for key in merged:
            if key not in known:
                self.bad(where, f"{family} {name} does not read {key!r}")
        for key in entry["required"]:
            if key not in merged:
                self.bad(where, f"{family} {name} needs {key!r}")

    # ------------------------------------------------------------------ files

    def cloud(self, d: Mapping[str, Any], app: str, solver_keys: set[str]) -> None:
        if "cloudType" in self.types:  # Foundation: the cloud's own type selects it
            self.known_type("type", "cloudType", d.get("type"))
        sol = dict(d["solution"])
        averaging = sol.pop("averagingMethod", None)
        self.typed("solution", "cloud", "solution", sol)
        for key, scheme in sol["interpolationSchemes"].items():
            self.known_type(f"interpolationSchemes.{key}", "interpolation", scheme)
        self.known_type("integrationSchemes.U", "integration", sol["integrationSchemes"]["U"])
        u = sol["sourceTerms"]["schemes"].get("U")
        if u is not None:
            self.known_type("sourceTerms.schemes.U", "sourceTerms", str(u[0]))
        if averaging is not None:
            self.known_type("solution.averagingMethod", "averaging", averaging)
        cp = dict(d["constantProperties"])
        for key in solver_keys & set(cp):  # read by the solver itself (ESI: alphaMax)
            cp.pop(key)
        for (solver, key), kept in KEPT_UNREAD.items():
            if app == solver and self.v.name in kept:
                cp.pop(key, None)
        sub = d["subModels"]
        colliding = sub.get("collisionModel", "none") != "none"
        if colliding:
            for key in self.kw["cloud"]["collidingConstantProperties"]["required"]:
                if key not in cp:
                    self.bad("constantProperties", f"a colliding cloud needs {key!r}")
                cp.pop(key, None)
        self.typed("constantProperties", "cloud", "constantProperties", cp)
        for force, coeffs in (sub.get("particleForces") or {}).items():
            node = coeffs if isinstance(coeffs, Mapping) else {}
            self.typed(f"particleForces.{force}", "forces", force, node)
        for name, inj in (sub.get("injectionModels") or {}).items():
            self.typed(f"injectionModels.{name}", "injection", inj["type"], inj)
            if "parcelBasisType" in inj:
                basis = inj["parcelBasisType"]
                self.known_type(f"{name}.parcelBasisType", "parcelBasis", basis)
            if "uniformParcelSize" in inj:
                size = inj["uniformParcelSize"]
                self.known_type(f"{name}.uniformParcelSize", "uniformParcelSize", size)
            sd = inj["sizeDistribution"]
            self.typed(f"{name}.sizeDistribution", "sizeDistribution", sd["type"], sd)
            for fam, key in _OPTIONS:
                if key in inj and fam in self.types:
                    self.known_type(f"{name}.{key}", fam, inj[key])
        for key, family in _SLOTS.items():
            if key in sub:
                self._slot(sub, key, family)
        for name, fn in (d.get("cloudFunctions") or {}).items():
            self.typed(f"cloudFunctions.{name}", "cloudFunction", fn["type"], fn)

    def _slot(self, sub: Mapping[str, Any], key: str, family: str) -> None:
        name = sub[key]
        coeffs = sub.get(f"{name}Coeffs", {})
        self.typed(f"subModels.{key}", family, name, coeffs)
        if family == "packing" and coeffs:
            ps = coeffs["particleStressModel"]
            self.typed("particleStressModel", "particleStress", ps["type"], ps)
            if "correctionLimitingMethod" in coeffs:
                cl = coeffs["correctionLimitingMethod"]
                self.typed("correctionLimitingMethod", "correctionLimiting", cl["type"], cl)
        if family in ("damping", "isotropy") and coeffs:
            ts = coeffs["timeScaleModel"]
            self.typed("timeScaleModel", "timeScale", ts["type"], ts)
        if name == "pairCollision":
            for slot in ("pairModel", "wallModel"):
                model = coeffs[slot]
                node = dict(coeffs.get(f"{model}Coeffs", {}))
                if slot == "wallModel" and model == "wallLocalSpringSliderDashpot":
                    # per-patch sub-dictionaries, named after the patches
                    node = {k: v for k, v in node.items() if not isinstance(v, Mapping)}
                self.typed(f"pairCollisionCoeffs.{slot}", slot, model, node)
        if name == "localInteraction":
            for _, patch in coeffs["patches"]:
                self.known_type("localInteraction.patches", "interactionResult", patch["type"])
        if name == "standardWallInteraction":
            self.known_type("standardWallInteraction", "interactionResult", coeffs["type"])

    def turbulence(self, d: Mapping[str, Any]) -> None:
        sim = d["simulationType"]
        if sim == "laminar":
            self.typed("simulationType", "turbulence", "laminar", {})
            return
        self.typed("simulationType", "turbulence", sim, d[sim])
        model = d[sim].get("model", d[sim].get("RASModel"))
        self.known_type(f"{sim}.model", "turbulence", model)

    def fields(self, name: str, d: Mapping[str, Any]) -> None:
        for patch, entry in d["boundaryField"].items():
            self.names_checked += 1
            if entry["type"] not in self.patch_fields:
                self.bad(f"{name}.{patch}", f"boundary type {entry['type']!r} is not known")

    def application(self, where: str, control: Mapping[str, Any]) -> str:
        """The solver controlDict starts (a foamRun module by its ``solver`` entry)."""
        app = control["application"]
        app = control["solver"] if app == "foamRun" else app
        self.names_checked += 1
        if app not in self.solvers and app != "simpleFoam":
            self.bad(where, f"solver {app!r} is not in OpenFOAM {self.v.label}")
        if app == "simpleFoam" and self.v.fork != ESI and self.v.number >= 11:
            self.bad(where, "simpleFoam is gone from Foundation 11 (use incompressibleFluid)")
        return app

    def decomposition(self, d: Mapping[str, Any]) -> None:
        method = d.get("decomposer", d.get("method"))
        self.typed("decomposeParDict", "decomposition", method, d)


_VERSION_COMMENT = re.compile(r"^  Written by lptfoam for OpenFOAM \S+$", re.M)


@lru_cache(maxsize=4096)
def _parse(text: str) -> Any:
    return FoamFile.loads(text, include_header=True)


def parse(text: str) -> Any:
    """foamlib's reading of ``text``; once for files that differ only in the version comment
    (the checker never changes what it reads)."""
    return _parse(_VERSION_COMMENT.sub("", text))


def check_files(version: Version, files: Mapping[str, str]) -> Checker:
    """Check the case ``files`` (relative path -> text, as the writer writes them)."""
    c = Checker(version)
    parsed = {}
    for rel, text in files.items():
        if rel in ("Allrun", "Allpre") or "Positions" in rel:
            continue
        try:
            parsed[rel] = parse(text)
        except Exception as err:  # foamlib's parse errors have no common base class
            c.bad(rel, f"does not parse with foamlib: {err}")
    if c.problems:
        return c
    app = c.application("system/controlDict", parsed["system/controlDict"])
    solver = c.kw["solver"].get(app, {"required": []})
    solver_keys = set(solver["required"])
    cloud = f"constant/{cloud_file(version)}"
    if cloud not in parsed:
        c.bad("constant", f"{version.label} reads the cloud from {cloud}, which is missing")
    else:
        c.cloud(parsed[cloud], app, solver_keys)
    carrier = parsed.get(f"constant/{carrier_file(version)}")
    if carrier is None:
        c.bad("constant", f"{carrier_file(version)} is missing")
    fv_solvers = parsed["system/fvSolution"].get("solvers", {}) or {}
    for key in solver_keys - {"constantProperties"}:
        where = [
            cloud in parsed and key in parsed[cloud]["constantProperties"],
            carrier is not None and key in carrier,
            any(isinstance(s, Mapping) and key in s for s in fv_solvers.values()),
        ]
        if not any(where):
            c.bad(app, f"the solver reads {key!r}, written nowhere")
    if "incompressibleFluid" in (app, parsed["system/controlDict"].get("subSolver")):
        for name in ("p", "U"):  # MUST_READ in incompressibleFluid.C@version-11, -12
            if f"0/{name}" not in parsed:
                c.bad("0", f"incompressibleFluid reads 0/{name}, which is missing")
    turb = [r for r in parsed if r.startswith(f"constant/{turbulence_file(version)}")]
    if not turb:
        c.bad("constant", f"no {turbulence_file(version)} file")
    for rel in turb:
        c.turbulence(parsed[rel])
    for rel, d in parsed.items():
        if rel.startswith(("0/", "precursor/0/")):
            c.fields(rel, d)
    if "system/decomposeParDict" in parsed:
        c.decomposition(parsed["system/decomposeParDict"])
    if "precursor/system/controlDict" in parsed:
        c.application("precursor/system/controlDict", parsed["precursor/system/controlDict"])
    return c
