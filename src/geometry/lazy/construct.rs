//! The MPFR enclosures of a certified solid intersection's outputs (module documentation of
//! [`super`]).

use super::clip::Clipped;
use super::*;
/// MPFR enclosures of the exact rotation `R(q) / |q|^2` at precision `p`.
pub(super) fn rotation_mpfr(q: [f64; 4], p: Precision) -> Option<[[Interval; 3]; 3]> {
    let [a, b, c, d] = q.map(|x| Interval::from_f64(x, p));
    let (aa, bb, cc, dd) = (a.square(), b.square(), c.square(), d.square());
    let norm = aa.add(&bb).add(&cc).add(&dd);
    let two = Interval::from_f64(2.0, p);
    let m = [
        [
            aa.add(&bb).sub(&cc).sub(&dd),
            two.mul(&b.mul(&c).sub(&a.mul(&d))),
            two.mul(&b.mul(&d).add(&a.mul(&c))),
        ],
        [
            two.mul(&b.mul(&c).add(&a.mul(&d))),
            aa.sub(&bb).add(&cc).sub(&dd),
            two.mul(&c.mul(&d).sub(&a.mul(&b))),
        ],
        [
            two.mul(&b.mul(&d).sub(&a.mul(&c))),
            two.mul(&c.mul(&d).add(&a.mul(&b))),
            aa.sub(&bb).sub(&cc).add(&dd),
        ],
    ];
    let mut out: Vec<Interval> = Vec::with_capacity(9);
    for row in &m {
        for x in row {
            out.push(x.div_positive(&norm)?);
        }
    }
    let mut it = out.into_iter();
    Some(std::array::from_fn(|_| {
        std::array::from_fn(|_| it.next().expect("nine entries"))
    }))
}

pub(super) fn prec_of(x: &Interval) -> Precision {
    Precision(x.lo.prec())
}

pub(super) fn m_dot(a: &M3, b: &M3) -> Interval {
    Interval::dot(
        &[
            (&a[0], &b[0], false),
            (&a[1], &b[1], false),
            (&a[2], &b[2], false),
        ],
        prec_of(&a[0]),
    )
}

pub(super) fn m_sub(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|k| a[k].sub(&b[k]))
}

pub(super) fn m_cross(a: &M3, b: &M3) -> M3 {
    let p = prec_of(&a[0]);
    let two = |i: usize, j: usize| Interval::dot(&[(&a[i], &b[j], false), (&a[j], &b[i], true)], p);
    [two(1, 2), two(2, 0), two(0, 1)]
}

/// One grain's exact data in MPFR at one precision.
pub(super) struct Mpfr<'a> {
    posed: &'a Posed<'a>,
    p: Precision,
    r: [[Interval; 3]; 3],
    t: M3,
}

impl<'a> Mpfr<'a> {
    fn new(posed: &'a Posed<'a>, p: Precision) -> Option<Mpfr<'a>> {
        Some(Mpfr {
            posed,
            p,
            r: rotation_mpfr(posed.q, p)?,
            t: posed.t.map(|x| Interval::from_f64(x, p)),
        })
    }

    /// Whether the shape's cached first-level enclosures serve this precision.
    fn cached(&self) -> bool {
        self.p.bits() == LEVELS[0]
    }

    /// World vertex `i`: R x + t.
    fn vertex(&self, i: usize) -> M3 {
        let x: M3 = if self.cached() {
            self.posed.local.mpfr_vertices[i].clone()
        } else {
            let h = self.posed.shape.vertices()[i].homogeneous();
            std::array::from_fn(|k| Interval::from_ratio(&h[k], &h[3], self.p))
        };
        std::array::from_fn(|k| m_dot(&self.r[k], &x).add(&self.t[k]))
    }

    /// World plane of face `f` as (n, h) with n . y = h: n = R n_local, h = n . t - d_local.
    fn plane(&self, f: usize) -> (M3, Interval) {
        let c: [Interval; 4] = if self.cached() {
            self.posed.local.mpfr_planes[f].clone()
        } else {
            let c = self.posed.shape.faces()[f].plane.coefficients();
            std::array::from_fn(|k| Interval::from_integer(&c[k], self.p))
        };
        let nl: M3 = [c[0].clone(), c[1].clone(), c[2].clone()];
        let n: M3 = std::array::from_fn(|k| m_dot(&self.r[k], &nl));
        let h = m_dot(&n, &self.t).sub(&c[3]);
        (n, h)
    }
}

