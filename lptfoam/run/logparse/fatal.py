"""Fatal error blocks of a solver log: ``--> FOAM FATAL (IO) ERROR`` up to ``FOAM exiting``.

Every rank of a parallel run prints the same error at the same time and MPI interleaves their
output (even inside lines), so blocks are collected per rank and a copy of an error already
seen is recognised and merged into it rather than counted again.
"""

from __future__ import annotations

import os
import re
from dataclasses import replace
from typing import Any

from .records import FatalError, LogSummary

__all__ = ["FatalBlocks"]

FATAL = re.compile(r"--> FOAM FATAL (IO )?ERROR\s*:?\s*(.*)$")
EXITING = re.compile(r"^(FOAM (?:parallel run )?(?:exiting|aborting))\s*$")
_FILELOC = re.compile(r"^\s*file:\s*(.+?)\s+(?:from line (\d+) to line (\d+)|at line (\d+))\.?\s*$")
_FROMFN = re.compile(r"^\s*From (?:function )?(.*)$")
_INFILE = re.compile(r"^\s*in file (.*)$")
_ATLINE = re.compile(r"^\s*at line (\d+)\.?\s*$")  # tail of an "in file" line split by MPI
_SRC_LINE = re.compile(r"\s+at line \d+$")
_SRC_FILE = re.compile(r"/\S+\.[CH]\b")

_MAX_BLOCK = 200  # lines kept from a fatal block


def _fatal_ids(message: str, function: str | None, source: str | None) -> dict[str, set[str]]:
    """What copies of one fatal error printed by several ranks are matched on, by kind:
    first message line ``m``, function ``f``, source file ``s`` (sets: merged copies keep
    every variant that interleaving produced)."""
    first = message.split("\n", 1)[0].strip()
    src = _SRC_FILE.search(source or "")
    return {
        "m": {first} if first else set(),
        "f": {function.strip()} if function else set(),
        "s": {src.group(0)} if src else set(),
    }


def _merge_fatal(a: FatalError, b: FatalError) -> FatalError:
    """Two ranks' copies of one error as one: the master's (lowest rank: it prints the real
    file location, the others "IOstream ... at line 0"), with what interleaving cost it taken
    from the other copy (an empty or garbled message, a lost function or source line)."""
    rank = lambda e: -1 if e.rank is None else e.rank  # noqa: E731
    master, other = (a, b) if rank(a) <= rank(b) else (b, a)
    msg = master.message
    if (not msg or "--> FOAM" in msg) and other.message and "--> FOAM" not in other.message:
        msg = other.message
    return replace(
        master,
        message=msg,
        function=master.function or other.function,
        source=master.source or other.source,
    )


def _same_fatal(a: dict[str, set[str]], b: dict[str, set[str]]) -> bool:
    """Copies of one error: the same first message line or function; or the same source file
    unless both the message and the function say otherwise (two errors of one file)."""
    if a["m"] & b["m"] or a["f"] & b["f"]:
        return True
    if not a["s"] & b["s"]:
        return False
    differ = [bool(a[k]) and bool(b[k]) and not a[k] & b[k] for k in ("m", "f")]
    return not all(differ)


def _split_scope(file: str | None) -> tuple[str | None, str | None]:
    """'/case/constant/kinematicCloudProperties.subModels' -> (path, 'subModels')."""
    if not file:
        return file, None
    if os.path.exists(file):
        return file, None
    head, _, base = file.rpartition("/")
    parts = base.split(".")
    for i in range(len(parts) - 1, 0, -1):
        cand = (head + "/" if head else "") + ".".join(parts[:i])
        if os.path.exists(cand):
            return cand, ".".join(parts[i:])
    # not on this machine: OpenFOAM case files rarely contain dots except field names ("U.air")
    if len(parts) > 1 and head:
        return (head + "/" + parts[0], ".".join(parts[1:]))
    return file, None


