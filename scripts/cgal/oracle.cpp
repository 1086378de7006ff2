// oracle.cpp: the CGAL exact oracle for polyoracle's golden datasets.
//
// Reads a `polyoracle-cases/1` file and writes `polyoracle-results/1` (golden/README.md), computing
// every value with CGAL 5.5 on the lazy exact kernel `CGAL::Epeck` (GMP rationals) and CGAL's exact
// linear-programming solver. Nothing here shares code with the Rust side: it is the reference the
// Rust results are compared with, value for value.
//
// Usage:
//   oracle CASES.json [-o RESULTS.json]      results to stdout, or written atomically to RESULTS.json
//   oracle --time-repeats N CASES.json       one line per case: ID<TAB>mean seconds per evaluation
//   oracle --contact-methods N CASES.json    per `contact` overlap case: ID<TAB>Nef s<TAB>corefine s
//
// Ops: hull, mass, clip, halfspaces, contact, voronoi_cell.
//
// Exit status: 0 ok, 2 bad input (one line on stderr naming the case and the field), 1 internal
// failure (a CGAL precondition or one of the oracle's own cross-checks failed).
//
// Build: g++ -O2 -std=c++17 oracle.cpp -o oracle -lgmp -lmpfr   (see scripts/cgal/build)

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>
#include <CGAL/Convex_hull_3/dual/halfspace_intersection_3.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Nef_polyhedron_3.h>
#include <CGAL/boost/graph/convert_nef_polyhedron_to_polygon_mesh.h>
#include <CGAL/QP_models.h>
#include <CGAL/QP_functions.h>
#include <CGAL/Gmpq.h>

#include <nlohmann/json.hpp>

#include <gmp.h>
#include <mpfr.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

namespace PMP = CGAL::Polygon_mesh_processing;

typedef CGAL::Epeck K;
typedef K::FT FT;
typedef K::Point_3 Point;
typedef K::Plane_3 Plane;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef CGAL::Nef_polyhedron_3<K> Nef;
// The exact rational behind Epeck (boost::multiprecision over GMP's mpq_t, always canonical).
typedef FT::Exact_type Q;
typedef boost::multiprecision::mpz_int Z;
typedef std::array<Q, 3> P3;  // an exact point
typedef std::array<Q, 4> Pl;  // an exact plane a x + b y + c z + d (<= 0 inside)

using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

// ---------------------------------------------------------------------------------------------
// Errors

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct Internal : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] static void internal_fail(const std::string& what) { throw Internal(what); }

// ---------------------------------------------------------------------------------------------
// Numbers

// Exact rational from a JSON number or a "p" / "p/q" string. JSON integers go through f64 first,
// like every other reader of the format (an integer beyond 2^53 rounds to nearest, ties to even).
static bool parse_rational_string(const std::string& s, Q& out) {
  size_t i = 0;
  if (i < s.size() && s[i] == '-') ++i;
  size_t num_begin = i;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
  if (i == num_begin) return false;
  std::string num = s.substr(0, i);
  std::string den = "1";
  if (i < s.size()) {
    if (s[i] != '/') return false;
    ++i;
    size_t den_begin = i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i;
    if (i == den_begin || i != s.size()) return false;
    den = s.substr(den_begin);
  }
  mpq_t q;
  mpq_init(q);
  bool ok = mpz_set_str(mpq_numref(q), num.c_str(), 10) == 0 &&
            mpz_set_str(mpq_denref(q), den.c_str(), 10) == 0 && mpz_sgn(mpq_denref(q)) > 0;
  if (ok) {
    mpq_canonicalize(q);
    mpq_set(out.backend().data(), q);
  }
  mpq_clear(q);
  return ok;
}

static bool json_to_rational(const json& v, Q& out) {
  double d;
  if (v.is_number_unsigned()) {
    d = static_cast<double>(v.get<std::uint64_t>());
  } else if (v.is_number_integer()) {
    d = static_cast<double>(v.get<std::int64_t>());
  } else if (v.is_number_float()) {
    d = v.get<double>();
  } else if (v.is_string()) {
    return parse_rational_string(v.get<std::string>(), out);
  } else {
    return false;
  }
  if (!std::isfinite(d)) return false;
  out = Q(d);  // exact: every finite double is a dyadic rational
  return true;
}

static std::string q_str(const Q& q) {
  return boost::multiprecision::numerator(q).str() + "/" +
         boost::multiprecision::denominator(q).str();
}

// The f64 nearest to q (ties to even), with a correct subnormal range (boost's convert_to<double>
// rounds to 53 bits and then ldexp rounds again below 2^-1022). Zero is +0.0.
static double q_f64(const Q& q) {
  mpfr_exp_t old_emin = mpfr_get_emin(), old_emax = mpfr_get_emax();
  mpfr_set_emin(-1073);
  mpfr_set_emax(1024);
  mpfr_t x;
  mpfr_init2(x, 53);
  int t = mpfr_set_q(x, q.backend().data(), MPFR_RNDN);
  t = mpfr_subnormalize(x, t, MPFR_RNDN);
  (void)t;
  double d = mpfr_get_d(x, MPFR_RNDN);
  mpfr_clear(x);
  mpfr_set_emin(old_emin);
  mpfr_set_emax(old_emax);
  if (d == 0) d = 0.0;  // never -0.0
  return d;
}

static Q exact_q(const FT& x) { return Q(CGAL::exact(x)); }
static P3 exact_p3(const Point& p) { return P3{exact_q(p.x()), exact_q(p.y()), exact_q(p.z())}; }
static Point to_point(const P3& p) { return Point(FT(p[0]), FT(p[1]), FT(p[2])); }

static CGAL::Gmpq to_gmpq(const Q& q) { return CGAL::Gmpq(q.backend().data()); }
static Q from_gmpq(const CGAL::Gmpq& g) {
  Q q;
  mpq_set(q.backend().data(), g.mpq());
  return q;
}

// ---------------------------------------------------------------------------------------------
// Input

// A contact hint: a separating-plane candidate by canonical indices (validated against the hulls
// in op_contact, where the canonical hulls exist; it never changes what the oracle writes).
struct Hint {
  bool present = false;
  std::string kind;                 // "face_a", "face_b" or "edges"
  long face = -1;                   // face_a, face_b
  std::array<long, 2> ea{}, eb{};   // edges
};

struct Case {
  std::string id, op;
  std::vector<P3> points;  // hull: points; mass, clip: vertices
  std::vector<Pl> planes;  // halfspaces
  Pl plane;                // clip
  std::vector<P3> a, b;    // contact: the grains' vertices
  bool has_kn = false;     // contact: k_n given (validated, not used: no normal_force here)
  Q kn;
  Hint hint;               // contact
  long index = -1;         // voronoi_cell (nuclei in points)
  P3 box_lo, box_hi;       // voronoi_cell
};

static std::string qid(const std::string& s) { return json(s).dump(); }

// An array of N input numbers (P3 or Pl); `shape` names its entries in the error message.
template <class A>
static A parse_numbers(const json& v, const std::string& id, const std::string& field,
                       const char* shape) {
  A p;
  if (!v.is_array() || v.size() != p.size())
    throw BadInput("case " + qid(id) + ": field " + field + ": expected " + shape);
  for (size_t k = 0; k < p.size(); ++k)
    if (!json_to_rational(v[k], p[k]))
      throw BadInput("case " + qid(id) + ": field " + field + "[" + std::to_string(k) +
                     "]: expected a finite number or a \"p\" / \"p/q\" string");
  return p;
}

static P3 parse_point(const json& v, const std::string& id, const std::string& field) {
  return parse_numbers<P3>(v, id, field, "[x, y, z]");
}

static Pl parse_plane(const json& v, const std::string& id, const std::string& field) {
  return parse_numbers<Pl>(v, id, field, "[a, b, c, d]");
}

