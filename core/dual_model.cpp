#include "core/dual_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <numeric>
#include <cstdio>

#include "core/error.h"
#include "core/dual_model_steps.h"
#include "core/feature_names.h"
#include "core/mesh_steps.h"
#include "core/self_intersection.h"
#include "core/polygon.h"

namespace dg {

using namespace model_steps;

std::string precisionWarning(const DualModel& m) {
  const PrecisionMultiples k;
  const double q = m.precision.quantization, e = m.precision.positionError();
  const bool small_features = q > 0 && m.feature_size < k.features * q;
  const bool close_decisions = e > 0 && m.decision_margin < k.decisions * e;
  if (small_features || close_decisions) {
    char buf[480];
    if (small_features)
      std::snprintf(buf, sizeof buf,
                    "the file is too coarse for the part's size: its %s coordinates resolve %.2g (file units) "
                    "here, and its shortest edge is %.2g, less than %g times that; faces may split or merge "
                    "differently in a finer file",
                    m.precision.encoding.c_str(), q, m.feature_size, k.features);
    else
      std::snprintf(buf, sizeof buf,
                    "the file is too coarse for the part's size: its %s coordinates resolve %.2g (file units) "
                    "here, and a coplanar merge cleared its threshold by only %.2g; faces may split or merge "
                    "differently in a finer file",
                    m.precision.encoding.c_str(), q, m.decision_margin);
    return buf;
  }
  return precisionNote(m.requested_tolerances, m.tolerances, m.precision, m.diagonal,
                       0.5 * (m.bbox_min + m.bbox_max));
}

std::string faceName(int index) {
  std::string s;
  int i = index;
  do {
    s.insert(s.begin(), char('A' + i % 26));
    i = i / 26 - 1;
  } while (i >= 0);
  return s;
}

Mat4 ModelFrame::modelToFile() const {
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = rotation.transpose();
  m.block<3, 1>(0, 3) = origin_in_file;
  return m;
}

std::array<Vec3, 2> DualModel::dualEdge(int e) const {
  return {faces[edges[e].faces[0]].dual, faces[edges[e].faces[1]].dual};
}

std::vector<Vec3> DualModel::dualFace(int v) const {
  std::vector<Vec3> out;
  for (int f : vertices[v].faces) out.push_back(faces[f].dual);
  return out;
}

std::vector<int> DualModel::faceVertices(int f) const {
  std::vector<int> out;
  for (const auto& loop : faces[f].loops) out.insert(out.end(), loop.begin(), loop.end());
  return out;
}

namespace {

// buildDualModel, with the twins of the mesh's half-edges when the caller has them (loadDualModel
// from prepareMesh's own matching); empty: matched here.
DualModel buildModel(const LoadedMesh& loaded, const ModelOptions& options, std::vector<int> twin) {
  const TriangleMesh& file_mesh = loaded.mesh;  // file frame
  const int nt = int(file_mesh.triangles.size());
  const int nv = int(file_mesh.positions.size());
  if (nt < 4) throw Error(loaded.source, "too few triangles for a solid");

  DualModel model;
  model.source = loaded.source;
  model.bodies = int(loaded.bodies.size());
  model.body = loaded.body;
  model.body_info = loaded.bodies;
  model.degenerate_triangles = loaded.degenerate_triangles;
  model.self_intersection_checked = loaded.self_intersection_checked;
  model.precision = file_mesh.precision;
  model.bbox_min = model.bbox_max = file_mesh.positions.empty() ? Vec3::Zero() : file_mesh.positions[0];
  for (const Vec3& p : file_mesh.positions) {
    model.bbox_min = model.bbox_min.cwiseMin(p);
    model.bbox_max = model.bbox_max.cwiseMax(p);
  }
  {
    Vec3 mean = Vec3::Zero();
    for (const Vec3& p : file_mesh.positions) mean += p;
    mean /= double(std::max<size_t>(1, file_mesh.positions.size()));
    double r2 = 0;
    for (const Vec3& p : file_mesh.positions) r2 = std::max(r2, (p - mean).squaredNorm());
    model.diagonal = 2 * std::sqrt(r2);
  }
  const double diag = model.diagonal;
  model.requested_tolerances = options.tolerances;
  model.tolerances = effectiveTolerances(options.tolerances, diag, model.precision);
  const Tolerances& tol = model.tolerances;

  // Everything below works in a frame centred on the part (the file frame moved by `centre`),
  // so that no difference of two far-off coordinates adds rounding to what the file carries.
  const Vec3 centre = 0.5 * (model.bbox_min + model.bbox_max);
  TriangleMesh centred;
  centred.triangles = file_mesh.triangles;
  centred.positions.resize(file_mesh.positions.size());
  for (size_t v = 0; v < centred.positions.size(); ++v) centred.positions[v] = file_mesh.positions[v] - centre;
  const TriangleMesh& fm = centred;
  const double off_tol = tol.coplanar_offset * diag;

  // The hull needs only the vertices: from 2 000 of them qhull runs beside steps 1–3 (its own
  // qhT, so reentrant); an exception reaches get() below. Smaller ones build it in place: a
  // first thread in a process (stack, malloc arena) costs about as much as qhull's ~1 ms there.
  // A surface with no reflex edge between its triangles may be convex: its hull then comes from
  // its own faces (decided after step 3), and qhull runs only when that fails.
  const HullOptions hopt{tol.coplanar_angle, tol.coplanar_offset};  // the raised offset
  if (twin.size() != 3 * fm.triangles.size()) {
    HalfEdges he = matchHalfEdges(fm.triangles, nv);
    if (he.defects.count() > 0) throw Error("mesh is not closed (internal)");  // prepareMesh's promise
    twin = std::move(he.twin);
  }
  const bool maybe_convex = noReflexEdge(fm, twin, off_tol);
  constexpr int kParallelHullVertices = 2000;
  std::future<std::vector<HullFacet>> hull_job;
  if (!maybe_convex)
    hull_job = std::async(nv >= kParallelHullVertices ? std::launch::async : std::launch::deferred,
                          [&fm, hopt] { return convexHull(fm.positions, hopt); });

  // ---- 1. Planar faces (§3.1): coplanar triangles merged, planes fitted, equal planes classed.
  PlanarFaces faces = mergeCoplanarTriangles(fm, twin, tol, diag, model.precision.positionError());
  const int nf = faces.size();
  const std::vector<PlaneFit>& plane = faces.plane;

  // ---- 2. Vertex table (§3.1.2).
  VertexTable vtable = vertexTable(fm, twin, faces);

  // ---- 3. Boundary loops and model vertices (§3.1.2).
  FaceLoops loops = boundaryLoops(fm, twin, faces);
  ModelVertices mv = modelVertices(fm, vtable, loops);
  model.dropped_boundary_points = mv.dropped;

  // ---- 4. Origin (§3.2): the volume centroid, moved when a face plane passes too close;
  // the hull (§5.6) from the faces when they form a convex surface (§5.1), else from qhull.
  double volume = 0;
  const Vec3 centroid = volumeCentroid(fm, &volume);
  model.volume = volume;
  const bool convex_surface = maybe_convex && facesFormConvexSurface(fm, twin, faces, loops, centroid, off_tol);
  std::vector<HullFacet> hull_file;
  if (convex_surface) {
    hull_file = hullOfConvexFaces(fm, faces);
    model.hull_from_faces = true;
  } else {
    hull_file = hull_job.valid() ? hull_job.get() : convexHull(fm.positions, hopt);
  }
  const double clearance = tol.plane_clearance * diag;
  Vec3 origin = centroid;
  if (options.origin_in_file) {
    origin = *options.origin_in_file - centre;
    if (!origin.allFinite()) throw Error(loaded.source, "origin is not finite");
    double c = minPlaneClearance(plane, origin);
    if (c < clearance) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "a face plane passes within %.3g file units of the chosen origin (needs %.3g)",
                    c, clearance);
      throw Error(loaded.source, buf + roundingHint(options.tolerances, tol, model.precision));
    }
  } else if (minPlaneClearance(plane, centroid) < clearance) {
    const std::optional<Vec3> clear = clearOrigin(plane, centroid, hull_file, clearance, diag);
    if (!clear) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "no origin near the centroid keeps every face plane clear by %.3g file units",
                    clearance);
      throw Error(loaded.source, buf + roundingHint(options.tolerances, tol, model.precision));
    }
    origin = *clear;
  }
  model.frame.centroid_in_file = centroid;
  model.frame.origin_in_file = origin;
  // Only a move made here counts as a shift: a chosen origin is where it was asked to be.
  model.frame.origin_shift = options.origin_in_file ? 0.0 : (origin - centroid).norm();

  // ---- 5. Resting face: the stable hull facet with the lowest centroid (§3.2, +y up), or the
  // facet of the face asked for.
  assignHullFaces(hull_file, fm, faces, centroid, tol, diag, convex_surface);
  int rest = -1;
  if (options.rest_face >= 0) {
    if (options.rest_face >= nf)
      throw Error(loaded.source, "rest face " + std::to_string(options.rest_face) +
                                     " does not exist (faces 0.." + std::to_string(nf - 1) + ")");
    rest = hullFacetOfFace(hull_file, options.rest_face);
    if (rest < 0) {
      throw Error(loaded.source, "face " + std::to_string(options.rest_face) +
                                     " is not on the convex hull, so the object cannot rest on it" +
                                     roundingHint(options.tolerances, tol, model.precision));
    }
  } else if (isPolygonFile(loaded.source)) {
    rest = polygonRestFacet(hull_file);  // a polygon rests on an edge, its file axes kept (core/polygon.h)
    if (rest < 0) rest = stableRestFacet(hull_file, centroid, off_tol);
  } else {
    rest = stableRestFacet(hull_file, centroid, off_tol);
  }

  // ---- 6. Model frame (§3.2). The resting face's own fitted plane when there is one, so that
  // its dual point lies on the −v axis exactly (the hull facet is fitted to all of the facet's
  // points, a slightly other plane); the table plane is then that face's plane.
  const int rest_face = hull_file[rest].face;
  if (rest_face >= 0) {
    hull_file[rest].normal = plane[rest_face].normal;
    hull_file[rest].offset = plane[rest_face].offset;
  }
  model.frame.rotation = modelRotation(hull_file[rest].normal);
  const Mat3& R = model.frame.rotation;

  // ---- 7. Everything into the model frame: mesh, face table, vertex table.
  model.mesh.positions.resize(nv);
  for (int v = 0; v < nv; ++v) model.mesh.positions[v] = model.frame.toModel(fm.positions[v]);
  model.faces = modelFaces(fm, twin, faces, loops, mv, R, origin);
  // The last reads of the centred triangles and of the faces' triangle map: moved, not copied
  // (12 and 4 MB of fresh pages at a million triangles).
  model.mesh.triangles = std::move(centred.triangles);
  model.triangle_face = std::move(faces.tri_face);
  model.vertices = modelVertexTable(model.mesh.positions, std::move(vtable), mv);
  // Steps 1–3's tables are not read below: released before the edges and the hull placement,
  // where the build's memory peaks.
  const double merge_margin = faces.decision_margin;
  faces = PlanarFaces{};
  twin = std::vector<int>{};
  vtable = VertexTable{};
  loops = FaceLoops{};
  mv = ModelVertices{};
  centred = TriangleMesh{};

  // ---- 8. Edges (§3.1.2).
  model.edges = modelEdges(model.faces, model.vertices);
  model.convex = model.bodies == 1 &&
                 std::all_of(model.edges.begin(), model.edges.end(), [](const Edge& e) { return e.convex; });

  // ---- 9. Hull in the model frame and the on-hull flags in the dual domain (§5.6.2, (7.1.6)).
  placeHull(model, std::move(hull_file), rest, origin);
  model.decision_margin = std::min(merge_margin, diag);  // no decision at all: nothing to turn
  model.feature_size = diag;
  for (const Edge& e : model.edges)
    model.feature_size = std::min(
        model.feature_size, (model.vertices[size_t(e.vertices[0])].position - model.vertices[size_t(e.vertices[1])].position).norm());
  // Back to the file frame: the centred frame was the file frame moved by `centre`.
  model.frame.origin_in_file += centre;
  model.frame.centroid_in_file += centre;
  applyFeatureNames(model, readFeatureNames(loaded.source));  // the file's own names, if any
  return model;
}

}  // namespace

