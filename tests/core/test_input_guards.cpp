// The checks before import and the output writer: glTF depth and references, PLY/OFF counts,
// regular-file reads, and outputs written together or not at all to regular files only.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error.h"
#include "core/import_guard.h"
#include "core/input_file.h"
#include "core/mesh.h"
#include "core/output_file.h"

using namespace dg;
namespace fs = std::filesystem;

namespace {

struct Dir {
  fs::path path = fs::temp_directory_path() / ("dg_guard_" + std::to_string(::getpid()) + "_" + std::to_string(rand()));
  Dir() { fs::create_directories(path / "in"); }
  ~Dir() { fs::remove_all(path); }
  std::string put(const std::string& name, const std::string& text) const {
    std::ofstream(path / name, std::ios::binary) << text;
    return (path / name).string();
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

std::string gltf(const std::string& extra) { return R"({"asset": {"version": "2.0"})" + extra + "}"; }

}  // namespace

TEST(ImportGuard, GltfNestingAndNodes) {
  Dir d;
  ImportLimits lim;
  lim.max_json_depth = 10;
  lim.max_node_depth = 3;
  const std::string ok = d.put("in/ok.gltf", gltf(R"(, "nodes": [{"children": [1]}, {"children": [2]}, {}])"));
  EXPECT_EQ(refusal([&] { checkImportInput(ok, lim); }), "");
  const std::string deep = d.put("in/deep.gltf", gltf(R"(, "extras": [[[[[[[[[[["x"]]]]]]]]]]])"));
  EXPECT_NE(refusal([&] { checkImportInput(deep, lim); }).find("nested deeper than 10"), std::string::npos);
  // Brackets inside strings do not count.
  const std::string str = d.put("in/str.gltf", gltf(R"(, "extras": "[[[[[[[[[[[[[[[[\"[[[[")"));
  EXPECT_EQ(refusal([&] { checkImportInput(str, lim); }), "");
  const std::string tall =
      d.put("in/tall.gltf", gltf(R"(, "nodes": [{"children": [1]}, {"children": [2]}, {"children": [3]}, {}])"));
  EXPECT_NE(refusal([&] { checkImportInput(tall, lim); }).find("deeper than 3"), std::string::npos);
  const std::string cycle = d.put("in/cycle.gltf", gltf(R"(, "nodes": [{"children": [1]}, {"children": [0]}])"));
  EXPECT_NE(refusal([&] { checkImportInput(cycle, lim); }).find("cycle"), std::string::npos);
  const std::string two = d.put("in/two.gltf", gltf(R"(, "nodes": [{"children": [2]}, {"children": [2]}, {}])"));
  EXPECT_NE(refusal([&] { checkImportInput(two, lim); }).find("two parents"), std::string::npos);
  const std::string bad = d.put("in/bad.gltf", gltf(R"(, "nodes": [{"children": [7]}])"));
  EXPECT_NE(refusal([&] { checkImportInput(bad, lim); }).find("no node"), std::string::npos);
  const std::string notjson = d.put("in/x.gltf", "{\"asset\": ");
  EXPECT_NE(refusal([&] { checkImportInput(notjson, lim); }).find("not valid glTF JSON"), std::string::npos);
}

TEST(ImportGuard, GltfReferencesStayInTheFolder) {
  Dir d;
  d.put("in/buf.bin", std::string(36, '\0'));
  fs::create_directories(d.path / "in" / "sub");
  d.put("in/sub/img.png", "x");
  d.put("outside.bin", "x");
  fs::create_symlink(d.path / "outside.bin", d.path / "in" / "link.bin");
  auto withUri = [&](const std::string& key, const std::string& uri) {
    return d.put("in/r.gltf", gltf(", \"" + key + "\": [{\"uri\": \"" + uri + "\"}]"));
  };
  for (const char* ok : {"buf.bin", "./buf.bin", "sub/img.png", "sub%2Fimg.png", "data:application/octet-stream;base64,AAAA",
                         "missing.bin"})
    EXPECT_EQ(refusal([&] { checkImportInput(withUri("buffers", ok)); }), "") << ok;
  for (const char* bad : {"../outside.bin", "sub/../../outside.bin", "%2E%2E/outside.bin", "/etc/passwd", "file:///etc/passwd",
                          "http://example.com/x.bin", "C:/x.bin", "link.bin", "sub", "..\\\\outside.bin"}) {
    EXPECT_NE(refusal([&] { checkImportInput(withUri("buffers", bad)); }).find("refused"), std::string::npos) << bad;
    EXPECT_NE(refusal([&] { checkImportInput(withUri("images", bad)); }).find("refused"), std::string::npos) << bad;
  }
  ASSERT_EQ(::mkfifo((d.path / "in" / "fifo.bin").c_str(), 0600), 0);
  EXPECT_NE(refusal([&] { checkImportInput(withUri("buffers", "fifo.bin")); }).find("not a regular file"), std::string::npos);
}

// PLY and OFF never reach assimp: their readers (core/mesh_readers.h) refuse what the import
// guard used to, each check in one place (importMesh = the guard, then the reader).
TEST(ImportGuard, PlyAndOffRefusedByTheirReaders) {
  Dir d;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                           "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto import = [&](const std::string& name, const std::string& text) {
    return refusal([&] { importMesh(d.put("in/" + name, text)); });
  };
  EXPECT_EQ(import("ok.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "");
  EXPECT_NE(import("z.ply", head + "0 0 0\n1 0 0\n0 1 0\n0\n").find("face 0 has 0 vertices"), std::string::npos);
  EXPECT_NE(import("t.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n").find("PLY face 0 (line 4): fewer values"),
            std::string::npos);
  EXPECT_NE(import("s.ply", head + "0 0 0\n1 0 0\n").find("declares 3 vertex elements"), std::string::npos);
  EXPECT_NE(import("r.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").find("face 0 refers to vertex"), std::string::npos);
  EXPECT_NE(import("n.ply", head + "0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n").find("'x' is not a number"), std::string::npos);
  EXPECT_NE(import("m.ply", head + "0 0 0\n1 0\n0 1 0 0\n3 0 1 2\n").find("PLY vertex 1 (line 2): fewer values"),
            std::string::npos);
  EXPECT_NE(import("e.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 7\n").find("PLY face 0 (line 4): more values"),
            std::string::npos);
  std::string huge = head;
  huge.replace(huge.find("vertex 3"), 8, "vertex 18446744073709551615");
  EXPECT_NE(import("h.ply", huge + "0 0 0\n"), "");
  // Binary: a face count of zero in a little-endian list.
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n";
  bin += std::string(36, '\0');
  bin += std::string("\x03", 1) + std::string(12, '\0') + std::string("\x00", 1);
  EXPECT_NE(import("b.ply", bin).find("face 1 has 0 vertices"), std::string::npos);
  EXPECT_NE(import("h.off", "OFF\n# c\n1000000 1 0\n0 0 0\n").find("declares 1000000 vertices"), std::string::npos);
  EXPECT_NE(import("k.off", "1000000 1 0\n0 0 0\n").find("declares 1000000 vertices"), std::string::npos);
  EXPECT_NE(import("f.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0\n").find("face 1 has 0 vertices"),
            std::string::npos);
  EXPECT_EQ(import("ok.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "");
  // OBJ's reader opens no material library, so no mtllib reference is refused or followed (the
  // sentinel check: Hardening.ObjMaterialLibraryOutsideTheFolderIsNeverOpened).
  EXPECT_EQ(import("a.obj", "mtllib ../../x.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "");
}

TEST(ImportGuard, SizeLimit) {
  Dir d;
  ImportLimits lim;
  lim.max_file_bytes = 100;
  EXPECT_NE(refusal([&] { checkImportInput(d.put("in/a.stl", std::string(101, 'x')), lim); }).find("limit 100 bytes"),
            std::string::npos);
  EXPECT_NE(refusal([&] { checkImportInput(d.put("in/e.stl", "")); }).find("empty"), std::string::npos);
}

TEST(InputFile, OnlyRegularFilesOfBoundedSize) {
  Dir d;
  EXPECT_EQ(readRegularFile(d.put("a.json", "{}"), 10, "gripper file"), "{}");
  EXPECT_NE(refusal([&] { readRegularFile(d.put("b.json", "{}   "), 4, "gripper file"); }).find("too large"), std::string::npos);
  fs::create_symlink("/dev/zero", d.path / "zero");
  ASSERT_EQ(::mkfifo((d.path / "fifo").c_str(), 0600), 0);
  for (const char* n : {"zero", "fifo"})
    EXPECT_NE(refusal([&] { readRegularFile((d.path / n).string(), 10, "script"); }).find("not a regular file"),
              std::string::npos);
  EXPECT_NE(refusal([&] { readRegularFile((d.path / "none").string(), 10, "script"); }).find("not found"), std::string::npos);
  EXPECT_NE(refusal([&] { readRegularFile(d.path.string(), 10, "script"); }).find("directory"), std::string::npos);
}

TEST(OutputFile, TogetherOrNotAtAll) {
  Dir d;
  const std::string a = (d.path / "a.txt").string(), b = (d.path / "b.txt").string();
  writeFilesTogether({{a, "A", {}}, {b, "", [](std::ostream& o) { o << "B" << 1; }}});
  std::ifstream ia(a), ib(b);
  std::string sa, sb;
  ia >> sa;
  ib >> sb;
  EXPECT_EQ(sa, "A");
  EXPECT_EQ(sb, "B1");
  // The producer of the second fails: neither changes, no temporary remains.
  EXPECT_THROW(writeFilesTogether({{a, "new", {}}, {b, "", [](std::ostream&) { throw Error("x", "failed"); }}}), Error);
  std::ifstream ia2(a);
  ia2 >> sa;
  EXPECT_EQ(sa, "A");
  // A missing folder, a FIFO, a symlink, a directory: refused before anything is written.
  ASSERT_EQ(::mkfifo((d.path / "f").c_str(), 0600), 0);
  fs::create_symlink(a, d.path / "l");
  fs::create_directories(d.path / "dir");
  for (const fs::path& p : {d.path / "no" / "x", d.path / "f", d.path / "l", d.path / "dir"})
    EXPECT_THROW(writeFilesTogether({{a, "new", {}}, {p.string(), "x", {}}}), Error) << p;
  EXPECT_THROW(writeFilesTogether({{a, "1", {}}, {a, "2", {}}}), Error);
  std::ifstream ia3(a);
  ia3 >> sa;
  EXPECT_EQ(sa, "A");
  EXPECT_TRUE(fs::is_symlink(d.path / "l"));
  int files = 0;
  for (const auto& e : fs::directory_iterator(d.path)) files += e.path().filename().string().find(".tmp") == std::string::npos;
  EXPECT_EQ(files, 6);  // in, a, b, f, l, dir
}
