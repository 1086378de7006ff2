//! The benchmark baseline only: the same contact as [`super::lazy`] in plain f64, with no
//! certificate (non-robust signs, rounded constructions, LAPACK-style eigenvectors). It is the
//! physical limit of a floating-point implementation of this contact and nothing in polyoracle's
//! outputs uses it.

use super::polyhedron::ConvexPolyhedron;
use nalgebra::{Matrix3, SymmetricEigen};

type P = [f64; 3];

fn dot(a: &P, b: &P) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn sub(a: &P, b: &P) -> P {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: &P, b: &P) -> P {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// A shape in plain f64: vertices, faces as (unit outward normal, offset, loop).
#[derive(Clone, Debug)]
pub struct PlainShape {
    vertices: Vec<P>,
    faces: Vec<(P, f64, Vec<usize>)>,
}

impl PlainShape {
    /// The shape rounded to f64.
    pub fn of(p: &ConvexPolyhedron) -> PlainShape {
        let vertices: Vec<P> = p.vertices().iter().map(|v| v.to_f64()).collect();
        let faces = p
            .faces()
            .iter()
            .map(|f| {
                let c = &f.corners;
                let (a, b, d) = (&vertices[c[0]], &vertices[c[1]], &vertices[c[2]]);
                let n = cross(&sub(b, a), &sub(d, a));
                let l = dot(&n, &n).sqrt();
                let n = n.map(|x| x / l);
                (n, dot(&n, a), c.clone())
            })
            .collect();
        PlainShape { vertices, faces }
    }
}

impl PlainShape {
    /// The shape moved by the rotation matrix `r` and the translation `t`.
    pub fn posed(&self, r: &[[f64; 3]; 3], t: [f64; 3]) -> PlainShape {
        let rot = |v: &P| -> P { std::array::from_fn(|i| dot(&r[i], v)) };
        PlainShape {
            vertices: self
                .vertices
                .iter()
                .map(|v| {
                    let u = rot(v);
                    std::array::from_fn(|k| u[k] + t[k])
                })
                .collect(),
            faces: self
                .faces
                .iter()
                .map(|(n, h, l)| {
                    let m = rot(n);
                    (m, h + dot(&m, &t), l.clone())
                })
                .collect(),
        }
    }
}

/// V_I, the centroid and the normal of A ∩ B in plain f64 (`None`: empty, or no shell curve).
pub fn plain_contact(a: &PlainShape, b: &PlainShape) -> Option<(f64, P, P)> {
    // Faces tagged by origin: true for B.
    let mut verts = a.vertices.clone();
    let mut faces: Vec<(bool, Vec<usize>)> = a.faces.iter().map(|f| (false, f.2.clone())).collect();
    for (n, h, _) in &b.faces {
        let s: Vec<f64> = verts.iter().map(|v| dot(n, v) - h).collect();
        let mut used = vec![false; verts.len()];
        for (_, l) in &faces {
            for &v in l {
                used[v] = true;
            }
        }
        let out = (0..verts.len()).filter(|&v| used[v] && s[v] > 0.0).count();
        let inside = (0..verts.len()).filter(|&v| used[v] && s[v] <= 0.0).count();
        if out == 0 {
            continue;
        }
        if inside == 0 {
            return None;
        }
        let mut crossing = std::collections::HashMap::new();
        let mut next = std::collections::HashMap::new();
        let mut new_faces = Vec::new();
        for (tag, l) in &faces {
            let mut nl = Vec::new();
            let (mut entry, mut exit) = (None, None);
            for k in 0..l.len() {
                let (u, w) = (l[k], l[(k + 1) % l.len()]);
                let (iu, iw) = (s[u] <= 0.0, s[w] <= 0.0);
                if iu {
                    nl.push(u);
                }
                if iu != iw {
                    let x = *crossing.entry((u.min(w), u.max(w))).or_insert_with(|| {
                        let t = s[u] / (s[u] - s[w]);
                        let d = sub(&verts[w], &verts[u]);
                        verts.push(std::array::from_fn(|c| verts[u][c] + t * d[c]));
                        verts.len() - 1
                    });
                    nl.push(x);
                    if iu {
                        exit = Some(x);
                    } else {
                        entry = Some(x);
                    }
                }
            }
            if let (Some(en), Some(ex)) = (entry, exit) {
                next.insert(en, ex);
            }
            if nl.len() >= 3 {
                new_faces.push((*tag, nl));
            }
        }
        let start = *next.keys().min()?;
        let mut cap = vec![start];
        let mut at = start;
        while let Some(&n) = next.get(&at) {
            if n == start || cap.len() > next.len() {
                break;
            }
            cap.push(n);
            at = n;
        }
        new_faces.push((true, cap));
        faces = new_faces;
    }
    let o = verts[faces[0].1[0]];
    let mut six_v = 0.0;
    let mut m = [0.0; 3];
    let mut owner = std::collections::HashMap::new();
    for (tag, l) in &faces {
        for k in 0..l.len() {
            owner.insert((l[k], l[(k + 1) % l.len()]), *tag);
        }
        for k in 1..l.len() - 1 {
            let (x, y, z) = (
                sub(&verts[l[0]], &o),
                sub(&verts[l[k]], &o),
                sub(&verts[l[k + 1]], &o),
            );
            let d = dot(&x, &cross(&y, &z));
            six_v += d;
            for c in 0..3 {
                m[c] += d * (x[c] + y[c] + z[c]);
            }
        }
    }
    let point = std::array::from_fn(|c| o[c] + m[c] / (4.0 * six_v));
    let mut sum_l = 0.0;
    let mut lm = [0.0; 3];
    let mut lq = Matrix3::<f64>::zeros();
    for ((u, w), tag) in &owner {
        if u < w && owner.get(&(*w, *u)).is_some_and(|t| t != tag) {
            let (p, q) = (sub(&verts[*u], &o), sub(&verts[*w], &o));
            let l = dot(&sub(&q, &p), &sub(&q, &p)).sqrt();
            sum_l += l;
            for r in 0..3 {
                lm[r] += l * (p[r] + q[r]) / 2.0;
                for c in 0..3 {
                    lq[(r, c)] +=
                        l * (2.0 * (p[r] * p[c] + q[r] * q[c]) + p[r] * q[c] + q[r] * p[c]) / 6.0;
                }
            }
        }
    }
    if sum_l == 0.0 {
        return None;
    }
    let cov = Matrix3::from_fn(|r, c| lq[(r, c)] - lm[r] * lm[c] / sum_l);
    let e = SymmetricEigen::new(cov);
    let k = e.eigenvalues.imin();
    let n = e.eigenvectors.column(k);
    Some((six_v / 6.0, point, [n[0], n[1], n[2]]))
}
