// pictures.cpp: pictures of the headless simulation (see pictures.h).
#include "pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

#if NAVCORE_SIM_HAS_CAIRO
#include "navcore/draw_cairo.h"
#endif

namespace navcore::sim {
namespace {

constexpr double kHeader = 26.0;  // pixels above each panel for its caption

// A picture being drawn: cairo when built, SVG otherwise.
class Canvas {
 public:
  Canvas(int width, int height, Color background) {
#if NAVCORE_SIM_HAS_CAIRO
    draw_ = std::make_unique<CairoDraw>(width, height, background);
#else
    draw_ = std::make_unique<SvgDraw>(width, height, background);
#endif
  }
  DebugDraw& draw() { return *draw_; }
  Status save(const std::string& path) {
#if NAVCORE_SIM_HAS_CAIRO
    return static_cast<CairoDraw&>(*draw_).write_png(path);
#else
    std::ofstream out(path, std::ios::binary);
    out << static_cast<SvgDraw&>(*draw_).finish();
    return out ? Status::success() : Status::invalid("cannot write " + path);
#endif
  }

 private:
  std::unique_ptr<DebugDraw> draw_;
};

// Distinct colours for agents: hues around the wheel by the golden angle.
Color agent_color(std::size_t i, float alpha = 1.0f) {
  const double h = std::fmod(static_cast<double>(i) * 0.6180339887, 1.0) * 6.0;
  const double x = 1.0 - std::fabs(std::fmod(h, 2.0) - 1.0);
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = 1, g = x;
      break;
    case 1:
      r = x, g = 1;
      break;
    case 2:
      g = 1, b = x;
      break;
    case 3:
      g = x, b = 1;
      break;
    case 4:
      r = x, b = 1;
      break;
    default:
      r = 1, b = x;
      break;
  }
  const auto dim = [](double v) { return static_cast<float>(0.15 + 0.7 * v); };
  return {dim(r), dim(g), dim(b), alpha};
}

int panel_height(const Bounds& box, int width) {
  const double w = box.hi.x - box.lo.x, h = box.hi.y - box.lo.y;
  return static_cast<int>(std::lround(width * std::clamp(h / std::max(w, 1e-9), 0.3, 2.0)));
}

void caption(DebugDraw& d, const Viewport& panel, const std::string& text) {
  d.set_clip(nullptr);
  const ViewTransform keep = d.view();
  ViewTransform pixels;  // identity-like: world = pixels with y flipped
  pixels.scale = 1.0;
  pixels.world_origin = {0.0, 0.0};
  pixels.pixel_origin = {0.0, 0.0};
  d.set_view(pixels);
  d.text({panel.x + 8.0, -18.0}, text, 15.0, Color{0.1f, 0.1f, 0.12f, 1.0f});
  d.set_view(keep);
}

void draw_level(DebugDraw& d, const NavWorld& nav, const Roadmap* inflated, const DrawStyle& style) {
  if (inflated) draw_inflated(d, *inflated, style);
  draw_obstacles(d, nav, style);
}

// A one-panel picture of the level under a caption line, the level drawn.
Canvas single_panel(const Simulation& sim, int width, const DrawStyle& style, const Roadmap* inflated,
                    Viewport* panel) {
  const Bounds box = sim.bounds().expanded(0.5);
  const int h = panel_height(box, width);
  Canvas canvas(width, h + static_cast<int>(kHeader), style.background);
  *panel = Viewport{0.0, kHeader, static_cast<double>(width), static_cast<double>(h)};
  canvas.draw().set_view(ViewTransform::fit(box, *panel, 6.0));
  draw_level(canvas.draw(), sim.nav(), inflated, style);
  return canvas;
}

}  // namespace

const char* picture_extension() {
#if NAVCORE_SIM_HAS_CAIRO
  return ".png";
#else
  return ".svg";
#endif
}

