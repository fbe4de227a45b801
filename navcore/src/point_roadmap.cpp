// point_roadmap.cpp: what the point-node roadmaps share: distances to the
// boundary, the node grid, joining a query point, the adjacency.
#include "point_roadmap.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace navcore::detail {

namespace {

// Calls f(item) for every item of the grid cells at Chebyshev distance
// exactly k from cell (cx, cy) (cells outside the grid are skipped).
template <class F>
void for_ring_items(int nx, int ny, const std::vector<std::uint32_t>& offsets,
                    const std::vector<std::uint32_t>& items, int cx, int cy, int k, F&& f) {
  auto visit = [&](int c, int r) {
    if (c < 0 || r < 0 || c >= nx || r >= ny) return;
    const std::size_t cell =
        static_cast<std::size_t>(r) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(c);
    for (std::uint32_t i = offsets[cell]; i < offsets[cell + 1]; ++i) f(items[i]);
  };
  if (k == 0) return visit(cx, cy);
  for (int c = cx - k; c <= cx + k; ++c) {
    visit(c, cy - k);
    visit(c, cy + k);
  }
  for (int r = cy - k + 1; r <= cy + k - 1; ++r) {
    visit(cx - k, r);
    visit(cx + k, r);
  }
}

// Distance from p to the outside of the square formed by the rings 0..k
// around cell (cx, cy): everything not yet visited lies at least this far.
double ring_margin(Vec2 p, Vec2 origin, double cell, int cx, int cy, int k) {
  return std::min({p.x - (origin.x + (cx - k) * cell), origin.x + (cx + k + 1) * cell - p.x,
                   p.y - (origin.y + (cy - k) * cell), origin.y + (cy + k + 1) * cell - p.y});
}

}  // namespace

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  const double t = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return distance(p, a + t * d);
}

double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  // Two segments that cross are at distance 0; otherwise the nearest pair of
  // points has an endpoint of one of them.
  const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
  const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

// ---- SegmentDistance ----------------------------------------------------------

int SegmentDistance::col(double x) const {
  return static_cast<int>(std::clamp(std::floor((x - origin_.x) / cell_), -1.0, static_cast<double>(nx_)));
}
int SegmentDistance::row(double y) const {
  return static_cast<int>(std::clamp(std::floor((y - origin_.y) / cell_), -1.0, static_cast<double>(ny_)));
}

void SegmentDistance::build(std::vector<std::pair<Vec2, Vec2>> segments, double cell) {
  segments_ = std::move(segments);
  offsets_.clear();
  items_.clear();
  nx_ = ny_ = 0;
  if (segments_.empty()) return;
  Vec2 lo = segments_[0].first, hi = lo;
  for (const auto& [a, b] : segments_) {
    for (const Vec2 p : {a, b}) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
    }
  }
  // At most 2^22 cells: a coarser grid only makes queries scan more items.
  const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
  cell_ = std::max({cell, extent / 2048.0, 1e-9});
  origin_ = lo;
  nx_ = static_cast<int>((hi.x - lo.x) / cell_) + 1;
  ny_ = static_cast<int>((hi.y - lo.y) / cell_) + 1;
  // Register each segment in the cells of points along it (every half cell)
  // and their eight neighbours: a superset of the cells it passes through.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;  // (cell, segment)
  for (std::uint32_t s = 0; s < segments_.size(); ++s) {
    const auto [a, b] = segments_[s];
    const int steps = static_cast<int>(std::ceil(distance(a, b) / (0.5 * cell_))) + 1;
    int last_c = -2, last_r = -2;
    for (int i = 0; i <= steps; ++i) {
      const Vec2 p = a + (static_cast<double>(i) / steps) * (b - a);
      const int c = std::clamp(col(p.x), 0, nx_ - 1), r = std::clamp(row(p.y), 0, ny_ - 1);
      if (c == last_c && r == last_r) continue;
      last_c = c;
      last_r = r;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int cc = c + dc, rr = r + dr;
          if (cc < 0 || rr < 0 || cc >= nx_ || rr >= ny_) continue;
          pairs.emplace_back(static_cast<std::uint32_t>(rr * nx_ + cc), s);
        }
      }
    }
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  offsets_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
  for (const auto& pr : pairs) ++offsets_[pr.first + 1];
  for (std::size_t i = 1; i < offsets_.size(); ++i) offsets_[i] += offsets_[i - 1];
  items_.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) items_[i] = pairs[i].second;
}

