"""Oblique impact: Maw-Barber-Fawcett via MDR, and OpenFOAM v1912's tangential law."""

from __future__ import annotations

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest

from lptfoam.physics import collisions as co
from lptfoam.physics import oblique_impact as ob

GLASS_NU = 0.35
KAPPA = ob.mindlin_stiffness_ratio(5e6, GLASS_NU)  # 2 (1 - nu)/(2 - nu) = 0.78788
CHI = ob.mbf_chi(KAPPA)  # 7 kappa / 4 = 1.37879


def test_mindlin_ratio_one_material_and_rigid_wall():
    # Mindlin (1949): k_t/k_n = 2 (1 - nu)/(2 - nu) for one material; a rigid wall gives the
    # same ratio (both E* and G* lose the same factor 2)
    assert ob.mindlin_stiffness_ratio(5e6, GLASS_NU) == pytest.approx(2 * 0.65 / 1.65, rel=1e-12)
    assert ob.mindlin_stiffness_ratio(5e6, GLASS_NU, math.inf) == pytest.approx(KAPPA, rel=1e-12)


def test_mindlin_ratio_two_materials_by_hand():
    # alumina (380 GPa, 0.23) on soda-lime glass (70 GPa, 0.25), Di Renzo & Di Maio's case:
    # 1/E* = 0.9471/380e9 + 0.9375/70e9 = 1.5885e-11; 1/G* = 2 (1.23)(1.77)/380e9 +
    # 2 (1.25)(1.75)/70e9 = 7.3963e-11; kappa = 4 (7.3963e-11)^-1 / (1.5885e-11)^-1 = 0.85908
    assert ob.mindlin_stiffness_ratio(380e9, 0.23, 70e9, 0.25) == pytest.approx(0.85908, rel=1e-4)


def test_chi_of_maw_barber_fawcett_disc():
    # MBF (1976): chi = 1.2558 for a thin diametral slice (R^2/k^2 = 2) at nu = 0.28
    kappa = ob.mindlin_stiffness_ratio(1.0, 0.28)
    assert ob.mbf_chi(kappa, inertia=0.5) == pytest.approx(1.2558, abs=1e-4)


@pytest.mark.parametrize("psi1", [4.8, 7.2, 15.0])
def test_mbf_gross_slip_is_coulomb(psi1):
    # MBF / Di Renzo & Di Maio (2004): Psi1 >= 4 chi - 1 slides throughout, Psi2 = Psi1 - 4 chi
    assert ob.mbf_oblique_impact(psi1, KAPPA) == pytest.approx(psi1 - 4 * CHI, abs=5e-3)
    assert ob.mbf_gross_slip(psi1, CHI) == pytest.approx(psi1 - 4 * CHI, rel=1e-12)


def test_mbf_gross_slip_begins_at_4chi_minus_1():
    # at the boundary of gross slip MBF's Psi2 = -1
    assert ob.mbf_oblique_impact(4 * CHI - 1, KAPPA) == pytest.approx(-1.0, abs=0.01)


def test_mbf_reverses_at_low_incidence_for_the_disc():
    # MBF (1976) fig. 1, the disc (chi = 1.2558): "Psi2 is negative for low values of Psi1"
    kappa = ob.mindlin_stiffness_ratio(1.0, 0.28)
    for psi1 in (0.3, 0.6, 1.0, 2.0, 3.0):
        assert ob.mbf_oblique_impact(psi1, kappa, inertia=0.5) < 0.0


@pytest.mark.parametrize("frac", [0.1, 0.4, 0.8, 1.0, 1.5])
def test_mdr_springs_reproduce_cattaneo_mindlin(frac):
    # Johnson (1985) eq. 7.31: F_t / (mu F_n) = 1 - (1 - u/u_s)^(3/2), u_s = mu delta / kappa
    delta = 0.01
    u = frac * delta / KAPPA
    expected = 1.0 - (1.0 - min(frac, 1.0)) ** 1.5
    assert ob.mdr_tangential_loading(delta, u, KAPPA) == pytest.approx(expected, abs=1e-5)


def test_rebound_of_a_sliding_sphere_by_hand():
    # Coulomb sliding throughout: V_t2 = V_t1 - mu (1 + e) V_n1, so at 80 degrees and mu 0.3
    # V_t2/V_t1 = 1 - 0.6 cot(80) = 0.89420; rebound angle atan(0.89420 tan 80) = 78.85 deg
    th = math.radians(80.0)
    psi1 = ob.normalised_angle(math.sin(th), math.cos(th), 0.3, KAPPA)
    rb = ob.rebound_from_psi(80.0, ob.mbf_gross_slip(psi1, CHI), KAPPA, 0.3)
    assert rb.tangential_ratio == pytest.approx(1 - 0.6 / math.tan(th), rel=1e-12)
    assert rb.rebound_angle == pytest.approx(
        math.degrees(math.atan(0.89420 * math.tan(th))), abs=1e-3
    )


