// The rounding hint (core/precision.h, roundingHint): every error that the input's rounding can
// cause — a rest face off the hull, an origin too near a face plane, a self-intersection — ends
// with the same clause, and only when the input's precision raised a tolerance: checked on a
// float32 part placed far from its file origin against the same part given exactly (in memory,
// or as the decimal OBJ asset, whose short numbers are exact).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "core/dual_model.h"
#include "core/error.h"
#include "core/mesh.h"
#include "core/precision.h"
#include "mesh_factory.h"

using namespace dg;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("dg-precision-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// `m` moved by `offset` and written as binary STL (float32 coordinates).
std::string far(const TempDir& d, TriangleMesh m, const Vec3& offset, const std::string& name) {
  for (Vec3& p : m.positions) p += offset;
  const std::string path = (d.path / name).string();
  writeBinaryStl(m, path);
  return path;
}

const std::string kHint = "coordinates resolve only";

}  // namespace

TEST(RoundingHint, OnlyWhenTheInputRaisedATolerance) {
  InputPrecision p;
  p.encoding = "float32";
  p.quantization = 0.002;
  p.max_abs = 2e4;
  const Tolerances asked;
  EXPECT_EQ(roundingHint(asked, asked, p), "");
  const Tolerances used = effectiveTolerances(asked, 17.3, p);
  ASSERT_TRUE(tolerancesRaised(asked, used));
  EXPECT_EQ(roundingHint(asked, used, p),
            " (its float32 coordinates resolve only 0.002 here: the file may be too coarse for the part's size)");
}

TEST(RoundingHint, EveryRoundingErrorOfAFarFloat32PartEndsWithIt) {
  TempDir d;
  const Vec3 offset = Vec3::Constant(2e4);  // float32 spacing there: 2^-9 ≈ 0.002
  // Self-intersection: a box's corner pushed through the opposite face.
  TriangleMesh pushed = dg::test::box(Vec3(0, 0, 0), Vec3(10, 10, 10));
  for (Vec3& v : pushed.positions)
    if (v == Vec3(10, 10, 10)) v = Vec3(4, 4, -5);
  const std::string near_msg = refusal([&] { prepareMesh(pushed, "pushed"); });
  const std::string far_msg = refusal([&] { loadMesh(far(d, pushed, offset, "pushed-far.stl")); });
  EXPECT_NE(near_msg.find("intersects itself"), std::string::npos) << near_msg;
  EXPECT_EQ(near_msg.find(kHint), std::string::npos) << near_msg;
  EXPECT_NE(far_msg.find("intersects itself"), std::string::npos) << far_msg;
  EXPECT_NE(far_msg.find(" (its float32 " + kHint), std::string::npos) << far_msg;

  // Rest face off the hull and an origin on a face plane, on an L-block (one concave corner).
  const std::string asset = std::string(DUALGRASP_SOURCE_DIR) + "/assets/l-block.obj";
  const TriangleMesh l = importMesh(asset);
  for (const Vec3& at : {Vec3(Vec3::Zero()), offset}) {
    SCOPED_TRACE(at.x());
    const std::string path = at.x() > 0 ? far(d, l, at, "l-far.stl") : asset;
    const DualModel m = loadDualModel(path);
    int off_hull = -1;
    for (size_t f = 0; f < m.faces.size(); ++f)
      if (!m.faces[f].on_hull) off_hull = int(f);
    ASSERT_GE(off_hull, 0);
    ModelOptions rest;
    rest.rest_face = off_hull;
    const std::string rest_msg = refusal([&] { loadDualModel(path, rest); });
    EXPECT_NE(rest_msg.find("is not on the convex hull"), std::string::npos) << rest_msg;
    ModelOptions origin;
    origin.origin_in_file = m.frame.toFile(m.faces[0].offset * m.faces[0].normal);  // on face 0's plane
    const std::string origin_msg = refusal([&] { loadDualModel(path, origin); });
    EXPECT_NE(origin_msg.find("a face plane passes within"), std::string::npos) << origin_msg;
    for (const std::string& msg : {rest_msg, origin_msg})
      EXPECT_EQ(msg.find(kHint) != std::string::npos, at.x() > 0) << msg;
  }
}
