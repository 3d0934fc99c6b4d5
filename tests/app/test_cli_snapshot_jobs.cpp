// `dualgrasp snapshot --jobs FILE`: each good line's PNG is the single snapshot's bytes for the
// same options; a bad line is reported with its file and line number while the others are
// written, and the command then fails; a jobs file that is no file of jobs is refused in one line.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "app/cli_runner.h"

namespace dg::test {
namespace {

namespace fs = std::filesystem;

const std::string kFig1 = kAssets + "fig1-offcentre-notch.obj";
const std::string kCube = kAssets + "cube.obj";

size_t lines(const std::string& text) { return size_t(std::count(text.begin(), text.end(), '\n')); }

TEST(SnapshotJobs, GoodLinesEqualSingleSnapshotsAndBadLinesAreNamed) {
  TempDir dir;
  const std::string a = (dir.path / "a.png").string(), b = (dir.path / "b.png").string(),
                    c = (dir.path / "c.png").string();
  const std::string jobs = dir.file(
      "jobs.jsonl",
      // line 1: a pair, its pose and verdict; line 2: a mesh that is not there; line 3 blank;
      // line 4: malformed JSON; line 5: the same mesh as line 1 with other view options (the
      // model is shared); line 6: another mesh; line 7: an unknown key.
      "{\"mesh\": \"" + kFig1 + "\", \"output\": \"" + a + "\", \"size\": \"320x160\", \"pair\": 0, \"roll\": 40}\n"
      "{\"mesh\": \"" + (dir.path / "missing.obj").string() + "\", \"output\": \"" + (dir.path / "x.png").string() + "\"}\n"
      "\n"
      "{\"mesh\": \"" + kFig1 + "\", \"output\": \n"
      "{\"mesh\": \"" + kFig1 + "\", \"output\": \"" + b + "\", \"size\": \"300x200\", \"view\": \"real\", "
      "\"camera\": [30, 20], \"highlight\": [\"B\", \"C\"], \"hull\": true}\n"
      "{\"mesh\": \"" + kCube + "\", \"output\": \"" + c + "\", \"size\": \"256x128\", \"view\": \"dual\", \"no_labels\": true}\n"
      "{\"mesh\": \"" + kCube + "\", \"output\": \"" + (dir.path / "y.png").string() + "\", \"sise\": \"1x1\"}\n");
  const RunResult r = runDualgrasp("snapshot --jobs " + jobs);
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("jobs.jsonl:2: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("jobs.jsonl:4: malformed JSON"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("jobs.jsonl:7: unknown key 'sise'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("3 of 6 jobs failed (3 written)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir.path / "x.png"));
  EXPECT_FALSE(fs::exists(dir.path / "y.png"));

  // The same snapshots one process each.
  const struct {
    std::string out, args;
  } singles[] = {
      {a, kFig1 + " --size 320x160 --pair 0 --roll 40"},
      {b, kFig1 + " --size 300x200 --view real --camera 30,20 --highlight B,C --hull"},
      {c, kCube + " --size 256x128 --view dual --no-labels"},
  };
  for (const auto& s : singles) {
    SCOPED_TRACE(s.args);
    const std::string single = (dir.path / "single.png").string();
    const RunResult one = runDualgrasp("snapshot " + s.args + " -o " + single);
    ASSERT_EQ(one.status, 0) << one.err;
    ASSERT_TRUE(fs::exists(s.out));
    const std::string batch_bytes = readFile(s.out), single_bytes = readFile(single);
    EXPECT_GT(batch_bytes.size(), 1000u);
    EXPECT_TRUE(batch_bytes == single_bytes) << "the batch's PNG differs from the single snapshot's";
  }
}

TEST(SnapshotJobs, AllGoodLinesExitZero) {
  TempDir dir;
  std::string text = "# comment lines and blank lines are skipped\n\n";
  for (int k = 0; k < 3; ++k)
    text += "{\"mesh\": \"" + kCube + "\", \"output\": \"" + (dir.path / ("c" + std::to_string(k) + ".png")).string() +
            "\", \"size\": \"64x32\", \"camera\": \"" + std::to_string(30 * k) + ",20\"}\n";
  const RunResult r = runDualgrasp("snapshot --jobs " + dir.file("jobs.jsonl", text) + " --threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(fs::exists(dir.path / ("c" + std::to_string(k) + ".png")));
  // Different cameras, different images.
  EXPECT_NE(readFile(dir.path / "c0.png"), readFile(dir.path / "c1.png"));
}

TEST(SnapshotJobs, TwoLinesWithOneOutputAreRefused) {
  TempDir dir;
  const std::string out = (dir.path / "same.png").string();
  const std::string line = "{\"mesh\": \"" + kCube + "\", \"output\": \"" + out + "\", \"size\": \"64x32\"}\n";
  const RunResult r = runDualgrasp("snapshot --jobs " + dir.file("jobs.jsonl", line + line));
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.err.find("jobs.jsonl:2: " + out + ": also the output of line 1"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));  // line 1 still written
}

TEST(SnapshotJobs, AFileThatHoldsNoJobsIsRefusedInOneLine) {
  TempDir dir;
  // A FIFO is never opened for reading (nothing would ever arrive).
  const std::string fifo = (dir.path / "fifo.jsonl").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  RunResult r = runDualgrasp("snapshot --jobs " + fifo, 20);
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("fifo.jsonl: not a regular file"), std::string::npos) << r.err;

  // Larger than the limit (a sparse file: nothing is written to disk).
  const fs::path big = dir.path / "big.jsonl";
  { std::ofstream(big) << "x"; }
  fs::resize_file(big, (64u << 20) + 1);
  r = runDualgrasp("snapshot --jobs " + big.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("too large"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("limit 64 MiB"), std::string::npos) << r.err;

  // JSON, but not JSON Lines: a pretty-printed array has no line that is a job.
  r = runDualgrasp("snapshot --jobs " + dir.file("array.json", "[\n  {\n    \"mesh\": \"" + kCube +
                                                                   "\",\n    \"output\": \"" +
                                                                   (dir.path / "o.png").string() + "\"\n  }\n]\n"));
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("array.json: no line is a job"), std::string::npos) << r.err;

  r = runDualgrasp("snapshot --jobs " + dir.file("empty.jsonl", "\n# nothing\n"));
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("holds no job"), std::string::npos) << r.err;

  r = runDualgrasp("snapshot --jobs " + (dir.path / "absent.jsonl").string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.err), 1u) << r.err;
  EXPECT_NE(r.err.find("absent.jsonl: jobs file not found"), std::string::npos) << r.err;

  // --jobs takes everything from the file.
  r = runDualgrasp("snapshot " + kCube + " --jobs " + dir.file("one.jsonl", "{}\n"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("--jobs"), std::string::npos) << r.err;
}

TEST(SnapshotJobs, WrongTypesAndMissingKeysNameTheLine) {
  TempDir dir;
  const std::string text = "{\"mesh\": \"" + kCube + "\"}\n"
                           "[1, 2]\n"
                           "{\"mesh\": \"" + kCube + "\", \"output\": \"" + (dir.path / "p.png").string() + "\", \"pair\": true}\n"
                           "{\"mesh\": \"" + kCube + "\", \"output\": \"" + (dir.path / "q.png").string() + "\", \"size\": \"9x9\"}\n";
  const RunResult r = runDualgrasp("snapshot --jobs " + dir.file("jobs.jsonl", text));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("jobs.jsonl:1: no \"output\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("jobs.jsonl:2: expected a JSON object"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("jobs.jsonl:3: 'pair' must be a string"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("jobs.jsonl:4: snapshot: image size 9x9 is out of range"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("4 of 4 jobs failed (0 written)"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dg::test
