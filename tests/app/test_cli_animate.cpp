// `dualgrasp animate`: the animated WebP decodes (libwebp's own decoder) to the asked number of
// frames of the asked size, each frame the PNG of the same number pixel for pixel (lossless);
// the PNG sequence has exactly that many files; an orbit or origin-path frame is the single
// snapshot of its state (a roll sweep fits one camera to all its frames);
// the same command gives the same bytes twice.
#include <gtest/gtest.h>
#include <stb_image.h>

#include <filesystem>
#include <regex>
#include <vector>

#include "app/animation_output.h"
#include "app/cli_runner.h"

namespace dg::test {
namespace {

namespace fs = std::filesystem;

const std::string kFig1 = kAssets + "fig1-offcentre-notch.obj";

TEST(Animate, OrbitDecodesToTheFramesAskedForEachEqualToItsPng) {
  TempDir dir;
  const fs::path out = dir.path / "orbit";
  const RunResult r = runDualgrasp("animate " + kFig1 + " --orbit 360 --frames 5 --size 200x100 --camera 10,20 -o " +
                                   out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<fs::path> pngs = framePngs(out);
  ASSERT_EQ(pngs.size(), 5u);
  EXPECT_EQ(pngs.front().filename(), "frame-0001.png");
  EXPECT_EQ(pngs.back().filename(), "frame-0005.png");
  const Decoded d = decodeWebp(readFile(out / "animation.webp"));
  EXPECT_EQ(d.frames, 5);
  EXPECT_EQ(d.width, 200);
  EXPECT_EQ(d.height, 100);
  EXPECT_EQ(d.loops, 0);  // loops forever
  ASSERT_EQ(d.rgba.size(), 5u);
  for (size_t k = 0; k < pngs.size(); ++k) {
    int w = 0, h = 0, n = 0;
    stbi_uc* px = stbi_load(pngs[k].c_str(), &w, &h, &n, 3);
    ASSERT_NE(px, nullptr);
    ASSERT_EQ(w, 200);
    ASSERT_EQ(h, 100);
    size_t differ = 0;
    for (size_t i = 0; i < size_t(w) * h; ++i)
      for (int c = 0; c < 3; ++c) differ += px[i * 3 + c] != d.rgba[k][i * 4 + c];
    stbi_image_free(px);
    EXPECT_EQ(differ, 0u) << "frame " << k + 1 << " of the WebP differs from its PNG";
  }
  // The camera moves: neighbouring frames differ; frame 2 (azimuth 10 + 72) is the single
  // snapshot from there.
  EXPECT_NE(readFile(pngs[0]), readFile(pngs[1]));
  const std::string single = (dir.path / "single.png").string();
  const RunResult one = runDualgrasp("snapshot " + kFig1 + " --size 200x100 --camera 82,20 -o " + single);
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_TRUE(readFile(pngs[1]) == readFile(single)) << "frame 2 is not the snapshot at azimuth 82";
}

TEST(Animate, RollSweepRepeatsByteForByte) {
  TempDir dir;
  const std::string args = "animate " + kFig1 + " --pair 0 --roll-sweep --roll-range 0,90 --frames 4 --size 240x120";
  const fs::path one = dir.path / "one", two = dir.path / "two";
  RunResult r = runDualgrasp(args + " -o " + one.string());
  ASSERT_EQ(r.status, 0) << r.err;
  r = runDualgrasp(args + " -o " + two.string());
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(framePngs(one).size(), 4u);
  EXPECT_TRUE(readFile(one / "animation.webp") == readFile(two / "animation.webp")) << "WebP bytes differ";
  for (int k = 1; k <= 4; ++k) {
    const std::string name = "frame-000" + std::to_string(k) + ".png";
    EXPECT_TRUE(readFile(one / name) == readFile(two / name)) << name << " differs between runs";
  }
  EXPECT_EQ(decodeWebp(readFile(one / "animation.webp")).frames, 4);
  // The gripper turns: the first and last frames differ.
  EXPECT_NE(readFile(one / "frame-0001.png"), readFile(one / "frame-0004.png"));
}

TEST(Animate, OriginPathRebuildsTheModelAtEachFrame) {
  TempDir dir;
  const fs::path out = dir.path / "origin";
  // Volume centroid (-5, 0, -1.67); the path crosses no face plane.
  RunResult r = runDualgrasp("animate " + kFig1 + " --origin-path -20,-5,-5:0,5,5 --frames 3 --size 200x100 --view dual -o " +
                             out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_EQ(framePngs(out).size(), 3u);
  EXPECT_EQ(decodeWebp(readFile(out / "animation.webp")).frames, 3);
  // The middle frame is the snapshot dualized from the middle point.
  const std::string single = (dir.path / "single.png").string();
  r = runDualgrasp("snapshot " + kFig1 + " --origin -10,0,0 --size 200x100 --view dual -o " + single);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(readFile(out / "frame-0002.png") == readFile(single));
  EXPECT_NE(readFile(out / "frame-0001.png"), readFile(out / "frame-0002.png"));
}

TEST(Animate, RefusesWithoutOneSourceAndWritesNothingOnAFailedFrame) {
  TempDir dir;
  const fs::path out = dir.path / "a";
  RunResult r = runDualgrasp("animate " + kFig1 + " --frames 3 -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("give one of --roll-sweep, --origin-path, --orbit"), std::string::npos) << r.err;
  r = runDualgrasp("animate " + kFig1 + " --orbit 90 --roll-sweep --pair 0 -o " + out.string());
  EXPECT_EQ(r.status, 1);
  r = runDualgrasp("animate " + kFig1 + " --roll-sweep -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("needs --pair"), std::string::npos) << r.err;
  r = runDualgrasp("animate " + kFig1 + " --orbit 90 --frames 0 -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--frames: must lie in 1..3600"), std::string::npos) << r.err;
  // The last point lies on face A's plane (y = 15): its frame cannot be dualized; no file is written.
  r = runDualgrasp("animate " + kFig1 + " --origin-path -10,0,0:-10,15,0 --frames 2 --size 64x32 -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("frame 2 of 2"), std::string::npos) << r.err;
  EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out));
}

}  // namespace
}  // namespace dg::test
