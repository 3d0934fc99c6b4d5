#include "app/model_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <sstream>
#include <string_view>

#include "core/error.h"

namespace dg::app {

namespace {
// + 0.0 turns −0 into 0 so the output reads cleanly.
Json vec(const Vec3& v) { return Json::array({v.x() + 0.0, v.y() + 0.0, v.z() + 0.0}); }
}  // namespace

Json tolerancesJson(const Tolerances& t) {
  return Json{{"units", "lengths relative to the bounding-box diagonal, angles in radians"},
              {"weld", t.weld},
              {"coplanar_angle", t.coplanar_angle},
              {"coplanar_offset", t.coplanar_offset},
              {"plane_clearance", t.plane_clearance},
              {"parallel_angle", t.parallel_angle},
              {"on_plane", t.on_plane},
              {"degenerate_area", t.degenerate_area}};
}

Json precisionJson(const DualModel& m) {
  const double d = m.diagonal > 0 ? m.diagonal : 1.0;
  const std::string warning = precisionWarning(m);
  return Json{{"encoding", m.precision.encoding},
              {"quantization", m.precision.quantization},
              {"quantization_relative", m.precision.quantization / d},
              {"position_error", m.precision.positionError()},
              {"max_abs_coordinate", m.precision.max_abs},
              {"feature_size", m.feature_size},
              {"decision_margin", m.decision_margin},
              {"tolerances_raised", tolerancesRaised(m.requested_tolerances, m.tolerances)},
              {"requested_tolerances", tolerancesJson(m.requested_tolerances)},
              {"note", warning.empty() ? Json(nullptr) : Json(warning)},
              {"units", "file units; quantization_relative and the tolerances relative to the diagonal"}};
}

void printPrecisionWarning(const DualModel& m) {
  const std::string w = precisionWarning(m);
  if (!w.empty()) std::cerr << "note: " << m.source << ": " << w << "\n";
}

Json frameJson(const ModelFrame& f) {
  Json rot = Json::array();
  for (int r = 0; r < 3; ++r) rot.push_back(vec(f.rotation.row(r).transpose()));
  return Json{{"origin_in_file", vec(f.origin_in_file)},
              {"rotation_file_to_model", rot},
              {"origin_shift", f.origin_shift},
              {"centroid_in_file", vec(f.centroid_in_file)}};
}

namespace {

// Every member of the document before "faces", in order.
Json headerJson(const DualModel& m) {
  Json j;
  j["schema"] = "dualgrasp.model/1";
  j["source"] = m.source;
  j["bodies"] = m.bodies;
  j["body"] = m.body;
  j["tolerances"] = tolerancesJson(m.tolerances);  // in force (raised where the input needs it)
  j["input_precision"] = precisionJson(m);
  j["frame"] = frameJson(m.frame);
  j["rest_face"] = m.rest_face >= 0 ? Json(m.rest_face) : Json(nullptr);
  j["table_dual"] = vec(m.table_dual);
  j["convex"] = m.convex;
  j["diagonal"] = m.diagonal;
  j["volume"] = m.volume;
  j["degenerate_triangles"] = m.degenerate_triangles;
  j["dropped_boundary_points"] = m.dropped_boundary_points;
  return j;
}

Json faceJson(const DualModel& m, size_t i) {
  const Face& f = m.faces[i];
  return Json{{"id", i},           {"name", f.name},       {"dual", vec(f.dual)},
              {"sign", f.sign},    {"normal", vec(f.normal)}, {"offset", f.offset},
              {"area", f.area},    {"loops", f.loops},     {"neighbors", f.neighbors},
              {"on_hull", f.on_hull}};
}

Json vertexJson(const DualModel& m, size_t i) {
  Json j{{"id", i}, {"position", vec(m.vertices[i].position)}, {"faces", m.vertices[i].faces}};
  if (!m.vertices[i].name.empty()) j["name"] = m.vertices[i].name;  // the file's (core/feature_names.h)
  return j;
}

Json edgeJson(const Edge& e) { return Json{{"vertices", e.vertices}, {"faces", e.faces}, {"convex", e.convex}}; }

Json hullFacetJson(const HullFacet& h) {
  return Json{{"dual", vec(h.dual)}, {"face", h.face >= 0 ? Json(h.face) : Json(nullptr)}, {"faces", h.faces}, {"area", h.area}};
}

// `j` as dump(1) writes it when nested `level` deep: continuation lines indented by `level`.
void putNested(std::ostream& out, const Json& j, int level, std::string& scratch) {
  scratch = j.dump(1, ' ', false, Json::error_handler_t::replace);  // a file name need not be UTF-8
  const std::string pad(size_t(level), ' ');
  size_t start = 0;
  for (size_t nl = scratch.find('\n'); nl != std::string::npos; nl = scratch.find('\n', start)) {
    out.write(scratch.data() + start, std::streamsize(nl + 1 - start));
    out << pad;
    start = nl + 1;
  }
  out.write(scratch.data() + start, std::streamsize(scratch.size() - start));
}

// The per-element arrays (faces, vertices, edges, hull facets) written straight from the model in
// dump(1)'s layout, byte for byte: numbers by the formatting dump itself uses
// (nlohmann::detail::to_chars, shortest round trip), no Json tree per element (most of the time
// of a large document went into building and dumping those).
class ElementWriter {
public:
  ElementWriter(std::ostream& out, const std::string& source)
      : out_(out), source_(source), buf_(new char[kCapacity]), end_(buf_.get()) {}
  void flush() {
    out_.write(buf_.get(), std::streamsize(end_ - buf_.get()));
    end_ = buf_.get();
  }
  void raw(std::string_view s) { append(s.data(), s.size()); }
  void line(int indent) {
    room(size_t(indent) + 1);
    *end_++ = '\n';
    end_ = std::fill_n(end_, indent, ' ');
  }
  void number(double x) {
    if (!std::isfinite(x)) throw Error(source_, "internal error: a non-finite number reached the output");
    room(kNumber);
    end_ = nlohmann::detail::to_chars(end_, end_ + kNumber, x);
  }
  void integer(long long v) {
    room(kNumber);
    end_ = std::to_chars(end_, end_ + kNumber, v).ptr;
  }
  void boolean(bool b) { b ? append("true", 4) : append("false", 5); }
  void string(const std::string& s) {
    bool plain = true;
    for (unsigned char c : s) plain = plain && c >= 0x20 && c < 0x7f && c != '"' && c != '\\';
    if (plain) {
      put('"');
      append(s.data(), s.size());
      put('"');
    } else {
      const std::string quoted = Json(s).dump(-1, ' ', false, Json::error_handler_t::replace);
      append(quoted.data(), quoted.size());
    }
  }
  // "key": at the start of a member line of an object at `indent` (first: no comma before).
  void key(const char* k, int indent, bool first) {
    if (!first) put(',');
    line(indent + 1);
    put('"');
    append(k, std::strlen(k));
    append("\": ", 3);
  }
  void close(char bracket, int indent) {
    line(indent);
    put(bracket);
  }
  // As vec(): −0 written as 0.
  void vec(const Vec3& v, int indent) {
    put('[');
    for (int k = 0; k < 3; ++k) {
      if (k) put(',');
      line(indent + 1);
      number(v[k] + 0.0);
    }
    close(']', indent);
  }
  template <class Ints>
  void ints(const Ints& v, int indent) {
    if (v.empty()) return append("[]", 2);
    put('[');
    for (size_t i = 0; i < v.size(); ++i) {
      if (i) put(',');
      line(indent + 1);
      integer(v[i]);
    }
    close(']', indent);
  }
  void intLists(const std::vector<std::vector<int>>& v, int indent) {
    if (v.empty()) return append("[]", 2);
    put('[');
    for (size_t i = 0; i < v.size(); ++i) {
      if (i) put(',');
      line(indent + 1);
      ints(v[i], indent + 1);
    }
    close(']', indent);
  }

