//! Sequential random placement without overlap (the paper's oedometric test, first step): grains
//! of a library dropped one by one at random positions in a steel cylinder, each trial rejected
//! when the grain leaves the cylinder or collides with a grain already placed.
//!
//! Exact: every decision. A trial is accepted only when every vertex of the translated grain lies
//! strictly inside the open disc x^2 + y^2 < r^2 (r the cylinder's inner radius) and strictly
//! between the floor's top z = Z0 and the top z = Z0 + H, and when the grain shares no point with
//! any grain already placed: touching counts as a collision, so the scene starts without contact.
//! The disc lies inside every stave's inner half-space (each inner face is the image of x = r
//! under an exactly orthogonal rotation, so at distance exactly r from the axis), hence an
//! accepted grain is disjoint from the floor and the staves too. The grain test is the exact
//! intersection ([`collide`]: empty, flat or solid). The broad phase: outward-rounded
//! f64 bounding boxes ([`Aabb`]), so a trial is tested exactly only against the placed grains whose
//! boxes it meets (closed boxes: touching pairs are never missed).
//!
//! Random, in f64 from the seeded generator ([`Xoshiro256StarStar`]), and then taken exactly: the
//! offsets. Grain i (library order) gets up to `max_tries` trials; trial offsets (x, y) are uniform
//! in the disc of radius r - rho (rho the grain's largest f64 vertex radius about its library
//! origin; by rejection in the square), z uniform in [Z0 - z_min, Z0 + H - z_max]. Every f64
//! operation is IEEE-exact and sequential, so the placement is the same on every machine. No
//! placement rotation: the library's grains are already randomly rotated by the generator.
//!
//! The container is the one of `scripts/scenes/make_scene.py` (`cylinder`), built the same way
//! from the same f64 values: a floor box and K staves, each the box [r, r + wall] x [-h, h] x
//! [0, top], h = tan(pi / K) r 1.02, rotated about z by the exact rational rotation of the f64
//! quaternion (cos(t/2), 0, 0, sin(t/2)), t = 2 pi i / K. The cosines, sines and tangent come
//! from the platform's libm (as Python's `math`), so the two agree where they share it (glibc;
//! checked by tests/place.rs).

use crate::exact::Point;
use crate::exact::exact_f64;
use crate::exact::num::{points_json, rational_json, rational_string};
use crate::exact::rng::Xoshiro256StarStar;
use crate::exact::rotation::Rotation;
use crate::geometry::broad_phase::Aabb;
use crate::geometry::{ConvexPolyhedron, Intersection};
use rug::Rational;
use serde_json::json;

/// The most staves a cylinder may have (each is a body of every scene: far above the paper's
/// 24, and a bound on the cost of a few bytes of input).
pub const MAX_STAVES: u32 = 1000;

/// The steel cylinder: a floor and a ring of planar staves (module documentation).
#[derive(Clone, Debug)]
pub struct Cylinder {
    /// Inner diameter D (m); the inner radius is the f64 D / 2.
    pub diameter: f64,
    /// Number of staves K (3 to [`MAX_STAVES`]).
    pub staves: u32,
    /// Wall and floor thickness (m).
    pub wall: f64,
    /// Height of the staves above the floor's top z = 0 (m).
    pub top: f64,
}

/// A fixed container body: its name and exact vertices (in the order written).
#[derive(Clone, Debug)]
pub struct ContainerBody {
    /// "floor" or "stave{i}".
    pub name: String,
    /// Exact vertices.
    pub vertices: Vec<[Rational; 3]>,
}

/// The corners of the box [lo, hi], corner i taking hi[k] where bit k of i is set (as make_scene.py).
fn box_corners(lo: [f64; 3], hi: [f64; 3]) -> Vec<[Rational; 3]> {
    (0..8)
        .map(|i| std::array::from_fn(|k| exact_f64(if (i >> k) & 1 == 1 { hi[k] } else { lo[k] })))
        .collect()
}

impl Cylinder {
    /// The inner radius, exactly the f64 D / 2.
    pub fn radius(&self) -> f64 {
        self.diameter / 2.0
    }

    /// The floor and the staves, exactly as `make_scene.py --container cylinder` builds them.
    pub fn bodies(&self) -> Vec<ContainerBody> {
        let r = self.radius();
        let wall = self.wall;
        let mut out = vec![ContainerBody {
            name: "floor".into(),
            vertices: box_corners([-r - wall, -r - wall, -wall], [r + wall, r + wall, 0.0]),
        }];
        let k = self.staves;
        let half = (std::f64::consts::PI / k as f64).tan() * r * 1.02;
        let zero: [Rational; 3] = Default::default();
        for i in 0..k {
            let theta = 2.0 * std::f64::consts::PI * i as f64 / k as f64;
            let rot =
                Rotation::from_f64_quaternion([(theta / 2.0).cos(), 0.0, 0.0, (theta / 2.0).sin()])
                    .expect("a unit quaternion in f64 is non-zero");
            let vertices = box_corners([r, -half, 0.0], [r + wall, half, self.top])
                .iter()
                .map(|c| rot.apply(&Point::from_rationals(c), &zero).coords())
                .collect();
            out.push(ContainerBody {
                name: format!("stave{i}"),
                vertices,
            });
        }
        out
    }
}

