//! The contact's bookkeeping from step to step: a separating candidate kept as the next step's
//! search hint lives in the grains' *local* vertex and face indices, since the world indices of a
//! posed grain follow its canonical (lexicographic) ordering, which changes as the grain moves.
//! [`IndexMaps`] holds both directions of a posed grain's maps; [`Candidate::mapped`] carries a
//! candidate through them.

use super::Candidate;

/// The maps between a grain's local and world (posed, canonical) vertex and face indices.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IndexMaps {
    /// Local vertex index to world vertex index.
    pub vertex_to_world: Vec<usize>,
    /// Local face index to world face index.
    pub face_to_world: Vec<usize>,
    /// World vertex index to local vertex index.
    pub vertex_to_local: Vec<usize>,
    /// World face index to local face index.
    pub face_to_local: Vec<usize>,
}

/// Which way a candidate is carried.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Towards {
    /// From local to world indices (a kept hint, for this step's search).
    World,
    /// From world to local indices (this step's separating candidate, to keep).
    Local,
}

impl IndexMaps {
    /// The maps of a pose from its local-to-world vertex and face maps (permutations).
    pub fn new(vertex_to_world: Vec<usize>, face_to_world: Vec<usize>) -> IndexMaps {
        let (vertex_to_local, face_to_local) = (inverse(&vertex_to_world), inverse(&face_to_world));
        IndexMaps {
            vertex_to_world,
            face_to_world,
            vertex_to_local,
            face_to_local,
        }
    }

    fn maps(&self, towards: Towards) -> (&[usize], &[usize]) {
        match towards {
            Towards::World => (&self.vertex_to_world, &self.face_to_world),
            Towards::Local => (&self.vertex_to_local, &self.face_to_local),
        }
    }
}

impl Candidate {
    /// This candidate of the pair (A, B) with A's indices carried through `a`'s maps and B's
    /// through `b`'s, `towards` world or local indices; edges re-sorted.
    pub fn mapped(&self, a: &IndexMaps, b: &IndexMaps, towards: Towards) -> Candidate {
        let ((av, af), (bv, bf)) = (a.maps(towards), b.maps(towards));
        let edge = |m: &[usize], e: (usize, usize)| {
            let (x, y) = (m[e.0], m[e.1]);
            (x.min(y), x.max(y))
        };
        match self {
            Candidate::FaceA(f) => Candidate::FaceA(af[*f]),
            Candidate::FaceB(f) => Candidate::FaceB(bf[*f]),
            Candidate::Edges { a: ea, b: eb } => Candidate::Edges {
                a: edge(av, *ea),
                b: edge(bv, *eb),
            },
        }
    }
}

/// The inverse of a permutation (an index out of range stays unmapped).
fn inverse(m: &[usize]) -> Vec<usize> {
    let mut inv = vec![usize::MAX; m.len()];
    for (i, &j) in m.iter().enumerate() {
        if j < inv.len() {
            inv[j] = i;
        }
    }
    inv
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_candidate_goes_to_world_indices_and_back() {
        let a = IndexMaps::new(vec![2, 0, 1], vec![1, 0]);
        let b = IndexMaps::new(vec![1, 2, 0], vec![0, 1]);
        let c = Candidate::Edges {
            a: (0, 1),
            b: (1, 2),
        };
        let w = c.mapped(&a, &b, Towards::World);
        assert_eq!(
            w,
            Candidate::Edges {
                a: (0, 2),
                b: (0, 2)
            }
        );
        assert_eq!(w.mapped(&a, &b, Towards::Local), c);
        assert_eq!(
            Candidate::FaceA(0).mapped(&a, &b, Towards::World),
            Candidate::FaceA(1)
        );
        assert_eq!(
            Candidate::FaceB(1).mapped(&a, &b, Towards::World),
            Candidate::FaceB(1)
        );
    }
}
