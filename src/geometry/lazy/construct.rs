//! The MPFR enclosures of a certified solid intersection's outputs (module documentation of
//! [`super`]).

use super::arith::Encl;
use super::clip::Clipped;
use super::*;

type M<T> = [T; 3];

/// Enclosures of the exact rotation `R(q) / |q|^2` at one level.
pub(super) fn rotation<T: Encl>(q: [f64; 4], l: T::Level) -> Option<[[T; 3]; 3]> {
    let [a, b, c, d] = q.map(|x| T::f64(x, l));
    let (aa, bb, cc, dd) = (a.square(), b.square(), c.square(), d.square());
    let norm = aa.add(&bb).add(&cc).add(&dd);
    let two = T::f64(2.0, l);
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
    let mut out: Vec<T> = Vec::with_capacity(9);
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

pub(super) fn m_dot<T: Encl>(a: &M<T>, b: &M<T>, l: T::Level) -> T {
    T::dot(
        &[
            (&a[0], &b[0], false),
            (&a[1], &b[1], false),
            (&a[2], &b[2], false),
        ],
        l,
    )
}

pub(super) fn m_sub<T: Encl>(a: &M<T>, b: &M<T>) -> M<T> {
    std::array::from_fn(|k| a[k].sub(&b[k]))
}

pub(super) fn m_cross<T: Encl>(a: &M<T>, b: &M<T>, l: T::Level) -> M<T> {
    let two = |i: usize, j: usize| T::dot(&[(&a[i], &b[j], false), (&a[j], &b[i], true)], l);
    [two(1, 2), two(2, 0), two(0, 1)]
}

/// One grain's exact data at one level.
pub(super) struct Grain<'a, T: Encl> {
    posed: &'a Posed<'a>,
    l: T::Level,
    r: [[T; 3]; 3],
    t: M<T>,
}

impl<'a, T: Encl> Grain<'a, T> {
    fn new(posed: &'a Posed<'a>, l: T::Level) -> Option<Grain<'a, T>> {
        Some(Grain {
            posed,
            l,
            r: rotation(posed.q, l)?,
            t: posed.t.map(|x| T::f64(x, l)),
        })
    }

    /// World vertex `i`: R x + t.
    fn vertex(&self, i: usize) -> Option<M<T>> {
        let x = T::vertex(self.posed.local, self.posed.shape, i, self.l)?;
        Some(std::array::from_fn(|k| {
            m_dot(&self.r[k], &x, self.l).add(&self.t[k])
        }))
    }

    /// World plane of face `f` as (n, h) with n . y = h: n = R n_local, h = n . t - d_local.
    fn plane(&self, f: usize) -> Option<(M<T>, T)> {
        let c = T::plane(self.posed.local, self.posed.shape, f, self.l)?;
        let nl: M<T> = [c[0].clone(), c[1].clone(), c[2].clone()];
        let n: M<T> = std::array::from_fn(|k| m_dot(&self.r[k], &nl, self.l));
        let h = m_dot(&n, &self.t, self.l).sub(&c[3]);
        Some((n, h))
    }
}

pub(super) fn m_meet<T: Encl>(pl: [&(M<T>, T); 3], l: T::Level) -> Option<M<T>> {
    let (n1, n2, n3) = (&pl[0].0, &pl[1].0, &pl[2].0);
    let (c23, c31, c12) = (m_cross(n2, n3, l), m_cross(n3, n1, l), m_cross(n1, n2, l));
    let det = m_dot(n1, &c23, l);
    let mut out: Vec<T> = Vec::with_capacity(3);
    for k in 0..3 {
        let num = T::dot(
            &[
                (&pl[0].1, &c23[k], false),
                (&pl[1].1, &c31[k], false),
                (&pl[2].1, &c12[k], false),
            ],
            l,
        );
        out.push(num.div_nonzero(&det)?);
    }
    let mut it = out.into_iter();
    Some(std::array::from_fn(|_| it.next().expect("three")))
}

