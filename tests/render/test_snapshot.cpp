// The renderer against hand-made models: image format, both halves drawn, the render-ID pass
// at projected face centres and dual points, overlay ids, determinism.
#include <gtest/gtest.h>

#include <stb_image.h>

#include <cmath>
#include <string>
#include <vector>

#include "hand_models.h"
#include "render/ids.h"
#include "render/snapshot.h"
#include "render_fixture.h"

using namespace dg;
using namespace dg::render;
using dg::testing::gl;

namespace {

SnapshotOptions small(ViewMode view = ViewMode::Both) {
  SnapshotOptions o;
  o.width = view == ViewMode::Both ? 480 : 240;
  o.height = 240;
  o.view = view;
  return o;
}

// Fraction of pixels in [x0, x1) that differ from the background.
double coverage(const Image& im, int x0, int x1, const Color& bg) {
  long differ = 0, total = 0;
  for (int y = 0; y < im.height; ++y)
    for (int x = x0; x < x1; ++x, ++total) {
      const auto* p = im.pixel(x, y);
      int d = 0;
      for (int k = 0; k < 3; ++k) d += std::abs(int(p[k]) - int(std::lround(bg[size_t(k)] * 255)));
      differ += d > 12;
    }
  return double(differ) / double(total);
}

// Cosine between face f's normal and the direction to the eye (> 0: turned toward it).
double towardCamera(const DualModel& m, int f, const ViewTransform& t) {
  Eigen::Matrix4f inv = t.view.inverse();
  Vec3 eye(inv(0, 3), inv(1, 3), inv(2, 3));
  return m.faces[size_t(f)].normal.dot((eye - faceAnchor(m, f)).normalized());
}
bool facesCamera(const DualModel& m, int f, const ViewTransform& t) {
  return towardCamera(m, f, t) > 0;
}

// Oracle for occlusion: does the segment eye → p cross a mesh triangle of a face other than f
// (Möller–Trumbore)?
bool occluded(const DualModel& m, int f, const Vec3& p, const ViewTransform& t) {
  Eigen::Matrix4f inv = t.view.inverse();
  Vec3 eye(inv(0, 3), inv(1, 3), inv(2, 3));
  Vec3 dir = p - eye;
  for (size_t k = 0; k < m.mesh.triangles.size(); ++k) {
    if (m.triangle_face[k] == f) continue;
    const auto& tri = m.mesh.triangles[k];
    Vec3 a = m.mesh.positions[size_t(tri[0])], b = m.mesh.positions[size_t(tri[1])],
         c = m.mesh.positions[size_t(tri[2])];
    Vec3 e1 = b - a, e2 = c - a, h = dir.cross(e2);
    double det = e1.dot(h);
    if (std::abs(det) < 1e-12) continue;
    Vec3 s = (eye - a) / det;
    double u = s.dot(h), v;
    Vec3 q = s.cross(e1);
    v = dir.dot(q);
    double tt = e2.dot(q);
    if (u > -1e-9 && v > -1e-9 && u + v < 1 + 1e-9 && tt > 1e-6 && tt < 1 - 1e-6) return true;
  }
  return false;
}

uint32_t idAt(const IdImage& ids, const Vec2& p) { return ids.at(int(p.x()), int(p.y())); }

}  // namespace

TEST(Snapshot, ImageSizeFormatAndBothHalvesDrawn) {
  DG_REQUIRE_GL();
  DualModel m = dg::testing::lPrism();
  SnapshotOptions o = small();
  Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
  dg::testing::keep(s.frame.color, "lprism_both");
  ASSERT_EQ(s.frame.color.width, 480);
  ASSERT_EQ(s.frame.color.height, 240);
  ASSERT_EQ(s.frame.color.rgba.size(), size_t(480 * 240 * 4));
  ASSERT_EQ(s.frame.ids.ids.size(), size_t(480 * 240));
  ASSERT_TRUE(s.real && s.dual);
  EXPECT_EQ(s.real->viewport.width, 240);
  EXPECT_EQ(s.dual->viewport.x, 240);
  // Both halves hold the object / its dual, not just background.
  EXPECT_GT(coverage(s.frame.color, 0, 240, o.frame.background), 0.08);
  EXPECT_GT(coverage(s.frame.color, 240, 480, o.frame.background), 0.05);
  // The left half's ids are real-view kinds only, the right half's dual kinds only.
  int faces_left = 0, dual_right = 0, wrong = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 480; ++x) {
      IdKind k = idKind(s.frame.ids.at(x, y));
      if (x < 240) faces_left += k == IdKind::Face, wrong += k == IdKind::DualPoint || k == IdKind::DualFace;
      else dual_right += k == IdKind::DualPoint || k == IdKind::DualFace, wrong += k == IdKind::Face;
    }
  EXPECT_GT(faces_left, 2000);
  EXPECT_GT(dual_right, 200);
  EXPECT_EQ(wrong, 0);
  // PNG bytes start with the PNG signature.
  auto png = encodePng(s.frame.color);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png[1], 'P');
  EXPECT_EQ(png[2], 'N');
  EXPECT_EQ(png[3], 'G');
}

