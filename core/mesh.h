#pragma once
// Triangle meshes as read from files, and their preparation into one closed, outward-oriented
// 2-manifold body (issue: loading real meshes). Positions are in the file's frame and units.
#include <array>
#include <string>
#include <vector>

#include "core/dual_space.h"
#include "core/precision.h"
#include "core/tolerances.h"

namespace dg {

struct TriangleMesh {
  std::vector<Vec3> positions;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside once prepared
  InputPrecision precision;  // how finely the source resolved the positions (file units)
};

// One closed body found in a file.
struct BodyInfo {
  int triangles = 0;
  int vertices = 0;
  double volume = 0;  // enclosed volume, file units³ (positive after orientation is fixed)
  Vec3 bbox_min = Vec3::Zero(), bbox_max = Vec3::Zero();
};

struct LoadOptions {
  double weld = Tolerances{}.weld;                        // × bounding-box diagonal
  double degenerate_area = Tolerances{}.degenerate_area;  // × diagonal²
  int body = -1;  // which closed body to keep; −1 = the largest by volume
};

struct LoadedMesh {
  std::string source;          // the path as given
  TriangleMesh mesh;           // the chosen body: welded, closed, manifold, outward (file frame)
  std::vector<BodyInfo> bodies;  // every closed body in the file, largest first
  int body = 0;                  // index into bodies of the chosen one
  int degenerate_triangles = 0;  // skipped: zero area or repeated vertex after welding
  int raw_vertices = 0;          // vertex count before welding
  int flipped_bodies = 0;        // bodies whose orientation was inverted (inward in the file)
  int split_vertices = 0;        // pinched vertices (several triangle fans) split, one per fan
  // False when the exact self-intersection search stopped at its budget (long thin triangles
  // overlapping pairwise, core/self_intersection.h): the body was not fully checked.
  bool self_intersection_checked = true;
};

// Reads a file into one triangle soup, positions in file units, with the file's precision:
// OBJ, OFF (also the keyword-less "V F E" header), PLY and STL (ascii/binary) in double
// precision by core/mesh_readers.h, glTF 2 / glb with assimp (single precision). Throws
// dg::Error naming the file for a missing file, a directory, an unknown format, an empty or
// unreadable file, and non-finite coordinates.
TriangleMesh importMesh(const std::string& path);

// Welds, drops degenerate triangles, splits into connected bodies, refuses what is not a closed
// 2-manifold (message: how many open and non-manifold edges, and where one is), fixes inward
// orientation, and keeps the chosen body. `source` names the file in error messages.
LoadedMesh prepareMesh(const TriangleMesh& raw, const std::string& source,
                       const LoadOptions& options = {});

// importMesh then prepareMesh.
LoadedMesh loadMesh(const std::string& path, const LoadOptions& options = {});

// Signed volume of a closed triangle mesh (divergence theorem), file units³; negative when the
// triangles face inward.
double signedVolume(const TriangleMesh& mesh);

// Writes the mesh as binary STL (float32, little-endian, facet normals from the winding), the
// 80-byte header starting with `header`. Written to PATH.part and renamed, so PATH is whole or
// absent; throws dg::Error naming the path when it cannot be written.
void writeBinaryStl(const TriangleMesh& mesh, const std::string& path, const std::string& header = "dualgrasp");

// Axis-aligned bounding-box diagonal length of the positions (0 for none).
double boundingDiagonal(const std::vector<Vec3>& positions);

}  // namespace dg
