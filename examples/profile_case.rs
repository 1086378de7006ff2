use polyoracle::exact::Precision;
use polyoracle::io::{compute, parse_cases};
use std::time::Instant;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cases = parse_cases(&std::fs::read_to_string(&args[1]).unwrap()).unwrap();
    for c in cases.iter().filter(|c| c.id == args[2]) {
        let t = Instant::now();
        let r = compute(c).unwrap();
        let t1 = t.elapsed();
        for (_, p) in r {
            let Some(p) = p else { continue };
            let t = Instant::now();
            let m = p.mass_properties();
            let t2 = t.elapsed();
            let t = Instant::now();
            let _ = m.principal(Precision(256));
            let t3 = t.elapsed();
            let t = Instant::now();
            let vc = p.volume_centroid();
            println!(
                "volume_centroid {:?} same {}",
                t.elapsed(),
                vc.0 == m.volume
            );
            println!(
                "compute {t1:?} mass {t2:?} principal {t3:?} V={} vol bits {}",
                p.vertices().len(),
                m.volume.denom().significant_bits()
            );
        }
    }
}
