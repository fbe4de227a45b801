// test_space_patch.cpp: a free space patched from the previous one
// (free_space_patch.cpp) equals the one a fresh world builds, and a patched
// triangulation (mesh_patch.cpp) is a valid constrained triangulation of it
// that sees exactly what a built one sees. Edit runs: crates added, moved
// and removed on grid maps (touching walls and each other on lattice points,
// so T-junctions come and go) and in polygon scenes, bounded and not, at
// radius 0 and 0.3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <tuple>

#include "expansion.h"
#include "free_space.h"
#include "grid_union.h"
#include "incremental.h"
#include "navcore/navcore.h"
#include "random_scenes.h"
#include "roadmap_impl.h"

namespace navcore {
namespace {

using detail::FreeSpace;
using detail::IPoint;

// Arrays that do not depend on the order the union lists its rings in:
// locations (sorted by point) with their wedges and hulls, and the edges as
// a sorted list of point pairs.
void expect_same_space(const FreeSpace& a, const FreeSpace& b, const std::string& where) {
  ASSERT_EQ(a.locations().size(), b.locations().size()) << where;
  for (std::size_t i = 0; i < a.locations().size(); ++i) {
    const auto& x = a.locations()[i];
    const auto& y = b.locations()[i];
    ASSERT_TRUE(x.p == y.p) << where << " location " << i;
    ASSERT_EQ(x.hull, y.hull) << where << " location " << i;
    ASSERT_EQ(x.wedge_count, y.wedge_count) << where << " location " << i;
    if (x.hull != detail::HullKind::none) {
      EXPECT_TRUE(x.hull_start == y.hull_start && x.hull_end == y.hull_end) << where << " location " << i;
    }
    for (std::uint32_t k = 0; k < x.wedge_count; ++k) {
      const auto& wx = a.wedges()[x.first_wedge + k];
      const auto& wy = b.wedges()[y.first_wedge + k];
      EXPECT_TRUE(wx.r1 == wy.r1 && wx.r2 == wy.r2) << where << " location " << i << " wedge " << k;
    }
  }
  auto edge_points = [](const FreeSpace& fs) {
    std::vector<std::tuple<detail::i64, detail::i64, detail::i64, detail::i64>> out;
    for (std::uint32_t e = 0; e < fs.edges().size(); ++e)
      out.emplace_back(fs.edge_from(e).x, fs.edge_from(e).y, fs.edge_to(e).x, fs.edge_to(e).y);
    std::sort(out.begin(), out.end());
    return out;
  };
  EXPECT_EQ(edge_points(a), edge_points(b)) << where;
  for (std::uint32_t l = 0; l < a.locations().size(); ++l)
    EXPECT_EQ(a.incident_edges(l).size(), b.incident_edges(l).size()) << where << " location " << l;
  auto ring_set = [](const FreeSpace& fs) {
    std::multiset<std::vector<std::pair<detail::i64, detail::i64>>> out;
    for (const auto& r : fs.rings()) {
      std::vector<std::pair<detail::i64, detail::i64>> v;
      for (const IPoint& p : r) v.emplace_back(p.x, p.y);
      // A union may start a ring anywhere: start at its smallest vertex.
      std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
      out.insert(v);
    }
    return out;
  };
  EXPECT_EQ(ring_set(a), ring_set(b)) << where;
  // Queries through the edge grid (kept in the old layout when patched).
  std::mt19937 rng(5);
  for (int k = 0; k < 200 && !a.locations().empty(); ++k) {
    const IPoint p = a.locations()[rng() % a.locations().size()].p;
    const IPoint q = a.locations()[rng() % a.locations().size()].p;
    EXPECT_EQ(a.segment_interior_clear(p, q), b.segment_interior_clear(p, q)) << where;
    EXPECT_EQ(a.segment_interior_clear(p, q), a.segment_interior_clear_naive(p, q)) << where;
  }
}

// The triangulation's own invariants, read through its public queries: the
// point location agrees with crossing parity, and every point sees the same
// nodes as through the built mesh of the fresh space.
void expect_mesh_sees_the_same(const FreeSpace& patched, const FreeSpace& built, std::mt19937& rng, double lo,
                               double hi, const std::string& where) {
  ASSERT_NE(patched.mesh(), nullptr) << where;
  ASSERT_NE(built.mesh(), nullptr) << where;
  std::uniform_real_distribution<double> coord(lo, hi);
  detail::VisibilityMesh::Scratch s1, s2;
  int free_points = 0;
  for (int k = 0; k < 150; ++k) {
    const Vec2 w{coord(rng), coord(rng)};
    const IPoint q = detail::to_fixed(w);
    const detail::PointContext c = patched.classify(q);
    if (c.kind == detail::PointContext::Kind::free || c.kind == detail::PointContext::Kind::blocked) {
      const int mesh_says = patched.mesh()->blocked_at(q);
      if (mesh_says >= 0) {
        EXPECT_EQ(mesh_says == 1, patched.point_blocked_by_parity(q)) << where;
      }
    }
    if (c.kind != detail::PointContext::Kind::free) continue;
    ++free_points;
    std::vector<std::uint32_t> a, b;
    patched.mesh()->visible_nodes(patched, q, s1, a);
    built.mesh()->visible_nodes(built, q, s2, b);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << where << " from (" << w.x << ", " << w.y << ")";
  }
  EXPECT_GT(free_points, 10) << where;
}

ObstacleDef crate(double x, double y, double w, double h) {
  return ObstacleDef::make_polygon("crate", {{x, y}, {x + w, y}, {x + w, y + h}, {x, y + h}});
}

struct EditCounts {
  int steps = 0;
  int patched_spaces = 0;
  int patched_meshes = 0;
  int diffs_from_patch = 0;             // steps whose diff came from the patch's record
  std::uint32_t most_hint_patches = 0;  // the longest run of patches that carried the hints over
};

// One edit run in `world` (its grid / boundary set by the caller, applied
// again to each fresh twin by `setup`).
template <class Setup>
void edit_run(NavWorld& world, const Setup& setup, std::mt19937& rng, double extent, double radius,
              const std::string& name, EditCounts* run, int steps = 30) {
  RoadmapOptions options;
  options.radius = radius;
  std::vector<ObstacleId> live;
  std::vector<ObstacleDef> defs;
  std::shared_ptr<const Roadmap> rm;
  ASSERT_TRUE(world.roadmap(options, &rm));
  for (int step = 0; step < steps; ++step) {
    const int op = live.empty() ? 0 : static_cast<int>(rng() % 3);
    // Lattice positions and sizes: crates touch walls and each other.
    const double x = static_cast<double>(rng() % static_cast<unsigned>(extent - 2));
    const double y = static_cast<double>(rng() % static_cast<unsigned>(extent - 2));
    const double w = rng() % 4 == 0 ? 0.5 : 1.0 + static_cast<double>(rng() % 2);
    const double h = rng() % 4 == 0 ? 0.5 : 1.0 + static_cast<double>(rng() % 2);
    if (op == 0) {
      ObstacleId id;
      defs.push_back(crate(x, y, w, h));
      ASSERT_TRUE(world.add_obstacle(defs.back(), &id));
      live.push_back(id);
    } else if (op == 1) {
      const std::size_t k = rng() % live.size();
      defs[k] = crate(x, y, w, h);
      ASSERT_TRUE(world.move_obstacle(live[k], defs[k]));
    } else {
      const std::size_t k = rng() % live.size();
      ASSERT_TRUE(world.remove_obstacle(live[k]));
      live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
      defs.erase(defs.begin() + static_cast<std::ptrdiff_t>(k));
    }
    const std::shared_ptr<const FreeSpace> before = rm->impl().space;
    ASSERT_TRUE(world.roadmap(options, &rm));
    NavWorld fresh;
    setup(fresh);
    for (const auto& d : defs) ASSERT_TRUE(fresh.add_obstacle(d));
    std::shared_ptr<const Roadmap> fresh_rm;
    ASSERT_TRUE(fresh.roadmap(options, &fresh_rm));
    const FreeSpace& patched = *rm->impl().space;
    const FreeSpace& built = *fresh_rm->impl().space;
    const std::string where = name + " step " + std::to_string(step);
    ASSERT_FALSE(built.patched()) << where;
    expect_same_space(patched, built, where);
    expect_mesh_sees_the_same(patched, built, rng, -0.5, extent + 0.5, where);
    // The patched space's ring boxes and hulls are its rings' boxes and hulls.
    ASSERT_TRUE(patched.ring_boxes_are_fresh()) << where;
    ASSERT_TRUE(patched.ring_hulls_are_fresh()) << where;
    // A patched mesh's vertex index is the one its triangles give.
    if (patched.mesh()) {
      ASSERT_TRUE(patched.mesh()->vertex_index_is_fresh(patched.locations())) << where;
      // Its point-location hints, carried over, still name its triangles.
      ASSERT_TRUE(patched.mesh()->hints_are_valid()) << where;
      ASSERT_LE(patched.mesh()->hints_patched(), 31u) << where;  // made again every 32 patches
      run->most_hint_patches = std::max(run->most_hint_patches, patched.mesh()->hints_patched());
    }
    // The diff an update reads from the patch equals the one by points.
    {
      const detail::FreeSpaceDiff got = detail::diff_free_spaces(*before, patched);
      const detail::FreeSpaceDiff want = detail::diff_free_spaces_by_points(*before, patched);
      ASSERT_EQ(got.loc_new_of_old, want.loc_new_of_old) << where;
      ASSERT_EQ(got.loc1_unchanged, want.loc1_unchanged) << where;
      ASSERT_EQ(got.changed_items, want.changed_items) << where;
      ASSERT_EQ(got.boxes.size(), want.boxes.size()) << where;
      for (std::size_t b = 0; b < got.boxes.size(); ++b) {
        ASSERT_TRUE(got.boxes[b].x0 == want.boxes[b].x0 && got.boxes[b].y0 == want.boxes[b].y0 &&
                    got.boxes[b].x1 == want.boxes[b].x1 && got.boxes[b].y1 == want.boxes[b].y1)
            << where << " box " << b;
      }
      run->diffs_from_patch += patched.patched_from() == before->serial() ? 1 : 0;
    }
    ++run->steps;
    run->patched_spaces += patched.patched() ? 1 : 0;
    run->patched_meshes += patched.mesh() && patched.mesh()->patched() ? 1 : 0;
  }
}

// Edit runs on `grids` random grids of the given density at one agent
// radius. Most edits must have taken the patch path (a run that always fell
// back to a build would test nothing). A crate touching the walls around the
// frame changes that whole outline, a change too large to patch.
void grid_edit_runs(std::uint32_t seed, int grids, double density, double radius, int steps,
                    const std::string& name) {
  std::mt19937 rng(seed);
  EditCounts run;
  for (int g = 0; g < grids; ++g) {
    const GridMap grid = test::random_grid(rng, 24, 20, density);
    auto setup = [&](NavWorld& w) { ASSERT_TRUE(w.set_grid(grid)); };
    NavWorld world;
    setup(world);
    edit_run(world, setup, rng, 20.0, radius, name + " " + std::to_string(g), &run, steps);
  }
  EXPECT_GT(run.patched_spaces, run.steps / 2) << run.steps;
  EXPECT_GT(run.patched_meshes, run.steps / 2) << run.steps;
  EXPECT_GT(run.diffs_from_patch, run.steps / 2) << run.steps;
  EXPECT_GT(run.most_hint_patches, 3u);
  std::printf("%s runs: %d steps, %d spaces and %d meshes patched\n", name.c_str(), run.steps,
              run.patched_spaces, run.patched_meshes);
}

TEST(SpacePatch, GridEditRunsEqualFreshWorlds) { grid_edit_runs(21, 6, 0.12, 0.0, 30, "grid"); }

TEST(SpacePatch, InflatedGridEditRunsEqualFreshWorlds) {
  grid_edit_runs(23, 3, 0.10, 0.3, 10, "inflated grid");
}

// The grid's kept union inflated once and the obstacles inflated on their
// own are the inflation of everything: a point closer than the radius to a
// blocked cell, a crate or the outside of the grid is blocked, one farther
// than the radius plus the arc tolerance (and a margin) is free.
TEST(SpacePatch, InflatedGridUnionIsTheInflationOfEverything) {
  std::mt19937 rng(24);
  const double radius = 0.35, tolerance = WorldDef{}.arc_tolerance;
  for (int seed = 0; seed < 4; ++seed) {
    const GridMap grid = test::random_grid(rng, 16, 14, 0.12);
    NavWorld world;
    ASSERT_TRUE(world.set_grid(grid));
    RoadmapOptions options;
    options.radius = radius;
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap(options, &rm));  // the grid's union, kept
    std::vector<std::vector<Vec2>> crates;
    for (int k = 0; k < 4; ++k) {
      const double x = 1.0 + static_cast<double>(rng() % 13) + 0.25,
                   y = 1.0 + static_cast<double>(rng() % 11);
      crates.push_back({{x, y}, {x + 0.7, y}, {x + 0.7, y + 0.6}, {x, y + 0.6}});
      ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("crate", crates.back())));
    }
    ASSERT_TRUE(world.roadmap(options, &rm));
    auto box_distance = [](Vec2 p, double x0, double y0, double x1, double y1) {
      const double dx = std::max({x0 - p.x, 0.0, p.x - x1}), dy = std::max({y0 - p.y, 0.0, p.y - y1});
      return std::hypot(dx, dy);
    };
    std::uniform_real_distribution<double> px(0.0, grid.width), py(0.0, grid.height);
    int near = 0, far = 0;
    for (int k = 0; k < 3000; ++k) {
      const Vec2 p{px(rng), py(rng)};
      // Outside the grid rectangle counts as blocked.
      double d = std::min({p.x, p.y, grid.width - p.x, grid.height - p.y});
      for (int cy = 0; cy < grid.height; ++cy) {
        for (int cx = 0; cx < grid.width; ++cx) {
          if (grid.blocked[static_cast<std::size_t>(cy * grid.width + cx)])
            d = std::min(d, box_distance(p, cx, cy, cx + 1, cy + 1));
        }
      }
      for (const auto& c : crates) d = std::min(d, box_distance(p, c[0].x, c[0].y, c[2].x, c[2].y));
      if (d < radius - 1e-6) {
        ++near;
        EXPECT_TRUE(rm->is_blocked(p)) << "seed " << seed << " (" << p.x << ", " << p.y << ") at " << d;
      } else if (d > radius + tolerance + 1e-6) {
        ++far;
        EXPECT_FALSE(rm->is_blocked(p)) << "seed " << seed << " (" << p.x << ", " << p.y << ") at " << d;
      }
    }
    EXPECT_GT(near, 300);
    EXPECT_GT(far, 300);
  }
}

