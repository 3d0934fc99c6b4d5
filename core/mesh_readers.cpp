// Double-precision readers for OBJ, OFF, PLY and STL (see mesh_readers.h).
#include "core/mesh_readers.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

#include "core/error.h"
#include "core/precision.h"

namespace dg {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "cannot open the file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

// Whitespace-separated tokens over a text, with line numbers for messages; '#' starts a comment
// to the end of the line when `comments` is set (OFF), never inside a token.
class Tokens {
public:
  Tokens(std::string_view text, bool comments) : s_(text), comments_(comments) {}
  // The next token on any line, or an empty view at the end.
  std::string_view next() {
    skip(true);
    const size_t b = pos_;
    while (pos_ < s_.size() && !isSpace(s_[pos_])) ++pos_;
    return s_.substr(b, pos_ - b);
  }
  // The next token on the current line only (empty at the end of the line).
  std::string_view nextOnLine() {
    skip(false);
    if (pos_ >= s_.size() || s_[pos_] == '\n') return {};
    const size_t b = pos_;
    while (pos_ < s_.size() && !isSpace(s_[pos_])) ++pos_;
    return s_.substr(b, pos_ - b);
  }
  void skipLine() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
  }
  size_t offset() const { return pos_; }
  int line() const { return 1 + int(std::count(s_.begin(), s_.begin() + long(std::min(pos_, s_.size())), '\n')); }

private:
  void skip(bool newlines) {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '\n' && !newlines) return;
      if (isSpace(c)) {
        ++pos_;
      } else if (comments_ && c == '#') {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      } else {
        return;
      }
    }
  }
  std::string_view s_;
  bool comments_;
  size_t pos_ = 0;
};

// A coordinate token: its value and the rounding its digits imply.
double parseCoordinate(std::string_view t, const std::string& path, const Tokens& at, DecimalDigits* digits) {
  double v = 0;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (b < e && *b == '+') ++b;  // from_chars takes no leading '+'
  const auto r = std::from_chars(b, e, v);
  // Out of range: beyond double's range is refused; below it (1e-999) the value is 0.
  if (r.ec == std::errc::result_out_of_range && r.ptr == e) {
    if (std::abs(std::strtod(std::string(t).c_str(), nullptr)) > 1)
      throw Error(path, "line " + std::to_string(at.line()) + ": non-finite coordinate (beyond double's range)");
    v = 0;
  }
  if (t.empty() || (r.ec != std::errc() && r.ec != std::errc::result_out_of_range) || r.ptr != e)
    throw Error(path, "line " + std::to_string(at.line()) + ": '" + std::string(t.substr(0, 40)) +
                          "' is not a number");
  if (!std::isfinite(v)) throw Error(path, "line " + std::to_string(at.line()) + ": non-finite coordinate");
  if (digits) digits->add(t.data(), e);
  return v;
}

long long parseCount(std::string_view t, const std::string& path, const Tokens& at, const char* what) {
  long long v = -1;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || v < 0)
    throw Error(path, "line " + std::to_string(at.line()) + ": expected " + what + ", found '" +
                          std::string(t.substr(0, 40)) + "'");
  return v;
}

// A declared count must fit the bytes left: each element takes at least `min_bytes`.
void checkDeclared(long long count, long long limit, size_t bytes_left, size_t min_bytes, const std::string& path,
                   const char* what) {
  if (count > limit)
    throw Error(path, "declares " + std::to_string(count) + " " + what + " (more than the limit of " +
                          std::to_string(limit) + ")");
  if (min_bytes > 0 && static_cast<unsigned long long>(count) > bytes_left / min_bytes)
    throw Error(path, "declares " + std::to_string(count) + " " + what + " but holds only " +
                          std::to_string(bytes_left) + " bytes after its header");
}

