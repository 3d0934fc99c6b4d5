// The 2-D case (core/polygon.h): a polygon file read and checked, modelled as its prism; the
// side faces' dual points against the closed form of ch. 2 computed here on their own (the line
// ax + by = 1 through the edge, about the origin, Def. 2.3.1 g), the signs of §3.1.1, the dual
// lines of the vertices (Remark 2.3.4), invariance under motions of the plane, the sign flip
// when the origin crosses an edge's line, and bad files refused with the file and the problem.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <set>
#include <numbers>

#include "core/dual_model.h"
#include "core/dualization_origin.h"
#include "core/error.h"
#include "core/feature_names.h"
#include "core/polygon.h"
#include "core/temp_dir.h"

namespace dg {
namespace {

struct Pt {
  double x, y;
  std::string name;
};

std::string polyText(const std::vector<Pt>& pts) {
  std::string s = "# a test polygon\n";
  char buf[128];
  for (const Pt& p : pts) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %s\n", p.x, p.y, p.name.c_str());
    s += buf;
  }
  return s;
}

// Area centroid by the shoelace formula (the prism's volume centroid in its plane).
Vec2 areaCentroid(const std::vector<Pt>& p) {
  double a = 0, cx = 0, cy = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const Pt& i = p[k];
    const Pt& j = p[(k + 1) % p.size()];
    const double c = i.x * j.y - j.x * i.y;
    a += c, cx += (i.x + j.x) * c, cy += (i.y + j.y) * c;
  }
  return {cx / (3 * a), cy / (3 * a)};
}

// The closed form (ch. 2): the line through a and b written about the origin o as
// αx + βy = 1 has the dual point (α, β); its sign (§3.1.1) is + when the outward normal points
// away from o. `ccw`: the polygon's orientation (the outward normal is on the right of a → b).
struct Expected {
  Vec2 dual;
  int sign;
};
Expected closedForm(const Pt& a, const Pt& b, const Vec2& o, bool ccw) {
  Eigen::Matrix2d M;
  M << a.x - o.x(), a.y - o.y(), b.x - o.x(), b.y - o.y();
  const Vec2 ab = M.fullPivLu().solve(Vec2(1, 1));
  Vec2 out(b.y - a.y, a.x - b.x);  // right of a → b
  if (!ccw) out = -out;
  const double d = out.dot(Vec2(a.x - o.x(), a.y - o.y()));
  return {ab, d > 0 ? 1 : -1};
}

// The dual point of the face named `name`, in the file's axes (the model frame turns with the
// resting edge).
Vec3 fileDual(const DualModel& m, const std::string& name) {
  const int f = findFace(m, name);
  EXPECT_GE(f, 0) << name;
  return m.frame.directionToFile(m.faces.at(size_t(f)).dual);
}

// A concave hexagon-like polygon with slanted edges, clockwise in the file.
// Its notch R, S, T reaches past the centroid, so S (the notch's floor) carries sign −.
const std::vector<Pt> kHand = {{-2, -1.5, "P"}, {-3, 2, "Q"}, {1, 3.5, "R"}, {-0.5, -0.5, "S"}, {3, -1, "T"}, {2.5, -2, "U"}};

TEST(Polygon, DualPointsMatchTheClosedFormOfChapterTwo) {
  test::TempDir dir;
  const std::string path = dir.file("hand.poly", polyText(kHand));
  const DualModel m = loadDualModel(path);
  const PolygonSection s = polygonSection(m);
  ASSERT_EQ(s.edges.size(), kHand.size());
  ASSERT_EQ(s.vertices.size(), kHand.size());
  ASSERT_EQ(s.caps.size(), 2u);
  const Vec2 c = areaCentroid(kHand);
  EXPECT_NEAR(m.frame.origin_in_file.x(), c.x(), 1e-12);
  EXPECT_NEAR(m.frame.origin_in_file.y(), c.y(), 1e-12);
  EXPECT_NEAR(m.frame.origin_in_file.z(), 0.0, 1e-12);
  double area2 = 0;
  for (size_t k = 0; k < kHand.size(); ++k)
    area2 += kHand[k].x * kHand[(k + 1) % kHand.size()].y - kHand[(k + 1) % kHand.size()].x * kHand[k].y;
  ASSERT_LT(area2, 0);  // the file is clockwise: names stay with their edges
  int minus = 0;
  for (size_t k = 0; k < kHand.size(); ++k) {
    const Expected e = closedForm(kHand[k], kHand[(k + 1) % kHand.size()], c, area2 > 0);
    const Vec3 got = fileDual(m, kHand[k].name);
    EXPECT_NEAR(got.x(), e.dual.x(), 1e-12 * e.dual.norm()) << kHand[k].name;
    EXPECT_NEAR(got.y(), e.dual.y(), 1e-12 * e.dual.norm()) << kHand[k].name;
    EXPECT_NEAR(got.z(), 0.0, 1e-12 * e.dual.norm()) << kHand[k].name << ": a side face's dual point lies in w = 0";
    EXPECT_EQ(m.faces[size_t(findFace(m, kHand[k].name))].sign, e.sign) << kHand[k].name;
    minus += e.sign < 0;
  }
  EXPECT_GE(minus, 1) << "the hand polygon should have an edge whose outward normal points toward the centroid";
  // Each vertex Q's dual line {u : Q·u = 1} (Remark 2.3.4) holds both ends of its dual edge.
  for (int e : s.vertices) {
    const Vec3 q = s.point(m, e);  // model frame, about the origin
    for (const Vec3& d : m.dualEdge(e)) EXPECT_NEAR(q.dot(d), 1.0, 1e-12);
    // and Q is one of the polygon's vertices
    const Vec3 qf = m.frame.toFile(q);
    double nearest = 1e9;
    for (const Pt& p : kHand) nearest = std::min(nearest, std::hypot(qf.x() - p.x, qf.y() - p.y));
    EXPECT_LT(nearest, 1e-12);
    EXPECT_NEAR(qf.z(), 0.0, 1e-12);
  }
  // A vertical edge's name is that of the polygon vertex: its two edges.
  std::set<std::string> vertex_names;
  for (int e : s.vertices) vertex_names.insert(edgeLabel(m, e));
  EXPECT_TRUE(vertex_names.count("P/Q") || vertex_names.count("Q/P"));
}

