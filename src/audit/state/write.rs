//! Writing `polyoracle-state/1` from polyoracle's engine, and exact numbers and vertices as the
//! state format accepts them.

use super::STATE_FORMAT;
use crate::dem::body::{Body, Motion};
use crate::dem::law::pair_props;
use crate::dem::scene::{Scene, StepError};
use crate::exact::num::{points_json, rational_json};
use crate::exact::{Point, rational_to_f64};
use crate::geometry::ConvexPolyhedron;
use rug::Rational;
use serde_json::{Value, json};
use std::fmt::Write as _;

/// An exact number as the state format accepts it: a JSON number when it is exactly an f64,
/// else `"p/q"`.
pub fn exact_json(q: &Rational) -> Value {
    let f = rational_to_f64(q);
    if f.is_finite() && Rational::from_f64(f).is_some_and(|r| &r == q) {
        json!(f)
    } else {
        rational_json(q)
    }
}

fn f64s(x: &[f64]) -> String {
    let parts: Vec<String> = x.iter().map(|v| json!(v).to_string()).collect();
    format!("[{}]", parts.join(","))
}

/// The state of polyoracle's engine at the scene's current step, in `polyoracle-state/1`: the
/// bodies at this state (exact local shapes, f64 positions and quaternions) and the contacts our
/// engine computes from them (one step is taken on a copy; `scene` is not changed). Bodies are
/// identified by their index in the scene; the parents of crushed grains, which take no part,
/// are left out (their pieces are there); fixed and prescribed bodies are marked `fixed` (the
/// engine does not compute their pairs with each other). One body or contact per line.
pub fn engine_state_text(scene: &Scene) -> Result<String, StepError> {
    let mut next = scene.clone();
    next.advance()?;
    let mut s = String::new();
    let head = json!({"format": STATE_FORMAT,
        "engine": {"name": "polyoracle", "version": env!("CARGO_PKG_VERSION")},
        "step": scene.step, "time": scene.time, "units": "SI",
        "normal_from": "a_to_b", "forces_on": "b"});
    let head = head.to_string();
    s.push_str(&head[..head.len() - 1]);
    s.push_str(",\n \"bodies\": [\n");
    let active: Vec<(usize, &Body)> = scene
        .bodies
        .iter()
        .enumerate()
        .filter(|(_, b)| b.active)
        .collect();
    for (k, &(i, b)) in active.iter().enumerate() {
        let _ = write!(
            s,
            "  {{\"id\": {i}, \"name\": {}, \"local_vertices\": {}, \"position\": {}, \"orientation\": {}, \"fixed\": {}}}",
            Value::String(b.name.clone()),
            vertices_json(&b.local),
            f64s(&b.state.pos),
            f64s(&b.state.ori),
            b.motion != Motion::Free
        );
        s.push_str(if k + 1 < active.len() { ",\n" } else { "\n" });
    }
    s.push_str(" ],\n \"contacts\": [\n");
    let n = next.last_contacts.len();
    for (k, c) in next.last_contacts.iter().enumerate() {
        let (i, j) = c.pair;
        let props = pair_props(
            &scene.materials[scene.bodies[i].material],
            &scene.materials[scene.bodies[j].material],
        );
        let f = &c.forces;
        let _ = write!(
            s,
            "  {{\"pair\": [{i}, {j}], \"volume\": {}, \"point\": {}, \"normal\": {}, \"normal_force\": {}, \"shear_force\": {}, \"k_n\": {}}}",
            json!(f.volume),
            f64s(&f.point),
            f64s(&f.normal),
            json!(f.f_n),
            f64s(&f.shear),
            json!(props.k_n)
        );
        s.push_str(if k + 1 < n { ",\n" } else { "\n" });
    }
    s.push_str(" ]}\n");
    Ok(s)
}

/// The exact world vertices of a body as JSON (for case files): numbers where exact f64s,
/// else `"p/q"`.
pub fn vertices_json(p: &ConvexPolyhedron) -> Value {
    points_json(p.vertices().iter().map(Point::coords), exact_json)
}
