#include "render/image.h"

#include <stb_image_write.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace dg::render {

namespace {
// libstb's writer tries all five PNG filters on every row and runs its deflate at level 8:
// ~0.12 s for a 1600×800 render. One filter (Sub: flat-shaded renders are long horizontal runs)
// at level 1 takes about half that; the files are the same pixels, 6 % smaller on a dense
// render and up to a quarter larger on the figures. Set once, before main, never changed.
[[maybe_unused]] const bool kFastPng = (stbi_write_force_png_filter = 1, stbi_write_png_compression_level = 1, true);
}  // namespace

std::vector<std::uint8_t> encodePng(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != size_t(image.width) * image.height * 4)
    throw Error("PNG", "image has no pixels");
  std::vector<std::uint8_t> rgb(size_t(image.width) * image.height * 3);
  for (size_t i = 0, n = size_t(image.width) * image.height; i < n; ++i)
    std::memcpy(&rgb[i * 3], &image.rgba[i * 4], 3);
  std::vector<std::uint8_t> out;
  auto sink = [](void* context, void* data, int size) {
    auto* v = static_cast<std::vector<std::uint8_t>*>(context);
    auto* bytes = static_cast<std::uint8_t*>(data);
    v->insert(v->end(), bytes, bytes + size);
  };
  if (!stbi_write_png_to_func(sink, &out, image.width, image.height, 3, rgb.data(),
                              image.width * 3))
    throw Error("PNG", "encoding failed");
  return out;
}

void writePng(const std::string& path, const Image& image) {
  namespace fs = std::filesystem;
  const std::vector<std::uint8_t> bytes = encodePng(image);
  fs::path target(path);
  fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw Error(path, "is a directory");
  if (!fs::is_directory(dir, ec)) throw Error(path, "directory " + dir.string() + " does not exist");
  // Temporary name beside the target, unique per process, so rename() is atomic on one
  // filesystem.
  fs::path tmp = dir / ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()));
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw Error(path, std::string("cannot write: ") + std::strerror(errno));
  bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  ok = (std::fflush(f) == 0) && ok;
  ok = (std::fclose(f) == 0) && ok;
  if (!ok) {
    std::remove(tmp.c_str());
    throw Error(path, "write failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    int e = errno;
    std::remove(tmp.c_str());
    throw Error(path, std::string("cannot rename the temporary file onto it: ") + std::strerror(e));
  }
}

}  // namespace dg::render
