//! Snapshots for ParaView and other VTK readers (formats in golden/README.md, "VTK snapshots").
//!
//! Each snapshot is three files, all from the same state:
//! - `STEM.vtk`: legacy VTK PolyData, one polygon per face (cell data: body id, velocity, grain
//!   stress); kept for the readers of earlier outputs;
//! - `STEM.vtu`: VTK XML UnstructuredGrid, one polyhedron cell (VTK type 42) per active body, its
//!   exact world vertices rounded to f64, with the per-body arrays below as cell data and the
//!   simulated time as the field `TimeValue`;
//! - `STEM_contacts.vtu`: the contact network, one line cell (VTK type 3) per contact from the
//!   centre of mass of body a to that of body b (the contact point for a wall), with the
//!   contact's arrays as cell data.
//!
//! A [`Collection`] lists the `.vtu` snapshots of a directory with their times and writes the
//! ParaView collections `snapshots.pvd` and `contacts.pvd`, so that ParaView animates a run in
//! simulated time. Every number is written in Rust's shortest round-trip form: a reader gets the
//! same f64 bits as the engine's.

use super::body::Motion;
use super::scene::Scene;
use super::vec::{V3, cross, sub};
use crate::exact::rational_to_f64;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The per-body stress of the last step's contacts: sigma = (1/V) sum sym(l F^T), l = contact
/// point - body position, F the force on the body (paper eq. (2), symmetrised; tension positive).
pub fn grain_stresses(scene: &Scene) -> Vec<[[f64; 3]; 3]> {
    let mut s = vec![[[0.0; 3]; 3]; scene.bodies.len()];
    for c in &scene.last_contacts {
        for (body, sign) in [(c.pair.0, -1.0), (c.pair.1, 1.0)] {
            let l = sub(c.forces.point, scene.bodies[body].state.pos);
            let f = c.forces.force.map(|x| sign * x);
            for i in 0..3 {
                for j in 0..3 {
                    s[body][i][j] += 0.5 * (l[i] * f[j] + l[j] * f[i]);
                }
            }
        }
    }
    for (b, m) in scene.bodies.iter().zip(&mut s) {
        let v = rational_to_f64(&b.volume);
        for row in m.iter_mut() {
            for x in row.iter_mut() {
                *x /= v;
            }
        }
    }
    s
}

/// Legacy VTK PolyData of all bodies at the current state.
pub fn vtk_text(scene: &Scene, title: &str) -> String {
    let stresses = grain_stresses(scene);
    let mut points = String::new();
    let mut polys = String::new();
    let (mut np, mut nf, mut size) = (0usize, 0usize, 0usize);
    let mut cells = Vec::new();
    for (i, b) in scene.bodies.iter().enumerate().filter(|(_, b)| b.active) {
        let w = b.world_shape();
        for v in w.vertices() {
            let c = v.to_f64();
            let _ = writeln!(points, "{:e} {:e} {:e}", c[0], c[1], c[2]);
        }
        for f in w.faces() {
            let _ = write!(polys, "{}", f.corners.len());
            for k in &f.corners {
                let _ = write!(polys, " {}", np + k);
            }
            polys.push('\n');
            nf += 1;
            size += f.corners.len() + 1;
            cells.push(i);
        }
        np += w.vertices().len();
    }
    let mut s = format!(
        "# vtk DataFile Version 3.0\n{title}\nASCII\nDATASET POLYDATA\nPOINTS {np} double\n{points}POLYGONS {nf} {size}\n{polys}CELL_DATA {nf}\nSCALARS body_id int 1\nLOOKUP_TABLE default\n"
    );
    for &i in &cells {
        let _ = writeln!(s, "{i}");
    }
    s.push_str("VECTORS velocity double\n");
    for &i in &cells {
        let v = scene.bodies[i].state.vel;
        let _ = writeln!(s, "{:e} {:e} {:e}", v[0], v[1], v[2]);
    }
    s.push_str("TENSORS stress double\n");
    for &i in &cells {
        for row in &stresses[i] {
            let _ = writeln!(s, "{:e} {:e} {:e}", row[0], row[1], row[2]);
        }
    }
    s
}

