"""``lptfoam converge``: an error bar on every result and the cheapest setting within a tolerance.

Around the advisor's plan of a scene, ladders of the numerical settings (time step, particles
per parcel, box mesh) and seeds run through the sweep engine; per metric the discretisation
band (Celik et al. 2008 / Roache's GCI, :mod:`lptfoam.physics.convergence`), the seed scatter
and the cost give the cheapest setting whose total error is within the tolerance.

Modules, bottom to top: :mod:`.tomlout` (writing TOML), :mod:`.metrics` (names, defaults,
values), :mod:`.ladders` (the design), :mod:`.analysis` (estimates, candidates, the choice),
:mod:`.study` (through the sweep engine), :mod:`.outputs` (converge.json, tuned.toml,
converge.html) and :mod:`.cli`. Method and limits: ``docs/converge.md``.
"""