static std::vector<P3> parse_points(const json& c, const std::string& id, const char* key) {
  if (!c.contains(key) || !c[key].is_array())
    throw BadInput("case " + qid(id) + ": field " + key + ": expected an array of [x, y, z]");
  std::vector<P3> out;
  const json& a = c[key];
  for (size_t i = 0; i < a.size(); ++i)
    out.push_back(parse_point(a[i], id, std::string(key) + "[" + std::to_string(i) + "]"));
  return out;
}

// A non-negative JSON integer (a float such as 2.0 is rejected).
static long parse_index(const json& v, const std::string& id, const std::string& field) {
  if (v.is_number_unsigned() && v.get<std::uint64_t>() <= std::uint64_t(1) << 40)
    return long(v.get<std::uint64_t>());
  if (v.is_number_integer() && !v.is_number_unsigned() && v.get<std::int64_t>() >= 0)
    return long(v.get<std::int64_t>());
  throw BadInput("case " + qid(id) + ": field " + field + ": expected a non-negative integer index");
}

static std::array<long, 2> parse_edge(const json& h, const std::string& id, const char* key) {
  std::string field = std::string("hint.") + key;
  if (!h.contains(key) || !h[key].is_array() || h[key].size() != 2)
    throw BadInput("case " + qid(id) + ": field " + field + ": expected [i, i2]");
  std::array<long, 2> e{parse_index(h[key][0], id, field + "[0]"), parse_index(h[key][1], id, field + "[1]")};
  if (e[0] >= e[1])
    throw BadInput("case " + qid(id) + ": field " + field + ": expected two vertex indices, smaller first");
  return e;
}

static Hint parse_hint(const json& h, const std::string& id) {
  Hint out;
  out.present = true;
  if (!h.is_object()) throw BadInput("case " + qid(id) + ": field hint: expected an object");
  if (!h.contains("kind") || !h["kind"].is_string())
    throw BadInput("case " + qid(id) + ": field hint.kind: expected \"face_a\", \"face_b\" or \"edges\"");
  out.kind = h["kind"].get<std::string>();
  if (out.kind == "face_a" || out.kind == "face_b") {
    if (!h.contains("face")) throw BadInput("case " + qid(id) + ": field hint.face: missing");
    out.face = parse_index(h["face"], id, "hint.face");
  } else if (out.kind == "edges") {
    out.ea = parse_edge(h, id, "edge_a");
    out.eb = parse_edge(h, id, "edge_b");
  } else {
    throw BadInput("case " + qid(id) + ": field hint.kind: expected \"face_a\", \"face_b\" or \"edges\", got " +
                   qid(out.kind));
  }
  return out;
}

static std::vector<P3> parse_grain(const json& c, const std::string& id, const char* key) {
  if (!c.contains(key) || !c[key].is_object())
    throw BadInput("case " + qid(id) + ": field " + key + ": expected {\"vertices\": [[x, y, z], ...]}");
  const json& g = c[key];
  std::string field = std::string(key) + ".vertices";
  if (!g.contains("vertices") || !g["vertices"].is_array())
    throw BadInput("case " + qid(id) + ": field " + field + ": expected an array of [x, y, z]");
  std::vector<P3> out;
  const json& a = g["vertices"];
  for (size_t i = 0; i < a.size(); ++i)
    out.push_back(parse_point(a[i], id, field + "[" + std::to_string(i) + "]"));
  return out;
}

static Case parse_case(const json& c, size_t index) {
  Case out;
  std::string where = "case #" + std::to_string(index);
  if (!c.is_object()) throw BadInput(where + ": expected an object");
  if (!c.contains("id") || !c["id"].is_string() || c["id"].get<std::string>().empty())
    throw BadInput(where + ": field id: expected a non-empty string");
  out.id = c["id"].get<std::string>();
  if (!c.contains("op") || !c["op"].is_string())
    throw BadInput("case " + qid(out.id) + ": field op: expected a string");
  out.op = c["op"].get<std::string>();
  if (out.op == "hull") {
    out.points = parse_points(c, out.id, "points");
  } else if (out.op == "mass") {
    out.points = parse_points(c, out.id, "vertices");
  } else if (out.op == "clip") {
    out.points = parse_points(c, out.id, "vertices");
    if (!c.contains("plane"))
      throw BadInput("case " + qid(out.id) + ": field plane: missing");
    out.plane = parse_plane(c["plane"], out.id, "plane");
    if (out.plane[0] == 0 && out.plane[1] == 0 && out.plane[2] == 0)
      throw BadInput("case " + qid(out.id) + ": field plane: a = b = c = 0 is not a plane");
  } else if (out.op == "halfspaces") {
    if (!c.contains("planes") || !c["planes"].is_array())
      throw BadInput("case " + qid(out.id) +
                     ": field planes: expected an array of [a, b, c, d]");
    const json& a = c["planes"];
    for (size_t i = 0; i < a.size(); ++i)
      out.planes.push_back(parse_plane(a[i], out.id, "planes[" + std::to_string(i) + "]"));
  } else if (out.op == "contact") {
    out.a = parse_grain(c, out.id, "a");
    out.b = parse_grain(c, out.id, "b");
    if (c.contains("k_n")) {
      out.has_kn = true;
      if (!json_to_rational(c["k_n"], out.kn))
        throw BadInput("case " + qid(out.id) +
                       ": field k_n: expected a finite number or a \"p\" / \"p/q\" string");
    }
    if (c.contains("hint")) out.hint = parse_hint(c["hint"], out.id);
  } else if (out.op == "voronoi_cell") {
    out.points = parse_points(c, out.id, "nuclei");
    if (!c.contains("index")) throw BadInput("case " + qid(out.id) + ": field index: missing");
    out.index = parse_index(c["index"], out.id, "index");
    if (out.index >= long(out.points.size()))
      throw BadInput("case " + qid(out.id) + ": field index: " + std::to_string(out.index) +
                     " is out of range (" + std::to_string(out.points.size()) + " nuclei)");
    if (!c.contains("box") || !c["box"].is_array() || c["box"].size() != 2)
      throw BadInput("case " + qid(out.id) +
                     ": field box: expected [[xmin, ymin, zmin], [xmax, ymax, zmax]]");
    out.box_lo = parse_point(c["box"][0], out.id, "box[0]");
    out.box_hi = parse_point(c["box"][1], out.id, "box[1]");
    for (int k = 0; k < 3; ++k)
      if (out.box_lo[k] >= out.box_hi[k])
        throw BadInput("case " + qid(out.id) + ": field box: min >= max on axis " +
                       std::string(1, "xyz"[k]));
  } else {
    throw BadInput("case " + qid(out.id) + ": field op: unknown op " + qid(out.op));
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Exact helpers

static std::vector<P3> distinct(std::vector<P3> pts) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  return pts;
}

// True when the points contain 4 affinely independent ones (exact CGAL predicates).
static bool full_dimensional(const std::vector<Point>& pts) {
  if (pts.size() < 4) return false;
  const Point& p0 = pts[0];
  size_t i = 1;
  while (i < pts.size() && pts[i] == p0) ++i;
  if (i == pts.size()) return false;
  const Point& p1 = pts[i];
  size_t j = i + 1;
  while (j < pts.size() && CGAL::collinear(p0, p1, pts[j])) ++j;
  if (j >= pts.size()) return false;
  const Point& p2 = pts[j];
  for (size_t k = j + 1; k < pts.size(); ++k)
    if (CGAL::orientation(p0, p1, p2, pts[k]) != CGAL::COPLANAR) return true;
  return false;
}

static std::vector<Point> to_points(const std::vector<P3>& pts) {
  std::vector<Point> out;
  out.reserve(pts.size());
  for (const P3& p : pts) out.push_back(to_point(p));
  return out;
}

// The distinct vertex positions of the faces of a mesh (isolated or removed vertices ignored).
static std::vector<P3> face_points(const Mesh& m) {
  std::vector<P3> out;
  std::set<Mesh::Vertex_index> seen;
  for (Mesh::Face_index f : m.faces())
    for (Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f)))
      if (seen.insert(v).second) out.push_back(exact_p3(m.point(v)));
  return distinct(out);
}

