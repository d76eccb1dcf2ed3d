"""The advisor warns about physics a kinematic cloud leaves out, against published numbers
(issue 16, item 6)."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import pytest

from lptfoam.advisor.advise import advise
from lptfoam.scene import parse_scene

CASES = Path(__file__).resolve().parents[2] / "cases"


def duct(diameter: float, **fluid: float):
    data = tomllib.loads((CASES / "aerosol-duct.toml").read_text())
    data["particles"]["diameter"] = diameter
    data["fluid"].update(fluid)
    return advise(parse_scene(data, "duct"))


def still_box(diameter: float, **fluid: float):
    """The duct closed into a box of still carrier, filled at volume fraction 1e-7."""
    data = tomllib.loads((CASES / "aerosol-duct.toml").read_text())
    data["particles"]["diameter"] = diameter
    data["fluid"].update(velocity=[0.0, 0.0, 0.0], **fluid)
    for patch in data["domain"]["patches"]:
        patch.update(kind="wall", particles="stick")
        patch.pop("velocity", None)
    data["injection"] = [{"kind": "fill", "region": {"min": [0.0, 0.0, 0.0],
                                                     "max": [0.2, 0.05, 0.05]},
                          "volume_fraction": 1e-7}]  # fmt: skip
    return advise(parse_scene(data, "box"))


def topics(plan) -> set[str]:
    return {w.topic for w in plan.warnings}


def test_slip_of_a_1_um_particle_in_air_matches_hinds():
    # Hinds (1999) Aerosol Technology, Table A.11: C_c = 1.168 at 1.0 um in air at 20 C, 1 atm
    # (mean free path 0.0665 um); the scene's air: mu 1.8e-5 Pa s, rho 1.2 kg/m3
    plan = duct(1.0e-6)
    assert plan.q("cunningham_slip") == pytest.approx(1.168, rel=0.01)
    (w,) = [w for w in plan.warnings if w.topic == "slip"]
    assert "C_c threshold 1.01" in w.message and "Davies (1945)" in w.source


def test_no_slip_warning_for_the_20_um_duct():
    # Hinds Table A.11: C_c = 1.008 at 20 um, below the 1 % drag error that is reported
    plan = duct(2.0e-5)
    assert plan.q("cunningham_slip") == pytest.approx(1.008, abs=0.002)
    assert "slip" not in topics(plan) and "brownian" not in topics(plan)


def test_brownian_motion_of_a_settling_nanoparticle():
    # a 0.1 um sphere in still air: Hinds Table A.11 gives D = 6.75e-10 m2/s (with slip); the
    # plan compares it with Stokes settling (no slip), u_t = rho_p d^2 g / (18 mu)
    plan = still_box(1.0e-7)
    u_t = 2500.0 * 1e-14 * 9.81 / (18 * 1.8e-5)
    pe = u_t * 1e-7 / 6.75e-10 * (1.81e-5 / 1.8e-5)  # Hinds' D is for mu = 1.81e-5 Pa s
    assert plan.q("brownian_peclet") == pytest.approx(pe, rel=0.05)
    assert "brownian" in topics(plan)


def test_cohesion_of_a_dense_fine_glass_powder():
    # van der Waals force of two 10 um glass spheres at contact, F = A d / (24 z0^2) with the
    # Hamaker constant of fused quartz 6.3e-20 J (Israelachvili, Intermolecular and Surface
    # Forces) and z0 = 0.4 nm, against the weight rho_p pi d^3 g / 6
    data = tomllib.loads((CASES / "collision-box.toml").read_text())
    data["particles"]["diameter"] = 1.0e-5
    data.get("model", {}).pop("parcels_per_cell", None)
    plan = advise(parse_scene(data, "powder"))
    d, rho = 1.0e-5, data["particles"]["density"]
    bond = 6.3e-20 * d / (24 * 0.4e-9**2) / (rho * math.pi * d**3 / 6 * 9.81)
    assert plan.q("granular_bond") == pytest.approx(bond, rel=1e-3)
    # Geldart (1973): group C (cohesive) below ~30 um in a gas
    (w,) = [w for w in plan.warnings if w.topic == "cohesion"]
    assert "Geldart (1973)" in w.source


def test_no_cohesion_warning_for_the_settling_column():
    # 0.3 mm glass beads fluidize and settle freely (Geldart group B), although the
    # smooth-sphere Bond number of 0.3 mm beads exceeds 1
    plan = advise(parse_scene(tomllib.loads((CASES / "settling-column.toml").read_text()), "c"))
    assert plan.q("granular_bond") > 1.0 and "cohesion" not in topics(plan)


def test_no_cohesion_warning_for_2_mm_beads_and_nothing_in_a_liquid():
    box = advise(parse_scene(tomllib.loads((CASES / "collision-box.toml").read_text()), "box"))
    assert "cohesion" not in topics(box) and box.q("granular_bond") < 1.0
    water = duct(1.0e-6, density=998.0, viscosity=1.0e-3)
    assert not {"slip", "brownian", "cohesion"} & topics(water)
    assert "cunningham_slip" not in water.quantities


def test_brownian_motion_of_a_colloid_in_water():
    # 0.2 um glass in water, no slip in a liquid: D = k T / (3 pi mu d) = 1.380649e-23 293.15 /
    # (3 pi 1e-3 2e-7) = 2.147e-12 m2/s (Stokes-Einstein); settling u_t = (rho_p - rho_f) g d^2 /
    # (18 mu) = 1500 9.81 4e-14 / 1.8e-2 = 3.27e-8 m/s, Pe = u_t d / D = 0.0030
    plan = duct(2.0e-7, density=1000.0, viscosity=1.0e-3)
    data = tomllib.loads((CASES / "aerosol-duct.toml").read_text())
    assert data["fluid"]["velocity"][0] == 1.0  # the duct's stream: Pe from 1 m/s, not u_t
    d_b = 1.380649e-23 * 293.15 / (3 * math.pi * 1e-3 * 2e-7)
    assert plan.q("brownian_peclet") == pytest.approx(1.0 * 2e-7 / d_b, rel=1e-3)
    assert "brownian" not in topics(plan)  # advected at 1 m/s: Pe = 93


def test_brownian_motion_of_a_settling_colloid_in_still_water():
    # the same 0.2 um glass in still water: Pe = u_t d / D with Stokes settling (hand numbers
    # above): 3.27e-8 2e-7 / 2.147e-12 = 0.0030, far below 10: warned
    plan = still_box(2.0e-7, density=1000.0, viscosity=1.0e-3)
    u_t = 1500.0 * 9.81 * 4e-14 / (18 * 1e-3)
    d_b = 1.380649e-23 * 293.15 / (3 * math.pi * 1e-3 * 2e-7)
    assert plan.q("brownian_peclet") == pytest.approx(u_t * 2e-7 / d_b, rel=0.02)
    assert "brownian" in topics(plan)
