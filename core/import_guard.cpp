#include "core/import_guard.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/input_file.h"

namespace dg {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// ---- glTF ----

// Deepest nesting of [ and { outside strings; stops counting once past `limit`.
int jsonDepth(const char* p, const char* end, int limit) {
  int depth = 0, deepest = 0;
  bool in_string = false;
  for (; p < end; ++p) {
    const char c = *p;
    if (in_string) {
      if (c == '\\') ++p;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return deepest;
}

std::string percentDecode(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += s[i];
    }
  }
  return out;
}

// A reference from `path` to another file must be a relative path that stays in its folder.
// `kind` names it in messages ("buffer 0 URI", "mtllib").
void checkReference(const std::string& path, const std::string& raw, const std::string& kind,
                    bool allow_data_uri) {
  if (allow_data_uri && raw.rfind("data:", 0) == 0) return;
  const std::string ref = percentDecode(raw);
  auto refuse = [&](const std::string& why) {
    throw Error(path, kind + " '" + raw + "' refused: " + why + " (only relative paths inside the file's folder are read)");
  };
  if (ref.empty()) refuse("empty");
  if (ref.find('\0') != std::string::npos) refuse("contains a NUL byte");
  if (ref[0] == '/' || ref[0] == '\\') refuse("absolute path");
  const auto colon = ref.find(':');
  if (colon != std::string::npos && ref.find_first_of("/\\") > colon) refuse("a URI scheme or drive letter");
  std::size_t start = 0;
  while (start <= ref.size()) {
    const std::size_t stop = std::min(ref.find_first_of("/\\", start), ref.size());
    if (ref.compare(start, stop - start, "..") == 0) refuse("contains '..'");
    start = stop + 1;
  }
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(fs::absolute(fs::path(path), ec).parent_path(), ec);
  const fs::path target = fs::weakly_canonical(dir / ref, ec);
  if (ec) refuse("cannot be resolved");
  // Symlinks inside the folder may lead out of it: compare the resolved paths.
  const auto rel = target.lexically_relative(dir);
  if (rel.empty() || *rel.begin() == "..") refuse("resolves outside the file's folder");
  const fs::file_status st = fs::status(target, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) refuse("not a regular file");
}

// Each element of an array, or each value of an object (glTF 1 keeps maps by id).
std::vector<std::pair<std::string, const Json*>> members(const Json& j) {
  std::vector<std::pair<std::string, const Json*>> out;
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) out.emplace_back(std::to_string(i), &j[i]);
  else if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) out.emplace_back(it.key(), &it.value());
  return out;
}