static Q eval_plane(const Pl& pl, const P3& p) {
  return Q(pl[0] * p[0] + pl[1] * p[1] + pl[2] * p[2] + pl[3]);
}

// The primitive integer vector of a rational plane (lcm of denominators, then / gcd).
static std::array<Z, 4> primitive(const Pl& pl) {
  Z l = 1;
  for (const Q& q : pl) {
    Z d = boost::multiprecision::denominator(q);
    l = Z(l / boost::multiprecision::gcd(l, d) * d);
  }
  std::array<Z, 4> out;
  Z g = 0;
  for (int k = 0; k < 4; ++k) {
    out[k] = Z(boost::multiprecision::numerator(pl[k]) * (l / boost::multiprecision::denominator(pl[k])));
    g = boost::multiprecision::gcd(g, Z(abs(out[k])));
  }
  if (g == 0) internal_fail("primitive(): zero plane");
  for (auto& z : out) z = Z(z / g);
  return out;
}

// ---------------------------------------------------------------------------------------------
// The polyhedron block

struct Block {
  std::vector<P3> vertices;                       // sorted lexicographically
  std::vector<std::array<Z, 4>> face_planes;      // parallel to loops
  std::vector<std::vector<int>> loops;            // sorted lexicographically
  Q volume;
  P3 centroid;
  std::array<std::array<Q, 3>, 3> inertia;
};

// Volume, centroid and inertia about the centroid from a fan of tetrahedra with apex vertex 0.
// Integral of x x^T over a tetrahedron with vertices v0..v3 = V/20 (sum v_i v_i^T + s s^T),
// s = v0+v1+v2+v3; with the apex at the origin v0 = 0 and V = det/6, that is det/120 (...).
static void mass_properties(Block& b) {
  const P3& a = b.vertices[0];
  Q vol6 = 0;
  P3 m1{Q(0), Q(0), Q(0)};
  std::array<std::array<Q, 3>, 3> m2;
  for (auto& r : m2) r = {Q(0), Q(0), Q(0)};
  for (const auto& loop : b.loops) {
    if (loop[0] == 0) continue;  // contains the apex (loops start at their smallest index)
    auto rel = [&](int idx) {
      const P3& p = b.vertices[idx];
      return P3{Q(p[0] - a[0]), Q(p[1] - a[1]), Q(p[2] - a[2])};
    };
    P3 u = rel(loop[0]);
    for (size_t i = 1; i + 1 < loop.size(); ++i) {
      P3 v = rel(loop[i]), w = rel(loop[i + 1]);
      Q det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
              u[2] * (v[0] * w[1] - v[1] * w[0]);
      P3 s{Q(u[0] + v[0] + w[0]), Q(u[1] + v[1] + w[1]), Q(u[2] + v[2] + w[2])};
      vol6 += det;
      for (int r = 0; r < 3; ++r) m1[r] += det * s[r];
      for (int r = 0; r < 3; ++r)
        for (int c = r; c < 3; ++c)
          m2[r][c] += det * (u[r] * u[c] + v[r] * v[c] + w[r] * w[c] + s[r] * s[c]);
    }
  }
  if (vol6 <= 0) internal_fail("mass_properties(): non-positive volume");
  b.volume = Q(vol6 / 6);
  P3 c;  // centroid relative to the apex: (sum det s / 24) / (sum det / 6)
  for (int r = 0; r < 3; ++r) c[r] = Q(m1[r] / (4 * vol6));
  std::array<std::array<Q, 3>, 3> C;  // second moment about the centroid
  for (int r = 0; r < 3; ++r)
    for (int k = r; k < 3; ++k) {
      C[r][k] = Q(m2[r][k] / 120 - b.volume * c[r] * c[k]);
      C[k][r] = C[r][k];
    }
  Q tr = Q(C[0][0] + C[1][1] + C[2][2]);
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) b.inertia[r][k] = r == k ? Q(tr - C[r][k]) : Q(-C[r][k]);
  for (int r = 0; r < 3; ++r) b.centroid[r] = Q(a[r] + c[r]);
}

// Strict 2D convex hull (Andrew's monotone chain, exact, collinear points dropped), CCW.
static std::vector<int> hull_2d(std::vector<std::pair<std::array<Q, 2>, int>> pts) {
  std::sort(pts.begin(), pts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  auto cross = [](const std::array<Q, 2>& o, const std::array<Q, 2>& a, const std::array<Q, 2>& b) {
    return CGAL::sign(Q((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])));
  };
  size_t n = pts.size();
  if (n < 3) internal_fail("hull_2d(): fewer than 3 points on a face");
  std::vector<size_t> h(2 * n);
  size_t k = 0;
  for (size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross(pts[h[k - 2]].first, pts[h[k - 1]].first, pts[i].first) != CGAL::POSITIVE) --k;
    h[k++] = i;
  }
  for (size_t i = n - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(pts[h[k - 2]].first, pts[h[k - 1]].first, pts[i].first) != CGAL::POSITIVE) --k;
    h[k++] = i;
  }
  h.resize(k - 1);
  std::vector<int> out;
  for (size_t i : h) out.push_back(pts[i].second);
  return out;
}

