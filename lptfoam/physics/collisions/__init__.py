"""Particle-particle and particle-wall collisions: hard sphere, soft sphere, OpenFOAM's law.

:mod:`.hard_sphere` (event times and impulses), :mod:`.soft_sphere` (spring-dashpot and Hertz
contacts, contact times, time steps, a reference integrator) and :mod:`.openfoam`
(pairSpringSliderDashpot / wallSpringSliderDashpot of v1912).  Their public names are
re-exported here.
"""

from lptfoam.physics.collisions.hard_sphere import (
    HardSphereOutcome,
    hard_sphere_collision,
    hard_sphere_collision_time,
    hard_sphere_impulse,
    hard_sphere_wall_collision,
)
from lptfoam.physics.collisions.openfoam import (
    ImpactReference,
    openfoam_alpha_for_restitution,
    openfoam_collision_subcycles,
    openfoam_impact_reference,
    openfoam_min_collision_time,
    openfoam_normal_force,
    openfoam_pair_head_on,
    openfoam_pair_moduli,
    openfoam_restitution,
    openfoam_restitution_estimate,
    openfoam_wall_moduli,
)
from lptfoam.physics.collisions.soft_sphere import (
    HERTZ_CONTACT_TIME_COEFF,
    NormalCollisionResult,
    damping_ratio_from_restitution,
    effective_mass,
    effective_modulus,
    effective_radius,
    hertz_contact_time,
    hertz_stiffness,
    integrate_normal_collision,
    lsd_contact_time,
    lsd_damping_coefficient,
    lsd_max_overlap,
    lsd_stiffness_for_overlap,
    rayleigh_time_step,
    restitution_from_damping_ratio,
    shear_modulus,
    tangential_contact_force,
)

__all__ = [
    "HERTZ_CONTACT_TIME_COEFF",
    "HardSphereOutcome",
    "ImpactReference",
    "NormalCollisionResult",
    "damping_ratio_from_restitution",
    "effective_mass",
    "effective_modulus",
    "effective_radius",
    "hard_sphere_collision",
    "hard_sphere_collision_time",
    "hard_sphere_impulse",
    "hard_sphere_wall_collision",
    "hertz_contact_time",
    "hertz_stiffness",
    "integrate_normal_collision",
    "lsd_contact_time",
    "lsd_damping_coefficient",
    "lsd_max_overlap",
    "lsd_stiffness_for_overlap",
    "openfoam_alpha_for_restitution",
    "openfoam_collision_subcycles",
    "openfoam_impact_reference",
    "openfoam_min_collision_time",
    "openfoam_normal_force",
    "openfoam_pair_head_on",
    "openfoam_pair_moduli",
    "openfoam_restitution",
    "openfoam_restitution_estimate",
    "openfoam_wall_moduli",
    "rayleigh_time_step",
    "restitution_from_damping_ratio",
    "shear_modulus",
    "tangential_contact_force",
]
