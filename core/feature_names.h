#pragma once
// Names a file gives its faces and vertices, so the thesis's objects keep the thesis's names
// (Fig. 1: faces A–J, vertices v(1)–v(16) of its vertex list; Fig. 12: faces A–F). An OBJ opts
// in with comment lines before its first vertex:
//   #@face-names groups          each "g NAME" group is one face, named NAME
//   #@vertex-names N1 N2 …       names of the file's "v" lines, in order
// The names are matched to the model by geometry (a point of each group's first polygon, each
// named vertex's position), so welding, body choice and face order do not matter. Names are
// single tokens without ',', '+' or '-' (labels append the sign: "B,C+").
#include <string>
#include <utility>
#include <vector>

#include "core/dual_space.h"

namespace dg {

struct DualModel;

struct FeatureNames {
  std::vector<std::pair<std::string, Vec3>> faces;     // name, a point inside the face (file frame)
  std::vector<std::pair<std::string, Vec3>> vertices;  // name, the vertex position (file frame)
  bool empty() const { return faces.empty() && vertices.empty(); }
};

// A name a file may give a face or vertex: one word of at most 32 characters without ',', '+',
// '-' or '#', and not an id ("12", "f12", "v12", "e12").
bool validFeatureName(const std::string& name);

// The names declared in `path` (empty when it is not an OBJ, cannot be read, or declares none);
// for a polygon file (core/polygon.h) the names of its edges and caps.
// Reads only the leading comments unless the file declares names. Throws dg::Error naming the
// file for a malformed declaration: a bad name, a repeated name, more names than vertices.
FeatureNames readFeatureNames(const std::string& path);

// Gives the model's faces and vertices the names whose points they hold: a face whose triangles
// contain the point (within 1e-9 of the diagonal of its plane), a vertex at the position (same
// tolerance). Names that match nothing (a mesh moved after reading) are left out; faces
// without a name keep theirs (A, B, … by id).
void applyFeatureNames(DualModel& model, const FeatureNames& names);

// Face by name ("B"), id ("7") or "f<K>"; vertex by name ("v(3)"), id or "v<K>". −1 when none.
int findFace(const DualModel& model, const std::string& token);
int findVertex(const DualModel& model, const std::string& token);

// A vertex's name, or "v<K>" (its id) when the file gave it none.
std::string vertexLabel(const DualModel& model, int vertex);
// An edge by the two faces it joins, as the labels name them: "B/I" (edges carry no labels of
// their own, so an id would name nothing the user can see).
std::string edgeLabel(const DualModel& model, int edge);

}  // namespace dg
