// navcore_pictures: pictures of the subdivisions on a level, through the
// debug draw (navcore/debug_draw.h, PNG by cairo): the Delaunay triangulation,
// Voronoi diagram, Gabriel graph and RNG of the level's waypoints, the
// constrained Delaunay triangulation of its free space, and its clearance
// roadmap (medial axis) with a path next to the shortest one.
//
//   navcore_pictures --scene LEVEL.json --out DIR [--width PX] [--query I]
//   navcore_pictures --map FILE.map --out DIR [--width PX]   (clearance only)
//
// Writes DIR/delaunay.png, voronoi.png, gabriel.png, rng.png, cdt.png and
// clearance.png (a map gives clearance_<name>.png). Exit status 0, or 2 with
// one line on stderr naming the file and the problem.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "navcore/debug_draw.h"
#include "navcore/delaunay.h"
#include "navcore/draw_cairo.h"
#include "navcore/io/movingai.h"
#include "navcore/io/scene_json.h"
#include "navcore/world.h"

namespace {

using namespace navcore;

constexpr Color kEdge{0.15f, 0.35f, 0.80f, 0.9f};
constexpr Color kSite{0.05f, 0.10f, 0.40f, 1.0f};
constexpr Color kBlockedSite{0.80f, 0.10f, 0.10f, 1.0f};
constexpr Color kShortest{0.20f, 0.20f, 0.20f, 0.9f};
constexpr Color kPath{0.85f, 0.10f, 0.30f, 1.0f};
constexpr Color kInside{0.95f, 0.80f, 0.35f, 0.35f};
constexpr Color kLabel{0.0f, 0.0f, 0.0f, 1.0f};

int fail(const std::string& message) {
  std::fprintf(stderr, "navcore_pictures: %s\n", message.c_str());
  return 2;
}

// An image with a title strip above the drawing.
constexpr int kTitlePx = 26;
struct Canvas {
  CairoDraw draw;
  Canvas(int width, int height, const Bounds& box) : draw(width, height + kTitlePx, Color{1, 1, 1, 1}) {
    draw.set_view(
        ViewTransform::fit(box, {0, kTitlePx, static_cast<double>(width), static_cast<double>(height)}, 10));
  }
};

Status save(Canvas& c, const std::string& dir, const std::string& name, const std::string& title) {
  c.draw.text(c.draw.view().to_world({12, 19}), title, 15, kLabel);
  if (Status s = c.draw.status(); !s) return s;
  return c.draw.write_png(dir + "/" + name);
}

// Blocked waypoints (inside an obstacle) in red.
void draw_points(DebugDraw& d, std::span<const Vec2> pts, const Roadmap* rm) {
  for (const Vec2 p : pts) d.point(p, 6, rm && rm->is_blocked(p) ? kBlockedSite : kSite);
}

void draw_pairs(DebugDraw& d, std::span<const Vec2> pts, std::span<const PointIndexPair> edges, Color color,
                double width) {
  for (const auto& [a, b] : edges) d.segment(pts[a], pts[b], color, width);
}

int scene_pictures(const std::string& scene_path, const std::string& dir, int width,
                   std::size_t query_index) {
  Scene scene;
  if (Status s = io::load_scene_file(scene_path, &scene); !s) return fail(s.message);
  NavWorld world;
  if (Status s = world.load_scene(scene); !s) return fail(scene_path + ": " + s.message);
  if (scene.waypoints.size() < 3) return fail(scene_path + ": needs at least 3 waypoints");
  const Bounds box = world_bounds(world);
  const int height =
      std::max(64, static_cast<int>(width * (box.hi.y - box.lo.y) / std::max(1e-9, box.hi.x - box.lo.x)));
  std::shared_ptr<const Roadmap> vis;
  if (Status s = world.roadmap({}, &vis); !s) return fail(s.message);
  const std::vector<Vec2>& pts = scene.waypoints;
  const DrawStyle faint = [] {
    DrawStyle s;
    s.obstacle_fill = {0.75f, 0.76f, 0.80f, 1.0f};
    s.obstacle_outline = {0.55f, 0.56f, 0.60f, 1.0f};
    return s;
  }();

  {  // Delaunay triangulation of the waypoints
    Canvas c(width, height, box);
    draw_obstacles(c.draw, world, faint);
    std::vector<PointIndexPair> e;
    if (Status s = delaunay_edges(pts, &e); !s) return fail(s.message);
    draw_pairs(c.draw, pts, e, kEdge, 1.2);
    draw_points(c.draw, pts, nullptr);
    if (Status s = save(c, dir, "delaunay.png", "Delaunay triangulation of the waypoints"); !s)
      return fail(s.message);
  }
  {  // Voronoi diagram (DCEL, clipped to the level's box)
    Canvas c(width, height, box);
    draw_obstacles(c.draw, world, faint);
    VoronoiOptions vo;
    vo.box = AxisBox{box.lo, box.hi};
    VoronoiDiagram vd;
    if (Status s = voronoi_diagram(pts, vo, &vd); !s) return fail(s.message);
    for (const auto& h : vd.half_edges) {
      if (h.on_box || h.twin < static_cast<std::uint32_t>(&h - vd.half_edges.data())) continue;
      c.draw.segment(vd.vertices[h.origin], vd.vertices[vd.half_edges[h.twin].origin], kEdge, 1.4);
    }
    draw_points(c.draw, pts, nullptr);
    if (Status s = save(c, dir, "voronoi.png", "Voronoi diagram of the waypoints"); !s)
      return fail(s.message);
  }
  for (const GraphKind kind : {GraphKind::gabriel, GraphKind::rng}) {
    // The proximity graph of the points (thin), and the waypoint roadmap it
    // gives among the obstacles (thick), with a path through it.
    Canvas c(width, height, box);
    draw_obstacles(c.draw, world);
    std::vector<PointIndexPair> all;
    if (Status s = kind == GraphKind::gabriel ? gabriel_edges(pts, &all) : rng_edges(pts, &all); !s)
      return fail(s.message);
    draw_pairs(c.draw, pts, all, kEdge.with_alpha(0.3f), 1.0);
    RoadmapOptions o;
    o.graph.kind = kind;
    std::shared_ptr<const Roadmap> rm;
    if (Status s = world.roadmap(o, &rm); !s) return fail(s.message);
    for (const auto& [a, b] : rm->edge_list()) c.draw.segment(pts[a], pts[b], kEdge, 2.0);
    draw_points(c.draw, pts, rm.get());
    if (query_index < scene.queries.size()) {
      SearchWorkspace ws;
      const PathResult r =
          find_path(*rm, ws, {scene.queries[query_index].start, scene.queries[query_index].goal});
      if (r.status == StatusCode::ok) draw_path(c.draw, r.path, kPath, 3.0);
    }
    const bool gg = kind == GraphKind::gabriel;
    if (Status s = save(c, dir, gg ? "gabriel.png" : "rng.png",
                        gg ? "Gabriel graph: waypoint roadmap (thick) and path"
                           : "RNG: waypoint roadmap (thick) and path");
        !s)
      return fail(s.message);
  }
  {  // Constrained Delaunay triangulation of the free space
    Canvas c(width, height, box);
    Triangulation cdt;
    if (Status s = constrained_delaunay(vis->boundary_rings(), &cdt); !s) return fail(s.message);
    for (std::uint32_t t = 0; t < cdt.triangle_count(); ++t) {
      if (!cdt.inside[t]) continue;  // inside the rings (even-odd): the free region here
      const std::vector<Ring> tri{{cdt.points[cdt.triangles[3 * t]], cdt.points[cdt.triangles[3 * t + 1]],
                                   cdt.points[cdt.triangles[3 * t + 2]]}};
      c.draw.solid_polygon(tri, kInside);
    }
    draw_obstacles(c.draw, world, faint);
    for (std::uint32_t h = 0; h < cdt.triangles.size(); ++h) {
      const std::uint32_t g = cdt.twins[h];
      if (g != kNoIndex && g < h) continue;
      const Vec2 a = cdt.points[cdt.triangles[h]], b = cdt.points[cdt.triangles[next_half_edge(h)]];
      c.draw.segment(a, b, cdt.constrained[h] ? kLabel : kEdge, cdt.constrained[h] ? 2.0 : 1.0);
    }
    if (Status s = save(c, dir, "cdt.png", "Constrained Delaunay triangulation (free space shaded)"); !s)
      return fail(s.message);
  }
  {  // Clearance roadmap and a path on it, beside the shortest path
    Canvas c(width, height, box);
    draw_obstacles(c.draw, world);
    RoadmapOptions o;
    o.graph.kind = GraphKind::clearance;
    std::shared_ptr<const Roadmap> rm;
    if (Status s = world.roadmap(o, &rm); !s) return fail(s.message);
    DrawStyle st;
    st.roadmap_edge = kEdge;
    st.node_px = 0.0;
    st.line_px = 1.4;
    draw_roadmap(c.draw, *rm, st);
    SearchWorkspace ws;
    for (const QueryDef& q : scene.queries) {
      const PathResult shortest = find_path(*vis, ws, {q.start, q.goal});
      const PathResult r = find_path(*rm, ws, {q.start, q.goal});
      if (shortest.status == StatusCode::ok) draw_path(c.draw, shortest.path, kShortest, 1.5);
      if (r.status == StatusCode::ok) draw_path(c.draw, r.path, kPath, 3.0);
    }
    if (Status s =
            save(c, dir, "clearance.png", "Clearance roadmap (medial axis): paths (red), shortest (grey)");
        !s)
      return fail(s.message);
  }
  return 0;
}

int map_picture(const std::string& map_path, const std::string& dir, int width) {
  GridMap grid;
  if (Status s = io::load_movingai_map(map_path, &grid); !s) return fail(s.message);
  std::vector<io::Scenario> scen;
  const bool have_scen = io::load_movingai_scen(map_path + ".scen", &scen).is_ok();
  NavWorld world;
  if (Status s = world.set_grid(grid); !s) return fail(map_path + ": " + s.message);
  RoadmapOptions o;
  o.graph.kind = GraphKind::clearance;
  std::shared_ptr<const Roadmap> rm, vis;
  if (Status s = world.roadmap(o, &rm); !s) return fail(s.message);
  if (Status s = world.roadmap({}, &vis); !s) return fail(s.message);
  const Bounds box{{0, 0}, {static_cast<double>(grid.width), static_cast<double>(grid.height)}};
  const int height = std::max(64, width * grid.height / std::max(1, grid.width));
  Canvas c(width, height, box);
  draw_inflated(c.draw, *vis);
  DrawStyle st;
  st.roadmap_edge = kEdge;
  st.node_px = 0.0;
  draw_roadmap(c.draw, *rm, st);
  if (have_scen && !scen.empty()) {
    SearchWorkspace ws;
    for (std::size_t i = scen.size() - 1, k = 0; k < 3 && i < scen.size(); i -= scen.size() / 7 + 1, ++k) {
      const PathQuery q{io::scenario_start(scen[i], false), io::scenario_goal(scen[i], false)};
      const PathResult shortest = find_path(*vis, ws, q);
      const PathResult r = find_path(*rm, ws, q);
      if (shortest.status == StatusCode::ok) draw_path(c.draw, shortest.path, kShortest, 1.5);
      if (r.status == StatusCode::ok) draw_path(c.draw, r.path, kPath, 2.5);
    }
  }
  std::string name = map_path.substr(map_path.find_last_of('/') + 1);
  name = name.substr(0, name.find('.'));
  if (Status s = save(c, dir, "clearance_" + name + ".png", "Clearance roadmap on " + name); !s)
    return fail(s.message);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene, map, dir = ".";
  int width = 640;
  std::size_t query = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const std::string value = i + 1 < argc ? argv[i + 1] : "";
    if (a == "--scene") {
      scene = value;
    } else if (a == "--map") {
      map = value;
    } else if (a == "--out") {
      dir = value;
    } else if (a == "--width") {
      width = std::clamp(std::atoi(value.c_str()), 64, 4096);
    } else if (a == "--query") {
      query = static_cast<std::size_t>(std::max(0, std::atoi(value.c_str())));
    } else {
      return fail(
          "usage: navcore_pictures (--scene LEVEL.json | --map FILE.map) --out DIR [--width PX] [--query I]");
    }
    ++i;
  }
  if (!scene.empty()) return scene_pictures(scene, dir, width, query);
  if (!map.empty()) return map_picture(map, dir, width);
  return fail("give --scene LEVEL.json or --map FILE.map");
}
