"""The numbers every decision rests on: volume fraction, response times, Reynolds and Stokes
numbers, cell size, parcel counts, turbulence scales."""

from __future__ import annotations

import math

from lptfoam.advisor.plan import Quantity
from lptfoam.models.base import magnitude
from lptfoam.physics import drag as drag_laws
from lptfoam.physics import numbers
from lptfoam.physics.numbers import FloatLike
from lptfoam.scene import Scene

#: the floor of the reference velocity [m/s]: a scene where nothing moves still gets a
#: finite flow time
REFERENCE_VELOCITY_FLOOR = 1e-6


def scene_quantities(scene: Scene) -> dict[str, Quantity]:
    """The numbers every decision rests on."""
    p, f = scene.particles, scene.fluid
    d = p.mean_diameter
    g = scene.gravity_magnitude
    qs: dict[str, Quantity] = {}

    def note(name: str, symbol: str, value: FloatLike, unit: str = "-", source: str = "") -> None:
        qs[name] = Quantity(name, symbol, float(value), unit, source)

    alphas = [scene.injection_volume_fraction(i) for i in range(len(scene.injection))]
    v_particles = sum(scene.injection_particle_volume(i) for i in range(len(scene.injection)))
    alpha = max(alphas)
    note("volume_fraction", "alpha_p", alpha, source="largest local value of the injections")
    note("mean_volume_fraction", "<alpha_p>", v_particles / scene.domain.volume,
         source="particle volume / domain volume")  # fmt: skip
    note("mass_loading", "Phi_m", numbers.mass_loading(alpha, p.density, f.density),
         source="alpha_p rho_p / ((1 - alpha_p) rho_f)")  # fmt: skip
    note("density_ratio", "rho_p/rho_f", numbers.density_ratio(p.density, f.density))
    tau_p = float(numbers.particle_response_time(d, p.density, f.viscosity))
    note("response_time", "tau_p", tau_p, "s", "Stokes: rho_p d^2 / (18 mu)")
    u_t = 0.0
    if g > 0 and p.density != f.density:  # rising (negative) for light particles
        u_t = abs(float(drag_laws.terminal_velocity(drag_laws.SchillerNaumann(), d, p.density,
                                                    f.density, f.viscosity, g=g)))  # fmt: skip

    note("terminal_velocity", "u_t", u_t, "m/s", "Schiller-Naumann force balance")
    u_flow = max([magnitude(f.velocity)] + [magnitude(pt.velocity) for pt in scene.domain.patches
                                        if pt.velocity is not None])  # fmt: skip
    u_inj = max([0.0] + [inj.injection_speed() for inj in scene.injection])
    up = [-c / g for c in f.gravity] if g > 0 else [0.0, 0.0, 1.0]
    height = sum(abs(u) * s for u, s in zip(up, scene.domain.extent, strict=True))
    u_fall = min(u_t, math.sqrt(2 * g * height)) if g > 0 else 0.0
    note("fall_velocity", "u_fall", u_fall, "m/s", "min(u_t, sqrt(2 g H)), H the height along g")
    u_ref = max(u_flow, u_fall, u_inj, REFERENCE_VELOCITY_FLOOR)
    note("flow_velocity", "U", u_flow, "m/s", "largest carrier velocity of the scene")
    note("reference_velocity", "U_ref", u_ref, "m/s", "max(U, u_fall, injection speed)")
    slip = u_t if u_t > 0 else u_ref
    re_p = float(numbers.particle_reynolds(f.density, slip, d, f.viscosity))
    note("particle_reynolds", "Re_p", re_p, source="rho_f u_t d / mu (terminal slip)")
    f_sn = float(drag_laws.SchillerNaumann().drag_factor(max(re_p, 1e-12)))
    note("relaxation_time", "tau_v", tau_p / f_sn, "s",
         "tau_p / (1 + 0.15 Re_p^0.687): velocity relaxation with finite-Re drag")  # fmt: skip
    length = min(scene.domain.extent)
    tau_f = float(numbers.flow_time_scale(length, u_ref))
    note("flow_time", "tau_f", tau_f, "s", "smallest box edge / U_ref")
    note("stokes_number", "St", numbers.stokes_number(tau_p / f_sn, tau_f), source="tau_v / tau_f")
    note("archimedes", "Ar", numbers.archimedes(d, p.density, f.density, f.viscosity, g))
    n_p = float(numbers.particle_count(1.0, v_particles, d))
    note("particle_count", "N_p", n_p, source="particle volume / (pi d^3 / 6)")
    note("cell_size", "dx", scene.domain.min_cell_size, "m", "smallest cell edge (with grading)")
    note("cell_count", "N_cells", scene.domain.n_cells)
    note("cost_estimate", "C", numbers.cost_estimate(max(n_p, 2.0)),
         source="N log N relative to 1e5 particles (lecture)")  # fmt: skip
    if f.turbulence != "laminar":
        k, eps, _ = scene.carrier_turbulence()
        note("turbulent_kinetic_energy", "k", k, "m2/s2", "1.5 (I U)^2")
        note("dissipation_rate", "epsilon", eps, "m2/s3", "C_mu^0.75 k^1.5 / l")
        t_e = float(numbers.eddy_turnover_time(k, eps))
        note("eddy_time", "tau_e", t_e, "s", "k / epsilon")
        note(
            "kolmogorov_time",
            "tau_K",
            numbers.kolmogorov_time_scale(f.kinematic_viscosity, eps),
            "s",
            "sqrt(nu/epsilon)",
        )
        note("eddy_stokes_number", "St_e", tau_p / f_sn / t_e, source="tau_v / tau_e")
    if u_flow > 0 and any(pt.kind == "wall" for pt in scene.domain.patches):
        shear = u_flow / length
        note("shear_rate", "G", shear, "1/s", "U / smallest box edge")
        note("shear_reynolds", "Re_G", f.density * d * d * shear / f.viscosity,
             source="rho_f d^2 G / mu")  # fmt: skip
    return qs