// The PNG encoder (stb's writer over zlib) is lossless: a decoder gives back every pixel, and the
// file is far smaller than the raw pixels.
TEST(Snapshot, PngDecodesToTheRenderedPixels) {
  DG_REQUIRE_GL();
  const Snapshot s = renderSnapshot(*gl().renderer, dg::testing::lPrism(), {}, small());
  const Image& im = s.frame.color;
  const std::vector<std::uint8_t> png = encodePng(im);
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load_from_memory(png.data(), int(png.size()), &w, &h, &n, 3);
  ASSERT_NE(px, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, im.width);
  EXPECT_EQ(h, im.height);
  long wrong = 0;
  for (size_t i = 0; i < size_t(w) * size_t(h); ++i)
    for (int k = 0; k < 3; ++k) wrong += px[3 * i + size_t(k)] != im.rgba[4 * i + size_t(k)];
  stbi_image_free(px);
  EXPECT_EQ(wrong, 0);
  EXPECT_LT(png.size(), size_t(w) * size_t(h) * 3 / 4);
}

TEST(Snapshot, IdPassShowsEachVisibleFaceAtItsCentre) {
  DG_REQUIRE_GL();
  DualModel m = dg::testing::lPrism();
  int checked_visible = 0, checked_hidden = 0;
  for (double az : {35.0, 160.0, -70.0}) {
    for (double el : {25.0, -30.0}) {
      SnapshotOptions o = small(ViewMode::Real);
      o.rotation = {az, el};
      o.real.table = false;  // the table would hide faces seen from below
      o.real.axes = false;   // the axes pass through the caps' centres
      Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
      for (int f = 0; f < int(m.faces.size()); ++f) {
        Vec2 px;
        ASSERT_TRUE(s.real->project(faceAnchor(m, f), px));
        uint32_t id = idAt(s.frame.ids, px);
        const double cosine = towardCamera(m, f, *s.real);
        if (std::abs(cosine) < 0.2) continue;  // grazing: the centre may sit under an edge line
        if (cosine > 0 && !occluded(m, f, faceAnchor(m, f), *s.real)) {
          EXPECT_EQ(id, makeId(IdKind::Face, uint32_t(f)))
              << "face " << m.faces[size_t(f)].name << " az " << az << " el " << el;
          ++checked_visible;
        } else {
          EXPECT_NE(id, makeId(IdKind::Face, uint32_t(f))) << "back face " << f << " shows";
          ++checked_hidden;
        }
      }
    }
  }
  EXPECT_GE(checked_visible, 15);
  EXPECT_GE(checked_hidden, 15);
}

TEST(Snapshot, CubeFacesAllMatchWithoutOcclusion) {
  DG_REQUIRE_GL();
  DualModel m = dg::testing::boxModel(Vec3(-1, -0.6, -0.8), Vec3(1.2, 0.7, 0.9));
  SnapshotOptions o = small(ViewMode::Real);
  o.rotation = {30, 28};
  o.real.axes = false;
  Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
  dg::testing::keep(s.frame.color, "box_real");
  int visible = 0;
  for (int f = 0; f < 6; ++f) {
    if (!facesCamera(m, f, *s.real)) continue;
    Vec2 px;
    ASSERT_TRUE(s.real->project(faceAnchor(m, f), px));
    EXPECT_EQ(idAt(s.frame.ids, px), makeId(IdKind::Face, uint32_t(f))) << f;
    ++visible;
  }
  EXPECT_EQ(visible, 3);  // a box seen from a general direction shows three faces
}

TEST(Snapshot, DualPointsVisibleAtTheirProjectedPositions) {
  DG_REQUIRE_GL();
  for (const DualModel& m : {dg::testing::lPrism(),
                             dg::testing::boxModel(Vec3(-1, -0.6, -0.8), Vec3(1.2, 0.7, 0.9))}) {
    SnapshotOptions o = small(ViewMode::Dual);
    o.rotation = {40, 20};
    Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
    dg::testing::keep(s.frame.color, "dual_" + std::to_string(m.faces.size()));
    const double r0 = dualCompressRadius(m, o.dual);
    for (int f = 0; f < int(m.faces.size()); ++f) {
      Vec2 px;
      ASSERT_TRUE(s.dual->project(compressDual(m.faces[size_t(f)].dual, r0), px));
      uint32_t id = idAt(s.frame.ids, px);
      EXPECT_EQ(idKind(id), IdKind::DualPoint) << "face " << f;
      if (idKind(id) == IdKind::DualPoint && idIndex(id) != uint32_t(f)) {
        // Only another dual point drawn over the same pixel may hide it.
        Vec2 other;
        s.dual->project(compressDual(m.faces[idIndex(id)].dual, r0), other);
        EXPECT_LT((other - px).norm(), 12.0) << "face " << f;
      }
    }
  }
}

