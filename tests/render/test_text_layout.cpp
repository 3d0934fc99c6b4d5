// Text in snapshots: the TrueType font scales with the image, captions wrap, and the layout the
// renderer reports (Frame::text, Frame::panels) keeps every label and legend line inside the
// image, no two boxes overlapping, the legend off every dual point, every face of Fig. 1 and of
// the comb named (shared dual points as "B,C+"), and the label count bounded on a 2 000-face part.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include "core/dual_model.h"
#include "core/mesh.h"
#include "render/font.h"
#include "render/ids.h"
#include "render/snapshot.h"
#include "render/text_layout.h"
#include "render_fixture.h"

using namespace dg;
using namespace dg::render;
using dg::testing::gl;

namespace {

const std::string kAssets = std::string(DUALGRASP_SOURCE_DIR) + "/assets/";

DualModel asset(const std::string& name) { return loadDualModel(kAssets + name); }

std::string describe(const TextItem& t) {
  std::ostringstream s;
  s << "'" << t.text << "' [" << t.box.x0 << ", " << t.box.y0 << " .. " << t.box.x1 << ", " << t.box.y1 << "]";
  return s.str();
}

// Every text box inside the image and inside its own view; no two boxes of a view overlap,
// except a panel line with its own panel (lines are checked against each other).
void expectTidy(const Snapshot& s, const SnapshotOptions& o) {
  const Frame& f = s.frame;
  ASSERT_EQ(f.panels.size(), f.views.size());
  for (const TextItem& t : f.text) {
    EXPECT_TRUE(t.box.inside(float(o.width), float(o.height))) << describe(t) << " leaves the image";
    const Viewport& vp = f.views[size_t(t.view)].viewport;
    EXPECT_GE(t.box.x0, vp.x) << describe(t);
    EXPECT_LE(t.box.x1, vp.x + vp.width) << describe(t);
    EXPECT_GE(t.box.y0, vp.y) << describe(t);
    EXPECT_LE(t.box.y1, vp.y + vp.height) << describe(t);
    EXPECT_GT(t.box.x1 - t.box.x0, 0) << describe(t);
  }
  for (size_t i = 0; i < f.text.size(); ++i)
    for (size_t j = i + 1; j < f.text.size(); ++j)
      EXPECT_FALSE(f.text[i].box.overlaps(f.text[j].box))
          << describe(f.text[i]) << " overlaps " << describe(f.text[j]);
  for (size_t v = 0; v < f.panels.size(); ++v) {
    const ViewPanel& p = f.panels[v];
    if (!p.shown) continue;
    for (const TextItem& t : f.text) {
      if (t.view != int(v)) continue;
      if (t.role == TextRole::Label) EXPECT_FALSE(t.box.overlaps(p.box)) << describe(t) << " under the legend";
      else EXPECT_TRUE(t.box.x0 >= p.box.x0 && t.box.x1 <= p.box.x1 && t.box.y0 >= p.box.y0 && t.box.y1 <= p.box.y1)
          << describe(t) << " sticks out of its panel";
    }
  }
}

// The face names the dual view's labels list ("B,C+" names B and C).
std::multiset<std::string> dualLabelNames(const Snapshot& s, int view) {
  std::multiset<std::string> names;
  for (const TextItem& t : s.frame.text) {
    if (t.view != view || t.role != TextRole::Label) continue;
    std::stringstream in(t.text);
    for (std::string n; std::getline(in, n, ',');) {
      if (!n.empty() && (n.back() == '+' || n.back() == '-')) n.pop_back();
      names.insert(n);
    }
  }
  return names;
}

// The legend's box contains no dual point's projected disc (the dual view is view 1 of Both).
int dualPointsUnderLegend(const Snapshot& s, const DualModel& m, const SnapshotOptions& o) {
  const ViewPanel& p = s.frame.panels.at(1);
  if (!p.shown) return 0;
  const double r0 = dualCompressRadius(m, o.dual);
  int n = 0;
  for (const Face& f : m.faces) {
    Vec2 q;
    if (!s.dual->project(compressDual(f.dual, o.dual.compress ? r0 : 0), q)) continue;
    const double r = 6;  // the drawn point's radius and its rim, pixels
    n += q.x() + r > p.box.x0 && q.x() - r < p.box.x1 && q.y() + r > p.box.y0 && q.y() - r < p.box.y1;
  }
  return n;
}

std::string fsName(const std::string& path) {
  std::string n = path.substr(path.rfind('/') + 1);
  return n.substr(0, n.rfind('.'));
}

SnapshotOptions sized(int w, int h) {
  SnapshotOptions o;
  o.width = w, o.height = h;
  o.samples = 1;
  return o;
}

}  // namespace