double SegmentDistance::point_distance(Vec2 p) const {
  return segment_distance(p, p, std::numeric_limits<double>::infinity());
}

double SegmentDistance::segment_distance(Vec2 a, Vec2 b, double bound, bool skip_touching) const {
  double best = std::numeric_limits<double>::infinity();
  if (segments_.empty()) return best;
  // Rings of cells around the midpoint m. After ring k every segment not yet
  // seen lies outside the square of rings 0..k, so at least `outside` from m
  // and `outside - |ab| / 2` from the segment.
  const Vec2 m = 0.5 * (a + b);
  const double half = 0.5 * distance(a, b);
  const int cx = col(m.x), cy = row(m.y);
  const int max_k = std::max({cx + 1, nx_ - cx, cy + 1, ny_ - cy});
  for (int k = 0; k <= max_k; ++k) {
    for_ring_items(nx_, ny_, offsets_, items_, cx, cy, k, [&](std::uint32_t s) {
      const auto& [c, d] = segments_[s];
      if (skip_touching && (c == a || c == b || d == a || d == b)) return;
      best = std::min(best, segment_segment_distance(a, b, c, d));
    });
    if (ring_margin(m, origin_, cell_, cx, cy, k) - half >= std::min(best, bound)) break;
  }
  return best;
}

std::size_t SegmentDistance::memory_bytes() const {
  return segments_.capacity() * sizeof(segments_[0]) + offsets_.capacity() * 4 + items_.capacity() * 4;
}

// ---- PointNodeIndex and joins ---------------------------------------------------

void PointNodeIndex::build(std::span<const Vec2> points) {
  offsets.clear();
  items.clear();
  nx = ny = 0;
  if (points.empty()) return;
  Vec2 lo = points[0], hi = lo;
  for (const Vec2 p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  }
  // About two nodes per cell, at most 2048 cells a side.
  const double w = hi.x - lo.x, h = hi.y - lo.y, extent = std::max(w, h);
  const double area = std::max(w * h, extent * extent / 2048.0);
  cell = std::max({std::sqrt(2.0 * area / static_cast<double>(points.size())), extent / 2048.0, 1e-9});
  origin = lo;
  nx = static_cast<int>(w / cell) + 1;
  ny = static_cast<int>(h / cell) + 1;
  offsets.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) + 1, 0);
  auto cell_of = [&](Vec2 p) {
    const int c = std::clamp(static_cast<int>((p.x - origin.x) / cell), 0, nx - 1);
    const int r = std::clamp(static_cast<int>((p.y - origin.y) / cell), 0, ny - 1);
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(c);
  };
  for (const Vec2 p : points) ++offsets[cell_of(p) + 1];
  for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
  items.resize(points.size());
  std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (std::uint32_t i = 0; i < points.size(); ++i) items[fill[cell_of(points[i])]++] = i;
}

bool direct_keeps_clearance(const PointNodeIndex& index, IPoint s, IPoint t) {
  if (!index.walls) return false;
  const Vec2 a = to_world(s), b = to_world(t);
  const double ends = std::min(index.walls->point_distance(a), index.walls->point_distance(b));
  return index.walls->segment_distance(a, b, ends) >= ends;
}

