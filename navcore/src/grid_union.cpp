// grid_union.cpp: the local union of a grid layer and polygon obstacles
// (see grid_union.h).
#include "grid_union.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <numeric>

#include "grid_trace.h"
#include "navcore/delaunay.h"  // kNoIndex

namespace navcore::detail {

namespace {

using ClipperLib::IntPoint;
using ClipperLib::Path;
using ClipperLib::Paths;

bool path_less(const Path& a, const Path& b) {
  return std::lexicographical_compare(
      a.begin(), a.end(), b.begin(), b.end(),
      [](const IntPoint& p, const IntPoint& q) { return p.X < q.X || (p.X == q.X && p.Y < q.Y); });
}

bool same_path(const Path& a, const Path& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k].X != b[k].X || a[k].Y != b[k].Y) return false;
  }
  return true;
}

bool same_paths(const Paths& a, const Paths& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same_path(a[i], b[i])) return false;
  }
  return true;
}

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Unites in `sets` every two of `items` (indices into `boxes`) whose boxes
// overlap, by a sweep in x; `items` comes back in order of the boxes' x0.
void unite_overlapping(const std::vector<ClipBox>& boxes, std::vector<std::uint32_t>& items,
                       UnionFind& sets) {
  std::sort(items.begin(), items.end(),
            [&](std::uint32_t a, std::uint32_t b) { return boxes[a].x0 < boxes[b].x0; });
  std::vector<std::uint32_t> active;
  for (std::uint32_t i : items) {
    active.erase(std::remove_if(active.begin(), active.end(),
                                [&](std::uint32_t a) { return boxes[a].x1 < boxes[i].x0; }),
                 active.end());
    for (std::uint32_t a : active) {
      if (boxes[a].overlaps(boxes[i])) sets.unite(a, i);
    }
    active.push_back(i);
  }
}

}  // namespace

bool paths_box(const Paths& paths, ClipBox* box) {
  bool any = false;
  for (const Path& path : paths) {
    for (const IntPoint& q : path) {
      if (!any) *box = {q.X, q.Y, q.X, q.Y};
      any = true;
      *box = {std::min(box->x0, q.X), std::min(box->y0, q.Y), std::max(box->x1, q.X), std::max(box->y1, q.Y)};
    }
  }
  return any;
}

std::uint64_t paths_hash(const Paths& paths) {
  std::uint64_t h = 1469598103934665603ull ^ paths.size();
  for (const Path& p : paths) {
    h = hash_step(h, static_cast<std::int64_t>(p.size()));
    for (const IntPoint& q : p) h = hash_step(hash_step(h, q.X), q.Y);
  }
  return h;
}