TEST(Font, TrueTypeWidthsScaleWithThePixelSize) {
  const Font& f = Font::standard();
  if (!f.trueType()) GTEST_SKIP() << f.note();
  const std::string s = "dual point, sign +";
  const float w20 = f.width(s, 20), w40 = f.width(s, 40), w80 = f.width(s, 80);
  EXPECT_NEAR(w40 / w20, 2.0, 0.1);
  EXPECT_NEAR(w80 / w40, 2.0, 0.05);
  EXPECT_NEAR(f.lineHeight(40) / f.lineHeight(20), 2.0, 0.1);
  // Proportional, not monospaced: "iii" is narrower than "MMM".
  EXPECT_LT(f.width("iii", 30), 0.6f * f.width("MMM", 30));
  // Baked glyphs cover pixels where the text is (the atlas is not blank).
  const FontAtlas a = f.bake(24);
  long ink = 0;
  for (auto c : a.coverage) ink += c > 128;
  EXPECT_GT(ink, 500);
}

TEST(Font, MissingFileFallsBackToTheBitmapFontWithANote) {
  const Font f("/nonexistent/font.ttf");
  EXPECT_FALSE(f.trueType());
  EXPECT_NE(f.note().find("/nonexistent/font.ttf"), std::string::npos);
  EXPECT_GT(f.width("abc", 20), 0);
  EXPECT_GT(f.lineHeight(20), 0);
}

TEST(TextLayout, WrapKeepsEveryWordAndEachLineFits) {
  const Font& f = Font::standard();
  const std::string text = "pair 3 (B, H; FPO_ch) point 2 roll 40: fails criterion 3, the finger_i crosses edge 12 of face E";
  for (float width : {120.0f, 200.0f, 400.0f}) {
    const std::vector<std::string> lines = wrapText(text, width, 16, f);
    std::string joined;
    for (const auto& l : lines) {
      EXPECT_LE(f.width(l, 16), width) << l;
      joined += (joined.empty() ? "" : " ") + l;
    }
    EXPECT_EQ(joined, text);
    EXPECT_GT(lines.size(), width < 300 ? 2u : 1u);
  }
}

// At the smallest and the largest size a paper figure needs: nothing clipped, nothing
// overlapping, the legend over no dual point, on the thesis objects and two convex solids.
TEST(TextLayout, NothingClippedOrOverlappingFrom640x480To3840x2160) {
  DG_REQUIRE_GL();
  const std::string dodec = std::string(DUALGRASP_CORPUS_DIR) + "/geomview/dodec.off";
  for (const std::string& file : {kAssets + "fig1-offcentre-notch.obj", kAssets + "fig12-comb.obj",
                                  kAssets + "cube.obj", dodec}) {
    const DualModel m = loadDualModel(file);
    for (auto [w, h] : {std::pair{640, 480}, std::pair{3840, 2160}}) {
      SCOPED_TRACE(file + " at " + std::to_string(w) + "x" + std::to_string(h));
      SnapshotOptions o = sized(w, h);
      Overlay ov;
      ov.caption = "pair 0 (A, J; FPO_ch) point 0 roll 0: a long verdict line that a narrow view must wrap rather than cut at the right edge";
      const Snapshot s = renderSnapshot(*gl().renderer, m, ov, o);
      expectTidy(s, o);
      EXPECT_EQ(dualPointsUnderLegend(s, m, o), 0);
      for (const ViewPanel& p : s.frame.panels) EXPECT_EQ(p.covered, 0);
      // The caption is there whole (wrapped), not cut.
      std::string notes;
      for (const TextItem& t : s.frame.text)
        if (t.view == 0 && t.role == TextRole::Note) notes += t.text + " ";
      EXPECT_NE(notes.find("cut at the right edge"), std::string::npos) << notes;
      dg::testing::keep(s.frame.color, "text-" + std::to_string(w) + "-" + fsName(file));
    }
  }
}