/// The per-body cell arrays of `STEM.vtu`: (name, components, VTK type).
pub const BODY_ARRAYS: [(&str, usize, &str); 13] = [
    ("body_id", 1, "Int64"),
    ("material", 1, "Int32"),
    ("motion", 1, "Int32"),
    ("volume", 1, "Float64"),
    ("mass", 1, "Float64"),
    ("velocity", 3, "Float64"),
    ("angular_velocity", 3, "Float64"),
    ("force", 3, "Float64"),
    ("torque", 3, "Float64"),
    ("stress", 9, "Float64"),
    ("parent_id", 1, "Int64"),
    ("generation", 1, "Int32"),
    ("wall", 1, "Int32"),
];

/// The per-contact cell arrays of `STEM_contacts.vtu`: (name, components, VTK type).
pub const CONTACT_ARRAYS: [(&str, usize, &str); 8] = [
    ("a", 1, "Int64"),
    ("b", 1, "Int64"),
    ("volume", 1, "Float64"),
    ("contact_point", 3, "Float64"),
    ("normal", 3, "Float64"),
    ("normal_force", 1, "Float64"),
    ("shear_force", 3, "Float64"),
    ("shear_force_magnitude", 1, "Float64"),
];

/// One cell array being filled: its values as text.
struct Array {
    name: &'static str,
    components: usize,
    kind: &'static str,
    text: String,
}

impl Array {
    fn new((name, components, kind): (&'static str, usize, &'static str)) -> Array {
        Array {
            name,
            components,
            kind,
            text: String::new(),
        }
    }
    fn float(&mut self, x: f64) {
        let _ = write!(self.text, "{x:e} ");
    }
    fn floats(&mut self, xs: &[f64]) {
        for &x in xs {
            self.float(x);
        }
    }
    fn int(&mut self, x: i64) {
        let _ = write!(self.text, "{x} ");
    }
    fn xml(&self, out: &mut String) {
        let _ = writeln!(
            out,
            "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">{}</DataArray>",
            self.kind,
            self.name,
            self.components,
            content(&self.text)
        );
    }
}

/// The text of a data array: its values, or one space for none (an empty element reads as no
/// text at all in some XML readers, meshio's among them).
fn content(values: &str) -> &str {
    match values.trim_end() {
        "" => " ",
        v => v,
    }
}

/// A `.vtu` file of `scene`'s time and step: the XML declaration and `comment`, the time and
/// step as field data, the piece of `counts` = (points, cells), its points, its cell arrays
/// (type, name, values) and its cell data (`attributes`: the active arrays), and the closing
/// tags.
fn vtu(
    scene: &Scene,
    comment: &str,
    (points, cells): (usize, usize),
    coordinates: &str,
    topology: &[(&str, &str, &str)],
    attributes: &str,
    arrays: &[Array],
) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "<?xml version=\"1.0\"?>\n<!-- {comment} -->\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <UnstructuredGrid>\n    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:e}</DataArray>\n      <DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>\n    </FieldData>\n",
        scene.time, scene.step
    );
    let _ = write!(
        out,
        "    <Piece NumberOfPoints=\"{points}\" NumberOfCells=\"{cells}\">\n      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">{}</DataArray>\n      </Points>\n      <Cells>\n",
        content(coordinates)
    );
    for (kind, name, values) in topology {
        let _ = writeln!(
            out,
            "        <DataArray type=\"{kind}\" Name=\"{name}\" format=\"ascii\">{}</DataArray>",
            content(values)
        );
    }
    let _ = writeln!(out, "      </Cells>\n      <CellData {attributes}>");
    for a in arrays {
        a.xml(&mut out);
    }
    out.push_str("      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    out
}

/// Body i's parent (the body it was cut from) and generation (0: an original body).
fn lineage(scene: &Scene) -> Vec<(i64, i32)> {
    let mut out = vec![(-1i64, 0i32); scene.bodies.len()];
    for b in &scene.breakages {
        let g = out[b.body].1 + 1;
        for &p in &b.pieces {
            out[p] = (b.body as i64, g);
        }
    }
    out
}

