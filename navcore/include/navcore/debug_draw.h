// navcore/debug_draw.h: show what navcore computed, in any renderer.
//
// In the spirit of Box2D's b2Draw and Detour's duDebugDraw: the engine
// implements a handful of primitives (DebugDraw), navcore's draw_* functions
// call them for a world's obstacles, a roadmap's inflated obstacles, vertices
// and edges, paths, and a QueryService's pending searches. Primitives take
// WORLD coordinates; a backend maps them to its pixels, usually through the
// ViewTransform it holds (fit a bounding box into a viewport, y up).
//
// Two backends ship: SvgDraw here (no dependency; writes into a string, the
// caller decides where it goes) and navcore::CairoDraw (PNG through cairo,
// the optional target navcore::draw_cairo, navcore/draw_cairo.h).
//
// Thread safety: the draw_* functions only read their arguments (a Roadmap
// may be drawn while other threads query it); a DebugDraw is the caller's.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "navcore/types.h"

namespace navcore {

class NavWorld;
class Roadmap;
class QueryService;

/// A colour with straight (non-premultiplied) alpha, each channel in [0, 1].
struct Color {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 1.0f;
  /// The same colour with another alpha.
  Color with_alpha(float alpha) const { return {r, g, b, alpha}; }
  friend bool operator==(const Color&, const Color&) = default;
};

/// An axis-aligned box in world coordinates; empty when lo > hi.
struct Bounds {
  Vec2 lo{1.0, 1.0};
  Vec2 hi{-1.0, -1.0};
  bool empty() const { return lo.x > hi.x || lo.y > hi.y; }
  /// Grows the box to contain p.
  void add(Vec2 p);
  /// Grows the box by `margin` on every side.
  Bounds expanded(double margin) const;
};

/// A rectangle of the image, in pixels (x to the right, y down, as images are).
struct Viewport {
  double x = 0.0;
  double y = 0.0;
  double width = 0.0;
  double height = 0.0;
};

/// World -> pixel mapping: uniform scale, y up in the world is up in the image.
struct ViewTransform {
  double scale = 1.0;  ///< pixels per world unit [Limit: > 0]
  Vec2 world_origin;   ///< the world point drawn at `pixel_origin`
  Vec2 pixel_origin;   ///< pixel position of `world_origin` (y down)

  /// Fits `box` into `viewport` (centred, aspect ratio kept), leaving
  /// `margin_px` pixels on every side. An empty or degenerate box maps to
  /// scale 1 around its centre.
  static ViewTransform fit(const Bounds& box, const Viewport& viewport, double margin_px = 8.0);

  Vec2 to_pixels(Vec2 world) const {
    return {pixel_origin.x + (world.x - world_origin.x) * scale,
            pixel_origin.y - (world.y - world_origin.y) * scale};
  }
  Vec2 to_world(Vec2 pixels) const {
    return {world_origin.x + (pixels.x - pixel_origin.x) / scale,
            world_origin.y - (pixels.y - pixel_origin.y) / scale};
  }
  /// A world length in pixels.
  double pixels(double world_length) const { return world_length * scale; }
};

/// The primitives an engine implements. Coordinates are world units; line
/// widths and point sizes are pixels (a debug overlay keeps its thickness
/// when zoomed, as b2Draw's do).
class DebugDraw {
 public:
  virtual ~DebugDraw() = default;

  /// Outline of a closed ring (the closing vertex not repeated).
  virtual void polygon(std::span<const Vec2> ring, Color color, double width_px) = 0;
  /// Filled region bounded by one or more rings, even-odd rule (so a ring
  /// inside another is a hole); no outline.
  virtual void solid_polygon(std::span<const Ring> rings, Color fill) = 0;
  virtual void segment(Vec2 a, Vec2 b, Color color, double width_px) = 0;
  /// A dot of `size_px` pixels diameter.
  virtual void point(Vec2 p, double size_px, Color color) = 0;
  /// Circle outline of a world radius.
  virtual void circle(Vec2 center, double radius, Color color, double width_px) = 0;
  virtual void solid_circle(Vec2 center, double radius, Color fill) = 0;
  /// Optional: a label whose baseline starts at p, `size_px` high. The default draws nothing.
  virtual void text(Vec2 p, std::string_view utf8, double size_px, Color color);
  /// Optional: limit what follows to a rectangle of the image (nullptr: the
  /// whole image again), e.g. one panel of a side-by-side picture. The
  /// default ignores it.
  virtual void set_clip(const Viewport* pixels);