TEST(Snapshot, CompressionKeepsDirectionsAndIsMonotone) {
  const double r0 = 2.0;
  Vec3 p(3, -4, 12);  // |p| = 13
  Vec3 q = compressDual(p, r0);
  EXPECT_NEAR(q.normalized().dot(p.normalized()), 1.0, 1e-12);
  EXPECT_NEAR(q.norm(), r0 * (1 + std::log(13.0 / r0)), 1e-12);
  EXPECT_EQ(compressDual(Vec3(0.5, 0.5, 0.5), r0), Vec3(0.5, 0.5, 0.5));
  double prev = 0;
  for (double r = 0.1; r < 1e6; r *= 1.7) {
    double c = compressDual(Vec3(r, 0, 0), r0).norm();
    EXPECT_GT(c, prev);
    prev = c;
  }
}

TEST(Snapshot, SameOptionsGiveIdenticalPngBytes) {
  DG_REQUIRE_GL();
  DualModel m = dg::testing::lPrism();
  SnapshotOptions o = small();
  o.real.hull = true;
  auto a = encodePng(renderSnapshot(*gl().renderer, m, {}, o).frame.color);
  auto b = encodePng(renderSnapshot(*gl().renderer, m, {}, o).frame.color);
  EXPECT_EQ(a, b);
}

// Without SnapshotOptions::ids the ID pass runs only for labels that need it: the colour image
// is the same either way, and the ID image is left out only where no label is anchored.
TEST(Snapshot, IdPassOnlyWhereLabelsNeedIt) {
  DG_REQUIRE_GL();
  DualModel m = dg::testing::lPrism();
  SnapshotOptions o = small();
  const Snapshot with = renderSnapshot(*gl().renderer, m, {}, o);
  EXPECT_FALSE(with.frame.ids.ids.empty());
  o.ids = false;
  const Snapshot labelled = renderSnapshot(*gl().renderer, m, {}, o);
  EXPECT_FALSE(labelled.frame.ids.ids.empty()) << "face labels are anchored: their visibility needs the IDs";
  EXPECT_EQ(labelled.frame.color.rgba, with.frame.color.rgba);
  o.real.max_labels = o.dual.max_labels = 0;  // no face labels, so nothing anchored
  const Snapshot bare = renderSnapshot(*gl().renderer, m, {}, o);
  EXPECT_TRUE(bare.frame.ids.ids.empty());
  o.ids = true;
  const Snapshot bare_ids = renderSnapshot(*gl().renderer, m, {}, o);
  EXPECT_FALSE(bare_ids.frame.ids.ids.empty());
  EXPECT_EQ(bare.frame.color.rgba, bare_ids.frame.color.rgba);
}

TEST(Snapshot, RejectsBadSizesBeforeRendering) {
  DualModel m = dg::testing::lPrism();
  for (auto [w, h] : {std::pair{0, 100}, {100, 0}, {100000, 100000}, {-5, 10}, {8, 8}}) {
    SnapshotOptions o;
    o.width = w;
    o.height = h;
    EXPECT_THROW(validateSnapshotOptions(o), dg::Error) << w << "x" << h;
  }
  SnapshotOptions o;
  o.rotation.elevation_deg = 95;
  EXPECT_THROW(validateSnapshotOptions(o), dg::Error);
  EXPECT_FALSE(parseViewMode("left").has_value());
  EXPECT_EQ(parseViewMode("dual"), ViewMode::Dual);
}

#include "overlays.h"

TEST(Snapshot, OverlayIdsAppearWhereExpected) {
  DG_REQUIRE_GL();
  DualModel m = dg::testing::lPrism();
  Overlay ov = dg::testing::lPrismOverlay(m);
  ov.gripper.clear();  // keep the caps unobstructed
  SnapshotOptions o = small();
  o.rotation = {25, 20};
  o.real.axes = false;
  Snapshot s = renderSnapshot(*gl().renderer, m, ov, o);
  // The front cap (face 0, facing +z) is visible: its centre shows the overlap polygon drawn
  // on it; the back cap's overlap is hidden.
  ASSERT_TRUE(facesCamera(m, 0, *s.real));
  Vec2 px;
  ASSERT_TRUE(s.real->project(faceAnchor(m, 0) + Vec3(0.3, -0.3, 0), px));
  EXPECT_EQ(idAt(s.frame.ids, px), makeId(IdKind::Overlap, 0));
  long back = 0, grasp = 0;
  for (uint32_t id : s.frame.ids.ids) {
    back += id == makeId(IdKind::Overlap, 1);
    grasp += idKind(id) == IdKind::GraspPoint || id == makeId(IdKind::Axis, 3);
  }
  EXPECT_EQ(back, 0);
  EXPECT_GT(grasp, 20);  // grasp points and axis are drawn over the object (x-ray)
  // Dual view: the pair's dual points sit at their projected positions.
  const double r0 = dualCompressRadius(m, o.dual);
  for (int f : {0, 1}) {
    ASSERT_TRUE(s.dual->project(compressDual(m.faces[size_t(f)].dual, r0), px));
    EXPECT_EQ(idAt(s.frame.ids, px), makeId(IdKind::DualPoint, uint32_t(f))) << f;
  }
}