  // The elements, as faceJson / vertexJson / edgeJson / hullFacetJson, at `indent`.
  void face(const DualModel& m, size_t i, int indent) {
    const Face& f = m.faces[i];
    put('{');
    key("id", indent, true), integer((long long)i);
    key("name", indent, false), string(f.name);
    key("dual", indent, false), vec(f.dual, indent + 1);
    key("sign", indent, false), integer(f.sign);
    key("normal", indent, false), vec(f.normal, indent + 1);
    key("offset", indent, false), number(f.offset);
    key("area", indent, false), number(f.area);
    key("loops", indent, false), intLists(f.loops, indent + 1);
    key("neighbors", indent, false), intLists(f.neighbors, indent + 1);
    key("on_hull", indent, false), boolean(f.on_hull);
    close('}', indent);
  }
  void vertex(const DualModel& m, size_t i, int indent) {
    put('{');
    key("id", indent, true), integer((long long)i);
    key("position", indent, false), vec(m.vertices[i].position, indent + 1);
    key("faces", indent, false), ints(m.vertices[i].faces, indent + 1);
    if (!m.vertices[i].name.empty()) key("name", indent, false), string(m.vertices[i].name);  // as vertexJson
    close('}', indent);
  }
  void edge(const Edge& e, int indent) {
    put('{');
    key("vertices", indent, true), ints(e.vertices, indent + 1);
    key("faces", indent, false), ints(e.faces, indent + 1);
    key("convex", indent, false), boolean(e.convex);
    close('}', indent);
  }
  void hullFacet(const HullFacet& h, int indent) {
    put('{');
    key("dual", indent, true), vec(h.dual, indent + 1);
    key("face", indent, false);
    if (h.face >= 0) integer(h.face);
    else append("null", 4);
    key("faces", indent, false), ints(h.faces, indent + 1);
    key("area", indent, false), number(h.area);
    close('}', indent);
  }

