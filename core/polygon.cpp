#include "core/polygon.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/mesh_readers.h"

namespace dg {

namespace {

constexpr size_t kMaxPolygonVertices = 100'000;

std::string point(const Vec2& p) {
  char buf[80];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g)", p.x(), p.y());
  return buf;
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Twice the signed area (> 0: counter-clockwise).
double signedArea2(const std::vector<Vec2>& v) {
  double a = 0;
  for (size_t k = 0; k < v.size(); ++k) a += cross(v[k], v[(k + 1) % v.size()]);
  return a;
}

// Distance between segments ab and cd (0 when they cross or touch).
double segmentDistance(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto side = [](const Vec2& p, const Vec2& q, const Vec2& r) { return cross(q - p, r - p); };
  const double d1 = side(a, b, c), d2 = side(a, b, d), d3 = side(c, d, a), d4 = side(c, d, b);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0;
  auto toSegment = [](const Vec2& p, const Vec2& q, const Vec2& r) {  // from r to segment pq
    const Vec2 e = q - p;
    const double t = e.squaredNorm() > 0 ? std::clamp((r - p).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p + t * e - r).norm();
  };
  return std::min({toSegment(a, b, c), toSegment(a, b, d), toSegment(c, d, a), toSegment(c, d, b)});
}

// The prism's half height and the polygon's bounding-box diagonal.
double diagonalOf(const std::vector<Vec2>& v) {
  Vec2 lo = v[0], hi = v[0];
  for (const Vec2& p : v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  return (hi - lo).norm();
}

// Cap triangles of the polygon, counter-clockwise seen from +z (indices into the vertices).
std::vector<std::array<int, 3>> capTriangles(const std::vector<Vec2>& v) {
  std::vector<Vec3> pos;
  for (const Vec2& p : v) pos.emplace_back(p.x(), p.y(), 0.0);
  std::vector<int> ring(v.size());
  for (size_t k = 0; k < v.size(); ++k) ring[k] = int(k);
  if (signedArea2(v) < 0) std::reverse(ring.begin(), ring.end());
  std::vector<std::array<int, 3>> out;
  triangulatePolygon(pos, ring, out);
  return out;
}

}  // namespace

bool isPolygonFile(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".poly";
}

Polygon readPolygon(const std::string& path) {
  std::istringstream in(readRegularFile(path, 64u << 20, "polygon file"));
  Polygon poly;
  poly.source = path;
  std::vector<int> line_of;  // the file line of each vertex
  std::vector<std::string> given;  // the name on each vertex line ("" when none)
  DecimalDigits digits;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::vector<std::string> w;
    for (std::string t; words >> t;) w.push_back(t);
    if (w.empty()) continue;
    const std::string at = "line " + std::to_string(line_no) + ": ";
    if (w.size() < 2 || w.size() > 3)
      throw Error(path, at + "expected 'x y [NAME]', found " + std::to_string(w.size()) + " word(s)");
    Vec2 p;
    for (int k = 0; k < 2; ++k) {
      const std::string& t = w[size_t(k)];
      const char* b = t.data();
      const char* e = t.data() + t.size();
      if (b < e && *b == '+') ++b;
      double v = 0;
      const auto r = std::from_chars(b, e, v);
      if (r.ec == std::errc::result_out_of_range || (r.ec == std::errc() && r.ptr == e && !std::isfinite(v)))
        throw Error(path, at + "'" + t.substr(0, 40) + "' is not a finite number");
      if (r.ec != std::errc() || r.ptr != e) throw Error(path, at + "'" + t.substr(0, 40) + "' is not a number");
      digits.add(t.data(), e);
      p[k] = v;
    }
    if (w.size() == 3) {
      const std::string& n = w[2];
      if (!validFeatureName(n))
        throw Error(path, at + "'" + n.substr(0, 40) + "' is not a name (one word without , + - #, not an id like 12 or f12)");
      if (n == kTopCapName || n == kBottomCapName) throw Error(path, at + "'" + n + "' names a cap of the prism; choose another name");
      if (std::find(given.begin(), given.end(), n) != given.end()) throw Error(path, at + "the name '" + n + "' is used twice");
    }
    if (poly.vertices.size() >= kMaxPolygonVertices)
      throw Error(path, "holds more than " + std::to_string(kMaxPolygonVertices) + " vertices");
    poly.vertices.push_back(p);
    given.push_back(w.size() == 3 ? w[2] : "");
    line_of.push_back(line_no);
  }
  const size_t n = poly.vertices.size();
  if (n < 3)
    throw Error(path, "has " + std::to_string(n) + " vertices (a polygon needs at least 3)");
  // Default names in order around the polygon, skipping the ones the file gave.
  std::set<std::string> used(given.begin(), given.end());
  int next = 0;
  for (size_t k = 0; k < n; ++k) {
    if (!given[k].empty()) {
      poly.edge_names.push_back(given[k]);
      continue;
    }
    std::string name;
    do name = faceName(next++);
    while (used.count(name));
    used.insert(name);
    poly.edge_names.push_back(name);
  }
  const std::vector<Vec2>& v = poly.vertices;
  const double diag = diagonalOf(v);
  // The model build welds points within Tolerances::weld and merges faces within the coplanar
  // angle: a polygon that would lose a vertex or an edge that way is refused here, by name.
  const double same = Tolerances{}.weld * diag;
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j)
      if ((v[i] - v[j]).norm() <= same)
        throw Error(path, "lines " + std::to_string(line_of[i]) + " and " + std::to_string(line_of[j]) +
                              " give the same point " + point(v[i]) + " (repeated vertex)");
  for (size_t k = 0; k < n; ++k) {
    const Vec2& a = v[(k + n - 1) % n];
    const Vec2& b = v[k];
    const Vec2& c = v[(k + 1) % n];
    const Vec2 e1 = b - a, e2 = c - b;
    if (std::abs(cross(e1, e2)) <= std::sin(Tolerances{}.coplanar_angle) * e1.norm() * e2.norm()) {
      if (e1.dot(e2) > 0)
        throw Error(path, "line " + std::to_string(line_of[k]) + ": vertex " + point(b) +
                              " lies on the straight line of its two edges (they would be one edge); leave it out");
      throw Error(path, "line " + std::to_string(line_of[k]) + ": the polygon turns back on itself at " + point(b) +
                            " (self-intersecting)");
    }
  }
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent across the wrap
      if (segmentDistance(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]) <= same)
        throw Error(path, "edges " + poly.edge_names[i] + " (line " + std::to_string(line_of[i]) + ") and " +
                              poly.edge_names[j] + " (line " + std::to_string(line_of[j]) +
                              ") cross or touch: the polygon is self-intersecting");
    }
  double max_abs = 0;
  for (const Vec2& p : v) max_abs = std::max(max_abs, p.cwiseAbs().maxCoeff());
  const double h = prismHalfHeight(poly);
  poly.precision.encoding = "decimal";
  poly.precision.max_abs = std::max(max_abs, h);
  poly.precision.quantization = std::max(digits.quantization(max_abs), std::ldexp(poly.precision.max_abs, -53));
  return poly;
}