void GridUnion::build(const GridMap& grid, i64 unit, IPoint origin, double delta, double chord_tolerance) {
  grid_ = grid;
  unit_ = unit;
  origin_ = origin;
  width_ = unit * grid.width;
  height_ = unit * grid.height;
  previous_.clear();
  Paths in;
  for (const auto& r : trace_grid_rings(grid, false, unit, origin)) {
    Path path;
    path.reserve(r.size());
    for (const auto& q : r) path.emplace_back(q.x, q.y);
    in.push_back(std::move(path));  // blocked on the left: outer rings positive, holes negative
  }
  // The frame: a rectangle one cell beyond G with G as its hole.
  const i64 x0 = origin.x, y0 = origin.y, x1 = x0 + width_, y1 = y0 + height_, m = unit;
  in.push_back({{x0 - m, y0 - m}, {x1 + m, y0 - m}, {x1 + m, y1 + m}, {x0 - m, y1 + m}});
  in.push_back({{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}});
  {
    ClipperLib::Clipper c;
    c.StrictlySimple(true);
    c.AddPaths(in, ClipperLib::ptSubject, true);
    c.Execute(ClipperLib::ctUnion, rings_, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  }
  // An agent radius: the union inflated once; obstacles come inflated too
  // (rings_with), and (A u B) + disk = (A + disk) u (B + disk).
  if (delta > 0) rings_ = round_offset(rings_, delta, chord_tolerance);
  find_nesting();
  // Edge buckets over the frame, about one edge per bucket.
  std::size_t edges = 0;
  for (const auto& r : rings_) edges += r.size();
  bucket_x0_ = x0 - m;
  bucket_y0_ = y0 - m;
  const double w = static_cast<double>(width_ + 2 * m), h = static_cast<double>(height_ + 2 * m);
  const double side = std::max({std::sqrt(w * h / static_cast<double>(std::max<std::size_t>(edges, 1))),
                                std::max(w, h) / 1024.0, static_cast<double>(unit)});
  bucket_ = std::max<i64>(1, static_cast<i64>(side));
  bucket_cols_ = static_cast<int>((width_ + 2 * m) / bucket_) + 1;
  bucket_rows_ = static_cast<int>((height_ + 2 * m) / bucket_) + 1;
  const std::size_t cells = static_cast<std::size_t>(bucket_cols_) * static_cast<std::size_t>(bucket_rows_);
  auto col = [&](i64 x) {
    return static_cast<int>(std::clamp<i64>((x - bucket_x0_) / bucket_, 0, bucket_cols_ - 1));
  };
  auto row = [&](i64 y) {
    return static_cast<int>(std::clamp<i64>((y - bucket_y0_) / bucket_, 0, bucket_rows_ - 1));
  };
  auto each_cell = [&](const IntPoint& a, const IntPoint& b, auto&& f) {
    for (int r = row(std::min(a.Y, b.Y)); r <= row(std::max(a.Y, b.Y)); ++r)
      for (int c = col(std::min(a.X, b.X)); c <= col(std::max(a.X, b.X)); ++c)
        f(static_cast<std::size_t>(r) * static_cast<std::size_t>(bucket_cols_) + static_cast<std::size_t>(c));
  };
  bucket_offsets_.assign(cells + 1, 0);
  for (const auto& r : rings_)
    for (std::size_t e = 0; e < r.size(); ++e)
      each_cell(r[e], r[(e + 1) % r.size()], [&](std::size_t cell) { ++bucket_offsets_[cell + 1]; });
  for (std::size_t c = 0; c < cells; ++c) bucket_offsets_[c + 1] += bucket_offsets_[c];
  bucket_items_.resize(bucket_offsets_[cells]);
  std::vector<std::uint32_t> fill(bucket_offsets_.begin(), bucket_offsets_.end() - 1);
  for (std::uint32_t ri = 0; ri < rings_.size(); ++ri) {
    const auto& r = rings_[ri];
    for (std::uint32_t e = 0; e < r.size(); ++e)
      each_cell(r[e], r[(e + 1) % r.size()], [&](std::size_t cell) {
        bucket_items_[fill[cell]++] = {ri, e};
      });
  }
}

void GridUnion::find_nesting() {
  // Clipper's PolyTree would give the nesting, but building it is quadratic
  // in the number of holes (minutes on a large map): each hole's outer ring
  // is found here as the smallest outer ring that contains one of its
  // vertices strictly (rings of a union cross nowhere and share at most
  // isolated vertices, so some vertex of the hole is off the outer ring).
  const std::size_t n = rings_.size();
  std::vector<double> area(n);
  std::vector<Box> box(n);
  std::vector<std::uint32_t> outers;
  for (std::uint32_t i = 0; i < n; ++i) {
    area[i] = ClipperLib::Area(rings_[i]);
    const Path& r = rings_[i];
    box[i] = {r[0].X, r[0].Y, r[0].X, r[0].Y};
    for (const IntPoint& q : r)
      box[i] = {std::min(box[i].x0, q.X), std::min(box[i].y0, q.Y), std::max(box[i].x1, q.X),
                std::max(box[i].y1, q.Y)};
    if (area[i] > 0) outers.push_back(i);
  }
  std::sort(outers.begin(), outers.end(),
            [&](std::uint32_t a, std::uint32_t b) { return area[a] < area[b]; });
  parent_.assign(n, -1);
  holes_.assign(n, {});
  for (std::uint32_t h = 0; h < n; ++h) {
    if (area[h] > 0) continue;
    for (std::uint32_t o : outers) {
      const Box& ob = box[o];
      const Box& hb = box[h];
      if (hb.x0 < ob.x0 || hb.y0 < ob.y0 || hb.x1 > ob.x1 || hb.y1 > ob.y1) continue;
      // PointInPolygon: 1 inside, 0 outside, -1 on the ring.
      int inside = -1;
      for (std::size_t v = 0; v < rings_[h].size() && inside < 0; ++v)
        inside = ClipperLib::PointInPolygon(rings_[h][v], rings_[o]);
      if (inside == 1) {
        parent_[h] = static_cast<std::int32_t>(o);
        holes_[o].push_back(h);
        break;
      }
    }
  }
}

template <class F>
void GridUnion::for_each_ring_near(const Box& b, F&& f) const {
  if (b.x1 < bucket_x0_ || b.y1 < bucket_y0_) return;
  const int c0 = static_cast<int>(std::clamp<i64>((b.x0 - bucket_x0_) / bucket_, 0, bucket_cols_ - 1));
  const int c1 = static_cast<int>(std::clamp<i64>((b.x1 - bucket_x0_) / bucket_, 0, bucket_cols_ - 1));
  const int r0 = static_cast<int>(std::clamp<i64>((b.y0 - bucket_y0_) / bucket_, 0, bucket_rows_ - 1));
  const int r1 = static_cast<int>(std::clamp<i64>((b.y1 - bucket_y0_) / bucket_, 0, bucket_rows_ - 1));
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const std::size_t cell =
          static_cast<std::size_t>(r) * static_cast<std::size_t>(bucket_cols_) + static_cast<std::size_t>(c);
      for (std::uint32_t k = bucket_offsets_[cell]; k < bucket_offsets_[cell + 1]; ++k) {
        const EdgeRef ref = bucket_items_[k];
        const Path& ring = rings_[ref.ring];
        const IntPoint& p = ring[ref.edge];
        const IntPoint& q = ring[(ref.edge + 1) % ring.size()];
        const Box eb{std::min(p.X, q.X), std::min(p.Y, q.Y), std::max(p.X, q.X), std::max(p.Y, q.Y)};
        if (eb.overlaps(b)) f(ref.ring);
      }
    }
  }
}