// ---- polygons into triangles: a fan when the polygon is convex in its own plane, ear clipping
// otherwise (the Newell normal gives the plane; a polygon that clips no ear is fanned).
void triangulate(const std::vector<Vec3>& pos, const std::vector<int>& poly,
                 std::vector<std::array<int, 3>>& out) {
  const size_t n = poly.size();
  if (n == 3) {
    out.push_back({poly[0], poly[1], poly[2]});
    return;
  }
  Vec3 normal = Vec3::Zero();
  for (size_t k = 0; k < n; ++k) {
    const Vec3& a = pos[size_t(poly[k])];
    const Vec3& b = pos[size_t(poly[(k + 1) % n])];
    normal += Vec3((a.y() - b.y()) * (a.z() + b.z()), (a.z() - b.z()) * (a.x() + b.x()),
                   (a.x() - b.x()) * (a.y() + b.y()));
  }
  auto turn = [&](int a, int b, int c) {
    return (pos[size_t(b)] - pos[size_t(a)]).cross(pos[size_t(c)] - pos[size_t(b)]).dot(normal);
  };
  bool convex = normal.squaredNorm() > 0;
  for (size_t k = 0; k < n && convex; ++k) convex = turn(poly[k], poly[(k + 1) % n], poly[(k + 2) % n]) >= 0;
  if (!convex && normal.squaredNorm() > 0) {
    std::vector<int> ring = poly;
    std::vector<std::array<int, 3>> ears;
    // The scan goes on from the last ear rather than starting over, so a polygon costs about
    // n² tests; a ring that yields no ear in a full turn stops (and is fanned).
    size_t k = 0, since_clip = 0;
    while (ring.size() > 3 && since_clip < ring.size()) {
      const size_t m = ring.size();
      k %= m;
      const int a = ring[(k + m - 1) % m], b = ring[k], c = ring[(k + 1) % m];
      bool ear = turn(a, b, c) > 0;
      for (size_t j = 0; j < m && ear; ++j) {  // no other ring point inside triangle abc
        const int p = ring[j];
        if (p == a || p == b || p == c) continue;
        ear = !(turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0);
      }
      if (ear) {
        ears.push_back({a, b, c});
        ring.erase(ring.begin() + long(k));
        since_clip = 0;
      } else {
        ++k;
        ++since_clip;
      }
    }
    if (ring.size() == 3) {
      out.insert(out.end(), ears.begin(), ears.end());
      out.push_back({ring[0], ring[1], ring[2]});
      return;
    }
  }
  for (size_t k = 1; k + 1 < n; ++k) out.push_back({poly[0], poly[k], poly[k + 1]});
}

void addPolygon(TriangleMesh& m, std::vector<int>& poly, long long face, const std::string& path) {
  const long long nv = static_cast<long long>(m.positions.size());
  if (poly.size() < 3)
    throw Error(path, "face " + std::to_string(face) + " has " + std::to_string(poly.size()) +
                          " vertices (a face needs at least 3)");
  for (int& v : poly)
    if (v < 0 || v >= nv)
      throw Error(path, "face " + std::to_string(face) + " refers to vertex " + std::to_string(v) + " of " +
                            std::to_string(nv));
  triangulate(m.positions, poly, m.triangles);
}

