"""``--> FOAM Warning`` blocks of a solver log, counted once per distinct message.

Every rank prints the same warning, so a warning's count is the largest count of any one rank.
"""

from __future__ import annotations

import re
from typing import Any

from .records import FoamWarning, LogSummary

__all__ = ["WarningBlocks"]

WARNING = re.compile(r"--> FOAM Warning\s*:?\s*(.*)$")

_MAX_WARNINGS = 500  # distinct warning messages kept
_MAX_LINES = 30  # lines kept from one warning block


class WarningBlocks:
    """The open warning block (one at a time) and the distinct warnings in ``summary``."""

    def __init__(self, summary: LogSummary) -> None:
        self._s = summary
        self.open: dict[str, Any] | None = None
        # (message, function) -> (index in summary.warnings, {rank: count})
        self._counts: dict[tuple[str, str], tuple[int, dict[int, int]]] = {}

    def start(self, rank: int | None, m: re.Match[str]) -> None:
        """A ``--> FOAM Warning`` line (matched by ``WARNING``) opens a block."""
        self.close()
        self.open = {"rank": rank, "lines": [m.group(1)] if m.group(1) else []}

    def line(self, rank: int | None, line: str, stripped: str) -> bool:
        """Consume an indented line of the open block of ``rank``; otherwise close the block
        and return False."""
        w = self.open
        assert w is not None
        if rank == w["rank"] and line[:1].isspace() and stripped:
            if len(w["lines"]) < _MAX_LINES:
                w["lines"].append(stripped)
            return True
        self.close()
        return False

    def close(self) -> None:
        w = self.open
        if w is None:
            return
        self.open = None
        fn = None
        msg_lines = []
        for ln in w["lines"]:
            if ln.startswith("From "):
                fn = ln[5:].removeprefix("function ").strip()
            elif ln.startswith("in file "):
                continue
            else:
                msg_lines.append(ln)
        msg = " ".join(msg_lines).strip() or (fn or "")
        key = (msg, fn or "")
        entry = self._counts.get(key)
        if entry is None:
            if len(self._counts) >= _MAX_WARNINGS:
                return
            entry = self._counts[key] = (len(self._s.warnings), {})
            self._s.warnings.append(FoamWarning(message=msg, count=0, function=fn))
        idx, counts = entry
        r = -1 if w["rank"] is None else w["rank"]
        counts[r] = counts.get(r, 0) + 1
        # global count = the largest count of any single rank (ranks print the same warning)
        self._s.warnings[idx].count = max(counts.values())
