// sdl_draw.h: an SDL2 backend of navcore's DebugDraw interface.
//
// Draws with an SDL_Renderer (any: the game loop uses a software renderer on
// an SDL_Surface, so that a headless run and a screenshot draw the same
// pixels as the window). Lines wider than a pixel are quads
// (SDL_RenderGeometry); filled polygons are scan-converted here, even-odd, in
// horizontal spans, because SDL2 has no polygon fill; text uses the built-in
// 5x7 bitmap font.
#pragma once

#include <SDL.h>

#include <span>
#include <string_view>
#include <vector>

#include "navcore/debug_draw.h"

namespace navcore::demo {

class SdlDraw final : public DebugDraw {
 public:
  /// Draws on `renderer` (not owned), whose output is `width` x `height` pixels.
  SdlDraw(SDL_Renderer* renderer, int width, int height);

  void polygon(std::span<const Vec2> ring, Color color, double width_px) override;
  void solid_polygon(std::span<const Ring> rings, Color fill) override;
  void segment(Vec2 a, Vec2 b, Color color, double width_px) override;
  void point(Vec2 p, double size_px, Color color) override;
  void circle(Vec2 center, double radius, Color color, double width_px) override;
  void solid_circle(Vec2 center, double radius, Color fill) override;
  void text(Vec2 p, std::string_view utf8, double size_px, Color color) override;

  /// Screen-space helpers for overlays (pixel coordinates, y down).
  void clear(Color color);
  void pixel_text(int x, int y, std::string_view text, int scale, Color color);
  void pixel_rect(double x0, double y0, double x1, double y1, Color color, bool filled);

 private:
  void set_color(Color c);
  void pixel_segment(Vec2 a, Vec2 b, Color color, double width_px);
  void fill_pixel_rings(std::span<const std::vector<Vec2>> rings, Color fill);
  void fill_pixel_disc(Vec2 c, double r, Color fill);

  SDL_Renderer* renderer_;
  int width_;
  int height_;
  std::vector<SDL_FRect> spans_;       // scratch: spans of one fill
  std::vector<float> crossings_;       // scratch: crossings of one scanline
  std::vector<std::vector<Vec2>> px_;  // scratch: rings in pixels
};

}  // namespace navcore::demo
