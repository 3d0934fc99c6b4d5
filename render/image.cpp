#include "render/image.h"

#include <stb_image_write.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "core/output_file.h"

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
  const std::vector<std::uint8_t> bytes = encodePng(image);
  // Regular files only, temporary beside the target then renamed (core/output_file.h).
  writeFilesTogether({OutputFile{path, std::string(bytes.begin(), bytes.end()), {}}});
}

}  // namespace dg::render
