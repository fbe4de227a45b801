// free_space_patch.cpp: a free space made from the previous one when only a
// few rings changed (an obstacle added, removed or moved).
//
// A free space is a function of its split rings: the simplified input rings
// with every location lying strictly inside one of their edges inserted (a
// T-junction). The locations are the rings' vertices, the edges run ring by
// ring, and a location's wedges depend on its incident edges alone
// (append_wedges). So, with D the old rings that are gone and A the new
// rings that were not there, and B the union of closed boxes around each of
// their rings (overlapping boxes merged; every argument below holds box by
// box):
//  - a location outside B is a vertex of a ring in both spaces (every vertex
//    of a ring in D or A is in B), so the points outside B are the same;
//  - an original ring edge that misses B has no point of B on it, hence the
//    same T-junctions in both spaces: its pieces are copied;
//  - an edge that meets B is split again, against the old locations outside
//    B (found through the old edge grid: every location ends an edge) and
//    the new points inside B (the vertices of the new rings there);
//  - a location keeps its wedges unless one of its incident edges is new or
//    gone.
// The result equals build() array for array (the tests compare them); only
// the edge grid keeps the old cell layout.
#include <algorithm>
#include <iterator>

#include "free_space.h"
#include "incremental.h"

namespace navcore::detail {

bool EdgeGrid::patch(const EdgeGrid& old, std::span<const Location> locations,
                     std::span<const BoundaryEdge> edges, std::span<const std::uint32_t> new_of_old,
                     std::span<const std::uint32_t> fresh) {
  if (old.nx_ == 0) return false;
  // A fresh edge must lie where the old grid has cells (its walk drops what
  // lies outside).
  const double max_x = old.cell_ * (old.nx_ - 1), max_y = old.cell_ * (old.ny_ - 1);
  for (std::uint32_t e : fresh) {
    for (std::uint32_t v : {edges[e].a, edges[e].b}) {
      const double x = static_cast<double>(locations[v].p.x - old.origin_x_);
      const double y = static_cast<double>(locations[v].p.y - old.origin_y_);
      if (x < 0 || y < 0 || x > max_x || y > max_y) return false;
    }
  }
  origin_x_ = old.origin_x_;
  origin_y_ = old.origin_y_;
  cell_ = old.cell_;
  pad_ = old.pad_;
  nx_ = old.nx_;
  ny_ = old.ny_;
  const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  auto walk = [&](const BoundaryEdge& e, auto&& visit) {
    for_cells_of_segment(static_cast<double>(locations[e.a].p.x - origin_x_),
                         static_cast<double>(locations[e.a].p.y - origin_y_),
                         static_cast<double>(locations[e.b].p.x - origin_x_),
                         static_cast<double>(locations[e.b].p.y - origin_y_), visit);
  };
  offsets_.assign(cells + 1, 0);
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::uint32_t k = old.offsets_[c]; k < old.offsets_[c + 1]; ++k)
      offsets_[c + 1] += new_of_old[old.items_[k]] != kNoIndex ? 1 : 0;
  }
  for (std::uint32_t e : fresh) {
    walk(edges[e], [&](std::size_t c) {
      ++offsets_[c + 1];
      return true;
    });
  }
  for (std::size_t c = 0; c < cells; ++c) offsets_[c + 1] += offsets_[c];
  items_.resize(offsets_[cells]);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::size_t c = 0; c < cells; ++c) {
    for (std::uint32_t k = old.offsets_[c]; k < old.offsets_[c + 1]; ++k) {
      const std::uint32_t e = new_of_old[old.items_[k]];
      if (e != kNoIndex) items_[fill[c]++] = e;
    }
  }
  for (std::uint32_t e : fresh) {
    walk(edges[e], [&](std::size_t c) {
      items_[fill[c]++] = e;
      return true;
    });
  }
  return true;
}

void FreeSpace::build(std::vector<std::vector<IPoint>> rings, bool bounded, const FreeSpace* previous,
                      SpaceChange* change) {
  build_reusing(rings, bounded, previous, change);
}

