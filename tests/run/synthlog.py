"""Builders of small synthetic OpenFOAM v1912 log snippets (format copied from real logs)."""

from __future__ import annotations

HEADER = """\
/*---------------------------------------------------------------------------*\\
| =========                 |                                                 |
| \\\\      /  F ield         | OpenFOAM: The Open Source CFD Toolbox           |
\\*---------------------------------------------------------------------------*/
Build  : OPENFOAM=1912 patch=200626
Arch   : "LSB;label=32;scalar=64"
Exec   : {exec_}
Date   : Dec 13 2026
Time   : 05:28:47
Host   : vm
PID    : 4579
I/O    : uncollated
Case   : /tmp/case
nProcs : {nprocs}
{trap}fileModificationChecking : Monitoring run-time modified files using timeStampMaster
allowSystemOperations : Allowing user-supplied system call operations

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //
Create time

Create mesh for time = 0

Selecting patch interaction model localInteraction

Starting time loop

"""

TRAP = "trapFpe: Floating point exception trapping enabled (FOAM_SIGFPE).\n"


def header(exec_: str = "MPPICFoam", nprocs: int = 1, trap: bool = True) -> str:
    return HEADER.format(exec_=exec_, nprocs=nprocs, trap=TRAP if trap else "")


def step(
    t: float,
    co: float | None = 0.01,
    *,
    n: int = 100,
    mass: float = 0.5,
    added: int = 0,
    injected: int = 100,
    mass_injected: float | None = None,
    escape: tuple[int, float] = (0, 0.0),
    stick: tuple[int, float] = (0, 0.0),
    system_escape: tuple[int, float] | None = None,
    alpha: tuple[float, float] | None = (0.1, 0.4),
    subcycles: int | None = None,
    residual: str = "1e-08",
    momentum: str = "0.0123",
    exec_time: float | None = 1.0,
    delta_t: float | None = None,
) -> str:
    mass_injected = mass + escape[1] if mass_injected is None else mass_injected
    sysesc = system_escape if system_escape is not None else (0, 0)
    out = []
    if co is not None:
        out.append(f"Courant Number mean: {co / 3:.8g} max: {co:.8g}")
    if delta_t is not None:
        out.append(f"deltaT = {delta_t:g}")
    out += [f"Time = {t:g}", "", "Evolving kinematicCloud", "", "Solving 3-D cloud kinematicCloud"]
    if added:
        out += ["", "Cloud: kinematicCloud injector: model1", f"    Added {added} new parcels", ""]
    if subcycles is not None:
        out.append(f"    {subcycles} move-collide subCycles")
    out += [
        "Cloud: kinematicCloud",
        f"    Current number of parcels       = {n}",
        f"    Current mass in system          = {mass:.8g}",
        f"    Linear momentum                 = (0 0 -{momentum})",
        f"   |Linear momentum|                = {momentum}",
        "    Linear kinetic energy           = 0.00123",
        "    Average particle per parcel     = 750",
        "    Injector model1:",
        f"      - parcels added               = {injected}",
        f"      - mass introduced             = {mass_injected:.8g}",
        "    Parcel fate: system (number, mass)",
        f"      - escape                      = {sysesc[0]}, {sysesc[1]:.8g}",
        "    Parcel fate: patch outlet (number, mass)",
        f"      - escape                      = {escape[0]}, {escape[1]:.8g}",
        f"      - stick                       = {stick[0]}, {stick[1]:.8g}",
    ]
    if alpha is not None:
        out += [
            f"    Min cell volume fraction        = {alpha[0]:.8g}",
            f"    Max cell volume fraction        = {alpha[1]:.8g}",
            "    Min dense number of parcels     = 88",
        ]
    out += [
        "",
        "PIMPLE: iteration 1",
        f"smoothSolver:  Solving for U.airx, Initial residual = 0.1, Final residual = {residual},"
        " No Iterations 1",
        "GAMG:  Solving for p, Initial residual = 1, Final residual = 0.005, No Iterations 8",
        "time step continuity errors : sum local = 1.7e-08, global = -2.9e-22,"
        " cumulative = -2.9e-22",
    ]
    if exec_time is not None:
        out.append(f"ExecutionTime = {exec_time:g} s  ClockTime = {round(exec_time)} s")
    out.append("")
    return "\n".join(out) + "\n"


def run(
    times: list[float],
    courants: list[float | None] | None = None,
    *,
    end: bool = True,
    exec_: str = "MPPICFoam",
    trap: bool = True,
    **kw,
) -> str:
    courants = courants if courants is not None else [0.01] * len(times)
    s = header(exec_=exec_, trap=trap)
    for i, (t, c) in enumerate(zip(times, courants, strict=True)):
        s += step(t, c, exec_time=0.1 * (i + 1), **kw)
    if end:
        s += "End\n\n"
    return s


FPE_STACK = """\
#0  Foam::error::printStack(Foam::Ostream&) at ??:?
#1  Foam::sigFpe::sigHandler(int) at ??:?
#2  ? in /lib/x86_64-linux-gnu/libc.so.6
#3  Foam::symGaussSeidelSmoother::smooth(Foam::word const&, Foam::Field<double>&) at ??:?
#4  Foam::PackingModels::Implicit<Foam::MPPICCloud<>>::cacheFields(bool) at ??:?
#5  ? in /usr/bin/MPPICFoam
#6  __libc_start_main in /lib/x86_64-linux-gnu/libc.so.6
"""

# OpenFOAM prints the header line with a trailing blank
FATAL_IO = (
    "\n\n--> FOAM FATAL IO ERROR: \n"
    + """\
Unknown patchInteractionModel type bogusInteraction

Valid patchInteractionModel types :
5(localInteraction multiInteraction none rebound standardWallInteraction)


file: /nonexistent/case/constant/kinematicCloudProperties.subModels from line 60 to line 181.

    From function static Foam::autoPtr<Foam::PatchInteractionModel<CloudType> > New(dict&)
    in file lnInclude/PatchInteractionModelNew.C at line 49.

FOAM aborting

#0  Foam::error::printStack(Foam::Ostream&) at ??:?
#1  Foam::IOerror::abort() at ??:?
#2  ? in /usr/bin/MPPICFoam
"""
)

FATAL_PLAIN = (
    "\n\n--> FOAM FATAL ERROR: \n"
    + """\
cannot find file "/nonexistent/case/constant/g"

    From function virtual Foam::autoPtr<Foam::ISstream> Foam::readStream(regIOobject&) const
    in file global/fileOperations/uncollatedFileOperation/uncollatedFileOperation.C at line 548.

FOAM exiting

"""
)


def prefixed(text: str, rank: int) -> str:
    return "".join(f"[{rank}] {ln}\n" for ln in text.splitlines())
