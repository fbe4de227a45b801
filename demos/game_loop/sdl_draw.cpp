#include "sdl_draw.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bitmap_font.h"

namespace navcore::demo {
namespace {

Uint8 channel(float v) { return static_cast<Uint8>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

SDL_Color to_sdl(Color c) { return {channel(c.r), channel(c.g), channel(c.b), channel(c.a)}; }

// Segments per full circle so that the chords stay within a quarter pixel.
int circle_segments(double radius_px) {
  if (radius_px <= 1.0) return 8;
  const double step = 2.0 * std::acos(std::max(-1.0, 1.0 - 0.25 / radius_px));
  return std::clamp(static_cast<int>(std::ceil(2.0 * std::numbers::pi / step)), 8, 256);
}

}  // namespace

SdlDraw::SdlDraw(SDL_Renderer* renderer, int width, int height)
    : renderer_(renderer), width_(width), height_(height) {
  SDL_SetRenderDrawBlendMode(renderer_, SDL_BLENDMODE_BLEND);
}

void SdlDraw::set_color(Color c) {
  const SDL_Color s = to_sdl(c);
  SDL_SetRenderDrawColor(renderer_, s.r, s.g, s.b, s.a);
}

void SdlDraw::clear(Color color) {
  set_color(color);
  SDL_SetRenderDrawBlendMode(renderer_, SDL_BLENDMODE_NONE);
  SDL_RenderClear(renderer_);
  SDL_SetRenderDrawBlendMode(renderer_, SDL_BLENDMODE_BLEND);
}

void SdlDraw::pixel_segment(Vec2 a, Vec2 b, Color color, double width_px) {
  if (width_px <= 1.5) {
    set_color(color);
    SDL_RenderDrawLineF(renderer_, static_cast<float>(a.x), static_cast<float>(a.y), static_cast<float>(b.x),
                        static_cast<float>(b.y));
    return;
  }
  const Vec2 d = b - a;
  const double len = length(d);
  if (len == 0) {
    fill_pixel_disc(a, 0.5 * width_px, color);
    return;
  }
  // A quad of the line's width, as two triangles.
  const Vec2 n = (0.5 * width_px / len) * Vec2{-d.y, d.x};
  const SDL_Color c = to_sdl(color);
  const Vec2 corners[4] = {a + n, b + n, b - n, a - n};
  SDL_Vertex v[4];
  for (int i = 0; i < 4; ++i) {
    v[i].position = {static_cast<float>(corners[i].x), static_cast<float>(corners[i].y)};
    v[i].color = c;
    v[i].tex_coord = {0.0f, 0.0f};
  }
  const int indices[6] = {0, 1, 2, 0, 2, 3};
  SDL_RenderGeometry(renderer_, nullptr, v, 4, indices, 6);
}

void SdlDraw::segment(Vec2 a, Vec2 b, Color color, double width_px) {
  pixel_segment(view_.to_pixels(a), view_.to_pixels(b), color, width_px);
}

void SdlDraw::polygon(std::span<const Vec2> ring, Color color, double width_px) {
  for (std::size_t i = 0; i < ring.size(); ++i)
    segment(ring[i], ring[(i + 1) % ring.size()], color, width_px);
}

void SdlDraw::fill_pixel_rings(std::span<const std::vector<Vec2>> rings, Color fill) {
  double top = height_, bottom = 0;
  for (const auto& ring : rings) {
    for (const Vec2 p : ring) {
      top = std::min(top, p.y);
      bottom = std::max(bottom, p.y);
    }
  }
  const int y0 = std::max(0, static_cast<int>(std::floor(top)));
  const int y1 = std::min(height_ - 1, static_cast<int>(std::ceil(bottom)));
  spans_.clear();
  // Even-odd scan conversion at pixel centres: a pixel row's spans lie
  // between consecutive pairs of edge crossings.
  for (int y = y0; y <= y1; ++y) {
    const double yc = y + 0.5;
    crossings_.clear();
    for (const auto& ring : rings) {
      for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
        const Vec2 p = ring[i], q = ring[j];
        if ((p.y > yc) != (q.y > yc)) {
          crossings_.push_back(static_cast<float>(p.x + (q.x - p.x) * (yc - p.y) / (q.y - p.y)));
        }
      }
    }
    std::sort(crossings_.begin(), crossings_.end());
    for (std::size_t k = 0; k + 1 < crossings_.size(); k += 2) {
      const float xa = std::max(0.0f, std::round(crossings_[k]));
      const float xb = std::min(static_cast<float>(width_), std::round(crossings_[k + 1]));
      if (xb > xa) spans_.push_back({xa, static_cast<float>(y), xb - xa, 1.0f});
    }
  }
  if (spans_.empty()) return;
  set_color(fill);
  SDL_RenderFillRectsF(renderer_, spans_.data(), static_cast<int>(spans_.size()));
}

void SdlDraw::solid_polygon(std::span<const Ring> rings, Color fill) {
  px_.resize(rings.size());
  for (std::size_t r = 0; r < rings.size(); ++r) {
    px_[r].clear();
    for (const Vec2 p : rings[r]) px_[r].push_back(view_.to_pixels(p));
  }
  fill_pixel_rings(std::span<const std::vector<Vec2>>(px_.data(), rings.size()), fill);
}

void SdlDraw::fill_pixel_disc(Vec2 c, double r, Color fill) {
  const int n = circle_segments(r);
  px_.resize(1);
  px_[0].clear();
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    px_[0].push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  fill_pixel_rings(std::span<const std::vector<Vec2>>(px_.data(), 1), fill);
}

void SdlDraw::point(Vec2 p, double size_px, Color color) {
  fill_pixel_disc(view_.to_pixels(p), std::max(0.75, 0.5 * size_px), color);
}

void SdlDraw::circle(Vec2 center, double radius, Color color, double width_px) {
  const Vec2 c = view_.to_pixels(center);
  const double r = view_.pixels(radius);
  const int n = circle_segments(r);
  Vec2 prev{c.x + r, c.y};
  for (int i = 1; i <= n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const Vec2 next{c.x + r * std::cos(a), c.y + r * std::sin(a)};
    pixel_segment(prev, next, color, width_px);
    prev = next;
  }
}

void SdlDraw::solid_circle(Vec2 center, double radius, Color fill) {
  fill_pixel_disc(view_.to_pixels(center), view_.pixels(radius), fill);
}

void SdlDraw::pixel_text(int x, int y, std::string_view text, int scale, Color color) {
  // (x, y) is the top-left corner of the first glyph.
  spans_.clear();
  for (std::size_t i = 0; i < text.size(); ++i) {
    const Glyph& g = glyph_for(text[i]);
    const int gx = x + static_cast<int>(i) * kGlyphAdvance * scale;
    for (int row = 0; row < kGlyphHeight; ++row) {
      for (int col = 0; col < kGlyphWidth; ++col) {
        if ((g[static_cast<std::size_t>(row)] >> (kGlyphWidth - 1 - col)) & 1) {
          spans_.push_back({static_cast<float>(gx + col * scale), static_cast<float>(y + row * scale),
                            static_cast<float>(scale), static_cast<float>(scale)});
        }
      }
    }
  }
  if (spans_.empty()) return;
  set_color(color);
  SDL_RenderFillRectsF(renderer_, spans_.data(), static_cast<int>(spans_.size()));
}

void SdlDraw::text(Vec2 p, std::string_view utf8, double size_px, Color color) {
  const int scale = std::max(1, static_cast<int>(std::lround(size_px / kGlyphHeight)));
  const Vec2 px = view_.to_pixels(p);
  pixel_text(static_cast<int>(std::lround(px.x)), static_cast<int>(std::lround(px.y)) - kGlyphHeight * scale,
             utf8, scale, color);
}

void SdlDraw::pixel_rect(double x0, double y0, double x1, double y1, Color color, bool filled) {
  const SDL_FRect r{static_cast<float>(std::min(x0, x1)), static_cast<float>(std::min(y0, y1)),
                    static_cast<float>(std::abs(x1 - x0)), static_cast<float>(std::abs(y1 - y0))};
  set_color(color);
  if (filled) {
    SDL_RenderFillRectF(renderer_, &r);
  } else {
    SDL_RenderDrawRectF(renderer_, &r);
  }
}

}  // namespace navcore::demo