TEST(Polygon, RestsOnTheEdgeFacingDownSoAFlatBottomKeepsTheFileAxes) {
  test::TempDir dir;
  const DualModel m = loadDualModel(DUALGRASP_SOURCE_DIR "/assets/fig1-section.poly");
  EXPECT_TRUE(m.frame.rotation.isApprox(Mat3::Identity(), 1e-15));
  EXPECT_EQ(m.faces.at(size_t(m.rest_face)).name, "I");
}

// A rotation and a translation of the plane move the dual as predicted when the origin moves
// with the polygon: the dual points turn by the same rotation (P' = n/d: n turns, d stays).
TEST(Polygon, RigidMotionOfThePlaneTurnsTheDualWithIt) {
  test::TempDir dir;
  const DualModel base = loadDualModel(dir.file("a.poly", polyText(kHand)));
  const Vec2 o0(0.3, 0.2);  // a chosen origin inside the polygon
  ModelOptions at0;
  at0.origin_in_file = Vec3(o0.x(), o0.y(), 0);
  const DualModel m0 = loadDualModel(dir.file("b.poly", polyText(kHand)), at0);
  for (double deg : {17.0, 90.0, 143.0, -61.0}) {
    const double t = deg * std::numbers::pi / 180;
    const Eigen::Matrix2d R{{std::cos(t), -std::sin(t)}, {std::sin(t), std::cos(t)}};
    const Vec2 shift(12.5, -7.25);
    std::vector<Pt> moved = kHand;
    for (Pt& p : moved) {
      const Vec2 q = R * Vec2(p.x, p.y) + shift;
      p.x = q.x(), p.y = q.y();
    }
    const std::string name = "m" + std::to_string(int(deg + 1000)) + ".poly";
    // The centroid moves with the polygon.
    const DualModel mc = loadDualModel(dir.file("c" + name, polyText(moved)));
    const Vec2 oc = R * base.frame.origin_in_file.head<2>() + shift;
    EXPECT_NEAR((mc.frame.origin_in_file.head<2>() - oc).norm(), 0.0, 1e-11);
    // A chosen origin moved with it.
    ModelOptions at;
    const Vec2 o = R * o0 + shift;
    at.origin_in_file = Vec3(o.x(), o.y(), 0);
    const DualModel mo = loadDualModel(dir.file("o" + name, polyText(moved)), at);
    for (const Pt& p : kHand) {
      for (const auto& [before, after] : {std::pair{&base, &mc}, std::pair{&m0, &mo}}) {
        const Vec3 a = fileDual(*before, p.name), b = fileDual(*after, p.name);
        const Vec2 want = R * a.head<2>();
        EXPECT_NEAR((b.head<2>() - want).norm(), 0.0, 1e-9 * want.norm()) << p.name << " at " << deg << " deg";
        EXPECT_EQ(before->faces[size_t(findFace(*before, p.name))].sign, after->faces[size_t(findFace(*after, p.name))].sign);
      }
    }
  }
}

