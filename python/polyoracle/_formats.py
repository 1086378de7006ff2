"""The JSON formats of golden/README.md, one small class each."""

import os
import re

import numpy as np

from ._geometry import rigid_motion
from ._numbers import Num, _array, _digits_to_int, parse_json, plain, to_fraction, values

__all__ = [
    "Document",
    "ConvexPolyhedron",
    "Results",
    "Result",
    "Cases",
    "Case",
    "GrainLibrary",
    "Grain",
    "Scene",
    "Checkpoint",
    "State",
    "Summary",
    "StageSummary",
]


def _walk(node, path):
    if path is None or path == "":
        return node
    parts = path.split(".") if isinstance(path, str) else list(path)
    at = []
    for p in parts:
        at.append(str(p))
        try:
            if isinstance(node, list):
                node = node[int(p)]
            elif isinstance(node, dict):
                node = node[p]
            else:
                raise KeyError(p)
        except (KeyError, IndexError, ValueError):
            raise KeyError("no %s" % ".".join(at)) from None
    return node


def _int(v):
    """An integer field (a JSON integer, or a string of digits such as a seed)."""
    if isinstance(v, str):
        t = v.strip()
        if not re.fullmatch(r"-?[0-9]+", t):
            raise ValueError("%r is not an integer" % t)
        n = _digits_to_int(t.lstrip("-"))
        return -n if t.startswith("-") else n
    return int(v)


class _Node:
    """Parsed JSON (numbers kept as their text) with typed access by path."""

    def __init__(self, raw):
        #: The parsed JSON; every number is a :class:`polyoracle.Num` holding its text.
        self.raw = raw

    def get(self, path=None):
        """The parsed JSON at ``path`` ("a.b.0.c" or a sequence of keys and indices)."""
        return _walk(self.raw, path)

    def value(self, path=None, exact=False):
        """The numbers at ``path`` under the number rules (:func:`polyoracle.values`)."""
        return values(self.get(path), exact)

    @property
    def data(self):
        """The JSON as plain Python (numbers as int for integer text, else float)."""
        return plain(self.raw)


class Document(_Node):
    """A JSON file of one of polyoracle's formats."""

    #: The ``format`` tag this class reads.
    FORMAT = None

    def __init__(self, raw, path=None):
        super().__init__(raw)
        #: The file it was read from (None when built from parsed JSON).
        self.path = path
        fmt = raw.get("format") if isinstance(raw, dict) else None
        if self.FORMAT is not None and fmt != self.FORMAT:
            raise ValueError("%s: format %r, expected %r" % (path or "(json)", fmt, self.FORMAT))
        #: The ``format`` tag.
        self.format = fmt

    def __repr__(self):
        return "<%s %s>" % (type(self).__name__, self.path or "")


class ConvexPolyhedron(_Node):
    """A polyhedron block (golden/README.md, "Polyhedron block")."""

    def vertices(self, exact=False):
        """The vertices, (n, 3): the ``f64`` fields, or the ``exact`` ones as Fractions."""
        return _array([v["exact"] if exact else v["f64"] for v in self.raw["vertices"]], exact)

    @property
    def faces(self):
        """The faces' vertex loops (counter-clockwise seen from outside), lists of indices."""
        return [[_int(i) for i in f["loop"]] for f in self.raw["faces"]]

    def planes(self, exact=False):
        """The outward face planes (a, b, c, d), (m, 4): primitive integers as Fractions with
        ``exact=True``, else their f64."""
        return _array([f["plane"] for f in self.raw["faces"]], exact)

    @property
    def origins(self):
        """Per face ``"A"``, ``"B"`` or ``"AB"`` (contact intersections), else None."""
        if all("origin" in f for f in self.raw["faces"]):
            return [f["origin"] for f in self.raw["faces"]]
        return None

    def volume(self, exact=False):
        """The volume (float, or a Fraction with ``exact=True``)."""
        return values(self.raw["volume"], exact)

    def centroid(self, exact=False):
        """The centroid, (3,)."""
        return values(self.raw["centroid"], exact)

    def inertia(self, exact=False):
        """The inertia tensor about the centroid for unit density, (3, 3)."""
        return values(self.raw["inertia"], exact)

    def principal_moments(self):
        """The principal moments, ascending (f64: correctly rounded, not exact values)."""
        return values(self.raw["principal"]["moments"])

    def principal_axes(self):
        """The unit principal axes, row k for moment k (f64)."""
        return values(self.raw["principal"]["axes"])


