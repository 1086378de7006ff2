//! The f64 filter's clip of A by B's face planes, vertices kept implicit (module documentation
//! of [`super`]).

use super::*;
/// Cramer's rule on three plane enclosures; `None` when the determinant's sign is uncertain.
pub(super) fn f_meet(p: [&FPlane; 3]) -> Option<V> {
    let (n1, n2, n3) = (&p[0].n, &p[1].n, &p[2].n);
    let (c23, c31, c12) = (cross(n2, n3), cross(n3, n1), cross(n1, n2));
    let det = dot(n1, &c23);
    let neg = |x: F64Interval| F64Interval {
        lo: -x.hi,
        hi: -x.lo,
    };
    let (sign, det) = if det.is_positive() {
        (false, det)
    } else if det.is_negative() {
        (true, neg(det))
    } else {
        return None;
    };
    let mut out = [F64Interval::point(0.0); 3];
    for k in 0..3 {
        let num = p[0]
            .h
            .mul(c23[k])
            .add(p[1].h.mul(c31[k]))
            .add(p[2].h.mul(c12[k]));
        let num = if sign { neg(num) } else { num };
        out[k] = num.div_positive(det)?;
    }
    Some(out)
}

/// The clipped polyhedron: vertices by definition with f64 enclosures, faces as (plane, loop).
pub(super) struct Clipped {
    pub(super) verts: Vec<(Def, V)>,
    pub(super) faces: Vec<(PlaneId, Vec<usize>)>,
}

pub(super) enum Clip {
    Empty,
    Solid(Clipped),
    Uncertain,
}

/// The world planes of A and B, by id.
pub(super) struct Planes<'a> {
    a: &'a [FPlane],
    b: &'a [FPlane],
    /// B's face corners (local vertex indices) and world vertex enclosures.
    b_corners: Vec<&'a [usize]>,
    b_vertices: &'a [V],
}

impl Planes<'_> {
    fn get(&self, id: PlaneId) -> &FPlane {
        match id {
            PlaneId::A(f) => &self.a[f],
            PlaneId::B(g) => &self.b[g],
        }
    }

    /// The vertex of B that three distinct face planes of B share, if they are B's and do
    /// (then it is their meet, exactly).
    fn common_b_vertex(&self, ids: [PlaneId; 3]) -> Option<usize> {
        let [PlaneId::B(f), PlaneId::B(g), PlaneId::B(h)] = ids else {
            return None;
        };
        if f == g || g == h || f == h {
            return None;
        }
        self.b_corners[f]
            .iter()
            .copied()
            .find(|v| self.b_corners[g].contains(v) && self.b_corners[h].contains(v))
    }
}

pub(super) fn clip_all(a: &Posed, b: &Posed) -> Clip {
    let planes = Planes {
        a: a.world.planes(a.local),
        b: b.world.planes(b.local),
        b_corners: b
            .shape
            .faces()
            .iter()
            .map(|f| f.corners.as_slice())
            .collect(),
        b_vertices: &b.world.vertices,
    };
    let mut poly = Clipped {
        verts: (0..a.world.vertices.len())
            .map(|i| (Def::A(i), a.world.vertices[i]))
            .collect(),
        faces: a
            .shape
            .faces()
            .iter()
            .enumerate()
            .map(|(f, face)| (PlaneId::A(f), face.corners.clone()))
            .collect(),
    };
    // A's box (it contains A, so every clipped polyhedron): a plane whose value is certainly
    // negative over the whole box keeps everything (no vertex test needed).
    let bx = &a.world.aabb;
    let half = F64Interval::point(0.5);
    let centre: V = std::array::from_fn(|k| {
        F64Interval::point(bx.min[k])
            .add(F64Interval::point(bx.max[k]))
            .mul(half)
    });
    let extent: V = std::array::from_fn(|k| {
        F64Interval::point(bx.max[k])
            .sub(F64Interval::point(bx.min[k]))
            .mul(half)
    });
    let finite_box = bx.min.iter().chain(&bx.max).all(|x| x.is_finite());
    for g in 0..planes.b.len() {
        let id = PlaneId::B(g);
        if finite_box {
            let pl = planes.get(id);
            // max over the box of n . (y - c) <= n . (centre - c) + sum |n_k| extent_k.
            let mut support = dot(&pl.n, &sub(&centre, &pl.c));
            for (n, e) in pl.n.iter().zip(&extent) {
                let abs = n.lo.abs().max(n.hi.abs());
                support = support.add(F64Interval::point(abs).mul(*e));
            }
            if support.is_negative() {
                continue;
            }
        }
        match clip_one(&poly, id, &planes) {
            Step::Inside => {}
            Step::Cut(p) => poly = p,
            Step::Outside => return Clip::Empty,
            Step::Uncertain => return Clip::Uncertain,
        }
    }
    Clip::Solid(poly)
}