// ---- OBJ: "v x y z [w]" and "f a b c …" lines, each corner "i", "i/t", "i//n" or "i/t/n",
// negative indices counting back from the last vertex so far. Everything else (normals, texture
// coordinates, groups, materials: `mtllib` opens nothing) is skipped.
TriangleMesh readObj(const std::string& path, const std::string& raw, const ReaderLimits& lim) {
  // A backslash at the end of a line continues it (long polygons are written so).
  std::string text = raw;
  for (size_t at = text.find('\\'); at != std::string::npos; at = text.find('\\', at + 1)) {
    size_t next = at + 1;
    if (next < text.size() && text[next] == '\r') ++next;
    if (next < text.size() && text[next] == '\n') std::fill(text.begin() + long(at), text.begin() + long(next) + 1, ' ');
  }
  TriangleMesh m;
  Tokens t(text, true);
  DecimalDigits digits;
  std::vector<int> poly;
  long long face = 0;
  for (std::string_view k = t.next(); !k.empty(); k = t.next()) {
    if (k == "v") {
      Vec3 p;
      for (int a = 0; a < 3; ++a) {
        const std::string_view c = t.nextOnLine();
        if (c.empty()) throw Error(path, "line " + std::to_string(t.line()) + ": a vertex with fewer than 3 coordinates");
        p[a] = parseCoordinate(c, path, t, &digits);
      }
      if (static_cast<long long>(m.positions.size()) >= lim.max_vertices)
        throw Error(path, "holds more than " + std::to_string(lim.max_vertices) + " vertices");
      m.positions.push_back(p);
    } else if (k == "f") {
      poly.clear();
      for (std::string_view c = t.nextOnLine(); !c.empty(); c = t.nextOnLine()) {
        long long i = 0;
        const auto r = std::from_chars(c.data(), c.data() + c.size(), i);
        if (r.ec != std::errc() || (r.ptr != c.data() + c.size() && *r.ptr != '/'))
          throw Error(path, "line " + std::to_string(t.line()) + ": '" + std::string(c.substr(0, 40)) +
                                "' is not a vertex reference");
        const long long nv = static_cast<long long>(m.positions.size());
        const long long v = i > 0 ? i - 1 : i < 0 ? nv + i : -1;  // 0 is no valid reference
        poly.push_back(v >= 0 && v < nv ? int(v) : -1);
        if (static_cast<long long>(poly.size()) > lim.max_face_vertices)
          throw Error(path, "line " + std::to_string(t.line()) + ": a face of more than " +
                                std::to_string(lim.max_face_vertices) + " vertices");
      }
      for (int v : poly)
        if (v < 0)
          throw Error(path, "line " + std::to_string(t.line()) + ": face " + std::to_string(face) +
                                " refers to a vertex that does not exist");
      addPolygon(m, poly, face++, path);
      if (face > lim.max_faces) throw Error(path, "holds more than " + std::to_string(lim.max_faces) + " faces");
    }
    t.skipLine();
  }
  m.precision.encoding = "decimal";
  m.precision.max_abs = maxAbsCoordinate(m.positions);
  m.precision.quantization = std::max(digits.quantization(m.precision.max_abs), std::ldexp(m.precision.max_abs, -53));
  return m;
}

// ---- OFF: [keyword] V F E, then V lines "x y z [...]", F lines "n i1 … in [colour]".
TriangleMesh readOff(const std::string& path, const std::string& text, const ReaderLimits& lim) {
  Tokens t(text, true);
  std::string_view first = t.next();
  if (first.size() >= 3 && first.substr(first.size() - 3) == "OFF") {
    if (first.find("4") != std::string_view::npos || first.find("n") == 0)
      throw Error(path, "'" + std::string(first) + "' files (4-D or n-D) are not read; only 3-D OFF");
    first = t.next();
  }
  const long long nv = parseCount(first, path, t, "the vertex count");
  const long long nf = parseCount(t.next(), path, t, "the face count");
  t.skipLine();  // the edge count, unused
  const size_t left = text.size() - std::min(text.size(), t.offset());
  checkDeclared(nv, lim.max_vertices, left, 6, path, "vertices");  // "0 0 0\n"
  checkDeclared(nf, lim.max_faces, left, 2, path, "faces");
  TriangleMesh m;
  m.positions.resize(size_t(nv));
  DecimalDigits digits;
  for (long long v = 0; v < nv; ++v) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      const std::string_view c = k == 0 ? t.next() : t.nextOnLine();
      if (c.empty()) throw Error(path, "line " + std::to_string(t.line()) + ": vertex " + std::to_string(v) + " has fewer than 3 coordinates");
      p[k] = parseCoordinate(c, path, t, &digits);
    }
    m.positions[size_t(v)] = p;
    t.skipLine();  // colours or a 4th coordinate
  }
  std::vector<int> poly;
  for (long long f = 0; f < nf; ++f) {
    const std::string_view c = t.next();
    if (c.empty()) throw Error(path, "ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const long long n = parseCount(c, path, t, "a face's vertex count");
    if (n > lim.max_face_vertices)
      throw Error(path, "face " + std::to_string(f) + " declares " + std::to_string(n) + " vertices");
    poly.clear();
    for (long long k = 0; k < n; ++k) {
      const std::string_view idx = t.nextOnLine();
      if (idx.empty()) throw Error(path, "line " + std::to_string(t.line()) + ": face " + std::to_string(f) + " lists fewer than " + std::to_string(n) + " vertices");
      const long long i = parseCount(idx, path, t, "a vertex index");
      poly.push_back(int(std::min<long long>(i, std::numeric_limits<int>::max())));
    }
    t.skipLine();
    addPolygon(m, poly, f, path);
  }
  m.precision.encoding = "decimal";
  m.precision.max_abs = maxAbsCoordinate(m.positions);
  m.precision.quantization = std::max(digits.quantization(m.precision.max_abs), std::ldexp(m.precision.max_abs, -53));
  return m;
}

