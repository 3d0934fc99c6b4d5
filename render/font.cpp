#include "render/font.h"

#include <stb_easy_font.h>
#include <stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>

namespace dg::render {

namespace {
constexpr std::uint32_t kFirst = 32, kLast = 255;
std::uint32_t baked(std::uint32_t c) { return c >= kFirst && c <= kLast ? c : '?'; }
const stbtt_fontinfo* fontInfo(const std::vector<unsigned char>& info) {
  return reinterpret_cast<const stbtt_fontinfo*>(info.data());
}
}  // namespace

std::vector<std::uint32_t> decodeUtf8(const std::string& s) {
  std::vector<std::uint32_t> out;
  for (size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    int n = b < 0x80 ? 0 : (b >> 5) == 6 ? 1 : (b >> 4) == 14 ? 2 : (b >> 3) == 30 ? 3 : -1;
    if (n < 0 || i + size_t(n) >= s.size() + (n == 0 ? 1 : 0)) {
      out.push_back('?');
      ++i;
      continue;
    }
    std::uint32_t c = n == 0 ? b : b & (0x3f >> n);
    bool ok = true;
    for (int k = 1; k <= n; ++k) {
      const auto t = static_cast<unsigned char>(s[i + size_t(k)]);
      ok &= (t >> 6) == 2;
      c = (c << 6) | (t & 0x3f);
    }
    out.push_back(ok ? c : '?');
    i += ok ? size_t(n) + 1 : 1;
  }
  return out;
}

Font::Font(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  info_.resize(sizeof(stbtt_fontinfo));
  auto* info = reinterpret_cast<stbtt_fontinfo*>(info_.data());
  if (!bytes.empty() && stbtt_InitFont(info, bytes.data(), stbtt_GetFontOffsetForIndex(bytes.data(), 0))) {
    data_ = std::move(bytes);
    info->data = data_.data();  // the moved buffer keeps its address; re-point to be explicit
    int a = 0, d = 0, g = 0;
    stbtt_GetFontVMetrics(info, &a, &d, &g);
    ascent_ = float(a), descent_ = float(d), gap_ = float(g);
  } else {
    info_.clear();
    note_ = "font " + path + " not found or unreadable (install fonts-dejavu-core): using the bitmap font";
  }
}

const Font& Font::standard() {
  static const Font font;
  return font;
}

// stb_easy_font glyphs are 8 units tall with their line; whole-pixel scales keep them crisp.
float Font::bitmapScale(float px) const { return std::max(1.0f, std::round(px / 10.0f)); }

float Font::advance(std::uint32_t c, float px) const {
  const stbtt_fontinfo* info = fontInfo(info_);
  int adv = 0, lsb = 0;
  stbtt_GetCodepointHMetrics(info, int(baked(c)), &adv, &lsb);
  return float(adv) * stbtt_ScaleForPixelHeight(info, px);
}

float Font::width(const std::string& text, float px) const {
  if (!trueType()) {
    std::string copy = text;
    return float(stb_easy_font_width(copy.data())) * bitmapScale(px);
  }
  const float p = std::round(px);
  float w = 0;
  for (std::uint32_t c : decodeUtf8(text)) w += advance(c, p);
  return std::ceil(w);
}

float Font::lineHeight(float px) const {
  if (!trueType()) return 8 * bitmapScale(px);
  const float p = std::round(px);
  const float s = stbtt_ScaleForPixelHeight(fontInfo(info_), p);
  return std::ceil((ascent_ - descent_ + gap_) * s);
}

FontAtlas Font::bake(float px) const {
  FontAtlas a;
  a.pixel_size = int(std::max(1.0f, std::round(px)));
  if (!trueType()) return a;
  const int n = int(kLast - kFirst + 1);
  std::vector<stbtt_bakedchar> chars(static_cast<size_t>(n));
  for (int side = 256;; side *= 2) {
    a.width = a.height = side;
    a.coverage.assign(size_t(side) * side, 0);
    const int rows = stbtt_BakeFontBitmap(data_.data(), 0, float(a.pixel_size), a.coverage.data(),
                                          side, side, int(kFirst), n, chars.data());
    if (rows > 0) {
      a.height = rows;  // the rows used; the rest stays unallocated
      a.coverage.resize(size_t(side) * size_t(rows));
      break;
    }
    if (side >= 8192) break;  // cannot happen below ~600 px; glyphs that did not fit stay blank
  }
  a.glyphs.reserve(size_t(n));
  for (const auto& c : chars) a.glyphs.push_back({c.x0, c.y0, c.x1, c.y1, c.xoff, c.yoff, c.xadvance});
  return a;
}

void Font::layout(const std::string& text, float x, float y, float px, const FontAtlas& atlas,
                  std::vector<GlyphQuad>& out) const {
  if (!trueType()) {
    const float s = bitmapScale(px);
    struct V {
      float x, y, z;
      unsigned char c[4];
    };
    std::vector<V> buf(text.size() * 70 + 64);
    std::string copy = text;
    unsigned char white[4] = {255, 255, 255, 255};
    const int quads = stb_easy_font_print(0, 0, copy.data(), white, buf.data(), int(buf.size() * sizeof(V)));
    for (int q = 0; q < quads; ++q) {
      const V* v = &buf[size_t(q) * 4];
      out.push_back({x + v[0].x * s, y + v[0].y * s, x + v[2].x * s, y + v[2].y * s, -1, -1, -1, -1});
    }
    return;
  }
  const float scale = stbtt_ScaleForPixelHeight(fontInfo(info_), float(atlas.pixel_size));
  const float baseline = std::round(y + ascent_ * scale);
  float pen = std::round(x);
  const float iw = 1.0f / float(atlas.width), ih = 1.0f / float(atlas.height);
  for (std::uint32_t c : decodeUtf8(text)) {
    const FontAtlas::Glyph& g = atlas.glyphs[baked(c) - kFirst];
    const float gx = std::round(pen + g.xoff), gy = std::round(baseline + g.yoff);
    if (g.x1 > g.x0)
      out.push_back({gx, gy, gx + float(g.x1 - g.x0), gy + float(g.y1 - g.y0), g.x0 * iw, g.y0 * ih,
                     g.x1 * iw, g.y1 * ih});
    pen += g.advance;
  }
}

}  // namespace dg::render