/// The contact torque on every body from the last step's contacts: (C - x) x F, summed in pair
/// order (the engine's own sum, see [`super::scene`]).
fn torques(scene: &Scene) -> Vec<V3> {
    let mut t = vec![[0.0; 3]; scene.bodies.len()];
    for c in &scene.last_contacts {
        let f = c.forces.force;
        let (i, j) = c.pair;
        let tj = cross(sub(c.forces.point, scene.bodies[j].state.pos), f);
        let ti = cross(sub(c.forces.point, scene.bodies[i].state.pos), f);
        t[j] = std::array::from_fn(|k| t[j][k] + tj[k]);
        t[i] = std::array::from_fn(|k| t[i][k] - ti[k]);
    }
    t
}

/// `STEM.vtu`: every active body as a polyhedron cell with the arrays of [`BODY_ARRAYS`], the
/// cells in the order of their vertex count, then of body id.
/// `motion`: 0 free, 1 fixed, 2 prescribed; `wall`: 1 for a body that is not free (walls,
/// plates), so a threshold on it hides them; `material`: the index in the scene's materials
/// (named in the file's comment); `force`: the total contact force of the last step (for a fixed
/// or prescribed body the reaction); `torque`: the contact torque about the centre of mass;
/// `stress`: the grain stress (paper eq. (2)); `parent_id`: the body it was cut from (-1: none).
pub fn vtu_bodies(scene: &Scene, title: &str) -> String {
    let stresses = grain_stresses(scene);
    let torque = torques(scene);
    let lineage = lineage(scene);
    let (mut points, mut conn, mut offsets, mut types, mut faces, mut face_offsets) = (
        String::new(),
        String::new(),
        String::new(),
        String::new(),
        String::new(),
        String::new(),
    );
    let mut arrays: Vec<Array> = BODY_ARRAYS.iter().map(|&a| Array::new(a)).collect();
    let (mut np, mut nc, mut nfaces_total) = (0usize, 0usize, 0usize);
    // Cells in the order of their vertex count, then of body id: meshio groups polyhedra into
    // blocks by vertex count and keeps the cell data with its cells only in that order.
    let mut shapes: Vec<(usize, crate::geometry::ConvexPolyhedron)> = scene
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.active)
        .map(|(i, b)| (i, b.world_shape()))
        .collect();
    shapes.sort_by_key(|(i, w)| (w.vertices().len(), *i));
    for (i, w) in &shapes {
        let (i, b) = (*i, &scene.bodies[*i]);
        let nv = w.vertices().len();
        for v in w.vertices() {
            let c = v.to_f64();
            let _ = write!(points, "{:e} {:e} {:e} ", c[0], c[1], c[2]);
        }
        for k in 0..nv {
            let _ = write!(conn, "{} ", np + k);
        }
        let _ = write!(offsets, "{} ", np + nv);
        types.push_str("42 ");
        let _ = write!(faces, "{} ", w.faces().len());
        nfaces_total += 1;
        for f in w.faces() {
            let _ = write!(faces, "{} ", f.corners.len());
            for k in &f.corners {
                let _ = write!(faces, "{} ", np + k);
            }
            nfaces_total += 1 + f.corners.len();
        }
        let _ = write!(face_offsets, "{nfaces_total} ");
        np += nv;
        nc += 1;
        let s = &b.state;
        let motion = match b.motion {
            Motion::Free => 0,
            Motion::Fixed => 1,
            Motion::Prescribed => 2,
        };
        let st = &stresses[i];
        let [
            a_id,
            a_mat,
            a_motion,
            a_vol,
            a_mass,
            a_vel,
            a_w,
            a_f,
            a_t,
            a_st,
            a_par,
            a_gen,
            a_wall,
        ] = &mut arrays[..]
        else {
            unreachable!("BODY_ARRAYS has 13 entries")
        };
        a_id.int(i as i64);
        a_mat.int(b.material as i64);
        a_motion.int(motion);
        a_vol.float(rational_to_f64(&b.volume));
        a_mass.float(b.mass);
        a_vel.floats(&s.vel);
        a_w.floats(&s.angvel);
        a_f.floats(scene.last_forces.get(i).unwrap_or(&[0.0; 3]));
        a_t.floats(&torque[i]);
        for row in st {
            a_st.floats(row);
        }
        a_par.int(lineage[i].0);
        a_gen.int(i64::from(lineage[i].1));
        a_wall.int(i64::from(b.motion != Motion::Free));
    }
    let materials: Vec<String> = scene
        .materials
        .iter()
        .enumerate()
        .map(|(k, m)| format!("{k} {}", m.name.replace("--", "- -")))
        .collect();
    let title = title.replace("--", "- -");
    vtu(
        scene,
        &format!(
            "polyoracle {title}: bodies; materials: {}",
            materials.join(", ")
        ),
        (np, nc),
        &points,
        &[
            ("Int64", "connectivity", &conn),
            ("Int64", "offsets", &offsets),
            ("UInt8", "types", &types),
            ("Int64", "faces", &faces),
            ("Int64", "faceoffsets", &face_offsets),
        ],
        "Scalars=\"body_id\" Vectors=\"velocity\" Tensors=\"stress\"",
        &arrays,
    )
}