void join_point_nodes(const Roadmap::Impl& rm, IPoint q, JoinScratch& scratch,
                      std::vector<std::pair<std::uint32_t, double>>& out) {
  out.clear();
  scratch.clear();
  const PointNodeIndex& ix = *rm.point_nodes;
  if (ix.nx == 0) return;
  const FreeSpace& fs = *rm.space;
  const Vec2 qw = to_world(q);
  auto heap_greater = [](const auto& x, const auto& y) { return x > y; };
  const double fx = std::clamp(std::floor((qw.x - ix.origin.x) / ix.cell), -1.0, static_cast<double>(ix.nx));
  const double fy = std::clamp(std::floor((qw.y - ix.origin.y) / ix.cell), -1.0, static_cast<double>(ix.ny));
  const int cx = static_cast<int>(fx), cy = static_cast<int>(fy);
  const int max_k = std::max({cx + 1, ix.nx - cx, cy + 1, ix.ny - cy});
  std::uint32_t tests = 0;
  // Tests the candidates nearer than `limit` (squared), nearest first.
  auto drain = [&](double limit2) {
    while (!scratch.empty() && scratch.front().first <= limit2) {
      if (out.size() >= ix.max_links || tests >= ix.max_tests) return false;
      std::pop_heap(scratch.begin(), scratch.end(), heap_greater);
      const auto [d2, node] = scratch.back();
      scratch.pop_back();
      ++tests;
      const IPoint p = rm.node_point[node];
      if (p == q || fs.segment_valid(q, p)) out.emplace_back(node, world_distance(q, p));
    }
    return out.size() < ix.max_links && tests < ix.max_tests;
  };
  for (int k = 0; k <= max_k; ++k) {
    for_ring_items(ix.nx, ix.ny, ix.offsets, ix.items, cx, cy, k, [&](std::uint32_t node) {
      const Vec2 d = rm.node_world[node] - qw;
      scratch.emplace_back(dot(d, d), node);
      std::push_heap(scratch.begin(), scratch.end(), heap_greater);
    });
    const double outside = ring_margin(qw, ix.origin, ix.cell, cx, cy, k);
    if (outside > 0 && !drain(outside * outside)) return;
  }
  drain(std::numeric_limits<double>::infinity());
}

void finish_point_roadmap(Roadmap::Impl& impl, std::vector<std::pair<std::uint32_t, std::uint32_t>> edges,
                          std::shared_ptr<PointNodeIndex> index) {
  for (auto& e : edges) {
    if (e.first > e.second) std::swap(e.first, e.second);
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const std::size_t n = impl.node_world.size();
  impl.offsets.assign(n + 1, 0);
  for (const auto& [a, b] : edges) {
    ++impl.offsets[a + 1];
    ++impl.offsets[b + 1];
  }
  for (std::size_t i = 0; i < n; ++i) impl.offsets[i + 1] += impl.offsets[i];
  impl.targets.assign(impl.offsets[n], 0);
  impl.lengths.assign(impl.offsets[n], 0.0);
  std::vector<std::uint32_t> fill(impl.offsets.begin(), impl.offsets.end() - 1);
  // Edges are sorted, so appending first every edge's smaller end to the row
  // of its larger one, then the larger ends, leaves each row sorted by index.
  for (const auto& [a, b] : edges) {
    impl.targets[fill[b]] = a;
    impl.lengths[fill[b]++] = world_distance(impl.node_point[a], impl.node_point[b]);
  }
  for (const auto& [a, b] : edges) {
    impl.targets[fill[a]] = b;
    impl.lengths[fill[a]++] = world_distance(impl.node_point[a], impl.node_point[b]);
  }
  impl.taut_pruning = false;  // free points: no hull to wrap around, every neighbour counts
  index->build(impl.node_world);
  impl.stats.ring_vertices = impl.space->locations().size();
  impl.stats.ring_edges = impl.space->edges().size();
  impl.stats.nodes = n;
  impl.stats.edges = edges.size();
  impl.stats.memory_bytes = impl.space->memory_bytes() + impl.offsets.capacity() * 4 +
                            impl.targets.capacity() * 4 + impl.lengths.capacity() * 8 +
                            impl.node_point.capacity() * sizeof(IPoint) +
                            impl.node_world.capacity() * sizeof(Vec2) + index->memory_bytes();
  impl.point_nodes = std::move(index);
}

}  // namespace navcore::detail
