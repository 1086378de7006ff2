"""The CSV outputs: a run's series.csv, bodies.csv, contacts.csv and breakages.csv, an oedometer
stage's series.csv and breakages.csv, load_displacement.csv (columns in golden/README.md and
src/dem/run.rs). Every number is written as Rust's shortest round-trip text, so ``float`` of
the text is the engine's f64."""

import csv
import math
import os
import re
from fractions import Fraction

import numpy as np

__all__ = ["Table"]

#: Columns of integers (steps, body indices, counts).
INTEGER_COLUMNS = frozenset(
    ["step", "body", "a", "b", "contacts", "bodies", "breakages", "checked", "undecided", "splits"]
)
#: Columns holding a space-separated list per row (breakages.csv).
LIST_COLUMNS = {"pieces": "int", "piece_volumes": "f64"}

_INTEGER = re.compile(r"-?[0-9]+\Z")


def _float(text):
    return math.nan if text == "" else float(text)


def _fraction(text):
    if text == "":
        return None
    x = float(text)
    return Fraction(x) if math.isfinite(x) else x


class Table:
    """A CSV file with a header row. ``table["x"]`` is a column (:meth:`column`)."""

    def __init__(self, columns, rows, path=None):
        #: The column names, in file order.
        self.columns = list(columns)
        self._rows = rows
        #: The file it was read from.
        self.path = path
        self._cache = {}

    @classmethod
    def read(cls, path):
        """Reads a CSV file."""
        with open(os.fspath(path), newline="", encoding="utf-8") as f:
            r = csv.reader(f)
            try:
                head = next(r)
            except StopIteration:
                raise ValueError("%s: empty, no header row" % path) from None
            rows = []
            for k, row in enumerate(r, start=2):
                if not row:
                    continue
                if len(row) != len(head):
                    raise ValueError(
                        "%s:%d: %d fields, the header has %d" % (path, k, len(row), len(head))
                    )
                rows.append(row)
        return cls(head, rows, os.fspath(path))

    @property
    def kind(self):
        """The file's stem: ``series``, ``bodies``, ``contacts``, ``breakages``, ..."""
        return None if self.path is None else os.path.splitext(os.path.basename(self.path))[0]

    def __len__(self):
        return len(self._rows)

    def __getitem__(self, name):
        return self.column(name)

    def __repr__(self):
        return "<Table %s: %d rows, %s>" % (self.path or "", len(self), ",".join(self.columns))

    def text(self, name):
        """A column's text as written."""
        k = self.columns.index(name)
        return [row[k] for row in self._rows]

    def column(self, name, exact=False):
        """A column: int64 for integer columns (step, body, a, b, contacts, bodies,
        breakages, and checked, undecided, splits of crushing.csv; with an empty field, such as
        crushing.csv's body where no body was checked, float64 with NaN); for ``pieces`` a list
        of int64 arrays and for ``piece_volumes`` a list of float64 arrays (one per row); for
        text columns (``phase``, ``variant``, ``engine``) an array of strings; else float64, an
        empty field NaN. ``exact=True`` gives the floats as Fractions of their exact binary
        value (None for an empty field)."""
        key = (name, exact)
        if key in self._cache:
            return self._cache[key]
        if name not in self.columns:
            raise KeyError("%s: no column %r (columns: %s)" % (self.path, name, ",".join(self.columns)))
        text = self.text(name)
        if name in LIST_COLUMNS:
            if LIST_COLUMNS[name] == "int":
                out = [np.array([int(x) for x in t.split()], dtype=np.int64) for t in text]
            elif exact:
                out = [_object([_fraction(x) for x in t.split()]) for t in text]
            else:
                out = [np.array([float(x) for x in t.split()], dtype=np.float64) for t in text]
        elif name in INTEGER_COLUMNS and all(_INTEGER.match(t) for t in text):
            out = np.array([int(t) for t in text], dtype=np.int64)
        else:
            try:
                floats = [_float(t) for t in text]
            except ValueError:
                out = _object(text)
            else:
                out = _object([_fraction(t) for t in text]) if exact else np.array(floats, dtype=np.float64)
        self._cache[key] = out
        return out

    def where(self, **conditions):
        """The rows whose columns equal the given values, e.g. ``where(step=600, body=1)``."""
        keep = np.ones(len(self), dtype=bool)
        for name, want in conditions.items():
            col = self.column(name)
            keep &= np.array([v == want for v in col], dtype=bool)
        return Table(self.columns, [r for r, k in zip(self._rows, keep) if k], self.path)

    def rows(self):
        """The rows as dicts of text."""
        return [dict(zip(self.columns, r)) for r in self._rows]


def _object(items):
    a = np.empty(len(items), dtype=object)
    a[:] = items
    return a