Status write_roadmap_picture(Simulation& sim, const std::string& path, int panel_width, std::string* note) {
  const Bounds box = sim.bounds().expanded(0.5);
  const int ph = panel_height(box, panel_width);
  DrawStyle style;
  Canvas canvas(2 * panel_width, ph + static_cast<int>(kHeader), style.background);
  DebugDraw& d = canvas.draw();
  const double radius = sim.roadmap()->options().radius;
  const GraphSpec specs[2] = {GraphSpec{GraphKind::visibility, 0}, GraphSpec{GraphKind::theta, 12}};
  const Agent& sample = sim.agents().front();
  for (int k = 0; k < 2; ++k) {
    const Viewport panel{static_cast<double>(k * panel_width), kHeader, static_cast<double>(panel_width),
                         static_cast<double>(ph)};
    d.set_view(ViewTransform::fit(box, panel, 6.0));
    d.set_clip(&panel);
    const RoadmapOptions options{specs[k], radius};
    std::shared_ptr<const Roadmap> rm;
    const Status s = sim.nav().roadmap(options, &rm);
    if (!s) {
      draw_level(d, sim.nav(), nullptr, style);
      caption(d, panel, to_string(specs[k]) + ": not available (" + s.message + ")");
      if (note) *note = s.message;
      continue;
    }
    draw_level(d, sim.nav(), rm.get(), style);
    // Dense roadmaps get fainter edges, so that the picture stays readable.
    DrawStyle graph_style = style;
    graph_style.roadmap_edge.a =
        std::clamp(700.0f / static_cast<float>(std::max<std::size_t>(1, rm->stats().edges)), 0.06f, 0.35f);
    draw_roadmap(d, *rm, graph_style);
    const PathResult p = sim.nav().find_path({sample.start, sample.goal}, options);
    if (p.status == StatusCode::ok) draw_path(d, p.path, style.path, style.path_px);
    char text[160];
    std::snprintf(text, sizeof text, "%s (r = %.2f): %zu nodes, %zu edges; red path %.2f m",
                  specs[k].kind == GraphKind::visibility ? "visibility graph" : "theta:12", radius,
                  rm->node_count(), rm->stats().edges, p.length);
    caption(d, panel, text);
  }
  return canvas.save(path);
}

Status write_trails_picture(const Simulation& sim, const std::string& path, int width) {
  DrawStyle style;
  style.inflated_fill = style.inflated_fill.with_alpha(0.10f);
  style.inflated_outline = style.inflated_outline.with_alpha(0.35f);
  Viewport panel;
  Canvas canvas = single_panel(sim, width, style, sim.roadmap().get(), &panel);
  DebugDraw& d = canvas.draw();
  const auto& agents = sim.agents();
  const double r = sim.config().radius;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Agent& a = agents[i];
    const Color c = agent_color(i);
    for (std::size_t k = 0; k + 1 < a.trail.size(); ++k) d.segment(a.trail[k], a.trail[k + 1], c, 2.0);
    d.point(a.start, 7.0, c);
    d.circle(a.goal, r, c, 2.0);
    if (a.phase != Agent::Phase::arrived) d.solid_circle(a.trail.back(), r, c.with_alpha(0.6f));
  }
  const SimSummary s = sim.summary();
  char text[200];
  std::snprintf(text, sizeof text,
                "%d agents (r = %.2f): %d arrived, %d stuck in %d frames; dot = start, ring = goal", s.agents,
                r, s.arrived, s.stuck, s.frames);
  caption(d, panel, text);
  return canvas.save(path);
}

int picture_height(const Simulation& sim, int width) {
  return panel_height(sim.bounds().expanded(0.5), width) + static_cast<int>(kHeader);
}

bool can_write_gif() {
#if NAVCORE_SIM_HAS_CAIRO
  return true;
#else
  return false;
#endif
}

Status write_frame_picture(const Simulation& sim, const std::string& path, int width, GifWriter* gif) {
  const DrawStyle style;
  Viewport panel;
  Canvas canvas = single_panel(sim, width, style, nullptr, &panel);
  DebugDraw& d = canvas.draw();
  const auto& agents = sim.agents();
  const double r = sim.config().radius;
  int arrived = 0;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Agent& a = agents[i];
    const Color c = agent_color(i);
    d.circle(a.goal, 0.5 * r, c.with_alpha(0.7f), 1.0);
    if (a.phase == Agent::Phase::arrived) {
      ++arrived;
      continue;
    }
    const Vec2 pos{a.body->GetPosition().x, a.body->GetPosition().y};
    if (a.phase == Agent::Phase::moving) {
      Vec2 from = pos;
      for (std::size_t k = a.next; k < a.path.size(); ++k) {
        d.segment(from, a.path[k], c.with_alpha(0.45f), 1.2);
        from = a.path[k];
      }
    }
    d.solid_circle(pos, r, c);
    d.circle(pos, r, Color{0.1f, 0.1f, 0.1f, 0.8f}, 1.0);
  }
  draw_pending(d, sim.service(), style);
  const TickReport& t = sim.ticks().back();
  char text[200];
  std::snprintf(text, sizeof text,
                "frame %d (t = %.2f s): %d/%zu arrived, %zu searching; this tick %.0f us, %llu expansions",
                sim.frame(), sim.frame() * sim.config().dt, arrived, agents.size(), sim.service().pending(),
                t.micros, static_cast<unsigned long long>(t.expansions));
  caption(d, panel, text);
  if (!path.empty())
    if (Status s = canvas.save(path); !s) return s;
  if (!gif) return Status::success();
#if NAVCORE_SIM_HAS_CAIRO
  return gif->add_frame(static_cast<CairoDraw&>(d).rgba());
#else
  return Status::invalid("animated GIFs need the cairo backend");
#endif
}

}  // namespace navcore::sim
