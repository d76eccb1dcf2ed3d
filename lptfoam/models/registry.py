"""The catalogue: every family, every type lptfoam writes, and what it leaves out and why."""

from __future__ import annotations

from lptfoam.models import (
    cloud,
    collision,
    distributions,
    forces,
    functions,
    injection,
    mppic,
    walls,
)
from lptfoam.models.base import Family, SubModel

FAMILIES: dict[str, Family] = {f.name: f for f in (
    Family("forces", "subModels.particleForces", "model.drag, model.forces",
           "Selecting particle force", "forces on each parcel: drag, gravity, lift, ..."),
    Family("injection", "subModels.injectionModels.<name>.type", "[[injection]] kind",
           "Selecting injection model", "where, when and how parcels enter"),
    Family("parcelBasis", "injectionModels.<name>.parcelBasisType", "model.parcel_basis",
           None, "how many particles a parcel represents"),
    Family("sizeDistribution", "injectionModels.<name>.sizeDistribution.type",
           "particles.size_distribution", "Selecting distribution model",
           "particle diameters of injected parcels"),
    Family("dispersion", "subModels.dispersionModel", "model.dispersion",
           "Selecting dispersion model", "turbulent dispersion (RAS carrier)"),
    Family("patchInteraction", "subModels.patchInteractionModel", "model.patch_interaction",
           "Selecting patch interaction model", "what parcels do at boundaries"),
    Family("interactionResult", "localInteractionCoeffs.patches.<patch>.type",
           "domain.patches[].particles", None, "the outcome of a parcel hitting a patch"),
    Family("collision", "subModels.collisionModel", "model.collisions",
           "Selecting collision model", "resolved soft-sphere collisions (DPMFoam)"),
    Family("pairModel", "pairCollisionCoeffs.pairModel", "model.contact",
           "Selecting pair model", "particle-particle contact law"),
    Family("wallModel", "pairCollisionCoeffs.wallModel", "model.wall_model",
           "Selecting wall model", "particle-wall contact law"),
    Family("packing", "subModels.packingModel", "model.packing", "Selecting packing model",
           "MPPIC particle stress (packing) treatment"),
    Family("particleStress", "<packing>Coeffs.particleStressModel.type", "model.particle_stress",
           "Selecting particle stress model", "MPPIC particle pressure law"),
    Family("correctionLimiting", "explicitCoeffs.correctionLimitingMethod.type",
           "model.correction_limiting", "Selecting correction limiter",
           "limiter of the explicit packing correction"),
    Family("damping", "subModels.dampingModel", "model.damping", "Selecting damping model",
           "MPPIC velocity damping"),
    Family("isotropy", "subModels.isotropyModel", "model.isotropy", "Selecting isotropy model",
           "MPPIC velocity isotropy"),
    Family("timeScale", "<damping|isotropy>Coeffs.timeScaleModel.type", "model.time_scale",
           "Selecting time scale model", "collision time scale of damping/isotropy"),
    Family("averaging", "solution.averagingMethod", "model.averaging", None,
           "how MPPIC averages parcel quantities onto the mesh"),
    Family("integration", "solution.integrationSchemes.U", "model.integration",
           "Selecting U integration scheme", "time integration of parcel velocity"),
    Family("interpolation", "solution.interpolationSchemes.<U, DUcDt, curlUcDt>",
           "model.interpolation", None, "carrier velocity at the parcel position"),
    Family("sourceTerms", "solution.sourceTerms.schemes.U", "model.source_terms", None,
           "how the momentum source enters the carrier"),
    Family("stochasticCollision", "subModels.stochasticCollisionModel", "(always none)",
           "Selecting stochastic collision model", "stochastic collisions (none only)"),
    Family("surfaceFilm", "subModels.surfaceFilmModel", "(always none)",
           "Selecting surface film model", "surface film (none only)"),
    Family("cloudFunction", "cloudFunctions.<name>.type", "model.cloud_functions",
           "Selecting cloud function", "post-processing run with the cloud"),
    Family("turbulence", "constant/turbulenceProperties[.<phase>]", "fluid.turbulence",
           None, "carrier turbulence model"),
)}  # fmt: skip

_ALL: tuple[type[SubModel], ...] = (
    *forces.DRAG_MODELS, *forces.EXTRA_FORCES,
    *injection.INJECTIONS, *injection.PARCEL_BASES,
    *distributions.SIZE_DISTRIBUTIONS,
    *cloud.DISPERSIONS, *cloud.TURBULENCE, *cloud.INTEGRATIONS, *cloud.INTERPOLATIONS,
    *cloud.SOURCE_SCHEMES, *cloud.FIXED_NONE,
    *walls.PATCH_INTERACTIONS, *walls.OUTCOMES,
    *collision.COLLISIONS, *collision.PAIR_MODELS, *collision.WALL_MODELS,
    *mppic.PACKINGS, *mppic.STRESSES, *mppic.LIMITERS, *mppic.DAMPINGS, *mppic.ISOTROPIES,
    *mppic.TIME_SCALES, *mppic.AVERAGINGS,
    *functions.FUNCTIONS,
)  # fmt: skip

REGISTRY: dict[str, dict[str, type[SubModel]]] = {name: {} for name in FAMILIES}
for _cls in _ALL:
    REGISTRY[_cls.family][_cls.of_type] = _cls