// The block of the convex hull of distinct, full-dimensional points.
// When hull_out is given, the triangulated hull mesh is moved there.
static Block make_block(const std::vector<P3>& pts, Mesh* hull_out = nullptr) {
  std::vector<Point> cp = to_points(pts);
  Mesh m;
  CGAL::convex_hull_3(cp.begin(), cp.end(), m);
  if (!CGAL::is_closed(m) || !CGAL::is_triangle_mesh(m)) internal_fail("convex_hull_3: not a closed triangle mesh");

  // Exact positions of the hull mesh's vertices, and a strictly interior point (their average).
  std::map<Mesh::Vertex_index, int> vid;
  std::vector<P3> mv;
  for (Mesh::Vertex_index v : m.vertices()) {
    vid[v] = int(mv.size());
    mv.push_back(exact_p3(m.point(v)));
  }
  P3 inside{Q(0), Q(0), Q(0)};
  for (const P3& p : mv)
    for (int k = 0; k < 3; ++k) inside[k] += p[k];
  for (int k = 0; k < 3; ++k) inside[k] /= Q(int(mv.size()));

  // Group the hull's triangles by their primitive outward plane.
  std::map<std::array<Z, 4>, std::set<int>> groups;
  for (Mesh::Face_index f : m.faces()) {
    std::vector<int> t;
    for (Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f))) t.push_back(vid[v]);
    const P3 &p = mv[t[0]], &q = mv[t[1]], &r = mv[t[2]];
    P3 u{Q(q[0] - p[0]), Q(q[1] - p[1]), Q(q[2] - p[2])};
    P3 w{Q(r[0] - p[0]), Q(r[1] - p[1]), Q(r[2] - p[2])};
    Pl pl{Q(u[1] * w[2] - u[2] * w[1]), Q(u[2] * w[0] - u[0] * w[2]), Q(u[0] * w[1] - u[1] * w[0]), Q(0)};
    if (pl[0] == 0 && pl[1] == 0 && pl[2] == 0) continue;  // a sliver triangle (collinear corners)
    pl[3] = Q(-(pl[0] * p[0] + pl[1] * p[1] + pl[2] * p[2]));
    int side = CGAL::sign(eval_plane(pl, inside));
    if (side == 0) internal_fail("make_block(): interior point on a hull face");
    if (side > 0)
      for (Q& x : pl) x = Q(-x);
    auto& g = groups[primitive(pl)];
    g.insert(t.begin(), t.end());
  }

  // Each merged face: the strict 2D hull of its points, CCW seen from outside.
  std::vector<std::array<Z, 4>> planes;
  std::vector<std::vector<int>> mloops;
  std::set<int> corners;
  for (const auto& [plane, ids] : groups) {
    int k = plane[0] != 0 ? 0 : plane[1] != 0 ? 1 : 2;  // a non-zero normal component
    std::vector<std::pair<std::array<Q, 2>, int>> proj;
    for (int id : ids) proj.push_back({{mv[id][(k + 1) % 3], mv[id][(k + 2) % 3]}, id});
    std::vector<int> loop = hull_2d(proj);  // CCW in (u, v) = axes k+1, k+2: area vector along +e_k
    if (plane[k] < 0) std::reverse(loop.begin(), loop.end());
    corners.insert(loop.begin(), loop.end());
    planes.push_back(plane);
    mloops.push_back(loop);
  }

  // Vertices: the face corners, sorted by exact value; loops re-indexed, rotated, sorted.
  Block b;
  std::vector<std::pair<P3, int>> vs;
  for (int id : corners) vs.push_back({mv[id], id});
  std::sort(vs.begin(), vs.end());
  std::map<int, int> index;
  for (size_t i = 0; i < vs.size(); ++i) {
    index[vs[i].second] = int(i);
    b.vertices.push_back(vs[i].first);
  }
  std::vector<std::pair<std::vector<int>, std::array<Z, 4>>> faces;
  size_t edge_ends = 0;
  for (size_t f = 0; f < mloops.size(); ++f) {
    std::vector<int> loop;
    for (int id : mloops[f]) loop.push_back(index.at(id));
    std::rotate(loop.begin(), std::min_element(loop.begin(), loop.end()), loop.end());
    edge_ends += loop.size();
    faces.push_back({loop, planes[f]});
  }
  std::sort(faces.begin(), faces.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  for (auto& f : faces) {
    b.loops.push_back(f.first);
    b.face_planes.push_back(f.second);
  }

  // Cross-checks: Euler characteristic, every vertex on >= 3 faces, each directed edge once.
  long V = long(b.vertices.size()), E = long(edge_ends / 2), F = long(b.loops.size());
  if (edge_ends % 2 != 0 || V - E + F != 2) internal_fail("make_block(): Euler characteristic is not 2");
  std::set<std::pair<int, int>> directed;
  std::vector<int> valence(b.vertices.size(), 0);
  for (const auto& loop : b.loops)
    for (size_t i = 0; i < loop.size(); ++i) {
      ++valence[loop[i]];
      if (!directed.insert({loop[i], loop[(i + 1) % loop.size()]}).second)
        internal_fail("make_block(): a directed edge appears twice");
    }
  for (const auto& e : directed)
    if (!directed.count({e.second, e.first})) internal_fail("make_block(): an edge without its twin");
  for (int v : valence)
    if (v < 3) internal_fail("make_block(): a vertex on fewer than 3 faces");

  mass_properties(b);

  // Cross-check against CGAL's own exact measures on the triangulated hull.
  if (exact_q(PMP::volume(m)) != b.volume) internal_fail("PMP::volume disagrees with the tetrahedron sum");
  if (exact_p3(PMP::centroid(m)) != b.centroid) internal_fail("PMP::centroid disagrees with the tetrahedron sum");
  if (hull_out) *hull_out = std::move(m);
  return b;
}

// ---------------------------------------------------------------------------------------------
// Output

static ojson exact_f64(const Q& q) {
  ojson o;
  o["exact"] = q_str(q);
  o["f64"] = q_f64(q);
  return o;
}

static ojson vec_json(const P3& p) {
  ojson o;
  o["exact"] = ojson::array({q_str(p[0]), q_str(p[1]), q_str(p[2])});
  o["f64"] = ojson::array({q_f64(p[0]), q_f64(p[1]), q_f64(p[2])});
  return o;
}

// A block's vertices, faces (plane, loop and, when `origin` is given, the face's origin), volume
// and centroid.
static ojson shape_json(const Block& b, const std::vector<std::string>* origin) {
  ojson o;
  ojson vs = ojson::array();
  for (const P3& p : b.vertices) vs.push_back(vec_json(p));
  o["vertices"] = vs;
  ojson fs = ojson::array();
  for (size_t f = 0; f < b.loops.size(); ++f) {
    ojson face;
    face["plane"] = ojson::array();
    for (const Z& z : b.face_planes[f]) face["plane"].push_back(z.str());
    face["loop"] = b.loops[f];
    if (origin) face["origin"] = (*origin)[f];
    fs.push_back(face);
  }
  o["faces"] = fs;
  o["volume"] = exact_f64(b.volume);
  o["centroid"] = vec_json(b.centroid);
  return o;
}

static ojson block_json(const Block& b) {
  ojson o = shape_json(b, nullptr);
  ojson ie = ojson::array(), i64 = ojson::array();
  for (int r = 0; r < 3; ++r) {
    ie.push_back(ojson::array({q_str(b.inertia[r][0]), q_str(b.inertia[r][1]), q_str(b.inertia[r][2])}));
    i64.push_back(ojson::array({q_f64(b.inertia[r][0]), q_f64(b.inertia[r][1]), q_f64(b.inertia[r][2])}));
  }
  o["inertia"]["exact"] = ie;
  o["inertia"]["f64"] = i64;
  return o;
}

// A value is written on one line when that line stays short; otherwise objects take one key per
// line and arrays one element per line. Deterministic, so re-runs give identical bytes.
static void write_json(std::string& out, const ojson& j, int indent) {
  std::string flat = j.dump();
  if (!j.is_structured() || j.empty() || flat.size() + size_t(indent) <= 100) {
    out += flat;
    return;
  }
  std::string pad(size_t(indent + 2), ' ');
  bool obj = j.is_object();
  out += obj ? "{\n" : "[\n";
  bool first = true;
  for (auto it = j.begin(); it != j.end(); ++it) {
    if (!first) out += ",\n";
    first = false;
    out += pad;
    if (obj) out += json(it.key()).dump() + ": ";
    write_json(out, it.value(), indent + 2);
  }
  out += "\n" + std::string(size_t(indent), ' ') + (obj ? "}" : "]");
}

// ---------------------------------------------------------------------------------------------
// Ops

static ojson result_head(const Case& c, const char* status) {
  ojson r;
  r["id"] = c.id;
  r["op"] = c.op;
  r["status"] = status;
  return r;
}

static ojson op_hull(const Case& c) {
  std::vector<P3> pts = distinct(c.points);
  if (!full_dimensional(to_points(pts))) return result_head(c, "degenerate");
  ojson r = result_head(c, "ok");
  r["polyhedron"] = block_json(make_block(pts));
  return r;
}

// The outcome of one exact LP, copied out while the program is alive (the solution object reads
// the program's data lazily: using it after the Quadratic_program is destroyed crashes).
struct LpResult {
  enum Status { OPTIMAL, INFEASIBLE, UNBOUNDED } status;
  std::vector<Q> x;  // the optimal point, when OPTIMAL
};

// Exact LP over x, y, z (and t when with_t) subject to a x + b y + c z + d (+ t) <= 0, t <= 1.
// Minimises obj . (x, y, z, t).
static LpResult solve_lp(const std::vector<Pl>& planes, const std::array<int, 4>& obj, bool with_t) {
  typedef CGAL::Gmpq G;
  CGAL::Quadratic_program<G> lp(CGAL::SMALLER, false, G(0), false, G(0));  // free variables
  int nv = with_t ? 4 : 3;
  for (size_t i = 0; i < planes.size(); ++i) {
    for (int j = 0; j < 3; ++j) lp.set_a(j, int(i), to_gmpq(planes[i][j]));
    if (with_t) lp.set_a(3, int(i), G(1));
    lp.set_b(int(i), to_gmpq(Q(-planes[i][3])));
  }
  for (int j = 0; j < nv; ++j) lp.set_c(j, G(obj[j]));
  if (with_t) lp.set_u(3, true, G(1));
  CGAL::Quadratic_program_options options;
  options.set_auto_validation(true);
  CGAL::Quadratic_program_solution<G> s = CGAL::solve_linear_program(lp, G(), options);
  if (!s.is_valid()) internal_fail("QP solver: solution failed its own validation");
  LpResult r;
  if (s.is_infeasible()) {
    r.status = LpResult::INFEASIBLE;
  } else if (s.is_unbounded()) {
    r.status = LpResult::UNBOUNDED;
  } else if (s.is_optimal()) {
    r.status = LpResult::OPTIMAL;
    Q den = from_gmpq(s.variables_common_denominator());
    for (auto it = s.variable_numerators_begin(); it != s.variable_numerators_end(); ++it)
      r.x.push_back(Q(from_gmpq(*it) / den));
    if (int(r.x.size()) != nv) internal_fail("QP solver: unexpected number of variables");
  } else {
    internal_fail("QP solver: no status");
  }
  return r;
}