  // A member "key": [ ... ] of an object whose members sit at `level`.
  template <class Element>
  void array(const char* name, size_t n, int level, Element element) {
    indent(level);
    put('"');
    append(name, std::strlen(name));
    append("\": ", 3);
    if (n == 0) return append("[]", 2);
    append("[\n", 2);
    for (size_t i = 0; i < n; ++i) {
      indent(level + 1);
      element(i, level + 1);
      i + 1 < n ? append(",\n", 2) : put('\n');
    }
    indent(level);
    put(']');
  }

private:
  // The text goes into a fixed buffer written to the stream whenever the next piece would not
  // fit (where the writes fall does not change the bytes); each piece checks for its room once.
  static constexpr size_t kCapacity = 1 << 16;
  static constexpr size_t kNumber = 64;  // the longest number to_chars writes, with room to spare
  void room(size_t n) {
    if (size_t(buf_.get() + kCapacity - end_) < n) flush();
  }
  void put(char c) {
    room(1);
    *end_++ = c;
  }
  void append(const char* s, size_t n) {
    if (n > kCapacity / 2) {  // a very long name: straight to the stream
      flush();
      out_.write(s, std::streamsize(n));
      return;
    }
    room(n);
    end_ = std::copy_n(s, n, end_);
  }
  void indent(int n) {
    room(size_t(n));
    end_ = std::fill_n(end_, n, ' ');
  }
  std::ostream& out_;
  const std::string& source_;
  std::unique_ptr<char[]> buf_;
  char* end_;
};

void requireFiniteVec(const Vec3& v, const std::string& what) {
  if (!v.allFinite()) throw Error(what, "internal error: a non-finite number reached the output");
}

}  // namespace

Json modelJson(const DualModel& m) {
  Json j = headerJson(m);
  Json faces = Json::array();
  for (size_t i = 0; i < m.faces.size(); ++i) faces.push_back(faceJson(m, i));
  j["faces"] = std::move(faces);
  Json verts = Json::array();
  for (size_t i = 0; i < m.vertices.size(); ++i) verts.push_back(vertexJson(m, i));
  j["vertices"] = std::move(verts);
  Json edges = Json::array();
  for (const Edge& e : m.edges) edges.push_back(edgeJson(e));
  j["edges"] = std::move(edges);
  Json hull = Json::array();
  for (const HullFacet& h : m.hull) hull.push_back(hullFacetJson(h));
  j["hull"] = Json{{"faces", std::move(hull)},
                   {"rest_facet", m.rest_hull_facet},
                   {"source", m.hull_from_faces ? "faces" : "qhull"}};
  requireFinite(j, m.source);
  return j;
}

void requireFiniteModel(const DualModel& m) {
  const std::string& w = m.source;
  requireFinite(headerJson(m), w);
  for (const Face& f : m.faces) {
    requireFiniteVec(f.normal, w);
    requireFiniteVec(f.dual, w);
    if (!std::isfinite(f.offset) || !std::isfinite(f.area)) requireFiniteVec(Vec3::Constant(NAN), w);
  }
  for (const Vertex& v : m.vertices) requireFiniteVec(v.position, w);
  for (const HullFacet& h : m.hull) {
    requireFiniteVec(h.dual, w);
    if (!std::isfinite(h.area)) requireFiniteVec(Vec3::Constant(NAN), w);
  }
}

void writeModelJson(std::ostream& out, const DualModel& m, const ModelJsonOptions& options) {
  std::string scratch;
  // The header's members, each as dump(1) would place it inside the top-level object.
  const Json header = headerJson(m);
  requireFinite(header, m.source);
  out << "{\n";
  for (auto it = header.begin(); it != header.end(); ++it) {
    out << ' ' << Json(it.key()).dump() << ": ";
    putNested(out, it.value(), 1, scratch);
    out << ",\n";
  }
  ElementWriter w(out, m.source);
  w.array("faces", m.faces.size(), 1, [&](size_t i, int indent) { w.face(m, i, indent); });
  w.raw(",\n");
  if (options.vertex_lists) {
    w.array("vertices", m.vertices.size(), 1, [&](size_t i, int indent) { w.vertex(m, i, indent); });
    w.raw(",\n");
    w.array("edges", m.edges.size(), 1, [&](size_t i, int indent) { w.edge(m.edges[i], indent); });
    w.raw(",\n");
  }
  w.raw(" \"hull\": {\n");
  w.array("faces", m.hull.size(), 2, [&](size_t i, int indent) { w.hullFacet(m.hull[i], indent); });
  w.flush();
  out << ",\n  \"rest_facet\": " << Json(m.rest_hull_facet).dump() << ",\n  \"source\": \""
      << (m.hull_from_faces ? "faces" : "qhull") << "\"\n }\n}\n";
}

void requireFinite(const Json& j, const std::string& what) {
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) throw Error(what, "internal error: a non-finite number reached the output");
  } else if (j.is_structured()) {
    for (const auto& v : j) requireFinite(v, what);
  }
}

