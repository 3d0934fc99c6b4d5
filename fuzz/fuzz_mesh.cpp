// libFuzzer target: a file's bytes through the whole import (pre-checks, importer, preparation,
// self-intersection) and the model build, then the model document. Any dg::Error is a clean
// refusal; a crash, a sanitizer report, another exception, a hang or a non-finite number in the
// document of a model that built is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "app/model_json.h"
#include "core/dual_model.h"
#include "core/error.h"

namespace {

namespace fs = std::filesystem;

// The seeds are plain mesh files, so the format is read from the content, not a selector byte.
const char* extensionFor(std::string_view d) {
  if (d.substr(0, 3) == "ply") return ".ply";
  if (d.substr(0, 4) == "glTF") return ".glb";
  const auto first = d.find_first_not_of(" \t\r\n");
  if (first != std::string_view::npos && d[first] == '{') return ".gltf";
  if (d.substr(0, 5) == "solid" || (d.size() >= 84 && d.find('\0') < 84)) return ".stl";
  const auto line = d.substr(0, d.find('\n'));
  if (line.find("OFF") != std::string_view::npos || (first != std::string_view::npos && d[first] >= '0' && d[first] <= '9'))
    return ".off";
  return ".obj";
}

// One folder per process for the input file, removed at exit.
struct Folder {
  fs::path path = fs::temp_directory_path() / ("dualgrasp-fuzz-mesh-" + std::to_string(::getpid()));
  Folder() { fs::create_directories(path); }
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

const fs::path& folder() {
  static const Folder dir;
  return dir.path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const fs::path path = folder() / (std::string("input") + extensionFor(bytes));
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
  }
  dg::DualModel model;
  try {
    model = dg::loadDualModel(path.string());
  } catch (const dg::Error&) {
    fs::remove(path);
    return 0;
  }
  fs::remove(path);
  try {
    (void)dg::app::modelJson(model);
  } catch (const dg::Error& e) {
    std::fprintf(stderr, "model built but its document failed: %s\n", e.what());
    std::abort();
  }
  return 0;
}
