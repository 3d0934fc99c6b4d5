#include "render/text_layout.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "render/ids.h"
#include "render/renderer.h"

namespace dg::render {

bool solidId(std::uint32_t id) {
  switch (idKind(id)) {
    case IdKind::Face: case IdKind::Vertex: case IdKind::DualPoint: case IdKind::Overlap:
    case IdKind::GraspPoint: case IdKind::Gripper: return true;
    default: return false;
  }
}

bool anchorSeen(std::uint32_t id, std::uint32_t anchor) {
  return id == anchor ||
         (idKind(anchor) == IdKind::Face && id == makeId(IdKind::Overlap, idIndex(anchor)));
}

PanelMetrics panelMetrics(const Font& font, float px) {
  PanelMetrics m;
  m.pad = 0.3f * px + 4;
  m.line = font.lineHeight(px) + std::round(0.2f * px);
  m.title_px = std::round(1.2f * px);
  m.title_line = font.lineHeight(m.title_px) + std::round(0.3f * px);
  return m;
}

std::vector<std::string> wrapText(const std::string& text, float max_width, float px, const Font& font) {
  std::vector<std::string> out;
  if (font.width(text, px) <= max_width || max_width <= 0) return {text};
  std::string line;
  auto flush = [&] {
    if (!line.empty()) out.push_back(line);
    line.clear();
  };
  size_t i = 0;
  while (i < text.size()) {
    size_t j = text.find(' ', i);
    if (j == std::string::npos) j = text.size();
    std::string word = text.substr(i, j - i);
    const std::string joined = line.empty() ? word : line + " " + word;
    if (font.width(joined, px) <= max_width) {
      line = joined;
    } else {
      flush();
      // A word wider than the line: split it where it overflows (whole UTF-8 sequences).
      while (font.width(word, px) > max_width && word.size() > 1) {
        size_t k = word.size();
        while (k > 1 && font.width(word.substr(0, k), px) > max_width) {
          --k;
          while (k > 1 && (static_cast<unsigned char>(word[k]) & 0xC0) == 0x80) --k;
        }
        out.push_back(word.substr(0, k));
        word = word.substr(k);
      }
      line = word;
    }
    i = j + 1;
  }
  flush();
  return out;
}

namespace {

bool labelSeen(const Label& l, const IdImage& ids, const Vec2& px) {
  for (int dy = -2; dy <= 2; dy += 2)
    for (int dx = -2; dx <= 2; dx += 2) {
      const std::uint32_t id = ids.at(int(px.x()) + dx, int(px.y()) + dy);
      if (anchorSeen(id, l.anchor)) return true;
      for (std::uint32_t a : l.also_anchors)
        if (anchorSeen(id, a)) return true;
    }
  return false;
}

struct Panel {
  std::vector<OverlayLayout::Line> lines;  // relative to the panel's top-left corner
  float width = 0, height = 0;
};

// The panel's lines at the top-left corner (0, 0); `extra` is one more note ("+N more").
Panel buildPanel(const Scene& s, const Font& font, const OverlayLayoutOptions& o, float max_text,
                 const std::string& extra, float& swatch) {
  Panel p;
  const PanelMetrics m = panelMetrics(font, o.text_px);
  const float px = o.text_px;
  swatch = m.line - std::round(0.2f * px) - 2;
  float y = m.pad;
  auto add = [&](TextRole role, int entry, const std::string& text, float x, float size) {
    OverlayLayout::Line l;
    l.role = role, l.entry = entry, l.text = text, l.x = x, l.y = y, l.px = size;
    const float w = font.width(text, size);
    l.box = {x, y, x + w, y + font.lineHeight(size)};
    p.width = std::max(p.width, x + w + m.pad);
    p.lines.push_back(l);
  };
  if (!s.title.empty()) {
    for (const auto& t : wrapText(s.title, max_text, m.title_px, font)) {
      add(TextRole::Title, -1, t, m.pad, m.title_px);
      y += m.title_line;
    }
  }
  const float indent = swatch + std::round(0.4f * px);
  for (size_t e = 0; e < s.legend.size(); ++e) {
    for (const auto& t : wrapText(s.legend[e].text, max_text - indent, px, font)) {
      add(TextRole::Legend, int(e), t, m.pad + indent, px);
      y += m.line;
    }
  }
  std::vector<std::string> notes = s.notes;
  if (!extra.empty()) notes.push_back(extra);
  for (const auto& n : notes)
    for (const auto& t : wrapText(n, max_text, px, font)) {
      add(TextRole::Note, -1, t, m.pad, px);
      y += m.line;
    }
  p.height = p.lines.empty() ? 0 : y + m.pad - (m.line - font.lineHeight(px));
  return p;
}

// Solid geometry under box b (view pixels): ID pixels (every second one), or projected points.
int coveredBy(const TextBox& b, const Scene& s, const ViewTransform& t, const IdImage* ids) {
  int n = 0;
  if (ids) {
    for (int y = int(b.y0); y < int(std::ceil(b.y1)); y += 2)
      for (int x = int(b.x0); x < int(std::ceil(b.x1)); x += 2)
        n += solidId(ids->at(x + t.viewport.x, y + t.viewport.y));
    return n;
  }
  for (const auto* list : {&s.points, &s.xray_points})
    for (const PointInstance& p : *list) {
      if (!solidId(p.id)) continue;
      Vec2 q;
      if (!t.project(Vec3(p.center[0], p.center[1], p.center[2]), q)) continue;
      q -= Vec2(t.viewport.x, t.viewport.y);
      n += q.x() + p.radius > b.x0 && q.x() - p.radius < b.x1 && q.y() + p.radius > b.y0 &&
           q.y() - p.radius < b.y1;
    }
  return n;
}

// Margin mode's line width: a third of the view's whole area.
float stripTextWidth(const Font& font, const OverlayLayoutOptions& o, float area_width) {
  return std::max(4 * o.text_px, area_width / 3 - 2 * o.margin - 2 * panelMetrics(font, o.text_px).pad);
}

}  // namespace

float legendStrip(const Scene& s, const Font& font, const OverlayLayoutOptions& o, float area_width) {
  if (o.legend != LegendMode::Margin) return 0;
  float swatch = 0;
  const Panel p = buildPanel(s, font, o, stripTextWidth(font, o, area_width), "", swatch);
  if (p.lines.empty()) return 0;
  return std::min(std::ceil(p.width) + 2 * o.margin, std::floor(0.4f * area_width));
}

OverlayLayout layoutOverlay(const Scene& s, const ViewTransform& t, const IdImage* ids,
                            const Font& font, const OverlayLayoutOptions& o) {
  OverlayLayout out;
  const float W = float(t.viewport.width), H = float(t.viewport.height), px = o.text_px;
  const float lh = font.lineHeight(px);
  out.halo = std::max(1.0f, std::round(px * 0.06f));

  // Visible labels, in priority order.
  struct Candidate {
    int label;
    Vec2 anchor;
  };
  std::vector<Candidate> visible;
  for (size_t i = 0; i < s.labels.size(); ++i) {
    const Label& l = s.labels[i];
    Vec2 q;
    if (!t.project(l.position, q)) continue;
    if (l.anchor && ids && !labelSeen(l, *ids, q)) continue;
    visible.push_back({int(i), q - Vec2(t.viewport.x, t.viewport.y)});
  }
  std::stable_sort(visible.begin(), visible.end(), [&](const Candidate& a, const Candidate& b) {
    return s.labels[size_t(a.label)].priority > s.labels[size_t(b.label)].priority;
  });

  const bool geometry = !s.opaque.empty() || !s.lines.empty() || !s.points.empty() || !s.translucent.empty();
  // A panel over geometry keeps to half the view; a caption strip may use all of it.
  const PanelMetrics pm = panelMetrics(font, px);
  const bool in_strip = o.legend == LegendMode::Margin && o.strip > 0;
  // In the strip, lines wrap at what the strip holds (legendStrip sized it for the same lines).
  const float max_text = in_strip ? std::max(4 * px, o.strip - 2 * o.margin - 2 * pm.pad)
                                  : std::max(4 * px, (geometry ? 0.5f : 1.0f) * (W - 2 * o.margin) - 2 * pm.pad);

  auto placePanel = [&](const std::string& extra) {
    out.lines.clear();
    out.has_panel = false;
    if (o.legend == LegendMode::None) return;
    Panel p = buildPanel(s, font, o, max_text, extra, out.swatch);
    if (p.lines.empty()) return;
    out.has_panel = true;
    if (in_strip) {
      // Beside the geometry: the strip right of the view, top aligned; nothing of the view is
      // under it, so it covers nothing (corner 1: the right side).
      const float w = std::min(p.width, o.strip - 2 * o.margin), h = std::min(p.height, H - 2 * o.margin);
      const float x = W + o.margin, y = o.margin;
      out.corner = 1;
      out.covered = 0;
      out.panel = {x, y, x + w, y + h};
      for (auto& l : p.lines) {
        l.x += x, l.y += y;
        l.box = {l.box.x0 + x, l.box.y0 + y, l.box.x1 + x, l.box.y1 + y};
        out.lines.push_back(l);
      }
      return;
    }
    const float w = std::min(p.width, W - 2 * o.margin), h = std::min(p.height, H - 2 * o.margin);
    int best = 0, best_n = -1;
    for (int c = 0; c < 4; ++c) {
      const float x = c & 1 ? W - o.margin - w : o.margin, y = c & 2 ? H - o.margin - h : o.margin;
      const TextBox b{x, y, x + w, y + h};
      const int n = geometry ? coveredBy(b, s, t, ids) : 0;
      if (best_n < 0 || n < best_n) best = c, best_n = n;
      if (n == 0) break;
    }
    out.corner = best;
    out.covered = best_n;
    const float x = best & 1 ? W - o.margin - w : o.margin, y = best & 2 ? H - o.margin - h : o.margin;
    out.panel = {x, y, x + w, y + h};
    for (auto& l : p.lines) {
      l.x += x, l.y += y;
      l.box = {l.box.x0 + x, l.box.y0 + y, l.box.x1 + x, l.box.y1 + y};
      out.lines.push_back(l);
    }
  };

  auto placeLabels = [&] {
    out.labels.clear();
    out.hidden = 0;
    std::vector<TextBox> taken;
    if (out.has_panel && !in_strip) taken.push_back(out.panel);
    const float m = o.margin, d = out.halo;
    for (const Candidate& c : visible) {
      const Label& l = s.labels[size_t(c.label)];
      const float w = font.width(l.text, px);
      float bx = float(c.anchor.x()) + l.offset_x, by = float(c.anchor.y()) + l.offset_y - 0.5f * lh;
      if (l.offset_x == 0) bx -= 0.5f * w;
      // The preferred spot, then rings of spots around it, each kept inside the view.
      bool placed = false;
      for (int ring = 0; ring <= 4 && !placed; ++ring) {
        static const int dirs[8][2] = {{0, -1}, {0, 1}, {1, 0}, {-1, 0}, {1, -1}, {-1, -1}, {1, 1}, {-1, 1}};
        for (int k = 0; k < (ring ? 8 : 1) && !placed; ++k) {
          float x = bx + (ring ? dirs[k][0] * ring * (0.5f * w + 0.4f * lh) : 0);
          float y = by + (ring ? dirs[k][1] * ring * 1.05f * lh : 0);
          x = std::clamp(x, m + d, std::max(m + d, W - m - d - w));
          y = std::clamp(y, m + d, std::max(m + d, H - m - d - lh));
          const TextBox b{x - d, y - d, x + w + d, y + lh + d};
          if (!b.inside(W, H)) continue;
          if (std::any_of(taken.begin(), taken.end(), [&](const TextBox& o2) { return b.overlaps(o2); }))
            continue;
          taken.push_back(b);
          OverlayLayout::PlacedLabel pl;
          pl.label = c.label, pl.x = x, pl.y = y, pl.box = b, pl.anchor = c.anchor;
          const float moved = std::hypot(x - std::clamp(bx, m + d, W), y - by);
          pl.leader = ring > 0 && moved > 0.6f * lh;
          out.labels.push_back(pl);
          placed = true;
        }
      }
      if (!placed) ++out.hidden;
    }
  };

  placePanel("");
  placeLabels();
  if (out.hidden > 0 && o.legend != LegendMode::None) {
    // One more note line; the larger panel may push out a label or two more.
    for (int pass = 0; pass < 2; ++pass) {
      const int n = out.hidden;
      placePanel("+" + std::to_string(n) + " more label" + (n == 1 ? "" : "s") + " (no room)");
      placeLabels();
      if (out.hidden == n) break;
    }
  }
  return out;
}

}  // namespace dg::render