bool GridUnion::blocked_at(IPoint p) const {
  // p lies strictly inside a face, so it is not on a boundary between a
  // blocked and a free cell: the cell it is in (either one, on a cell line)
  // decides. On or beyond G's outline it is in the frame's blocked part.
  if (p.x <= origin_.x || p.y <= origin_.y || p.x >= origin_.x + width_ || p.y >= origin_.y + height_)
    return true;
  const auto cx = static_cast<int>((p.x - origin_.x) / unit_),
             cy = static_cast<int>((p.y - origin_.y) / unit_);
  return grid_.is_blocked(std::min(cx, grid_.width - 1), std::min(cy, grid_.height - 1));
}

std::vector<std::vector<IPoint>> GridUnion::rings_with(const std::vector<Paths>& obstacles) {
  const std::size_t k = obstacles.size(), R = rings_.size();
  // Nodes 0..k-1 are obstacles, k..k+R-1 the U0 rings.
  UnionFind sets(k + R);
  std::vector<Box> boxes(k);
  std::vector<std::uint8_t> keep(k, 0), ring_grouped(R, 0);
  std::vector<std::uint32_t> grouped_rings;
  auto group_ring = [&](std::uint32_t ring, std::uint32_t with) {
    sets.unite(with, static_cast<std::uint32_t>(k) + ring);
    if (!ring_grouped[ring]) {
      ring_grouped[ring] = 1;
      grouped_rings.push_back(ring);
    }
  };
  for (std::size_t i = 0; i < k; ++i) {
    Box b{0, 0, 0, 0};
    if (!paths_box(obstacles[i], &b)) continue;
    boxes[i] = b;
    bool touched = false;
    for_each_ring_near(b, [&](std::uint32_t ring) {
      group_ring(ring, static_cast<std::uint32_t>(i));
      touched = true;
    });
    const IntPoint& v = obstacles[i].front().front();
    keep[i] = touched || !blocked_at({v.X, v.Y}) ? 1 : 0;
  }
  {
    std::vector<std::uint32_t> kept;
    for (std::uint32_t i = 0; i < k; ++i) {
      if (keep[i]) kept.push_back(i);
    }
    unite_overlapping(boxes, kept, sets);
  }
  // Closure: a grouped hole brings its outer ring, a grouped outer ring its holes.
  for (std::size_t g = 0; g < grouped_rings.size(); ++g) {
    const std::uint32_t ring = grouped_rings[g];
    const auto with = static_cast<std::uint32_t>(k) + ring;
    if (parent_[ring] >= 0) group_ring(static_cast<std::uint32_t>(parent_[ring]), with);
    for (std::uint32_t h : holes_[ring]) group_ring(h, with);
  }
  // Gather the groups (keyed by their root).
  std::vector<std::int32_t> group_of_root(k + R, -1);
  std::vector<Group> groups;
  auto group_for = [&](std::uint32_t node) -> Group& {
    const std::uint32_t root = sets.find(node);
    if (group_of_root[root] < 0) {
      group_of_root[root] = static_cast<std::int32_t>(groups.size());
      groups.emplace_back();
    }
    return groups[static_cast<std::size_t>(group_of_root[root])];
  };
  for (std::size_t i = 0; i < k; ++i) {
    if (!keep[i]) continue;
    Group& g = group_for(static_cast<std::uint32_t>(i));
    g.obstacle_paths.insert(g.obstacle_paths.end(), obstacles[i].begin(), obstacles[i].end());
  }
  for (std::uint32_t ring : grouped_rings)
    group_for(static_cast<std::uint32_t>(k) + ring).rings.push_back(ring);
  auto inside_grid = [&](const Path& ring) {
    return std::all_of(ring.begin(), ring.end(), [&](const IntPoint& q) {
      return q.X >= origin_.x && q.X <= origin_.x + width_ && q.Y >= origin_.y && q.Y <= origin_.y + height_;
    });
  };
  std::vector<std::vector<IPoint>> out;
  auto emit = [&](const Path& ring) {
    if (!inside_grid(ring)) return;
    std::vector<IPoint> r;
    r.reserve(ring.size());
    for (const IntPoint& q : ring) r.push_back({q.X, q.Y});
    out.push_back(std::move(r));
  };
  for (std::uint32_t ring = 0; ring < R; ++ring) {
    if (!ring_grouped[ring]) emit(rings_[ring]);
  }
  for (Group& g : groups) {
    std::sort(g.rings.begin(), g.rings.end());
    std::sort(g.obstacle_paths.begin(), g.obstacle_paths.end(), path_less);
    const auto same = std::find_if(previous_.begin(), previous_.end(), [&](const Group& p) {
      return p.rings == g.rings && same_paths(p.obstacle_paths, g.obstacle_paths);
    });
    if (same != previous_.end()) {
      g.output = same->output;
    } else {
      ClipperLib::Clipper c;
      c.StrictlySimple(true);
      for (std::uint32_t ring : g.rings) c.AddPath(rings_[ring], ClipperLib::ptSubject, true);
      c.AddPaths(g.obstacle_paths, ClipperLib::ptSubject, true);
      c.Execute(ClipperLib::ctUnion, g.output, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
    }
    for (const Path& ring : g.output) emit(ring);
  }
  previous_ = std::move(groups);
  return out;
}

ClipperLib::Paths round_offset(const ClipperLib::Paths& paths, double delta, double chord_tolerance) {
  ClipperLib::ClipperOffset off;
  off.ArcTolerance = chord_tolerance;
  off.AddPaths(paths, ClipperLib::jtRound, ClipperLib::etClosedPolygon);
  ClipperLib::Paths out;
  off.Execute(out, delta);
  return out;
}

void append_rings(const ClipperLib::Paths& paths, bool reverse, std::vector<std::vector<IPoint>>& out,
                  std::size_t& used) {
  for (const Path& path : paths) {
    if (used == out.size()) out.emplace_back();
    std::vector<IPoint>& ring = out[used++];
    ring.resize(path.size());  // (written in place: no capacity check per point)
    for (std::size_t i = 0; i < path.size(); ++i) ring[i] = {path[i].X, path[i].Y};
    if (reverse) std::reverse(ring.begin(), ring.end());
  }
}

namespace {

using Obstacles = std::span<const PolygonUnion::Obstacle>;

// A group's input order: its members by content hash, ties by content.
void sort_members(std::span<std::uint32_t> list, Obstacles inputs) {
  std::sort(list.begin(), list.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (inputs[a].hash != inputs[b].hash) return inputs[a].hash < inputs[b].hash;
    return std::lexicographical_compare(inputs[a].paths->begin(), inputs[a].paths->end(),
                                        inputs[b].paths->begin(), inputs[b].paths->end(), path_less);
  });
}

std::uint64_t members_hash(std::span<const std::uint32_t> list, Obstacles inputs) {
  std::uint64_t h = 1469598103934665603ull ^ list.size();
  for (std::uint32_t i : list) h = hash_step(h, static_cast<std::int64_t>(inputs[i].hash));
  return h;
}

// The members' paths in list order (input), unioned and inflated (output).
void unite_members(std::span<const std::uint32_t> list, Obstacles inputs, double delta,
                   double chord_tolerance, Paths& input, Paths& output) {
  for (std::uint32_t i : list) input.insert(input.end(), inputs[i].paths->begin(), inputs[i].paths->end());
  ClipperLib::Clipper c;
  c.StrictlySimple(true);
  c.AddPaths(input, ClipperLib::ptSubject, true);
  c.Execute(ClipperLib::ctUnion, output, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  if (delta > 0 && !output.empty()) {
    // The inflation the whole union would get (world.cpp explains the tolerance).
    output = round_offset(output, delta, chord_tolerance);
  }
}

// For a group off the outline's edges (wholly inside or outside the
// walkable region): one vertex of its first member tells which, by
// crossing parity.
std::int8_t inside_walkable(const Paths& first_member, const Paths& walkable) {
  const IntPoint& v = std::find_if(first_member.begin(), first_member.end(), [](const Path& path) {
                        return !path.empty();
                      })->front();
  int inside = 0;
  for (const Path& ring : walkable) inside ^= ClipperLib::PointInPolygon(v, ring) != 0 ? 1 : 0;
  return static_cast<std::int8_t>(inside);
}

// Groups from the overlaps of `boxes` (indexed like `items`' values): the
// components in x order of their first member, as flat member lists
// (component c's members are list[offsets[c] .. offsets[c + 1]), in x
// order) with their boxes.
struct Components {
  std::vector<std::uint32_t> offsets{0}, list;
  std::vector<ClipBox> boxes;
  std::size_t size() const { return boxes.size(); }
  std::span<std::uint32_t> members(std::size_t c) {
    return {list.data() + offsets[c], offsets[c + 1] - offsets[c]};
  }
};
Components components_of(const std::vector<ClipBox>& boxes, std::vector<std::uint32_t> items,
                         std::size_t universe) {
  UnionFind sets(universe);
  unite_overlapping(boxes, items, sets);
  std::vector<std::uint32_t> component_of_root(universe, kNoIndex), component_of(universe, 0);
  Components out;
  for (std::uint32_t i : items) {
    const std::uint32_t root = sets.find(i);
    if (component_of_root[root] == kNoIndex) {
      component_of_root[root] = static_cast<std::uint32_t>(out.boxes.size());
      out.boxes.push_back(boxes[i]);
    }
    const std::uint32_t c = component_of_root[root];
    component_of[i] = c;
    ClipBox& b = out.boxes[c];
    b = {std::min(b.x0, boxes[i].x0), std::min(b.y0, boxes[i].y0), std::max(b.x1, boxes[i].x1),
         std::max(b.y1, boxes[i].y1)};
  }
  out.offsets.assign(out.boxes.size() + 1, 0);
  for (std::uint32_t i : items) ++out.offsets[component_of[i] + 1];
  for (std::size_t c = 0; c < out.boxes.size(); ++c) out.offsets[c + 1] += out.offsets[c];
  out.list.resize(items.size());
  std::vector<std::uint32_t> fill(out.offsets.begin(), out.offsets.end() - 1);
  for (std::uint32_t i : items) out.list[fill[component_of[i]]++] = i;
  return out;
}

// Whether every obstacle has a revision, in strictly increasing key order.
bool keyed(Obstacles inputs) {
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (inputs[i].revision == 0 || (i > 0 && !(inputs[i - 1].key < inputs[i].key))) return false;
  }
  return true;
}

std::atomic<std::uint64_t> union_output_serial{0};

}  // namespace

