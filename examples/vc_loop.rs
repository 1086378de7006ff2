use polyoracle::io::{compute, parse_cases};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let cases = parse_cases(&std::fs::read_to_string(&args[1]).unwrap()).unwrap();
    let c = cases.iter().find(|c| c.id == args[2]).unwrap();
    let p = compute(c).unwrap().into_iter().next().unwrap().1.unwrap();
    let t = std::time::Instant::now();
    for _ in 0..50 {
        std::hint::black_box(p.volume_centroid());
    }
    println!("{:?} per call", t.elapsed() / 50);
}
