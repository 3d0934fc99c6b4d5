#include "render/animation.h"

#include <webp/encode.h>
#include <webp/mux.h>

#include <memory>
#include <string>

#include "core/error.h"

namespace dg::render {

struct WebpAnimation::Encoder {
  WebPAnimEncoder* enc = nullptr;
  WebPConfig config;
  ~Encoder() {
    if (enc) WebPAnimEncoderDelete(enc);
  }
  [[noreturn]] void fail(const char* what) const {
    throw Error("animation", std::string(what) + ": " + (enc ? WebPAnimEncoderGetError(enc) : "no encoder"));
  }
};

WebpAnimation::WebpAnimation(const AnimationOptions& o) : options_(o) {
  if (o.frame_ms < 1 || o.frame_ms > 60000) throw Error("animation", "frame duration must be 1..60000 ms");
  if (o.effort < 0 || o.effort > 100) throw Error("animation", "effort must be 0..100");
  if (o.loops < 0 || o.loops > 65535) throw Error("animation", "loop count must be 0..65535");
}

WebpAnimation::~WebpAnimation() { delete enc_; }

void WebpAnimation::add(const Image& f) {
  if (f.width <= 0 || f.height <= 0 || f.rgba.size() != size_t(f.width) * f.height * 4)
    throw Error("animation", "frame has no pixels");
  if (!enc_) {
    if (f.width > WEBP_MAX_DIMENSION || f.height > WEBP_MAX_DIMENSION)
      throw Error("animation", "frame size " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                                   " is larger than a WebP can be");
    width_ = f.width, height_ = f.height;
    auto e = std::make_unique<Encoder>();
    WebPAnimEncoderOptions eo;
    if (!WebPAnimEncoderOptionsInit(&eo) || !WebPConfigInit(&e->config))
      throw Error("animation", "libwebp version mismatch");
    eo.anim_params.loop_count = options_.loops;
    eo.anim_params.bgcolor = 0xffffffffu;
    eo.allow_mixed = 0;  // lossless only: no frame may lose colour
    eo.minimize_size = 0;
    e->enc = WebPAnimEncoderNew(width_, height_, &eo);
    if (!e->enc) throw Error("animation", "out of memory");
    e->config.lossless = 1;
    e->config.exact = 1;  // keep the RGB of every pixel as rendered
    e->config.quality = float(options_.effort);
    e->config.method = 0;  // fastest: flat-shaded renders compress well at any method
    e->config.thread_level = 0;
    if (!WebPValidateConfig(&e->config)) throw Error("animation", "bad encoder settings");
    enc_ = e.release();
  } else if (f.width != width_ || f.height != height_) {
    throw Error("animation", "frame " + std::to_string(frames_ + 1) + " is " + std::to_string(f.width) + "x" +
                                 std::to_string(f.height) + ", the first " + std::to_string(width_) + "x" +
                                 std::to_string(height_));
  }
  std::vector<std::uint8_t> rgb(size_t(width_) * height_ * 3);
  for (size_t i = 0, n = size_t(width_) * height_; i < n; ++i)
    for (int c = 0; c < 3; ++c) rgb[i * 3 + c] = f.rgba[i * 4 + c];
  WebPPicture pic;
  if (!WebPPictureInit(&pic)) throw Error("animation", "libwebp version mismatch");
  pic.use_argb = 1;
  pic.width = width_;
  pic.height = height_;
  const std::unique_ptr<WebPPicture, void (*)(WebPPicture*)> held(&pic, WebPPictureFree);
  if (!WebPPictureImportRGB(&pic, rgb.data(), width_ * 3)) throw Error("animation", "out of memory");
  if (!WebPAnimEncoderAdd(enc_->enc, &pic, frames_ * options_.frame_ms, &enc_->config)) enc_->fail("encoding failed");
  ++frames_;
}

std::vector<std::uint8_t> WebpAnimation::finish() {
  if (!enc_ || frames_ == 0) throw Error("animation", "no frames");
  if (!WebPAnimEncoderAdd(enc_->enc, nullptr, frames_ * options_.frame_ms, nullptr)) enc_->fail("encoding failed");
  WebPData data;
  WebPDataInit(&data);
  if (!WebPAnimEncoderAssemble(enc_->enc, &data)) enc_->fail("assembling failed");
  std::vector<std::uint8_t> out(data.bytes, data.bytes + data.size);
  WebPDataClear(&data);
  delete enc_;
  enc_ = nullptr;
  return out;
}

}  // namespace dg::render
