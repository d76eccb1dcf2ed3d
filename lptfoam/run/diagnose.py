"""Turn a solver's exit status and parsed log into a diagnosis with a physical suggestion.

``diagnose(returncode, summary, ...)`` -> ``Diagnosis(ok, kind, message, cause, suggestion,
evidence, severity, notes)``.  Kinds, in order of precedence:

==========================  ================================================================
stall                       ``stalled=True`` (the runner saw no output for too long)
timeout                     ``timed_out=True`` or rc 124 (coreutils ``timeout``)
floating_point_exception    rc 136 / -8, or ``sigFpe::sigHandler`` / MPI "signal 8" in the log
fatal_error                 a ``FOAM FATAL (IO) ERROR`` block (rc 1 exiting, rc 134 aborting),
                            an OpenFOAM SIGSEGV trace, or any other non-zero rc without a signal
stiff_collisions            ``stopped="subcycles"``: the runner stopped a solver whose collision
                            sub-cycles per step passed ``subcycles_stop``
killed                      ``killed_signal`` or rc -9/137 (any other signal: rc < 0 or > 128)
nan                         nan/inf printed (FOAM_SIGFPE=false runs finish with rc 0), or
                            non-finite values in the written fields/cloud (``written``)
divergence                  Courant max > ``courant_limit``, or it grew >= 1e3x over the last
                            steps to >= 1 (rc 0 with Courant 4e26 is *not* a success)
incomplete                  rc None, no ``End``, or the last time short of ``end_time``
mass_loss                   ``expected_mass`` given and mass in system + escaped mass differs,
                            or the written cloud's mass differs from the log's (``written``)
over_packed                 ``alpha_packed`` given and max cell volume fraction > alpha_packed
                            + ``packing_margin`` (severity "warning")
under_resolved              Euler integration with ``delta_t`` > EULER_FAIL_RATIO ``tau_p``:
                            stable (v1912's Euler is implicit) but the particle velocity
                            relaxation is not resolved; the analytical scheme costs the same
                            (severity "warning"; 1 < ratio <= EULER_FAIL_RATIO: a note only)
success                     none of the above and rc == 0
==========================  ================================================================

``context`` may carry physics numbers from the caller; every key is optional:
``tau_p`` (particle response time, s), ``delta_t`` (s), ``integration`` ("Euler"/"analytical"),
``subcycles_limit`` (default 100), ``youngs_modulus`` (Pa), ``target_courant`` (default 0.5),
``timeout`` (s), ``solver``, ``packing_model``, ``p_solid`` (Pa).

``stopped`` says the runner itself stopped the solver ("divergence", "nan", "subcycles"), so
the SIGTERM exit code is not read as a kill. ``written`` is what the runner found in the last
written time: ``{"time", "nonfinite": {file: count}, "cloud_mass", "log_mass", "alpha_p_max"}``.
A Ctrl-C gives kind ``interrupted`` (made by the runner).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Any

from .logparse import LogSummary, StepRecord

__all__ = ["DOUBTED_KINDS", "KINDS", "Diagnosis", "diagnose"]

KINDS = (
    "success",
    "fatal_error",
    "floating_point_exception",
    "nan",
    "divergence",
    "stall",
    "timeout",
    "killed",
    "stiff_collisions",
    "interrupted",
    "incomplete",
    "mass_loss",
    "over_packed",
    "under_resolved",
)

#: Euler steps longer than this many particle response times fail as ``under_resolved``
EULER_FAIL_RATIO = 10.0
#: failures of a stable run that reached its end time, doubted for accuracy only: studies of
#: accuracy (sweeps, verification) measure these runs anyway, their error is the verdict
DOUBTED_KINDS = ("under_resolved",)

_SIGNAMES = {
    1: "SIGHUP",
    2: "SIGINT",
    3: "SIGQUIT",
    4: "SIGILL",
    6: "SIGABRT",
    7: "SIGBUS",
    8: "SIGFPE",
    9: "SIGKILL",
    11: "SIGSEGV",
    13: "SIGPIPE",
    15: "SIGTERM",
}


@dataclass
class Diagnosis:
    ok: bool
    kind: str
    message: str  # what happened (OpenFOAM's own message for fatal errors)
    cause: str  # the likely cause
    suggestion: str  # what to change
    evidence: dict[str, Any] = field(default_factory=dict)
    severity: str = "error"  # "ok" | "warning" | "error"
    notes: list[str] = field(default_factory=list)  # secondary observations

    def __str__(self) -> str:
        s = f"[{self.kind}] {self.message}"
        if self.cause:
            s += f"\n  cause: {self.cause}"
        if self.suggestion:
            s += f"\n  suggestion: {self.suggestion}"
        for n in self.notes:
            s += f"\n  note: {n}"
        return s


# --------------------------------------------------------------------------------------------
# helpers


def _fmt(x: float | None) -> str:
    """3e-4 -> '3e-4', 0.0123 -> '0.0123', 4.04e26 -> '4.04e26'."""
    if x is None:
        return "?"
    if not math.isfinite(x) or x == 0:
        return str(x)
    a = abs(x)
    if 1e-3 <= a < 1e5:
        return f"{x:.3g}"
    m, e = f"{x:.2e}".split("e")
    m = m.rstrip("0").rstrip(".")
    return f"{m}e{int(e)}"


def _floor1(x: float) -> float:
    """Round down to one significant digit (3.3e-4 -> 3e-4)."""
    if x <= 0 or not math.isfinite(x):
        return x
    e = math.floor(math.log10(x) + 1e-12)
    return float(f"{math.floor(x / 10**e + 1e-9)}e{e}")


def _signal_name(num: int) -> str:
    return _SIGNAMES.get(num, f"signal {num}")


def _finite(vals: list[float | None]) -> list[float]:
    return [v for v in vals if v is not None and math.isfinite(v)]


def _dt(s: LogSummary, ctx: dict[str, Any]) -> float | None:
    if ctx.get("delta_t"):
        return float(ctx["delta_t"])
    for r in reversed(s.records):
        if r.delta_t:
            return r.delta_t
    return None


def _courant_growth(s: LogSummary, window: int = 6) -> tuple[float | None, float | None]:
    """(last Courant max, growth factor over the last ``window`` values)."""
    series = _finite(s.courant_series)
    if not series:
        return None, None
    last = series[-1]
    tail = [v for v in series[-window:] if v > 0]
    if not tail:
        return last, None
    return last, max(tail) / min(tail)


def _co_before_blowup(s: LogSummary, limit: float) -> float | None:
    """Largest Courant max seen before the first one above ``limit``."""
    before: list[float] = []
    for v in _finite(s.courant_series):
        if v > limit:
            break
        before.append(v)
    return max(before) if before else None


def _escaped_mass(r: StepRecord) -> float:
    """Escaped mass, the count that agrees with the parcels actually gone.

    v1912 prints escapes per patch and under "Parcel fate: system"; which of the two is
    complete depends on the patch type (see StepRecord.escaped_number), and a dense MPPIC bed
    can show a "system" escape while every injected parcel is still in the cloud. The count
    equal to parcels added - current parcels is used; otherwise the larger one.
    """
    if r.parcels_injected_total is None or r.n_parcels is None:
        return r.escaped_mass
    removed = r.parcels_injected_total - r.n_parcels
    patches = [v for p, d in r.fates.items() if p != "system" for k, v in d.items()
               if k == "escape"]  # fmt: skip
    candidates = [
        (sum(v[0] for v in patches), sum(v[1] for v in patches)),
        r.fates.get("system", {}).get("escape", (0, 0.0)),
    ]
    for n, m in candidates:
        if n == removed:
            return float(m)
    return r.escaped_mass


def _mass_balance(r: StepRecord) -> tuple[float, float] | None:
    """(accounted mass = in system + escaped, injected mass from the log) or None."""
    if r.mass_in_system is None:
        return None
    accounted = r.mass_in_system + _escaped_mass(r)
    return accounted, (r.mass_injected_total if r.mass_injected_total is not None else math.nan)


def _rate(s: LogSummary) -> float | None:
    """Simulated seconds per wall (execution) second over the recorded steps."""
    recs = [r for r in s.records if r.execution_time is not None]
    if len(recs) < 2:
        return None
    dt_sim = recs[-1].time - recs[0].time
    dt_wall = recs[-1].execution_time - recs[0].execution_time  # type: ignore[operator]
    if dt_wall <= 0 or dt_sim <= 0:
        return None
    return dt_sim / dt_wall


def _evidence(
    rc: int | None, s: LogSummary, end_time: float | None, ctx: dict[str, Any]
) -> dict[str, Any]:
    last = s.last
    co_last, growth = _courant_growth(s)
    ev: dict[str, Any] = {
        "returncode": rc,
        "solver": s.solver,
        "n_procs": s.n_procs,
        "n_steps": s.n_steps,
        "last_time": s.last_time,
        "end_time": end_time,
        "ended": s.ended,
        "courant_max": s.courant_max,
        "courant_last": co_last,
        "courant_growth": growth,
        "n_parcels": s.records[-1].n_parcels if s.records else None,
        "mass_in_system": last.mass_in_system if last else None,
        "escaped_mass": _escaped_mass(last) if last else None,
        "mass_injected": last.mass_injected_total if last else None,
        "alpha_max": s.alpha_max,
        "subcycles_max": s.subcycles_max,
        "execution_time": next(
            (r.execution_time for r in reversed(s.records) if r.execution_time is not None), None
        ),
        "nan_count": s.nan_count,
        "first_nan_time": s.first_nan_time,
        "warnings": s.warning_count,
        "signal": s.signal,
        "last_phase": s.last_phase,
    }
    # n_parcels: the last record that printed it
    for r in reversed(s.records):
        if r.n_parcels is not None:
            ev["n_parcels"] = r.n_parcels
            break
    for r in reversed(s.records):
        mb = _mass_balance(r)
        if mb is not None:
            acc, inj = mb
            if math.isfinite(inj) and inj > 0:
                ev["mass_balance_rel"] = (acc - inj) / inj
            break
    rate = _rate(s)
    if rate is not None:
        ev["sim_seconds_per_wall_second"] = rate
    dt = _dt(s, ctx)
    if dt is not None:
        ev["delta_t"] = dt
    if ctx.get("tau_p") and dt:
        ev["delta_t_over_tau_p"] = dt / float(ctx["tau_p"])
    if s.fatal is not None:
        ev["fatal_location"] = s.fatal.location
    return ev


# --------------------------------------------------------------------------------------------
# physics hints


def _tau_hint(s: LogSummary, ctx: dict[str, Any]) -> str | None:
    tau = ctx.get("tau_p")
    dt = _dt(s, ctx)
    if not tau or not dt:
        return None
    tau = float(tau)
    ratio = dt / tau
    if ratio <= 1.0:
        return None
    integ = str(ctx.get("integration", "")).lower()
    bound = _fmt(_floor1(tau))
    if integ == "analytical":
        return (
            f"the time step is {ratio:.0f} times the particle response time tau_p = {_fmt(tau)} s;"
            f" U is already integrated analytically, but the two-way drag coupling is explicit"
            f" over delta_t: use delta_t <= {bound} s"
        )
    return (
        f"the time step is {ratio:.0f} times the particle response time tau_p = {_fmt(tau)} s;"
        f" use delta_t <= {bound} s or the analytical integration scheme"
        f" (solution.integrationSchemes {{ U analytical; }})"
    )


def _subcycle_hint(s: LogSummary, ctx: dict[str, Any]) -> str | None:
    n = s.subcycles_max
    limit = int(ctx.get("subcycles_limit", 100))
    if n is None or n <= limit:
        return None
    txt = (
        f"{n} move-collide subCycles per step: collisions are too stiff for delta_t;"
        f" lower youngsModulus or delta_t"
    )
    target = 10
    extra = []
    # pairSpringSliderDashpot: collision time ~ E^-0.4, so N ~ delta_t * E^0.4
    if ctx.get("youngs_modulus"):
        e_new = float(ctx["youngs_modulus"]) * (target / n) ** 2.5
        extra.append(f"youngsModulus <= {_fmt(e_new)} Pa")
    dt = _dt(s, ctx)
    if dt:
        extra.append(f"delta_t <= {_fmt(dt * target / n)} s")
    if extra:
        txt += f" (for ~{target} subCycles: " + " or ".join(extra) + ")"
    return txt


def _courant_hint(s: LogSummary, ctx: dict[str, Any], limit: float) -> str | None:
    co = s.courant_max
    if co is None:
        return None
    target = float(ctx.get("target_courant", 0.5))
    before = _co_before_blowup(s, limit)
    dt = _dt(s, ctx)
    exploded = co > limit
    _, growth = _courant_growth(s)
    if not exploded and not (growth and growth >= 1e3 and co >= 1):
        if co > 1:
            if dt:
                bound = _fmt(dt * target / co)
                return (
                    f"carrier Courant number {_fmt(co)} > 1: use delta_t <= {bound} s (Co {target})"
                )
            return f"carrier Courant number {_fmt(co)} > 1: reduce deltaT by ~{co / target:.0f}x"
        return None
    # a CFL problem shows a Courant number that is already > 1 at a steady level; a jump of
    # more than 5x per step past 1 is an instability that a smaller delta_t does not cure
    series = _finite(s.courant_series)
    jump = None
    for i in range(1, len(series)):
        if series[i] > 1:
            if series[i - 1] > 0:
                jump = series[i] / series[i - 1]
            break
    if before is not None and before > 1 and (jump is None or jump <= 5):
        if dt:
            return (
                f"the carrier Courant number was already {_fmt(before)} before it blew up to"
                f" {_fmt(co)}: use delta_t <= {_fmt(dt * target / before)} s (Co ~ {target})"
            )
        return (
            f"the carrier Courant number was already {_fmt(before)} before it blew up to"
            f" {_fmt(co)}: reduce deltaT by ~{before / target:.0f}x"
        )
    start = next((v for v in series if v > 0), None)
    return (
        f"the Courant number exploded from {_fmt(start)} to {_fmt(co)} within a few steps"
        f" (x{_fmt(jump)} in one step past 1), so it is most likely not a time-step (CFL) limit"
        f" but an instability of the coupled solution: check the"
        f" inlet/outlet boundary conditions, the particle source coupling and, for MPPICFoam, the"
        f" packing model (try packingModel explicit, or DPMFoam for a dilute flow; the shipped"
        f" MPPICFoam injectionChannel tutorial diverges this way in v1912)"
    )


def _packing_hint(s: LogSummary, ctx: dict[str, Any], alpha_packed: float | None) -> str | None:
    ap = alpha_packed if alpha_packed is not None else ctx.get("alpha_packed")
    am = s.alpha_max
    if ap is None or am is None or am <= ap:
        return None
    if ctx.get("packing_model") == "none":
        return (
            f"max cell volume fraction {_fmt(am)} exceeds alphaPacked {_fmt(ap)}: without a"
            f" packing model nothing stops parcels piling up; use packingModel implicit (dense"
            f" beds) or explicit, whose particle stress keeps alpha below alphaPacked"
        )
    return (
        f"max cell volume fraction {_fmt(am)} exceeds alphaPacked {_fmt(ap)}: the packing"
        f" stress does not hold the bed (raise pSolid or beta of the particle stress model, reduce"
        f" delta_t, or spread the injection)"
    )


def _stack_location(s: LogSummary) -> str | None:
    frames = s.stack_frames
    for i, f in enumerate(frames):
        if "sigHandler" in f:
            for g in frames[i + 1 :]:
                if g.startswith("Foam::"):
                    return g
    return None


def _stack_mentions(s: LogSummary, word: str) -> bool:
    return any(word in f for f in s.stack_frames)


def _blowup_hints(s: LogSummary, ctx: dict[str, Any], limit: float) -> list[str]:
    hints = [
        h
        for h in (
            _tau_hint(s, ctx),
            _courant_hint(s, ctx, limit),
            _subcycle_hint(s, ctx),
            _packing_hint(s, ctx, None),
        )
        if h
    ]
    if _stack_mentions(s, "PackingModels::Implicit") and not any("packing" in h for h in hints):
        hints.append(
            "the failure is in the implicit packing model solve (kinematicCloud:alpha): a too"
            " large delta_t for the particle dynamics, or try packingModel explicit"
        )
    if not hints:
        dt = _dt(s, ctx)
        if s.n_steps <= 2:
            hints.append(
                "it failed in the first time step: delta_t"
                + (f" = {_fmt(dt)} s" if dt else "")
                + " is probably too large for the particles (compare with the particle response"
                " time tau_p = rho_p d^2 / (18 mu)); reduce it by 10x"
            )
        else:
            hints.append(
                "reduce deltaT (by 10x"
                + (f", to {_fmt(dt / 10)} s" if dt else "")
                + ") and compare it with the particle response time tau_p = rho_p d^2/(18 mu)"
            )
    return hints


# --------------------------------------------------------------------------------------------
# fatal error analysis


def _fatal_advice(s: LogSummary) -> tuple[str, str]:
    f = s.fatal
    assert f is not None
    msg = f.message
    where = ""
    if f.file:
        where = f" ({f.file.rsplit('/', 1)[-1]}" + (f".{f.scope}" if f.scope else "")
        if f.line_start is not None:
            where += f", lines {f.line_start}-{f.line_end}"
        where += ")"
    m = re.search(r"Unknown (\S+) type (\S+)", msg)
    if m:
        valid = re.search(r"Valid \S+ types\s*:?\s*\n?\s*\d+\s*\(([^)]*)\)", msg)
        opts = ", ".join(valid.group(1).split()) if valid else None
        cause = f"invalid {m.group(1)} type '{m.group(2)}' in the case dictionaries{where}"
        sug = f"set {m.group(1)} to one of: {opts}" if opts else f"fix {m.group(1)}{where}"
        return cause, sug
    m = re.search(r'cannot find file "([^"]+)"', msg)
    if m:
        return (
            f"missing case file {m.group(1)}",
            f"write {m.group(1)} (the case is incomplete) or check the -case directory",
        )
    m = re.search(r"Entry '([^']+)' not found in dictionary \"([^\"]+)\"", msg) or re.search(
        r"keyword (\S+) is undefined in dictionary \"([^\"]+)\"", msg
    )
    if m:
        return (
            f"mandatory keyword '{m.group(1)}' missing in {m.group(2)}",
            f"add '{m.group(1)}' to {m.group(2).rsplit('/', 1)[-1]}{where}",
        )
    if "Could not find mandatory etc entry" in msg:
        return (
            "OpenFOAM installation not found (WM_PROJECT_DIR unset)",
            "run with WM_PROJECT_DIR=/usr/share/openfoam in the environment",
        )
    if re.search(r"[Cc]annot find patch|patch .* not found|Unable to find patch", msg):
        return (f"a patch named in the case does not exist in the mesh{where}", "match patch names")
    if "injection" in msg.lower() and "cell" in msg.lower():
        return (
            f"an injection position is outside the mesh{where}",
            "move the injection positions/patch inside the domain",
        )
    return (
        f"OpenFOAM stopped on a fatal error{where}",
        f"fix what OpenFOAM reports{where}: {msg.splitlines()[0] if msg else ''}".rstrip(": "),
    )


# --------------------------------------------------------------------------------------------
# main entry


def diagnose(
    returncode: int | None,
    summary: LogSummary,
    *,
    timed_out: bool = False,
    stalled: bool = False,
    killed_signal: int | None = None,
    end_time: float | None = None,
    courant_limit: float = 50.0,
    alpha_packed: float | None = None,
    expected_mass: float | None = None,
    context: dict | None = None,
    packing_margin: float = 0.05,
    mass_rtol: float = 1e-6,
    stopped: str | None = None,
    written: dict[str, Any] | None = None,
    subcycles_stop: int | None = None,
) -> Diagnosis:
    s = summary
    ctx = dict(context or {})
    rc = returncode
    wr = dict(written or {})
    ev = _evidence(rc, s, end_time, ctx)
    t_str = f"Time = {_fmt(s.last_time)}" if s.last_time is not None else "before the first step"
    notes: list[str] = []
    if s.warnings:
        notes.append(
            f"{s.warning_count} FOAM warning(s), e.g. {s.warnings[0].message!r}"
            f" ({len(s.warnings)} distinct)"
        )
    sub = _subcycle_hint(s, ctx)

    def out(kind: str, message: str, cause: str, suggestion: str, severity: str = "error"):
        return Diagnosis(
            ok=kind == "success",
            kind=kind,
            message=message,
            cause=cause,
            suggestion=suggestion,
            evidence=ev,
            severity=severity,
            notes=notes,
        )

    co_last, growth = _courant_growth(s)
    co = s.courant_max
    diverging = (co is not None and co > courant_limit) or bool(
        growth and growth >= 1e3 and co_last is not None and co_last >= 1.0
    )

    # -- stall / timeout: the runner stopped it -----------------------------------------------
    if stalled or timed_out or rc == 124:
        kind = "stall" if stalled else "timeout"
        what = (
            "the solver made no progress (no new time step)"
            + (f" for {_fmt(float(ctx['stall_timeout']))} s" if ctx.get("stall_timeout") else "")
            if stalled
            else "the run hit its wall-clock limit"
        )
        msg = f"{what} at {t_str}" + (f" (endTime {_fmt(end_time)})" if end_time else "")
        if s.last_phase:
            msg += f", while in phase '{s.last_phase}'"
        causes, sugs = [], []
        if diverging:
            causes.append(f"the solution was diverging (Courant max {_fmt(co)})")
            sugs += _blowup_hints(s, ctx, courant_limit)
        if sub:
            causes.append("collision sub-cycling exploded")
            sugs.append(sub)
        if stalled and s.last_phase == "cloud" and not causes:
            causes.append(
                "stuck inside the cloud evolution (parcel tracking): seen in v1912 when delta_t"
                " is too large for the parcel dynamics (MPPICFoam column at deltaT 0.02)"
            )
            sugs += [_tau_hint(s, ctx) or "reduce deltaT (e.g. 5-10x)"]
        if not causes:
            rate = ev.get("sim_seconds_per_wall_second")
            if rate and end_time and s.last_time is not None:
                first = s.records[0].time
                need = (end_time - first) / rate
                causes.append(
                    f"the run is slow: {_fmt(rate)} simulated s per wall s; reaching endTime"
                    f" needs ~{_fmt(need)} s of wall time"
                )
                ev["wall_time_needed"] = need
                sugs.append(
                    f"allow >= {_fmt(need * 1.2)} s, shorten endTime, coarsen the mesh or use"
                    " fewer parcels (larger nParticle)"
                )
            else:
                causes.append("slow progress or a hang (no divergence seen in the log)")
                sugs.append(
                    "check the last output; reduce deltaT if it hangs in the cloud step, raise"
                    " the timeout if it is just slow"
                )
        return out(kind, msg, "; ".join(causes), "; ".join(sugs))

    # -- collisions too stiff: the runner stopped it -------------------------------------------
    if stopped == "subcycles":
        n = s.subcycles_max
        limit = subcycles_stop or int(ctx.get("subcycles_limit", 100))
        msg = (
            f"collisions too stiff: {n} move-collide sub-cycles per time step at {t_str}"
            f" (lptfoam stops above {limit})"
        )
        cause = (
            "the soft-sphere contact time (which shrinks as youngsModulus^-0.4) is far shorter"
            f" than delta_t, so every time step is split into {n} collision sub-steps"
        )
        rate = ev.get("sim_seconds_per_wall_second")
        if rate and end_time and s.last_time is not None:
            need = (end_time - s.last_time) / rate
            ev["wall_time_needed"] = need
            cause += f" (~{_fmt(need)} s of wall time to endTime at this rate)"
        hint = _subcycle_hint(s, {**ctx, "subcycles_limit": 0}) or (
            "lower youngsModulus (soft-sphere practice: 1e6-1e8 Pa) or delta_t"
        )
        return out("stiff_collisions", msg, cause, hint)

    # the runner stopped a diverging solver: its SIGTERM exit code is not a kill
    if stopped in ("divergence", "nan") and not s.floating_point_exception and s.fatal is None:
        notes.append(f"lptfoam stopped the solver ({stopped}; exit code {rc})")
        rc = None

    # -- floating point exception ---------------------------------------------------------------
    if rc in (136, -8) or s.floating_point_exception or killed_signal == 8:
        loc = _stack_location(s)
        msg = f"floating point exception (SIGFPE, rc {rc}) at {t_str}" + (
            f" in {loc}" if loc else ""
        )
        if diverging:
            cause = f"the solution diverged before the crash: Courant max rose to {_fmt(co)}" + (
                f" (x{_fmt(growth)} over the last steps)" if growth and growth > 10 else ""
            )
        elif s.n_steps <= 1:
            cause = "the very first time step produced an invalid number (too large a time step)"
        else:
            cause = "an invalid arithmetic operation (division by zero / overflow) in the solver"
        return out(
            "floating_point_exception", msg, cause, "; ".join(_blowup_hints(s, ctx, courant_limit))
        )

    # -- fatal error ------------------------------------------------------------------------------
    if s.fatal is not None:
        cause, sug = _fatal_advice(s)
        head = "FOAM FATAL IO ERROR" if s.fatal.io else "FOAM FATAL ERROR"
        msg = f"{head} (rc {rc}): {s.fatal.message}"
        if s.fatal.location:
            msg += f"\n[{s.fatal.location}]"
        return out("fatal_error", msg, cause, sug)
    if s.signal == "SIGSEGV":
        loc = next((f for f in s.stack_frames[2:] if f.startswith("Foam::")), None)
        return out(
            "fatal_error",
            f"segmentation fault (rc {rc}) at {t_str}" + (f" in {loc}" if loc else ""),
            "the solver crashed (invalid memory access), often after the solution went bad"
            if diverging
            else "the solver crashed (invalid memory access)",
            "; ".join(_blowup_hints(s, ctx, courant_limit))
            if diverging
            else "check the case set-up at the failing function; rerun with -dry-run",
        )

    # -- killed by a signal -----------------------------------------------------------------------
    sig = killed_signal
    if sig is None and rc is not None:
        if rc < 0:
            sig = -rc
        elif rc > 128:  # shell convention 128 + signal
            sig = rc - 128
    if sig == 6:  # SIGABRT without a FATAL block: OpenFOAM (or MPI) aborted itself
        return out(
            "fatal_error",
            f"the solver aborted (SIGABRT, rc {rc}) at {t_str}; last output: "
            + " | ".join(s.tail[-3:]),
            "an internal abort without a FOAM FATAL message (see the stack trace)"
            if s.stack_trace
            else "an internal abort without a FOAM FATAL message",
            "see the end of the log; rerun with -dry-run to check the set-up",
        )
    if sig is not None:
        name = _signal_name(sig)
        msg = f"the solver was killed by {name} (rc {rc}) at {t_str}"
        if sig == 9:
            cause = "killed from outside: an explicit kill, the batch system or the OOM killer"
            sug = "check memory (dmesg for 'Out of memory'); " + (
                f"{ev['n_parcels']} parcels: use fewer (larger nParticle) or run in parallel"
                if ev.get("n_parcels")
                else "reduce the parcel count or run in parallel"
            )
        else:
            cause = f"terminated by {name}"
            sug = "rerun; if it recurs check the job scheduler / resource limits"
        if diverging:
            cause += f"; the solution was already diverging (Courant max {_fmt(co)})"
            sug += "; " + "; ".join(_blowup_hints(s, ctx, courant_limit))
        return out("killed", msg, cause, sug)

    if rc not in (0, None):
        tail = " | ".join(s.tail[-3:])
        if s.mpi_abort or s.exit_message:
            cause = "the solver aborted (" + (s.exit_message or "MPI_ABORT") + ")"
        elif s.n_lines == 0:
            cause = "the solver printed nothing (not started? wrong command or environment)"
        else:
            cause = "the solver exited with an error code but printed no FOAM FATAL message"
        return out(
            "fatal_error",
            f"solver exited with code {rc} at {t_str}; last output: {tail}",
            cause,
            "see the end of the log; check that the solver, the case path and (for parallel)"
            " mpirun --allow-run-as-root / decomposePar are right",
        )

    # -- nan ---------------------------------------------------------------------------------------
    bad_files = {k: v for k, v in (wr.get("nonfinite") or {}).items() if v}
    if bad_files and not s.has_nan:
        ev["nonfinite"] = bad_files
        listed = ", ".join(f"{k} ({v})" for k, v in list(bad_files.items())[:6])
        return out(
            "nan",
            f"non-finite values (nan/inf) in the results written at t = {wr.get('time')}: "
            + listed,
            "the solution became invalid although the solver log looked normal",
            "; ".join(_blowup_hints(s, ctx, courant_limit)),
        )
    if s.has_nan:
        t_nan = f"Time = {_fmt(s.first_nan_time)}" if s.first_nan_time is not None else t_str
        msg = f"nan/inf in the solver output from {t_nan}: {s.first_nan_line}"
        cause = "the solution became invalid"
        if s.trap_fpe is False:
            cause += (
                "; floating point trapping was off (FOAM_SIGFPE=false), so the run went on with"
                " NaN instead of stopping"
            )
        sug = "; ".join(_blowup_hints(s, ctx, courant_limit))
        if s.trap_fpe is False:
            sug += "; keep FOAM_SIGFPE enabled so it stops at the first invalid operation"
        return out("nan", msg, cause, sug)

    # -- divergence --------------------------------------------------------------------------------
    if diverging:
        msg = (
            f"the solution diverged: Courant max {_fmt(co)} (limit {_fmt(courant_limit)})"
            f" at {t_str}"
            + (f", growing x{_fmt(growth)} over the last steps" if growth and growth > 10 else "")
            + (f", although the solver returned rc {rc}" if rc == 0 else "")
        )
        return out(
            "divergence",
            msg,
            "the carrier velocity field blew up",
            "; ".join(_blowup_hints(s, ctx, courant_limit)),
        )

    # -- incomplete ------------------------------------------------------------------------------
    last = s.last
    tol = None
    if end_time is not None:
        dt = (last.delta_t if last and last.delta_t else None) or _dt(s, ctx)
        tol = 0.5 * dt if dt else 1e-6 * max(1.0, abs(end_time))
        tol = max(tol, 1e-9 * max(1.0, abs(end_time)))
    short = (
        end_time is not None
        and tol is not None
        and (s.last_time is None or s.last_time < end_time - tol)
    )
    if rc is None or not s.ended or short:
        if rc is None:
            msg = f"no return code: the run has not finished (log at {t_str})"
            cause = "still running, or its status was lost"
            sug = "wait for the process, or rerun"
        elif not s.ended:
            msg = f"the log stops at {t_str} without 'End' (rc {rc})"
            cause = "the log is truncated or the solver stopped without finishing"
            sug = "check that the whole log was captured; rerun"
        else:
            msg = f"the run ended at {t_str}, short of endTime {_fmt(end_time)}"
            cause = (
                "controlDict endTime/stopAt differ from the requested end time, or stopAt"
                " writeNow was triggered"
            )
            sug = f"set endTime {_fmt(end_time)} and stopAt endTime in system/controlDict"
        return out("incomplete", msg, cause, sug)

    # -- mass balance ------------------------------------------------------------------------------
    if expected_mass is not None and last is not None and last.mass_in_system is not None:
        escaped = _escaped_mass(last)
        accounted = last.mass_in_system + escaped
        digits = max(s.mass_digits or 6, 6)  # 6 = OpenFOAM's default writePrecision
        rtol = max(mass_rtol, 10.0 ** -(digits - 1))
        rel = (accounted - expected_mass) / expected_mass if expected_mass else math.inf
        ev.update(
            {
                "expected_mass": expected_mass,
                "accounted_mass": accounted,
                "mass_rel_error": rel,
                "mass_rtol": rtol,
            }
        )
        if abs(rel) > rtol:
            word = "lost" if rel < 0 else "gained"
            inj = last.mass_injected_total
            msg = (
                f"mass {word}: in system {_fmt(last.mass_in_system)} + escaped"
                f" {_fmt(escaped)} = {_fmt(accounted)} kg vs expected"
                f" {_fmt(expected_mass)} kg (relative {rel:+.2e})"
            )
            if inj is not None and abs(inj - expected_mass) > rtol * abs(expected_mass):
                cause = (
                    f"the injectors introduced {_fmt(inj)} kg, not the expected amount (injection"
                    " not finished by endTime, or inconsistent massTotal/nParticle/flow rate)"
                )
                sug = "check SOI/duration/massTotal of the injection models against endTime"
            else:
                cause = (
                    "parcels left the system without a recorded escape (lost in tracking,"
                    " removed at processor or non-interaction patches)"
                )
                sug = (
                    "give every open patch an explicit escape/stick entry in"
                    " localInteractionCoeffs and check the log for lost-particle warnings"
                )
            return out("mass_loss", msg, cause, sug)

    # -- written cloud against the log ------------------------------------------------------
    cm, lm = wr.get("cloud_mass"), wr.get("log_mass")
    if cm is not None and lm is not None and lm > 0:
        rel = (cm - lm) / lm
        ev.update({"written_cloud_mass": cm, "log_mass_at_write": lm, "written_mass_rel": rel})
        if abs(rel) > max(1e-4, 10.0 ** -((s.mass_digits or 6) - 1)):
            return out(
                "mass_loss",
                f"the cloud written at t = {wr.get('time')} holds {_fmt(cm)} kg of particles,"
                f" the solver reported {_fmt(lm)} kg in the system (relative {rel:+.2e})",
                "parcels were lost or duplicated between the solver and the written files"
                " (an incomplete write, or reconstructPar of a decomposed cloud)",
                "rerun the step that wrote the files (reconstructPar -time T); check"
                " processor*/T/lagrangian",
            )

    # -- packing -------------------------------------------------------------------------------
    # a failure when the run ends above the limit and the packing was not being relieved: an
    # initial fill whose random parcels exceed alphaPacked in a few cells and that the packing
    # model brings down, or a transient peak, only gets a note
    series = [
        r.alpha_max for r in s.records if r.alpha_max is not None and math.isfinite(r.alpha_max)
    ]
    a_max, a_src = s.alpha_max, "max cell volume fraction"
    if alpha_packed is not None and a_max is not None and series:
        ev["alpha_packed"] = alpha_packed
        ev["alpha_max"] = a_max
        ev["alpha_max_first"], ev["alpha_max_last"] = series[0], series[-1]
        limit = alpha_packed + packing_margin
        first, last = series[0], series[-1]
        if last > limit and (last >= first or first <= limit):
            hint = _packing_hint(s, ctx, alpha_packed) or (
                f"{a_src} {_fmt(a_max)} exceeds alphaPacked {_fmt(alpha_packed)}: use MPPICFoam"
                " with a packing model, or smaller delta_t"
            )
            return out(
                "over_packed",
                f"{a_src} {_fmt(last)} at the end (peak {_fmt(a_max)}) exceeds alphaPacked"
                f" {_fmt(alpha_packed)} (margin {_fmt(packing_margin)})",
                "the particle stress model does not keep the packing below close packing"
                if ctx.get("packing_model") != "none"
                else "no packing model: nothing keeps the parcels from piling up",
                hint,
                severity="warning",
            )
        if a_max > limit:
            notes.append(
                f"{a_src} reached {_fmt(a_max)} > alphaPacked {_fmt(alpha_packed)} + "
                f"{_fmt(packing_margin)} ({_fmt(first)} at the first step, {_fmt(last)} at the"
                " last): being relieved by the packing model"
                if last < first
                else f"{a_src} peaked at {_fmt(a_max)} > alphaPacked {_fmt(alpha_packed)} and"
                f" ended at {_fmt(last)}"
            )

    # -- success -----------------------------------------------------------------------------
    if sub:
        notes.append(sub)
    if co is not None and co > 1:
        notes.append(f"carrier Courant max {_fmt(co)} > 1")
    severity = "ok"
    tau = _tau_hint(s, ctx)
    if tau and str(ctx.get("integration", "")).lower() == "euler":
        # v1912's Euler is linearly implicit (dtEff = dt/(1 + dt/tau_p)): stable at any ratio,
        # but the slip decays by 1/(1 + r) per step instead of exp(-r)
        r = ev.get("delta_t_over_tau_p") or 0.0
        relax = (
            f"OpenFOAM's Euler scheme is implicit, so the run is stable, but it relaxes the slip"
            f" velocity by 1/(1+{r:.3g}) = {1 / (1 + r):.2g} per step instead of"
            f" exp(-{r:.3g}) = {math.exp(-r):.2g}"
        )
        if r > EULER_FAIL_RATIO:
            return out(
                "under_resolved",
                f"finished at {t_str}, but each time step is {r:.3g} particle response times"
                f" with Euler integration (limit {EULER_FAIL_RATIO:g})",
                relax + ": particle transients (injection, acceleration, wall rebound) are"
                " smeared over steps longer than they last",
                tau + "; the analytical scheme costs the same per step",
                severity="warning",
            )
        notes.append(f"{tau} ({relax})")
        severity = "warning"
    msg = f"finished at {t_str} in {s.n_steps} steps" + (
        f", {ev['n_parcels']} parcels" if ev.get("n_parcels") is not None else ""
    )
    return out("success", msg, "", "", severity=severity)