/// `STEM_contacts.vtu`: every contact of the last step as a line from body a to body b (a < b):
/// each end is the body's centre of mass, or the contact point for a body that is not free (a
/// wall's centre says nothing of where it is touched). Its arrays ([`CONTACT_ARRAYS`]): the bodies, V_I, the
/// contact point, the unit normal from a to b, |F_n| = k_n V_I, the shear force on b and its
/// magnitude.
pub fn vtu_contacts(scene: &Scene, title: &str) -> String {
    let (mut points, mut conn, mut offsets, mut types) =
        (String::new(), String::new(), String::new(), String::new());
    let mut arrays: Vec<Array> = CONTACT_ARRAYS.iter().map(|&a| Array::new(a)).collect();
    for (k, c) in scene.last_contacts.iter().enumerate() {
        let (i, j) = c.pair;
        for b in [i, j] {
            let p = if scene.bodies[b].motion == Motion::Free {
                scene.bodies[b].state.pos
            } else {
                c.forces.point
            };
            let _ = write!(points, "{:e} {:e} {:e} ", p[0], p[1], p[2]);
        }
        let _ = write!(conn, "{} {} ", 2 * k, 2 * k + 1);
        let _ = write!(offsets, "{} ", 2 * k + 2);
        types.push_str("3 ");
        let f = &c.forces;
        let [a_a, a_b, a_v, a_p, a_n, a_fn, a_fs, a_fsm] = &mut arrays[..] else {
            unreachable!("CONTACT_ARRAYS has 8 entries")
        };
        a_a.int(i as i64);
        a_b.int(j as i64);
        a_v.float(f.volume);
        a_p.floats(&f.point);
        a_n.floats(&f.normal);
        a_fn.float(f.f_n);
        a_fs.floats(&f.shear);
        a_fsm.float(super::vec::norm(f.shear));
    }
    let n = scene.last_contacts.len();
    vtu(
        scene,
        &format!("polyoracle {}: contact network", title.replace("--", "- -")),
        (2 * n, n),
        &points,
        &[
            ("Int64", "connectivity", &conn),
            ("Int64", "offsets", &offsets),
            ("UInt8", "types", &types),
        ],
        "Scalars=\"normal_force\" Vectors=\"normal\"",
        &arrays,
    )
}

/// The `.vtu` snapshots of a directory and their times, for the ParaView collections.
#[derive(Clone, Debug, Default)]
pub struct Collection {
    /// File name (in the snapshot directory) -> (time, step).
    entries: BTreeMap<String, (f64, u64)>,
}

/// The time and step of a `.vtu` snapshot, from its field data (None: not one of ours).
fn time_and_step(text: &str) -> Option<(f64, u64)> {
    let field = |name: &str| -> Option<&str> {
        let at = text.find(&format!("Name=\"{name}\""))?;
        let rest = &text[at..];
        let start = rest.find('>')? + 1;
        let end = rest.find("</DataArray>")?;
        rest.get(start..end)
    };
    Some((
        field("TimeValue")?.parse().ok()?,
        field("step")?.parse().ok()?,
    ))
}

