// offmesh.cpp: the world's off-mesh link table and its joins to roadmaps.
#include "offmesh.h"

#include <algorithm>

#include "cone_roadmap.h"
#include "point_roadmap.h"
#include "search.h"

namespace navcore {

bool OffMeshLinks::Link::shortcut() const { return cost < detail::world_distance(end[0], end[1]); }

namespace detail {

bool sees_directly(const FreeSpace& fs, IPoint p, const PointContext& cp, IPoint q, const PointContext& cq) {
  if (p == q) return true;
  return fs.direction_free(cp, sub(q, p)) && fs.direction_free(cq, sub(p, q)) &&
         fs.segment_interior_clear(p, q);
}

void join_point(const Roadmap::Impl& rm, SearchWorkspace::Impl& ws, IPoint q, const PointContext& cq,
                std::vector<JoinEdge>& out) {
  const FreeSpace& fs = *rm.space;
  if (rm.point_nodes) {
    // Free-point nodes (clearance, waypoint graphs): the nearest ones q sees
    // along exactly valid segments, as for a query's start (point_roadmap.h).
    std::vector<std::pair<std::uint32_t, double>> edges;
    join_point_nodes(rm, q, ws.join_candidates, edges);
    for (const auto& [node, length] : edges) out.push_back({node, length, 0});
    return;
  }
  ws.visible.clear();
  if (const VisibilityMesh* mesh = fs.mesh()) {
    mesh->visible_nodes(fs, q, ws.expansion, ws.visible);
  } else {
    sweep_visible_nodes(fs, q, ws.sweep, ws.visible);
  }
  const auto locs = fs.locations();
  for (std::uint32_t loc : ws.visible) {
    const IPoint d = sub(locs[loc].p, q);
    if (!fs.direction_free(cq, d)) continue;
    // Visibility graphs: tangent at the node (no shortest path uses another
    // join). Spanners: arriving outside the node's hull, so every bend there
    // stays valid (cone_roadmap.h).
    if (rm.taut_pruning ? !fs.passes_through(loc, d) : !outside_hull(locs[loc], IPoint{-d.x, -d.y})) continue;
    out.push_back({static_cast<std::uint32_t>(rm.location_node[loc]), world_distance(q, locs[loc].p),
                   static_cast<std::int8_t>(rm.taut_pruning ? hull_side(locs[loc], d) : 0)});
  }
}

const WorldLinks::Slot* WorldLinks::slot_of(OffMeshLinkId id) const {
  if (id.is_null() || id.index() >= slots_.size()) return nullptr;
  const Slot& s = slots_[id.index()];
  return s.alive && s.generation == id.generation() ? &s : nullptr;
}

Status WorldLinks::add(OffMeshLinkDef link, OffMeshLinkId* out) {
  if (Status st = validate_offmesh_link(link, live_); !st) return st;
  std::uint32_t index;
  if (!free_slots_.empty()) {
    index = free_slots_.back();
    free_slots_.pop_back();
  } else {
    index = static_cast<std::uint32_t>(slots_.size());
    slots_.emplace_back();
  }
  Slot& s = slots_[index];
  s.def = std::move(link);
  s.alive = true;
  s.sequence = next_sequence_++;
  ++live_;
  ++version_;
  ++structure_version_;
  if (out) out->value = (static_cast<std::uint64_t>(s.generation) << 32) | (index + 1u);
  return Status::success();
}

Status WorldLinks::remove(OffMeshLinkId id) {
  if (!slot_of(id)) {
    return Status::error(StatusCode::not_found,
                         "off-mesh link handle " + std::to_string(id.value) + " is not live");
  }
  Slot& s = slots_[id.index()];
  s.alive = false;
  s.def = OffMeshLinkDef{};
  ++s.generation;  // old handles stay invalid for ever
  free_slots_.push_back(id.index());
  --live_;
  ++version_;
  ++structure_version_;
  return Status::success();
}

Status WorldLinks::set_enabled(OffMeshLinkId id, bool enabled) {
  if (!slot_of(id)) {
    return Status::error(StatusCode::not_found,
                         "off-mesh link handle " + std::to_string(id.value) + " is not live");
  }
  Slot& s = slots_[id.index()];
  if (s.def.enabled == enabled) return Status::success();
  s.def.enabled = enabled;
  ++version_;
  // The cheap change: the joins keep their geometry, only the flag flips.
  for (Joined& j : joined_) {
    if (id.index() >= j.links->link_of_slot.size()) continue;
    const std::int32_t k = j.links->link_of_slot[id.index()];
    if (k >= 0) j.links->links[static_cast<std::size_t>(k)].enabled = enabled;
  }
  return Status::success();
}

void WorldLinks::clear() {
  for (std::uint32_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].alive)
      remove(OffMeshLinkId{(static_cast<std::uint64_t>(slots_[i].generation) << 32) | (i + 1u)});
  }
}

const OffMeshLinkDef* WorldLinks::get(OffMeshLinkId id) const {
  const Slot* s = slot_of(id);
  return s ? &s->def : nullptr;
}

