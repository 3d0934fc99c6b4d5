#pragma once
// The text face of every label, legend and caption: a TrueType font rasterized by stb_truetype
// (compiled into Debian's libstb) at the exact pixel size asked for, so text scales with the
// image. When the font file is missing, stb_easy_font's bitmap font stands in (integer scales
// only) and note() says so. Pixels: x right, y down, a line's top at y.
#include <cstdint>
#include <string>
#include <vector>

namespace dg::render {

// DejaVu Sans from Debian's fonts-dejavu-core (scripts/install-deps.sh installs it).
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

// One glyph's rectangle on screen (pixels) and in the atlas (texture coordinates 0..1). For the
// bitmap font s0 < 0: a solid rectangle.
struct GlyphQuad {
  float x0, y0, x1, y1;
  float s0, t0, s1, t1;
};

// Glyphs of one pixel size baked into a one-channel coverage bitmap (codepoints 32..255; others
// are drawn as '?').
struct FontAtlas {
  int pixel_size = 0;
  int width = 0, height = 0;
  std::vector<std::uint8_t> coverage;  // width × height, row 0 on top
  struct Glyph {
    std::uint16_t x0, y0, x1, y1;
    float xoff, yoff, advance;
  };
  std::vector<Glyph> glyphs;  // index codepoint − 32
};

class Font {
public:
  // Reads the TrueType file at `path`; an unreadable or invalid file selects the bitmap font.
  explicit Font(const std::string& path = kDefaultFontPath);

  bool trueType() const { return !data_.empty(); }
  // Empty with the TrueType font; otherwise one line saying which file was missing.
  const std::string& note() const { return note_; }

  // Advance width of `text` (UTF-8; one line) at pixel size `px`, and the height of one line
  // (ascent − descent + line gap), both in pixels.
  float width(const std::string& text, float px) const;
  float lineHeight(float px) const;

  // The atlas for pixel size round(px) (TrueType only; empty coverage for the bitmap font).
  FontAtlas bake(float px) const;

  // Quads of `text` with its line's top-left corner at (x, y), appended to `out`. `atlas` must be
  // bake(px) (ignored for the bitmap font).
  void layout(const std::string& text, float x, float y, float px, const FontAtlas& atlas,
              std::vector<GlyphQuad>& out) const;

  // The process's default font, read once (immutable afterwards).
  static const Font& standard();

private:
  std::vector<unsigned char> data_;
  std::vector<unsigned char> info_;  // stbtt_fontinfo, opaque here
  std::string note_;
  float ascent_ = 0, descent_ = 0, gap_ = 0;  // font units
  float bitmapScale(float px) const;
  float advance(std::uint32_t codepoint, float px) const;
};

// The codepoints of UTF-8 text (malformed bytes decode as '?').
std::vector<std::uint32_t> decodeUtf8(const std::string& text);

}  // namespace dg::render