pub(super) enum Step {
    Inside,
    Outside,
    Cut(Clipped),
    Uncertain,
}

pub(super) fn clip_one(poly: &Clipped, id: PlaneId, planes: &Planes) -> Step {
    let pl = planes.get(id);
    let mut sides = vec![0i8; poly.verts.len()];
    let mut used = vec![false; poly.verts.len()];
    for (_, l) in &poly.faces {
        for &v in l {
            used[v] = true;
        }
    }
    let (mut any_in, mut any_out, mut any_on) = (false, false, false);
    for (v, s) in sides.iter_mut().enumerate() {
        if !used[v] {
            continue;
        }
        *s = match (poly.verts[v].0, id) {
            // A vertex of B against a face plane of B: exactly on it when a corner of the face,
            // else strictly inside (B is convex and its faces maximal).
            (Def::B(bv), PlaneId::B(g)) => {
                if planes.b_corners[g].contains(&bv) {
                    0
                } else {
                    -1
                }
            }
            _ => match side(pl, &poly.verts[v].1) {
                0 => return Step::Uncertain,
                x => x,
            },
        };
        match *s {
            1 => any_out = true,
            -1 => any_in = true,
            _ => any_on = true,
        }
    }
    if !any_out {
        return Step::Inside;
    }
    if !any_in {
        // Strictly outside: empty; touching the plane: the exact path tells flat from empty.
        return if any_on {
            Step::Uncertain
        } else {
            Step::Outside
        };
    }
    // Directed edge -> the face that has it.
    let mut owner: HashMap<(usize, usize), usize> = HashMap::default();
    for (fi, (_, l)) in poly.faces.iter().enumerate() {
        for k in 0..l.len() {
            owner.insert((l[k], l[(k + 1) % l.len()]), fi);
        }
    }
    let mut verts: Vec<(Def, V)> = Vec::new();
    let mut on_plane: Vec<bool> = Vec::new();
    let mut renum: HashMap<usize, usize> = HashMap::default();
    let mut crossing: HashMap<(usize, usize), usize> = HashMap::default();
    let mut faces = Vec::new();
    for (fid, l) in &poly.faces {
        // A face without a vertex strictly inside keeps at most an edge on the plane: dropped.
        if !l.iter().any(|&v| sides[v] < 0) {
            continue;
        }
        let mut nl = Vec::new();
        for k in 0..l.len() {
            let (u, w) = (l[k], l[(k + 1) % l.len()]);
            if sides[u] <= 0 {
                let nu = *renum.entry(u).or_insert_with(|| {
                    verts.push(poly.verts[u]);
                    on_plane.push(sides[u] == 0);
                    verts.len() - 1
                });
                nl.push(nu);
            }
            if sides[u] * sides[w] < 0 {
                let key = (u.min(w), u.max(w));
                let x = match crossing.get(&key) {
                    Some(&x) => x,
                    None => {
                        let Some(&other) = owner.get(&(w, u)) else {
                            return Step::Uncertain;
                        };
                        let ids = [*fid, poly.faces[other].0, id];
                        let def = match planes.common_b_vertex(ids) {
                            Some(bv) => Def::B(bv),
                            None => Def::Meet(ids),
                        };
                        let y = match def {
                            Def::B(bv) => planes.b_vertices[bv],
                            _ => match f_meet(ids.map(|i| planes.get(i))) {
                                Some(y) => y,
                                None => return Step::Uncertain,
                            },
                        };
                        verts.push((def, y));
                        on_plane.push(true);
                        crossing.insert(key, verts.len() - 1);
                        verts.len() - 1
                    }
                };
                nl.push(x);
            }
        }
        faces.push((*fid, nl));
    }
    // The cap: every edge of a kept face with both ends on the plane bounds the cap, which runs
    // it the other way (a chord of a cut face, or an edge whose other face was dropped).
    let mut next: HashMap<usize, usize> = HashMap::default();
    for (_, nl) in &faces {
        for k in 0..nl.len() {
            let (x, y) = (nl[k], nl[(k + 1) % nl.len()]);
            if on_plane[x] && on_plane[y] && next.insert(y, x).is_some() {
                return Step::Uncertain;
            }
        }
    }
    let Some((&start, _)) = next.iter().min_by_key(|(k, _)| **k) else {
        return Step::Uncertain;
    };
    let mut cap = vec![start];
    let mut at = start;
    loop {
        let Some(&n) = next.get(&at) else {
            return Step::Uncertain;
        };
        if n == start {
            break;
        }
        if cap.len() > next.len() {
            return Step::Uncertain;
        }
        cap.push(n);
        at = n;
    }
    if cap.len() != next.len() || cap.len() < 3 {
        return Step::Uncertain;
    }
    faces.push((id, cap));
    Step::Cut(Clipped { verts, faces })
}
