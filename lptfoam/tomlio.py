"""Reading TOML input files with problems reported as ``(field, message)`` pairs."""

from __future__ import annotations

import tomllib
from collections.abc import Callable
from pathlib import Path
from typing import Any


def read_toml(
    path: Path, error: Callable[[str, list[tuple[str, str]]], Exception]
) -> dict[str, Any]:
    """Parse ``path``; an unreadable file or bad TOML raises ``error(source, problems)``."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise error(str(path), [("(file)", f"cannot read: {exc.strerror}")]) from None
    try:
        return text, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(str(path), [("(TOML)", str(exc))]) from None
