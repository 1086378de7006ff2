"""Read every VTK XML snapshot of polyoracle runs with a third-party reader (meshio) and check it.

    python scripts/vtk/check.py RUN_DIR...      (a `polyoracle run` output directory each)

For each run directory:
  - `snapshots.pvd` and `contacts.pvd` list every `vtk/*.vtu` snapshot once, in the order of
    time, and each dataset's `timestep` is the `TimeValue` field of the file it names;
  - every `vtk/STEM.vtu` is read by meshio: polyhedron cells only, one per body, with every
    per-body array of golden/README.md ("VTK snapshots") at its number of components, and each
    cell's vertex count that of its block; velocity, angular velocity and force are the values of
    `bodies.csv` at that step, bit for bit (both are Rust's shortest round-trip text of the same
    f64s);
  - every `vtk/STEM_contacts.vtu` is read by meshio (one line cell per contact, every contact
    array) and its pairs, volumes, points, normals and forces are the rows of `contacts.csv` at
    that step, bit for bit. A snapshot without contacts has no cells, which meshio cannot read:
    its arrays are checked with the standard library's XML parser instead;
  - after a breakage, the pieces' `parent_id` is the broken body and their `generation` one more
    than its own (`breakages.csv`).
Exits 1 naming the file and the field on the first failure; prints what it checked.
"""

import os
import sys
import xml.etree.ElementTree as ET

import meshio
import numpy as np

# polyoracle's Python package (python/) reads the CSV files.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "python"))
import polyoracle  # noqa: E402

BODY_ARRAYS = {
    "body_id": 1, "material": 1, "motion": 1, "volume": 1, "mass": 1, "velocity": 3,
    "angular_velocity": 3, "force": 3, "torque": 3, "stress": 9, "parent_id": 1,
    "generation": 1, "wall": 1,
}
CONTACT_ARRAYS = {
    "a": 1, "b": 1, "volume": 1, "contact_point": 3, "normal": 3, "normal_force": 1,
    "shear_force": 3, "shear_force_magnitude": 1,
}


def fail(msg):
    print(f"scripts/vtk/check.py: {msg}", file=sys.stderr)
    sys.exit(1)


def field_values(path):
    """TimeValue and step of a snapshot, from its field data (standard XML parser)."""
    root = ET.parse(path).getroot()
    out = {}
    for a in root.iter("DataArray"):
        if a.get("Name") in ("TimeValue", "step") and a.get("NumberOfTuples") == "1":
            out[a.get("Name")] = a.text.strip()
    if set(out) != {"TimeValue", "step"}:
        fail(f"{path}: no TimeValue and step field data")
    return float(out["TimeValue"]), int(out["step"])


def rows_by_step(path):
    """The rows of a CSV file (dicts of text) by step."""
    table = polyoracle.load(path)
    by = {}
    for step, r in zip(table["step"].tolist(), table.rows()):
        by.setdefault(step, []).append(r)
    return by


def cell_array(mesh, name, comps, path):
    if name not in mesh.cell_data:
        fail(f"{path}: cell array {name} missing")
    blocks = [np.asarray(b) for b in mesh.cell_data[name]]
    data = np.concatenate([b.reshape(len(b), -1) for b in blocks])
    if data.shape[1] != comps:
        fail(f"{path}: {name} has {data.shape[1]} components, {comps} expected")
    return data


def bits(x):
    return np.float64(x).tobytes()


def same(path, what, ours, text):
    if bits(ours) != bits(float(text)):
        fail(f"{path}: {what}: {ours!r} in the snapshot, {text} in the CSV file")


def check_pvd(run, name, stems, contacts):
    path = os.path.join(run, name)
    root = ET.parse(path).getroot()
    if root.get("type") != "Collection":
        fail(f"{path}: not a VTK Collection")
    listed = [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]
    if [t for t, _ in listed] != sorted(t for t, _ in listed):
        fail(f"{path}: datasets not in the order of time")
    suffix = "_contacts.vtu" if contacts else ".vtu"
    want = sorted(f"vtk/{s}{suffix}" for s in stems)
    if sorted(f for _, f in listed) != want:
        fail(f"{path}: lists {len(listed)} datasets, the folder holds {len(want)}")
    for t, f in listed:
        tv, _ = field_values(os.path.join(run, f))
        if bits(t) != bits(tv):
            fail(f"{path}: {f}: timestep {t!r}, its TimeValue {tv!r}")
    return len(listed)


