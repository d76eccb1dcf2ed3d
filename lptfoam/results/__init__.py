"""Fast numpy readers for OpenFOAM v1912 output (lagrangian clouds, fields, mesh, times).

* :func:`read_cloud` (``<case>/<t>``, ``cloud=``, ``fields=``): ``{name: array}`` with
  ``positions`` (N, 3) and ``cell`` (N,) int32; decomposed cases are concatenated over
  ``processor*/`` automatically.  Single files: :func:`read_cloud_field`,
  :func:`read_positions`, :func:`read_barycentric`; DPMFoam collision records come back as
  :class:`RaggedField`.
* :func:`read_internal_field` (``vol*Field`` ``internalField`` / ``::Internal`` ``value``).
* :func:`read_mesh` -> :class:`Mesh` with ``cell_centres`` / ``cell_volumes`` computed exactly as
  OpenFOAM's primitiveMesh does.
* :func:`list_times`, :func:`latest_time`, :func:`list_processor_times`.

ASCII, binary (``arch`` honoured) and gzip-compressed files; malformed, truncated or
inconsistent files raise :class:`FoamReadError`.  ASCII lists go through the compiled parser
(:mod:`cparse`, built at install; ~1.2-1.5x the pandas C parser on the same numbers), else
pandas (imported lazily), else numpy.
"""

from importlib import import_module
from typing import TYPE_CHECKING, Any

#: public name -> submodule; imported on first use (PEP 562), so that ``lptfoam.results.times``
#: (used by the runner before the solver starts) does not pull in numpy
_WHERE = {
    "read_internal_field": "fields",
    "FoamReadError": "foamfile",
    "read_header": "foamfile",
    "RaggedField": "lagrangian",
    "list_clouds": "lagrangian",
    "read_barycentric": "lagrangian",
    "read_cloud": "lagrangian",
    "read_cloud_decomposed": "lagrangian",
    "read_cloud_field": "lagrangian",
    "read_cloud_properties": "lagrangian",
    "read_positions": "lagrangian",
    "Mesh": "mesh",
    "read_mesh": "mesh",
    "is_decomposed": "times",
    "latest_time": "times",
    "list_processor_dirs": "times",
    "list_processor_times": "times",
    "list_times": "times",
}

if TYPE_CHECKING:  # for type checkers and IDEs: the eager imports
    from .fields import read_internal_field
    from .foamfile import FoamReadError, read_header
    from .lagrangian import (
        RaggedField,
        list_clouds,
        read_barycentric,
        read_cloud,
        read_cloud_decomposed,
        read_cloud_field,
        read_cloud_properties,
        read_positions,
    )
    from .mesh import Mesh, read_mesh
    from .times import (
        is_decomposed,
        latest_time,
        list_processor_dirs,
        list_processor_times,
        list_times,
    )


def __getattr__(name: str) -> Any:
    if name in _WHERE:
        value = getattr(import_module(f".{_WHERE[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_WHERE))


__all__ = [
    "FoamReadError",
    "Mesh",
    "RaggedField",
    "is_decomposed",
    "latest_time",
    "list_clouds",
    "list_processor_dirs",
    "list_processor_times",
    "list_times",
    "read_barycentric",
    "read_cloud",
    "read_cloud_decomposed",
    "read_cloud_field",
    "read_cloud_properties",
    "read_header",
    "read_internal_field",
    "read_mesh",
    "read_positions",
]