def test_openfoam_sliding_friction_sawtooth_by_hand():
    # one step reaches the limit: Coulomb; k v h = mu N / 3.5 -> n = 3 sticking steps of
    # 1/3.5, 2/3.5, 3/3.5 then one of mu N: mean (6/3.5 + 1)/4 = 0.67857 mu N
    assert ob.openfoam_sliding_friction(1.0, 1.0, 2.0, 1.0) == pytest.approx(1.0)
    assert ob.openfoam_sliding_friction(1.0, 1.0, 1.0, 1.0 / 3.5) == pytest.approx(
        0.678571, rel=1e-6
    )
    # fine steps: half of Coulomb
    assert ob.openfoam_sliding_friction(1.0, 1.0, 1.0, 1e-5) == pytest.approx(0.5, abs=1e-4)


ES, GS = co.openfoam_wall_moduli(5e6, GLASS_NU, 5e6, GLASS_NU)


def test_openfoam_law_normal_impact_is_elastic_hertz():
    # no friction, no dashpot, head-on: e = 1 and the contact lasts the Hertz time (anchors 3.7)
    d, rho, v, h = 2e-3, 2500.0, 1.0, 2e-7
    out = ob.openfoam_wall_impact(d, rho, float(ES), float(GS), 0.0, 0.0, v, h)
    m = rho * math.pi * d**3 / 6
    t_h = float(co.hertz_contact_time(m, 4 / 3 * math.sqrt(d / 2) * float(ES), v, coeff=3.2181))
    assert out.v_n == pytest.approx(v, rel=1e-4)
    assert out.steps * h == pytest.approx(t_h, rel=2e-3)


def test_openfoam_law_slides_like_coulomb_with_coarse_steps():
    # 85 degrees, 10 us steps: the spring passes mu |F_n| in one step every step, so the
    # friction is Coulomb's: the tangential impulse is mu times the normal one,
    # V_t2 = V_t1 - mu (V_n1 + V_n2), and V_n2 = V_n1 (e = 1)
    th = math.radians(85.0)
    out = ob.openfoam_wall_impact(2e-3, 2500.0, float(ES), float(GS), 0.3, math.sin(th),
                                  math.cos(th), 1e-5)  # fmt: skip
    assert out.v_t == pytest.approx(math.sin(th) - 0.3 * (math.cos(th) + out.v_n), rel=1e-12)
    assert out.v_n == pytest.approx(math.cos(th), rel=1e-4)


SCENE = Path(__file__).resolve().parents[2] / "cases" / "verification" / "oblique-impact.toml"


@pytest.mark.openfoam
def test_openfoam_v1912_runs_the_law_of_openfoam_wall_impact(tmp_path, of_env):
    """Real v1912 (icoUncoupledKinematicParcelFoam, wallSpringSliderDashpot) at one 10 us
    contact step: the rebound of every sphere matches the re-derived law to 1e-6."""
    from lptfoam.advisor.advise import advise
    from lptfoam.case.writer import write_case
    from lptfoam.foam.casedir import list_times
    from lptfoam.results import read_cloud
    from lptfoam.run.runner import run_case
    from lptfoam.scene import parse_scene
    from lptfoam.verify.core import set_resolution_steps

    data = tomllib.loads(SCENE.read_text())
    data["model"]["time_step"] = 1e-5
    scene = parse_scene(data, "oblique-impact")
    case = write_case(scene, advise(scene), tmp_path / "oblique").path
    set_resolution_steps(case, 1)
    result = run_case(case, timeout=600)
    assert result.ok, result.diagnosis
    last = list_times(case)[-1][1]
    c = read_cloud(case / last, fields=("positions", "U"))
    u = c["U"][np.argsort(c["positions"][:, 1])]
    p = scene.particles
    for inj, vel in zip(data["injection"], u, strict=True):
        v_t, v_n = inj["velocity"][0], -inj["velocity"][2]
        law = ob.openfoam_wall_impact(p.mean_diameter, p.density, float(ES), float(GS),
                                      p.friction, v_t, v_n, 1e-5)  # fmt: skip
        assert vel[0] == pytest.approx(law.v_t, abs=1e-6)
        assert vel[2] == pytest.approx(law.v_n, abs=1e-6)