// ---- PLY: ascii, binary_little_endian and binary_big_endian; the vertex element's x, y, z and
// the face element's first list property (vertex_indices / vertex_index); others skipped.
enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64, bad };
PlyType plyType(std::string_view s) {
  if (s == "char" || s == "int8") return PlyType::i8;
  if (s == "uchar" || s == "uint8") return PlyType::u8;
  if (s == "short" || s == "int16") return PlyType::i16;
  if (s == "ushort" || s == "uint16") return PlyType::u16;
  if (s == "int" || s == "int32") return PlyType::i32;
  if (s == "uint" || s == "uint32") return PlyType::u32;
  if (s == "float" || s == "float32") return PlyType::f32;
  if (s == "double" || s == "float64") return PlyType::f64;
  return PlyType::bad;
}
size_t plySize(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
    default: return 0;
  }
}
struct PlyProperty {
  std::string name;
  PlyType type = PlyType::bad;
  bool list = false;
  PlyType count_type = PlyType::bad;
};
struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
};

class PlyBinary {
public:
  PlyBinary(const std::string& data, size_t pos, bool big, const std::string& path)
      : d_(data), pos_(pos), big_(big), path_(path) {}
  double read(PlyType t) {
    const size_t n = plySize(t);
    if (pos_ + n > d_.size()) throw Error(path_, "ends inside its binary data");
    unsigned char b[8];
    std::memcpy(b, d_.data() + pos_, n);
    pos_ += n;
    if (big_ != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
    switch (t) {
      case PlyType::i8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::u8: return b[0];
      case PlyType::i16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::u16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::i32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::u32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f64: { double v; std::memcpy(&v, b, 8); return v; }
      default: return 0;
    }
  }
  size_t left() const { return d_.size() - std::min(d_.size(), pos_); }

private:
  const std::string& d_;
  size_t pos_;
  bool big_;
  const std::string& path_;
};

TriangleMesh readPly(const std::string& path, const std::string& data, const ReaderLimits& lim) {
  const size_t header_end = data.find("end_header");
  if (data.compare(0, 3, "ply") != 0 || header_end == std::string::npos)
    throw Error(path, "not a PLY file (no 'ply' … 'end_header' header)");
  size_t body = data.find('\n', header_end);
  body = body == std::string::npos ? data.size() : body + 1;
  Tokens h(std::string_view(data).substr(0, header_end), false);
  std::string format;
  std::vector<PlyElement> elements;
  for (std::string_view k = h.next(); !k.empty(); k = h.next()) {
    if (k == "ply") continue;
    if (k == "comment" || k == "obj_info") {
      h.skipLine();
    } else if (k == "format") {
      format = std::string(h.nextOnLine());
      h.skipLine();
    } else if (k == "element") {
      PlyElement e;
      e.name = std::string(h.nextOnLine());
      e.count = parseCount(h.nextOnLine(), path, h, "an element count");
      elements.push_back(e);
    } else if (k == "property") {
      if (elements.empty()) throw Error(path, "header line " + std::to_string(h.line()) + ": property before any element");
      PlyProperty p;
      std::string_view ty = h.nextOnLine();
      if (ty == "list") {
        p.list = true;
        p.count_type = plyType(h.nextOnLine());
        ty = h.nextOnLine();
      }
      p.type = plyType(ty);
      p.name = std::string(h.nextOnLine());
      if (p.type == PlyType::bad || (p.list && p.count_type == PlyType::bad) || p.name.empty())
        throw Error(path, "header line " + std::to_string(h.line()) + ": unknown property type");
      elements.back().props.push_back(p);
    } else {
      throw Error(path, "header line " + std::to_string(h.line()) + ": unknown keyword '" + std::string(k.substr(0, 40)) + "'");
    }
  }
  const bool ascii = format == "ascii";
  if (!ascii && format != "binary_little_endian" && format != "binary_big_endian")
    throw Error(path, "unknown PLY format '" + format + "'");
  const size_t left = data.size() - body;
  TriangleMesh m;
  DecimalDigits digits;
  bool float32 = false;
  Tokens at(std::string_view(data).substr(body), false);
  PlyBinary bin(data, body, format == "binary_big_endian", path);
  std::vector<int> poly;
  long long faces = 0;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    size_t min_bytes = 0;
    for (const auto& p : e.props) min_bytes += ascii ? 2 : plySize(p.list ? p.count_type : p.type);
    checkDeclared(e.count, is_face ? lim.max_faces : lim.max_vertices, left, std::max<size_t>(min_bytes, 1), path,
                  (e.name + " elements").c_str());
    int xyz[3] = {-1, -1, -1}, list = -1;
    for (size_t k = 0; k < e.props.size(); ++k) {
      const auto& p = e.props[k];
      if (is_vertex && !p.list && (p.name == "x" || p.name == "y" || p.name == "z")) {
        xyz[p.name[0] - 'x'] = int(k);
        float32 |= p.type == PlyType::f32;
      }
      if (is_face && p.list && (list < 0 || p.name == "vertex_indices" || p.name == "vertex_index")) list = int(k);
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0))
      throw Error(path, "the vertex element lacks an x, y or z property");
    if (is_vertex) m.positions.resize(size_t(e.count));
    for (long long i = 0; i < e.count; ++i) {
      if (is_face) poly.clear();
      // ASCII: one element a line, every value on it (PLY's own rule; a value short or over
      // means the file is misread from there on).
      bool first_value = true;
      auto value = [&]() {
        const std::string_view c = first_value ? at.next() : at.nextOnLine();
        if (c.empty())
          throw Error(path, "PLY " + e.name + " " + std::to_string(i) + " (line " + std::to_string(at.line()) +
                                "): fewer values than its properties");
        first_value = false;
        return c;
      };
      for (size_t k = 0; k < e.props.size(); ++k) {
        const auto& p = e.props[k];
        long long n = 1;
        if (p.list) {
          if (ascii) {
            n = parseCount(value(), path, at, "a list length");
          } else {
            const double c = bin.read(p.count_type);
            if (!(c >= 0)) throw Error(path, "negative list length in element '" + e.name + "' " + std::to_string(i));
            n = static_cast<long long>(c);
          }
          if (n > lim.max_face_vertices)
            throw Error(path, "element '" + e.name + "' " + std::to_string(i) + " lists " + std::to_string(n) + " values");
          if (!ascii && static_cast<unsigned long long>(n) * plySize(p.type) > bin.left())
            throw Error(path, "ends inside its binary data");
        }
        for (long long j = 0; j < n; ++j) {
          double v = 0;
          if (ascii) {
            const std::string_view c = value();
            const bool coordinate = is_vertex && (int(k) == xyz[0] || int(k) == xyz[1] || int(k) == xyz[2]);
            v = parseCoordinate(c, path, at, coordinate ? &digits : nullptr);
          } else {
            v = bin.read(p.type);
          }
          if (is_vertex && !p.list)
            for (int a = 0; a < 3; ++a)
              if (int(k) == xyz[a]) {
                if (!std::isfinite(v)) throw Error(path, "vertex " + std::to_string(i) + " is not finite");
                m.positions[size_t(i)][a] = v;
              }
          if (is_face && int(k) == list)
            poly.push_back(v >= 0 && v < double(m.positions.size()) && v == std::floor(v) ? int(v) : -1);
        }
      }
      if (ascii && !e.props.empty() && !at.nextOnLine().empty())
        throw Error(path, "PLY " + e.name + " " + std::to_string(i) + " (line " + std::to_string(at.line()) +
                              "): more values than its properties");
      if (is_face) {
        if (list < 0) throw Error(path, "the face element has no list of vertex indices");
        addPolygon(m, poly, faces++, path);
      }
    }
  }
  m.precision.max_abs = maxAbsCoordinate(m.positions);
  if (ascii) {
    m.precision.encoding = "decimal";
    m.precision.quantization = std::max(digits.quantization(m.precision.max_abs), std::ldexp(m.precision.max_abs, -53));
  } else {
    m.precision.encoding = float32 ? "float32" : "double";
    m.precision.quantization = float32 ? float32Quantization(m.precision.max_abs) : std::ldexp(m.precision.max_abs, -53);
  }
  return m;
}