// |signed volume| of a closed polygon mesh with planar faces: a fan of each face from its first
// vertex, tetrahedra with apex at the origin, exact. Independent of the re-hull in make_block
// (zero-area fan triangles of duplicated vertices contribute 0).
static Q polygon_mesh_volume(const Mesh& m) {
  Q vol6 = 0;
  for (Mesh::Face_index f : m.faces()) {
    std::vector<P3> vs;
    for (Mesh::Vertex_index v : m.vertices_around_face(m.halfedge(f))) vs.push_back(exact_p3(m.point(v)));
    const P3& u = vs[0];
    for (size_t i = 1; i + 1 < vs.size(); ++i) {
      const P3 &v = vs[i], &w = vs[i + 1];
      vol6 += u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
              u[2] * (v[0] * w[1] - v[1] * w[0]);
    }
  }
  return Q(abs(vol6) / 6);
}

// The block of the intersection of the half-spaces pl <= 0 (no zero normals), given a point
// strictly inside every one of them: halfspace_intersection_3, then the distinct vertices hulled
// again. Checks: the point is strictly inside; every vertex satisfies every plane; the mesh's own
// volume equals the block's (make_block also checks PMP::volume / PMP::centroid of the re-hull).
static Block intersection_block(const std::vector<Pl>& planes, const P3& inside) {
  std::vector<Plane> cplanes;
  for (const Pl& p : planes) {
    if (eval_plane(p, inside) >= 0) internal_fail("LP point not strictly inside");
    cplanes.push_back(Plane(FT(p[0]), FT(p[1]), FT(p[2]), FT(p[3])));
  }
  Mesh m;
  CGAL::halfspace_intersection_3(cplanes.begin(), cplanes.end(), m,
                                 boost::make_optional(to_point(inside)));
  // Vertices where more than 3 planes meet come out duplicated: hull the distinct points again.
  std::vector<P3> pts = face_points(m);
  for (const P3& p : pts)
    for (const Pl& pl : planes)
      if (eval_plane(pl, p) > 0) internal_fail("halfspace_intersection_3: vertex outside a plane");
  if (!full_dimensional(to_points(pts))) internal_fail("halfspace_intersection_3: flat result of a thick set");
  Block b = make_block(pts);
  if (polygon_mesh_volume(m) != b.volume)
    internal_fail("halfspace_intersection_3: the mesh's volume differs from the block's");
  return b;
}

static ojson op_halfspaces(const Case& c) {
  std::vector<Pl> planes;
  for (const Pl& p : c.planes) {
    if (p[0] == 0 && p[1] == 0 && p[2] == 0) {
      if (p[3] > 0) return result_head(c, "empty");
      continue;  // 0 x + d <= 0 with d <= 0 keeps everything
    }
    planes.push_back(p);
  }
  if (planes.empty()) return result_head(c, "unbounded");  // all of space

  // (1) feasibility
  if (solve_lp(planes, {0, 0, 0, 0}, false).status == LpResult::INFEASIBLE)
    return result_head(c, "empty");
  // (2) boundedness: min and max of x, y, z
  for (int j = 0; j < 3; ++j)
    for (int sgn : {1, -1}) {
      std::array<int, 4> obj{0, 0, 0, 0};
      obj[j] = sgn;
      LpResult r = solve_lp(planes, obj, false);
      if (r.status == LpResult::UNBOUNDED) return result_head(c, "unbounded");
      if (r.status != LpResult::OPTIMAL) internal_fail("QP solver: a feasible LP is not optimal");
    }
  // (3) thickness: max t with a x + b y + c z + d + t <= 0, t <= 1
  LpResult thick = solve_lp(planes, {0, 0, 0, -1}, true);
  if (thick.status != LpResult::OPTIMAL) internal_fail("QP solver: thickness LP not optimal");
  const std::vector<Q>& xs = thick.x;
  if (xs[3] < 0) internal_fail("QP solver: negative thickness of a feasible set");
  if (xs[3] == 0) return result_head(c, "degenerate");

  P3 inside{xs[0], xs[1], xs[2]};
  ojson r = result_head(c, "ok");
  r["polyhedron"] = block_json(intersection_block(planes, inside));
  return r;
}

// One piece of a clip: PMP::clip of a copy of the hull mesh, keeping the side pl <= 0, then the
// hull of the piece's distinct vertices. Cross-checked against the candidate points computed
// directly (kept hull vertices and edge/plane crossings), which must have the same hull.
static ojson clip_piece(const Mesh& hull, const Pl& pl) {
  Mesh piece = hull;
  Plane cp{FT(pl[0]), FT(pl[1]), FT(pl[2]), FT(pl[3])};
  PMP::clip(piece, cp, CGAL::parameters::clip_volume(true));
  std::vector<P3> pts = face_points(piece);

  std::vector<P3> cand;
  std::map<Mesh::Vertex_index, Q> sv;
  for (Mesh::Vertex_index v : hull.vertices()) {
    P3 p = exact_p3(hull.point(v));
    sv[v] = eval_plane(pl, p);
    if (sv[v] <= 0) cand.push_back(p);
  }
  for (Mesh::Edge_index e : hull.edges()) {
    Mesh::Vertex_index u = hull.vertex(e, 0), w = hull.vertex(e, 1);
    const Q &su = sv[u], &sw = sv[w];
    if ((su < 0 && sw > 0) || (su > 0 && sw < 0)) {
      P3 pu = exact_p3(hull.point(u)), pw = exact_p3(hull.point(w));
      Q t = Q(su / (su - sw));
      cand.push_back(P3{Q(pu[0] + t * (pw[0] - pu[0])), Q(pu[1] + t * (pw[1] - pu[1])),
                        Q(pu[2] + t * (pw[2] - pu[2]))});
    }
  }
  cand = distinct(cand);

  bool solid = full_dimensional(to_points(pts));
  if (solid != full_dimensional(to_points(cand)))
    internal_fail("PMP::clip: piece solidity disagrees with the direct computation");
  if (!solid) return nullptr;  // empty, or zero volume (e.g. clipped by its own face plane)
  Block b = make_block(pts);
  for (const P3& v : b.vertices)
    if (!std::binary_search(cand.begin(), cand.end(), v))
      internal_fail("PMP::clip: a piece vertex that is not a kept vertex or an edge crossing");
  for (const P3& p : cand)
    for (size_t f = 0; f < b.face_planes.size(); ++f) {
      const auto& z = b.face_planes[f];
      Pl fp{Q(z[0]), Q(z[1]), Q(z[2]), Q(z[3])};
      if (eval_plane(fp, p) > 0) internal_fail("PMP::clip: a candidate point outside the piece");
    }
  return block_json(b);
}

static ojson op_clip(const Case& c) {
  std::vector<P3> pts = distinct(c.points);
  std::vector<Point> cp = to_points(pts);
  if (!full_dimensional(cp)) return result_head(c, "degenerate");
  Mesh hull;
  CGAL::convex_hull_3(cp.begin(), cp.end(), hull);
  Pl opposite{Q(-c.plane[0]), Q(-c.plane[1]), Q(-c.plane[2]), Q(-c.plane[3])};
  ojson r = result_head(c, "ok");
  r["below"] = clip_piece(hull, c.plane);
  r["above"] = clip_piece(hull, opposite);
  return r;
}

