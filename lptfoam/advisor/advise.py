"""Scene -> Plan: decide what physics and numerics the scene needs, and say why.

Each decision is a :class:`~lptfoam.advisor.plan.Decision` carrying the number it rests on and
the threshold it was compared against. User overrides from the scene's ``[model]`` table win;
the decision then records what lptfoam would have chosen.
"""

from __future__ import annotations

import math
from typing import Any

from lptfoam.advisor.plan import Decision, Plan, Quantity, Warning_
from lptfoam.physics import drag as drag_laws
from lptfoam.physics import numbers
from lptfoam.scene import FillInjection, PatchInjection, Scene

ELGHOBASHI = "Elghobashi (1994), Appl. Sci. Res. 52:309"
DPM_LIMIT = "Fluent DPM validity: particle volume fraction below about 10 %"
ONE_WAY_MAX = 1e-6
TWO_WAY_MAX = 1e-3
DENSE_MIN = 0.1
LIGHT_DENSITY_RATIO = 10.0
PARCEL_COURANT = 0.2
DEFAULT_ALPHA_PACKED = 0.6
ICO = "icoUncoupledKinematicParcelFoam"


def _stream_volume_fraction(scene: Scene, inj: PatchInjection) -> float:
    """Particle volume fraction of an injected stream: volume flow / (speed * patch area)."""
    patch = scene.domain.patch(inj.patch)
    area = sum(scene.domain.face_area(f) for f in patch.faces)
    speed = max(math.sqrt(sum(c * c for c in inj.velocity)), 1e-9)
    return inj.mass_flow_rate / (scene.particles.density * speed * area)


def scene_quantities(scene: Scene) -> dict[str, Quantity]:
    """The numbers every decision rests on."""
    p, f = scene.particles, scene.fluid
    d = p.mean_diameter
    g = scene.gravity_magnitude
    qs: dict[str, Quantity] = {}

    def note(name: str, symbol: str, value: float, unit: str = "-", source: str = "") -> None:
        qs[name] = Quantity(name, symbol, float(value), unit, source)

    alphas, n_particles, v_particles = [], 0.0, 0.0
    v_one = math.pi * d**3 / 6
    for inj in scene.injection:
        if isinstance(inj, FillInjection):
            alphas.append(inj.volume_fraction)
            v = inj.volume_fraction * inj.region.volume
        else:
            alphas.append(_stream_volume_fraction(scene, inj))
            duration = inj.duration or max(scene.run.end_time - inj.start, 0.0)
            v = inj.mass_flow_rate * duration / p.density
        v_particles += v
        n_particles += v / v_one
    alpha = max(alphas)
    note("volume_fraction", "alpha_p", alpha, source="largest local value of the injections")
    note("mean_volume_fraction", "<alpha_p>", v_particles / scene.domain.volume,
         source="particle volume / domain volume")  # fmt: skip
    note("mass_loading", "Phi_m", numbers.mass_loading(alpha, p.density, f.density))
    note("density_ratio", "rho_p/rho_f", p.density / f.density)
    tau_p = numbers.particle_response_time(d, p.density, f.viscosity)
    note("response_time", "tau_p", tau_p, "s", "Stokes: rho_p d^2 / (18 mu)")
    law = drag_laws.SchillerNaumann()
    u_t = (
        float(drag_laws.terminal_velocity(law, d, p.density, f.density, f.viscosity, g=g))
        if g > 0
        else 0.0
    )
    note("terminal_velocity", "u_t", u_t, "m/s", "Schiller-Naumann force balance")
    u_flow = max(
        [math.sqrt(sum(c * c for c in f.velocity))]
        + [math.sqrt(sum(c * c for c in pt.velocity)) for pt in scene.domain.patches
           if pt.velocity is not None]
    )  # fmt: skip
    u_inj = max([0.0] + [math.sqrt(sum(c * c for c in i.velocity)) for i in scene.injection])
    up = [-c / g for c in f.gravity] if g > 0 else [0.0, 0.0, 1.0]
    height = sum(abs(u) * s for u, s in zip(up, scene.domain.size, strict=True))
    u_fall = min(u_t, math.sqrt(2 * g * height)) if g > 0 else 0.0
    note("fall_velocity", "u_fall", u_fall, "m/s", "min(u_t, sqrt(2 g H)), H the height along g")
    u_ref = max(u_flow, u_fall, u_inj, 1e-6)
    note("flow_velocity", "U", u_flow, "m/s", "largest carrier velocity of the scene")
    note("reference_velocity", "U_ref", u_ref, "m/s", "max(U, u_fall, injection speed)")
    slip = u_t if u_t > 0 else u_ref
    note("particle_reynolds", "Re_p", numbers.particle_reynolds(f.density, slip, d, f.viscosity),
         source="rho_f u_t d / mu (terminal slip)")  # fmt: skip
    length = min(scene.domain.size)
    tau_f = length / u_ref
    note("flow_time", "tau_f", tau_f, "s", "smallest box edge / U_ref")
    note("stokes_number", "St", numbers.stokes_number(tau_p, tau_f), source="tau_p / tau_f")
    note("particle_count", "N_p", n_particles, source="particle volume / (pi d^3 / 6)")
    dx = min(s / n for s, n in zip(scene.domain.size, scene.domain.cells, strict=True))
    note("cell_size", "dx", dx, "m", "smallest cell edge")
    return qs