double prismHalfHeight(const Polygon& polygon) {
  const double d = diagonalOf(polygon.vertices);
  return std::exp2(std::ceil(std::log2(0.5 * d)));
}

TriangleMesh polygonPrism(const Polygon& polygon) {
  const std::vector<Vec2>& v = polygon.vertices;
  const int n = int(v.size());
  const double h = prismHalfHeight(polygon);
  TriangleMesh m;
  for (const Vec2& p : v) m.positions.emplace_back(p.x(), p.y(), -h);  // bottom: 0 … n−1
  for (const Vec2& p : v) m.positions.emplace_back(p.x(), p.y(), h);   // top: n … 2n−1
  const bool ccw = signedArea2(v) > 0;
  for (int k = 0; k < n; ++k) {
    // Side face of edge k, outward: seen from outside its bottom edge runs along the polygon's
    // counter-clockwise direction.
    int a = k, b = (k + 1) % n;
    if (!ccw) std::swap(a, b);
    m.triangles.push_back({a, b, n + b});
    m.triangles.push_back({a, n + b, n + a});
  }
  for (const auto& t : capTriangles(v)) {
    m.triangles.push_back({n + t[0], n + t[1], n + t[2]});  // top, normal +z
    m.triangles.push_back({t[0], t[2], t[1]});              // bottom, normal −z
  }
  m.precision = polygon.precision;
  return m;
}