DualModel buildDualModel(const LoadedMesh& loaded, const ModelOptions& options) { return buildModel(loaded, options, {}); }

DualModel loadDualModel(const std::string& path, const ModelOptions& options) {
  LoadOptions lo;
  lo.weld = options.tolerances.weld;
  lo.degenerate_area = options.tolerances.degenerate_area;
  lo.body = options.body;
  // loadMesh + buildDualModel, with loadMesh's last step, the self-intersection search, run
  // beside the build: both only read the prepared body, and the build's steps are mostly serial
  // while the search fills every core. The search's verdict still comes first: a
  // self-intersecting body throws its error whatever the build did, as loadMesh would have.
  mesh_steps::UncheckedBody body = mesh_steps::prepareBody(importMesh(path), path, lo, true);
  const TriangleMesh& mesh = body.loaded.mesh;
  auto search = [&] { return requireNoSelfIntersection(mesh, path, body.contact, body.hint); };
  constexpr size_t kBesideTriangles = 20000;  // below, a thread costs about what it saves
  if (mesh.triangles.size() < kBesideTriangles) {
    body.loaded.self_intersection_checked = search();
    return buildModel(body.loaded, options, std::move(body.twin));
  }
  std::future<bool> checked = std::async(std::launch::async, search);
  DualModel model;
  std::exception_ptr failed;
  try {
    model = buildModel(body.loaded, options, std::move(body.twin));
  } catch (...) {
    failed = std::current_exception();
  }
  model.self_intersection_checked = checked.get();  // rethrows the search's error
  if (failed) std::rethrow_exception(failed);
  return model;
}

}  // namespace dg