// ---------------------------------------------------------------------------------------------
// Op contact
//
// Status by one exact LP (max t subject to every face inequality of A and of B with + t, t <= 1:
// t* < 0 separated, t* = 0 touching, t* > 0 overlap), geometry by the Nef product A * B (exact,
// keeps flat and point results), both cross-checked against a direct computation of A ∩ B's
// corners and, for separated / touching, against a (weakly) separating plane among the face and
// edge-pair candidates.

struct Grain {
  Block blk;                               // the canonical hull (as the hull op writes it)
  Mesh hull;                               // its triangulated hull mesh (convex_hull_3)
  std::vector<Pl> planes;                  // face planes, primitive outward, as rationals
  std::set<std::array<Z, 4>> plane_set;    // the same, as primitive integer vectors
  std::vector<std::pair<int, int>> edges;  // canonical vertex index pairs, smaller first, sorted
};

static Pl to_pl(const std::array<Z, 4>& z) { return Pl{Q(z[0]), Q(z[1]), Q(z[2]), Q(z[3])}; }

static Grain make_grain(const std::vector<P3>& pts) {
  Grain g;
  g.blk = make_block(pts, &g.hull);
  for (const auto& z : g.blk.face_planes) {
    g.planes.push_back(to_pl(z));
    g.plane_set.insert(z);
  }
  std::set<std::pair<int, int>> es;
  for (const auto& loop : g.blk.loops)
    for (size_t i = 0; i < loop.size(); ++i) {
      int u = loop[i], w = loop[(i + 1) % loop.size()];
      es.insert({std::min(u, w), std::max(u, w)});
    }
  g.edges.assign(es.begin(), es.end());
  return g;
}

static P3 sub3(const P3& a, const P3& b) { return P3{Q(a[0] - b[0]), Q(a[1] - b[1]), Q(a[2] - b[2])}; }
static P3 cross3(const P3& a, const P3& b) {
  return P3{Q(a[1] * b[2] - a[2] * b[1]), Q(a[2] * b[0] - a[0] * b[2]), Q(a[0] * b[1] - a[1] * b[0])};
}
static Q dot3(const P3& a, const P3& b) { return Q(a[0] * b[0] + a[1] * b[1] + a[2] * b[2]); }
static bool is_zero3(const P3& a) { return a[0] == 0 && a[1] == 0 && a[2] == 0; }

static bool inside_all(const std::vector<Pl>& planes, const P3& p) {
  for (const Pl& pl : planes)
    if (eval_plane(pl, p) > 0) return false;
  return true;
}

// Hint indices refer to the canonical hulls: checked here, where they exist. Never changes output.
static void check_hint(const Case& c, const Grain& A, const Grain& B) {
  const Hint& h = c.hint;
  if (!h.present) return;
  auto bad = [&](const std::string& field, const std::string& msg) {
    throw BadInput("case " + qid(c.id) + ": field hint." + field + ": " + msg);
  };
  if (h.kind == "face_a" || h.kind == "face_b") {
    const Grain& g = h.kind == "face_a" ? A : B;
    if (h.face >= long(g.blk.loops.size()))
      bad("face", "index " + std::to_string(h.face) + " out of range (" + (h.kind == "face_a" ? "A" : "B") +
                      " has " + std::to_string(g.blk.loops.size()) + " faces)");
    return;
  }
  auto edge_dir = [&](const Grain& g, const std::array<long, 2>& e, const char* field, const char* name) {
    long nv = long(g.blk.vertices.size());
    if (e[1] >= nv)
      bad(field, std::string("vertex index out of range (") + name + " has " + std::to_string(nv) + " vertices)");
    if (!std::binary_search(g.edges.begin(), g.edges.end(), std::make_pair(int(e[0]), int(e[1]))))
      bad(field, std::string("not an edge of ") + name + "'s canonical hull");
    return sub3(g.blk.vertices[size_t(e[1])], g.blk.vertices[size_t(e[0])]);
  };
  P3 da = edge_dir(A, h.ea, "edge_a", "A"), db = edge_dir(B, h.eb, "edge_b", "B");
  if (is_zero3(cross3(da, db))) bad("edge_b", "parallel to edge_a");
}

// A superset of the corners of A ∩ B, inside A ∩ B: vertices of each grain inside the other, and the
// crossings of each grain's edges with the other's face planes that lie inside the other. (A corner
// of A ∩ B is a vertex of A or B, or lies in the relative interior of an edge of one grain and on a
// face plane of the other that the edge crosses transversally.)
static std::vector<P3> direct_corner_candidates(const Grain& A, const Grain& B) {
  std::vector<P3> out;
  for (const P3& v : A.blk.vertices)
    if (inside_all(B.planes, v)) out.push_back(v);
  for (const P3& v : B.blk.vertices)
    if (inside_all(A.planes, v)) out.push_back(v);
  auto crossings = [&](const Grain& E, const Grain& F) {
    for (const auto& [i, j] : E.edges) {
      const P3 &p = E.blk.vertices[size_t(i)], &q = E.blk.vertices[size_t(j)];
      for (const Pl& pl : F.planes) {
        Q sp = eval_plane(pl, p), sq = eval_plane(pl, q);
        if ((sp < 0 && sq > 0) || (sp > 0 && sq < 0)) {
          Q t = Q(sp / (sp - sq));
          P3 x{Q(p[0] + t * (q[0] - p[0])), Q(p[1] + t * (q[1] - p[1])), Q(p[2] + t * (q[2] - p[2]))};
          if (inside_all(F.planes, x)) out.push_back(x);
        }
      }
    }
  };
  crossings(A, B);
  crossings(B, A);
  return distinct(out);
}

// The corners of a convex set of zero volume, given distinct sorted points that include its extreme
// points and lie in it: one point (vertex), the two ends of a segment (edge: along a line the
// lexicographic order is monotone, so they are the first and last point), or the strict 2D hull of
// a planar set (face). Sorted lexicographically.
static std::vector<P3> flat_corners(const std::vector<P3>& pts, std::string& kind) {
  if (pts.empty()) internal_fail("flat_corners(): no points");
  if (pts.size() == 1) {
    kind = "vertex";
    return pts;
  }
  const P3& p0 = pts[0];
  P3 d1 = sub3(pts[1], p0);
  P3 n{Q(0), Q(0), Q(0)};
  for (size_t j = 2; j < pts.size() && is_zero3(n); ++j) n = cross3(d1, sub3(pts[j], p0));
  if (is_zero3(n)) {
    kind = "edge";
    return {pts.front(), pts.back()};
  }
  for (const P3& p : pts)
    if (dot3(n, sub3(p, p0)) != 0) internal_fail("flat_corners(): a zero-volume set that is not planar");
  int k = n[0] != 0 ? 0 : n[1] != 0 ? 1 : 2;
  std::vector<std::pair<std::array<Q, 2>, int>> proj;
  for (size_t i = 0; i < pts.size(); ++i) proj.push_back({{pts[i][(k + 1) % 3], pts[i][(k + 2) % 3]}, int(i)});
  std::vector<P3> out;
  for (int i : hull_2d(proj)) out.push_back(pts[size_t(i)]);
  std::sort(out.begin(), out.end());
  kind = "face";
  return out;
}

