#include "core/dualization_origin.h"

#include <cmath>
#include <cstdio>
#include <limits>

#include "core/dual_model_steps.h"
#include "core/error.h"

namespace dg {

OriginClearance originClearance(const DualModel& m, const Vec3& origin_in_file) {
  OriginClearance c;
  c.needed = m.tolerances.plane_clearance * m.diagonal;
  c.distance = std::numeric_limits<double>::infinity();
  const Vec3 o = m.frame.toModel(origin_in_file);  // the proposed origin in the current model frame
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const double d = std::abs(m.faces[f].offset - m.faces[f].normal.dot(o));
    if (d < c.distance) c.distance = d, c.face = int(f);
  }
  return c;
}

std::string originRefusal(const DualModel& m, const OriginClearance& c, const std::string& unit) {
  const std::string u = unit.empty() ? "file units" : unit;
  const std::string face = c.face >= 0 ? m.faces[size_t(c.face)].name : "?";
  char buf[240];
  if (c.distance > 0)
    std::snprintf(buf, sizeof buf, "the origin lies within %.3g %s of face %s's plane; needs %.3g %s", c.distance, u.c_str(),
                  face.c_str(), c.needed, u.c_str());
  else
    std::snprintf(buf, sizeof buf, "the origin lies on face %s's plane; needs %.3g %s", face.c_str(), c.needed, u.c_str());
  return buf;
}

namespace {

// The centroid moved off the face planes as buildDualModel moves it (model_steps::clearOrigin):
// the planes and hull facets written about the centroid with the file's axes, so the search
// runs on the same directions as in the build. Throws when no point near it is clear.
Vec3 clearedCentroid(const DualModel& m, const std::string& unit) {
  const Mat3& R = m.frame.rotation;
  const Vec3 c = m.frame.toModel(m.frame.centroid_in_file);
  std::vector<PlaneFit> planes(m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f)
    planes[f] = {R.transpose() * m.faces[f].normal, m.faces[f].offset - m.faces[f].normal.dot(c)};
  std::vector<HullFacet> hull(m.hull.size());
  for (size_t h = 0; h < m.hull.size(); ++h) {
    hull[h].normal = R.transpose() * m.hull[h].normal;
    hull[h].offset = m.hull[h].offset - m.hull[h].normal.dot(c);
  }
  const double clearance = m.tolerances.plane_clearance * m.diagonal;
  const std::optional<Vec3> moved = model_steps::clearOrigin(planes, Vec3::Zero(), hull, clearance, m.diagonal);
  if (!moved) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "no origin near the centroid keeps every face plane clear by %.3g %s", clearance,
                  unit.empty() ? "file units" : unit.c_str());
    throw Error(m.source, buf);
  }
  return m.frame.centroid_in_file + *moved;
}

}  // namespace

void moveDualizationOrigin(DualModel& m, const std::optional<Vec3>& origin_in_file, const std::string& unit) {
  Vec3 target;
  if (origin_in_file) {
    if (!origin_in_file->allFinite()) throw Error(m.source, "origin is not finite");
    target = *origin_in_file;
    const OriginClearance c = originClearance(m, target);
    if (!c.clear()) throw Error(m.source, originRefusal(m, c, unit));
  } else {
    target = m.frame.centroid_in_file;
    if (!originClearance(m, target).clear()) target = clearedCentroid(m, unit);
  }
  // Nothing is changed above this line: a refusal leaves the model as it was.
  const Vec3 s = m.frame.toModel(target);  // the new origin in the current model frame
  // §3.2: about origin o the plane n·x = d has offset d − n·o, dual point n/(d − n·o) (§3.1.1).
  for (Face& f : m.faces) {
    f.offset -= f.normal.dot(s);
    f.dual = dualPoint(f.normal, f.offset);
    f.sign = dualSign(f.offset);
  }
  for (HullFacet& h : m.hull) {
    h.offset -= h.normal.dot(s);
    h.dual = dualPoint(h.normal, h.offset);
    for (Vec3& p : h.polygon) p -= s;
  }
  // The model frame moves with the origin; its axes stay.
  for (Vec3& p : m.mesh.positions) p -= s;
  for (Vertex& v : m.vertices) v.position -= s;
  if (m.rest_hull_facet >= 0) m.table_dual = m.hull[size_t(m.rest_hull_facet)].dual;
  m.frame.origin_in_file = target;
  m.frame.origin_shift = origin_in_file ? 0.0 : (target - m.frame.centroid_in_file).norm();
}

}  // namespace dg