// ---- STL: binary when the size is exactly 84 + 50·count; otherwise ascii ("solid" … "facet …
// outer loop, vertex x y z ×3, endloop, endfacet" … "endsolid").
TriangleMesh readStl(const std::string& path, const std::string& data, const ReaderLimits& lim) {
  TriangleMesh m;
  if (data.size() >= 84) {
    uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    if (std::endian::native == std::endian::big)
      count = (count >> 24) | ((count >> 8) & 0xff00u) | ((count << 8) & 0xff0000u) | (count << 24);
    if (data.size() == 84 + 50ull * count) {
      if (count > lim.max_faces)
        throw Error(path, "declares " + std::to_string(count) + " triangles (more than the limit of " +
                              std::to_string(lim.max_faces) + ")");
      m.positions.resize(3ull * count);
      m.triangles.resize(count);
      for (uint32_t t = 0; t < count; ++t) {
        const char* rec = data.data() + 84 + 50ull * t + 12;  // after the facet normal
        for (int k = 0; k < 3; ++k) {
          float f[3];
          std::memcpy(f, rec + 12 * k, 12);
          Vec3 p(f[0], f[1], f[2]);
          if (!p.allFinite()) throw Error(path, "triangle " + std::to_string(t) + " has a non-finite vertex");
          m.positions[3ull * t + size_t(k)] = p;
        }
        m.triangles[t] = {int(3 * t), int(3 * t + 1), int(3 * t + 2)};
      }
      m.precision.encoding = "float32";
      m.precision.max_abs = maxAbsCoordinate(m.positions);
      m.precision.quantization = float32Quantization(m.precision.max_abs);
      return m;
    }
  }
  Tokens t(data, false);
  if (t.next() != "solid")
    throw Error(path, "neither a binary STL (its size is not 84 + 50 × its triangle count) nor an ascii one "
                      "(it does not start with 'solid')");
  DecimalDigits digits;
  int in_facet = 0;
  for (std::string_view k = t.next(); !k.empty(); k = t.next()) {
    if (k == "vertex") {
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = parseCoordinate(t.next(), path, t, &digits);
      if (m.positions.size() >= 3ull * static_cast<unsigned long long>(lim.max_faces))
        throw Error(path, "holds more than " + std::to_string(lim.max_faces) + " triangles");
      m.positions.push_back(p);
      ++in_facet;
    } else if (k == "endfacet") {
      if (in_facet != 3)
        throw Error(path, "line " + std::to_string(t.line()) + ": a facet with " + std::to_string(in_facet) +
                              " vertices (a facet needs 3)");
      const int b = int(m.positions.size()) - 3;
      m.triangles.push_back({b, b + 1, b + 2});
      in_facet = 0;
    } else if (k == "facet") {
      in_facet = 0;
      t.skipLine();  // "normal nx ny nz": recomputed from the winding
    } else if (k == "solid" || k == "endsolid") {
      t.skipLine();  // the solid's name
    }
  }
  if (in_facet != 0) throw Error(path, "ends inside a facet");
  m.precision.encoding = "decimal";
  m.precision.max_abs = maxAbsCoordinate(m.positions);
  m.precision.quantization = std::max(digits.quantization(m.precision.max_abs), std::ldexp(m.precision.max_abs, -53));
  return m;
}

}  // namespace

void triangulatePolygon(const std::vector<Vec3>& positions, const std::vector<int>& polygon,
                        std::vector<std::array<int, 3>>& out) {
  triangulate(positions, polygon, out);
}

bool readsNatively(const std::string& ext) { return ext == "obj" || ext == "off" || ext == "ply" || ext == "stl"; }

TriangleMesh readMeshNative(const std::string& path, const std::string& ext, const ReaderLimits& limits) {
  const std::string data = readFile(path);
  if (ext == "obj") return readObj(path, data, limits);
  if (ext == "off") return readOff(path, data, limits);
  if (ext == "ply") return readPly(path, data, limits);
  if (ext == "stl") return readStl(path, data, limits);
  throw Error(path, "no double-precision reader for '." + ext + "'");
}

}  // namespace dg