class FatalBlocks:
    """The open fatal blocks, one per rank, and the distinct errors closed so far; the first
    distinct error goes to ``summary.fatal`` and every distinct one counts in ``fatal_count``."""

    def __init__(self, summary: LogSummary) -> None:
        self._s = summary
        # parallel ranks print theirs at the same time, interleaved
        self.open: dict[int | None, dict[str, Any]] = {}
        # identifiers of each distinct fatal error, and of the one in summary.fatal
        self._seen: list[dict[str, set[str]]] = []
        self._key: dict[str, set[str]] | None = None

    def start(self, rank: int | None, m: re.Match[str]) -> None:
        """A ``--> FOAM FATAL`` line (matched by ``FATAL``) opens ``rank``'s block."""
        self.close(rank)
        self.open[rank] = {
            "io": bool(m.group(1)),
            "rank": rank,
            "lines": [m.group(2)] if m.group(2).strip() else [],
            "stage": "msg",
        }

    def line(self, rank: int | None, line: str, stripped: str) -> bool:
        """Consume a line of ``rank``'s open block; False if the line is not part of it."""
        f = self.open[rank]
        me = EXITING.match(stripped)
        if me:
            self._s.exit_message = self._s.exit_message or me.group(1)
            self.close(f["rank"])
            return True
        if f["stage"] == "msg":
            ml = _FILELOC.match(line)
            if ml:
                f["file"] = ml.group(1)
                a = ml.group(2) or ml.group(4)
                b = ml.group(3) or ml.group(4)
                f["line_start"], f["line_end"] = int(a), int(b)
                return True
            mfn = _FROMFN.match(line)
            if mfn and line[:1].isspace():
                f["function"] = mfn.group(1).strip()
                f["stage"] = "fn"
                return True
            if len(f["lines"]) < _MAX_BLOCK:
                f["lines"].append(line.rstrip())
            return True
        if f["stage"] == "fn":
            mi = _INFILE.match(line)
            if mi:
                f["source"] = mi.group(1).strip().rstrip(".")
                f["stage"] = "done"
                return True
            if not stripped:
                return True
            self.close(f["rank"])
            return False
        # done: swallow blank lines until FOAM exiting
        if not stripped:
            return True
        ma = _ATLINE.match(line)
        if ma and f.get("source") and not _SRC_LINE.search(f["source"]):
            # interleaved parallel output can break "in file X at line N." in two
            f["source"] = f"{f['source']} at line {ma.group(1)}"
            return True
        self.close(f["rank"])
        return False

    def close_all(self) -> None:
        for r in sorted(self.open, key=lambda x: -1 if x is None else x):
            self.close(r)

    def close(self, rank: int | None) -> None:
        f = self.open.pop(rank, None)
        if f is None:
            return
        lines = [ln.strip() for ln in f["lines"]]
        # collapse runs of blank lines, strip leading/trailing blank lines
        out: list[str] = []
        for ln in lines:
            if not ln and (not out or not out[-1]):
                continue
            out.append(ln)
        while out and not out[-1]:
            out.pop()
        message = "\n".join(out)
        # every rank prints the same error, and parallel output interleaves (even mid-line), so
        # a copy is recognised by its first message line, function or source file (_same_fatal)
        key = _fatal_ids(message, f.get("function"), f.get("source"))
        kept = self._s.fatal
        seen = next((ids for ids in self._seen if _same_fatal(ids, key)), None)
        file, scope = _split_scope(f.get("file"))
        block = FatalError(
            io=f["io"],
            message=message,
            file=file,
            scope=scope,
            line_start=f.get("line_start"),
            line_end=f.get("line_end"),
            function=f.get("function"),
            source=f.get("source"),
            rank=f["rank"],
        )
        if seen is not None:
            for k, v in key.items():
                seen[k] |= v
            if seen is self._key and kept is not None:  # another rank's copy of it
                self._s.fatal = _merge_fatal(kept, block)
            return
        self._seen.append(key)
        self._s.fatal_count += 1
        if kept is None:  # keep the first distinct error
            self._key = key
            self._s.fatal = block