OffMeshLinkId WorldLinks::find(std::string_view id) const {
  const Slot* best = nullptr;
  std::uint32_t best_index = 0;
  for (std::uint32_t i = 0; i < slots_.size(); ++i) {
    const Slot& s = slots_[i];
    if (s.alive && s.def.id == id && (!best || s.sequence < best->sequence)) {
      best = &s;
      best_index = i;
    }
  }
  if (!best) return {};
  return OffMeshLinkId{(static_cast<std::uint64_t>(best->generation) << 32) | (best_index + 1u)};
}

Status WorldLinks::joined(const std::shared_ptr<const Roadmap>& roadmap,
                          std::shared_ptr<const OffMeshLinks>* out) {
  out->reset();
  if (!roadmap) return Status::invalid("off-mesh links: no roadmap given");
  // Forget joins of roadmaps that no longer exist, and stale ones of this roadmap.
  joined_.erase(std::remove_if(joined_.begin(), joined_.end(),
                               [&](const Joined& j) {
                                 return j.roadmap.expired() ||
                                        (j.links->roadmap == roadmap.get() &&
                                         j.links->structure_version != structure_version_);
                               }),
                joined_.end());
  if (live_ == 0) return Status::success();
  for (const Joined& j : joined_) {
    if (j.links->roadmap == roadmap.get()) {
      *out = j.links;
      return Status::success();
    }
  }
  auto links = join(*roadmap);
  joined_.push_back({roadmap, links});
  *out = std::move(links);
  return Status::success();
}

std::shared_ptr<OffMeshLinks> WorldLinks::join(const Roadmap& roadmap) const {
  const Roadmap::Impl& rm = roadmap.impl();
  const FreeSpace& fs = *rm.space;
  auto out = std::make_shared<OffMeshLinks>();
  out->roadmap = &roadmap;
  out->structure_version = structure_version_;
  out->link_of_slot.assign(slots_.size(), -1);
  // Links in the order they were added: the search's vertex numbering.
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < slots_.size(); ++i) {
    if (slots_[i].alive) order.push_back(i);
  }
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t x, std::uint32_t y) { return slots_[x].sequence < slots_[y].sequence; });
  for (std::uint32_t i : order) {
    const Slot& s = slots_[i];
    out->link_of_slot[i] = static_cast<std::int32_t>(out->links.size());
    OffMeshLinks::Link link;
    link.id = OffMeshLinkId{(static_cast<std::uint64_t>(s.generation) << 32) | (i + 1u)};
    link.world[0] = s.def.a;
    link.world[1] = s.def.b;
    for (int k = 0; k < 2; ++k) {
      link.end[k] = to_fixed(link.world[k]);
      link.world[k] = to_world(link.end[k]);
      link.context[k] = fs.classify(link.end[k]);
      link.usable[k] = link.context[k].kind != PointContext::Kind::blocked;
    }
    link.cost = s.def.cost;
    link.two_way = s.def.two_way;
    link.enabled = s.def.enabled;
    out->links.push_back(link);
  }
  const std::size_t ends = out->end_count();
  const std::size_t n = rm.node_world.size();
  SearchWorkspace scratch;
  std::vector<JoinEdge> edges;
  out->end_offsets.assign(ends + 1, 0);
  for (std::uint32_t e = 0; e < ends; ++e) {
    const OffMeshLinks::Link& link = out->links[e / 2];
    if (link.usable[e % 2]) {
      join_point(rm, scratch.impl(), link.end[e % 2], link.context[e % 2], out->end_nodes);
    }
    out->end_offsets[e + 1] = static_cast<std::uint32_t>(out->end_nodes.size());
  }
  // The reverse table: node -> ends (the edges are symmetric).
  out->node_offsets.assign(n + 1, 0);
  for (const JoinEdge& j : out->end_nodes) ++out->node_offsets[j.to + 1];
  for (std::size_t i = 0; i < n; ++i) out->node_offsets[i + 1] += out->node_offsets[i];
  out->node_ends.resize(out->end_nodes.size());
  std::vector<std::uint32_t> fill(out->node_offsets.begin(), out->node_offsets.end() - 1);
  for (std::uint32_t e = 0; e < ends; ++e) {
    for (const JoinEdge& j : out->nodes_of_end(e)) out->node_ends[fill[j.to]++] = {e, j.length, 0};
  }
  // Ends that see each other: a few dozen links, so all pairs.
  std::vector<std::vector<JoinEdge>> direct(ends);
  for (std::uint32_t e = 0; e < ends; ++e) {
    const OffMeshLinks::Link& le = out->links[e / 2];
    if (!le.usable[e % 2]) continue;
    for (std::uint32_t f = e + 1; f < ends; ++f) {
      const OffMeshLinks::Link& lf = out->links[f / 2];
      if (!lf.usable[f % 2]) continue;
      if (!sees_directly(fs, le.end[e % 2], le.context[e % 2], lf.end[f % 2], lf.context[f % 2])) continue;
      const double len = world_distance(le.end[e % 2], lf.end[f % 2]);
      direct[e].push_back({f, len, 0});
      direct[f].push_back({e, len, 0});
    }
  }
  out->direct_offsets.assign(ends + 1, 0);
  for (std::uint32_t e = 0; e < ends; ++e) {
    out->direct_ends.insert(out->direct_ends.end(), direct[e].begin(), direct[e].end());
    out->direct_offsets[e + 1] = static_cast<std::uint32_t>(out->direct_ends.size());
  }
  return out;
}

}  // namespace detail
}  // namespace navcore