pub(super) fn m_meet(pl: [&(M3, Interval); 3]) -> Option<M3> {
    let (n1, n2, n3) = (&pl[0].0, &pl[1].0, &pl[2].0);
    let (c23, c31, c12) = (m_cross(n2, n3), m_cross(n3, n1), m_cross(n1, n2));
    let det = m_dot(n1, &c23);
    let mut out: Vec<Interval> = Vec::with_capacity(3);
    for k in 0..3 {
        let num = Interval::dot(
            &[
                (&pl[0].1, &c23[k], false),
                (&pl[1].1, &c31[k], false),
                (&pl[2].1, &c12[k], false),
            ],
            prec_of(&det),
        );
        out.push(num.div_nonzero(&det)?);
    }
    let mut it = out.into_iter();
    Some(std::array::from_fn(|_| it.next().expect("three")))
}

pub(super) fn zero(p: Precision) -> Interval {
    Interval::point(&Float::with_val(p.bits(), 0))
}

/// The outputs at one precision, or `None` when a rounding is not certified.
pub(super) fn construct(
    a: &Posed,
    b: &Posed,
    poly: &Clipped,
    k_n: f64,
    p: Precision,
) -> Option<CertifiedOverlap> {
    let (ma, mb) = (Mpfr::new(a, p)?, Mpfr::new(b, p)?);
    let mut planes: HashMap<PlaneId, (M3, Interval)> = HashMap::default();
    for (id, _) in &poly.faces {
        let pl = match *id {
            PlaneId::A(f) => ma.plane(f),
            PlaneId::B(g) => mb.plane(g),
        };
        planes.insert(*id, pl);
    }
    // Vertices, relative to the first one (translation invariance of the covariance; small
    // differences for the volume).
    let mut verts: Vec<M3> = Vec::with_capacity(poly.verts.len());
    for (def, _) in &poly.verts {
        verts.push(match def {
            Def::A(i) => ma.vertex(*i),
            Def::B(i) => mb.vertex(*i),
            Def::Meet(ids) => m_meet(ids.map(|i| &planes[&i]))?,
        });
    }
    let o = verts[poly.faces[0].1[0]].clone();
    let rel: Vec<M3> = verts.iter().map(|v| m_sub(v, &o)).collect();
    let origin = poly.faces[0].1[0];
    // Volume and first moment: fans of tetrahedra from the origin vertex.
    let mut six_v = zero(p);
    let mut tets: Vec<(Interval, M3)> = Vec::new();
    for (_, l) in &poly.faces {
        if l.contains(&origin) {
            continue;
        }
        for k in 1..l.len() - 1 {
            let (x, y, z) = (&rel[l[0]], &rel[l[k]], &rel[l[k + 1]]);
            let d = m_dot(x, &m_cross(y, z));
            six_v = six_v.add(&d);
            let sum: M3 = std::array::from_fn(|c| x[c].add(&y[c]).add(&z[c]));
            tets.push((d, sum));
        }
    }
    let moment: M3 = std::array::from_fn(|c| {
        let terms: Vec<(&Interval, &Interval, bool)> =
            tets.iter().map(|(d, sum)| (d, &sum[c], false)).collect();
        Interval::dot(&terms, p)
    });
    let six = Interval::from_f64(6.0, p);
    let volume = six_v.div_positive(&six)?;
    let volume_f64 = volume.round_f64()?;
    let f_n = volume.mul(&Interval::from_f64(k_n, p)).round_f64()?;
    let four = Interval::from_f64(4.0, p);
    let mut point = [0.0; 3];
    for c in 0..3 {
        let offset = moment[c].div_positive(&six_v.mul(&four))?;
        point[c] = offset.add(&o[c]).round_f64()?;
    }
    // Shell curve: edges between a face of A and a face of B.
    let mut owner: HashMap<(usize, usize), PlaneId> = HashMap::default();
    for (id, l) in &poly.faces {
        for k in 0..l.len() {
            owner.insert((l[k], l[(k + 1) % l.len()]), *id);
        }
    }
    let mut segments: Vec<(usize, usize)> = Vec::new();
    for ((u, w), id) in &owner {
        if u < w {
            let other = owner.get(&(*w, *u))?;
            if matches!(
                (id, other),
                (PlaneId::A(_), PlaneId::B(_)) | (PlaneId::B(_), PlaneId::A(_))
            ) {
                segments.push((*u, *w));
            }
        }
    }
    if segments.is_empty() {
        return None;
    }
    segments.sort_unstable();
    let cov = covariance(&rel, &segments, p)?;
    let n = match curve_plane(a, b, poly, &segments) {
        // A planar curve: the plane's normal is the eigenvector of the eigenvalue 0.
        Some(id) => {
            certify_simple(&cov, p, Approximation::Refined)?;
            let (n, _) = match id {
                PlaneId::A(f) => ma.plane(f),
                PlaneId::B(g) => mb.plane(g),
            };
            rounded_unit(&n)?
        }
        None => rounded_eigenvector(&cov, p, Approximation::Refined)?.0,
    };
    let ca = world_centroid(a);
    let cb = world_centroid(b);
    let towards_b = sub(&cb, &ca);
    let normal = orient_rounded(n, |n| {
        let s = dot(&n.map(F64Interval::point), &towards_b);
        if s.is_positive() {
            Some(Ordering::Greater)
        } else if s.is_negative() {
            Some(Ordering::Less)
        } else {
            None
        }
    })?;
    Some(CertifiedOverlap {
        volume: volume_f64,
        f_n,
        point,
        normal,
    })
}