def _decide(plan: Plan, key: str, advised: Any, override: Any, reason: str, **kw: Any) -> None:
    value = advised if override is None else override
    plan.decide(Decision(key=key, value=value, reason=reason, advised=advised,
                         overridden=override is not None, **kw))  # fmt: skip


def advise(scene: Scene) -> Plan:
    """Build the plan for ``scene``."""
    plan = Plan()
    for q in scene_quantities(scene).values():
        plan.note(q)
    m = scene.model
    alpha = plan.q("volume_fraction")
    mass_loading = plan.q("mass_loading")
    n_p = plan.q("particle_count")
    budget = scene.run.parcel_budget
    turbulent = scene.fluid.turbulence != "laminar"

    # coupling regime -----------------------------------------------------------------------
    if alpha <= ONE_WAY_MAX and mass_loading <= 0.1:
        coupling, why, thr = "one-way", "particles too sparse to affect the carrier", "<= 1e-6"
    elif alpha <= TWO_WAY_MAX:
        coupling, why, thr = (
            "two-way",
            "particles exchange momentum with the carrier but rarely meet each other",
            "1e-6 .. 1e-3",
        )
    else:
        coupling, why, thr = "four-way", "particle-particle interaction matters", "> 1e-3"
    _decide(plan, "coupling", coupling, m.coupling, why, basis="alpha_p", basis_value=alpha,
            threshold=thr, source=ELGHOBASHI)  # fmt: skip
    coupling = plan["coupling"]

    # solver, collisions, packing -----------------------------------------------------------
    collisions, packing = "none", "none"
    if coupling == "one-way":
        if turbulent:
            solver, why = "DPMFoam", "one-way on a turbulent carrier: DPMFoam with coupling off"
        else:
            solver, why = ICO, "one-way: particles tracked through a frozen carrier flow"
        basis, basis_value, thr = "alpha_p", alpha, "<= 1e-6"
    elif coupling == "two-way":
        solver, why = "DPMFoam", "two-way dilute: DPMFoam without collisions"
        basis, basis_value, thr = "alpha_p", alpha, "1e-6 .. 1e-3"
    elif alpha > DENSE_MIN:
        solver, packing = "MPPICFoam", "implicit"
        why = "dense: MPPIC parcels with a particle-stress (packing) model"
        basis, basis_value, thr = "alpha_p", alpha, f"> {DENSE_MIN}"
    elif n_p <= budget:
        solver, collisions = "DPMFoam", "pairCollision"
        why = (f"collision-dominated and only {n_p:.3g} particles: track every particle "
               "with soft-sphere collisions")  # fmt: skip
        basis, basis_value, thr = "N_p", n_p, f"<= parcel budget {budget}"
    else:
        solver, packing = "MPPICFoam", "implicit"
        why = (f"collision-dominated but {n_p:.3g} particles exceed the parcel budget: MPPIC "
               "packing stands in for resolved collisions")  # fmt: skip
        basis, basis_value, thr = "N_p", n_p, f"> parcel budget {budget}"
    _decide(plan, "solver", solver, m.solver, why, basis=basis, basis_value=basis_value,
            threshold=thr, source=f"{ELGHOBASHI}; {DPM_LIMIT}")  # fmt: skip
    solver = plan["solver"]
    if solver != "DPMFoam":
        collisions = "none"
    if solver != "MPPICFoam":
        packing = "none"
    _decide(plan, "collisions", collisions, m.collisions,
            "soft-sphere pairCollision" if collisions != "none" else "no resolved collisions",
            basis="alpha_p", basis_value=alpha, threshold=f"1e-3 .. {DENSE_MIN}",
            source=ELGHOBASHI)  # fmt: skip
    if plan["collisions"] != "none" and solver != "DPMFoam":
        plan.warnings.append(Warning_("collisions", f"{solver} ignores collisionModel"))
    _decide(plan, "packing", packing, m.packing,
            "MPPIC particle stress keeps alpha_p below packing" if packing != "none"
            else "no packing model (not MPPICFoam or not dense)",
            basis="alpha_p", basis_value=alpha, threshold=f"> {DENSE_MIN}",
            source="Snider (2001), J. Comput. Phys. 170:523")  # fmt: skip
    _decide(plan, "alpha_packed", DEFAULT_ALPHA_PACKED, m.alpha_packed,
            "random loose packing of monodisperse spheres, as in the OpenFOAM MPPIC tutorials",
            source="OpenFOAM MPPICFoam column tutorial")  # fmt: skip
    _decide(plan, "isotropy", "stochastic" if plan["packing"] != "none" else "none", None,
            "stochastic isotropy model redistributes parcel velocities in dense regions"
            if plan["packing"] != "none" else "dilute: no isotropy model")  # fmt: skip

    # drag ------------------------------------------------------------------------------------
    sphericity = scene.particles.sphericity
    if sphericity < 0.99:
        drag, why = "nonSphereDrag", "non-spherical particles: Haider-Levenspiel drag"
        basis, bval, thr = "sphericity", sphericity, "< 0.99"
    elif solver == ICO:
        drag, why = "sphereDrag", "one-way frozen carrier has no volume-fraction field"
        basis, bval, thr = "alpha_p", alpha, "<= 1e-6"
    elif alpha > DENSE_MIN:
        drag, why = "ErgunWenYuDrag", "dense: Ergun below alpha_c 0.8, Wen-Yu above"
        basis, bval, thr = "alpha_p", alpha, f"> {DENSE_MIN}"
    else:
        drag, why = "WenYuDrag", "Schiller-Naumann with the Wen-Yu voidage correction"
        basis, bval, thr = "alpha_p", alpha, f"<= {DENSE_MIN}"
    _decide(plan, "drag", drag, m.drag, why, basis=basis, basis_value=bval, threshold=thr,
            source="OpenFOAM v1912 drag models")  # fmt: skip
    if plan["drag"] != "sphereDrag" and solver == ICO and plan["drag"] != "nonSphereDrag":
        raise ValueError(
            f"model.drag = {plan['drag']!r} needs a carrier volume fraction field, "
            f"which {ICO} does not have; use sphereDrag or nonSphereDrag"
        )

    # other forces ----------------------------------------------------------------------------
    ratio = plan.q("density_ratio")
    forces = []
    apply_gravity_in_packing = plan["packing"] == "implicit"
    if not apply_gravity_in_packing:
        forces.append("gravity")
    if ratio < LIGHT_DENSITY_RATIO:
        forces += ["pressureGradient", "virtualMass"]
    why = "gravity" + (
        " (applied by the implicit packing model)" if apply_gravity_in_packing else ""
    )
    if ratio < LIGHT_DENSITY_RATIO:
        why += "; light particles: pressure gradient and virtual mass matter"
    else:
        why += "; heavy particles: pressure gradient and virtual mass negligible"
    _decide(plan, "forces", forces, None, why, basis="rho_p/rho_f", basis_value=ratio,
            threshold=f"< {LIGHT_DENSITY_RATIO} adds pressureGradient, virtualMass",
            source="Crowe et al., Multiphase Flows with Droplets and Particles, ch. 4")  # fmt: skip

    # dispersion ------------------------------------------------------------------------------
    disp = "stochasticDispersionRAS" if turbulent else "none"
    _decide(plan, "dispersion", disp, m.dispersion,
            "RAS carrier: discrete random walk restores turbulent dispersion"
            if turbulent else "laminar carrier: no turbulent dispersion",
            source="lecture: discrete random walk model")  # fmt: skip

    # parcels ---------------------------------------------------------------------------------
    ppp = max(1.0, n_p / budget)
    if plan["collisions"] != "none":
        ppp = 1.0
    _decide(plan, "particles_per_parcel", float(f"{ppp:.4g}"), m.particles_per_parcel,
            f"{n_p:.3g} particles / parcel budget {budget}"
            + ("; resolved collisions need one particle per parcel"
               if plan["collisions"] != "none" else ""),
            basis="N_p", basis_value=n_p, threshold=f"budget {budget}")  # fmt: skip
    d_eq = plan["particles_per_parcel"] ** (1 / 3) * scene.particles.mean_diameter
    plan.note(Quantity("parcel_diameter", "d_eq", d_eq, "m", "n^(1/3) d"))

    # time step and integration ---------------------------------------------------------------
    dx, u_ref, tau_p = plan.q("cell_size"), plan.q("reference_velocity"), plan.q("response_time")
    dt_courant = PARCEL_COURANT * dx / u_ref
    write = scene.run.write_every
    steps_per_write = max(5, math.ceil(write / dt_courant * (1 - 1e-9)))
    dt = write / steps_per_write  # an exact divisor of the write interval
    dt_write = write / 5
    user_dt = m.time_step if m.time_step is not None else (
        None if scene.run.time_step == "auto" else scene.run.time_step)  # fmt: skip
    _decide(plan, "time_step", dt, user_dt,
            f"parcel Courant {PARCEL_COURANT}: {PARCEL_COURANT} dx / U_ref = {dt_courant:.3g} s"
            f"; at most write_interval / 5 = {dt_write:.3g} s; divides the write interval "
            f"into {steps_per_write} steps",
            basis="dx / U_ref", basis_value=dx / u_ref, threshold=f"Co <= {PARCEL_COURANT}",
            source="parcel Courant number")  # fmt: skip
    dt = plan["time_step"]
    integ = "analytical" if dt > 0.5 * tau_p else "Euler"
    _decide(
        plan,
        "integration",
        integ,
        m.integration,
        "time step exceeds half the response time: analytical integration stays exact"
        if integ == "analytical"
        else "time step resolves the response time",
        basis="dt / tau_p",
        basis_value=dt / tau_p,
        threshold="> 0.5 -> analytical",
    )
    _decide(plan, "max_co", 0.3, None, "parcel Courant limit for OpenFOAM's sub-stepping")
    if plan["collisions"] != "none":
        _collision_parameters(scene, plan)
    return plan


def _collision_parameters(scene: Scene, plan: Plan) -> None:
    """Soft-sphere parameters for pairSpringSliderDashpot."""
    e = scene.particles.restitution
    try:
        from lptfoam.physics import collisions

        alpha = float(collisions.openfoam_alpha_for_restitution(e, b=1.5))
        src = "OpenFOAM pairSpringSliderDashpot law integrated for the target e"
    except (ImportError, AttributeError):
        alpha, src = 0.12, "OpenFOAM DPMFoam Goldschmidt tutorial"
    d = scene.particles.mean_diameter
    pair = {
        "alpha": alpha, "b": 1.5, "mu": scene.particles.friction, "resolution_steps": 12,
        "wall_alpha": alpha, "wall_mu": scene.particles.friction,
        "max_interaction_distance": 2.0 * d,
    }  # fmt: skip
    plan.decide(Decision("pair", pair, f"damping alpha {alpha:.4g} gives restitution {e}",
                         basis="e", basis_value=e, source=src, advised=pair))  # fmt: skip
