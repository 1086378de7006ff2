//! The overlap of two grains: the intersection polyhedron with the origin of each face, the
//! shell curve (its edges between a face of A and a face of B), the exact volume and contact
//! point.

use super::curve::{ShellNormal, shell_normal};
use super::{ContactError, FaceOrigin, Overlap};
use crate::exact::{Plane, Precision};
use crate::geometry::polyhedron::ConvexPolyhedron;
use std::collections::{BTreeMap, HashSet};

/// The quantities of the overlap of `a` and `b`, whose intersection `p` is solid.
pub(super) fn overlap_quantities(
    a: &ConvexPolyhedron,
    b: &ConvexPolyhedron,
    p: ConvexPolyhedron,
    prec: Precision,
) -> Result<Overlap, ContactError> {
    let pa: HashSet<&Plane> = a.planes().collect();
    let pb: HashSet<&Plane> = b.planes().collect();
    let origins: Vec<FaceOrigin> = p
        .faces()
        .iter()
        .map(|f| match (pa.contains(&f.plane), pb.contains(&f.plane)) {
            (true, true) => Ok(FaceOrigin::AB),
            (true, false) => Ok(FaceOrigin::A),
            (false, true) => Ok(FaceOrigin::B),
            (false, false) => Err(ContactError::Internal(
                "a face of A ∩ B on no face plane of A or B".into(),
            )),
        })
        .collect::<Result<_, _>>()?;
    // Edge -> its two faces.
    let mut edge_faces: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (fi, f) in p.faces().iter().enumerate() {
        let c = &f.corners;
        for k in 0..c.len() {
            let (x, y) = (c[k], c[(k + 1) % c.len()]);
            edge_faces.entry((x.min(y), x.max(y))).or_default().push(fi);
        }
    }
    let shell_curve: Vec<(usize, usize)> = edge_faces
        .iter()
        .filter(|(_, fs)| {
            let (f, g) = (origins[fs[0]], origins[fs[1]]);
            (f.has_a() && g.has_b()) || (f.has_b() && g.has_a())
        })
        .map(|(e, _)| *e)
        .collect();
    let (volume, contact_point) = p.volume_centroid();
    let ShellNormal {
        length_squared,
        covariance,
        normal,
        normal_f64,
        status: normal_status,
    } = shell_normal(a, b, &p, &shell_curve, prec);
    Ok(Overlap {
        intersection: p,
        origins,
        volume,
        contact_point,
        shell_curve,
        length_squared,
        covariance,
        normal,
        normal_f64,
        normal_status,
    })
}