EXCLUDED: dict[tuple[str, str], str] = {
    ("forces", "SRF"): "needs constant/SRFProperties and an SRF (rotating-frame) carrier solver; "
    "none of the three solvers has one",
    ("forces", "paramagnetic"): "needs magneticSusceptibility and a HdotGradH field from an "
    "external magnetic-field calculation",
    ("forces", "nonInertialFrame"): "acts only through the frame's linear/angular velocity and "
    "acceleration fields (constant/linearAcceleration, angularVelocity, ...; only "
    "icoUncoupledKinematicParcelFoam reads them); a scene has no moving-frame input yet, and "
    "without the fields the force is zero",
    ("forces", "interface"): "acts on a free-surface phase-fraction gradient (VoF); these "
    "solvers have one continuous carrier phase, so it has nothing to act on",
    ("injection", "fieldActivatedInjection"): "injects where a user-supplied reference and "
    "threshold field cross; needs external fields and a positions file",
    ("injection", "inflationInjection"): "needs a generationCellSet and inflation cell sets "
    "made by external tools, and a growing-parcel use case",
    ("injection", "injectedParticleInjection"): "replays parcels recorded by another cloud "
    "(its 'cloud' output); needs a previous run's data",
    ("injection", "injectedParticleDistributionInjection"): "replays a distribution recorded "
    "from another cloud; needs a previous run's data",
    ("injection", "kinematicLookupTableInjection"): "needs an external inputFile table of "
    "injector positions, velocities and rates",
    ("injection", "none"): "an injector that injects nothing; a scene has at least one "
    "[[injection]] and none is written for an empty list",
    ("patchInteraction", "multiInteraction"): "chains several whole-domain models; every "
    "per-patch combination lptfoam offers is written more directly as localInteraction",
    ("cloudFunction", "facePostProcessing"): "needs faceZones; a blockMesh box has none "
    "(use particleCollector on a polygon instead)",
    ("turbulence", "LES"): "an LES carrier needs resolved inflow turbulence and fine meshes; "
    "OpenFOAM's dispersion models only read RAS k and epsilon",
    ("turbulence", "Smagorinsky"): "LES model; see turbulence.LES",
    ("turbulence", "kEqn"): "LES model; see turbulence.LES",
    **{
        ("transportModel", name): "the carrier is Newtonian by design of the scene (one density, "
        "one viscosity); non-Newtonian carriers are out of scope"
        for name in (
            "ArrheniusBirdCarreau",
            "ArrheniusCasson",
            "ArrheniusCrossPowerLaw",
            "ArrheniusHerschelBulkley",
            "ArrheniusNewtonian",
            "BirdCarreau",
            "Casson",
            "CrossPowerLaw",
            "HerschelBulkley",
            "powerLaw",
            "strainRateFunction",
        )
    },
    ("heatTransfer", "*"): "kinematic clouds do not read heatTransferModel (any value is "
    "accepted); thermal clouds are out of scope",
    ("decomposition", "*"): "mesh decomposition is not a cloud sub-model; lptfoam writes method "
    "simple (scotch, metis and kahip are stubs in Debian's v1912; the others need user input)",
}


IMPLIED: dict[tuple[str, str], str] = {
    ("transportModel", "Newtonian"): "always written (transportProperties)",
    ("turbulence", "RAS"): "simulationType of every RAS model (kEpsilon, kOmegaSST, realizableKE)",
    ("turbulence", "Stokes"): "the laminar stress model OpenFOAM selects for 'laminar'",
    ("coneNozzleMethod", "point"): "coneNozzleInjection method (scene: method)",
    ("coneNozzleMethod", "disc"): "coneNozzleInjection method (scene: method)",
    ("coneNozzleMethod", "movingPoint"): "coneNozzleInjection method (scene: method)",
    ("coneNozzleFlow", "constantVelocity"): "coneNozzleInjection flowType (scene: flow)",
    ("coneNozzleFlow", "pressureDrivenVelocity"): "coneNozzleInjection flowType (scene: flow)",
    ("coneNozzleFlow", "flowRateAndDischarge"): "coneNozzleInjection flowType (scene: flow)",
}
"""Types lptfoam writes that are options of another entry rather than entries of their own."""


def covered(family: str, of_type: str) -> str | None:
    """Why ``of_type`` is accounted for: 'catalogue', 'implied: ...' or 'excluded: ...'."""
    if of_type in REGISTRY.get(family, {}):
        return "catalogue"
    if (family, of_type) in IMPLIED:
        return "implied: " + IMPLIED[(family, of_type)]
    for key in ((family, of_type), (family, "*")):
        if key in EXCLUDED:
            return "excluded: " + EXCLUDED[key]
    return None


def families() -> list[str]:
    return list(FAMILIES)


def types(family: str) -> list[str]:
    return list(REGISTRY[family])


def get(family: str, of_type: str) -> type[SubModel]:
    """The catalogue class for ``of_type`` in ``family``; KeyError lists the valid names."""
    try:
        return REGISTRY[family][of_type]
    except KeyError:
        if family not in REGISTRY:
            raise KeyError(f"unknown family {family!r} (families: {', '.join(FAMILIES)})") from None
        raise KeyError(
            f"unknown {family} type {of_type!r} (valid: {', '.join(REGISTRY[family])})"
        ) from None


def entries() -> list[tuple[str, str, type[SubModel]]]:
    """Every (family, type, class) of the catalogue, in family order."""
    return [(f, t, c) for f, by_type in REGISTRY.items() for t, c in by_type.items()]


def proof_text(cls: type[SubModel]) -> str | None:
    """The text a solver log must contain to prove ``cls`` was constructed."""
    if cls.proof is not None:
        return cls.proof
    sel = FAMILIES[cls.family].selecting
    return None if sel is None else f"{sel} {cls.of_type}"
