// navcore/draw_cairo.h: a DebugDraw that paints into a cairo image surface
// and writes PNG files (target navcore::draw_cairo, Debian libcairo2-dev).
//
// Antialiased, ARGB32. Like the core it never prints and never throws: the
// fallible calls return a Status naming the file or the cairo error.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "navcore/debug_draw.h"
#include "navcore/status.h"

namespace navcore {

class CairoDraw final : public DebugDraw {
 public:
  /// An image of width x height pixels [Limit: 1..32767], filled with `background`.
  CairoDraw(int width, int height, Color background);
  ~CairoDraw() override;
  CairoDraw(const CairoDraw&) = delete;
  CairoDraw& operator=(const CairoDraw&) = delete;

  /// ok, or the reason the surface could not be made (bad size, out of memory).
  Status status() const;
  int width() const;
  int height() const;

  void polygon(std::span<const Vec2> ring, Color color, double width_px) override;
  void solid_polygon(std::span<const Ring> rings, Color fill) override;
  void segment(Vec2 a, Vec2 b, Color color, double width_px) override;
  void point(Vec2 p, double size_px, Color color) override;
  void circle(Vec2 center, double radius, Color color, double width_px) override;
  void solid_circle(Vec2 center, double radius, Color fill) override;
  void text(Vec2 p, std::string_view utf8, double size_px, Color color) override;
  void set_clip(const Viewport* pixels) override;

  /// Fills the whole image (e.g. to start the next animation frame).
  void clear(Color background);
  /// The colour of one pixel (straight alpha), for tests; transparent black outside the image.
  Color pixel(int x, int y) const;
  /// The whole image, row by row from the top, 4 bytes per pixel: R, G, B, A
  /// (straight alpha). Empty when the surface failed.
  std::vector<unsigned char> rgba() const;
  /// Encodes the image as PNG into `out`.
  Status encode_png(std::vector<unsigned char>* out) const;
  /// Writes the image as a PNG file; the message names the path on failure.
  Status write_png(const std::string& path) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace navcore