/// The outputs at one level (`eig`: the MPFR precision of the normal's certificate), or `None`
/// when a rounding is not certified.
pub(super) fn construct<T: Encl>(
    a: &Posed,
    b: &Posed,
    poly: &Clipped,
    k_n: f64,
    l: T::Level,
    eig: Precision,
) -> Option<CertifiedOverlap> {
    let (ga, gb) = (Grain::<T>::new(a, l)?, Grain::<T>::new(b, l)?);
    let mut planes: HashMap<PlaneId, (M<T>, T)> = HashMap::default();
    for (id, _) in &poly.faces {
        let pl = match *id {
            PlaneId::A(f) => ga.plane(f)?,
            PlaneId::B(g) => gb.plane(g)?,
        };
        planes.insert(*id, pl);
    }
    // Vertices, relative to the first one (translation invariance of the covariance; small
    // differences for the volume).
    let mut verts: Vec<M<T>> = Vec::with_capacity(poly.verts.len());
    for (def, _) in &poly.verts {
        verts.push(match def {
            Def::A(i) => ga.vertex(*i)?,
            Def::B(i) => gb.vertex(*i)?,
            Def::Meet(ids) => m_meet(ids.map(|i| &planes[&i]), l)?,
        });
    }
    let o = verts[poly.faces[0].1[0]].clone();
    let rel: Vec<M<T>> = verts.iter().map(|v| m_sub(v, &o)).collect();
    let origin = poly.faces[0].1[0];
    // Volume and first moment: fans of tetrahedra from the origin vertex.
    let mut six_v = T::f64(0.0, l);
    let mut tets: Vec<(T, M<T>)> = Vec::new();
    for (_, f) in &poly.faces {
        if f.contains(&origin) {
            continue;
        }
        for k in 1..f.len() - 1 {
            let (x, y, z) = (&rel[f[0]], &rel[f[k]], &rel[f[k + 1]]);
            let d = m_dot(x, &m_cross(y, z, l), l);
            six_v = six_v.add(&d);
            let sum: M<T> = std::array::from_fn(|c| x[c].add(&y[c]).add(&z[c]));
            tets.push((d, sum));
        }
    }
    let moment: M<T> = std::array::from_fn(|c| {
        let terms: Vec<(&T, &T, bool)> = tets.iter().map(|(d, sum)| (d, &sum[c], false)).collect();
        T::dot(&terms, l)
    });
    let six = T::f64(6.0, l);
    let volume = six_v.div_positive(&six)?;
    let volume_f64 = volume.round_f64()?;
    let f_n = volume.mul(&T::f64(k_n, l)).round_f64()?;
    let four = T::f64(4.0, l);
    let mut point = [0.0; 3];
    for c in 0..3 {
        let offset = moment[c].div_positive(&six_v.mul(&four))?;
        point[c] = offset.add(&o[c]).round_f64()?;
    }
    // Shell curve: edges between a face of A and a face of B.
    let mut owner: HashMap<(usize, usize), PlaneId> = HashMap::default();
    for (id, f) in &poly.faces {
        for k in 0..f.len() {
            owner.insert((f[k], f[(k + 1) % f.len()]), *id);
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
    let cov = covariance(&rel, &segments, l)?.map(|row| row.map(|x| x.interval(eig)));
    let n = match curve_plane(a, b, poly, &segments) {
        // A planar curve: the plane's normal is the eigenvector of the eigenvalue 0.
        Some(id) => {
            certify_simple(&cov, eig, Approximation::Refined)?;
            let (n, _) = match id {
                PlaneId::A(f) => ga.plane(f)?,
                PlaneId::B(g) => gb.plane(g)?,
            };
            rounded_unit(&n.map(|x| x.interval(eig)))?
        }
        None => rounded_eigenvector(&cov, eig, Approximation::Refined)?.0,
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
pub(super) fn covariance<T: Encl>(
    v: &[M<T>],
    segments: &[(usize, usize)],
    l: T::Level,
) -> Option<[[T; 3]; 3]> {
    // With s = a + b: (a a^T + b b^T)/3 + (a b^T + b a^T)/6 = (s s^T + a a^T + b b^T)/6, and
    // m = s/2.
    let zero = T::f64(0.0, l);
    let mut sum_l = zero.clone();
    let mut per: Vec<(T, M<T>, [[T; 3]; 3])> = Vec::with_capacity(segments.len());
    for &(i, j) in segments {
        let (a, b) = (&v[i], &v[j]);
        let d = m_sub(b, a);
        let len = m_dot(&d, &d, l).sqrt()?;
        sum_l = sum_l.add(&len);
        let s: M<T> = std::array::from_fn(|k| a[k].add(&b[k]));
        let q: [[T; 3]; 3] = std::array::from_fn(|r| {
            std::array::from_fn(|c| {
                if c < r {
                    zero.clone()
                } else {
                    T::dot(
                        &[
                            (&s[r], &s[c], false),
                            (&a[r], &a[c], false),
                            (&b[r], &b[c], false),
                        ],
                        l,
                    )
                }
            })
        });
        per.push((len, s, q));
    }
    let sum_ls: M<T> = std::array::from_fn(|r| {
        let terms: Vec<(&T, &T, bool)> =
            per.iter().map(|(len, s, _)| (len, &s[r], false)).collect();
        T::dot(&terms, l)
    });
    let (four, six) = (T::f64(4.0, l), T::f64(6.0, l));
    let four_l = sum_l.mul(&four);
    let mut out: [[T; 3]; 3] = std::array::from_fn(|_| std::array::from_fn(|_| zero.clone()));
    for r in 0..3 {
        for c in r..3 {
            let terms: Vec<(&T, &T, bool)> = per
                .iter()
                .map(|(len, _, q)| (len, &q[r][c], false))
                .collect();
            let lq = T::dot(&terms, l).div_positive(&six)?;
            let cc = sum_ls[r].mul(&sum_ls[c]).div_positive(&four_l)?;
            out[r][c] = lq.sub(&cc);
            out[c][r] = out[r][c].clone();
        }
    }
    Some(out)
}
