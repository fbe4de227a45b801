// world.cpp: the navigation world: obstacles, their union, inflation by agent
// radius, and roadmaps per radius built on first use.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <clipper.hpp>

#include "expansion.h"
#include "free_space.h"
#include "grid_trace.h"
#include "grid_union.h"
#include "incremental.h"
#include "landmarks.h"
#include "offmesh.h"
#include "point_roadmap.h"
#include "roadmap_impl.h"
#include "search.h"

namespace navcore {

using detail::i64;
using detail::IPoint;

namespace {

struct Slot {
  ObstacleDef def;
  ClipperLib::Paths paths;       // def's blocked interior (obstacle_paths), made when def is set
  std::uint64_t paths_hash = 0;  // detail::paths_hash(paths), for the polygon union
  detail::ClipBox paths_box{};   // detail::paths_box(paths), when has_points
  bool has_points = false;
  std::uint32_t generation = 1;
  bool alive = false;
  std::uint64_t sequence = 0;  // insertion order
  std::uint64_t revision = 0;  // new with every shape, never reused (the polygon union's shortcut)
};

// Signed area (twice) of a fixed-point ring, in doubles relative to its first
// vertex: only its sign is used, and only on rings of non-trivial area.
double twice_area(const ClipperLib::Path& ring) {
  double a = 0.0;
  const double x0 = static_cast<double>(ring[0].X), y0 = static_cast<double>(ring[0].Y);
  for (std::size_t i = 1; i + 1 < ring.size(); ++i) {
    const double x1 = static_cast<double>(ring[i].X) - x0, y1 = static_cast<double>(ring[i].Y) - y0;
    const double x2 = static_cast<double>(ring[i + 1].X) - x0, y2 = static_cast<double>(ring[i + 1].Y) - y0;
    a += x1 * y2 - x2 * y1;
  }
  return a;
}

ClipperLib::Path to_path(const Ring& ring) {
  ClipperLib::Path path;
  path.reserve(ring.size());
  for (const Vec2& p : ring) path.emplace_back(detail::to_fixed(p.x), detail::to_fixed(p.y));
  return path;
}

void make_positive(ClipperLib::Path& path) {
  if (twice_area(path) < 0) std::reverse(path.begin(), path.end());
}

// A circle as a circumscribed regular polygon: with n sides its edges lie at
// distance r from the centre and its vertices at r / cos(pi / n), so it
// exceeds the circle by at most r (1 / cos(pi / n) - 1) <= tolerance.
// n = ceil(pi / acos(r / (r + tolerance))), at least 8 and at most 4096 (for
// huge radii with tiny tolerances the excess is then larger than asked).
// Two fixed-point units are added to the radius so that rounding the vertices
// to the grid can never cut into the circle.
ClipperLib::Path circle_path(Vec2 c, double r, double tolerance) {
  int n = 8;
  if (r > 0) {
    const double needed = std::numbers::pi / std::acos(r / (r + tolerance));
    n = std::clamp(static_cast<int>(std::ceil(needed)), 8, 4096);
  }
  const double rr = (r + 2.0 / kFixedPointScale) / std::cos(std::numbers::pi / n);
  ClipperLib::Path path;
  path.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    path.emplace_back(detail::to_fixed(c.x + rr * std::cos(a)), detail::to_fixed(c.y + rr * std::sin(a)));
  }
  return path;
}

// An obstacle's blocked interior as fixed-point paths: outer rings positive,
// holes negative.
ClipperLib::Paths obstacle_paths(const ObstacleDef& d, double circle_tolerance) {
  if (d.kind == ObstacleDef::Kind::circle) return {circle_path(d.center, d.radius, circle_tolerance)};
  ClipperLib::Path outer = to_path(d.polygon);
  make_positive(outer);
  if (d.holes.empty()) return {std::move(outer)};
  ClipperLib::Clipper c;
  c.AddPath(outer, ClipperLib::ptSubject, true);
  for (const auto& h : d.holes) c.AddPath(to_path(h), ClipperLib::ptClip, true);
  ClipperLib::Paths pieces;
  c.Execute(ClipperLib::ctDifference, pieces, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return pieces;
}

// The closed box around an obstacle's blocked interior (its paths, fixed-point
// units), padded for the rounding of the union's crossing points.
detail::ChangeBox footprint_box(const ClipperLib::Paths& paths) {
  const i64 big = std::numeric_limits<i64>::max();
  detail::ChangeBox box{big, big, -big, -big};
  for (const auto& path : paths) {
    for (const auto& p : path) box.add(IPoint{p.X, p.Y});
  }
  return box.padded(8);
}

std::vector<std::vector<IPoint>> to_rings(const ClipperLib::Paths& paths, bool reverse) {
  std::vector<std::vector<IPoint>> rings;
  rings.reserve(paths.size());
  detail::append_rings(paths, reverse, rings);
  return rings;
}

}  // namespace

struct NavWorld::Impl {
  WorldDef def;
  std::vector<Slot> slots;
  std::vector<std::uint32_t> free_slots;
  std::uint64_t next_sequence = 1, next_revision = 1;
  std::optional<Ring> boundary;
  std::optional<GridMap> grid;
  std::vector<Vec2> waypoints;
  std::uint64_t version = 0;
  // Bumped by changes a roadmap cannot follow incrementally (boundary, grid,
  // a new scene): a roadmap built under another layout is rebuilt.
  std::uint64_t layout = 0;
  // The last version whose change could have grown the free region (an
  // obstacle removed or moved, a new layout): a roadmap built after it has
  // seen only additions since, and its free region can only have shrunk.
  std::uint64_t last_growth = 0;