// Some plane among A's face planes, B's (opposite) face planes and the planes through an edge of A
// with normal (A's edge) x (B's edge) that has A on its closed negative side and B on its closed
// positive side (strict: and one grain strictly off it). Exists iff A, B have disjoint interiors
// (disjoint, when strict): separating axis theorem on the facets of B - A.
static bool find_separator(const Grain& A, const Grain& B, bool strict, Pl& out) {
  auto test = [&](const Pl& pl) {
    int amax = -1, bmin = 1;
    for (const P3& v : A.blk.vertices) amax = std::max(amax, int(CGAL::sign(eval_plane(pl, v))));
    if (amax > 0) return false;
    for (const P3& v : B.blk.vertices) bmin = std::min(bmin, int(CGAL::sign(eval_plane(pl, v))));
    if (bmin < 0) return false;
    return !strict || amax < 0 || bmin > 0;
  };
  for (const Pl& pl : A.planes)
    if (test(pl)) {
      out = pl;
      return true;
    }
  for (const Pl& pl : B.planes) {
    Pl o{Q(-pl[0]), Q(-pl[1]), Q(-pl[2]), Q(-pl[3])};
    if (test(o)) {
      out = o;
      return true;
    }
  }
  for (const auto& [i, i2] : A.edges)
    for (const auto& [j, j2] : B.edges) {
      const P3& pa = A.blk.vertices[size_t(i)];
      P3 n = cross3(sub3(A.blk.vertices[size_t(i2)], pa), sub3(B.blk.vertices[size_t(j2)], B.blk.vertices[size_t(j)]));
      if (is_zero3(n)) continue;
      Pl pl{n[0], n[1], n[2], Q(-dot3(n, pa))};
      bool pos = false, neg = false;
      for (const P3& v : A.blk.vertices) {
        int s = CGAL::sign(eval_plane(pl, v));
        pos = pos || s > 0;
        neg = neg || s < 0;
      }
      if (pos && neg) continue;
      if (pos)
        for (Q& x : pl) x = Q(-x);
      if (test(pl)) {
        out = pl;
        return true;
      }
    }
  return false;
}

static ojson intersection_json(const Block& b, const std::vector<std::string>& origin) {
  return shape_json(b, &origin);
}

static ojson op_contact(const Case& c) {
  std::vector<P3> pa = distinct(c.a), pb = distinct(c.b);
  if (!full_dimensional(to_points(pa)) || !full_dimensional(to_points(pb))) return result_head(c, "degenerate");
  Grain A = make_grain(pa), B = make_grain(pb);
  check_hint(c, A, B);

  // (1) Status: the exact LP. t is bounded by t <= 1 and always feasible (t -> -inf), so optimal.
  std::vector<Pl> both = A.planes;
  both.insert(both.end(), B.planes.begin(), B.planes.end());
  LpResult lp = solve_lp(both, {0, 0, 0, -1}, true);
  if (lp.status != LpResult::OPTIMAL) internal_fail("QP solver: contact LP not optimal");
  int status = CGAL::sign(lp.x[3]);  // -1 separated, 0 touching, 1 overlap

  // (2) Geometry: the Nef product (exact; a touching contact gives a flat, segment or point result).
  Nef na(A.hull), nb(B.hull);
  Nef ni = na * nb;
  std::vector<P3> np;
  for (auto v = ni.vertices_begin(); v != ni.vertices_end(); ++v) np.push_back(exact_p3(v->point()));
  np = distinct(np);

  // (3) Cross-check: the direct corner candidates.
  std::vector<P3> cand = direct_corner_candidates(A, B);

  if (status < 0) {
    if (!ni.is_empty() || !np.empty()) internal_fail("Nef: a non-empty intersection where the LP says separated");
    if (!cand.empty()) internal_fail("a common point of separated grains (direct computation)");
    Pl sep;
    if (!find_separator(A, B, true, sep)) internal_fail("separated by the LP, but no candidate plane separates strictly");
    return result_head(c, "separated");
  }
  if (np.empty() || ni.is_empty()) internal_fail("Nef: an empty intersection where the LP says non-empty");
  for (const P3& p : np)
    if (!inside_all(A.planes, p) || !inside_all(B.planes, p)) internal_fail("Nef: a vertex of A * B outside A or B");
  bool solid = full_dimensional(to_points(np));
  if (solid != (status > 0)) internal_fail("Nef: the solidity of A * B disagrees with the LP");
  if (full_dimensional(to_points(cand)) != solid)
    internal_fail("direct computation: the solidity of A ∩ B disagrees with the LP");

  if (status == 0) {
    std::string kind, kind2;
    std::vector<P3> corners = flat_corners(np, kind);
    if (flat_corners(cand, kind2) != corners) internal_fail("touching set: Nef and the direct computation disagree");
    Pl sep;
    if (!find_separator(A, B, false, sep)) internal_fail("touching by the LP, but no candidate plane separates weakly");
    for (const P3& p : corners)
      if (eval_plane(sep, p) != 0) internal_fail("touching set: a corner off the supporting plane");
    ojson r = result_head(c, "touching");
    ojson pts = ojson::array();
    for (const P3& p : corners) pts.push_back(vec_json(p));
    r["touching"]["kind"] = kind;
    r["touching"]["points"] = pts;
    return r;
  }

  Block I = make_block(np);  // also checks volume and centroid against PMP on its own hull mesh
  for (const P3& v : I.vertices)
    if (!std::binary_search(cand.begin(), cand.end(), v))
      internal_fail("intersection: a vertex that the direct computation does not produce");
  std::vector<Pl> iplanes;
  for (const auto& z : I.face_planes) iplanes.push_back(to_pl(z));
  for (const P3& p : cand)
    if (!inside_all(iplanes, p)) internal_fail("intersection: a direct corner candidate outside it");
  P3 lp_point{lp.x[0], lp.x[1], lp.x[2]};
  for (const Pl& pl : iplanes)
    if (eval_plane(pl, lp_point) >= 0) internal_fail("intersection: the LP's interior point is not strictly inside");
  Mesh nm;
  CGAL::convert_nef_polyhedron_to_polygon_mesh(ni, nm, true);
  if (exact_q(PMP::volume(nm)) != I.volume) internal_fail("intersection: PMP::volume of the Nef result disagrees");
  if (exact_p3(PMP::centroid(nm)) != I.centroid) internal_fail("intersection: PMP::centroid of the Nef result disagrees");
  std::vector<std::string> origin;
  for (const auto& z : I.face_planes) {
    bool ia = A.plane_set.count(z) > 0, ib = B.plane_set.count(z) > 0;
    if (!ia && !ib) internal_fail("intersection: a face plane that is neither A's nor B's");
    origin.push_back(ia && ib ? "AB" : ia ? "A" : "B");
  }
  ojson r = result_head(c, "overlap");
  r["intersection"] = intersection_json(I, origin);
  r["contact_point"] = vec_json(I.centroid);
  return r;
}

// voronoi_cell: the box planes and the bisectors 2 (p_j - p_i) . x - (|p_j|^2 - |p_i|^2) <= 0.
// Interior point: the nucleus itself when strictly inside the box (every bisector is
// -|p_j - p_i|^2 < 0 there); otherwise one exact LP, max t subject to pl(x) + t <= 0 for every
// plane and t <= 1 (always feasible and bounded): t* < 0 empty, t* = 0 degenerate, t* > 0 its x*.
static ojson op_voronoi_cell(const Case& c) {
  const std::vector<P3>& nuc = c.points;
  size_t i = size_t(c.index);
  const P3& p = nuc[i];
  for (size_t j = 0; j < nuc.size(); ++j)
    if (j != i && nuc[j] == p) {
      ojson r = result_head(c, "error");
      r["error"] = "nuclei " + std::to_string(i) + " and " + std::to_string(j) + " coincide: the cell is undefined";
      return r;
    }
  std::vector<Pl> planes;
  for (int k = 0; k < 3; ++k) {
    Pl hi{Q(0), Q(0), Q(0), Q(-c.box_hi[k])};
    hi[k] = 1;
    Pl lo{Q(0), Q(0), Q(0), Q(c.box_lo[k])};
    lo[k] = -1;
    planes.push_back(hi);
    planes.push_back(lo);
  }
  Q pp = dot3(p, p);
  std::vector<Pl> bis;
  for (size_t j = 0; j < nuc.size(); ++j) {
    if (j == i) continue;
    const P3& q = nuc[j];
    bis.push_back(Pl{Q(2 * (q[0] - p[0])), Q(2 * (q[1] - p[1])), Q(2 * (q[2] - p[2])), Q(pp - dot3(q, q))});
  }
  std::sort(bis.begin(), bis.end());  // repeated nuclei j give the same plane
  bis.erase(std::unique(bis.begin(), bis.end()), bis.end());
  planes.insert(planes.end(), bis.begin(), bis.end());

  bool strictly_inside = true;
  for (int k = 0; k < 3; ++k)
    if (!(c.box_lo[k] < p[k] && p[k] < c.box_hi[k])) strictly_inside = false;
  P3 inside = p;
  if (!strictly_inside) {
    LpResult lp = solve_lp(planes, {0, 0, 0, -1}, true);
    if (lp.status != LpResult::OPTIMAL) internal_fail("QP solver: voronoi_cell LP not optimal");
    int t = CGAL::sign(lp.x[3]);
    if (t < 0) return result_head(c, "empty");
    if (t == 0) return result_head(c, "degenerate");
    inside = P3{lp.x[0], lp.x[1], lp.x[2]};
  }
  ojson r = result_head(c, "ok");
  r["polyhedron"] = block_json(intersection_block(planes, inside));
  return r;
}

