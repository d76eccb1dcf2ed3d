"""Error estimates for a result: a ladder of numerical settings and a set of seeds.

:mod:`.ladder` (the discretisation error of a ladder: Celik et al. 2008 and Roache's GCI),
:mod:`.seeds` (the scatter over seeds: Student-t interval, computed without scipy) and
:mod:`.budget` (the total error of one setting: the root sum of squares of its bands).  Their
public names are re-exported here.
"""

from lptfoam.physics.convergence.budget import ErrorBudget, error_budget
from lptfoam.physics.convergence.ladder import (
    SAFETY_FACTOR,
    SAFETY_FACTOR_TWO_LEVELS,
    LadderEstimate,
    ladder_estimate,
    observed_order,
)
from lptfoam.physics.convergence.seeds import (
    SeedStatistics,
    above_seed_noise,
    regularized_incomplete_beta,
    seed_statistics,
    student_t_cdf,
    student_t_quantile,
)

__all__ = [
    "SAFETY_FACTOR",
    "SAFETY_FACTOR_TWO_LEVELS",
    "ErrorBudget",
    "LadderEstimate",
    "SeedStatistics",
    "above_seed_noise",
    "error_budget",
    "ladder_estimate",
    "observed_order",
    "regularized_incomplete_beta",
    "seed_statistics",
    "student_t_cdf",
    "student_t_quantile",
]