TEST(Snapshot, OverlapPolygonWithHoleIsFilledEvenOdd) {
  DG_REQUIRE_GL();
  DualModel m = dg::testing::boxModel(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  Overlay ov;
  OverlapPolygon op;
  op.face = 5;  // +z
  op.loops = {{Vec3(-0.8, -0.8, 1), Vec3(0.8, -0.8, 1), Vec3(0.8, 0.8, 1), Vec3(-0.8, 0.8, 1)},
              {Vec3(-0.4, -0.4, 1), Vec3(-0.4, 0.4, 1), Vec3(0.4, 0.4, 1), Vec3(0.4, -0.4, 1)}};
  ov.overlap.push_back(op);
  SnapshotOptions o = small(ViewMode::Real);
  o.rotation = {10, 15};
  o.real.axes = false;
  o.real.labels = false;
  Snapshot s = renderSnapshot(*gl().renderer, m, ov, o);
  dg::testing::keep(s.frame.color, "decal_hole");
  Vec2 hole, ring, outside;
  ASSERT_TRUE(s.real->project(Vec3(0, 0, 1), hole));
  ASSERT_TRUE(s.real->project(Vec3(0.6, 0, 1), ring));
  ASSERT_TRUE(s.real->project(Vec3(0.9, 0.1, 1), outside));
  EXPECT_EQ(idAt(s.frame.ids, hole), makeId(IdKind::Face, 5));
  EXPECT_EQ(idAt(s.frame.ids, ring), makeId(IdKind::Overlap, 5));
  EXPECT_EQ(idAt(s.frame.ids, outside), makeId(IdKind::Face, 5));
}

// Not a check: renders the full-size pictures for a person to look at.
// The three pictures of the gallery (plain, with the plan overlay, with failures in red; kept
// for a person to look at when DUALGRASP_RENDER_TEST_OUT is set): each decodes from its PNG at
// the size asked, is not one uniform colour, and differs from the one before it (the overlay and
// the failures are drawn).
TEST(Snapshot, Gallery) {
  DG_REQUIRE_GL();
  DualModel m = dg::testing::lPrism();
  Overlay ov = dg::testing::lPrismOverlay(m);
  SnapshotOptions o;
  o.width = 800;
  o.height = 400;
  o.rotation = {35, 25};
  std::vector<std::uint8_t> previous;
  const auto check = [&](const Image& im, const std::string& name) {
    dg::testing::keep(im, name);
    const std::vector<std::uint8_t> png = encodePng(im);
    int w = 0, h = 0, n = 0;
    unsigned char* px = stbi_load_from_memory(png.data(), int(png.size()), &w, &h, &n, 3);
    ASSERT_NE(px, nullptr) << name << ": " << stbi_failure_reason();
    std::vector<std::uint8_t> rgb(px, px + size_t(w) * size_t(h) * 3);
    stbi_image_free(px);
    EXPECT_EQ(w, o.width) << name;
    EXPECT_EQ(h, o.height) << name;
    long off_background = 0;  // pixels unlike the top-left corner (background)
    for (size_t i = 0; i + 2 < rgb.size(); i += 3)
      off_background += rgb[i] != rgb[0] || rgb[i + 1] != rgb[1] || rgb[i + 2] != rgb[2];
    EXPECT_GT(off_background, long(w) * h / 50) << name << " is (nearly) uniform";
    if (!previous.empty()) EXPECT_NE(rgb, previous) << name << " equals the picture before it";
    previous = rgb;
  };
  check(renderSnapshot(*gl().renderer, m, {}, o).frame.color, "gallery_plain");
  o.real.hull = true;
  check(renderSnapshot(*gl().renderer, m, ov, o).frame.color, "gallery_overlay");
  ov.fail_vertices = {2};
  ov.fail_edges = {0};
  ov.fail_gripper = {0};
  ov.caption = "pose rejected: vertex 2 inside G_o (hand-made example)";
  o.real.face_colors = true;
  check(renderSnapshot(*gl().renderer, m, ov, o).frame.color, "gallery_fail");
}
