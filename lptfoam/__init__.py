"""lptfoam: a particle-laden flow scene -> a real OpenFOAM Lagrangian case -> run -> report."""

__version__ = "0.1.0"