class _Entry(_Node):
    @property
    def id(self):
        """The case's ``id``."""
        return self.raw["id"]

    @property
    def op(self):
        """The ``op``."""
        return self.raw["op"]

    def __repr__(self):
        return "<%s %s %s>" % (type(self).__name__, self.op, self.id)


class Result(_Entry):
    """One result of a result file."""

    @property
    def status(self):
        """``ok``, ``degenerate``, ``empty``, ``unbounded``, ``error``, or an op's own."""
        return self.raw["status"]

    def block(self, path):
        """The polyhedron block at ``path`` (e.g. ``"below"``, ``"pieces.2"``,
        ``"intersection"``) as a :class:`ConvexPolyhedron`, or None when it is null or absent."""
        try:
            node = self.get(path)
        except KeyError:
            return None
        return None if node is None else ConvexPolyhedron(node)

    @property
    def polyhedron(self):
        """The ``polyhedron`` block (ops hull, halfspaces, mass, voronoi_cell, grain), or None."""
        return self.block("polyhedron")


class Case(_Entry):
    """One case of a case file; its numbers are input numbers (JSON number or "p/q")."""

    @property
    def note(self):
        """The free-text ``note``, or None."""
        return self.raw.get("note")


class _Collection(Document):
    _KEY = None
    _ITEM = None

    def __init__(self, raw, path=None):
        super().__init__(raw, path)
        self._items = [self._ITEM(x) for x in raw[self._KEY]]
        self._by_id = {x.id: x for x in self._items}

    def __len__(self):
        return len(self._items)

    def __iter__(self):
        return iter(self._items)

    def __getitem__(self, key):
        """By ``id`` (a string) or by position (an int)."""
        if isinstance(key, str):
            return self._by_id[key]
        return self._items[key]

    @property
    def ids(self):
        """The ids, in file order."""
        return [x.id for x in self._items]


class Results(_Collection):
    """A result file ``polyoracle-results/1``: ``results[id]`` is a :class:`Result`."""

    FORMAT = "polyoracle-results/1"
    _KEY = "results"
    _ITEM = Result

    @property
    def results(self):
        """The results, in file order."""
        return list(self._items)


class Cases(_Collection):
    """A case file ``polyoracle-cases/1``: ``cases[id]`` is a :class:`Case`."""

    FORMAT = "polyoracle-cases/1"
    _KEY = "cases"
    _ITEM = Case

    @property
    def cases(self):
        """The cases, in file order."""
        return list(self._items)


class Grain(_Node):
    """One grain of a library: ``index``, ``seed``, ``generator`` (parsed JSON) and
    ``polyhedron`` (a :class:`ConvexPolyhedron`)."""

    def __init__(self, raw):
        super().__init__(raw)
        self.index = _int(raw["index"])
        self.seed = _int(raw["seed"])
        self.generator = raw["generator"]
        self.polyhedron = ConvexPolyhedron(raw["polyhedron"])

    def __repr__(self):
        return "<Grain %d seed %d>" % (self.index, self.seed)


