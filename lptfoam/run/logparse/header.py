"""The banner a solver prints before its time loop: build, solver, case, number of ranks."""

from __future__ import annotations

import re

from .records import LogSummary, _int

__all__ = ["end_header", "header_entry", "is_header_end"]

_HEADER = re.compile(r"^([A-Za-z/]+[A-Za-z/ ]*?)\s*:\s*(.*)$")
_HEADER_KEYS = {
    "Build",
    "Arch",
    "Exec",
    "Date",
    "Time",
    "Host",
    "PID",
    "I/O",
    "Case",
    "nProcs",
    "trapFpe",
    "fileModificationChecking",
    "allowSystemOperations",
}


def header_entry(s: LogSummary, stripped: str) -> bool:
    """Store a ``key : value`` line of the banner in ``s``; False if ``stripped`` is none."""
    m = _HEADER.match(stripped)
    if not (m and m.group(1) in _HEADER_KEYS):
        return False
    key, val = m.group(1), m.group(2).strip()
    if key == "Time" and not val[:1].isdigit():  # not the header clock "Time   : 05:29"
        return False
    s.header[key] = val
    if key == "Build":
        s.build = val
        mv = re.search(r"OPENFOAM=(\d+)", val) or re.search(r"\bv(\d{4})\b", val)
        if mv:
            s.version = mv.group(1)
    elif key == "Exec":
        s.exec_line = val
        s.solver = val.split()[0] if val else None
    elif key == "nProcs":
        s.n_procs = _int(val)
    elif key == "trapFpe":
        s.trap_fpe = "enabled" in val.lower()
    return True


def is_header_end(stripped: str) -> bool:
    return stripped.startswith("// * * *") or stripped in ("Create time", "Starting time loop")


def end_header(s: LogSummary) -> None:
    """The banner is over: a build that printed no ``trapFpe`` line does not trap."""
    if s.build is not None and s.trap_fpe is None:
        s.trap_fpe = False
    if s.last_phase is None:
        s.last_phase = "setup"