TEST(SpacePatch, PolygonEditRunsEqualFreshWorlds) {
  std::mt19937 rng(22);
  EditCounts run;
  for (int scene = 0; scene < 8; ++scene) {
    const bool bounded = scene % 2 == 0;
    const double radius = scene % 4 < 2 ? 0.0 : 0.3;
    std::vector<ObstacleDef> walls;
    for (int k = 0; k < 10; ++k) {
      const double x = static_cast<double>(rng() % 20), y = static_cast<double>(rng() % 20);
      walls.push_back(
          crate(x, y, 1.0 + static_cast<double>(rng() % 4), 1.0 + static_cast<double>(rng() % 4)));
    }
    auto setup = [&](NavWorld& w) {
      if (bounded) {
        ASSERT_TRUE(w.set_boundary({{-1, -1}, {25, -1}, {25, 25}, {-1, 25}}));
      }
      for (const auto& d : walls) ASSERT_TRUE(w.add_obstacle(d));
    };
    NavWorld world;
    setup(world);
    edit_run(world, setup, rng, 24.0, radius, "scene " + std::to_string(scene), &run);
  }
  EXPECT_GT(run.patched_spaces, run.steps / 2) << run.steps;
  EXPECT_GT(run.patched_meshes, run.steps / 2) << run.steps;
  EXPECT_GT(run.diffs_from_patch, run.steps / 2) << run.steps;
  std::printf("polygon runs: %d steps, %d spaces and %d meshes patched\n", run.steps, run.patched_spaces,
              run.patched_meshes);
}