  /// The world -> pixel transform backends use; the caller may change it
  /// between draws (e.g. one per panel of a side-by-side picture).
  void set_view(const ViewTransform& view) { view_ = view; }
  const ViewTransform& view() const { return view_; }

 protected:
  ViewTransform view_;
};

/// Colours and sizes used by the draw_* functions. Every field has a default.
struct DrawStyle {
  Color background{1.0f, 1.0f, 1.0f, 1.0f};
  Color obstacle_fill{0.33f, 0.35f, 0.40f, 1.0f};
  Color obstacle_outline{0.15f, 0.16f, 0.20f, 1.0f};
  Color boundary{0.15f, 0.16f, 0.20f, 1.0f};
  Color inflated_fill{0.95f, 0.55f, 0.25f, 0.18f};
  Color inflated_outline{0.90f, 0.45f, 0.10f, 0.9f};
  Color roadmap_edge{0.20f, 0.45f, 0.85f, 0.35f};
  Color roadmap_node{0.10f, 0.30f, 0.75f, 1.0f};
  Color path{0.85f, 0.10f, 0.30f, 1.0f};
  Color pending_waiting{0.55f, 0.55f, 0.55f, 0.8f};
  Color pending_active{0.10f, 0.65f, 0.30f, 0.9f};
  double line_px = 1.0;
  double path_px = 2.5;
  double node_px = 3.0;
};

/// The world's obstacles as given (polygons with holes, circles) and its
/// boundary outline. A grid layer is not drawn.
void draw_obstacles(DebugDraw& draw, const NavWorld& world, const DrawStyle& style = {});

/// The roadmap's blocked region for its agent radius (Roadmap::boundary_rings:
/// obstacles inflated by the radius, clipped by the boundary): outlines, and a
/// translucent fill of the blocked area between them.
void draw_inflated(DebugDraw& draw, const Roadmap& roadmap, const DrawStyle& style = {});

/// The roadmap's edges (each once), then its vertices on top.
void draw_roadmap(DebugDraw& draw, const Roadmap& roadmap, const DrawStyle& style = {});

/// A polyline path with a dot at each bend, in `color`.
void draw_path(DebugDraw& draw, std::span<const Vec2> path, Color color, double width_px);

/// The service's pending requests: a thin line from start to goal, a dot at
/// each end, green for searches that hold a workspace, grey for waiting ones.
void draw_pending(DebugDraw& draw, const QueryService& service, const DrawStyle& style = {});

/// Bounding box of the world's obstacles and boundary (empty for an empty world).
Bounds world_bounds(const NavWorld& world);

/// Writes an SVG document (SVG 1.1, one <svg> element) into a string.
/// Nothing is printed or written to disk: take the text with finish().
class SvgDraw final : public DebugDraw {
 public:
  /// An image of width x height pixels, filled with `background` (alpha 0: transparent).
  SvgDraw(int width, int height, Color background);

  void polygon(std::span<const Vec2> ring, Color color, double width_px) override;
  void solid_polygon(std::span<const Ring> rings, Color fill) override;
  void segment(Vec2 a, Vec2 b, Color color, double width_px) override;
  void point(Vec2 p, double size_px, Color color) override;
  void circle(Vec2 center, double radius, Color color, double width_px) override;
  void solid_circle(Vec2 center, double radius, Color fill) override;
  void text(Vec2 p, std::string_view utf8, double size_px, Color color) override;
  void set_clip(const Viewport* pixels) override;

  /// The finished document (closes the <svg> element; the object may not be drawn on afterwards).
  std::string finish();

 private:
  std::string body_;
  bool finished_ = false;
  int clips_ = 0;           // clip paths defined so far
  bool clip_open_ = false;  // a clipped <g> is open
};

}  // namespace navcore
