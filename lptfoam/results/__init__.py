"""Fast numpy readers for OpenFOAM v1912 output (lagrangian clouds and fields).

* :func:`read_cloud` (``<case>/<t>``, ``cloud=``, ``fields=``): ``{name: array}`` with
  ``positions`` (N, 3) and ``cell`` (N,) int32; decomposed cases are concatenated over
  ``processor*/`` automatically.  Single files: :func:`read_cloud_field`,
  :func:`read_positions`, :func:`read_barycentric`; DPMFoam collision records come back as
  :class:`RaggedField`.
* :func:`read_internal_field` (``vol*Field`` ``internalField`` / ``::Internal`` ``value``).

The mesh (:func:`lptfoam.foam.polymesh.read_mesh`), the time and processor folders
(:mod:`lptfoam.foam.casedir`) and the file format itself (:mod:`lptfoam.foam`) are read by the
OpenFOAM I/O layer below. ASCII, binary (``arch`` honoured) and gzip-compressed files;
malformed, truncated or inconsistent files raise :class:`lptfoam.foam.stream.FoamReadError`.
ASCII lists go through the compiled parser (:mod:`lptfoam.foam.cparse`, built at install;
~1.2-1.5x the pandas C parser on the same numbers), else pandas (imported lazily), else numpy.
"""

from importlib import import_module
from typing import TYPE_CHECKING, Any

#: public name -> submodule; imported on first use (PEP 562), so that importing the package
#: does not pull in numpy
_WHERE = {
    "read_internal_field": "fields",
    "RaggedField": "cloudfiles",
    "list_clouds": "lagrangian",
    "read_barycentric": "cloudfiles",
    "read_cloud": "lagrangian",
    "read_cloud_decomposed": "lagrangian",
    "read_cloud_field": "cloudfiles",
    "read_cloud_properties": "lagrangian",
    "read_positions": "cloudfiles",
}

if TYPE_CHECKING:  # for type checkers and IDEs: the eager imports
    from .cloudfiles import RaggedField, read_barycentric, read_cloud_field, read_positions
    from .fields import read_internal_field
    from .lagrangian import list_clouds, read_cloud, read_cloud_decomposed, read_cloud_properties


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        value = getattr(import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_WHERE))


__all__ = [
    "RaggedField",
    "list_clouds",
    "read_barycentric",
    "read_cloud",
    "read_cloud_decomposed",
    "read_cloud_field",
    "read_cloud_properties",
    "read_internal_field",
    "read_positions",
]