class GrainLibrary(Document):
    """A grain library ``polyoracle-grains/1``: ``grains`` is a list of :class:`Grain`."""

    FORMAT = "polyoracle-grains/1"

    def __init__(self, raw, path=None):
        super().__init__(raw, path)
        lib = raw["library"]
        #: The library seed (int).
        self.seed = _int(lib["seed"])
        #: The number of grains the header announces.
        self.count = _int(lib["count"])
        #: The length unit (``"m"``).
        self.units = lib.get("units")
        #: The grain op's parameters (parsed JSON; lengths exact "p/q").
        self.params = lib.get("params")
        self.grains = [Grain(g) for g in raw["grains"]]

    def __len__(self):
        return len(self.grains)

    def __iter__(self):
        return iter(self.grains)

    def __getitem__(self, i):
        return self.grains[i]


class Scene(Document):
    """A scene ``polyoracle-scene/1`` (golden/README.md, "Scenes")."""

    FORMAT = "polyoracle-scene/1"

    @property
    def name(self):
        return self.raw["name"]

    @property
    def steps(self):
        return _int(self.raw["steps"])

    @property
    def dt(self):
        """The time step (s), or None when it is ``{"auto": s}`` (see :attr:`dt_auto`)."""
        d = self.raw["dt"]
        return None if isinstance(d, dict) else values(d)

    @property
    def dt_auto(self):
        """The safety factor of ``"dt": {"auto": s}``, or None for a given time step."""
        d = self.raw["dt"]
        return values(d["auto"]) if isinstance(d, dict) else None

    @property
    def materials(self):
        """The materials (plain dicts)."""
        return plain(self.raw["materials"])

    @property
    def bodies(self):
        """The bodies as parsed JSON (shapes, motion, velocities, ...)."""
        return self.raw["bodies"]

    @property
    def names(self):
        """The body names (``body{i}`` where a body has none, as polyoracle names it)."""
        return [b.get("name", "body%d" % i) for i, b in enumerate(self.raw["bodies"])]

    def index(self, name):
        """The index of the body named ``name``."""
        return self.names.index(name)

    def shape_vertices(self, i, exact=False):
        """The points that define body ``i``'s shape in the world frame, its ``offset`` added:
        the listed ``vertices``, or the 8 corners of a ``box`` (corner k takes the maximum on
        axis j when bit j of k is set). The body is their convex hull; this does not compute the
        hull. A ``grain`` shape is generated by polyoracle and is not reproduced here
        (ValueError)."""
        shape = self.raw["bodies"][i]["shape"]
        if "vertices" in shape:
            pts = [[to_fraction(x) for x in p] for p in shape["vertices"]]
        elif "box" in shape:
            lo = [to_fraction(x) for x in shape["box"][0]]
            hi = [to_fraction(x) for x in shape["box"][1]]
            pts = [[hi[j] if k >> j & 1 else lo[j] for j in range(3)] for k in range(8)]
        elif "grain" in shape:
            raise ValueError(
                "body %d: a grain shape is made by polyoracle's generator; take its vertices "
                "from a grain case's result, a library or a state" % i
            )
        else:
            raise ValueError("body %d: unknown shape %r" % (i, sorted(shape)))
        if "offset" in shape:
            off = [to_fraction(x) for x in shape["offset"]]
            pts = [[p[j] + off[j] for j in range(3)] for p in pts]
        return _array(pts, exact)


