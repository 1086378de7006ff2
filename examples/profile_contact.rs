use polyoracle::exact::{Point, Precision};
use polyoracle::io::{Op, parse_cases};
use polyoracle::{ConvexPolyhedron, Intersection};
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cases = parse_cases(&std::fs::read_to_string(&args[1]).unwrap()).unwrap();
    for c in cases.iter().filter(|c| args.len() < 3 || c.id == args[2]) {
        let Op::Contact { a, b, .. } = &c.op else {
            continue;
        };
        let t = Instant::now();
        let pa =
            ConvexPolyhedron::from_points(&a.iter().map(Point::from_rationals).collect::<Vec<_>>())
                .unwrap();
        let pb =
            ConvexPolyhedron::from_points(&b.iter().map(Point::from_rationals).collect::<Vec<_>>())
                .unwrap();
        let th = t.elapsed();
        let t = Instant::now();
        let i = pa.intersection(&pb);
        let ti = t.elapsed();
        let Intersection::Solid(p) = i else { continue };
        let t = Instant::now();
        let _ = p.volume_centroid();
        let tv = t.elapsed();
        let t = Instant::now();
        let _ = pa.volume_centroid();
        let _ = pb.volume_centroid();
        let tg = t.elapsed();
        let t = Instant::now();
        let _ = polyoracle::contact(&pa, &pb, None, Precision(256)).unwrap();
        let tc = t.elapsed();
        let wbits: u64 = p
            .vertices()
            .iter()
            .map(|v| v.homogeneous()[3].significant_bits() as u64)
            .max()
            .unwrap();
        println!(
            "{} hulls {th:?} inter {ti:?} vc {tv:?} grains_vc {tg:?} contact {tc:?} nv {} maxWbits {wbits}",
            c.id,
            p.vertices().len()
        );
    }
}
