"""Render OpenFOAM files from the Jinja2 templates in ``templates/``.

Every ``{{ expression }}`` passes :func:`lptfoam.foam.formatter.foam_value` (installed as the
environment's ``finalize``): a template cannot emit a value that is not a number, a vector or
an OpenFOAM word. Templates are looked up in lptfoam's own folder, then in the folders of
``LPTFOAM_TEMPLATES`` (:func:`template_path`; docs/extending.md).

A dialect (:mod:`lptfoam.case.dialect`) may have a variant of a template: ``X.<variant>.j2``
beside ``X.j2`` is used instead, for the first of the dialect's ``variants`` that has one, also
where a template includes ``X.j2``; a template without variants serves every dialect.
"""

from __future__ import annotations

import os
from functools import lru_cache
from pathlib import Path
from typing import Any

import jinja2

from lptfoam.case.dialect import dialect_for
from lptfoam.foam.formatter import foam_value
from lptfoam.foam.versions import VERSIONS


def templates_dir() -> Path:
    """The template folder: packaged inside the wheel, or the source tree's ``templates/``."""
    here = Path(__file__).resolve().parent.parent
    for candidate in (here / "templates", here.parent / "templates"):
        if (candidate / "_header.j2").is_file():
            return candidate
    raise FileNotFoundError("lptfoam templates not found (broken installation?)")


TEMPLATES_ENV = "LPTFOAM_TEMPLATES"
"""Environment variable: more template folders (``os.pathsep``-separated), for sub-models
defined outside lptfoam."""


def template_path() -> list[Path]:
    """The template folders in search order: lptfoam's own, then those of
    ``LPTFOAM_TEMPLATES``, which add templates and never replace one of lptfoam's."""
    extra = os.environ.get(TEMPLATES_ENV, "").split(os.pathsep)
    return [templates_dir(), *(Path(f).expanduser() for f in extra if f.strip())]


class _VariantEnvironment(jinja2.Environment):
    """An environment that resolves every template name to its dialect variant, if any."""

    variants: tuple[str, ...] = ()

    def variant(self, name: str) -> str:
        if not self.variants or not name.endswith(".j2"):
            return name
        if not hasattr(self, "_known"):
            assert self.loader is not None
            self._known = frozenset(self.loader.list_templates())
        for v in self.variants:
            candidate = f"{name[:-3]}.{v}.j2"
            if candidate in self._known:
                return candidate
        return name

    def join_path(self, template: str, parent: str) -> str:
        return self.variant(template)


@lru_cache(maxsize=16)
def environment(variants: tuple[str, ...] = ()) -> _VariantEnvironment:
    """The environment of one dialect's template ``variants`` (none: the plain templates)."""
    env = _VariantEnvironment(
        loader=jinja2.FileSystemLoader([str(f) for f in template_path()]),
        undefined=jinja2.StrictUndefined,
        finalize=foam_value,
        autoescape=False,
        keep_trailing_newline=True,
        trim_blocks=False,
        lstrip_blocks=False,
    )
    env.variants = variants
    return env


def render(template: str, variants: tuple[str, ...] = (), **variables: Any) -> str:
    """Render one template (path relative to ``templates/``) with ``variables``, through the
    dialect ``variants``; without a ``dialect`` and ``target`` in ``variables``, those of v1912.

    A template found in no folder of :func:`template_path` (also one a template includes) is
    a ValueError naming it and the folders."""
    if "dialect" not in variables:  # rendered outside a case (run.decompose): Debian's v1912
        variables = {"dialect": dialect_for(VERSIONS[0]), **variables}
    variables.setdefault("target", VERSIONS[0])
    try:
        env = environment(variants)
        text = env.get_template(env.variant(template)).render(**variables)
    except jinja2.TemplateNotFound as err:
        folders = ", ".join(str(f) for f in template_path())
        raise ValueError(
            f"template {err.name} not found in {folders} (a sub-model defined outside lptfoam "
            f"needs its template folder in {TEMPLATES_ENV})"
        ) from None
    return text if text.endswith("\n") else text + "\n"
