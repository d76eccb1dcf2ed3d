"""Parameter sweeps: many cases from one sweep file, run locally or as Slurm job arrays.

A sweep file (TOML)::

    name = "settling-dt"
    scene = "../settling-column.toml"      # base scene (relative to this file), or a [scene] table

    [set]                                  # changes applied to every case
    "run.end_time" = 0.02

    [axes.dt]                              # a swept parameter: a scene field ...
    field = "run.time_step"
    values = [1e-4, 3e-4, 1e-3]            # or linspace / logspace = [first, last, count]

    [axes.scheme]
    field = "model.integration"
    values = ["Euler", "analytical"]

    [axes.maxco]                           # ... or a raw entry of the generated case
    field = "foam:constant/kinematicCloudProperties:solution/maxCo"
    values = [0.3]

    [derived.steps]                        # computed from the axes (safe arithmetic only)
    expr = "0.02 / dt"

    [[design]]                             # optional; default: the grid of all axes
    kind = "grid"                          # grid | zip | list | random | lhs
    axes = ["dt", "scheme"]                # random/lhs: samples = N, seed = S, axes with range

    [metrics]                              # paths into the case's metrics.json, or formulas
    w_end = "series.mean_velocity[-1][2]"
    drop = { expr = "q.terminal_velocity * 0.02" }

    [reference]                            # optional: errors, Pareto front, cheapest setting
    metric = "w_end"
    case = { dt = "min", scheme = "analytical" }   # or value = 1.23, or expr = "..."
    tolerance = 0.01
    cost = "cpu_time"                      # wall_time | solver_time | cpu_time | core_time

    [execution]
    n_procs = 1                            # the one number for decomposition and scheduler

    [slurm]
    partition = "debug"
    time = "00:10:00"
    throttle = 4

Field paths are dotted scene paths (``particles.diameter``, ``injection[0].volume_fraction``,
``domain.patches[inlet].velocity``), ``foam:FILE:KEY/SUBKEY`` for a raw OpenFOAM entry (only an
existing keyword, only values the case formatter accepts), or ``n_procs``. Every case is built
through :func:`lptfoam.scene.parse_scene` before any case is written.

Modules: :mod:`.spec` (file), :mod:`.design`, :mod:`.cases` (variants, names, writing),
:mod:`.store` (SQLite), :mod:`.sweepdir` (folder layout, collect), :mod:`.task` (one case),
:mod:`.local` and :mod:`.slurm` (backends), :mod:`.analysis` (errors, Pareto, report, CSV),
:mod:`.cli` (``lptfoam sweep ...``).
"""

from lptfoam.sweep.spec import SweepError, load_sweep, parse_sweep

__all__ = ["SweepError", "load_sweep", "parse_sweep"]