void PolygonUnion::write_rings(bool has_outline, std::span<const std::uint8_t> kept, bool border_kept) {
  std::size_t used = 0;
  previous_position_.clear();
  auto put = [&](const Paths& paths, bool reverse, bool same, std::uint32_t old_first) {
    const std::size_t first = used;
    append_rings(paths, reverse, out_, used);
    for (std::size_t r = first; r < used; ++r)
      previous_position_.push_back(same ? old_first + static_cast<std::uint32_t>(r - first) : kNoIndex);
  };
  for (std::size_t g = 0; g < previous_.size(); ++g) {
    Group& group = previous_[g];
    const auto first = static_cast<std::uint32_t>(used);
    // With an outline, the border groups are in the difference, and a group
    // outside the walkable region is dropped.
    if (!has_outline || (!group.at_border && group.inside == 1))
      put(group.output, false, kept[g] != 0, group.first_ring);
    group.first_ring = first;
    group.ring_count = static_cast<std::uint32_t>(used) - first;
  }
  if (has_outline) {
    // Free-region rings have the free side on the left: reversed, the blocked side is.
    const auto first = static_cast<std::uint32_t>(used);
    put(border_output_, true, border_kept, border_first_);
    border_first_ = first;
    border_count_ = static_cast<std::uint32_t>(used) - first;
  }
  out_.resize(used);
}

