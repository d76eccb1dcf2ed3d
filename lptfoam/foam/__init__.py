"""OpenFOAM file I/O: the bottom layer of lptfoam.

Everything that reads or writes files on disk in OpenFOAM's formats (and lptfoam's own files
beside them) lives here. This package imports nothing else from lptfoam, so every other layer
may use it. Its modules, by concern:

* reading data files: :mod:`~lptfoam.foam.stream` (paths, gzip), :mod:`~lptfoam.foam.tokens`
  (tokens, the header entries, top-level keywords), :mod:`~lptfoam.foam.header`,
  :mod:`~lptfoam.foam.lists` (list prefixes, binary bodies), :mod:`~lptfoam.foam.records`
  (``Cloud`` records),
  :mod:`~lptfoam.foam.asciilist` (ASCII bodies: the parser backends
  :mod:`~lptfoam.foam.cparse` and :mod:`~lptfoam.foam.pdtable`, pieces, threads);
* dictionaries through foamlib: :mod:`~lptfoam.foam.dictionary`; the one value formatter of
  everything lptfoam writes into one: :mod:`~lptfoam.foam.formatter`;
* a case folder, its time and processor folders and lptfoam's files in it:
  :mod:`~lptfoam.foam.casedir`; atomic writes: :mod:`~lptfoam.foam.atomic`;
* meshes: :mod:`~lptfoam.foam.polymesh` (the polyMesh files) and
  :mod:`~lptfoam.foam.geometry` (OpenFOAM's cell centres and volumes); imported meshes,
  treated as hostile: :mod:`~lptfoam.foam.untrusted`, :mod:`~lptfoam.foam.gmsh`,
  :mod:`~lptfoam.foam.meshcopy`, :mod:`~lptfoam.foam.meshinfo`, :mod:`~lptfoam.foam.tetlocate`.
"""