// Every face of Fig. 1 and of the comb has a dual point label, coincident dual points share one
// label naming all their faces, and none is left out for lack of room.
TEST(TextLayout, EveryFaceOfTheThesisObjectsIsNamedInTheDualView) {
  DG_REQUIRE_GL();
  struct Case {
    std::string file, shared;
  };
  for (const Case& c : {Case{"fig1-offcentre-notch.obj", "B,C+"}, Case{"fig12-comb.obj", "J,K,L+"}}) {
    const DualModel m = asset(c.file);
    for (auto [w, h] : {std::pair{640, 480}, std::pair{1600, 800}}) {
      SCOPED_TRACE(c.file + " at " + std::to_string(w) + "x" + std::to_string(h));
      SnapshotOptions o = sized(w, h);
      const Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
      EXPECT_EQ(s.frame.panels.at(1).hidden_labels, 0);
      const std::multiset<std::string> names = dualLabelNames(s, 1);
      for (const Face& f : m.faces) EXPECT_EQ(names.count(f.name), 1u) << "face " << f.name;
      bool shared = false;
      for (const TextItem& t : s.frame.text) shared |= t.view == 1 && t.text == c.shared;
      EXPECT_TRUE(shared) << "no label '" << c.shared << "'";
      // A label sits at its dual point, or is joined to it by a leader line.
      for (const TextItem& t : s.frame.text) {
        if (t.view != 1 || t.role != TextRole::Label || t.leader) continue;
        const double dx = std::max({0.0, t.box.x0 - t.anchor.x(), t.anchor.x() - t.box.x1});
        const double dy = std::max({0.0, t.box.y0 - t.anchor.y(), t.anchor.y() - t.box.y1});
        EXPECT_LT(std::hypot(dx, dy), 0.05 * h) << describe(t);
      }
    }
  }
}

