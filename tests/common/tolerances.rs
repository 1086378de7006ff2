//! The tolerances of the comparison with YADE, `golden/yade/tolerances.json`: the one place for
//! every bound that both the YADE tests here and the Python checks of `scripts/yade/`
//! (`scripts/yade/tolerances.py`) use. An entry is an object with a `value`, a `unit` and a
//! `why`; the other objects group entries. The file is read once and checked for that shape.

use serde_json::{Map, Value};
use std::sync::OnceLock;

/// The whole file, read and checked once.
pub fn doc() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| {
        let doc = super::read_json(&super::golden("yade/tolerances.json"), "hand");
        assert_eq!(
            doc["format"], "polyoracle-yade-tolerances/1",
            "golden/yade/tolerances.json: format"
        );
        check_documented(&doc, "");
        doc
    })
}

/// Every entry (an object with a `value`) has a `unit` and a non-empty `why`; every other member
/// of a group is a group, or its `why` (`about`, `format` at the top).
fn check_documented(v: &Value, at: &str) {
    let o = v
        .as_object()
        .unwrap_or_else(|| panic!("golden/yade/tolerances.json: {at}: expected an object"));
    if o.contains_key("value") {
        for k in ["unit", "why"] {
            assert!(
                o.get(k)
                    .and_then(Value::as_str)
                    .is_some_and(|s| !s.is_empty()),
                "golden/yade/tolerances.json: {at}: an entry without a {k}"
            );
        }
        return;
    }
    for (k, x) in o {
        if !matches!(k.as_str(), "why" | "about" | "format") {
            check_documented(x, &format!("{at}.{k}"));
        }
    }
}

/// The member `path` (keys from the top), failing with a message naming it.
pub fn at(path: &[&str]) -> &'static Value {
    let mut v = doc();
    for (i, k) in path.iter().enumerate() {
        v = v.get(k).unwrap_or_else(|| {
            panic!(
                "golden/yade/tolerances.json has no {}",
                path[..=i].join(".")
            )
        });
    }
    v
}

/// The value of the entry `path`, as `get` reads it (`what` it must be).
fn entry_value<T>(path: &[&str], what: &str, get: impl Fn(&Value) -> Option<T>) -> T {
    let v = &at(path)["value"];
    get(v).unwrap_or_else(|| {
        panic!(
            "golden/yade/tolerances.json: {}: expected {what}, got {v}",
            path.join(".")
        )
    })
}

/// The value of the entry `path`, a number.
pub fn value(path: &[&str]) -> f64 {
    entry_value(path, "a number", Value::as_f64)
}

/// The value of the entry `path`, a count.
pub fn count(path: &[&str]) -> usize {
    entry_value(path, "a count", |v| v.as_u64().map(|n| n as usize))
}

/// The members of the group `path` other than its `why`, in the file's order.
pub fn members(path: &[&str]) -> Vec<(&'static str, &'static Value)> {
    let o: &Map<String, Value> = at(path).as_object().unwrap_or_else(|| {
        panic!(
            "golden/yade/tolerances.json: {}: expected a group",
            path.join(".")
        )
    });
    o.iter()
        .filter(|(k, _)| k.as_str() != "why")
        .map(|(k, v)| (k.as_str(), v))
        .collect()
}