// §3.2 in the plane: moving the origin across an edge's line flips that edge's sign, and only
// its sign (the other lines keep their side of the origin).
TEST(Polygon, SignFlipsWhenTheOriginCrossesAnEdgesLine) {
  DualModel m = loadDualModel(DUALGRASP_SOURCE_DIR "/assets/fig1-section.poly");
  std::map<std::string, int> before;
  for (const Face& f : m.faces) before[f.name] = f.sign;
  EXPECT_EQ(before["G"], 1);  // G: x = 5, outward +x; the centroid (-5, -5/3) lies on its inner side
  EXPECT_EQ(before["E"], -1);
  EXPECT_EQ(before["F"], -1);
  moveDualizationOrigin(m, Vec3(8, 0, 0));  // beyond G's line (x = 5), above the notch floor F
  for (const Face& f : m.faces) {
    if (f.name == "G") EXPECT_EQ(f.sign, -1);
    else EXPECT_EQ(f.sign, before[f.name]) << f.name;
  }
  const int g = findFace(m, "G");
  EXPECT_NEAR(m.faces[size_t(g)].dual.x(), 1.0 / (5 - 8), 1e-12);  // n/(d − n·o) = (1,0)/(5 − 8)
}

// The 2-D figure is the 3-D one seen along its prism axis: Fig. 1's object is the prism of this
// section, so each edge's 2-D dual point (u, v) is the 3-D face's (u, w) (section y = 3-D z).
TEST(Polygon, FigureOneSectionHasTheDualPointsOfTheFigureOneObject) {
  const DualModel m2 = loadDualModel(DUALGRASP_SOURCE_DIR "/assets/fig1-section.poly");
  const DualModel m3 = loadDualModel(DUALGRASP_SOURCE_DIR "/assets/fig1-offcentre-notch.obj");
  for (const char* name : {"B", "C", "D", "E", "F", "G", "H", "I"}) {
    const Face& a = m2.faces.at(size_t(findFace(m2, name)));
    const Face& b = m3.faces.at(size_t(findFace(m3, name)));
    EXPECT_NEAR(a.dual.x(), b.dual.x(), 1e-12) << name;
    EXPECT_NEAR(a.dual.y(), b.dual.z(), 1e-12) << name;
    EXPECT_EQ(a.sign, b.sign) << name;
  }
}

void expectRefused(const std::string& path, const std::string& problem) {
  for (int via = 0; via < 2; ++via) {
    try {
      if (via == 0) (void)readPolygon(path);
      else (void)loadDualModel(path);
      ADD_FAILURE() << "accepted " << path;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(problem), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

TEST(Polygon, BadFilesAreRefusedWithTheFileAndTheProblem) {
  test::TempDir dir;
  expectRefused(dir.file("two.poly", "0 0\n1 0\n"), "has 2 vertices (a polygon needs at least 3)");
  expectRefused(dir.file("empty.poly", "# nothing\n"), "has 0 vertices");
  expectRefused(dir.file("bowtie.poly", "0 0\n2 2\n2 0\n0 2\n"), "self-intersecting");
  expectRefused(dir.file("touch.poly", "0 0\n4 0\n4 4\n2 0\n0 4\n"), "self-intersecting");
  expectRefused(dir.file("back.poly", "0 0\n4 0\n2 0\n2 3\n"), "self-intersecting");
  expectRefused(dir.file("repeat.poly", "0 0\n4 0\n4 4\n4 0\n0 4\n"), "lines 2 and 4 give the same point (4, 0)");
  expectRefused(dir.file("inf.poly", "0 0\n4 inf\n0 4\n"), "line 2: 'inf' is not a finite number");
  expectRefused(dir.file("nan.poly", "0 0\nnan 4\n0 4\n"), "line 2: 'nan' is not a finite number");
  expectRefused(dir.file("huge.poly", "0 0\n4 1e999\n0 4\n"), "line 2: '1e999' is not a finite number");
  expectRefused(dir.file("word.poly", "0 0\n4 x\n0 4\n"), "line 2: 'x' is not a number");
  expectRefused(dir.file("three.poly", "0 0\n4 0 A B\n0 4\n"), "line 2: expected 'x y [NAME]', found 4 word(s)");
  expectRefused(dir.file("straight.poly", "0 0\n2 0\n4 0\n4 4\n"), "line 2: vertex (2, 0) lies on the straight line");
  expectRefused(dir.file("twice.poly", "0 0 A\n4 0 A\n0 4\n"), "line 2: the name 'A' is used twice");
  expectRefused(dir.file("cap.poly", "0 0 top\n4 0\n0 4\n"), "'top' names a cap of the prism");
  expectRefused(dir.file("id.poly", "0 0 f3\n4 0\n0 4\n"), "'f3' is not a name");
}

TEST(Polygon, NamesDefaultToLettersInOrderAroundThePolygon) {
  test::TempDir dir;
  const Polygon p = readPolygon(dir.file("n.poly", "0 0\n4 0 A\n4 4\n0 4 Z\n"));
  EXPECT_EQ(p.edge_names, (std::vector<std::string>{"B", "A", "C", "Z"}));
  const DualModel m = loadDualModel(dir.file("n2.poly", "0 0\n4 0 A\n4 4\n0 4 Z\n"));
  for (const char* n : {"A", "B", "C", "Z", "top", "bottom"}) EXPECT_GE(findFace(m, n), 0) << n;
}

}  // namespace
}  // namespace dg