// A T-junction far from the change on an edge the change box meets: a
// triangle touches a long diagonal wall at one point (a location inside the
// wall's edge), and a crate whose bounding box crosses that edge (the crate
// itself stays clear of it) comes, moves and goes. The wall's edge is split
// again each time, and its far T-junction must be found again.
TEST(SpacePatch, FarTJunctionOnAnEdgeTheChangeBoxMeets) {
  for (const bool bounded : {false, true}) {
    auto setup = [&](NavWorld& w) {
      if (bounded) {
        ASSERT_TRUE(w.set_boundary({{-5, -5}, {30, -5}, {30, 30}, {-5, 30}}));
      }
      ASSERT_TRUE(w.add_obstacle(ObstacleDef::make_polygon("wall", {{0, 0}, {1, 0}, {21, 20}, {20, 20}})));
      ASSERT_TRUE(w.add_obstacle(ObstacleDef::make_polygon("touching", {{10, 10}, {8, 13}, {6, 11}})));
    };
    const std::vector<std::vector<Vec2>> crates = {{{15, 17}, {17, 18.5}, {14, 16.2}},
                                                   {{15.5, 17.2}, {17.5, 18.7}, {14.5, 16.4}},
                                                   {{4, 6}, {6, 7.5}, {3, 5.2}}};
    NavWorld world;
    setup(world);
    std::shared_ptr<const Roadmap> rm;
    ASSERT_TRUE(world.roadmap({}, &rm));
    ObstacleId id;
    for (std::size_t k = 0; k <= crates.size(); ++k) {
      if (k == 0) {
        ASSERT_TRUE(world.add_obstacle(ObstacleDef::make_polygon("crate", crates[0]), &id));
      } else if (k < crates.size()) {
        ASSERT_TRUE(world.move_obstacle(id, ObstacleDef::make_polygon("crate", crates[k])));
      } else {
        ASSERT_TRUE(world.remove_obstacle(id));
      }
      ASSERT_TRUE(world.roadmap({}, &rm));
      NavWorld fresh;
      setup(fresh);
      if (k < crates.size()) {
        ASSERT_TRUE(fresh.add_obstacle(ObstacleDef::make_polygon("crate", crates[k])));
      }
      std::shared_ptr<const Roadmap> fresh_rm;
      ASSERT_TRUE(fresh.roadmap({}, &fresh_rm));
      const std::string where = std::string(bounded ? "bounded" : "open") + " edit " + std::to_string(k);
      EXPECT_TRUE(rm->impl().space->patched()) << where;
      // The T-junction is there: the wall's edge is split at (10, 10).
      const std::int64_t junction = rm->impl().space->find_location(detail::to_fixed(Vec2{10, 10}));
      ASSERT_GE(junction, 0) << where;
      EXPECT_EQ(rm->impl().space->incident_edges(static_cast<std::uint32_t>(junction)).size(), 4u) << where;
      expect_same_space(*rm->impl().space, *fresh_rm->impl().space, where);
    }
  }
}

