"""Readers for polyoracle's outputs (golden/README.md is the specification).

``polyoracle.load(path)`` reads a file and returns one small object per format:

=================================  ===============================
``format`` tag (or file name)      object
=================================  ===============================
``polyoracle-results/1``           :class:`Results` of :class:`Result`
``polyoracle-cases/1``             :class:`Cases` of :class:`Case`
``polyoracle-grains/1``            :class:`GrainLibrary` of :class:`Grain`
``polyoracle-scene/1``             :class:`Scene`
``polyoracle-checkpoint/1``        :class:`Checkpoint`
``polyoracle-state/1``             :class:`State`
``polyoracle-oedometer-summary/1`` :class:`Summary`
``polyoracle-oedometer-stage/1``   :class:`StageSummary`
``*.csv``                          :class:`Table`
=================================  ===============================

Numbers follow golden/README.md, "Numbers": every accessor returns float64 numpy arrays (or a
float for a scalar) by default, and :class:`fractions.Fraction` values (numpy arrays of dtype
object) with ``exact=True``. A JSON number is its nearest f64 and, exactly, that f64's binary
value; a ``"p/q"`` string is exact and its f64 the correctly rounded one.
"""

import os

from ._csv import Table
from ._formats import (
    Case,
    Cases,
    Checkpoint,
    Document,
    Grain,
    GrainLibrary,
    ConvexPolyhedron,
    Result,
    Results,
    Scene,
    StageSummary,
    State,
    Summary,
    from_json,
    read_json,
)
from ._geometry import rigid_motion, rotation_matrix
from ._numbers import Num, parse_json, to_f64, to_fraction, values

__version__ = "0.1.0"

__all__ = [
    "load",
    "from_json",
    "parse_json",
    "values",
    "to_fraction",
    "to_f64",
    "rigid_motion",
    "rotation_matrix",
    "Num",
    "Document",
    "Results",
    "Result",
    "Cases",
    "Case",
    "ConvexPolyhedron",
    "GrainLibrary",
    "Grain",
    "Scene",
    "Checkpoint",
    "State",
    "Summary",
    "StageSummary",
    "Table",
]


def load(path):
    """Reads one of polyoracle's files: a ``.csv`` file as a :class:`Table`, a JSON file as
    the object of its ``format`` tag (ValueError for a format this package does not read)."""
    p = os.fspath(path)
    if p.endswith(".csv"):
        return Table.read(p)
    return from_json(read_json(p), p)
