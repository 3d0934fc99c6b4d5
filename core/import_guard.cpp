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
  }
  // OBJ, OFF, PLY and STL go to the project's own readers (core/mesh_readers.h), which check
  // their declared counts, faces and values as they read; they never open another file.
}

}  // namespace dg