class Checkpoint(Document):
    """A run's checkpoint ``polyoracle-checkpoint/1`` (``checkpoint.json``, ``final.json``,
    an oedometer stage's ``peak.json``): the scene it came from and the f64 state at ``step``.

    Body ``i`` is scene body ``i`` for ``i < len(scene.bodies)``, else piece
    ``i - len(scene.bodies)`` (bodies made by crushing, appended in order)."""

    FORMAT = "polyoracle-checkpoint/1"

    def __init__(self, raw, path=None):
        super().__init__(raw, path)
        #: The embedded scene (:class:`Scene`).
        self.scene = Scene(raw["scene"], path)
        self._bodies = raw["bodies"]

    @property
    def step(self):
        return _int(self.raw["step"])

    @property
    def time(self):
        return values(self.raw["time"])

    def __len__(self):
        return len(self._bodies)

    @property
    def names(self):
        """Every body's name: the scene's, then the pieces'."""
        return self.scene.names + [p["name"] for p in self.raw.get("pieces", [])]

    def _column(self, key, exact):
        return _array([b[key] for b in self._bodies], exact)

    def positions(self, exact=False):
        """Every body's position (centre of mass, the body frame origin), (n, 3)."""
        return self._column("pos", exact)

    def velocities(self, exact=False):
        """Every body's linear velocity, (n, 3)."""
        return self._column("vel", exact)

    def orientations(self, exact=False):
        """Every body's orientation quaternion (w, x, y, z), (n, 4)."""
        return self._column("ori", exact)

    def angular_velocities(self, exact=False):
        """Every body's angular velocity (world frame), (n, 3)."""
        return self._column("angvel", exact)

    def angular_momenta(self, exact=False):
        """Every body's angular momentum (world frame), (n, 3)."""
        return self._column("angmom", exact)

    @property
    def active(self):
        """Per body: False once it has been split into pieces."""
        return np.array([bool(a) for a in self.raw["active"]], dtype=bool)

    @property
    def pieces(self):
        """The pieces made by crushing: parsed JSON ``{"name", "material", "vertices"}``."""
        return self.raw.get("pieces", [])

    def piece_vertices(self, k, exact=False):
        """Piece ``k``'s recorded vertices: its exact world shape when it was made."""
        return _array(self.pieces[k]["vertices"], exact)

    @property
    def breakages(self):
        """The breakages (plain dicts: step, body, pieces, sigma_e, f_t, removed_volume,
        removed_mass, removed_kinetic)."""
        return plain(self.raw.get("breakages", []))

    @property
    def contacts(self):
        """The contact states: parsed JSON ``{"pair", "shear", "normal"}``."""
        return self.raw.get("contacts", [])

    @property
    def energy(self):
        """The accumulated energies (plain dict of floats)."""
        return {k: float(v) for k, v in self.raw["energy"].items()}

    def world_vertices(self, i, local, exact=False):
        """Body ``i``'s world vertices at this checkpoint: the exact image R(q)/|q|^2 x + pos
        of its local shape under the checkpoint's pose (src/dem/body.rs, ``world_shape``).

        The checkpoint does not hold local shapes (polyoracle derives each from the scene's
        world shape with an MPFR principal frame); give them as ``local``: a :class:`State`
        of the same run at any step (``polyoracle state-at``; a body's local shape never
        changes), whose body with id ``i`` is used, or the local vertices themselves (n x 3)."""
        pts = local.local_vertices(i, exact=True) if isinstance(local, State) else local
        b = self._bodies[i]
        return rigid_motion(pts, b["ori"], b["pos"], exact)