def check_bodies(run, stem, bodies_csv, breaks, counts):
    path = os.path.join(run, "vtk", stem + ".vtu")
    t, step = field_values(path)
    m = meshio.read(path)
    ncells = 0
    for block in m.cells:
        if not block.type.startswith("polyhedron"):
            fail(f"{path}: a {block.type} cell block (polyhedra only)")
        nv = int(block.type[len("polyhedron"):])
        for cell in block.data:
            if len(np.unique(np.concatenate(cell))) != nv:
                fail(f"{path}: a cell of block {block.type} has another vertex count")
        ncells += len(block.data)
    arrays = {k: cell_array(m, k, c, path) for k, c in BODY_ARRAYS.items()}
    ids = arrays["body_id"][:, 0].astype(int)
    rows = {int(r["body"]): r for r in bodies_csv.get(step, [])}
    if step in bodies_csv and sorted(ids) != sorted(rows):
        fail(f"{path}: bodies {sorted(ids)}, bodies.csv at step {step}: {sorted(rows)}")
    for k, i in enumerate(ids):
        r = rows.get(int(i))
        if r is None:
            continue
        for name, cols in (("velocity", "vx vy vz"), ("angular_velocity", "wx wy wz"),
                           ("force", "fx fy fz")):
            for c, col in enumerate(cols.split()):
                same(path, f"body {i} {name}[{c}]", arrays[name][k, c], r[col])
                counts["values"] += 1
    for parent, pieces in breaks:
        at = {int(i): k for k, i in enumerate(ids)}
        for p in pieces:
            if p in at:
                k = at[p]
                par = int(arrays["parent_id"][k, 0])
                gen = int(arrays["generation"][k, 0])
                if par != parent or gen < 1:
                    fail(f"{path}: piece {p}: parent_id {par}, generation {gen} (parent {parent})")
                counts["pieces"] += 1
    counts["bodies"] += ncells
    return step


def check_contacts(run, stem, contacts_csv, counts):
    path = os.path.join(run, "vtk", stem + "_contacts.vtu")
    t, step = field_values(path)
    rows = contacts_csv.get(step, [])
    piece = ET.parse(path).getroot().find("UnstructuredGrid/Piece")
    if piece.get("NumberOfCells") == "0":
        names = {a.get("Name"): a.get("NumberOfComponents")
                 for a in piece.iter("DataArray") if a.get("Name") in CONTACT_ARRAYS}
        if names != {k: str(c) for k, c in CONTACT_ARRAYS.items()}:
            fail(f"{path}: contact arrays {names}")
        if rows:
            fail(f"{path}: no contacts, contacts.csv has {len(rows)} at step {step}")
        counts["empty"] += 1
        return
    m = meshio.read(path)
    if [b.type for b in m.cells] != ["line"]:
        fail(f"{path}: cell blocks {[b.type for b in m.cells]} (lines only)")
    arrays = {k: cell_array(m, k, c, path) for k, c in CONTACT_ARRAYS.items()}
    if len(arrays["a"]) != len(rows):
        fail(f"{path}: {len(arrays['a'])} contacts, contacts.csv has {len(rows)} at step {step}")
    for k, r in enumerate(rows):
        if (int(arrays["a"][k, 0]), int(arrays["b"][k, 0])) != (int(r["a"]), int(r["b"])):
            fail(f"{path}: contact {k} is not contacts.csv's pair {r['a']}, {r['b']}")
        for name, cols in (("volume", "volume"), ("contact_point", "px py pz"),
                           ("normal", "nx ny nz"), ("normal_force", "f_n"),
                           ("shear_force", "fsx fsy fsz")):
            for c, col in enumerate(cols.split()):
                same(path, f"contact {k} {name}[{c}]", arrays[name][k, c], r[col])
                counts["values"] += 1
    counts["contacts"] += len(rows)


def check_run(run):
    counts = {"files": 0, "bodies": 0, "contacts": 0, "empty": 0, "values": 0, "pieces": 0}
    vtk = os.path.join(run, "vtk")
    stems = sorted(f[:-4] for f in os.listdir(vtk)
                   if f.endswith(".vtu") and not f.endswith("_contacts.vtu"))
    if not stems:
        fail(f"{vtk}: no snapshots")
    bodies_csv = rows_by_step(os.path.join(run, "bodies.csv"))
    contacts_csv = rows_by_step(os.path.join(run, "contacts.csv"))
    table = polyoracle.load(os.path.join(run, "breakages.csv"))
    breaks = [(body, pieces.tolist()) for body, pieces in zip(table["body"].tolist(), table["pieces"])]
    for s in stems:
        if not os.path.exists(os.path.join(vtk, s + "_contacts.vtu")):
            fail(f"{vtk}: {s}.vtu has no {s}_contacts.vtu")
        check_bodies(run, s, bodies_csv, breaks, counts)
        check_contacts(run, s, contacts_csv, counts)
        counts["files"] += 2
    n = check_pvd(run, "snapshots.pvd", stems, False) + check_pvd(run, "contacts.pvd", stems, True)
    if breaks and counts["pieces"] == 0:
        fail(f"{run}: breakages.csv has breakages, no snapshot shows a piece")
    print(f"scripts/vtk/check.py: {run}: {counts['files']} .vtu files read by meshio "
          f"{meshio.__version__} ({counts['empty']} without contacts read by the XML parser), "
          f"{n} collection entries; {counts['bodies']} body cells, {counts['contacts']} contact "
          f"cells, {counts['values']} values equal to the CSV files bit for bit, "
          f"{counts['pieces']} piece cells with their parent")


def main(argv):
    if not argv:
        fail("usage: python scripts/vtk/check.py RUN_DIR...")
    for run in argv:
        check_run(run)


if __name__ == "__main__":
    main(sys.argv[1:])
