// The verdict card (viewer/verdict_card.cpp): at 1600×940 with a current pose it lies whole
// inside the window, below both views, and overlaps neither view's legend panel; the views
// give it room (their legends lie above its top); with no plan there is no card. Glossary
// (viewer/glossary.h): every term the card and the panels explain has a meaning and a section.
// The legend-margin toggle: zoomed in until the object fills the real view, its legend covers
// faces in a corner, and none with the legend in a strip beside the view.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>

#include "viewer_window.h"
#include "viewer/glossary.h"

namespace dg::test {
namespace {

struct Box {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

struct Layout {
  int w = 0, h = 0;
  bool card = false;
  Box card_box;
  std::vector<Box> legends;
};

std::vector<Layout> layouts(const std::string& out) {
  std::vector<Layout> r;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    int w, h;
    double x, y, bw, bh;
    size_t k;
    if (std::sscanf(line.c_str(), "layout window %d %d", &w, &h) == 2) {
      Layout n;
      n.w = w, n.h = h;
      r.push_back(n);
    }
    else if (!r.empty() && std::sscanf(line.c_str(), "layout card %lf %lf %lf %lf", &x, &y, &bw, &bh) == 4)
      r.back().card = true, r.back().card_box = {x, y, x + bw, y + bh};
    else if (!r.empty() && std::sscanf(line.c_str(), "layout legend %zu %lf %lf %lf %lf", &k, &x, &y, &bw, &bh) == 5)
      r.back().legends.push_back({x, y, bw, bh});
  }
  return r;
}

TEST_F(ViewerWindow, VerdictCardIsWholeAndClearOfTheLegends) {
  const std::string script = "open " + kAssets + "fig1-offcentre-notch.obj\nwait-frames 3\nprint-layout\nrun-planner\n"
                             "pair 1\nroll 90\nwait-frames 3\nprint-layout\nscreenshot " + p("card.png") +
                             "\npair 4\nwait-frames 3\nprint-layout\nquit\n";
  const RunResult r = runDualgrasp("view --size 1600x940 --script '" + dir.file("s.txt", script) + "' --settings '" +
                                       (dir.path / "settings.ini").string() + "'",
                                   150);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Layout> l = layouts(r.out);
  ASSERT_EQ(l.size(), 3u) << r.out;
  EXPECT_FALSE(l[0].card);  // no plan, no card
  for (size_t k = 1; k < 3; ++k) {
    SCOPED_TRACE("layout " + std::to_string(k));
    ASSERT_TRUE(l[k].card);
    ASSERT_EQ(l[k].w, 1600);
    ASSERT_EQ(l[k].h, 940);
    const Box& c = l[k].card_box;
    EXPECT_GE(c.x0, 0);
    EXPECT_GE(c.y0, 0);
    EXPECT_LE(c.x1, 1600);
    EXPECT_LE(c.y1, 940);
    EXPECT_GT(c.y1 - c.y0, 80);  // four criteria and the header line
    ASSERT_EQ(l[k].legends.size(), 2u);
    for (const Box& g : l[k].legends) {
      EXPECT_FALSE(c.overlaps(g)) << "legend " << g.x0 << "," << g.y0 << "-" << g.x1 << "," << g.y1;
      EXPECT_LE(g.y1, c.y0 + 0.5);  // the views end where the card begins
    }
  }
  // The card's pixels: its four rows carry the pass green and the FAIL red of pair C-I at 90°.
  const Png shot = readPng(p("card.png"));
  ASSERT_EQ(shot.h, 940);
  long green = 0, red = 0;
  for (int y = int(l[1].card_box.y0); y < int(l[1].card_box.y1) && y < shot.h; ++y)
    for (int x = int(l[1].card_box.x0); x < int(l[1].card_box.x1) && x < shot.w; ++x) {
      const auto* q = shot.at(x, y);
      green += q[1] > 110 && q[0] < 80 && q[2] < 90;
      red += q[0] > 170 && q[1] < 80 && q[2] < 80;
    }
  EXPECT_GT(green, 50);
  EXPECT_GT(red, 50);
}

TEST_F(ViewerWindow, LegendMarginKeepsTheLegendOffTheGeometry) {
  const std::string script = "open " + kAssets + "fig1-offcentre-notch.obj\nzoom real 6\nwait-frames 3\nprint-layout\n"
                             "screenshot-ids " + p("corner.ids") + "\ntoggle legend-margin on\nwait-frames 3\nprint-layout\n"
                             "screenshot-ids " + p("margin.ids") + "\nhover face A\nwait-frames 3\nprint-layout\nquit\n";
  const RunResult r = runDualgrasp("view --size 1600x940 --script '" + dir.file("s.txt", script) + "' --settings '" +
                                       (dir.path / "settings.ini").string() + "'",
                                   150);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Layout> l = layouts(r.out);
  ASSERT_EQ(l.size(), 3u) << r.out;
  const Ids corner = readIds(p("corner.ids")), margin = readIds(p("margin.ids"));
  ASSERT_EQ(corner.w, 1600);
  ASSERT_EQ(margin.w, 1600);
  auto facesUnder = [](const Ids& ids, const Box& b) {
    int n = 0;
    for (int y = int(b.y0); y < int(b.y1) && y < ids.h; ++y)
      for (int x = int(b.x0); x < int(b.x1) && x < ids.w; ++x) n += render::idKind(ids.at(x, y)) == IdKind::Face;
    return n;
  };
  ASSERT_EQ(l[0].legends.size(), 2u);
  ASSERT_EQ(l[1].legends.size(), 2u);
  EXPECT_GT(facesUnder(corner, l[0].legends[0]), 100);  // the corner's panel sits on the object
  const Box& g = l[1].legends[0];
  EXPECT_EQ(facesUnder(margin, g), 0);
  // The object still runs up to the strip: the column left of the panel shows faces.
  int edge = 0;
  for (int y = int(g.y0); y < int(g.y1); ++y) edge += render::idKind(margin.at(int(g.x0) - 6, y)) == IdKind::Face;
  EXPECT_GT(edge, 10);
  // Both panels in their own halves, and a hover (which adds a "highlighted" entry) moves neither
  // the strip nor the view: the panels keep their left edges.
  EXPECT_LE(l[1].legends[0].x1, l[1].legends[1].x0);
  ASSERT_EQ(l[2].legends.size(), 2u);
  for (int v = 0; v < 2; ++v) EXPECT_NEAR(l[2].legends[size_t(v)].x0, l[1].legends[size_t(v)].x0, 0.5) << v;
}

TEST(ViewerGlossary, EveryTermExplainedWithItsSection) {
  std::vector<std::string> used = {"FC", "FPO", "FPO_ch", "FPO_d", "FPO_s", "rank", "G_o", "G_i", "finger_i", "finger_j",
                                   "palm", "sign", "dual point", "hull", "overlap polygon", "dualization origin", "T'"};
  for (int k = 0; k < 4; ++k)
    for (const std::string& t : viewer::criterionWords(k).terms) used.push_back(t);
  for (const std::string& t : used) {
    const viewer::GlossaryEntry* e = viewer::glossaryEntry(t);
    ASSERT_NE(e, nullptr) << t;
    EXPECT_GT(std::string(e->meaning).size(), 20u) << t;
    const std::string sec = e->section;
    EXPECT_TRUE(sec.find("\xc2\xa7") != std::string::npos || sec.find('(') != std::string::npos) << t << ": " << sec;
  }
  EXPECT_EQ(viewer::glossaryEntry("no such term"), nullptr);
}

}  // namespace
}  // namespace dg::test
