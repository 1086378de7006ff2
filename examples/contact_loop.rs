//! Profiling helper: contacts of the 15-25-face overlap pairs of golden/cases/contact.json, in a loop.
use polyoracle::exact::{Point, Precision};
use polyoracle::io::{Op, parse_cases};
use polyoracle::{ConvexPolyhedron, Intersection, contact};
fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "golden/cases/contact.json".into());
    let text = std::fs::read_to_string(path).unwrap();
    let hull = |v: &[[rug::Rational; 3]]| {
        ConvexPolyhedron::from_points(&v.iter().map(Point::from_rationals).collect::<Vec<_>>()).ok()
    };
    let pairs: Vec<_> = parse_cases(&text)
        .unwrap()
        .iter()
        .filter_map(|c| match &c.op {
            Op::Contact { a, b, .. } => Some((hull(a)?, hull(b)?)),
            _ => None,
        })
        .filter(|(a, b)| {
            (15..=25).contains(&a.faces().len()) && (15..=25).contains(&b.faces().len())
        })
        .filter(|(a, b)| matches!(a.intersection(b), Intersection::Solid(_)))
        .collect();
    let t = std::time::Instant::now();
    let n = 20;
    for _ in 0..n {
        for (a, b) in &pairs {
            std::hint::black_box(contact(a, b, None, Precision::default()).unwrap());
        }
    }
    println!(
        "{} pairs, {:?} per contact",
        pairs.len(),
        t.elapsed() / (n * pairs.len() as u32)
    );
}
