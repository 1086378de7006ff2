//! The certified lazy contact equals the exact path, in every classification and every f64 bit,
//! on a seeded stream of adversarial pairs (src/geometry/lazy_check.rs); and the filters decide
//! most pairs (a filter that silently stopped working would pass equality by deciding nothing).

use polyoracle::exact::Precision;
use polyoracle::geometry::lazy_check::check_range;

#[test]
fn certified_contact_equals_the_exact_path_on_5000_pairs() {
    let n = std::env::var("POLYORACLE_CHECK_PAIRS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(5000u64);
    let c = check_range(1, 0, n, Precision(256), |_| {});
    eprintln!("{c:?}");
    assert!(c.mismatches.is_empty(), "{:#?}", c.mismatches);
    assert_eq!(c.pairs, n);
    // Health: the filters decide most random pairs (the others are built to be near-degenerate),
    // and the stream reaches the adversarial cases.
    assert!(
        c.random[1] * 10 >= c.random[0] * 8,
        "random pairs decided: {c:?}"
    );
    assert!(
        c.overlap * 4 >= n && c.empty * 20 >= n && c.separation * 20 >= n,
        "{c:?}"
    );
    assert!(c.exact[1] > 0 && c.undecided_sign > 0, "{c:?}");
    assert!(c.tiny_overlaps > 0 && c.extreme_scale > 0, "{c:?}");
}