class State(Document):
    """An engine state ``polyoracle-state/1`` (golden/README.md, "Engine states").

    Bodies are addressed by their ``id`` (an int for a JSON integer, else the string)."""

    FORMAT = "polyoracle-state/1"

    def __init__(self, raw, path=None):
        super().__init__(raw, path)
        self._bodies = raw["bodies"]
        self._index = {}
        for k, b in enumerate(self._bodies):
            self._index[self._id(b["id"])] = k

    @staticmethod
    def _id(v):
        return plain(v) if isinstance(v, Num) else v

    @property
    def step(self):
        s = self.raw.get("step")
        return None if s is None else plain(s)

    @property
    def time(self):
        t = self.raw.get("time")
        return None if t is None else values(t)

    @property
    def normal_from(self):
        return self.raw["normal_from"]

    @property
    def forces_on(self):
        return self.raw.get("forces_on", "b")

    @property
    def ids(self):
        """The body ids, in file order."""
        return [self._id(b["id"]) for b in self._bodies]

    def body(self, id):
        """The parsed JSON of the body with this id."""
        try:
            return self._bodies[self._index[id]]
        except KeyError:
            raise KeyError(
                "%s: no body with id %r (polyoracle's states hold the active bodies only)"
                % (self.path or "(state)", id)
            ) from None

    @property
    def names(self):
        """The bodies' ``name`` (None where absent), in file order."""
        return [b.get("name") for b in self._bodies]

    @property
    def fixed(self):
        """Per body (file order): ``fixed``."""
        return np.array([bool(b.get("fixed", False)) for b in self._bodies], dtype=bool)

    def local_vertices(self, id, exact=False):
        """The body's ``local_vertices`` (KeyError for a body given by world ``vertices``)."""
        return _array(self.body(id)["local_vertices"], exact)

    def position(self, id, exact=False):
        """The body's ``position`` (only with ``local_vertices``)."""
        return values(self.body(id)["position"], exact)

    def orientation(self, id, exact=False):
        """The body's ``orientation`` quaternion (w, x, y, z) (only with ``local_vertices``)."""
        return values(self.body(id)["orientation"], exact)

    def world_vertices(self, id, exact=False):
        """The body's points in the world frame: its ``vertices``, or the exact image
        R(q)/|q|^2 x + position of its ``local_vertices`` (src/exact/rotation.rs), exact or
        correctly rounded. (The body is their hull; the points are not reduced to it.)"""
        b = self.body(id)
        if "vertices" in b:
            return _array(b["vertices"], exact)
        return rigid_motion(b["local_vertices"], b["orientation"], b["position"], exact)

    @property
    def contacts(self):
        """The contacts as parsed JSON."""
        return self.raw.get("contacts", [])

    @property
    def pairs(self):
        """The contacts' pairs of body ids."""
        return [tuple(self._id(x) for x in c["pair"]) for c in self.contacts]

    def contact_values(self, key, exact=False):
        """One key of every contact (``volume``, ``point``, ``normal``, ``normal_force``, ...)
        stacked: an array, or a list when the shapes differ (a magnitude beside a vector);
        a missing key gives NaN (None with ``exact=True``)."""
        return _array([c.get(key) for c in self.contacts], exact)


class _OedometerDocument(Document):
    """An oedometer output with a ``name`` and a time step ``dt`` (s)."""

    @property
    def name(self):
        return self.raw.get("name")

    @property
    def dt(self):
        return values(self.raw["dt"])


class Summary(_OedometerDocument):
    """An oedometer summary ``polyoracle-oedometer-summary/1`` (``summary.json``)."""

    FORMAT = "polyoracle-oedometer-summary/1"

    @property
    def variants(self):
        """Per variant (plain dicts, in the file's order)."""
        return plain(self.raw.get("variants", []))

    def variant(self, f0):
        """The variant of strength ``f0`` (Pa)."""
        for v in self.variants:
            if v["f0"] == f0:
                return v
        raise KeyError("no variant with f0 = %r" % (f0,))


class StageSummary(_OedometerDocument):
    """The summary of one load stage run from its file, ``polyoracle-oedometer-stage/1``
    (``summary.json`` of ``polyoracle oedometer --stage``)."""

    FORMAT = "polyoracle-oedometer-stage/1"

    @property
    def variant(self):
        """The stage's record (a plain dict), as a variant's in :class:`Summary`."""
        return plain(self.raw["variant"])


FORMATS = {
    cls.FORMAT: cls
    for cls in (Results, Cases, GrainLibrary, Scene, Checkpoint, State, Summary, StageSummary)
}


def from_json(raw, path=None):
    """The object for parsed JSON (from :func:`polyoracle.parse_json`), by its format tag."""
    fmt = raw.get("format") if isinstance(raw, dict) else None
    cls = FORMATS.get(fmt)
    if cls is None:
        raise ValueError(
            "%s: format %r is not one this package reads (%s)"
            % (path or "(json)", fmt, ", ".join(sorted(FORMATS)))
        )
    return cls(raw, path)


def read_json(path):
    """Parses a JSON file with numbers kept as text."""
    with open(os.fspath(path), encoding="utf-8") as f:
        return parse_json(f.read())