FeatureNames polygonFeatureNames(const Polygon& polygon) {
  FeatureNames names;
  const std::vector<Vec2>& v = polygon.vertices;
  const size_t n = v.size();
  const double h = prismHalfHeight(polygon);
  for (size_t k = 0; k < n; ++k) {
    // Above the middle of the edge, halfway up: inside one of the side face's two triangles,
    // clear of the diagonal they share (a point on it could miss both by rounding).
    const Vec2 mid = 0.5 * (v[k] + v[(k + 1) % n]);
    names.faces.emplace_back(polygon.edge_names[k], Vec3(mid.x(), mid.y(), 0.5 * h));
  }
  // A point inside the polygon: the centroid of its largest cap triangle.
  const auto tris = capTriangles(v);
  Vec2 inside = v[0];
  double best = -1;
  for (const auto& t : tris) {
    const double a = std::abs(cross(v[size_t(t[1])] - v[size_t(t[0])], v[size_t(t[2])] - v[size_t(t[0])]));
    if (a > best) best = a, inside = (v[size_t(t[0])] + v[size_t(t[1])] + v[size_t(t[2])]) / 3.0;
  }
  names.faces.emplace_back(kTopCapName, Vec3(inside.x(), inside.y(), h));
  names.faces.emplace_back(kBottomCapName, Vec3(inside.x(), inside.y(), -h));
  return names;
}

int polygonRestFacet(const std::vector<HullFacet>& hull) {
  int best = -1;
  for (int k = 0; k < int(hull.size()); ++k) {
    const Vec3& n = hull[size_t(k)].normal;
    if (std::abs(n.z()) > 1e-6) continue;  // a cap
    if (best < 0 || -n.y() > -hull[size_t(best)].normal.y() + 1e-12) best = k;
  }
  return best;
}

Vec3 PolygonSection::point(const DualModel& model, int model_edge) const {
  const Edge& e = model.edges.at(size_t(model_edge));
  return 0.5 * (model.vertices.at(size_t(e.vertices[0])).position + model.vertices.at(size_t(e.vertices[1])).position);
}

PolygonSection polygonSection(const DualModel& model) {
  PolygonSection s;
  if (!isPolygonFile(model.source)) return s;
  s.normal = model.frame.rotation * Vec3::UnitZ();
  s.is_edge.assign(model.faces.size(), 0);
  s.is_vertex.assign(model.edges.size(), 0);
  for (int f = 0; f < int(model.faces.size()); ++f) {
    const double c = model.faces[size_t(f)].normal.dot(s.normal);
    if (std::abs(c) < 1e-6) {
      s.edges.push_back(f);
      s.is_edge[size_t(f)] = 1;
    } else {
      s.caps.push_back(f);
    }
  }
  for (int e = 0; e < int(model.edges.size()); ++e) {
    const Edge& edge = model.edges[size_t(e)];
    if (s.is_edge[size_t(edge.faces[0])] && s.is_edge[size_t(edge.faces[1])]) {
      s.vertices.push_back(e);
      s.is_vertex[size_t(e)] = 1;
    }
  }
  return s;
}

}  // namespace dg