// The group-by-group union (PolygonUnion) against its brute-force twin: one
// Clipper union of everything, one inflation, one difference with the
// outline. The two ring sets build the same free space.
TEST(PolygonUnion, EqualsOneUnionOfEverything) {
  std::mt19937 rng(31);
  const double scale = kFixedPointScale;
  for (int scene = 0; scene < 40; ++scene) {
    const bool bounded = scene % 2 == 0;
    const double delta = scene % 4 < 2 ? 0.0 : 0.3 * scale + 2.0;
    const double tolerance = 0.01 * scale / 2.5;
    std::vector<ClipperLib::Paths> obstacles;
    const int count = 5 + static_cast<int>(rng() % 30);
    for (int k = 0; k < count; ++k) {
      // Lattice boxes and triangles: overlapping, touching, at the outline.
      const auto x = static_cast<ClipperLib::cInt>(rng() % 24) - 2,
                 y = static_cast<ClipperLib::cInt>(rng() % 24) - 2;
      const auto w = 1 + static_cast<ClipperLib::cInt>(rng() % 4),
                 h = 1 + static_cast<ClipperLib::cInt>(rng() % 4);
      const auto u = static_cast<ClipperLib::cInt>(scale);
      if (rng() % 3 == 0) {
        obstacles.push_back({{{x * u, y * u}, {(x + w) * u, y * u}, {x * u, (y + h) * u}}});
      } else {
        obstacles.push_back(
            {{{x * u, y * u}, {(x + w) * u, y * u}, {(x + w) * u, (y + h) * u}, {x * u, (y + h) * u}}});
      }
    }
    const auto u = static_cast<ClipperLib::cInt>(scale);
    const ClipperLib::Path outline{{0, 0}, {20 * u, 0}, {20 * u, 20 * u}, {0, 20 * u}};
    detail::PolygonUnion grouped;
    std::vector<detail::PolygonUnion::Obstacle> inputs;
    for (const auto& o : obstacles) inputs.push_back({&o, detail::paths_hash(o)});
    const auto grouped_rings = grouped.rings(inputs, delta, tolerance, bounded ? &outline : nullptr);

    ClipperLib::Paths all, merged;
    for (const auto& o : obstacles) all.insert(all.end(), o.begin(), o.end());
    ClipperLib::Clipper c;
    c.StrictlySimple(true);
    c.AddPaths(all, ClipperLib::ptSubject, true);
    c.Execute(ClipperLib::ctUnion, merged, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    if (delta > 0) merged = detail::round_offset(merged, delta, tolerance);
    std::vector<std::vector<IPoint>> twin_rings;
    if (bounded) {
      ClipperLib::Paths walkable{outline}, free_region;
      if (delta > 0) walkable = detail::round_offset(walkable, -delta, tolerance);
      ClipperLib::Clipper d;
      d.StrictlySimple(true);
      d.AddPaths(walkable, ClipperLib::ptSubject, true);
      d.AddPaths(merged, ClipperLib::ptClip, true);
      d.Execute(ClipperLib::ctDifference, free_region, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      detail::append_rings(free_region, true, twin_rings);
    } else {
      detail::append_rings(merged, false, twin_rings);
    }
    FreeSpace a, b;
    a.build(grouped_rings, bounded);
    b.build(twin_rings, bounded);
    expect_same_space(a, b, "scene " + std::to_string(scene));
  }
}

// Edit runs through one PolygonUnion, with keys and revisions as the world
// gives them (so most calls take the shortcut between calls), against a
// fresh union of the same obstacles at every step. A ring said to be at a
// position of the last output is that ring there, and the free space patched
// with these origins equals one built from scratch.
TEST(PolygonUnion, EditRunsEqualFreshUnions) {
  std::mt19937 rng(77);
  const double scale = kFixedPointScale;
  const auto u = static_cast<ClipperLib::cInt>(scale);
  const ClipperLib::Path outline{{0, 0}, {30 * u, 0}, {30 * u, 30 * u}, {0, 30 * u}};
  auto random_obstacle = [&]() -> ClipperLib::Paths {
    // Lattice boxes and triangles: overlapping, touching, at the outline.
    const auto x = static_cast<ClipperLib::cInt>(rng() % 34) - 2,
               y = static_cast<ClipperLib::cInt>(rng() % 34) - 2;
    const auto w = 1 + static_cast<ClipperLib::cInt>(rng() % 3),
               h = 1 + static_cast<ClipperLib::cInt>(rng() % 3);
    if (rng() % 3 == 0) return {{{x * u, y * u}, {(x + w) * u, y * u}, {x * u, (y + h) * u}}};
    return {{{x * u, y * u}, {(x + w) * u, y * u}, {(x + w) * u, (y + h) * u}, {x * u, (y + h) * u}}};
  };
  auto ring_set = [](const std::vector<std::vector<IPoint>>& rings) {
    std::multiset<std::vector<std::pair<detail::i64, detail::i64>>> out;
    for (const auto& r : rings) {
      std::vector<std::pair<detail::i64, detail::i64>> v;
      for (const IPoint& p : r) v.emplace_back(p.x, p.y);
      std::rotate(v.begin(), std::min_element(v.begin(), v.end()), v.end());
      out.insert(v);
    }
    return out;
  };
  struct Slot {
    ClipperLib::Paths paths;
    std::uint64_t hash = 0, revision = 0;
    bool alive = false;
  };
  int steps = 0, shortcuts = 0, kept_rings = 0, patched = 0;
  for (int scene = 0; scene < 8; ++scene) {
    const bool bounded = scene % 2 == 0;
    const double delta = scene % 4 < 2 ? 0.0 : 0.3 * scale + 2.0;
    const double tolerance = 0.01 * scale / 2.5;
    std::vector<Slot> slots(60);  // never resized: the union reads the paths where they are
    std::uint64_t next_revision = 1;
    auto set = [&](Slot& s, ClipperLib::Paths paths) {
      s.paths = std::move(paths);
      s.hash = detail::paths_hash(s.paths);
      s.revision = next_revision++;
      s.alive = true;
    };
    for (int k = 0; k < 30; ++k) set(slots[static_cast<std::size_t>(k) * 2], random_obstacle());
    detail::PolygonUnion grouped;
    std::shared_ptr<FreeSpace> space;
    std::vector<std::vector<IPoint>> last_output;
    for (int step = 0; step < 60; ++step) {
      // One or two edits; now and then more than the shortcut takes.
      const int edits = step == 0 ? 0 : step % 10 == 9 ? 12 : 1 + static_cast<int>(rng() % 2);
      for (int e = 0; e < edits; ++e) {
        Slot& s = slots[rng() % slots.size()];
        const auto what = rng() % 3;
        if (!s.alive || what == 0) {
          set(s, random_obstacle());  // added, or moved anywhere
        } else if (what == 1) {
          s.alive = false;
        } else {
          ClipperLib::Paths moved = s.paths;  // moved by a unit: groups merge and split
          for (auto& path : moved) {
            for (auto& q : path) q.X += u;
          }
          set(s, std::move(moved));
        }
      }
      std::vector<detail::PolygonUnion::Obstacle> inputs;
      for (std::size_t i = 0; i < slots.size(); ++i) {
        if (slots[i].alive) inputs.push_back({&slots[i].paths, slots[i].hash, nullptr, i, slots[i].revision});
      }
      const std::string where = "scene " + std::to_string(scene) + " step " + std::to_string(step);
      auto& rings = grouped.rings(inputs, delta, tolerance, bounded ? &outline : nullptr);
      ++steps;
      shortcuts += grouped.updated_in_place() ? 1 : 0;
      detail::PolygonUnion fresh;
      const std::vector<std::vector<IPoint>> fresh_rings =
          fresh.rings(inputs, delta, tolerance, bounded ? &outline : nullptr);
      ASSERT_EQ(ring_set(rings), ring_set(fresh_rings)) << where;
      const auto positions = grouped.previous_positions();
      ASSERT_EQ(positions.size(), rings.size()) << where;
      for (std::size_t r = 0; r < rings.size(); ++r) {
        if (positions[r] == kNoIndex) continue;
        ASSERT_LT(positions[r], last_output.size()) << where;
        EXPECT_TRUE(rings[r] == last_output[positions[r]]) << where << " ring " << r;
        ++kept_rings;
      }
      last_output = rings;  // (the free space below simplifies them in place)
      auto next = std::make_shared<FreeSpace>();
      const detail::RingOrigins origins{grouped.serial(), grouped.previous_serial(), positions};
      next->build_reusing(rings, bounded, space.get(), nullptr, &origins);
      patched += next->patched() ? 1 : 0;
      FreeSpace built;
      built.build(fresh_rings, bounded);
      expect_same_space(*next, built, where);
      space = next;
    }
  }
  // The shortcut and the origins were used (else the runs prove little).
  EXPECT_GT(shortcuts, steps / 2);
  EXPECT_GT(kept_rings, 20 * steps);
  EXPECT_GT(patched, steps / 2);
}

// Ring origins count positions in the maker's output, rings that simplify to
// nothing included: a position maps to the ring the old space made of it,
// through a patch and through a patch that gave up and built.
TEST(SpacePatch, RingOriginsCountRingsThatSimplifiedToNothing) {
  const detail::i64 u = 1000;
  auto square = [&](detail::i64 x, detail::i64 y, detail::i64 side) {
    return std::vector<IPoint>{
        {x * u, y * u}, {(x + side) * u, y * u}, {(x + side) * u, (y + side) * u}, {x * u, (y + side) * u}};
  };
  auto collinear = [&](detail::i64 y) { return std::vector<IPoint>{{0, y * u}, {u, y * u}, {2 * u, y * u}}; };
  // Many vertices: a change of more than a quarter, so the patch builds.
  std::vector<IPoint> many;
  for (int i = 0; i < 120; ++i) {
    const double a = 2.0 * 3.141592653589793 * i / 120.0;
    many.push_back({static_cast<detail::i64>(std::llround((80.0 + 6.0 * std::cos(a)) * u)),
                    static_cast<detail::i64>(std::llround((40.0 + 6.0 * std::sin(a)) * u))});
  }
  const std::vector<IPoint> a = square(10, 10, 4), b = square(30, 10, 4), d = square(50, 30, 3);
  auto step = [&](std::vector<std::vector<IPoint>> rings, std::vector<std::uint32_t> positions,
                  std::uint64_t serial, const FreeSpace* previous, const std::string& where) {
    auto fs = std::make_shared<FreeSpace>();
    const detail::RingOrigins origins{serial, serial - 1, positions};
    std::vector<std::vector<IPoint>> given = rings;
    fs->build_reusing(given, false, previous, nullptr, &origins);
    FreeSpace built;
    built.build(rings, false);
    expect_same_space(*fs, built, where);
    return fs;
  };
  const std::uint32_t none = kNoIndex;
  const auto s0 = step({collinear(0), a, b}, {none, none, none}, 1001, nullptr, "first");
  // b and a swap places behind a new ring that simplifies to nothing; the
  // big new ring makes the patch give up.
  const auto s1 = step({collinear(1), b, a, many}, {none, 2, 1, none}, 1002, s0.get(), "second");
  EXPECT_FALSE(s1->patched());
  // a (position 2 above), the empty ring (0) and the big ring (3) are kept,
  // b goes, d comes.
  const auto s2 = step({a, collinear(1), many, d}, {2, 0, 3, none}, 1003, s1.get(), "third");
  EXPECT_TRUE(s2->patched());
  const auto s3 = step({d, collinear(2), a, many}, {3, none, 0, 2}, 1004, s2.get(), "fourth");
  EXPECT_TRUE(s3->patched());
  // Made from another output than the one before (s2, not s3): the
  // positions say nothing about it.
  const auto s4 = step({a, many, b}, {2, 3, none}, 1005, s2.get(), "fifth");
  EXPECT_TRUE(s4->patched());
}

}  // namespace
}  // namespace navcore
