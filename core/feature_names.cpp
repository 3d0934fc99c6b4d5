#include "core/feature_names.h"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "core/dual_model.h"
#include "core/error.h"
#include "core/polygon.h"

namespace dg {

bool validFeatureName(const std::string& n) {
  if (n.empty() || n.size() > 32) return false;
  for (char c : n)
    if (c == ',' || c == '+' || c == '-' || c == '#' || static_cast<unsigned char>(c) <= ' ') return false;
  // Ids stay unambiguous: "12", "f12", "v12", "e12" are ids, never names.
  static const std::regex id(R"(^[fve]?\d+$)");
  return !std::regex_match(n, id);
}

namespace {

bool parseDouble(const std::string& s, double& v) {
  const char* end = s.data() + s.size();
  auto r = std::from_chars(s.data(), end, v);
  return r.ec == std::errc() && r.ptr == end;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string t; in >> t;) w.push_back(t);
  return w;
}

}  // namespace

FeatureNames readFeatureNames(const std::string& path) {
  FeatureNames out;
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return out;
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == "poly") return polygonFeatureNames(readPolygon(path));
  if (ext != "obj") return out;
  std::ifstream in(path);
  if (!in) return out;
  bool groups = false;
  std::vector<std::string> vertex_names;
  std::string line;
  std::streampos body_start = 0;
  // The declarations: comment lines before the first other line.
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '#') break;
    const std::vector<std::string> w = words(line.substr(1));
    if (w.empty()) continue;
    if (w[0] == "@face-names") {
      if (w.size() != 2 || w[1] != "groups") throw Error(path, "'#@face-names' expects 'groups'");
      groups = true;
    } else if (w[0] == "@vertex-names") {
      vertex_names.insert(vertex_names.end(), w.begin() + 1, w.end());
    }
  }
  if (!groups && vertex_names.empty()) return out;
  std::set<std::string> seen;
  for (const auto& n : vertex_names) {
    if (!validFeatureName(n)) throw Error(path, "vertex name '" + n + "' is not a single name (no ',', '+', '-', not an id)");
    if (!seen.insert(n).second) throw Error(path, "vertex name '" + n + "' given twice");
  }
  in.clear();
  in.seekg(body_start);
  std::vector<Vec3> v;
  std::string group;
  std::set<std::string> done;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0][0] == '#') continue;
    if (w[0] == "v" && w.size() >= 4) {
      Vec3 p;
      for (int k = 0; k < 3; ++k)
        if (!parseDouble(w[size_t(k) + 1], p[k])) p[k] = 0;  // the mesh reader reports bad coordinates
      v.push_back(p);
    } else if (w[0] == "g" && groups) {
      const std::string next = w.size() >= 2 ? w[1] : "";
      // A group that opens again would name a second face the same.
      if (!next.empty() && next != group && done.count(next))
        throw Error(path, "line " + std::to_string(line_no) + ": face name '" + next + "' given twice");
      group = next;
    } else if (w[0] == "f" && groups && !group.empty() && !done.count(group) && w.size() >= 4) {
      // The centroid of the polygon's first triangle lies inside the face.
      Vec3 c = Vec3::Zero();
      bool ok = true;
      for (int k = 1; k <= 3; ++k) {
        long idx = 0;
        const std::string s = w[size_t(k)].substr(0, w[size_t(k)].find('/'));
        auto r = std::from_chars(s.data(), s.data() + s.size(), idx);
        if (r.ec != std::errc()) ok = false;
        if (idx < 0) idx = long(v.size()) + idx + 1;
        if (idx < 1 || idx > long(v.size())) ok = false;
        if (ok) c += v[size_t(idx - 1)] / 3.0;
      }
      if (!ok) continue;  // the mesh reader reports bad indices
      if (!validFeatureName(group)) throw Error(path, "line " + std::to_string(line_no) + ": face name '" + group + "' is not a single name (no ',', '+', '-', not an id)");
      if (seen.count(group)) throw Error(path, "face name '" + group + "' given twice");
      seen.insert(group);
      done.insert(group);
      out.faces.emplace_back(group, c);
    }
  }
  if (vertex_names.size() > v.size())
    throw Error(path, std::to_string(vertex_names.size()) + " vertex names for " + std::to_string(v.size()) + " vertices");
  for (size_t k = 0; k < vertex_names.size(); ++k) out.vertices.emplace_back(vertex_names[k], v[k]);
  return out;
}

void applyFeatureNames(DualModel& m, const FeatureNames& names) {
  if (names.empty()) return;
  const double tol = 1e-9 * std::max(m.diagonal, 1e-300);
  for (const auto& [name, file_point] : names.faces) {
    const Vec3 p = m.frame.toModel(file_point);
    for (Face& f : m.faces) {
      if (std::abs(f.normal.dot(p) - f.offset) > tol * 1e3) continue;
      bool inside = false;
      for (int t : f.triangles) {
        const auto& tri = m.mesh.triangles[size_t(t)];
        const Vec3 a = m.mesh.positions[size_t(tri[0])], b = m.mesh.positions[size_t(tri[1])],
                   c = m.mesh.positions[size_t(tri[2])];
        // Same side of all three edges, about the face's normal.
        const double s0 = (b - a).cross(p - a).dot(f.normal), s1 = (c - b).cross(p - b).dot(f.normal),
                     s2 = (a - c).cross(p - c).dot(f.normal);
        if (s0 >= -tol * tol && s1 >= -tol * tol && s2 >= -tol * tol) {
          inside = true;
          break;
        }
      }
      if (inside) {
        f.name = name;
        break;
      }
    }
  }
  for (const auto& [name, file_point] : names.vertices) {
    const Vec3 p = m.frame.toModel(file_point);
    for (Vertex& v : m.vertices)
      if ((v.position - p).norm() <= tol * 1e3) {
        v.name = name;
        break;
      }
  }
}

namespace {
int parseId(const std::string& s, char prefix) {
  std::string digits = s;
  if (!digits.empty() && digits[0] == prefix) digits = digits.substr(1);
  if (digits.empty() || digits.size() > 9 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return -1;
  return std::stoi(digits);
}
}  // namespace

int findFace(const DualModel& m, const std::string& t) {
  for (size_t f = 0; f < m.faces.size(); ++f)
    if (m.faces[f].name == t) return int(f);
  const int k = parseId(t, 'f');
  return k >= 0 && k < int(m.faces.size()) ? k : -1;
}

int findVertex(const DualModel& m, const std::string& t) {
  for (size_t v = 0; v < m.vertices.size(); ++v)
    if (!m.vertices[v].name.empty() && m.vertices[v].name == t) return int(v);
  const int k = parseId(t, 'v');
  return k >= 0 && k < int(m.vertices.size()) ? k : -1;
}

std::string vertexLabel(const DualModel& m, int v) {
  const std::string& n = m.vertices.at(size_t(v)).name;
  return n.empty() ? "v" + std::to_string(v) : n;
}

std::string edgeLabel(const DualModel& m, int e) {
  const Edge& edge = m.edges.at(size_t(e));
  return m.faces.at(size_t(edge.faces[0])).name + "/" + m.faces.at(size_t(edge.faces[1])).name;
}

}  // namespace dg
