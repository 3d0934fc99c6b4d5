#pragma once
// Readers that keep every digit a file holds: OBJ, OFF, PLY and STL (ascii and binary) read in
// double precision (std::from_chars, correctly rounded), with the file's own quantization measured as they
// read (core/precision.h). assimp, built in single precision on Debian, reads the other formats
// (glTF 2 / glb); docs/MODEL.md says why these readers are the project's own.
#include <array>
#include <string>
#include <vector>

#include "core/mesh.h"

namespace dg {

// Limits checked before anything is allocated for a declared count.
struct ReaderLimits {
  long long max_vertices = 100'000'000;
  long long max_faces = 100'000'000;
  int max_face_vertices = 100'000;  // vertices of one polygon
};

// True when `ext` (lower case, no dot) is read here rather than by assimp.
bool readsNatively(const std::string& ext);

// Reads `path` (a regular, non-empty file whose extension passed readsNatively) into a triangle
// soup in file units; polygons are triangulated (ear clipping in their own plane). Sets
// out.precision. Throws dg::Error naming the file for malformed content: a bad header, a count
// that the file's size cannot hold, a face with fewer than 3 vertices or an index out of range,
// a non-finite or unparsable coordinate.
// One polygon (indices into `positions`, in order) as triangles appended to `out`, oriented as
// the polygon: a fan when it is convex in its own plane, ear clipping otherwise.
void triangulatePolygon(const std::vector<Vec3>& positions, const std::vector<int>& polygon,
                        std::vector<std::array<int, 3>>& out);

TriangleMesh readMeshNative(const std::string& path, const std::string& ext, const ReaderLimits& limits = {});

}  // namespace dg
