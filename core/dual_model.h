#pragma once
// The object model of chapter 3 and DESIGN.md: the face table (dual point, sign, offset, area,
// boundary loops, on-hull flag) and the vertex table (faces in cyclic order), the edges that
// follow from it (§3.1.2), the dual object (dual points, dual edges, dual faces), the convex
// hull (§5.6), the model frame (origin at the volume centroid, +y away from the table, §3.2).
// Every position and dual point here is in the model frame, in the file's length units.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/dual_space.h"
#include "core/hull.h"
#include "core/mesh.h"
#include "core/precision.h"
#include "core/tolerances.h"

namespace dg {

struct Face {
  std::string name;     // A, B, …, Z, AA, AB, … (the thesis labels faces by letters)
  Vec3 normal;          // outward unit normal
  double offset = 0;    // d = n·x for x on the face (signed distance of the plane from origin)
  Vec3 dual;            // dual point P' = n/d (§3.1.1)
  int sign = 1;         // +1: outward normal points away from the origin; −1: toward it
  double area = 0;      // file units²
  // Boundary loops as vertex ids: loops[0] the outer loop, counter-clockwise seen from outside
  // (along −normal); the rest are holes, clockwise. Only model vertices (≥ 3 planes) appear.
  std::vector<std::vector<int>> loops;
  // neighbors[l][k]: the face across the edge loops[l][k] → loops[l][k+1] (its "edge plane").
  std::vector<std::vector<int>> neighbors;
  bool on_hull = false;         // the plane supports the object: (7.1.6) / §5.6.2
  std::vector<int> triangles;   // indices into DualModel::mesh.triangles
};

struct Vertex {
  Vec3 position;
  // Faces meeting here, in cyclic order counter-clockwise seen from outside. At least three
  // distinct planes. A face can appear twice when it touches itself at this vertex.
  std::vector<int> faces;
};

struct Edge {
  std::array<int, 2> vertices;  // vertex ids
  std::array<int, 2> faces;     // faces[0] has the edge vertices[0]→vertices[1] in its loop
  bool convex = true;           // false for a concave (reflex) edge
};

// File frame → model frame: x_model = rotation · (x_file − origin_in_file).
struct ModelFrame {
  Vec3 origin_in_file = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();  // rotation_file_to_model
  Vec3 centroid_in_file = Vec3::Zero();
  double origin_shift = 0;           // |origin − centroid| when the clearance rule moved it
  Vec3 toModel(const Vec3& p) const { return rotation * (p - origin_in_file); }
  Vec3 toFile(const Vec3& p) const { return rotation.transpose() * p + origin_in_file; }
  Vec3 directionToFile(const Vec3& v) const { return rotation.transpose() * v; }
  Mat4 modelToFile() const;  // homogeneous 4×4
};

struct ModelOptions {
  Tolerances tolerances;
  int rest_face = -1;  // −1: the stable hull facet with the lowest centroid height
  int body = -1;       // −1: the largest closed body
  // When set, dualize from this point (file frame) instead of the centroid; it must keep every
  // face plane clear by the clearance tolerance or building throws.
  std::optional<Vec3> origin_in_file;
};

struct DualModel {
  std::string source;
  int bodies = 1, body = 0;
  std::vector<BodyInfo> body_info;
  // The tolerances in force: those asked for, each length raised where the input's precision
  // would undercut it (core/precision.h). Everything downstream reads these.
  Tolerances tolerances;
  Tolerances requested_tolerances;  // as given in ModelOptions
  InputPrecision precision;         // of the file's coordinates (file units)
  Vec3 bbox_min = Vec3::Zero(), bbox_max = Vec3::Zero();  // the body's box, file frame
  // The part's size, the scale of every relative tolerance (file units): twice the largest
  // distance of a vertex from the vertices' mean — a box's diagonal for a box, and unlike the
  // axis-aligned box's diagonal the same however the part is turned in its file.
  double diagonal = 0;
  // The smallest feature of the part, file units: its shortest model edge.
  double feature_size = 0;
  // The narrowest margin by which a coplanar-merge decision cleared its threshold, file units:
  // how far a vertex would have to move to turn it (an angle's margin as the triangle's height
  // times the angle). Rounding of the input well below it cannot change the faces.
  double decision_margin = 0;
  // Roll 0's approach for a vertical grasp axis (model frame, horizontal, unit): from the centre
  // of the resting facet towards its vertex of lowest point index, so it moves with the part
  // (the model frame's x follows the file's axes and would not).
  Vec3 level_reference = Vec3(0, 0, -1);
  ModelFrame frame;
  TriangleMesh mesh;             // the body in the model frame (rendering, oracles)
  std::vector<int> triangle_face;  // face id of each mesh triangle
  std::vector<Face> faces;
  std::vector<Vertex> vertices;
  std::vector<Edge> edges;
  std::vector<HullFacet> hull;
  int rest_hull_facet = -1;  // the hull facet the object rests on
  int rest_face = -1;        // the model face in the table plane, −1 if that facet is constructed
  Vec3 table_dual;           // dual point of the table plane, on the −v axis (§5.5.2)
  bool convex = true;        // every edge convex
  bool hull_from_faces = false;  // the body is convex, so the hull's facets are its own planes
                                 // (no qhull run)
  int degenerate_triangles = 0;
  int dropped_boundary_points = 0;  // boundary points on only two planes (not model vertices)
  double volume = 0;

  // The dual object (§3.1.2): dual edge k joins the dual points of edges[k].faces; the dual
  // face of vertex v is the polygon through the dual points of vertices[v].faces.
  std::array<Vec3, 2> dualEdge(int edge) const;
  std::vector<Vec3> dualFace(int vertex) const;
  // Vertex ids of face f's loops flattened (outer first).
  std::vector<int> faceVertices(int f) const;
};

// One line for a user when the input's precision limits this model (empty when it does not):
// tolerances raised for a part far from its file origin, or a file too coarse for the part's
// features (feature_size below PrecisionMultiples::features × the quantization, or a merge
// decision within PrecisionMultiples::decisions × the position error of its threshold).
std::string precisionWarning(const DualModel& model);

// Builds the model from a prepared mesh (file frame). Throws dg::Error on a bad rest face.
DualModel buildDualModel(const LoadedMesh& mesh, const ModelOptions& options = {});

// loadMesh + buildDualModel.
DualModel loadDualModel(const std::string& path, const ModelOptions& options = {});

// Face label for an index: 0→A … 25→Z, 26→AA …
std::string faceName(int index);

}  // namespace dg