/// What to place and where.
#[derive(Clone, Debug)]
pub struct PlacementSpec {
    /// Seed of the generator of the trial offsets.
    pub seed: u64,
    /// The container (its `top` is Z0 + H rounded to f64).
    pub cylinder: Cylinder,
    /// Z0: the lowest allowed z of a grain (m, >= 0, the floor's top is 0).
    pub floor: f64,
    /// H: height of the placement region (m).
    pub height: f64,
    /// Trials per grain before it is skipped.
    pub max_tries: u32,
}

/// One placed grain.
#[derive(Clone, Debug)]
pub struct Placed {
    /// Its index in the library.
    pub grain: usize,
    /// The exact offset added to the library's vertices.
    pub offset: [Rational; 3],
    /// The grain translated by `offset`.
    pub shape: ConvexPolyhedron,
    /// Trials it took (1 = the first).
    pub tries: u32,
}

/// The outcome of a placement.
#[derive(Clone, Debug, Default)]
pub struct Placement {
    /// The placed grains in placement order.
    pub placed: Vec<Placed>,
    /// Library indices of the grains skipped after `max_tries` trials (or that cannot fit at all).
    pub skipped: Vec<usize>,
    /// Trials made in total.
    pub tries: u64,
    /// Trials rejected by the container test.
    pub rejected_container: u64,
    /// Trials rejected by a collision with a placed grain.
    pub rejected_collision: u64,
    /// Exact grain-grain tests made (pairs whose boxes met).
    pub exact_tests: u64,
}

/// Do two grains share a point (overlap or touch)? Exact: the intersection A ∩ B (A cut by B's
/// face planes, as [`crate::geometry::contact::contact`] starts) is empty, flat or solid.
///
/// The separating-plane search would decide the same, but a collision makes it try every
/// candidate (about 900 edge pairs) before failing: 25 times slower on the paper's placement.
pub fn collide(a: &ConvexPolyhedron, b: &ConvexPolyhedron) -> bool {
    !matches!(a.intersection(b), Intersection::Empty)
}