void FreeSpace::build_reusing(std::vector<std::vector<IPoint>>& rings, bool bounded,
                              const FreeSpace* previous, SpaceChange* change, const RingOrigins* origins) {
  if (change) change->valid = false;
  ring_of_input_.clear();
  if (previous && previous->bounded_ == bounded) {
    bounded_ = bounded;
    if (patch(*previous, rings, change, origins)) {
      input_serial_ = origins ? origins->serial : 0;
      return;
    }
  }
  // A patch that gave up late has simplified the rings it was not told
  // about and dropped the empty ones already (ring_of_input_ says where
  // each went); the build simplifies the rest, drops no more (those it was
  // told about simplified to something before), and its map is composed
  // with that one.
  std::vector<std::uint32_t> dropped = std::move(ring_of_input_);
  build(std::move(rings), bounded);
  if (!dropped.empty()) {
    for (std::uint32_t& r : dropped) r = r == kNoIndex ? kNoIndex : ring_of_input_[r];
    ring_of_input_ = std::move(dropped);
  }
  input_serial_ = origins ? origins->serial : 0;
}

bool FreeSpace::patch(const FreeSpace& old, std::vector<std::vector<IPoint>>& rings, SpaceChange* change,
                      const RingOrigins* origins) {
  if (old.grid_.empty() || old.ring_hash_index_.size() != old.ring_count() ||
      old.ring_boxes_.size() != old.ring_count() || old.ring_hull_offsets_.size() != old.ring_count() + 1)
    return false;
  const std::size_t R0 = old.ring_count();
  // 0. A ring the maker says `old` was made from too (its position in the
  // output `old` came from) is the old ring that one became, simplified
  // already, or nothing if it simplified to nothing. The others are
  // simplified here. The empty ones are dropped, the others keep their order.
  const bool hinted = origins && origins->serial != 0 && old.input_serial_ != 0 &&
                      old.input_serial_ == origins->previous_serial &&
                      origins->previous_position.size() == rings.size();
  std::vector<std::uint32_t> old_ring_of;  // per ring: the old ring it is (kNoIndex: not known yet)
  old_ring_of.reserve(rings.size());
  ring_of_input_.assign(rings.size(), kNoIndex);
  std::uint32_t R = 0;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    std::uint32_t o = kNoIndex;
    if (hinted && origins->previous_position[r] != kNoIndex &&
        origins->previous_position[r] < old.ring_of_input_.size()) {
      o = old.ring_of_input_[origins->previous_position[r]];
      if (o == kNoIndex) continue;  // it simplified to nothing before
    } else {
      simplify_ring(rings[r]);
      if (rings[r].empty()) continue;
    }
    ring_of_input_[r] = R;
    if (R != r) std::swap(rings[R], rings[r]);
    old_ring_of.push_back(o);
    ++R;
  }
  rings.resize(R);

  // 1. The other rings both spaces have, matched by content (the old split
  // ring without its inserted vertices is the old simplified ring).
  const auto& old_by_hash = old.ring_hash_index_;
  // (Old split ring o's vertex i is where edge ring_edge_offsets_[o] + i starts.)
  auto same_ring = [&](const std::vector<IPoint>& ring, std::uint32_t o) {
    std::size_t k = 0;
    for (std::uint32_t e = old.ring_edge_offsets_[o]; e < old.ring_edge_offsets_[o + 1]; ++e) {
      if (old.edge_starts_inserted_[e]) continue;
      if (k >= ring.size() || !(old.edge_from(e) == ring[k])) return false;
      ++k;
    }
    return k == ring.size();
  };
  std::vector<std::uint64_t> hashes(R);
  std::vector<std::uint8_t> old_ring_kept(R0, 0);
  for (std::uint32_t r = 0; r < R; ++r) {
    if (old_ring_of[r] != kNoIndex) old_ring_kept[old_ring_of[r]] = 1;
  }
  for (std::uint32_t r = 0; r < R; ++r) {
    if (old_ring_of[r] != kNoIndex) continue;
    hashes[r] = ring_hash(rings[r]);
    auto it = std::lower_bound(old_by_hash.begin(), old_by_hash.end(), hashes[r],
                               [](const auto& entry, std::uint64_t h) { return entry.first < h; });
    for (; it != old_by_hash.end() && it->first == hashes[r]; ++it) {
      if (!old_ring_kept[it->second] && same_ring(rings[r], it->second)) {
        old_ring_of[r] = it->second;
        old_ring_kept[it->second] = 1;
        break;
      }
    }
  }

  // 2. The boxes around the rings that differ (one per ring, overlapping
  // ones merged: an edit's old and new place far apart stay two small boxes).
  std::vector<ChangeBox> ring_boxes;
  std::size_t changed_vertices = 0, total_vertices = 0;
  auto box_of_ring = [](const std::vector<IPoint>& ring) {
    ChangeBox b{ring[0].x, ring[0].y, ring[0].x, ring[0].y};
    for (const IPoint& p : ring) b.add(p);
    return b;
  };
  for (std::uint32_t o = 0; o < R0; ++o) {
    const std::uint32_t off = old.ring_edge_offsets_[o], end = old.ring_edge_offsets_[o + 1];
    if (old_ring_kept[o] || off == end) continue;
    ChangeBox b{old.edge_from(off).x, old.edge_from(off).y, old.edge_from(off).x, old.edge_from(off).y};
    for (std::uint32_t e = off; e < end; ++e) b.add(old.edge_from(e));
    ring_boxes.push_back(b);
    changed_vertices += end - off;
  }
  // (A kept ring's vertices: its old ring's, without the inserted ones; the
  // ring itself may be unsimplified.)
  auto for_each_vertex = [&](std::uint32_t r, auto&& f) {
    if (const std::uint32_t o = old_ring_of[r]; o != kNoIndex) {
      for (std::uint32_t e = old.ring_edge_offsets_[o]; e < old.ring_edge_offsets_[o + 1]; ++e) {
        if (!old.edge_starts_inserted_[e]) f(old.edge_from(e));
      }
    } else {
      for (const IPoint& p : rings[r]) f(p);
    }
  };
  // Per ring, its box: a kept ring's is its old one (the split only inserts
  // points on its edges), a new ring's its own.
  std::vector<RingBox> boxes_of_rings(R);
  for (std::uint32_t r = 0; r < R; ++r) {
    const std::uint32_t o = old_ring_of[r];
    total_vertices +=
        o != kNoIndex ? old.ring_edge_offsets_[o + 1] - old.ring_edge_offsets_[o] : rings[r].size();
    if (o != kNoIndex) {
      boxes_of_rings[r] = old.ring_boxes_[o];
      continue;
    }
    const ChangeBox b = box_of_ring(rings[r]);
    boxes_of_rings[r] = {b.x0, b.y0, b.x1, b.y1};
    ring_boxes.push_back(b);
    changed_vertices += rings[r].size();
  }
  // A change of a quarter of everything: build.
  if (4 * changed_vertices > total_vertices + 64) return false;
  const std::vector<ChangeBox> boxes = merge_overlapping_boxes(std::move(ring_boxes));
  const bool any_change = !boxes.empty();
  // (Most points lie outside the boxes' hull: one test rejects them.)
  ChangeBox hull = any_change ? boxes[0] : ChangeBox{0, 0, -1, -1};
  for (const ChangeBox& b : boxes) hull.add(b);
  auto in_boxes = [&](IPoint p) {
    return hull.contains(p) &&
           std::any_of(boxes.begin(), boxes.end(), [&](const ChangeBox& b) { return b.contains(p); });
  };
  auto touches_boxes = [&](IPoint a, IPoint b) {
    return std::any_of(boxes.begin(), boxes.end(),
                       [&](const ChangeBox& x) { return segment_touches_box(a, b, x); });
  };

  // The new points inside the boxes: the vertices of the new rings there.
  std::vector<IPoint> box_points;
  auto ring_meets = [](const RingBox& r, const ChangeBox& b) {
    return r.x0 <= b.x1 && b.x0 <= r.x1 && r.y0 <= b.y1 && b.y0 <= r.y1;
  };
  if (any_change) {
    for (std::uint32_t r = 0; r < R; ++r) {
      if (!ring_meets(boxes_of_rings[r], hull)) continue;  // no vertex in a box
      for_each_vertex(r, [&](IPoint p) {
        if (in_boxes(p)) box_points.push_back(p);
      });
    }
    std::sort(box_points.begin(), box_points.end());
    box_points.erase(std::unique(box_points.begin(), box_points.end()), box_points.end());
  }

  // 3. Split rings, one flat list (ring r's vertices from split_offsets[r]):
  // pieces of original edges that miss the box are copied (with the old edge
  // each vertex starts), the others split again.
  std::vector<IPoint> split_points;
  std::vector<std::uint32_t> split_offsets(1, 0);
  split_offsets.reserve(R + 1);
  split_points.reserve(old.edges_.size() + 64);
  std::vector<std::uint8_t> inserted;
  std::vector<std::uint32_t>
      old_edge_of_vertex;  // per new edge (= vertex), the old edge it equals, or kNoIndex
  inserted.reserve(old.edge_starts_inserted_.size() + 64);
  old_edge_of_vertex.reserve(inserted.capacity());
  std::vector<IPoint> hits;
  auto split_again = [&](IPoint a, IPoint b) {
    hits.clear();
    auto consider = [&](IPoint c) {
      if (!(c == a) && !(c == b) && orient(a, b, c) == 0 && strictly_between(a, b, c)) hits.push_back(c);
    };
    // Within one box (convex) the segment meets only points of the boxes.
    const bool within_one_box = std::any_of(
        boxes.begin(), boxes.end(), [&](const ChangeBox& x) { return x.contains(a) && x.contains(b); });
    if (!within_one_box) {
      old.grid_.for_each_near_segment(a, b, [&](std::uint32_t e) {
        for (IPoint c : {old.edge_from(e), old.edge_to(e)}) {
          if (!in_boxes(c)) consider(c);
        }
        return true;
      });
    }
    for (const IPoint& c : box_points) consider(c);  // few: the boxes are small
    std::sort(hits.begin(), hits.end());
    hits.erase(std::unique(hits.begin(), hits.end()), hits.end());
    std::sort(hits.begin(), hits.end(), [&](IPoint u, IPoint v) { return dist2(a, u) < dist2(a, v); });
  };
  auto push = [&](IPoint p, std::uint8_t was_inserted, std::uint32_t old_edge) {
    split_points.push_back(p);
    inserted.push_back(was_inserted);
    old_edge_of_vertex.push_back(old_edge);
  };
  auto push_split = [&](IPoint a, IPoint b) {
    push(a, 0, kNoIndex);
    split_again(a, b);
    for (const IPoint& c : hits) push(c, 1, kNoIndex);
  };
  for (std::uint32_t r = 0; r < R; ++r) {
    const std::uint32_t o = old_ring_of[r];
    if (o == kNoIndex) {
      const auto& ring = rings[r];
      for (std::size_t i = 0; i < ring.size(); ++i) push_split(ring[i], ring[(i + 1) % ring.size()]);
    } else {
      const std::uint32_t off = old.ring_edge_offsets_[o];
      const std::size_t n = old.ring_edge_offsets_[o + 1] - off;
      auto split = [&](std::size_t i) { return old.edge_from(off + static_cast<std::uint32_t>(i)); };
      // A ring whose box misses every change box has no edge that touches
      // one: copied whole (most rings), by its old edges only (its points
      // are never read: every vertex has its old edge).
      const bool far = !any_change || std::none_of(boxes.begin(), boxes.end(), [&](const ChangeBox& x) {
        return ring_meets(boxes_of_rings[r], x);
      });
      if (far) {
        const std::size_t at = split_points.size();
        split_points.resize(at + n);
        old_edge_of_vertex.resize(at + n);
        for (std::size_t t = 0; t < n; ++t) old_edge_of_vertex[at + t] = off + static_cast<std::uint32_t>(t);
        inserted.insert(inserted.end(), old.edge_starts_inserted_.begin() + off,
                        old.edge_starts_inserted_.begin() + off + static_cast<std::ptrdiff_t>(n));
        split_offsets.push_back(static_cast<std::uint32_t>(split_points.size()));
        continue;
      }
      // Original vertices are the ones the split did not insert; vertex 0 is one.
      for (std::size_t i = 0; i < n;) {
        std::size_t j = i + 1;
        while (j < n && old.edge_starts_inserted_[off + j]) ++j;
        const IPoint a = split(i), b = split(j % n);
        if (any_change && touches_boxes(a, b)) {
          push_split(a, b);
        } else {
          for (std::size_t t = i; t < j; ++t)
            push(split(t), old.edge_starts_inserted_[off + t], off + static_cast<std::uint32_t>(t));
        }
        i = j;
      }
    }
    split_offsets.push_back(static_cast<std::uint32_t>(split_points.size()));
  }

  // 4. Locations: the old ones outside the box and the new points inside it.
  patch_removed_.clear();
  const auto L0 = old.locations();
  std::vector<std::uint32_t> new_loc_of_old(L0.size(), kNoIndex);
  std::vector<std::uint32_t> old_loc_of_new;
  old_loc_of_new.reserve(L0.size() + box_points.size());
  // (Sized for the most there can be, written in place, trimmed after.)
  locations_.assign(L0.size() + box_points.size(), Location{});
  std::size_t location_count = 0;
  auto push_location = [&](IPoint p) { locations_[location_count++].p = p; };
  for (std::size_t i = 0, j = 0; i < L0.size() || j < box_points.size();) {
    const auto next = static_cast<std::uint32_t>(location_count);
    if (i < L0.size() && j < box_points.size() && L0[i].p == box_points[j]) {
      new_loc_of_old[i] = next;
      old_loc_of_new.push_back(static_cast<std::uint32_t>(i));
      push_location(box_points[j]);
      ++i;
      ++j;
    } else if (j == box_points.size() || (i < L0.size() && L0[i].p < box_points[j])) {
      if (!any_change || !in_boxes(L0[i].p)) {
        new_loc_of_old[i] = next;
        old_loc_of_new.push_back(static_cast<std::uint32_t>(i));
        push_location(L0[i].p);
      } else {
        patch_removed_.push_back(static_cast<std::uint32_t>(i));  // gone (in order)
      }
      ++i;
    } else {
      old_loc_of_new.push_back(kNoIndex);
      push_location(box_points[j]);
      ++j;
    }
  }
  locations_.resize(location_count);
  auto loc_at = [&](IPoint p) {
    return static_cast<std::uint32_t>(
        std::lower_bound(locations_.begin(), locations_.end(), p,
                         [](const Location& l, const IPoint& q) { return l.p < q; }) -
        locations_.begin());
  };

  // 5. Edges, ring by ring; which are carried over and which are fresh.
  edges_.clear();
  edges_.reserve(inserted.size());
  ring_edge_offsets_.assign(1, 0);
  std::vector<std::uint32_t> vertex_locs(split_points.size());
  for (std::size_t v = 0; v < split_points.size(); ++v) {
    const std::uint32_t old_edge = old_edge_of_vertex[v];
    vertex_locs[v] = old_edge != kNoIndex ? new_loc_of_old[old.edges_[old_edge].a] : loc_at(split_points[v]);
  }
  for (std::uint32_t r = 0; r < R; ++r) {
    const std::uint32_t first = split_offsets[r], end = split_offsets[r + 1];
    for (std::uint32_t v = first; v < end; ++v)
      edges_.push_back({vertex_locs[v], vertex_locs[v + 1 < end ? v + 1 : first]});
    ring_edge_offsets_.push_back(end);
  }
  ring_boxes_ = std::move(boxes_of_rings);
  // Hulls: a kept ring's is its old one (the points the split inserts lie on
  // its edges, and a hull keeps no point in line), a new ring's its own.
  ring_hull_offsets_.assign(1, 0);
  ring_hull_points_.clear();
  std::vector<IPoint> hull_scratch;
  for (std::uint32_t r = 0; r < R; ++r) {
    if (const std::uint32_t o = old_ring_of[r]; o != kNoIndex) {
      const auto old_hull = old.ring_hull(o);
      ring_hull_points_.insert(ring_hull_points_.end(), old_hull.begin(), old_hull.end());
    } else {
      hull_scratch.assign(rings[r].begin(), rings[r].end());
      append_convex_hull(hull_scratch, ring_hull_points_);
    }
    ring_hull_offsets_.push_back(static_cast<std::uint32_t>(ring_hull_points_.size()));
  }
  std::vector<std::uint32_t> new_edge_of_old(old.edges_.size(), kNoIndex);
  std::vector<std::uint32_t> fresh;
  std::vector<std::uint8_t> dirty(locations_.size(), 0);
  for (std::uint32_t e = 0; e < edges_.size(); ++e) {
    std::uint32_t old_edge = old_edge_of_vertex[e];
    if (old_edge == kNoIndex) {
      // Split again the same way (a long edge near the change): still the old edge.
      const std::uint32_t oa = old_loc_of_new[edges_[e].a], ob = old_loc_of_new[edges_[e].b];
      if (oa != kNoIndex && ob != kNoIndex) {
        for (std::uint32_t f : old.incident_edges(oa)) {
          if (old.edges_[f].a == oa && old.edges_[f].b == ob && new_edge_of_old[f] == kNoIndex) old_edge = f;
        }
      }
    }
    if (old_edge != kNoIndex) {
      new_edge_of_old[old_edge] = e;
    } else {
      fresh.push_back(e);
      dirty[edges_[e].a] = dirty[edges_[e].b] = 1;
    }
  }
  for (std::uint32_t e = 0; e < old.edges_.size(); ++e) {
    if (new_edge_of_old[e] != kNoIndex) continue;
    for (std::uint32_t v : {old.edges_[e].a, old.edges_[e].b}) {
      if (new_loc_of_old[v] != kNoIndex) dirty[new_loc_of_old[v]] = 1;
    }
  }

  // 6. Incidence, then wedges: copied where no incident edge changed.
  index_incidence();
  wedges_.clear();
  wedges_.reserve(edges_.size());
  patch_changed_.clear();  // (the locations made again here: new, or with a changed incident edge)
  for (std::uint32_t l = 0; l < locations_.size(); ++l) {
    const std::uint32_t o = old_loc_of_new[l];
    if (o == kNoIndex || dirty[l]) {
      append_wedges(l);
      patch_changed_.push_back(l);
      continue;
    }
    Location& L = locations_[l];
    L = L0[o];
    L.first_wedge = static_cast<std::uint32_t>(wedges_.size());
    wedges_.insert(wedges_.end(), old.wedges_.begin() + L0[o].first_wedge,
                   old.wedges_.begin() + L0[o].first_wedge + L0[o].wedge_count);
  }
  // The new hash index: the old one with the kept rings renumbered (still in
  // hash order), merged with the new rings' entries.
  {
    std::vector<std::uint32_t> new_ring_of_old(R0, kNoIndex);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> added;
    for (std::uint32_t r = 0; r < R; ++r) {
      if (old_ring_of[r] != kNoIndex) {
        new_ring_of_old[old_ring_of[r]] = r;
      } else {
        added.emplace_back(hashes[r], r);
      }
    }
    std::sort(added.begin(), added.end());
    std::vector<std::pair<std::uint64_t, std::uint32_t>> kept;
    kept.reserve(R);
    for (const auto& [h, o] : old.ring_hash_index_) {
      if (new_ring_of_old[o] != kNoIndex) kept.emplace_back(h, new_ring_of_old[o]);
    }
    ring_hash_index_.clear();
    ring_hash_index_.reserve(R);
    std::merge(kept.begin(), kept.end(), added.begin(), added.end(), std::back_inserter(ring_hash_index_),
               [](const auto& a, const auto& b) { return a.first < b.first; });
  }
  edge_starts_inserted_ = std::move(inserted);
  mesh_.reset();

  // 7. The edge grid, patched in its old layout when the new edges fit in it.
  if (!grid_.patch(old.grid_, locations_, edges_, new_edge_of_old, fresh)) {
    std::vector<IPoint> pts(locations_.size());
    for (std::size_t l = 0; l < locations_.size(); ++l) pts[l] = locations_[l].p;
    grid_.build(pts, edges_);
  }
  patched_ = true;
  // What changed, kept with the space (diff_free_spaces reads it) and given
  // to the caller.
  serial_ = next_serial();
  patched_from_ = old.serial_;
  patch_old_of_new_ = std::move(old_loc_of_new);
  if (change) {
    change->valid = true;
    change->new_of_old = std::move(new_loc_of_old);
    change->old_of_new = patch_old_of_new_;
    change->changed = patch_changed_;
    change->removed = patch_removed_;
  }
  return true;
}

}  // namespace navcore::detail
