// debug_draw.cpp: the draw_* functions over DebugDraw, the view transform,
// and the SVG backend.
#include "navcore/debug_draw.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "navcore/query_service.h"
#include "navcore/world.h"

namespace navcore {

void Bounds::add(Vec2 p) {
  if (empty()) {
    lo = hi = p;
    return;
  }
  lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
  hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
}

Bounds Bounds::expanded(double margin) const {
  if (empty()) return *this;
  return Bounds{{lo.x - margin, lo.y - margin}, {hi.x + margin, hi.y + margin}};
}

ViewTransform ViewTransform::fit(const Bounds& box, const Viewport& viewport, double margin_px) {
  ViewTransform t;
  const double usable_w = std::max(1.0, viewport.width - 2.0 * margin_px);
  const double usable_h = std::max(1.0, viewport.height - 2.0 * margin_px);
  const Vec2 centre = box.empty() ? Vec2{} : 0.5 * (box.lo + box.hi);
  const double w = box.empty() ? 0.0 : box.hi.x - box.lo.x;
  const double h = box.empty() ? 0.0 : box.hi.y - box.lo.y;
  t.scale = 1.0;
  if (w > 0.0 || h > 0.0) {
    // The tighter of the two axes decides; a zero extent never limits.
    const double sx = w > 0.0 ? usable_w / w : INFINITY;
    const double sy = h > 0.0 ? usable_h / h : INFINITY;
    t.scale = std::min(sx, sy);
  }
  t.world_origin = centre;
  t.pixel_origin = {viewport.x + 0.5 * viewport.width, viewport.y + 0.5 * viewport.height};
  return t;
}

void DebugDraw::text(Vec2, std::string_view, double, Color) {}
void DebugDraw::set_clip(const Viewport*) {}

void draw_obstacles(DebugDraw& draw, const NavWorld& world, const DrawStyle& style) {
  std::vector<Ring> rings;
  for (const ObstacleId id : world.obstacle_ids()) {
    const ObstacleDef* o = world.obstacle(id);
    if (!o) continue;
    if (o->kind == ObstacleDef::Kind::circle) {
      draw.solid_circle(o->center, o->radius, style.obstacle_fill);
      draw.circle(o->center, o->radius, style.obstacle_outline, style.line_px);
      continue;
    }
    rings.assign(1, o->polygon);
    rings.insert(rings.end(), o->holes.begin(), o->holes.end());
    draw.solid_polygon(rings, style.obstacle_fill);
    for (const Ring& r : rings) draw.polygon(r, style.obstacle_outline, style.line_px);
  }
  if (world.boundary()) draw.polygon(*world.boundary(), style.boundary, 2.0 * style.line_px);
}

void draw_inflated(DebugDraw& draw, const Roadmap& roadmap, const DrawStyle& style) {
  std::vector<Ring> rings = roadmap.boundary_rings();
  if (rings.empty()) return;
  Bounds box;
  for (const Ring& r : rings)
    for (const Vec2& p : r) box.add(p);
  // Rings are blocked on their left, so nesting alternates blocked / free and
  // the even-odd rule fills exactly the blocked region, except when the
  // unbounded outside is blocked (a world boundary): then a frame ring far
  // outside everything makes the outside count once more.
  const double size = std::max(box.hi.x - box.lo.x, box.hi.y - box.lo.y) + 1.0;
  const Bounds frame = box.expanded(10.0 * size);
  std::vector<Ring> fill = rings;
  if (roadmap.is_blocked({frame.hi.x, frame.hi.y}))
    fill.push_back({frame.lo, {frame.hi.x, frame.lo.y}, frame.hi, {frame.lo.x, frame.hi.y}});
  draw.solid_polygon(fill, style.inflated_fill);
  for (const Ring& r : rings) draw.polygon(r, style.inflated_outline, style.line_px);
}

void draw_roadmap(DebugDraw& draw, const Roadmap& roadmap, const DrawStyle& style) {
  for (const auto& [i, j] : roadmap.edge_list())
    draw.segment(roadmap.node_position(i), roadmap.node_position(j), style.roadmap_edge, style.line_px);
  for (std::uint32_t v = 0; v < roadmap.node_count(); ++v)
    draw.point(roadmap.node_position(v), style.node_px, style.roadmap_node);
}

void draw_path(DebugDraw& draw, std::span<const Vec2> path, Color color, double width_px) {
  for (std::size_t i = 0; i + 1 < path.size(); ++i) draw.segment(path[i], path[i + 1], color, width_px);
  for (const Vec2& p : path) draw.point(p, 1.8 * width_px, color);
}

void draw_pending(DebugDraw& draw, const QueryService& service, const DrawStyle& style) {
  for (const PendingRequestView& r : service.pending_requests()) {
    const Color c = r.active ? style.pending_active : style.pending_waiting;
    draw.segment(r.start, r.goal, c.with_alpha(0.5f * c.a), style.line_px);
    draw.point(r.start, style.node_px + 1.0, c);
    // The goal ring keeps its pixel size whatever the zoom.
    const double goal_radius = 0.5 * (style.node_px + 4.0) / std::max(1e-12, draw.view().scale);
    draw.circle(r.goal, goal_radius, c, style.line_px);
  }
}

Bounds world_bounds(const NavWorld& world) {
  Bounds box;
  for (const ObstacleId id : world.obstacle_ids()) {
    const ObstacleDef* o = world.obstacle(id);
    if (!o) continue;
    if (o->kind == ObstacleDef::Kind::circle) {
      box.add(o->center - Vec2{o->radius, o->radius});
      box.add(o->center + Vec2{o->radius, o->radius});
    } else {
      for (const Vec2& p : o->polygon) box.add(p);
    }
  }
  if (world.boundary())
    for (const Vec2& p : *world.boundary()) box.add(p);
  return box;
}

// ---------------------------------------------------------------- SVG backend

namespace {

void append(std::string& out, const char* format, auto... values) {
  char buffer[160];
  const int n = std::snprintf(buffer, sizeof buffer, format, values...);
  if (n > 0) out.append(buffer, static_cast<std::size_t>(std::min<int>(n, sizeof buffer - 1)));
}

int channel(float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }

void append_color(std::string& out, const char* attribute, Color c) {
  append(out, " %s=\"rgb(%d,%d,%d)\"", attribute, channel(c.r), channel(c.g), channel(c.b));
  if (c.a < 1.0f)
    append(out, " %s-opacity=\"%.3f\"", attribute, static_cast<double>(std::clamp(c.a, 0.0f, 1.0f)));
}

void append_ring_path(std::string& out, std::span<const Vec2> ring, const ViewTransform& view) {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 p = view.to_pixels(ring[i]);
    append(out, "%c%.2f %.2f", i == 0 ? 'M' : 'L', p.x, p.y);
  }
  out += 'Z';
}

}  // namespace