impl Collection {
    /// The body snapshots already in `dir` (`*.vtu` but `*_contacts.vtu`) whose step is at most
    /// `up_to` (a resumed run drops those of the interrupted run beyond its checkpoint: it
    /// writes them again).
    pub fn scan(dir: &Path, up_to: u64) -> std::io::Result<Collection> {
        let mut c = Collection::default();
        let entries = match std::fs::read_dir(dir) {
            Ok(e) => e,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(c),
            Err(e) => return Err(e),
        };
        for e in entries {
            let p = e?.path();
            let Some(name) = p.file_name().and_then(|n| n.to_str()).map(str::to_string) else {
                continue;
            };
            if !name.ends_with(".vtu") || name.ends_with("_contacts.vtu") || !p.is_file() {
                continue;
            }
            // The field data is in the first lines; read no more than needed.
            let text = read_head(&p, 4096)?;
            if let Some((t, step)) = time_and_step(&text) {
                if step <= up_to {
                    c.entries.insert(name, (t, step));
                }
            }
        }
        Ok(c)
    }

    /// Records the snapshot `STEM.vtu` of `scene`.
    pub fn add(&mut self, stem: &str, scene: &Scene) {
        self.entries
            .insert(format!("{stem}.vtu"), (scene.time, scene.step));
    }

    /// The two collections: (`snapshots.pvd`, `contacts.pvd`), each dataset named relative to the
    /// collection's directory (`prefix`: the snapshot directory as seen from there, e.g. `vtk/`),
    /// in the order of time.
    pub fn pvd(&self, prefix: &str) -> (String, String) {
        let mut list: Vec<(&String, &(f64, u64))> = self.entries.iter().collect();
        list.sort_by(|x, y| {
            x.1.0
                .total_cmp(&y.1.0)
                .then(x.1.1.cmp(&y.1.1))
                .then(x.0.cmp(y.0))
        });
        let doc = |contacts: bool| {
            let mut s = String::from(
                "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n",
            );
            for (name, (t, _)) in &list {
                let file = if contacts {
                    format!("{}_contacts.vtu", name.trim_end_matches(".vtu"))
                } else {
                    (*name).clone()
                };
                let _ = writeln!(
                    s,
                    "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{prefix}{file}\"/>"
                );
            }
            s.push_str("  </Collection>\n</VTKFile>\n");
            s
        };
        (doc(false), doc(true))
    }
}

/// The first `n` bytes of a file, as text (lossy).
fn read_head(p: &Path, n: usize) -> std::io::Result<String> {
    use std::io::Read;
    let mut buf = vec![0u8; n];
    let mut f = std::fs::File::open(p)?;
    let mut got = 0;
    while got < n {
        let k = f.read(&mut buf[got..])?;
        if k == 0 {
            break;
        }
        got += k;
    }
    buf.truncate(got);
    Ok(String::from_utf8_lossy(&buf).into_owned())
}

/// Writes the snapshot `dir/vtk/STEM.{vtk,vtu}` and `dir/vtk/STEM_contacts.vtu` of `scene`,
/// records it in `collection` and rewrites `dir/snapshots.pvd` and `dir/contacts.pvd`, each file
/// atomically. Returns the path of a file that could not be written, with the error.
pub fn write_snapshot(
    dir: &Path,
    stem: &str,
    scene: &Scene,
    title: &str,
    collection: &mut Collection,
) -> Result<(), (std::path::PathBuf, std::io::Error)> {
    use crate::fs::write_atomically;
    let vtk = dir.join("vtk");
    let files = [
        (vtk.join(format!("{stem}.vtk")), vtk_text(scene, title)),
        (vtk.join(format!("{stem}.vtu")), vtu_bodies(scene, title)),
        (
            vtk.join(format!("{stem}_contacts.vtu")),
            vtu_contacts(scene, title),
        ),
    ];
    for (p, text) in &files {
        write_atomically(p, text).map_err(|e| (p.clone(), e))?;
    }
    collection.add(stem, scene);
    let (bodies, contacts) = collection.pvd("vtk/");
    for (p, text) in [
        (dir.join("snapshots.pvd"), bodies),
        (dir.join("contacts.pvd"), contacts),
    ] {
        write_atomically(&p, &text).map_err(|e| (p.clone(), e))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_time_and_step_are_read_back_from_a_head() {
        let text = "<FieldData>\n<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">1.25e-3</DataArray>\n<DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">250</DataArray>";
        assert_eq!(time_and_step(text), Some((1.25e-3, 250)));
        assert_eq!(time_and_step("<VTKFile>"), None);
    }
}
