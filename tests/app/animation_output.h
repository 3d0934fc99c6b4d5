#pragma once
// What `dualgrasp animate` writes, read back for the tests: the animated WebP decoded by
// libwebp's own decoder (each frame the whole canvas, with the time it ends at) and the
// frame-NNNN.png files of a folder.
#include <webp/demux.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

namespace dg::test {

struct Decoded {
  int width = 0, height = 0, frames = 0, loops = -1;
  std::vector<std::vector<uint8_t>> rgba;  // each frame, whole canvas
  std::vector<int> end_ms;                 // when each frame ends (libwebp's timestamp)
};

inline Decoded decodeWebp(const std::string& bytes) {
  Decoded d;
  WebPData data{reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()};
  WebPAnimDecoderOptions o;
  if (!WebPAnimDecoderOptionsInit(&o)) return d;
  o.color_mode = MODE_RGBA;
  o.use_threads = 0;
  WebPAnimDecoder* dec = WebPAnimDecoderNew(&data, &o);
  if (!dec) return d;
  WebPAnimInfo info;
  if (WebPAnimDecoderGetInfo(dec, &info)) {
    d.width = int(info.canvas_width), d.height = int(info.canvas_height);
    d.frames = int(info.frame_count), d.loops = int(info.loop_count);
    while (WebPAnimDecoderHasMoreFrames(dec)) {
      uint8_t* buf = nullptr;
      int ts = 0;
      if (!WebPAnimDecoderGetNext(dec, &buf, &ts)) break;
      d.rgba.emplace_back(buf, buf + size_t(d.width) * d.height * 4);
      d.end_ms.push_back(ts);
    }
  }
  WebPAnimDecoderDelete(dec);
  return d;
}

// The frame-*.png files of a folder, sorted.
inline std::vector<std::filesystem::path> framePngs(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  static const std::regex re(R"(frame-\d{4}\.png)");
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (std::regex_match(e.path().filename().string(), re)) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace dg::test
