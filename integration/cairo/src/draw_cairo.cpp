// draw_cairo.cpp: DebugDraw over a cairo ARGB32 image surface.
#include "navcore/draw_cairo.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace navcore {

struct CairoDraw::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  int width = 0;
  int height = 0;

  void set_color(Color c) const {
    cairo_set_source_rgba(cr, static_cast<double>(c.r), static_cast<double>(c.g), static_cast<double>(c.b),
                          static_cast<double>(c.a));
  }
  // A filled disc, centre and radius in pixels.
  void disc(Vec2 centre, double radius_px, Color fill) const {
    cairo_new_sub_path(cr);
    cairo_arc(cr, centre.x, centre.y, radius_px, 0.0, 2.0 * M_PI);
    set_color(fill);
    cairo_fill(cr);
  }
  bool usable() const { return cr && cairo_status(cr) == CAIRO_STATUS_SUCCESS; }
};

namespace {

void trace_ring(cairo_t* cr, std::span<const Vec2> ring, const ViewTransform& view) {
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 p = view.to_pixels(ring[i]);
    if (i == 0)
      cairo_move_to(cr, p.x, p.y);
    else
      cairo_line_to(cr, p.x, p.y);
  }
  cairo_close_path(cr);
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  auto* out = static_cast<std::vector<unsigned char>*>(closure);
  out->insert(out->end(), data, data + length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

CairoDraw::CairoDraw(int width, int height, Color background) : impl_(std::make_unique<Impl>()) {
  impl_->width = width;
  impl_->height = height;
  if (width < 1 || height < 1 || width > 32767 || height > 32767) return;
  impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
  impl_->cr = cairo_create(impl_->surface);
  cairo_set_line_join(impl_->cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(impl_->cr, CAIRO_LINE_CAP_ROUND);
  clear(background);
}

CairoDraw::~CairoDraw() {
  if (impl_->cr) cairo_destroy(impl_->cr);
  if (impl_->surface) cairo_surface_destroy(impl_->surface);
}

Status CairoDraw::status() const {
  if (!impl_->cr)
    return Status::invalid("image size " + std::to_string(impl_->width) + "x" +
                           std::to_string(impl_->height) + " is outside 1..32767");
  if (cairo_status(impl_->cr) != CAIRO_STATUS_SUCCESS)
    return Status::invalid(std::string("cairo: ") + cairo_status_to_string(cairo_status(impl_->cr)));
  return Status::success();
}

int CairoDraw::width() const { return impl_->width; }
int CairoDraw::height() const { return impl_->height; }

void CairoDraw::clear(Color background) {
  if (!impl_->usable()) return;
  cairo_save(impl_->cr);
  cairo_set_operator(impl_->cr, CAIRO_OPERATOR_SOURCE);
  impl_->set_color(background);
  cairo_paint(impl_->cr);
  cairo_restore(impl_->cr);
}

void CairoDraw::polygon(std::span<const Vec2> ring, Color color, double width_px) {
  if (!impl_->usable() || ring.empty()) return;
  trace_ring(impl_->cr, ring, view_);
  impl_->set_color(color);
  cairo_set_line_width(impl_->cr, width_px);
  cairo_stroke(impl_->cr);
}

void CairoDraw::solid_polygon(std::span<const Ring> rings, Color fill) {
  if (!impl_->usable() || rings.empty()) return;
  for (const Ring& r : rings)
    if (!r.empty()) trace_ring(impl_->cr, r, view_);
  cairo_set_fill_rule(impl_->cr, CAIRO_FILL_RULE_EVEN_ODD);
  impl_->set_color(fill);
  cairo_fill(impl_->cr);
}

void CairoDraw::segment(Vec2 a, Vec2 b, Color color, double width_px) {
  if (!impl_->usable()) return;
  const Vec2 p = view_.to_pixels(a), q = view_.to_pixels(b);
  cairo_move_to(impl_->cr, p.x, p.y);
  cairo_line_to(impl_->cr, q.x, q.y);
  impl_->set_color(color);
  cairo_set_line_width(impl_->cr, width_px);
  cairo_stroke(impl_->cr);
}

void CairoDraw::point(Vec2 p, double size_px, Color color) {
  if (impl_->usable()) impl_->disc(view_.to_pixels(p), 0.5 * size_px, color);
}

void CairoDraw::circle(Vec2 center, double radius, Color color, double width_px) {
  if (!impl_->usable()) return;
  const Vec2 c = view_.to_pixels(center);
  cairo_new_sub_path(impl_->cr);
  cairo_arc(impl_->cr, c.x, c.y, view_.pixels(radius), 0.0, 2.0 * M_PI);
  impl_->set_color(color);
  cairo_set_line_width(impl_->cr, width_px);
  cairo_stroke(impl_->cr);
}

void CairoDraw::solid_circle(Vec2 center, double radius, Color fill) {
  if (impl_->usable()) impl_->disc(view_.to_pixels(center), view_.pixels(radius), fill);
}

void CairoDraw::text(Vec2 p, std::string_view utf8, double size_px, Color color) {
  if (!impl_->usable()) return;
  const std::string s(utf8);  // cairo wants a NUL-terminated string
  const Vec2 c = view_.to_pixels(p);
  cairo_select_font_face(impl_->cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(impl_->cr, size_px);
  cairo_move_to(impl_->cr, c.x, c.y);
  impl_->set_color(color);
  cairo_show_text(impl_->cr, s.c_str());
  cairo_new_path(impl_->cr);
}

void CairoDraw::set_clip(const Viewport* pixels) {
  if (!impl_->usable()) return;
  cairo_reset_clip(impl_->cr);
  if (!pixels) return;
  cairo_rectangle(impl_->cr, pixels->x, pixels->y, pixels->width, pixels->height);
  cairo_clip(impl_->cr);
}

namespace {

// One pixel of a cairo ARGB32 surface (native-endian, premultiplied alpha).
std::uint32_t argb_at(cairo_surface_t* surface, int x, int y) {
  const unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  std::uint32_t argb;
  std::memcpy(&argb, data + static_cast<std::ptrdiff_t>(y) * stride + 4 * x, 4);
  return argb;
}

float unpremultiply(std::uint32_t channel, float alpha) {
  return alpha > 0.0f ? std::min(1.0f, static_cast<float>(channel & 0xff) / 255.0f / alpha) : 0.0f;
}

}  // namespace

Color CairoDraw::pixel(int x, int y) const {
  if (!impl_->usable() || x < 0 || y < 0 || x >= impl_->width || y >= impl_->height) return {0, 0, 0, 0};
  cairo_surface_flush(impl_->surface);
  const std::uint32_t argb = argb_at(impl_->surface, x, y);
  const float a = static_cast<float>((argb >> 24) & 0xff) / 255.0f;
  return {unpremultiply(argb >> 16, a), unpremultiply(argb >> 8, a), unpremultiply(argb, a), a};
}

std::vector<unsigned char> CairoDraw::rgba() const {
  std::vector<unsigned char> out;
  if (!impl_->usable()) return out;
  cairo_surface_flush(impl_->surface);
  out.reserve(static_cast<std::size_t>(impl_->width) * static_cast<std::size_t>(impl_->height) * 4);
  for (int y = 0; y < impl_->height; ++y) {
    for (int x = 0; x < impl_->width; ++x) {
      const std::uint32_t argb = argb_at(impl_->surface, x, y);
      const float a = static_cast<float>((argb >> 24) & 0xff) / 255.0f;
      for (const int shift : {16, 8, 0})
        out.push_back(static_cast<unsigned char>(std::lround(255.0f * unpremultiply(argb >> shift, a))));
      out.push_back(static_cast<unsigned char>((argb >> 24) & 0xff));
    }
  }
  return out;
}

Status CairoDraw::encode_png(std::vector<unsigned char>* out) const {
  if (Status s = status(); !s) return s;
  out->clear();
  const cairo_status_t st = cairo_surface_write_to_png_stream(impl_->surface, append_bytes, out);
  if (st != CAIRO_STATUS_SUCCESS)
    return Status::invalid(std::string("cairo PNG encoding: ") + cairo_status_to_string(st));
  return Status::success();
}

Status CairoDraw::write_png(const std::string& path) const {
  if (Status s = status(); !s) return s;
  const cairo_status_t st = cairo_surface_write_to_png(impl_->surface, path.c_str());
  if (st != CAIRO_STATUS_SUCCESS)
    return Status::invalid("cannot write PNG \"" + path + "\": " + cairo_status_to_string(st));
  return Status::success();
}

}  // namespace navcore
