"""The solid fraction measured by the poured-packing check, against lattices of known packing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lptfoam.verify.cases.packing import core_solid_fraction


def test_simple_cubic_lattice_is_pi_over_6():
    # touching spheres on a simple cubic lattice: pi/6 = 0.5236 of the volume (Conway & Sloane)
    d = 1.0
    g = np.arange(0.5, 12.0, 1.0)
    centres = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    phi, top = core_solid_fraction(centres, d, np.zeros(3), np.full(3, 12.0))
    assert top == pytest.approx(12.0)
    assert phi == pytest.approx(math.pi / 6, abs=0.005)


def test_face_centred_cubic_lattice():
    # touching spheres on an fcc lattice: pi / (3 sqrt 2) = 0.7405 (Kepler's bound, Hales 2005)
    a = math.sqrt(2.0)  # cube edge for d = 1
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) * a
    g = np.arange(9) * a
    cells = np.array(np.meshgrid(g, g, g, indexing="ij")).reshape(3, -1).T
    centres = (cells[:, None, :] + basis[None, :, :]).reshape(-1, 3) + 0.5
    hi = np.full(3, 9 * a + 0.5)
    phi, _ = core_solid_fraction(centres, 1.0, np.zeros(3), hi)
    assert phi == pytest.approx(math.pi / (3 * math.sqrt(2)), abs=0.01)


def test_a_bed_too_shallow_for_the_core_is_refused():
    centres = np.array([[5.0, 5.0, 0.5], [6.0, 5.0, 0.5]])
    with pytest.raises(ValueError, match="too shallow"):
        core_solid_fraction(centres, 1.0, np.zeros(3), np.full(3, 10.0))