void PolygonUnion::remember_inputs(std::span<const Obstacle> inputs, bool inputs_keyed,
                                   std::vector<ClipBox> boxes, std::vector<std::uint32_t> group_of) {
  const std::size_t k = inputs.size();
  last_valid_ = inputs_keyed;
  if (!last_valid_) return;
  last_keys_.resize(k);
  last_revisions_.resize(k);
  for (std::size_t i = 0; i < k; ++i) {
    last_keys_[i] = inputs[i].key;
    last_revisions_[i] = inputs[i].revision;
  }
  last_boxes_ = std::move(boxes);
  last_group_of_ = std::move(group_of);
}

bool PolygonUnion::update_groups(std::span<const Obstacle> inputs, const Path* outline) {
  if (!last_valid_) return false;
  const std::size_t k = inputs.size(), k0 = last_keys_.size();
  if (!keyed(inputs)) return false;
  // 1. The obstacles kept (same key and revision), the fresh and the gone:
  // both lists are in key order.
  std::vector<std::uint32_t> last_of(k, kNoIndex), fresh, gone;
  for (std::uint32_t i = 0, j = 0; i < k || j < k0;) {
    if (j == k0 || (i < k && inputs[i].key < last_keys_[j])) {
      fresh.push_back(i++);
    } else if (i == k || last_keys_[j] < inputs[i].key) {
      gone.push_back(j++);
    } else {
      if (inputs[i].revision == last_revisions_[j]) {
        last_of[i] = j;
      } else {
        fresh.push_back(i);
        gone.push_back(j);
      }
      ++i;
      ++j;
    }
  }
  if (fresh.size() + gone.size() > 8 + k / 16) return false;
  const auto grow = static_cast<ClipperLib::cInt>(std::ceil(delta_)) + 2;
  std::vector<ClipBox> boxes(k);
  for (std::size_t i = 0; i < k; ++i) {
    if (last_of[i] != kNoIndex) boxes[i] = last_boxes_[last_of[i]];
  }
  std::vector<std::uint32_t> fresh_with_points;
  for (std::uint32_t f : fresh) {
    ClipBox b;
    if (inputs[f].box) {
      b = *inputs[f].box;
    } else if (!paths_box(*inputs[f].paths, &b)) {
      continue;
    }
    boxes[f] = {b.x0 - grow, b.y0 - grow, b.x1 + grow, b.y1 + grow};
    fresh_with_points.push_back(f);
  }

  // 2. The groups that change: those that lost a member, and those a fresh
  // obstacle may join (its grown box meets theirs). Members of different
  // last groups never overlap, so the groups formed again from these
  // groups' remaining members and the fresh obstacles meet no other group.
  const std::size_t G0 = previous_.size();
  std::vector<std::uint8_t> dirty(G0, 0);
  for (std::uint32_t j : gone) {
    if (last_group_of_[j] != kNoIndex) dirty[last_group_of_[j]] = 1;
  }
  for (std::uint32_t f : fresh_with_points) {
    for (std::size_t g = 0; g < G0; ++g) {
      if (previous_[g].box.overlaps(boxes[f])) dirty[g] = 1;
    }
  }
  for (std::size_t g = 0; g < G0; ++g) {
    if (dirty[g] && previous_[g].at_border) return false;  // the difference changes: start over
  }
  std::vector<std::uint32_t> work;
  for (std::uint32_t i = 0; i < k; ++i) {
    const std::uint32_t j = last_of[i];
    if (j != kNoIndex && last_group_of_[j] != kNoIndex && dirty[last_group_of_[j]]) work.push_back(i);
  }
  work.insert(work.end(), fresh_with_points.begin(), fresh_with_points.end());
  std::vector<ClipBox> work_boxes(work.size());
  for (std::size_t w = 0; w < work.size(); ++w) work_boxes[w] = boxes[work[w]];
  std::vector<std::uint32_t> items(work.size());
  std::iota(items.begin(), items.end(), 0u);
  Components formed = components_of(work_boxes, std::move(items), work.size());
  for (std::uint32_t& w : formed.list) w = work[w];  // members as input indices
  if (outline) {
    for (const ClipBox& b : formed.boxes) {
      if (std::any_of(edge_boxes_.begin(), edge_boxes_.end(),
                      [&](const ClipBox& e) { return e.overlaps(b); }))
        return false;
    }
  }

  // 3. The new group list: the unchanged groups in their order, then the
  // formed ones (one with exactly the members of a last group is that group).
  // From here on the kept state is rebuilt; should anything throw, the
  // next call starts over (remember_inputs sets it valid again).
  last_valid_ = false;
  std::vector<Group> groups;
  groups.reserve(G0 + formed.size());
  std::vector<std::uint8_t> kept;
  kept.reserve(G0 + formed.size());
  std::vector<std::uint32_t> group_of_last(G0, kNoIndex), group_of(k, kNoIndex);
  for (std::size_t g = 0; g < G0; ++g) {
    if (dirty[g]) continue;
    group_of_last[g] = static_cast<std::uint32_t>(groups.size());
    groups.push_back(std::move(previous_[g]));
    kept.push_back(1);
  }
  for (std::size_t c = 0; c < formed.size(); ++c) {
    const std::span<std::uint32_t> list = formed.members(c);
    const std::uint32_t g0 =
        last_of[list.front()] != kNoIndex ? last_group_of_[last_of[list.front()]] : kNoIndex;
    const bool same_as_last = g0 != kNoIndex && previous_[g0].members == list.size() &&
                              std::all_of(list.begin(), list.end(), [&](std::uint32_t i) {
                                return last_of[i] != kNoIndex && last_group_of_[last_of[i]] == g0;
                              });
    for (std::uint32_t i : list) group_of[i] = static_cast<std::uint32_t>(groups.size());
    if (same_as_last) {
      groups.push_back(std::move(previous_[g0]));
      kept.push_back(1);
      continue;
    }
    Group group;
    sort_members(list, inputs);
    group.hash = members_hash(list, inputs);
    unite_members(list, inputs, delta_, tolerance_, group.input, group.output);
    group.box = formed.boxes[c];
    group.members = static_cast<std::uint32_t>(list.size());
    if (outline) group.inside = inside_walkable(*inputs[list.front()].paths, walkable_);
    groups.push_back(std::move(group));
    kept.push_back(0);
  }
  for (std::size_t i = 0; i < k; ++i) {
    const std::uint32_t j = last_of[i];
    if (group_of[i] == kNoIndex && j != kNoIndex && last_group_of_[j] != kNoIndex)
      group_of[i] = group_of_last[last_group_of_[j]];
  }
  previous_ = std::move(groups);
  remember_inputs(inputs, true, std::move(boxes), std::move(group_of));
  write_rings(outline != nullptr, kept, true);
  return true;
}

