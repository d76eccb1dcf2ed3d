"""lptfoam: turn a particle-laden flow scene into a real OpenFOAM Lagrangian case, run it, report it."""

__version__ = "0.1.0"