  struct SpaceEntry {
    double radius;
    std::uint64_t version;
    std::shared_ptr<const detail::FreeSpace> space;
    double build_ms;
  };
  struct RoadmapEntry {
    RoadmapOptions options;
    std::shared_ptr<const Roadmap> roadmap;
    std::uint64_t layout;
  };
  std::vector<SpaceEntry> spaces;
  // A grid without a boundary: per agent radius, its kept union (built under `layout`).
  struct GridUnionEntry {
    double radius;
    std::uint64_t layout;
    std::unique_ptr<detail::GridUnion> unions;
  };
  std::vector<GridUnionEntry> grid_unions;
  // Without a grid: per agent radius, the group unions of the last build.
  std::vector<std::pair<double, std::unique_ptr<detail::PolygonUnion>>> polygon_unions;
  std::vector<RoadmapEntry> roadmaps;
  SearchWorkspace workspace;
  detail::WorldLinks links;  // off-mesh links (offmesh.h)

  Slot* slot_of(ObstacleId id) {
    if (id.is_null()) return nullptr;
    const std::uint32_t index = id.index();
    if (index >= slots.size()) return nullptr;
    Slot& s = slots[index];
    if (!s.alive || s.generation != id.generation()) return nullptr;
    return &s;
  }
  // The slot's shape and its paths, together.
  void set_shape(Slot& s, ObstacleDef shape) {
    s.def = std::move(shape);
    s.revision = next_revision++;
    s.paths = obstacle_paths(s.def, def.circle_tolerance);
    s.paths_hash = detail::paths_hash(s.paths);
    s.has_points = detail::paths_box(s.paths, &s.paths_box);
  }
  ObstacleId insert(ObstacleDef obstacle);  // no version step (the caller's)
  void erase(ObstacleId id);                // id must be live; no version step
  void changed() { ++version; }
  void layout_changed() {
    ++version;
    ++layout;
    last_growth = version;
  }
  void grew() {
    ++version;
    last_growth = version;
  }
  // Where the free region may have grown, per version: the footprint of
  // every obstacle removed and of every moved obstacle's old shape (at
  // radius 0 the blocked region is their union, so what became free lies in
  // them). Bounded: the oldest half is forgotten past kGrowthKept entries,
  // and an update from before what was forgotten cannot use them.
  static constexpr std::size_t kGrowthKept = 1024;
  std::vector<std::pair<std::uint64_t, detail::ChangeBox>> growth_log;
  std::uint64_t growth_forgotten = 0;  // the newest version dropped from the log
  // Records the footprint of the slot's shape, freed by the change of version version + 1.
  void note_freed(const Slot& s) {
    // A shape that blocked nothing (a zero-radius circle, a ring its hole
    // fills) frees nothing: no box (its footprint would be an inverted one
    // at the ends of the coordinate range).
    const bool blocked_nothing =
        std::all_of(s.paths.begin(), s.paths.end(), [](const ClipperLib::Path& p) { return p.empty(); });
    if (blocked_nothing) return;
    if (growth_log.size() >= kGrowthKept) {
      const std::size_t drop = growth_log.size() / 2;
      growth_forgotten = growth_log[drop - 1].first;
      growth_log.erase(growth_log.begin(), growth_log.begin() + static_cast<std::ptrdiff_t>(drop));
    }
    growth_log.emplace_back(version + 1, footprint_box(s.paths));
  }
  // What is known of the free region's growth since version `since` (radius 0 only).
  detail::SpaceGrowth growth_since(std::uint64_t since, double radius) const {
    detail::SpaceGrowth g;
    if (radius != 0.0) return g;
    if (last_growth <= since) {
      g.known = true;  // only additions since: it only shrank
      return g;
    }
    if (growth_forgotten > since) return g;
    g.known = true;
    for (const auto& [v, box] : growth_log) {
      if (v > since) g.boxes.push_back(box);
    }
    return g;
  }
  std::shared_ptr<const detail::FreeSpace> free_space(double radius, double* build_ms);
  // The inflation of the blocked region for an agent radius and its chord
  // tolerance, in fixed-point units (free_space() explains both).
  double inflation(double radius) const {
    return radius > 0 ? (radius + def.arc_tolerance) * kFixedPointScale + 2.0 : 0.0;
  }
  double chord_tolerance_units() const { return def.arc_tolerance * kFixedPointScale / 2.5; }
};

std::shared_ptr<const detail::FreeSpace> NavWorld::Impl::free_space(double radius, double* build_ms) {
  for (const auto& e : spaces) {
    if (e.radius == radius && e.version == version) {
      *build_ms = e.build_ms;
      return e.space;
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  // The previous free space of this radius: the new one is patched from it
  // around the rings that changed (free_space_patch.cpp), and so is its
  // triangulation (mesh_patch.cpp).
  const detail::FreeSpace* previous = nullptr;
  for (const auto& e : spaces) {
    if (e.radius == radius) previous = e.space.get();
  }
  auto fs = std::make_shared<detail::FreeSpace>();
  detail::SpaceChange change;
  bool any_obstacle = false;
  for (const auto& s : slots) any_obstacle = any_obstacle || s.alive;
  const i64 unit = grid ? detail::to_fixed(grid->cell_size) : 0;
  const IPoint grid_origin = grid ? detail::to_fixed(grid->origin) : IPoint{};
  if (grid && radius == 0.0 && !any_obstacle && !boundary) {
    // The grid alone: its traced rings (outside the rectangle counts as
    // blocked) already are the free region's boundary.
    fs->build(detail::trace_grid_rings(*grid, true, unit, grid_origin), true, previous, &change);
  } else if (grid && !boundary) {
    // Grid and polygons: the grid's union (inflated by the radius) is kept
    // per radius, only the groups of rings and obstacles that changed are
    // unioned again (grid_union.h).
    const double delta = inflation(radius), chord_tolerance = chord_tolerance_units();
    GridUnionEntry* entry = nullptr;
    for (auto& e : grid_unions) {
      if (e.radius == radius) entry = &e;
    }
    if (!entry) entry = &grid_unions.emplace_back(GridUnionEntry{radius, 0, nullptr});
    if (!entry->unions || entry->layout != layout) {
      entry->unions = std::make_unique<detail::GridUnion>();
      entry->unions->build(*grid, unit, grid_origin, delta, chord_tolerance);
      entry->layout = layout;
    }
    std::vector<ClipperLib::Paths> obstacles;
    for (const auto& s : slots) {
      if (!s.alive) continue;
      obstacles.push_back(delta > 0 ? detail::round_offset(s.paths, delta, chord_tolerance) : s.paths);
    }
    fs->build(entry->unions->rings_with(obstacles), true, previous, &change);
  } else if (!grid) {
    // Polygons only: the same union, inflation and difference as below,
    // computed group by group and kept per radius, so that an edit unions
    // again only the groups it touches (grid_union.h).
    const double delta = inflation(radius), chord_tolerance = chord_tolerance_units();
    detail::PolygonUnion* unions = nullptr;
    for (auto& [r, u] : polygon_unions) {
      if (r == radius) unions = u.get();
    }
    if (!unions) {
      polygon_unions.emplace_back(radius, std::make_unique<detail::PolygonUnion>());
      unions = polygon_unions.back().second.get();
    }
    std::vector<detail::PolygonUnion::Obstacle> obstacles;
    for (std::size_t i = 0; i < slots.size(); ++i) {
      const Slot& s = slots[i];
      if (s.alive)
        obstacles.push_back({&s.paths, s.paths_hash, s.has_points ? &s.paths_box : nullptr, i, s.revision});
    }
    std::optional<ClipperLib::Path> outline;
    if (boundary) {
      outline = to_path(*boundary);
      make_positive(*outline);
    }
    auto& rings = unions->rings(obstacles, delta, chord_tolerance, outline ? &*outline : nullptr);
    const detail::RingOrigins origins{unions->serial(), unions->previous_serial(),
                                      unions->previous_positions()};
    fs->build_reusing(rings, outline.has_value(), previous, &change, &origins);
  } else {
    // Union of every obstacle interior, in fixed point (Clipper, exact integer
    // topology, intersections rounded to the grid), then inflation by the
    // radius, then the walkable outline minus the blocked region.
    ClipperLib::Paths blocked;
    for (const auto& s : slots) {
      if (!s.alive) continue;
      blocked.insert(blocked.end(), s.paths.begin(), s.paths.end());
    }
    if (grid) {
      for (auto& r : detail::trace_grid_rings(*grid, false, unit, grid_origin)) {
        ClipperLib::Path path;
        path.reserve(r.size());
        for (const auto& q : r) path.emplace_back(q.x, q.y);
        blocked.push_back(std::move(path));  // blocked on the left: outer rings positive, holes negative
      }
    }
    // A grid without an explicit boundary: the walkable outline is the grid's
    // rectangle G. Rather than subtracting the blocked region from G (a
    // second, costly pass over every ring), a frame (a larger rectangle with
    // G as its hole) joins the union, and afterwards only the rings inside G
    // are kept: the frame's outer ring and anything outside G drop out, the
    // holes and islands inside G are the free region's boundary (blocked on
    // their left already).
    const bool framed_grid = grid && !boundary;
    const i64 grid_w = grid ? unit * grid->width : 0, grid_h = grid ? unit * grid->height : 0;
    if (framed_grid) {
      const i64 m = unit;
      const i64 x0 = grid_origin.x, y0 = grid_origin.y, x1 = x0 + grid_w, y1 = y0 + grid_h;
      blocked.push_back({{x0 - m, y0 - m}, {x1 + m, y0 - m}, {x1 + m, y1 + m}, {x0 - m, y1 + m}});
      blocked.push_back({{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}});  // clockwise: the hole
    }
    ClipperLib::Paths merged;
    {
      ClipperLib::Clipper c;
      c.StrictlySimple(true);
      c.AddPaths(blocked, ClipperLib::ptSubject, true);
      c.Execute(ClipperLib::ctUnion, merged, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    }
    // Inflation, conservative: Clipper puts the round joins' vertices on the
    // offset circle and rounds each join's step count to the nearest integer,
    // so one chord may span up to 1.5 steps of its arc tolerance y and sag up
    // to 2.25 y inside the circle (sag grows with the square of the step).
    // With y = arc_tolerance / 2.5 and an offset of r + arc_tolerance (+ 2
    // units of rounding) every chord stays at least r from the obstacle, and
    // the outline lies at most arc_tolerance outside the exact Minkowski sum.
    const double delta = inflation(radius), chord_tolerance = chord_tolerance_units();
    if (radius > 0 && !merged.empty()) {
      merged = detail::round_offset(merged, delta, chord_tolerance);
    }
    std::optional<ClipperLib::Path> outline;
    if (framed_grid) {
      auto inside_grid = [&](const ClipperLib::Path& ring) {
        return std::all_of(ring.begin(), ring.end(), [&](const ClipperLib::IntPoint& q) {
          return q.X >= grid_origin.x && q.X <= grid_origin.x + grid_w && q.Y >= grid_origin.y &&
                 q.Y <= grid_origin.y + grid_h;
        });
      };
      merged.erase(std::remove_if(merged.begin(), merged.end(),
                                  [&](const ClipperLib::Path& ring) { return !inside_grid(ring); }),
                   merged.end());
      fs->build(to_rings(merged, false), true, previous, &change);
    } else if (boundary) {
      outline = to_path(*boundary);
    }
    if (outline) {
      make_positive(*outline);
      ClipperLib::Paths walkable{*outline};
      if (radius > 0) walkable = detail::round_offset(walkable, -delta, chord_tolerance);
      ClipperLib::Paths free_region;
      ClipperLib::Clipper c;
      c.StrictlySimple(true);
      c.AddPaths(walkable, ClipperLib::ptSubject, true);
      c.AddPaths(merged, ClipperLib::ptClip, true);
      c.Execute(ClipperLib::ctDifference, free_region, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      // Free-region rings have the free side on the left: reverse them so the
      // blocked side is on the left. An empty result: nothing is walkable.
      fs->build(to_rings(free_region, true), true, previous, &change);
    } else if (!framed_grid) {
      fs->build(to_rings(merged, false), false, previous, &change);
    }
  }
  {
    auto mesh = std::make_shared<detail::VisibilityMesh>();
    if (!previous || !previous->mesh() || !mesh->patch(*previous->mesh(), *previous, *fs, change))
      mesh->build(*fs);
    if (mesh->usable()) fs->set_mesh(std::move(mesh));
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  // Keep one free space per radius: drop stale versions.
  spaces.erase(
      std::remove_if(spaces.begin(), spaces.end(), [&](const SpaceEntry& e) { return e.radius == radius; }),
      spaces.end());
  spaces.push_back({radius, version, fs, ms});
  *build_ms = ms;
  return fs;
}

NavWorld::NavWorld(WorldDef def) : impl_(std::make_unique<Impl>()) { impl_->def = def; }
NavWorld::~NavWorld() = default;
NavWorld::NavWorld(NavWorld&&) noexcept = default;
NavWorld& NavWorld::operator=(NavWorld&&) noexcept = default;

const WorldDef& NavWorld::def() const { return impl_->def; }

Status NavWorld::load_scene(const Scene& scene, std::vector<ObstacleId>* ids) {
  if (Status st = validate_scene(scene); !st) return st;
  impl_->slots.clear();
  impl_->free_slots.clear();
  impl_->boundary = scene.boundary;
  impl_->waypoints = scene.waypoints;
  impl_->layout_changed();
  impl_->links.clear();
  for (const auto& link : scene.links) {
    if (Status st = impl_->links.add(link, nullptr); !st) return st;
  }
  std::vector<ObstacleId> out;
  out.reserve(scene.obstacles.size());
  for (const auto& o : scene.obstacles) {
    ObstacleId id;
    if (Status st = add_obstacle(o, &id); !st) return st;
    out.push_back(id);
  }
  if (ids) *ids = std::move(out);
  return Status::success();
}

Status NavWorld::set_boundary(const Ring& boundary) {
  if (Status st = validate_ring(boundary, "boundary"); !st) return st;
  impl_->boundary = boundary;
  impl_->layout_changed();
  return Status::success();
}

void NavWorld::clear_boundary() {
  impl_->boundary.reset();
  impl_->layout_changed();
}

const std::optional<Ring>& NavWorld::boundary() const { return impl_->boundary; }

Status NavWorld::set_grid(GridMap grid) {
  if (grid.width <= 0 || grid.height <= 0 || grid.width > 65536 || grid.height > 65536) {
    return Status::invalid("grid: width and height must be in 1..65536");
  }
  if (grid.blocked.size() != static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height)) {
    return Status::invalid("grid: blocked has " + std::to_string(grid.blocked.size()) +
                           " cells, expected width*height");
  }
  if (!is_valid_coordinate(grid.origin.x) || !is_valid_coordinate(grid.origin.y) ||
      !std::isfinite(grid.cell_size) || grid.cell_size <= 0 ||
      !is_valid_coordinate(grid.origin.x + grid.cell_size * grid.width) ||
      !is_valid_coordinate(grid.origin.y + grid.cell_size * grid.height)) {
    return Status::invalid("grid: origin and extent must be finite and within 1e9, cell_size > 0");
  }
  impl_->grid = std::move(grid);
  impl_->layout_changed();
  return Status::success();
}

void NavWorld::clear_grid() {
  impl_->grid.reset();
  impl_->layout_changed();
}

ObstacleId NavWorld::Impl::insert(ObstacleDef obstacle) {
  std::uint32_t index;
  if (!free_slots.empty()) {
    index = free_slots.back();
    free_slots.pop_back();
  } else {
    index = static_cast<std::uint32_t>(slots.size());
    slots.emplace_back();
  }
  Slot& s = slots[index];
  set_shape(s, std::move(obstacle));
  s.alive = true;
  s.sequence = next_sequence++;
  return ObstacleId{(static_cast<std::uint64_t>(s.generation) << 32) | (index + 1u)};
}

void NavWorld::Impl::erase(ObstacleId id) {
  Slot& s = slots[id.index()];
  s.alive = false;
  s.def = ObstacleDef{};
  s.paths.clear();
  ++s.generation;  // old handles stay invalid for ever
  free_slots.push_back(id.index());
}

Status NavWorld::add_obstacle(ObstacleDef obstacle, ObstacleId* out) {
  if (Status st = validate_obstacle(obstacle, impl_->slots.size() - impl_->free_slots.size()); !st) return st;
  const ObstacleId id = impl_->insert(std::move(obstacle));
  impl_->changed();
  if (out) *out = id;
  return Status::success();
}

namespace {
Status not_live(ObstacleId id) {
  return Status::error(StatusCode::not_found, "obstacle handle " + std::to_string(id.value) + " is not live");
}
}  // namespace

Status NavWorld::remove_obstacle(ObstacleId id) {
  if (!impl_->slot_of(id)) return not_live(id);
  impl_->note_freed(impl_->slots[id.index()]);
  impl_->erase(id);
  impl_->grew();
  return Status::success();
}

Status NavWorld::move_obstacle(ObstacleId id, ObstacleDef new_shape) {
  Slot* s = impl_->slot_of(id);
  if (!s) return not_live(id);
  if (new_shape.id.empty()) new_shape.id = s->def.id;
  if (Status st = validate_obstacle(new_shape, id.index()); !st) return st;
  impl_->note_freed(*s);
  impl_->set_shape(*s, std::move(new_shape));
  impl_->grew();
  return Status::success();
}

Status NavWorld::apply_changes(std::span<const ObstacleChange> changes, std::vector<ObstacleId>* added) {
  // Validate everything first: handles live and not removed earlier in the
  // batch, shapes valid.
  std::vector<std::uint64_t> removed;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    const ObstacleChange& c = changes[i];
    const std::string where = "change " + std::to_string(i) + ": ";
    if (c.kind != ObstacleChange::Kind::add) {
      if (!impl_->slot_of(c.id) || std::find(removed.begin(), removed.end(), c.id.value) != removed.end())
        return Status::error(StatusCode::not_found, where + not_live(c.id).message);
      if (c.kind == ObstacleChange::Kind::remove) removed.push_back(c.id.value);
    }
    if (c.kind != ObstacleChange::Kind::remove) {
      if (Status st = validate_obstacle(c.shape, i); !st) return Status::error(st.code, where + st.message);
    }
  }
  std::vector<ObstacleId> ids;
  for (const ObstacleChange& c : changes) {
    switch (c.kind) {
      case ObstacleChange::Kind::add:
        ids.push_back(impl_->insert(c.shape));
        break;
      case ObstacleChange::Kind::remove:
        impl_->note_freed(impl_->slots[c.id.index()]);
        impl_->erase(c.id);
        break;
      case ObstacleChange::Kind::move: {
        Slot& s = impl_->slots[c.id.index()];
        impl_->note_freed(s);
        ObstacleDef shape = c.shape;
        if (shape.id.empty()) shape.id = s.def.id;
        impl_->set_shape(s, std::move(shape));
        break;
      }
    }
  }
  const bool only_additions = std::all_of(changes.begin(), changes.end(), [](const ObstacleChange& c) {
    return c.kind == ObstacleChange::Kind::add;
  });
  if (only_additions && !changes.empty()) impl_->changed();
  if (!only_additions) impl_->grew();
  if (added) *added = std::move(ids);
  return Status::success();
}

bool NavWorld::is_valid(ObstacleId id) const { return impl_->slot_of(id) != nullptr; }

const ObstacleDef* NavWorld::obstacle(ObstacleId id) const {
  const Slot* s = impl_->slot_of(id);
  return s ? &s->def : nullptr;
}

ObstacleId NavWorld::find_obstacle(std::string_view id) const {
  const Slot* best = nullptr;
  std::uint32_t best_index = 0;
  for (std::uint32_t i = 0; i < impl_->slots.size(); ++i) {
    const Slot& s = impl_->slots[i];
    if (s.alive && s.def.id == id && (!best || s.sequence < best->sequence)) {
      best = &s;
      best_index = i;
    }
  }
  if (!best) return {};
  return ObstacleId{(static_cast<std::uint64_t>(best->generation) << 32) | (best_index + 1u)};
}

std::size_t NavWorld::obstacle_count() const { return impl_->slots.size() - impl_->free_slots.size(); }

std::vector<ObstacleId> NavWorld::obstacle_ids() const {
  std::vector<std::pair<std::uint64_t, ObstacleId>> live;
  for (std::uint32_t i = 0; i < impl_->slots.size(); ++i) {
    const Slot& s = impl_->slots[i];
    if (s.alive)
      live.push_back({s.sequence, ObstacleId{(static_cast<std::uint64_t>(s.generation) << 32) | (i + 1u)}});
  }
  std::sort(live.begin(), live.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<ObstacleId> out;
  out.reserve(live.size());
  for (const auto& l : live) out.push_back(l.second);
  return out;
}

std::uint64_t NavWorld::version() const { return impl_->version; }

Status NavWorld::set_waypoints(std::vector<Vec2> waypoints) {
  if (Status st = validate_waypoints(waypoints); !st) return st;
  impl_->waypoints = std::move(waypoints);
  impl_->changed();
  return Status::success();
}

const std::vector<Vec2>& NavWorld::waypoints() const { return impl_->waypoints; }

Status NavWorld::roadmap(const RoadmapOptions& options, std::shared_ptr<const Roadmap>* out) {
  if (!std::isfinite(options.radius) || options.radius < 0 || options.radius > kMaxCoordinate) {
    return Status::invalid("radius must be finite, >= 0 and <= 1e9");
  }
  if (uses_cones(options.graph.kind) && options.graph.cones < 2) {
    return Status::invalid("graph " + to_string(options.graph) + ": the cone count must be at least 2");
  }
  const Impl::RoadmapEntry* previous = nullptr;
  for (const auto& e : impl_->roadmaps) {
    if (e.options.graph == options.graph && e.options.radius == options.radius &&
        e.options.method == options.method) {
      if (e.roadmap->world_version() == impl_->version) {
        *out = e.roadmap;
        return Status::success();
      }
      previous = &e;
    }
  }
  double space_ms = 0.0;
  auto space = impl_->free_space(options.radius, &space_ms);
  std::unique_ptr<Roadmap::Impl> rm;
  if (previous != nullptr && previous->layout == impl_->layout &&
      detail::can_update_incrementally(previous->roadmap->impl(), *space)) {
    // Only obstacles changed since the previous roadmap: carry it over. The
    // previous Roadmap is left as it was (queries holding it stay consistent).
    // At radius 0 the blocked region is the exact union of the obstacles:
    // the free region gained only what removed and moved obstacles covered.
    const detail::SpaceGrowth growth =
        impl_->growth_since(previous->roadmap->world_version(), options.radius);
    if (Status st = detail::update_roadmap(previous->roadmap->impl(), space, impl_->version,
                                           impl_->def.build_threads, &rm, growth);
        !st)
      return st;
  } else {
    const GraphKind kind = options.graph.kind;
    double axis_ms = 0.0;  // clearance roadmaps of a radius > 0 also use the free space of radius 0
    const Status built =
        kind == GraphKind::clearance
            ? detail::build_clearance_roadmap(space,
                                              options.radius > 0 ? impl_->free_space(0.0, &axis_ms) : space,
                                              options, impl_->version, impl_->def.clearance_spacing, &rm)
        : kind == GraphKind::gabriel || kind == GraphKind::rng
            ? detail::build_waypoint_roadmap(space, options, impl_->version, impl_->waypoints, &rm)
            : detail::build_roadmap(space, options, impl_->version, impl_->def.build_threads, &rm);
    if (!built) return built;
  }
  // Landmarks: repaired from the previous roadmap's after an incremental
  // update (local work), computed afresh after a full build.
  rm->stats.landmarks_ms =
      rm->stats.incremental && previous != nullptr
          ? detail::repair_landmarks(previous->roadmap->impl(), *rm)
          : detail::attach_landmarks(*rm, impl_->def.landmarks, impl_->def.build_threads);
  rm->stats.landmarks = rm->landmarks ? rm->landmarks->count : 0;
  rm->stats.graph_ms += rm->stats.landmarks_ms;
  rm->stats.free_space_ms = space_ms;
  auto roadmap = std::make_shared<const Roadmap>(std::move(rm));
  auto& list = impl_->roadmaps;
  list.erase(std::remove_if(list.begin(), list.end(),
                            [&](const Impl::RoadmapEntry& e) {
                              return e.options.graph == options.graph && e.options.radius == options.radius &&
                                     e.options.method == options.method;
                            }),
             list.end());
  list.push_back({options, roadmap, impl_->layout});
  *out = std::move(roadmap);
  return Status::success();
}

PathResult NavWorld::find_path(const PathQuery& query, const RoadmapOptions& options) {
  std::shared_ptr<const Roadmap> rm;
  if (Status st = roadmap(options, &rm); !st) {
    PathResult r;
    r.status = st.code;
    r.message = st.message;
    return r;
  }
  std::shared_ptr<const OffMeshLinks> links;
  if (Status st = impl_->links.joined(rm, &links); !st) {
    PathResult r;
    r.status = st.code;
    r.message = st.message;
    return r;
  }
  return navcore::find_path(*rm, links.get(), impl_->workspace, query);
}

Status NavWorld::add_offmesh_link(OffMeshLinkDef link, OffMeshLinkId* out) {
  return impl_->links.add(std::move(link), out);
}
Status NavWorld::remove_offmesh_link(OffMeshLinkId id) { return impl_->links.remove(id); }
Status NavWorld::set_offmesh_link_enabled(OffMeshLinkId id, bool enabled) {
  return impl_->links.set_enabled(id, enabled);
}
bool NavWorld::is_valid(OffMeshLinkId id) const { return impl_->links.get(id) != nullptr; }
const OffMeshLinkDef* NavWorld::offmesh_link(OffMeshLinkId id) const { return impl_->links.get(id); }
OffMeshLinkId NavWorld::find_offmesh_link(std::string_view id) const { return impl_->links.find(id); }
std::size_t NavWorld::offmesh_link_count() const { return impl_->links.count(); }
std::uint64_t NavWorld::links_version() const { return impl_->links.version(); }
Status NavWorld::offmesh_links(const std::shared_ptr<const Roadmap>& roadmap,
                               std::shared_ptr<const OffMeshLinks>* out) {
  return impl_->links.joined(roadmap, out);
}

}  // namespace navcore
