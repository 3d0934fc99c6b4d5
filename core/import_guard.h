#pragma once
// Checks on a mesh file made before any importer reads it: the file's kind and size for every
// format, and for what still goes to assimp (glTF, glb) what assimp does not bound itself: JSON
// nesting and node hierarchy depth (it recurses on both) and every file the glTF refers to, which
// must lie inside the input's own folder. The formats the project reads itself (OBJ, OFF, PLY,
// STL) are checked by their readers as they read (core/mesh_readers.h), each check in one place.
#include <cstdint>
#include <string>

namespace dg {

struct ImportLimits {
  std::uintmax_t max_file_bytes = std::uintmax_t(1) << 30;  // 1 GiB: ~20 M binary STL triangles
  int max_json_depth = 64;   // glTF JSON nesting ({ and [); real files stay below 10
  int max_node_depth = 256;  // glTF node hierarchy; real scenes stay below 30
};

// Throws dg::Error(path, problem) — the problem naming the limit or the offending reference —
// when the file is not a regular file, is empty or larger than limits.max_file_bytes, or when by
// its extension it is
//   gltf / glb: not well-formed (glb chunk lengths against the file size, JSON nesting beyond
//     max_json_depth, invalid JSON), has a node hierarchy deeper than max_node_depth, a node with
//     two parents, a cycle or a child index out of range, or a buffer, image or shader URI that
//     is absolute, has a scheme other than data:, contains a ".." segment, resolves (through
//     symlinks) outside the file's folder, or names something other than a regular file.
// Reads at most the file itself (never what it refers to); returns normally otherwise.
void checkImportInput(const std::string& path, const ImportLimits& limits = {});

}  // namespace dg