std::string modelSummary(const DualModel& m) {
  std::ostringstream o;
  int pos = 0, holes = 0, concave = 0, on_hull = 0, constructed = 0;
  for (const Face& f : m.faces) {
    pos += f.sign > 0;
    holes += int(f.loops.size()) - 1;
    on_hull += f.on_hull;
  }
  for (const Edge& e : m.edges) concave += !e.convex;
  for (const HullFacet& h : m.hull) constructed += h.face < 0;
  o << m.source << "\n";
  if (m.bodies > 1) o << "  bodies:    " << m.bodies << " closed bodies in the file, using body " << m.body << " (--body K picks another)\n";
  o << "  faces:     " << m.faces.size() << " (" << pos << " signed +, " << m.faces.size() - pos
    << " signed -, " << holes << " hole loops)\n";
  o << "  vertices:  " << m.vertices.size() << "\n";
  o << "  edges:     " << m.edges.size() << " (" << concave << " concave)\n";
  o << "  hull:      " << m.hull.size() << " facets, " << on_hull << " faces on hull planes, "
    << constructed << " constructed facets"
    << (m.hull_from_faces ? " (the object's own faces: it is convex)" : "") << "\n";
  o << "  object:    " << (m.convex ? "convex" : "not convex") << ", volume " << m.volume << "\n";
  if (!m.self_intersection_checked)
    o << "  checks:    self-intersection only partly checked (long thin triangles overlap pairwise "
         "beyond the search's budget)\n";
  {
    const double d = m.diagonal > 0 ? m.diagonal : 1.0;
    const Tolerances& t = m.tolerances;
    char buf[400];
    std::snprintf(buf, sizeof buf, "  precision: %s coordinates resolved to %.2g (%.2g of the size %.4g); ",
                  m.precision.encoding.c_str(), m.precision.quantization, m.precision.quantization / d, m.diagonal);
    o << buf;
    if (tolerancesRaised(m.requested_tolerances, t))
      std::snprintf(buf, sizeof buf,
                    "tolerances raised to weld %.2g, coplanar offset %.2g, clearance %.2g, on-plane %.2g (file units)\n",
                    t.weld * d, t.coplanar_offset * d, t.plane_clearance * d, t.on_plane * d);
    else
      std::snprintf(buf, sizeof buf, "tolerances as requested\n");
    o << buf;
  }
  o << "  origin:    volume centroid";
  if (m.frame.origin_shift > 0) o << ", moved by " << m.frame.origin_shift << " to keep every face plane clear";
  o << "\n";
  o << "  rests on:  ";
  if (m.rest_face >= 0) o << "face " << m.rest_face << " (" << m.faces[m.rest_face].name << ")";
  else o << "hull facet " << m.rest_hull_facet << " (constructed)";
  o << ", table dual point (0, " << m.table_dual.y() << ", 0)\n";
  if (m.degenerate_triangles) o << "  skipped:   " << m.degenerate_triangles << " degenerate triangles\n";
  if (m.faces.size() <= 40) {
    o << "  face  sign  dual point                          distance   area        hull\n";
    char buf[200];
    for (const Face& f : m.faces) {
      std::snprintf(buf, sizeof buf, "  %-4s  %c     (%9.4g, %9.4g, %9.4g)   %9.4g  %10.4g  %s\n", f.name.c_str(),
                    f.sign > 0 ? '+' : '-', f.dual.x() + 0.0, f.dual.y() + 0.0, f.dual.z() + 0.0, std::abs(f.offset), f.area,
                    f.on_hull ? "yes" : "");
      o << buf;
    }
  }
  return o.str();
}

}  // namespace dg::app
