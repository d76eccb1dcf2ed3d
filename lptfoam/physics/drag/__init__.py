"""Drag laws for Lagrangian particles, written so that each can be compared with OpenFOAM.

:mod:`.base` (the interface every law answers: C_d Re, C_d, the drag factor, OpenFOAM's Sp,
the force, beta; the pressure-gradient convention), :mod:`.laws` (the laws and OpenFOAM's
names for them), :mod:`.balances` (terminal and minimum-fluidisation velocities, the Ergun
pressure gradient) and :mod:`.polydisperse`.  Their public names are re-exported here.
"""

from lptfoam.physics.drag.balances import (
    ergun_minimum_fluidization_velocity,
    ergun_pressure_gradient,
    terminal_velocity,
    wen_yu_minimum_fluidization_velocity,
)
from lptfoam.physics.drag.base import (
    DragLaw,
    check_alpha_c,
    clip_alpha_c,
)
from lptfoam.physics.drag.laws import (
    OPENFOAM_DRAG_LAWS,
    Ergun,
    ErgunWenYu,
    HaiderLevenspiel,
    IrregularParticleDrag,
    KochHill,
    NonSphereDrag,
    PlessisMasliyah,
    SchillerNaumann,
    SphereDrag,
    TranCongDrag,
    WenYu,
    drag_law_from_openfoam,
)
from lptfoam.physics.drag.polydisperse import (
    mass_fractions,
    polydisperse_correction,
    polydisperse_drag_factors,
    polydisperse_mean_diameter,
)

__all__ = [
    "OPENFOAM_DRAG_LAWS",
    "DragLaw",
    "Ergun",
    "ErgunWenYu",
    "HaiderLevenspiel",
    "IrregularParticleDrag",
    "KochHill",
    "NonSphereDrag",
    "PlessisMasliyah",
    "SchillerNaumann",
    "SphereDrag",
    "TranCongDrag",
    "WenYu",
    "check_alpha_c",
    "clip_alpha_c",
    "drag_law_from_openfoam",
    "ergun_minimum_fluidization_velocity",
    "ergun_pressure_gradient",
    "mass_fractions",
    "polydisperse_correction",
    "polydisperse_drag_factors",
    "polydisperse_mean_diameter",
    "terminal_velocity",
    "wen_yu_minimum_fluidization_velocity",
]
