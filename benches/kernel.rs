//! Kernel benchmarks (criterion) on the inputs of `golden/cases/bench.json`: hull of 20 and 60
//! points, clip of a 20-point hull, half-space intersection of two 12-plane grains; and the
//! orientation predicate with and without its f64 filter (the baseline ratio in the same run).
//!
//! `cargo bench --bench kernel`. The comparison with CGAL on the same inputs is
//! `scripts/bench_vs_cgal`.

use criterion::{Criterion, criterion_group, criterion_main};
use polyoracle::exact::{Point, Precision, orient3d, orient3d_exact};
use polyoracle::io::{Case, Op, compute, parse_cases};
use polyoracle::{ConvexPolyhedron, Intersection, contact};
use std::hint::black_box;

fn bench_cases() -> Vec<Case> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/golden/cases/bench.json");
    parse_cases(&std::fs::read_to_string(path).expect("bench.json")).expect("valid bench cases")
}

fn kernel(c: &mut Criterion) {
    let cases = bench_cases();
    let mut g = c.benchmark_group("kernel");
    for case in &cases {
        g.bench_function(case.id.as_str(), |b| {
            b.iter(|| compute(black_box(case)).expect("ok"))
        });
    }
    for case in &cases {
        let pieces = compute(case).expect("ok");
        let Some(Some(p)) = pieces.into_iter().map(|(_, p)| p).next() else {
            continue;
        };
        g.bench_function(format!("mass-{}", case.id), |b| {
            b.iter(|| black_box(&p).mass_properties())
        });
    }
    g.finish();
}

fn predicates(c: &mut Criterion) {
    let p = |x: f64, y: f64, z: f64| Point::from_f64([x, y, z]).unwrap();
    let (a, b, cc, d) = (
        p(0.1, 0.2, 0.3),
        p(1.7, 0.25, -0.5),
        p(0.3, 1.9, 0.1),
        p(0.6, 0.7, 0.05),
    );
    let mut g = c.benchmark_group("orient3d");
    g.bench_function("filtered", |bch| {
        bch.iter(|| orient3d(black_box(&a), &b, &cc, &d))
    });
    g.bench_function("exact-integer", |bch| {
        bch.iter(|| orient3d_exact(black_box(&a), &b, &cc, &d))
    });
    g.finish();
}

/// Overlapping pairs of `golden/cases/contact.json` whose grains both have 15 to 25 faces (the
/// issue's benchmark population), as hulls.
pub fn overlap_pairs_15_25() -> Vec<(ConvexPolyhedron, ConvexPolyhedron)> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/golden/cases/contact.json");
    let cases = parse_cases(&std::fs::read_to_string(path).expect("contact.json")).expect("valid");
    let hull = |v: &[[rug::Rational; 3]]| {
        ConvexPolyhedron::from_points(&v.iter().map(Point::from_rationals).collect::<Vec<_>>()).ok()
    };
    cases
        .iter()
        .filter_map(|c| match &c.op {
            Op::Contact { a, b, .. } => Some((hull(a)?, hull(b)?)),
            _ => None,
        })
        .filter(|(a, b)| {
            (15..=25).contains(&a.faces().len()) && (15..=25).contains(&b.faces().len())
        })
        .filter(|(a, b)| matches!(a.intersection(b), Intersection::Solid(_)))
        .collect()
}

fn contacts(c: &mut Criterion) {
    let pairs = overlap_pairs_15_25();
    let mut g = c.benchmark_group("contact");
    g.bench_function(
        format!("overlap-15-25-faces-all-{}-pairs", pairs.len()),
        |b| {
            b.iter(|| {
                for (x, y) in &pairs {
                    black_box(contact(x, y, None, Precision::default()).expect("valid"));
                }
            })
        },
    );
    g.bench_function(
        format!("intersection-only-all-{}-pairs", pairs.len()),
        |b| {
            b.iter(|| {
                for (x, y) in &pairs {
                    black_box(x.intersection(y));
                }
            })
        },
    );
    g.finish();
}

criterion_group!(benches, kernel, predicates, contacts);
criterion_main!(benches);
