// offmesh.h (internal): off-mesh links, kept outside the immutable roadmap.
//
// A world keeps its links in a small table (WorldLinks). Per roadmap, the
// table is joined once (OffMeshLinks): each link end is joined to the nodes it
// sees exactly as a query start is (search.cpp), and every pair of ends that
// see each other gets a straight edge. The search treats the ends as extra
// virtual vertices after the start and the goal: vertex n + 2 + e for end
// e = 2 * link + (0 for a, 1 for b). An end is a point where a path may bend
// any way (like a start), so every node it sees is a successor, never only
// the taut ones. Enabling or disabling a link flips a flag in every join:
// no roadmap, and no join, is rebuilt.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "free_space.h"
#include "navcore/world.h"
#include "roadmap_impl.h"

namespace navcore {

namespace detail {

/// An edge from a joined point to a vertex: for a roadmap node `side` is the
/// side of the node's hull on the line it is reached along (as Roadmap::Impl's
/// arrive_side), 0 otherwise.
struct JoinEdge {
  std::uint32_t to;
  double length;
  std::int8_t side;
};

}  // namespace detail

class OffMeshLinks {
 public:
  struct Link {
    OffMeshLinkId id;
    detail::IPoint end[2];
    Vec2 world[2];
    detail::PointContext context[2];
    bool usable[2] = {false, false};  // the end lies in this roadmap's free space
    double cost = 0.0;
    bool two_way = true;
    bool enabled = true;
    /// May a path take the link leaving from end `from` (reversed: arriving at it)?
    bool traversable(unsigned from, bool reversed) const {
      if (!enabled || !usable[0] || !usable[1]) return false;
      return two_way || from == (reversed ? 1u : 0u);
    }
    /// A link cheaper than walking its straight line: the A* heuristic must know it.
    bool shortcut() const;
  };

  const Roadmap* roadmap = nullptr;  // the roadmap joined to (identity, never dereferenced after the join)
  std::uint64_t structure_version = 0;
  std::vector<Link> links;
  std::vector<std::int32_t> link_of_slot;  // world slot index -> link index, or -1
  // End e -> roadmap nodes it joins (CSR over ends).
  std::vector<std::uint32_t> end_offsets;
  std::vector<detail::JoinEdge> end_nodes;
  // Roadmap node -> ends that join it (CSR over nodes; `to` is the end).
  std::vector<std::uint32_t> node_offsets;
  std::vector<detail::JoinEdge> node_ends;
  // End -> ends it sees along a straight segment (CSR over ends).
  std::vector<std::uint32_t> direct_offsets;
  std::vector<detail::JoinEdge> direct_ends;

  std::size_t end_count() const { return 2 * links.size(); }
  std::span<const detail::JoinEdge> nodes_of_end(std::uint32_t e) const {
    return {end_nodes.data() + end_offsets[e], end_nodes.data() + end_offsets[e + 1]};
  }
  std::span<const detail::JoinEdge> ends_of_node(std::uint32_t node) const {
    return {node_ends.data() + node_offsets[node], node_ends.data() + node_offsets[node + 1]};
  }
  std::span<const detail::JoinEdge> ends_seen_from_end(std::uint32_t e) const {
    return {direct_ends.data() + direct_offsets[e], direct_ends.data() + direct_offsets[e + 1]};
  }
};

namespace detail {

/// True when the straight segment pq is a valid path piece between two free
/// points with these contexts (both ends' directions free, interior clear).
bool sees_directly(const FreeSpace& fs, IPoint p, const PointContext& cp, IPoint q, const PointContext& cq);

/// The world's link table.
class WorldLinks {
 public:
  Status add(OffMeshLinkDef link, OffMeshLinkId* out);
  Status remove(OffMeshLinkId id);
  Status set_enabled(OffMeshLinkId id, bool enabled);
  void clear();
  const OffMeshLinkDef* get(OffMeshLinkId id) const;
  OffMeshLinkId find(std::string_view id) const;
  std::size_t count() const { return live_; }
  std::uint64_t version() const { return version_; }
  /// The table joined to a roadmap (cached), or null when there are no links.
  Status joined(const std::shared_ptr<const Roadmap>& roadmap, std::shared_ptr<const OffMeshLinks>* out);

 private:
  struct Slot {
    OffMeshLinkDef def;
    std::uint32_t generation = 1;
    bool alive = false;
    std::uint64_t sequence = 0;
  };
  struct Joined {
    std::weak_ptr<const Roadmap> roadmap;
    std::shared_ptr<OffMeshLinks> links;
  };
  const Slot* slot_of(OffMeshLinkId id) const;
  std::shared_ptr<OffMeshLinks> join(const Roadmap& roadmap) const;

  std::vector<Slot> slots_;
  std::vector<std::uint32_t> free_slots_;
  std::vector<Joined> joined_;
  std::uint64_t next_sequence_ = 1;
  std::uint64_t version_ = 0;            // every change
  std::uint64_t structure_version_ = 0;  // add / remove: joins are rebuilt
  std::size_t live_ = 0;
};

}  // namespace detail
}  // namespace navcore