SvgDraw::SvgDraw(int width, int height, Color background) {
  append(body_,
         "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" height=\"%d\" viewBox=\"0 0 "
         "%d %d\">\n",
         width, height, width, height);
  if (background.a > 0.0f) {
    append(body_, "<rect x=\"0\" y=\"0\" width=\"%d\" height=\"%d\"", width, height);
    append_color(body_, "fill", background);
    body_ += "/>\n";
  }
}

void SvgDraw::polygon(std::span<const Vec2> ring, Color color, double width_px) {
  if (ring.empty() || finished_) return;
  body_ += "<path d=\"";
  append_ring_path(body_, ring, view_);
  body_ += "\" fill=\"none\"";
  append_color(body_, "stroke", color);
  append(body_, " stroke-width=\"%.2f\" stroke-linejoin=\"round\"/>\n", width_px);
}

void SvgDraw::solid_polygon(std::span<const Ring> rings, Color fill) {
  if (rings.empty() || finished_) return;
  body_ += "<path d=\"";
  for (const Ring& r : rings)
    if (!r.empty()) append_ring_path(body_, r, view_);
  body_ += "\" fill-rule=\"evenodd\" stroke=\"none\"";
  append_color(body_, "fill", fill);
  body_ += "/>\n";
}

void SvgDraw::segment(Vec2 a, Vec2 b, Color color, double width_px) {
  if (finished_) return;
  const Vec2 p = view_.to_pixels(a), q = view_.to_pixels(b);
  append(body_, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\"", p.x, p.y, q.x, q.y);
  append_color(body_, "stroke", color);
  append(body_, " stroke-width=\"%.2f\" stroke-linecap=\"round\"/>\n", width_px);
}

void SvgDraw::point(Vec2 p, double size_px, Color color) {
  if (finished_) return;
  const Vec2 c = view_.to_pixels(p);
  append(body_, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\"", c.x, c.y, 0.5 * size_px);
  append_color(body_, "fill", color);
  body_ += "/>\n";
}

void SvgDraw::circle(Vec2 center, double radius, Color color, double width_px) {
  if (finished_) return;
  const Vec2 c = view_.to_pixels(center);
  append(body_, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" fill=\"none\"", c.x, c.y, view_.pixels(radius));
  append_color(body_, "stroke", color);
  append(body_, " stroke-width=\"%.2f\"/>\n", width_px);
}

void SvgDraw::solid_circle(Vec2 center, double radius, Color fill) {
  if (finished_) return;
  const Vec2 c = view_.to_pixels(center);
  append(body_, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"%.2f\" stroke=\"none\"", c.x, c.y, view_.pixels(radius));
  append_color(body_, "fill", fill);
  body_ += "/>\n";
}

void SvgDraw::text(Vec2 p, std::string_view utf8, double size_px, Color color) {
  if (finished_) return;
  const Vec2 c = view_.to_pixels(p);
  append(body_, "<text x=\"%.2f\" y=\"%.2f\" font-family=\"sans-serif\" font-size=\"%.1f\"", c.x, c.y,
         size_px);
  append_color(body_, "fill", color);
  body_ += '>';
  for (const char ch : utf8) {
    switch (ch) {
      case '<':
        body_ += "&lt;";
        break;
      case '>':
        body_ += "&gt;";
        break;
      case '&':
        body_ += "&amp;";
        break;
      case '"':
        body_ += "&quot;";
        break;
      default:
        body_ += ch;
    }
  }
  body_ += "</text>\n";
}

void SvgDraw::set_clip(const Viewport* pixels) {
  if (finished_) return;
  if (clip_open_) body_ += "</g>\n";
  clip_open_ = pixels != nullptr;
  if (!pixels) return;
  ++clips_;
  append(body_,
         "<clipPath id=\"clip%d\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\"/></clipPath>\n",
         clips_, pixels->x, pixels->y, pixels->width, pixels->height);
  append(body_, "<g clip-path=\"url(#clip%d)\">\n", clips_);
}

std::string SvgDraw::finish() {
  if (!finished_ && clip_open_) body_ += "</g>\n";
  if (!finished_) body_ += "</svg>\n";
  finished_ = true;
  return body_;
}

}  // namespace navcore
