// The viewer's 2-D mode on the Fig. 1 section (assets/fig1-section.poly): the origin's handle
// dragged across an edge's line flips that edge's sign and keeps the origin in the plane; hover
// linking both ways found through the ID pass (an edge's line → its dual point, a vertex's dual
// line → the vertex); a bad polygon file refused while the previous model stays; `mode`.
#include <cmath>
#include <regex>

#include "viewer_window.h"

namespace dg::test {
namespace {

const std::string kSection = DUALGRASP_SOURCE_DIR "/assets/fig1-section.poly";

// The number after `key=` in the first line of `out` that starts with `prefix`.
double field(const std::string& out, const std::string& prefix, const std::string& key) {
  std::smatch m;
  const std::regex re(prefix + "[^\\n]*\\b" + key + "=(-?[0-9.eE+-]+)");
  if (!std::regex_search(out, m, re)) {
    ADD_FAILURE() << "no " << key << " in: " << out;
    return std::nan("");
  }
  return std::stod(m[1]);
}

// The pixel of `id` nearest the centroid of its pixels within x ∈ [x0, x1) (a line's middle).
std::array<int, 2> pixelOf(const Ids& ids, std::uint32_t id, int x0, int x1) {
  double sx = 0, sy = 0;
  long n = 0;
  for (int y = 0; y < ids.h; ++y)
    for (int x = x0; x < x1; ++x)
      if (ids.at(x, y) == id) sx += x, sy += y, ++n;
  if (n == 0) return {-1, -1};
  sx /= double(n), sy /= double(n);
  std::array<int, 2> best{-1, -1};
  double bd = 1e18;
  for (int y = 0; y < ids.h; ++y)
    for (int x = x0; x < x1; ++x)
      if (ids.at(x, y) == id && std::hypot(x - sx, y - sy) < bd) bd = std::hypot(x - sx, y - sy), best = {x, y};
  return best;
}

// The highlight's hue (render/palette.h kHighlight, a cyan): green and blue alike, red far below,
// whatever the shading (the blue of a + dual point, the greens and greys are not).
bool cyan(const std::uint8_t* q) { return std::abs(int(q[1]) - int(q[2])) < 60 && int(q[1]) - int(q[0]) > 80; }

// Where `id` shows in `ids`: its pixels' bounding box grown by `grow` pixels (x0, y0, x1, y1).
std::array<int, 4> boxOf(const Ids& ids, std::uint32_t id, int grow) {
  std::array<int, 4> b{ids.w, ids.h, -1, -1};
  for (int y = 0; y < ids.h; ++y)
    for (int x = 0; x < ids.w; ++x)
      if (ids.at(x, y) == id) b = {std::min(b[0], x), std::min(b[1], y), std::max(b[2], x), std::max(b[3], y)};
  if (b[2] < 0) return b;
  return {std::max(0, b[0] - grow), std::max(0, b[1] - grow), std::min(ids.w - 1, b[2] + grow), std::min(ids.h - 1, b[3] + grow)};
}

long cyanIn(const Png& png, const std::array<int, 4>& b) {
  long n = 0;
  for (int y = b[1]; y <= b[3]; ++y)
    for (int x = b[0]; x <= b[2]; ++x) n += cyan(png.at(x, y));
  return n;
}

class ViewerPlane : public ViewerWindow {};

TEST_F(ViewerPlane, DraggingTheOriginAcrossAnEdgesLineFlipsItsSignInThePlane) {
  // Millimetres per pixel of the handle from a first small drag (the view's fit sets it).
  const RunResult a = view("open " + kSection + "\nprint-origin\ndrag-origin 30 0\nprint-origin\nquit\n");
  ASSERT_EQ(a.status, 0) << a.err;
  const std::string first = a.out.substr(0, a.out.find('\n'));
  const double x0 = field(first, "origin", "x"), x1 = field(a.out.substr(a.out.find('\n') + 1), "origin", "x");
  EXPECT_NEAR(x0, -5.0, 1e-9);  // the centroid of the section
  const double mm_per_px = (x1 - x0) / 30;
  ASSERT_GT(mm_per_px, 0) << "a drag to the right moves the origin along +x";
  // G's line is x = 5: drag to x = 8 (beyond it, still inside the polygon's hull).
  const int dx = int(std::lround((8.0 - x0) / mm_per_px));
  const RunResult b = view("open " + kSection + "\nexpect-sign G +\nexpect-sign E -\nexpect-sign F -\ndrag-origin " +
                           std::to_string(dx) + " 0\nexpect-sign G -\nexpect-sign E -\nexpect-sign F -\nexpect-sign H +\n"
                           "expect-sign D +\nprint-origin\nmode 3d\ndrag-origin 0 -40\nmode 2d\nprint-origin\nquit\n");
  ASSERT_EQ(b.status, 0) << b.err << b.out;
  const std::string after = b.out.substr(0, b.out.find('\n'));
  EXPECT_GT(field(after, "origin", "x"), 5.0);
  EXPECT_NEAR(field(after, "origin", "y"), -5.0 / 3.0, 1e-6) << "a horizontal drag keeps y";
  EXPECT_EQ(field(after, "origin", "z"), 0.0) << "the 2-D handle stays in the plane";
  // Back in 2-D after a 3-D drag the origin is in the plane again.
  const std::string last = b.out.substr(b.out.rfind("origin "));
  EXPECT_EQ(field(last, "origin", "z"), 0.0);
}

TEST_F(ViewerPlane, HoverLinksTheEdgeToItsDualPointAndTheVertexToItsDualLine) {
  const RunResult a = view("open " + kSection + "\nwait-frames 3\nscreenshot-ids " + p("a") + "\nquit\n");
  ASSERT_EQ(a.status, 0) << a.err;
  const Ids ia = readIds(p("a"));
  ASSERT_EQ(ia.w, kW);
  // Ids of the section (core/polygon.h): find G (a side face) and the vertex F/G (a vertical
  // edge) by the model the viewer shows: print-hover names what a pick found.
  // Every face id drawn (as a line, in the real view), and every dual edge (in the dual view):
  // the kinds tell the views apart.
  std::map<std::uint32_t, long> real_faces, dual_edges;
  for (int y = 0; y < ia.h; ++y)
    for (int x = 0; x < ia.w; ++x) {
      const std::uint32_t id = ia.at(x, y);
      if (render::idKind(id) == IdKind::Face) ++real_faces[id];
      if (render::idKind(id) == IdKind::DualEdge) ++dual_edges[id];
    }
  EXPECT_EQ(real_faces.size(), 8u) << "the eight edges, and no cap";
  EXPECT_EQ(dual_edges.size(), 8u) << "the eight vertices' dual lines";
  // Hover each edge's line in the real view: the pick names the edge, and its dual point (and
  // only it) turns the highlight colour in the dual view.
  std::string script = "open " + kSection + "\nwait-frames 3\n";
  std::vector<std::uint32_t> order;
  int k = 0;
  for (const auto& [id, n] : real_faces) {
    const auto px = pixelOf(ia, id, 0, kW);
    script += "hover-at " + std::to_string(px[0]) + " " + std::to_string(px[1]) + "\nwait-frames 4\nprint-hover\nscreenshot-ids " +
              p("f" + std::to_string(k++)) + "\n";
    order.push_back(id);
  }
  for (const auto& [id, n] : dual_edges) {
    const auto px = pixelOf(ia, id, 0, kW);
    script += "hover-at " + std::to_string(px[0]) + " " + std::to_string(px[1]) + "\nwait-frames 4\nprint-hover\nscreenshot-ids " +
              p("f" + std::to_string(k++)) + "\n";
    order.push_back(id);
  }
  script += "hover-at none\nwait-frames 3\nscreenshot-ids " + p("none") + "\nquit\n";
  const RunResult h = view(script);
  ASSERT_EQ(h.status, 0) << h.err;
  std::vector<std::string> lines;
  for (size_t s = 0, e; (e = h.out.find('\n', s)) != std::string::npos; s = e + 1)
    if (h.out.compare(s, 6, "hover ") == 0) lines.push_back(h.out.substr(s, e - s));
  ASSERT_EQ(lines.size(), order.size()) << h.out;
  const Png pn = readPng(p("none.png"));
  const Ids in = readIds(p("none"));
  for (size_t i = 0; i < order.size(); ++i) {
    const std::uint32_t id = order[i];
    const bool face = render::idKind(id) == IdKind::Face;
    EXPECT_NE(lines[i].find(std::string("kind=") + (face ? "face" : "edge") + " id=" + std::to_string(render::idIndex(id)) + " "),
              std::string::npos)
        << lines[i];
    const Png ph = readPng(p("f" + std::to_string(i)) + ".png");
    // The linked feature in the other view: a face's dual point, an edge's vertex point, lit in
    // the hovered frame and not without the hover.
    const std::uint32_t linked = face ? render::makeId(IdKind::DualPoint, render::idIndex(id)) : render::makeId(IdKind::Edge, render::idIndex(id));
    std::array<int, 4> box = boxOf(in, linked, 12);  // where the linked feature is drawn
    // B and C share one dual point: the other's may hide it until the highlight draws it on top.
    if (box[2] < 0) box = boxOf(readIds(p("f" + std::to_string(i))), linked, 12);
    ASSERT_GE(box[2], 0) << lines[i] << ": the linked feature is not drawn";
    const long lit = cyanIn(ph, box), unlit = cyanIn(pn, box);
    EXPECT_GT(lit, unlit + 15) << lines[i] << ": the linked feature is not highlighted";
    EXPECT_LT(unlit, 5) << lines[i] << ": highlight colour without a hover";
  }
}

TEST_F(ViewerPlane, BadPolygonFileIsRefusedAndThePreviousModelStays) {
  const std::string bad = dir.file("bowtie.poly", "0 0\n20 20\n20 0\n0 20\n");
  const RunResult r = view("open " + kSection + "\nexpect-faces 10\n! open " + bad + "\nexpect-error " + bad +
                           ": edges A (line 1) and C (line 3) cross or touch: the polygon is self-intersecting\nexpect-faces 10\n"
                           "expect-sign E -\nquit\n");
  EXPECT_EQ(r.status, 0) << r.err << r.out;
}

TEST_F(ViewerPlane, ModeSwitchesOnlyForAPolygon) {
  const RunResult r = view("open " + kSection + "\nmode 3d\nmode 2d\nopen " DUALGRASP_SOURCE_DIR
                           "/assets/cube.obj\n! mode 2d\nexpect-no-error\nquit\n");
  EXPECT_EQ(r.status, 0) << r.err << r.out;
}

// `snapshot` of a polygon draws the 2-D views (no window needed); a bad polygon file is one line
// naming the file and the problem, with a non-zero exit.
TEST(PlaneSnapshot, PolygonSnapshotsAndBadFilesOnTheCommandLine) {
  TempDir d;
  const std::string out = (d.path / "sec.png").string();
  const RunResult r = runDualgrasp("snapshot '" + kSection + "' --size 800x400 -o '" + out + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const Png png = readPng(out);
  EXPECT_EQ(png.w, 800);
  EXPECT_EQ(png.h, 400);
  // Both halves hold dark ink: the polygon's edges on the left, the dual lines on the right.
  for (int half = 0; half < 2; ++half) {
    long dark = 0;
    for (int y = 0; y < png.h; ++y)
      for (int x = half * 400; x < half * 400 + 400; ++x) dark += png.at(x, y)[0] < 80 && png.at(x, y)[1] < 80;
    EXPECT_GT(dark, 300) << "half " << half;
  }
  const std::string bad = d.file("one.poly", "0 0\n1 1\n");
  const RunResult b = runDualgrasp("snapshot '" + bad + "' -o '" + (d.path / "bad.png").string() + "'");
  EXPECT_NE(b.status, 0);
  EXPECT_NE(b.err.find(bad + ": has 2 vertices (a polygon needs at least 3)"), std::string::npos) << b.err;
  EXPECT_FALSE(fs::exists(d.path / "bad.png"));
}

}  // namespace
}  // namespace dg::test