/// A uniform f64 in [0, 1): 53 random bits times 2^-53 (exact).
fn uniform(rng: &mut Xoshiro256StarStar) -> f64 {
    rng.next_bits(53) as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// Strictly inside the open cylinder r^2 > x^2 + y^2, z_lo < z < z_hi, every vertex; exact.
fn inside(p: &ConvexPolyhedron, r2: &Rational, z_lo: &Rational, z_hi: &Rational) -> bool {
    p.vertices().iter().all(|v| {
        let [x, y, z] = v.coords();
        let rho2 = Rational::from(&x * &x) + Rational::from(&y * &y);
        rho2 < *r2 && z > *z_lo && z < *z_hi
    })
}

/// Places the grains in library order (module documentation); `progress(placed, skipped)` is
/// called after each grain.
pub fn place(
    grains: &[ConvexPolyhedron],
    spec: &PlacementSpec,
    mut progress: impl FnMut(usize, usize),
) -> Placement {
    let mut rng = Xoshiro256StarStar::seed_from_u64(spec.seed);
    let r = spec.cylinder.radius();
    let r2 = exact_f64(r) * exact_f64(r);
    let z_lo = exact_f64(spec.floor);
    let z_hi = exact_f64(spec.cylinder.top);
    let identity = Rotation::identity();
    let mut out = Placement::default();
    let mut boxes: Vec<Aabb> = Vec::new();
    for (gi, g) in grains.iter().enumerate() {
        let f: Vec<[f64; 3]> = g.vertices().iter().map(Point::to_f64).collect();
        let rho = f.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
        let zmin = f.iter().map(|p| p[2]).fold(f64::INFINITY, f64::min);
        let zmax = f.iter().map(|p| p[2]).fold(f64::NEG_INFINITY, f64::max);
        let disc = r - rho;
        let (tz_lo, tz_hi) = (spec.floor - zmin, spec.cylinder.top - zmax);
        let mut done = None;
        if disc > 0.0 && tz_hi > tz_lo {
            for t in 1..=spec.max_tries {
                out.tries += 1;
                let (u, v) = loop {
                    let u = 2.0 * uniform(&mut rng) - 1.0;
                    let v = 2.0 * uniform(&mut rng) - 1.0;
                    if u * u + v * v < 1.0 {
                        break (u, v);
                    }
                };
                let w = uniform(&mut rng);
                let offset = [
                    exact_f64(u * disc),
                    exact_f64(v * disc),
                    exact_f64(tz_lo + w * (tz_hi - tz_lo)),
                ];
                let shape = g.rigid_image(&identity, &offset);
                if !inside(&shape, &r2, &z_lo, &z_hi) {
                    out.rejected_container += 1;
                    continue;
                }
                let b = Aabb::of(&shape);
                let mut hit = false;
                for (other, ob) in out.placed.iter().zip(&boxes) {
                    if b.touches(ob) {
                        out.exact_tests += 1;
                        if collide(&shape, &other.shape) {
                            hit = true;
                            break;
                        }
                    }
                }
                if hit {
                    out.rejected_collision += 1;
                    continue;
                }
                boxes.push(b);
                done = Some(Placed {
                    grain: gi,
                    offset,
                    shape,
                    tries: t,
                });
                break;
            }
        }
        match done {
            Some(p) => out.placed.push(p),
            None => out.skipped.push(gi),
        }
        progress(out.placed.len(), out.skipped.len());
    }
    out
}

/// Physical parameters of the written scene (documented defaults: [`SceneParams::default`]).
#[derive(Clone, Debug)]
pub struct SceneParams {
    /// Scene name.
    pub name: String,
    /// Steps to run.
    pub steps: u64,
    /// Safety factor of `"dt": {"auto": s}`.
    pub dt_safety: f64,
}

impl Default for SceneParams {
    /// 1000 steps, dt = 0.2 of the critical-step estimate.
    fn default() -> SceneParams {
        SceneParams {
            name: "oedometer-placement".into(),
            steps: 1000,
            dt_safety: 0.2,
        }
    }
}

/// The placement as a `polyoracle-scene/1` (golden/README.md, "Scenes"), one body per line:
/// the floor and staves (steel, fixed), then the placed grains as exact library vertices with
/// their exact offsets (ballast, free, at rest). Gravity 5 g downwards (the paper's free fall),
/// damping 0.2; materials as scripts/crushing/make_scene.py: ballast density 2600 kg/m^3, k_n
/// 1e11 N/m^3, k_s 1e7 N/m, friction 0.5 rad; steel density 7800, k_n and k_s ten times the
/// ballast's. A `placement` record (ignored by `polyoracle run`) keeps how it was made.
pub fn scene_text(
    grains: &[ConvexPolyhedron],
    spec: &PlacementSpec,
    placement: &Placement,
    params: &SceneParams,
    library: &str,
) -> String {
    let mut bodies = Vec::new();
    for b in spec.cylinder.bodies() {
        bodies.push(
            json!({"name": b.name, "material": "steel", "motion": "fixed",
            "shape": {"vertices": points_json(&b.vertices, rational_json)}}),
        );
    }
    for p in &placement.placed {
        let v = grains[p.grain].vertices().iter().map(Point::coords);
        bodies.push(
            json!({"name": format!("grain{}", p.grain), "material": "ballast",
            "shape": {"vertices": points_json(v, rational_json),
                      "offset": p.offset.iter().map(rational_string).collect::<Vec<_>>()}}),
        );
    }
    let header = [
        ("name", json!(params.name)),
        ("dt", json!({"auto": params.dt_safety})),
        ("steps", json!(params.steps)),
        ("gravity", json!([0, 0, -49.05])),
        ("damping", json!(0.2)),
        ("output", json!({"every": 100, "checkpoint_every": 1000})),
        (
            "materials",
            json!([
                {"name": "ballast", "density": 2600, "k_n": 1e11, "k_s": 1e7, "friction": 0.5},
                {"name": "steel", "density": 7800, "k_n": 1e12, "k_s": 1e8, "friction": 0.5}]),
        ),
        (
            "placement",
            json!({"library": library, "seed": spec.seed.to_string(),
                "diameter": spec.cylinder.diameter, "staves": spec.cylinder.staves,
                "floor": spec.floor, "height": spec.height, "max_tries": spec.max_tries,
                "placed": placement.placed.len(), "skipped": placement.skipped,
                "tries": placement.tries}),
        ),
    ];
    let mut s = String::from("{\"format\": \"polyoracle-scene/1\",\n");
    for (k, v) in header {
        s.push_str(&format!(" \"{k}\": {v},\n"));
    }
    let lines: Vec<String> = bodies.iter().map(|b| b.to_string()).collect();
    s.push_str(&format!(
        " \"bodies\": [\n  {}\n ]}}\n",
        lines.join(",\n  ")
    ));
    s
}