static ojson evaluate(const Case& c) {
  try {
    if (c.op == "hull" || c.op == "mass") return op_hull(c);
    if (c.op == "halfspaces") return op_halfspaces(c);
    if (c.op == "clip") return op_clip(c);
    if (c.op == "contact") return op_contact(c);
    if (c.op == "voronoi_cell") return op_voronoi_cell(c);
  } catch (const Internal& e) {
    throw Internal("case " + qid(c.id) + ": " + e.what());
  } catch (const CGAL::Failure_exception& e) {
    throw Internal("case " + qid(c.id) + ": CGAL failure: " + e.what());
  }
  throw Internal("case " + qid(c.id) + ": unknown op");
}

// ---------------------------------------------------------------------------------------------
// Driver

static json read_cases_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(path + ": cannot read");
  std::stringstream ss;
  ss << in.rdbuf();
  json doc;
  try {
    doc = json::parse(ss.str());
  } catch (const json::exception& e) {
    throw BadInput(path + ": not valid JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("format") || doc["format"] != "polyoracle-cases/1")
    throw BadInput(path + ": field format: expected \"polyoracle-cases/1\"");
  if (!doc.contains("cases") || !doc["cases"].is_array())
    throw BadInput(path + ": field cases: expected an array");
  return doc;
}

static void write_atomically(const std::string& path, const std::string& text) {
  std::string tmp = path + ".tmp." + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) internal_fail("cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) internal_fail("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    internal_fail("cannot rename " + tmp + " to " + path);
  }
}

// --contact-methods: for every `contact` case whose status is overlap, the mean time of (a) the Nef
// product of the two hull meshes, converted back to a triangle mesh, and (b) PMP's corefinement of
// copies of them (copied outside the timer), each including the exact PMP::volume of the result.
// Both volumes must equal the oracle's intersection volume.
static void contact_methods(const std::vector<Case>& cases, long repeats) {
  for (const Case& c : cases) {
    if (c.op != "contact") continue;
    ojson r = evaluate(c);
    if (r["status"] != "overlap") continue;
    const std::string expected = r["intersection"]["volume"]["exact"].get<std::string>();
    Grain A = make_grain(distinct(c.a)), B = make_grain(distinct(c.b));
    double t_nef = 0, t_core = 0;
    for (long k = 0; k < repeats; ++k) {
      auto t0 = std::chrono::steady_clock::now();
      Nef na(A.hull), nb(B.hull);
      Nef ni = na * nb;
      Mesh m;
      CGAL::convert_nef_polyhedron_to_polygon_mesh(ni, m, true);
      Q v_nef = exact_q(PMP::volume(m));
      auto t1 = std::chrono::steady_clock::now();
      Mesh ca = A.hull, cb = B.hull, out;
      auto t2 = std::chrono::steady_clock::now();
      bool ok = PMP::corefine_and_compute_intersection(ca, cb, out);
      Q v_core = ok ? exact_q(PMP::volume(out)) : Q(-1);
      auto t3 = std::chrono::steady_clock::now();
      t_nef += std::chrono::duration<double>(t1 - t0).count();
      t_core += std::chrono::duration<double>(t3 - t2).count();
      if (!ok) internal_fail("case " + qid(c.id) + ": corefine_and_compute_intersection failed");
      if (q_str(v_nef) != expected || q_str(v_core) != expected)
        internal_fail("case " + qid(c.id) + ": Nef / corefinement volume differs from the oracle's");
    }
    std::printf("%s\t%.6e\t%.6e\n", c.id.c_str(), t_nef / double(repeats), t_core / double(repeats));
    std::fflush(stdout);
  }
}

static int usage() {
  std::cerr << "usage: oracle CASES.json [-o RESULTS.json]\n"
               "       oracle --time-repeats N CASES.json\n"
               "       oracle --contact-methods N CASES.json\n";
  return 2;
}

int main(int argc, char** argv) {
  std::string cases_path, out_path;
  long repeats = 0, methods = 0;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-o" && i + 1 < argc) {
      out_path = argv[++i];
    } else if (a == "--time-repeats" && i + 1 < argc) {
      char* end = nullptr;
      repeats = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || repeats < 1) return usage();
    } else if (a == "--contact-methods" && i + 1 < argc) {
      char* end = nullptr;
      methods = std::strtol(argv[++i], &end, 10);
      if (*end != '\0' || methods < 1) return usage();
    } else if (!a.empty() && a[0] != '-' && cases_path.empty()) {
      cases_path = a;
    } else {
      return usage();
    }
  }
  if (cases_path.empty() || ((repeats > 0 || methods > 0) && !out_path.empty()) || (repeats > 0 && methods > 0))
    return usage();

  try {
    json doc = read_cases_file(cases_path);
    const json& jc = doc["cases"];
    std::vector<Case> cases;
    std::set<std::string> ids;
    for (size_t i = 0; i < jc.size(); ++i) {
      cases.push_back(parse_case(jc[i], i));
      if (!ids.insert(cases.back().id).second)
        throw BadInput("case " + qid(cases.back().id) + ": field id: not unique in the file");
    }

    if (methods > 0) {
      contact_methods(cases, methods);
      return 0;
    }
    if (repeats > 0) {
      for (size_t i = 0; i < jc.size(); ++i) {
        auto t0 = std::chrono::steady_clock::now();
        size_t sink = 0;
        for (long r = 0; r < repeats; ++r) {
          Case c = parse_case(jc[i], i);
          std::string text;
          write_json(text, evaluate(c), 0);
          sink += text.size();
        }
        auto t1 = std::chrono::steady_clock::now();
        double mean = std::chrono::duration<double>(t1 - t0).count() / double(repeats);
        if (sink == 0) return 1;
        std::printf("%s\t%.6e\n", cases[i].id.c_str(), mean);
        std::fflush(stdout);
      }
      return 0;
    }

    ojson results = ojson::array();
    for (const Case& c : cases) results.push_back(evaluate(c));
    ojson top;
    top["format"] = "polyoracle-results/1";
    top["results"] = results;
    std::string text;
    write_json(text, top, 0);
    text += "\n";
    if (out_path.empty()) {
      std::cout << text;
      std::cout.flush();
      if (!std::cout) return 1;
    } else {
      write_atomically(out_path, text);
    }
    return 0;
  } catch (const BadInput& e) {
    std::cerr << "oracle: bad input: " << e.what() << "\n";
    return 2;
  } catch (const Internal& e) {
    std::cerr << "oracle: internal failure: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "oracle: internal failure: " << e.what() << "\n";
    return 1;
  }
}
