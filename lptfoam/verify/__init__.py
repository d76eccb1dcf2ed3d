"""``lptfoam verify``: built-in verification cases run through the real OpenFOAM solvers.

:mod:`~lptfoam.verify.cases` (one module per case and their registry; references in anchors.md
section 3),
:mod:`~lptfoam.verify.compare` (the advisor's plan against an everything-on plan),
:mod:`~lptfoam.verify.core` (rows, convergence studies, case set-up, log reading),
:mod:`~lptfoam.verify.report` (table, docs/verification.md),
:mod:`~lptfoam.verify.plots` (the plots), :mod:`~lptfoam.verify.record` (verification.json) and
:mod:`~lptfoam.verify.cli` (the click command).
"""

from lptfoam.verify.core import Outcome, Row, Study, StudyPoint

__all__ = ["Outcome", "Row", "Study", "StudyPoint"]