void checkNodeTree(const std::string& path, const Json& doc, const ImportLimits& limits) {
  if (!doc.contains("nodes")) return;
  const auto nodes = members(doc["nodes"]);
  const std::size_t n = nodes.size();
  // Children are indices (glTF 2) or ids (glTF 1).
  std::map<std::string, std::size_t> byId;
  if (doc["nodes"].is_object())
    for (std::size_t i = 0; i < n; ++i) byId.emplace(nodes[i].first, i);
  auto indexOf = [&](const Json& c) -> std::size_t {
    if (c.is_number_unsigned() && c.get<std::uint64_t>() < n) return std::size_t(c.get<std::uint64_t>());
    if (c.is_string()) {
      const auto it = byId.find(c.get<std::string>());
      if (it != byId.end()) return it->second;
    }
    return n;
  };
  std::vector<std::vector<std::size_t>> children(n);
  std::vector<int> parents(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Json& node = *nodes[i].second;
    if (!node.is_object() || !node.contains("children")) continue;
    const Json& list = node["children"];
    if (!list.is_array()) throw Error(path, "node " + nodes[i].first + ": 'children' is not an array");
    for (const Json& c : list) {
      const std::size_t k = indexOf(c);
      if (k == n) throw Error(path, "node " + nodes[i].first + " has a child that is no node");
      if (++parents[k] > 1) throw Error(path, "node " + nodes[k].first + " has two parents (the node hierarchy must be a tree)");
      children[i].push_back(k);
    }
  }
  // Depth-first from the roots without recursion; nodes never reached lie on a cycle.
  std::vector<char> seen(n, 0);
  std::vector<std::pair<std::size_t, int>> stack;
  for (std::size_t r = 0; r < n; ++r) {
    if (parents[r] != 0) continue;
    stack.emplace_back(r, 1);
    while (!stack.empty()) {
      const auto [i, depth] = stack.back();
      stack.pop_back();
      seen[i] = 1;
      if (depth > limits.max_node_depth)
        throw Error(path, "node hierarchy deeper than " + std::to_string(limits.max_node_depth) + " levels");
      for (std::size_t k : children[i]) stack.emplace_back(k, depth + 1);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!seen[i]) throw Error(path, "node " + nodes[i].first + " lies on a cycle of the node hierarchy");
}

void checkGltfJson(const std::string& path, const char* begin, const char* end, const ImportLimits& limits) {
  const int depth = jsonDepth(begin, end, limits.max_json_depth);
  if (depth > limits.max_json_depth)
    throw Error(path, "JSON nested deeper than " + std::to_string(limits.max_json_depth) + " levels");
  Json doc;
  try {
    doc = Json::parse(begin, end);
  } catch (const Json::exception& e) {
    std::string what = e.what();
    if (const auto p = what.find("] "); what.rfind("[json.exception", 0) == 0 && p != std::string::npos)
      what = what.substr(p + 2);
    throw Error(path, "not valid glTF JSON: " + what);
  }
  if (!doc.is_object()) throw Error(path, "not a glTF document (the JSON is not an object)");
  checkNodeTree(path, doc, limits);
  for (const char* key : {"buffers", "images", "shaders"}) {
    if (!doc.contains(key)) continue;
    for (const auto& [id, item] : members(doc[key])) {
      if (!item->is_object() || !item->contains("uri")) continue;
      const Json& uri = (*item)["uri"];
      const std::string kind = std::string(key).substr(0, std::strlen(key) - 1) + " " + id + " URI";
      if (!uri.is_string()) throw Error(path, kind + " is not a string");
      checkReference(path, uri.get<std::string>(), kind, true);
    }
  }
}

std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

void checkGlb(const std::string& path, const std::string& data, const ImportLimits& limits) {
  const auto* u = reinterpret_cast<const unsigned char*>(data.data());
  if (data.size() < 20 || data.compare(0, 4, "glTF") != 0) {
    // A .glb holding glTF JSON is accepted by assimp: check it as such.
    if (!data.empty() && (data[0] == '{' || std::isspace(static_cast<unsigned char>(data[0]))))
      return checkGltfJson(path, data.data(), data.data() + data.size(), limits);
    throw Error(path, "not a glb file (no 'glTF' header)");
  }
  const std::uint32_t length = le32(u + 8), json_length = le32(u + 12);
  if (length > data.size()) throw Error(path, "glb header declares " + std::to_string(length) + " bytes, the file has " + std::to_string(data.size()));
  if (std::uint64_t(json_length) + 20 > length) throw Error(path, "glb JSON chunk longer than the file");
  if (data.compare(16, 4, "JSON") != 0) throw Error(path, "glb: the first chunk is not JSON");
  checkGltfJson(path, data.data() + 20, data.data() + 20 + json_length, limits);
}

// ---- PLY ----

struct PlyProperty {
  int size = 0;             // scalar size, or the list's item size
  int count_size = 0;       // > 0: a list with a count of this size
  bool integer = true;      // the scalar or list item is an integer type
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> props;
};

int plyTypeSize(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

bool isInteger(const std::string& t) {
  const std::size_t a = (t[0] == '-' || t[0] == '+') ? 1 : 0;
  return a < t.size() && t.size() <= a + 18 && t.find_first_not_of("0123456789", a) == std::string::npos;
}

bool isNumber(const std::string& t) {
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return end != t.c_str() && *end == '\0';
}

// ASCII body: one line per element instance (assimp reads it by lines), every value a number
// of its type, list counts that match the line, face indices inside the vertex range.
void checkPlyAscii(const std::string& path, const std::string& data, std::size_t pos,
                   const std::vector<PlyElement>& elements) {
  std::uint64_t vertices = 0;
  for (const PlyElement& e : elements)
    if (e.name == "vertex") vertices = e.count;
  std::vector<std::string> tokens;
  for (const PlyElement& e : elements) {
    const bool face = e.name == "face";
    for (std::uint64_t i = 0; i < e.count; ++i) {
      tokens.clear();
      while (tokens.empty()) {
        if (pos >= data.size()) throw Error(path, "PLY body shorter than its header declares");
        std::size_t nl = data.find('\n', pos);
        if (nl == std::string::npos) nl = data.size();
        std::istringstream words(data.substr(pos, nl - pos));
        for (std::string w; words >> w;) tokens.push_back(w);
        pos = nl + 1;
      }
      auto refuse = [&](const std::string& why) {
        throw Error(path, "PLY " + e.name + " " + std::to_string(i) + ": " + why);
      };
      std::size_t t = 0;
      for (const PlyProperty& p : e.props) {
        std::uint64_t n = 1;
        if (p.count_size > 0) {
          if (t >= tokens.size() || !isInteger(tokens[t]) || tokens[t][0] == '-') refuse("invalid list count");
          n = std::stoull(tokens[t++]);
          if (face && n == 0) refuse("has no vertex indices");
        }
        if (n > tokens.size() - t) refuse("fewer values than declared");
        for (std::uint64_t k = 0; k < n; ++k, ++t) {
          if (!(p.integer ? isInteger(tokens[t]) : isNumber(tokens[t]))) refuse("'" + tokens[t].substr(0, 20) + "' is not a number of its type");
          if (face && p.count_size > 0 && (tokens[t][0] == '-' || std::stoull(tokens[t]) >= vertices))
            refuse("vertex index " + tokens[t] + " out of range (" + std::to_string(vertices) + " vertices)");
        }
      }
      if (t != tokens.size()) refuse("more values on its line than declared");
    }
  }
}

void checkPly(const std::string& path, const std::string& data) {
  if (data.rfind("ply", 0) != 0) return;  // the importer says what is wrong
  // assimp's PLY reader can loop forever on a header it does not understand: only a header of
  // known lines, ended by end_header, reaches it.
  // The line that is exactly "end_header" (a property line merely containing it is no end).
  std::size_t header_end = std::string::npos, body = data.size();
  for (std::size_t at = 0; at < data.size();) {
    std::size_t nl = data.find('\n', at);
    if (nl == std::string::npos) nl = data.size();
    std::size_t stop = nl;
    while (stop > at && (data[stop - 1] == '\r' || data[stop - 1] == ' ')) --stop;
    if (data.compare(at, stop - at, "end_header") == 0) {
      header_end = at;
      body = std::min(nl + 1, data.size());
      break;
    }
    at = nl + 1;
  }
  if (header_end == std::string::npos) throw Error(path, "PLY header has no end_header line");
  std::istringstream header(data.substr(0, header_end));
  std::string line, format;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    std::istringstream f(line);
    std::string word;
    f >> word;
    if (word == "format") {
      f >> format;
    } else if (word == "element") {
      PlyElement e;
      std::string count;
      f >> e.name >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos || count.size() > 19)
        throw Error(path, "PLY element '" + e.name + "' has an invalid count '" + count + "'");
      e.count = std::stoull(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) throw Error(path, "PLY property before any element");
      std::string type, a, b;
      f >> type;
      PlyProperty p;
      if (type == "list") {
        f >> a >> b;
        p.count_size = plyTypeSize(a);
        p.size = plyTypeSize(b);
        p.integer = b.find("float") == std::string::npos && b != "double";
        if (p.count_size == 0 || p.size == 0) throw Error(path, "PLY list property with unknown types '" + a + " " + b + "'");
      } else {
        p.size = plyTypeSize(type);
        p.integer = type.find("float") == std::string::npos && type != "double";
        if (p.size == 0) throw Error(path, "PLY property of unknown type '" + type + "'");
      }
      elements.back().props.push_back(p);
    } else if (!word.empty() && word != "ply" && word != "comment" && word != "obj_info") {
      throw Error(path, "PLY header line '" + line.substr(0, 40) + "' not understood");
    }
  }
  if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
    throw Error(path, "PLY format '" + format + "' unknown (ascii, binary_little_endian, binary_big_endian)");
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  // Every instance takes at least this many bytes: declared counts must fit in the body.
  const std::uint64_t available = data.size() - body;
  long double needed = 0;
  for (const PlyElement& e : elements) {
    std::uint64_t least = 0;
    for (const PlyProperty& p : e.props) least += ascii ? 2 : std::uint64_t(p.count_size ? p.count_size : p.size);
    needed += (long double)e.count * (long double)std::max<std::uint64_t>(least, ascii ? 1 : 0);
  }
  if (needed > (long double)available)
    throw Error(path, "PLY header declares more elements than the file holds (" + std::to_string(available) +
                          " bytes after the header)");
  if (ascii) return checkPlyAscii(path, data, body, elements);
  // Walk the binary body: list counts, faces with no vertex, and truncation.
  std::size_t pos = body;
  auto readCount = [&](int size) -> std::uint64_t {
    if (pos + std::size_t(size) > data.size()) throw Error(path, "PLY body shorter than its header declares");
    std::uint64_t v = 0;
    for (int i = 0; i < size; ++i) {
      const std::uint64_t byte = static_cast<unsigned char>(data[pos + std::size_t(big ? i : size - 1 - i)]);
      v = v << 8 | byte;
    }
    pos += std::size_t(size);
    return v;
  };
  auto token = [&]() -> std::string {
    while (pos < data.size() && std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    const std::size_t a = pos;
    while (pos < data.size() && !std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    if (a == pos) throw Error(path, "PLY body shorter than its header declares");
    return data.substr(a, pos - a);
  };
  for (const PlyElement& e : elements) {
    const bool face = e.name == "face";
    bool has_list = false;
    std::uint64_t fixed = 0;
    for (const PlyProperty& p : e.props) {
      has_list = has_list || p.count_size > 0;
      fixed += std::uint64_t(p.size);
    }
    if (!has_list && !ascii) {  // fixed-size records: skip at once
      if (fixed * e.count > data.size() - pos) throw Error(path, "PLY body shorter than its header declares");
      pos += std::size_t(fixed * e.count);
      continue;
    }
    if (!has_list && ascii) {  // one line per instance
      for (std::uint64_t i = 0; i < e.count; ++i) {
        const std::size_t nl = data.find('\n', pos);
        if (nl == std::string::npos) {
          if (i + 1 < e.count || pos >= data.size()) throw Error(path, "PLY body shorter than its header declares");
          pos = data.size();
        } else {
          pos = nl + 1;
        }
      }
      continue;
    }
    for (std::uint64_t i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.props) {
        if (p.count_size == 0) {
          if (ascii) token();
          else if ((pos += std::size_t(p.size)) > data.size()) throw Error(path, "PLY body shorter than its header declares");
          continue;
        }
        std::uint64_t n = 0;
        if (ascii) {
          const std::string t = token();
          if (t.find_first_not_of("0123456789") != std::string::npos || t.size() > 9)
            throw Error(path, "PLY " + e.name + " " + std::to_string(i) + ": invalid list count '" + t + "'");
          n = std::stoull(t);
        } else {
          n = readCount(p.count_size);
        }
        if (face && n == 0) throw Error(path, "PLY face " + std::to_string(i) + " has no vertex indices");
        if (ascii) {
          for (std::uint64_t k = 0; k < n; ++k) token();
        } else {
          if (n * std::uint64_t(p.size) > data.size() - pos) throw Error(path, "PLY body shorter than its header declares");
          pos += std::size_t(n * std::uint64_t(p.size));
        }
      }
  }
}

// ---- OFF ----

void checkOff(const std::string& path, std::uintmax_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string line, tokens;
  // The counts follow the keyword (maybe on its line) after '#' comments.
  std::vector<std::string> words;
  auto need = [&] { return !words.empty() && words[0].find("OFF") != std::string::npos ? 4u : 3u; };
  while ((words.empty() || words.size() < need()) && std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream f(line);
    std::string w;
    while (f >> w) words.push_back(w);
  }
  std::size_t k = 0;
  if (!words.empty() && words[0].find("OFF") != std::string::npos) k = 1;
  if (words.size() < k + 2) return;
  // The leading digits, as assimp reads them ("12D" is 12); none is no count.
  auto count = [&](const std::string& w) -> long double {
    const std::size_t digits = std::min(w.find_first_not_of("0123456789"), w.size());
    if (digits == 0 || digits > 30) throw Error(path, "OFF header counts '" + words[k] + " " + words[k + 1] + "' not understood");
    return std::stold(w.substr(0, digits));
  };
  const long double v = count(words[k]), f = count(words[k + 1]);
  // A vertex takes at least "0 0 0 " (6 bytes), a face "0 " (2 bytes).
  if (6 * v + 2 * f > (long double)size)
    throw Error(path, "OFF header declares " + words[k] + " vertices and " + words[k + 1] +
                          " faces, more than the file's " + std::to_string(size) + " bytes can hold");
  // One vertex, then one face, per line: a face of no vertices is refused (as assimp's PLY
  // path cannot take it; the OFF path would drop it silently).
  if (words.size() > k + 3) return;  // data on the header line: an unusual layout, left to the importer
  std::uint64_t seen = 0;
  const auto nv = std::uint64_t(v), nf = std::uint64_t(f);
  while (seen < nv + nf && std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    std::istringstream fields(line);
    std::string first;
    if (!(fields >> first)) continue;
    if (seen >= nv && first == "0")
      throw Error(path, "OFF face " + std::to_string(seen - nv) + " has no vertex indices");
    ++seen;
  }
}

// ---- OBJ ----

void checkObj(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  while (std::getline(in, line)) {
    std::size_t a = line.find_first_not_of(" \t");
    if (a == std::string::npos || line.compare(a, 6, "mtllib") != 0) continue;
    std::istringstream f(line.substr(a + 6));
    std::string name;
    while (f >> name) {
      if (!name.empty() && name.back() == '\r') name.pop_back();
      if (!name.empty()) checkReference(path, name, "mtllib", false);
    }
  }
}

}  // namespace

void checkImportInput(const std::string& path, const ImportLimits& limits) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw Error(path, "no such file");
  if (fs::is_directory(st)) throw Error(path, "is a directory, not a mesh file");
  if (!fs::is_regular_file(st)) throw Error(path, "not a regular file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (ec) throw Error(path, "cannot read the file size: " + ec.message());
  if (size == 0) throw Error(path, "empty file");
  if (size > limits.max_file_bytes)
    throw Error(path, "file too large: " + describeBytes(size) + " (limit " + describeBytes(limits.max_file_bytes) + ")");
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext == ".gltf") {
    const std::string text = readRegularFile(path, limits.max_file_bytes, "mesh file");
    checkGltfJson(path, text.data(), text.data() + text.size(), limits);
  } else if (ext == ".glb") {
    checkGlb(path, readRegularFile(path, limits.max_file_bytes, "mesh file"), limits);
  } else if (ext == ".ply") {
    checkPly(path, readRegularFile(path, limits.max_file_bytes, "mesh file"));
  } else if (ext == ".off") {
    checkOff(path, size);
  } else if (ext == ".obj") {
    checkObj(path);
  }
}

}  // namespace dg
