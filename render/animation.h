#pragma once
// Animated images: the frames of `dualgrasp animate` as one animated WebP (libwebp's
// WebPAnimEncoder, lossless, so every frame keeps the PNG's exact colours; docs/VIEWER.md
// "Animations" says why WebP and not APNG or GIF). Deterministic: equal frames and options
// give equal bytes.
#include <cstdint>
#include <memory>
#include <vector>

#include "render/image.h"

namespace dg::render {

struct AnimationOptions {
  int frame_ms = 100;  // how long each frame shows, milliseconds (1..60000)
  int loops = 0;       // 0: forever
  int effort = 25;     // lossless effort 0..100 (libwebp's quality): more is smaller and slower
};

// An animated lossless WebP built a frame at a time (alpha dropped: opaque), so that a long
// animation never holds all its frames. Throws dg::Error("animation", problem) for bad options,
// a frame of another size than the first, no frames at finish, or an encoder failure.
class WebpAnimation {
public:
  explicit WebpAnimation(const AnimationOptions& options = {});
  ~WebpAnimation();
  WebpAnimation(const WebpAnimation&) = delete;
  WebpAnimation& operator=(const WebpAnimation&) = delete;
  void add(const Image& frame);
  int frames() const { return frames_; }
  // The file's bytes; no frame can be added after.
  std::vector<std::uint8_t> finish();

private:
  AnimationOptions options_;
  struct Encoder;
  Encoder* enc_ = nullptr;
  int width_ = 0, height_ = 0, frames_ = 0;
};

}  // namespace dg::render