TEST(TextLayout, LabelAnchorsShowTheirFaces) {
  // The real view's label of each face lies over that face (its anchor pixel has its id).
  DG_REQUIRE_GL();
  const DualModel m = asset("fig1-offcentre-notch.obj");
  SnapshotOptions o = sized(1600, 800);
  const Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
  int checked = 0;
  for (const TextItem& t : s.frame.text) {
    if (t.view != 0 || t.role != TextRole::Label || t.text.size() != 1 || !std::isupper(t.text[0])) continue;
    const int f = int(t.text[0] - 'A');
    bool seen = false;
    for (int dy = -2; dy <= 2; dy += 2)
      for (int dx = -2; dx <= 2; dx += 2)
        seen |= s.frame.ids.at(int(t.anchor.x()) + dx, int(t.anchor.y()) + dy) == makeId(IdKind::Face, uint32_t(f));
    EXPECT_TRUE(seen) << t.text;
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

TEST(TextLayout, TextGrowsWithTheImage) {
  DG_REQUIRE_GL();
  const DualModel m = asset("cube.obj");
  auto legendHeight = [&](int w, int h) {
    const Snapshot s = renderSnapshot(*gl().renderer, m, {}, sized(w, h));
    for (const TextItem& t : s.frame.text)
      if (t.role == TextRole::Legend) return double(t.box.y1 - t.box.y0);
    return 0.0;
  };
  // Views of 800 and 1600 pixels: 20 and 40 pixel text (autoTextScale).
  const double small = legendHeight(1600, 800), large = legendHeight(3200, 1600);
  ASSERT_GT(small, 0);
  EXPECT_NEAR(large / small, 2.0, 0.2);
}

TEST(TextLayout, LegendNoneDrawsNoPanel) {
  DG_REQUIRE_GL();
  const DualModel m = asset("cube.obj");
  SnapshotOptions o = sized(640, 480);
  o.frame.legend = LegendMode::None;
  const Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
  for (const ViewPanel& p : s.frame.panels) EXPECT_FALSE(p.shown);
  for (const TextItem& t : s.frame.text) EXPECT_EQ(t.role, TextRole::Label) << t.text;
  EXPECT_FALSE(s.frame.text.empty());  // the labels stay
}

// A sphere of 40 × 50 planar quads (2 000 faces): labels only on the largest faces, at most
// max_labels per view, none overlapping; the ones without room are counted.
TEST(TextLayout, ManyFacesKeepTheLabelCountBounded) {
  DG_REQUIRE_GL();
  TriangleMesh mesh;
  const int rings = 40, segs = 50;
  mesh.positions.emplace_back(0, 50, 0);
  for (int r = 1; r < rings; ++r)
    for (int k = 0; k < segs; ++k) {
      const double t = std::numbers::pi * r / rings, p = 2 * std::numbers::pi * k / segs;
      mesh.positions.emplace_back(50 * std::sin(t) * std::cos(p), 50 * std::cos(t), 50 * std::sin(t) * std::sin(p));
    }
  mesh.positions.emplace_back(0, -50, 0);
  auto at = [&](int r, int k) { return 1 + (r - 1) * segs + (k % segs); };
  const int bottom = int(mesh.positions.size()) - 1;
  for (int k = 0; k < segs; ++k) {
    mesh.triangles.push_back({0, at(1, k + 1), at(1, k)});
    mesh.triangles.push_back({bottom, at(rings - 1, k), at(rings - 1, k + 1)});
    for (int r = 1; r + 1 < rings; ++r) {
      mesh.triangles.push_back({at(r, k), at(r, k + 1), at(r + 1, k + 1)});
      mesh.triangles.push_back({at(r, k), at(r + 1, k + 1), at(r + 1, k)});
    }
  }
  const DualModel m = buildDualModel(prepareMesh(mesh, "uv-sphere"));
  ASSERT_GE(m.faces.size(), 1900u);
  SnapshotOptions o = sized(1600, 800);
  const Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
  expectTidy(s, o);
  int labels[2] = {0, 0};
  for (const TextItem& t : s.frame.text)
    if (t.role == TextRole::Label) ++labels[t.view];
  for (int v = 0; v < 2; ++v) {
    EXPECT_LE(labels[v], o.real.max_labels + 3);  // + the axis names
    EXPECT_GT(labels[v], 3);
  }
}

// --legend margin: each view's panel goes into a strip beside its geometry. Zoomed in so far
// that the object runs past the geometry's right edge, the panel still has no geometry under
// it; labels stay in the geometry's viewport; the strips end where the views' areas end.
TEST(TextLayout, LegendInTheMarginCoversNoGeometry) {
  DG_REQUIRE_GL();
  const DualModel m = asset("fig1-offcentre-notch.obj");
  SnapshotOptions o = sized(1600, 800);
  o.real_zoom = o.dual_zoom = 3;
  o.ids = true;
  o.frame.legend = LegendMode::Margin;
  const Snapshot s = renderSnapshot(*gl().renderer, m, {}, o);
  const Frame& f = s.frame;
  ASSERT_EQ(f.views.size(), 2u);
  ASSERT_EQ(f.panels.size(), 2u);
  const int area_end[2] = {800, 1600};
  for (int v = 0; v < 2; ++v) {
    SCOPED_TRACE("view " + std::to_string(v));
    const Viewport& g = f.views[size_t(v)].viewport;
    const ViewPanel& p = f.panels[size_t(v)];
    ASSERT_TRUE(p.shown);
    EXPECT_EQ(p.covered, 0);
    EXPECT_GE(p.box.x0, g.x + g.width);  // right of the geometry
    EXPECT_LE(p.box.x1, area_end[v]);    // inside its own view's area
    EXPECT_GT(g.width, 0.6 * 800);       // the strip takes at most 40 %
    // The object reaches the geometry's right edge: a panel inside the viewport would cover it.
    int solid_at_edge = 0;
    for (int y = g.y; y < g.y + g.height; ++y) solid_at_edge += solidId(f.ids.at(g.x + g.width - 3, y));
    if (v == 0) {
      EXPECT_GT(solid_at_edge, 20);  // the dual view: points, not a filled body
    }
    int solid_under = 0;
    for (int y = int(p.box.y0); y < int(p.box.y1); ++y)
      for (int x = int(p.box.x0); x < int(p.box.x1); ++x) solid_under += solidId(f.ids.at(x, y));
    EXPECT_EQ(solid_under, 0);
    for (const TextItem& t : f.text) {
      if (t.view != v) continue;
      if (t.role == TextRole::Label) {
        EXPECT_GE(t.box.x0, g.x) << describe(t);
        EXPECT_LE(t.box.x1, g.x + g.width) << describe(t);
        EXPECT_FALSE(t.box.overlaps(p.box)) << describe(t);
      } else {
        EXPECT_GE(t.box.x0, p.box.x0) << describe(t) << " outside its panel";
        EXPECT_LE(t.box.x1, p.box.x1 + 0.5) << describe(t) << " outside its panel";
      }
    }
  }
  // The geometry viewports do not reach into the other view.
  EXPECT_LE(f.views[0].viewport.x + f.views[0].viewport.width, 800);
  EXPECT_GE(f.views[1].viewport.x, 800);
}

// The strip is sized for the panel: nothing in corner mode or without a panel; wider for a
// longer legend; never over 40 % of the area.
TEST(TextLayout, LegendStripFollowsThePanel) {
  const Font& font = Font::standard();
  Scene s;
  OverlayLayoutOptions o;
  o.legend = LegendMode::Margin;
  EXPECT_EQ(legendStrip(s, font, o, 800), 0);
  s.legend.push_back({{0, 0, 0, 1}, "face", LegendEntry::Shape::Swatch});
  const float narrow = legendStrip(s, font, o, 800);
  EXPECT_GT(narrow, font.width("face", o.text_px));
  s.legend.push_back({{0, 0, 0, 1}, "a much longer legend entry than the first", LegendEntry::Shape::Swatch});
  const float wide = legendStrip(s, font, o, 800);
  EXPECT_GT(wide, narrow);
  EXPECT_LE(wide, 0.4f * 800);
  s.legend.back().text = std::string(400, 'x');
  EXPECT_LE(legendStrip(s, font, o, 800), 0.4f * 800);
  o.legend = LegendMode::Corner;
  EXPECT_EQ(legendStrip(s, font, o, 800), 0);
}
