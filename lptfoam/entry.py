"""The one top-level handler of lptfoam's command lines: never a traceback on the console.

Expected errors print their message and exit 2 (bad input) or 1 (a failed run or write):
lptfoam's own exceptions (a ``ValueError`` of lptfoam is bad input, any other one a failure) and
write failures (a full disk, a refused permission: :func:`lptfoam.foam.atomic.classify`).
Anything else is a bug: its traceback goes to a file, in the command's case or output folder
when that exists already (never creating one), else in the temporary folder, and one line names
the file; exit 1. Ctrl-C exits 130.

This module sits at the bottom of the layers (it imports only :mod:`lptfoam.foam`), so that
every click group with an entry point of its own (``lptfoam``, ``python -m lptfoam.sweep.cli``)
uses it: ``@click.group(cls=HandledGroup)``.
"""

from __future__ import annotations

import datetime
import errno
import os
import platform
import sys
import tempfile
import traceback
from pathlib import Path
from typing import Any

import click

from lptfoam.foam.atomic import WriteFailed, classify

__all__ = ["EXIT_BAD_INPUT", "EXIT_FAILED", "EXIT_INTERRUPTED", "FolderCommand", "HandledGroup",
           "handle"]  # fmt: skip

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130
#: errors of a path that cannot be used as given (bad input, not a bug)
_BAD_PATH = (errno.ENOENT, errno.ENOTDIR, errno.EEXIST, errno.EISDIR, errno.ENAMETOOLONG,
             errno.ELOOP)  # fmt: skip
FOLDER_PARAMS = ("out", "output", "case", "target", "sweep_dir")
"""Parameters naming the folder a command works in, in order of preference."""
_FOLDER = "lptfoam.folder"


class FolderCommand(click.Command):
    """A command that notes the folder it works in (``ctx.meta``) for a crash report."""

    def invoke(self, ctx: click.Context) -> Any:
        ctx.meta[_FOLDER] = next(
            (str(v) for k in FOLDER_PARAMS if (v := ctx.params.get(k)) and Path(v).is_dir()),
            None,
        )
        return super().invoke(ctx)


class HandledGroup(click.Group):
    """A click group whose commands never end in a traceback (see the module docstring)."""

    command_class = FolderCommand

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except (click.exceptions.Exit, click.exceptions.Abort, click.ClickException):
            raise  # click's own: --help, usage errors
        except KeyboardInterrupt:
            click.echo("\ninterrupted", err=True)
            sys.exit(EXIT_INTERRUPTED)
        except Exception as exc:  # noqa: BLE001 - the point of this handler
            sys.exit(handle(exc, ctx.meta.get(_FOLDER)))


def handle(exc: Exception, folder: str | None = None) -> int:
    """Print ``exc`` as one line (an unexpected one: with the file holding its traceback) and
    return the exit code."""
    if isinstance(exc, OSError) and not isinstance(exc, WriteFailed):
        at = Path(exc.filename).parent if isinstance(exc.filename, str) else Path.cwd()
        exc = classify(exc, at)
    if isinstance(exc, WriteFailed):
        click.echo(str(exc), err=True)
        return EXIT_FAILED
    if isinstance(exc, OSError) and exc.errno in _BAD_PATH and exc.filename is not None:
        # a path given on the command line that cannot be a folder or file (-o /proc/x, a path
        # through a file): bad input, named with the reason
        click.echo(f"{exc.filename}: {exc.strerror} (not a usable path)", err=True)
        return EXIT_BAD_INPUT
    if type(exc).__module__.split(".")[0] == "lptfoam":
        click.echo(str(exc), err=True)
        return EXIT_BAD_INPUT if isinstance(exc, ValueError) else EXIT_FAILED
    report = _write_report(exc, folder)
    first = (str(exc).strip().splitlines() or [""])[0][:200]
    where = f"the traceback is in {report}" if report else "no traceback file could be written"
    click.echo(
        f"internal error (a bug in lptfoam, please report it): {type(exc).__name__}: {first}; "
        f"{where}",
        err=True,
    )
    return EXIT_FAILED


def _write_report(exc: Exception, folder: str | None) -> Path | None:
    """The traceback of ``exc`` in a new file in ``folder`` (else the temporary folder)."""
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    text = "".join(
        [
            f"lptfoam crash report {stamp}\n",
            f"command: {' '.join(sys.argv)}\n",
            f"python {platform.python_version()} on {platform.platform()}\n\n",
            *traceback.format_exception(exc),
        ]
    )
    for place in (folder, tempfile.gettempdir()):
        if place is None:
            continue
        try:
            fd, name = tempfile.mkstemp(prefix=f"lptfoam-crash-{stamp}-", suffix=".txt",
                                        dir=place)  # fmt: skip
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
            return Path(name)
        except OSError:
            continue
    return None