std::vector<std::vector<IPoint>>& PolygonUnion::rings(std::span<const Obstacle> inputs, double delta,
                                                      double chord_tolerance, const Path* outline) {
  previous_serial_ = serial_;
  serial_ = ++union_output_serial;
  // Another inflation or outline: nothing kept applies.
  const bool same_outline = outline ? has_outline_ && same_path(outline_, *outline) : !has_outline_;
  if (delta != delta_ || chord_tolerance != tolerance_ || !same_outline) {
    previous_.clear();
    last_valid_ = false;
    border_hashes_.clear();
    border_inputs_.clear();
    border_output_.clear();
    border_valid_ = false;
    delta_ = delta;
    tolerance_ = chord_tolerance;
    has_outline_ = outline != nullptr;
    outline_ = outline ? *outline : Path{};
    walkable_.clear();
    edge_boxes_.clear();
    if (outline) {
      walkable_ = {*outline};
      if (delta > 0) walkable_ = round_offset(walkable_, -delta, chord_tolerance);
      for (const Path& ring : walkable_) {
        for (std::size_t i = 0; i < ring.size(); ++i) {
          const IntPoint& a = ring[i];
          const IntPoint& b = ring[(i + 1) % ring.size()];
          edge_boxes_.push_back(
              {std::min(a.X, b.X), std::min(a.Y, b.Y), std::max(a.X, b.X), std::max(a.Y, b.Y)});
        }
      }
    }
  }
  updated_in_place_ = update_groups(inputs, outline);
  if (updated_in_place_) return out_;

  // 1. Groups: obstacles whose grown boxes meet (a sweep in x).
  const std::size_t k = inputs.size();
  const auto grow = static_cast<ClipperLib::cInt>(std::ceil(delta)) + 2;
  std::vector<ClipBox> boxes(k);
  std::vector<std::uint32_t> with_points;
  for (std::uint32_t i = 0; i < k; ++i) {
    ClipBox& b = boxes[i];
    if (inputs[i].box) {
      b = *inputs[i].box;
    } else if (!paths_box(*inputs[i].paths, &b)) {
      continue;
    }
    b = {b.x0 - grow, b.y0 - grow, b.x1 + grow, b.y1 + grow};
    with_points.push_back(i);
  }
  Components formed = components_of(boxes, std::move(with_points), k);

  // 2. Each group's union and inflation, reused when its input is the same
  // (members in hash order, ties by content; the kept result is moved over,
  // not copied).
  // Whether the group's members, in order, are exactly the paths of `input`.
  auto members_equal = [&](std::span<const std::uint32_t> list, const Paths& input) {
    std::size_t at = 0;
    for (std::uint32_t i : list) {
      for (const Path& path : *inputs[i].paths) {
        if (at >= input.size() || !same_path(input[at], path)) return false;
        ++at;
      }
    }
    return at == input.size();
  };
  std::vector<std::uint32_t> last_by_hash(previous_.size());
  std::iota(last_by_hash.begin(), last_by_hash.end(), 0u);
  std::sort(last_by_hash.begin(), last_by_hash.end(),
            [&](std::uint32_t a, std::uint32_t b) { return previous_[a].hash < previous_[b].hash; });
  std::vector<std::uint8_t> taken(previous_.size(), 0), kept(formed.size(), 0);
  std::vector<Group> groups(formed.size());
  std::vector<std::uint32_t> group_of(k, kNoIndex);
  for (std::size_t g = 0; g < formed.size(); ++g) {
    const std::span<std::uint32_t> list = formed.members(g);
    for (std::uint32_t i : list) group_of[i] = static_cast<std::uint32_t>(g);
    sort_members(list, inputs);
    Group& group = groups[g];
    group.hash = members_hash(list, inputs);
    group.box = formed.boxes[g];
    group.members = static_cast<std::uint32_t>(list.size());
    auto it = std::lower_bound(last_by_hash.begin(), last_by_hash.end(), group.hash,
                               [&](std::uint32_t p, std::uint64_t h) { return previous_[p].hash < h; });
    for (; it != last_by_hash.end() && previous_[*it].hash == group.hash; ++it) {
      if (!taken[*it] && members_equal(list, previous_[*it].input)) break;
    }
    if (it != last_by_hash.end() && previous_[*it].hash == group.hash) {
      Group& last = previous_[*it];
      taken[*it] = 1;
      kept[g] = 1;
      group.input = std::move(last.input);
      group.output = std::move(last.output);
      group.inside = last.inside;  // the same outline (else nothing was kept)
      group.first_ring = last.first_ring;
      continue;
    }
    unite_members(list, inputs, delta, chord_tolerance, group.input, group.output);
  }

  // 3. The rings: every group's as it is in the open plane; with an outline,
  // the groups at its edges are subtracted from it, the inner ones kept.
  bool border_kept = false;
  if (outline) {
    std::vector<std::uint64_t> border_hashes;
    std::vector<Paths> border_inputs;
    Paths border_clip;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      groups[g].at_border = std::any_of(edge_boxes_.begin(), edge_boxes_.end(),
                                        [&](const ClipBox& e) { return e.overlaps(groups[g].box); });
      if (groups[g].at_border) {
        border_hashes.push_back(groups[g].hash);
        border_inputs.push_back(groups[g].input);
        border_clip.insert(border_clip.end(), groups[g].output.begin(), groups[g].output.end());
        continue;
      }
      if (groups[g].inside < 0)
        groups[g].inside = inside_walkable(*inputs[formed.members(g).front()].paths, walkable_);
    }
    // Groups come in x order of their first obstacle; the difference's key
    // is the set of border groups, in hash order.
    std::vector<std::size_t> order(border_hashes.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return border_hashes[a] < border_hashes[b]; });
    std::vector<std::uint64_t> sorted_hashes;
    std::vector<Paths> sorted_inputs;
    for (std::size_t i : order) {
      sorted_hashes.push_back(border_hashes[i]);
      sorted_inputs.push_back(std::move(border_inputs[i]));
    }
    bool same_border = sorted_hashes == border_hashes_ && sorted_inputs.size() == border_inputs_.size();
    for (std::size_t i = 0; same_border && i < sorted_inputs.size(); ++i)
      same_border = same_paths(sorted_inputs[i], border_inputs_[i]);
    border_kept = same_border && border_valid_;
    if (!border_kept) {
      ClipperLib::Clipper c;
      c.StrictlySimple(true);
      c.AddPaths(walkable_, ClipperLib::ptSubject, true);
      c.AddPaths(border_clip, ClipperLib::ptClip, true);
      border_output_.clear();
      c.Execute(ClipperLib::ctDifference, border_output_, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
      border_hashes_ = std::move(sorted_hashes);
      border_inputs_ = std::move(sorted_inputs);
      border_valid_ = true;
    }
  }
  previous_ = std::move(groups);
  write_rings(outline != nullptr, kept, border_kept);

  // 4. What the next call's shortcut starts from.
  remember_inputs(inputs, keyed(inputs), std::move(boxes), std::move(group_of));
  return out_;
}

}  // namespace navcore::detail