/// A face plane containing every vertex of the curve (from the vertices' definitions), if any.
pub(super) fn curve_plane(
    a: &Posed,
    b: &Posed,
    poly: &Clipped,
    segments: &[(usize, usize)],
) -> Option<PlaneId> {
    let planes_of = |v: usize| -> Vec<PlaneId> {
        // The faces of a grain's vertex i, as plane ids.
        let faces_of = |p: &Posed, i: usize, id: fn(usize) -> PlaneId| -> Vec<PlaneId> {
            let faces = p.shape.faces().iter().enumerate();
            faces
                .filter(|(_, f)| f.corners.contains(&i))
                .map(|(f, _)| id(f))
                .collect()
        };
        match poly.verts[v].0 {
            Def::Meet(ids) => ids.to_vec(),
            Def::A(i) => faces_of(a, i, PlaneId::A),
            Def::B(i) => faces_of(b, i, PlaneId::B),
        }
    };
    let mut common = planes_of(segments[0].0);
    for &(u, w) in segments {
        for v in [u, w] {
            let p = planes_of(v);
            common.retain(|x| p.contains(x));
        }
        if common.is_empty() {
            return None;
        }
    }
    common.first().copied()
}

pub(super) fn world_centroid(p: &Posed) -> V {
    let r = &p.world.rotation;
    let c = &p.local.centroid;
    std::array::from_fn(|i| dot(&r[i], c).add(F64Interval::point(p.t[i])))
}

/// The enclosure of the length-weighted covariance of the segments (the exact path's formula,
/// [`super::contact`]): sum L [(a a^T + b b^T)/3 + (a b^T + b a^T)/6] - (sum L) m m^T.
pub(super) fn covariance(
    v: &[M3],
    segments: &[(usize, usize)],
    p: Precision,
) -> Option<[[Interval; 3]; 3]> {
    // With s = a + b: (a a^T + b b^T)/3 + (a b^T + b a^T)/6 = (s s^T + a a^T + b b^T)/6, and
    // m = s/2.
    let mut sum_l = zero(p);
    let mut per: Vec<(Interval, M3, [[Interval; 3]; 3])> = Vec::with_capacity(segments.len());
    for &(i, j) in segments {
        let (a, b) = (&v[i], &v[j]);
        let d = m_sub(b, a);
        let l = m_dot(&d, &d).sqrt();
        sum_l = sum_l.add(&l);
        let s: M3 = std::array::from_fn(|k| a[k].add(&b[k]));
        let q: [[Interval; 3]; 3] = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                if c < r {
                    zero(p)
                } else {
                    Interval::dot(
                        &[
                            (&s[r], &s[c], false),
                            (&a[r], &a[c], false),
                            (&b[r], &b[c], false),
                        ],
                        p,
                    )
                }
            })
        });
        per.push((l, s, q));
    }
    let sum_ls: M3 = std::array::from_fn(|r| {
        let terms: Vec<(&Interval, &Interval, bool)> =
            per.iter().map(|(l, s, _)| (l, &s[r], false)).collect();
        Interval::dot(&terms, p)
    });
    let (four, six) = (Interval::from_f64(4.0, p), Interval::from_f64(6.0, p));
    let four_l = sum_l.mul(&four);
    let mut out: [[Interval; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| zero(p)));
    for r in 0..3 {
        for c in r..3 {
            let terms: Vec<(&Interval, &Interval, bool)> =
                per.iter().map(|(l, _, q)| (l, &q[r][c], false)).collect();
            let lq = Interval::dot(&terms, p).div_positive(&six)?;
            let cc = sum_ls[r].mul(&sum_ls[c]).div_positive(&four_l)?;
            out[r][c] = lq.sub(&cc);
            out[c][r] = out[r][c].clone();
        }
    }
    Some(out)
}
