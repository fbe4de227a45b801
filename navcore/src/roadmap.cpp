// roadmap.cpp: Roadmap's public face and its construction from a free space.
#include <algorithm>
#include <chrono>

#include "array_pool.h"
#include "cone_roadmap.h"
#include "incremental.h"
#include "navcore/cone_spanner.h"
#include "roadmap_impl.h"
#include "visibility.h"

namespace navcore {

Roadmap::Roadmap(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Roadmap::~Roadmap() {
  // Its adjacency memory serves the next incremental update (incremental.h).
  if (impl_) detail::recycle_adjacency(*impl_);
}

const RoadmapOptions& Roadmap::options() const { return impl_->options; }
const Roadmap::Stats& Roadmap::stats() const { return impl_->stats; }
std::uint64_t Roadmap::world_version() const { return impl_->world_version; }
std::size_t Roadmap::node_count() const { return impl_->node_world.size(); }
Vec2 Roadmap::node_position(std::uint32_t node) const { return impl_->node_world[node]; }

std::span<const std::uint32_t> Roadmap::neighbors(std::uint32_t node) const {
  return {impl_->targets.data() + impl_->offsets[node], impl_->targets.data() + impl_->offsets[node + 1]};
}
std::span<const double> Roadmap::neighbor_lengths(std::uint32_t node) const {
  return {impl_->lengths.data() + impl_->offsets[node], impl_->lengths.data() + impl_->offsets[node + 1]};
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Roadmap::edge_list() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::uint32_t u = 0; u < node_count(); ++u) {
    for (std::uint32_t v : neighbors(u)) {
      if (u < v) out.emplace_back(u, v);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool Roadmap::is_blocked(Vec2 p) const {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || std::abs(p.x) > kMaxCoordinate ||
      std::abs(p.y) > kMaxCoordinate) {
    return true;
  }
  return impl_->space->classify(detail::to_fixed(p)).kind == detail::PointContext::Kind::blocked;
}

bool Roadmap::segment_valid(Vec2 a, Vec2 b) const {
  if (is_blocked(a) || is_blocked(b)) return false;
  return impl_->space->segment_valid(detail::to_fixed(a), detail::to_fixed(b));
}

bool Roadmap::path_valid(std::span<const Vec2> path) const {
  if (path.empty()) return false;
  if (is_blocked(path[0])) return false;
  const auto& fs = *impl_->space;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    if (!segment_valid(path[i], path[i + 1])) return false;
  }
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    if (!detail::bend_valid(fs, detail::to_fixed(path[i - 1]), detail::to_fixed(path[i]),
                            detail::to_fixed(path[i + 1])))
      return false;
  }
  return true;
}

std::vector<Ring> Roadmap::boundary_rings() const {
  std::vector<Ring> out;
  for (const auto& r : impl_->space->rings()) {
    Ring ring;
    ring.reserve(r.size());
    for (const auto& p : r) ring.push_back(detail::to_world(p));
    out.push_back(std::move(ring));
  }
  return out;
}

namespace detail {

// At a bend on the boundary one side must be free (CONTRACT.md §3): the
// sector on one side between the incoming and outgoing pieces holds no wedge
// interior. Equivalently, no wedge pokes strictly into both sides.
bool bend_valid(const FreeSpace& fs, IPoint prev, IPoint p, IPoint next) {
  return bend_valid(fs, prev, fs.classify(p), next);
}

bool bend_valid(const FreeSpace& fs, IPoint prev, const PointContext& ctx, IPoint next) {
  const IPoint in = sub(prev, ctx.p);
  const IPoint out = sub(next, ctx.p);
  if (in == IPoint{} || out == IPoint{}) return true;
  const BendSides sides = free_sides_of_bend(fs, ctx, in, out);
  return sides.right_free || sides.left_free;
}

Status build_roadmap(std::shared_ptr<const FreeSpace> space, const RoadmapOptions& options,
                     std::uint64_t world_version, unsigned threads, std::unique_ptr<Roadmap::Impl>* out) {
  const bool spanner = options.graph.kind == GraphKind::theta || options.graph.kind == GraphKind::yao;
  if (!spanner && options.graph.kind != GraphKind::visibility) {
    return Status::invalid("graph \"" + to_string(options.graph) + "\" is not a roadmap kind");
  }
  if (spanner && (options.graph.cones < 2 || options.graph.cones > kMaxCones)) {
    return Status::invalid("graph \"" + to_string(options.graph) + "\": the cone count must be from 2 to " +
                           std::to_string(kMaxCones));
  }
  auto impl = std::make_unique<Roadmap::Impl>();
  impl->options = options;
  impl->world_version = world_version;
  const FreeSpace& fs = *space;
  const auto locs = fs.locations();
  impl->location_node.assign(locs.size(), -1);
  for (std::uint32_t i = 0; i < locs.size(); ++i) {
    if (locs[i].hull != HullKind::convex) continue;
    impl->location_node[i] = static_cast<std::int32_t>(impl->node_location.size());
    impl->node_location.push_back(i);
    impl->node_point.push_back(locs[i].p);
    impl->node_world.push_back(to_world(locs[i].p));
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> loc_edges;
  if (spanner) {
    impl->taut_pruning = false;
    impl->cones = options.graph.cones;
    impl->cone_frame = std::make_shared<const ConeFrame>(options.graph.cones);
    build_cone_choices(fs, impl->node_location, impl->location_node, options.graph.cones, options.graph.kind,
                       options.method, threads, &impl->cone_choice);
    compute_cone_reach(fs, *impl);
    const std::size_t m = static_cast<std::size_t>(options.graph.cones);
    loc_edges.reserve(impl->cone_choice.size());
    for (std::size_t k = 0; k < impl->cone_choice.size(); ++k) {
      const std::uint32_t w = impl->cone_choice[k];
      if (w == kNoConeNeighbor) continue;
      const std::uint32_t a = impl->node_location[k / m], b = impl->node_location[w];
      loc_edges.emplace_back(std::min(a, b), std::max(a, b));
    }
    std::sort(loc_edges.begin(), loc_edges.end());
    loc_edges.erase(std::unique(loc_edges.begin(), loc_edges.end()), loc_edges.end());
  } else {
    loc_edges = options.method == BuildMethod::naive       ? build_visibility_edges_naive(fs)
                : options.method == BuildMethod::expansion ? build_visibility_edges_expansion(fs, threads)
                                                           : build_visibility_edges_sweep(fs, threads);
  }
  const auto t1 = std::chrono::steady_clock::now();
  const std::size_t n = impl->node_location.size();
  impl->offsets.assign(n + 1, 0);
  for (const auto& [a, b] : loc_edges) {
    ++impl->offsets[static_cast<std::size_t>(impl->location_node[a]) + 1];
    ++impl->offsets[static_cast<std::size_t>(impl->location_node[b]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) impl->offsets[i + 1] += impl->offsets[i];
  // In kept memory, or with room to grow (array_pool.h): the first
  // incremental updates then find arrays that fit.
  resize_from_pool(impl->targets, impl->offsets[n]);
  resize_from_pool(impl->lengths, impl->offsets[n]);
  std::vector<std::uint32_t> fill(impl->offsets.begin(), impl->offsets.end() - 1);
  for (const auto& [a, b] : loc_edges) {
    const auto u = static_cast<std::uint32_t>(impl->location_node[a]);
    const auto v = static_cast<std::uint32_t>(impl->location_node[b]);
    const double len = world_distance(locs[a].p, locs[b].p);
    impl->targets[fill[u]] = v;
    impl->lengths[fill[u]++] = len;
    impl->targets[fill[v]] = u;
    impl->lengths[fill[v]++] = len;
  }
  // Each node's neighbours in two groups, by the side of the node's hull
  // (right, then left of the edge), each group in counter-clockwise order
  // from the start of its tangent range (ties by distance). A taut successor
  // must be in the group of the side the path arrived with, and within that
  // group the taut ones are a prefix or a suffix (search.cpp bisects for it).
  // The incremental update orders its rows with the same function.
  std::vector<std::uint32_t> row;
  for (std::size_t u = 0; u < n; ++u) {
    const std::uint32_t b = impl->offsets[u], e = impl->offsets[u + 1];
    row.assign(impl->targets.begin() + b, impl->targets.begin() + e);
    order_adjacency_row(locs[impl->node_location[u]], impl->node_point, row);
    for (std::uint32_t k = b; k < e; ++k) {
      impl->targets[k] = row[k - b];
      // world_distance is symmetric: the same length as computed above.
      impl->lengths[k] = world_distance(impl->node_point[u], impl->node_point[row[k - b]]);
    }
  }
  // The sides serve the taut-successor pruning only.
  if (impl->taut_pruning) {
    resize_from_pool(impl->depart_side, impl->offsets[n]);
    resize_from_pool(impl->arrive_side, impl->offsets[n]);
  }
  for (std::size_t u = 0; u < n && impl->taut_pruning; ++u) {
    const Location& from = locs[impl->node_location[u]];
    for (std::uint32_t k = impl->offsets[u]; k < impl->offsets[u + 1]; ++k) {
      const Location& to = locs[impl->node_location[impl->targets[k]]];
      const IPoint d = sub(to.p, from.p);
      impl->depart_side[k] = static_cast<std::int8_t>(hull_side(from, d));
      impl->arrive_side[k] = static_cast<std::int8_t>(hull_side(to, d));
    }
  }
  impl->stats.ring_vertices = locs.size();
  impl->stats.ring_edges = fs.edges().size();
  impl->stats.nodes = n;
  impl->stats.edges = loc_edges.size();
  impl->stats.graph_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  impl->stats.memory_bytes =
      fs.memory_bytes() + impl->offsets.capacity() * 4 + impl->targets.capacity() * 4 +
      impl->lengths.capacity() * 8 + impl->node_location.capacity() * 4 + impl->location_node.capacity() * 4 +
      impl->node_point.capacity() * sizeof(IPoint) + impl->node_world.capacity() * sizeof(Vec2) +
      impl->depart_side.capacity() + impl->arrive_side.capacity() + impl->cone_choice.capacity() * 4 +
      impl->cone_reach2.capacity() * 8;
  impl->space = std::move(space);
  *out = std::move(impl);
  return Status::success();
}

void order_adjacency_row(const Location& node, const std::vector<IPoint>& node_point,
                         std::vector<std::uint32_t>& row, std::size_t sorted) {
  struct Entry {
    std::uint32_t target;
    int side;
    IPoint d;
  };
  std::vector<Entry> entries;
  entries.reserve(row.size());
  for (std::uint32_t w : row) {
    const IPoint d = sub(node_point[w], node.p);
    entries.push_back({w, hull_side(node, d), d});
  }
  // The tangent ranges (visibility.cpp, tangent_ranges): with the hull on
  // the right (-1) directions run from hull_end to -hull_start, on the left
  // (+1) from -hull_end to hull_start.
  const IPoint start_right = node.hull_end, start_left{-node.hull_end.x, -node.hull_end.y};
  auto before = [&](const Entry& x, const Entry& y) {
    if (x.side != y.side) return x.side < y.side;
    const IPoint base = x.side < 0 ? start_right : start_left;
    if (angle_less_from(base, x.d, y.d)) return true;
    if (angle_less_from(base, y.d, x.d)) return false;
    return dot(x.d.x, x.d.y, x.d.x, x.d.y) < dot(y.d.x, y.d.y, y.d.x, y.d.y);
  };
  // An updated row is its kept old entries, already in order (`sorted`
  // says how many, when the caller knows), then the few new ones: sort only
  // what follows the ordered prefix, then merge it in, or with only a few
  // after a long prefix, insert each where a bisection puts it.
  auto prefix_end = sorted > 0
                        ? entries.begin() + static_cast<std::ptrdiff_t>(std::min(sorted, entries.size()))
                        : std::is_sorted_until(entries.begin(), entries.end(), before);
  std::sort(prefix_end, entries.end(), before);
  const auto tail = static_cast<std::size_t>(entries.end() - prefix_end);
  if (tail * 8 < static_cast<std::size_t>(prefix_end - entries.begin())) {
    for (auto it = prefix_end; it != entries.end(); ++it) {
      std::rotate(std::upper_bound(entries.begin(), it, *it, before), it, it + 1);
    }
  } else {
    std::inplace_merge(entries.begin(), prefix_end, entries.end(), before);
  }
  for (std::size_t k = 0; k < entries.size(); ++k) row[k] = entries[k].target;
}

}  // namespace detail
}  // namespace navcore
