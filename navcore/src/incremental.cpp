// incremental.cpp: carrying a visibility roadmap over to a changed free space
// (see incremental.h for why this equals a rebuild).
#include "incremental.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "array_pool.h"
#include "expansion.h"
#include "visibility.h"

namespace navcore::detail {

namespace {

ChangeBox box_of(IPoint p) { return {p.x, p.y, p.x, p.y}; }

/// The open cone of directions from q (outside the box) towards the box:
/// bounded by the two corner directions every other corner lies between.
VisibilityMesh::Cone cone_towards(IPoint q, const ChangeBox& box) {
  const IPoint corners[4] = {sub({box.x0, box.y0}, q), sub({box.x1, box.y0}, q), sub({box.x1, box.y1}, q),
                             sub({box.x0, box.y1}, q)};
  VisibilityMesh::Cone cone{corners[0], corners[0]};
  for (const IPoint& c : corners) {
    if (cross_sign(cone.right, c) < 0) cone.right = c;
    if (cross_sign(c, cone.left) < 0) cone.left = c;
  }
  return cone;
}

// A direction that no difference of two points below 2^53 is parallel to
// (coprime coordinates beyond that range), so that of every such difference
// d and of -d exactly one lies strictly counter-clockwise of it, within half
// a turn: the "upper" one. A new edge is looked for from the end that sees
// the other in an upper direction only, and entered at both ends.
constexpr IPoint kSplitDirection{(i64{1} << 62) - 57, (i64{1} << 61) - 1};
bool upper_direction(IPoint d) { return cross_sign(kSplitDirection, d) > 0; }

// The open cone (under half a turn) cut down to its upper directions; false
// when it has none. Going counter-clockwise the cone can cross into the
// upper side only at kSplitDirection and out of it only at its opposite.
bool cut_to_upper(VisibilityMesh::Cone& cone) {
  const int sr = cross_sign(kSplitDirection, cone.right), sl = cross_sign(kSplitDirection, cone.left);
  if (sr > 0 && sl > 0) return true;
  if (sr <= 0 && sl <= 0) return false;
  if (sr <= 0) {
    cone.right = kSplitDirection;
  } else {
    cone.left = IPoint{-kSplitDirection.x, -kSplitDirection.y};
  }
  return true;
}

/// Can an edge leaving a node in a direction strictly inside `cone` be
/// tangent to the node's hull (tangent_ranges: two closed ranges)? When not,
/// no edge of the node passes through the cone's box, and it need not look.
bool cone_meets_tangent_ranges(const FreeSpace& fs, std::uint32_t loc, const VisibilityMesh::Cone& cone) {
  DirectionRange ranges[2];
  tangent_ranges(fs, loc, ranges);
  auto in_cone = [&](IPoint d) { return cross_sign(cone.right, d) > 0 && cross_sign(d, cone.left) > 0; };
  for (const DirectionRange& r : ranges) {
    // A closed range and an open cone share a direction iff an end of the
    // range lies inside the cone, or the cone starts in [from, to).
    const bool starts_inside =
        (cross_sign(r.from, cone.right) == 0 && dot(r.from.x, r.from.y, cone.right.x, cone.right.y) > 0) ||
        angle_less_from(r.from, cone.right, r.to);
    if (in_cone(r.from) || in_cone(r.to) || starts_inside) return true;
  }
  return false;
}

bool same_location(const FreeSpace& a, std::uint32_t i, const FreeSpace& b, std::uint32_t j) {
  const Location& la = a.locations()[i];
  const Location& lb = b.locations()[j];
  if (!(la.p == lb.p) || la.wedge_count != lb.wedge_count) return false;
  for (std::uint32_t k = 0; k < la.wedge_count; ++k) {
    const Wedge& wa = a.wedges()[la.first_wedge + k];
    const Wedge& wb = b.wedges()[lb.first_wedge + k];
    if (!(wa.r1 == wb.r1) || !(wa.r2 == wb.r2)) return false;
  }
  return true;
}

/// A changed location's item box: its point and its incident boundary edges.
/// A boundary edge is stored as its two end locations' wedges, whose rays are
/// the exact vectors to the neighbouring ring vertices (not just directions),
/// so an edge with an unchanged end exists in both spaces; every edge that
/// differs therefore has both ends among the changed locations and lies in
/// their boxes. (An old edge split by a new location in its middle changes
/// the wedge vectors at both of its ends, so both ends count as changed and
/// the old edge lies in their boxes.)
ChangeBox location_box(const FreeSpace& fs, std::uint32_t loc) {
  ChangeBox b = box_of(fs.locations()[loc].p);
  for (std::uint32_t e : fs.incident_edges(loc)) {
    b.add(fs.edge_from(e));
    b.add(fs.edge_to(e));
  }
  return b;
}

/// Groups item boxes into disjoint clusters (boxes that overlap are merged).
std::vector<ChangeBox> merge_boxes(std::vector<ChangeBox> boxes) {
  // Overlapping boxes merged; many far-apart clusters are one box (cheaper than many cones).
  boxes = merge_overlapping_boxes(std::move(boxes));
  // Two clusters close together (an obstacle's old and new place after a
  // move): one box around both costs one look per node instead of two, and
  // is not much bigger (its half-perimeter at most twice theirs together).
  // Any boxes covering the changed items are correct; this only trades.
  auto half_perimeter = [](const ChangeBox& b) { return (b.x1 - b.x0) + (b.y1 - b.y0); };
  for (bool joined = true; joined && boxes.size() > 1;) {
    joined = false;
    for (std::size_t i = 0; i < boxes.size() && !joined; ++i) {
      for (std::size_t j = i + 1; j < boxes.size() && !joined; ++j) {
        ChangeBox both = boxes[i];
        both.add(boxes[j]);
        if (half_perimeter(both) / 2 > half_perimeter(boxes[i]) + half_perimeter(boxes[j])) continue;
        boxes[i] = both;
        boxes.erase(boxes.begin() + static_cast<std::ptrdiff_t>(j));
        joined = true;
      }
    }
  }
  return boxes;
}

}  // namespace

std::vector<ChangeBox> merge_overlapping_boxes(std::vector<ChangeBox> boxes) {
  bool merged = true;
  while (merged) {
    merged = false;
    std::sort(boxes.begin(), boxes.end(), [](const ChangeBox& a, const ChangeBox& b) { return a.x0 < b.x0; });
    std::vector<ChangeBox> out;
    for (const ChangeBox& b : boxes) {
      bool joined = false;
      for (auto it = out.rbegin(); it != out.rend(); ++it) {
        if (it->overlaps(b)) {
          it->add(b);
          joined = merged = true;
          break;
        }
      }
      if (!joined) out.push_back(b);
    }
    boxes.swap(out);
  }
  // Many far-apart clusters: one box is cheaper to test against than many.
  if (boxes.size() > 16) {
    ChangeBox all = boxes[0];
    for (const ChangeBox& b : boxes) all.add(b);
    boxes.assign(1, all);
  }
  return boxes;
}

bool segment_touches_box(IPoint a, IPoint b, const ChangeBox& box) {
  if (std::max(a.x, b.x) < box.x0 || std::min(a.x, b.x) > box.x1 || std::max(a.y, b.y) < box.y0 ||
      std::min(a.y, b.y) > box.y1)
    return false;
  // The bounding boxes overlap: the segment meets the box unless all four
  // corners lie strictly on one side of its line.
  const int s1 = orient(a, b, {box.x0, box.y0}), s2 = orient(a, b, {box.x1, box.y0});
  const int s3 = orient(a, b, {box.x1, box.y1}), s4 = orient(a, b, {box.x0, box.y1});
  return !((s1 > 0 && s2 > 0 && s3 > 0 && s4 > 0) || (s1 < 0 && s2 < 0 && s3 < 0 && s4 < 0));
}

void size_adjacency(Roadmap::Impl* impl, std::size_t entries, bool sides) {
  resize_from_pool(impl->targets, entries);
  resize_from_pool(impl->lengths, entries);
  if (!sides) return;
  resize_from_pool(impl->depart_side, entries);
  resize_from_pool(impl->arrive_side, entries);
}

void copy_kept_rows(const Roadmap::Impl& old, const std::vector<std::int32_t>& new_node_of_old,
                    const std::vector<std::int32_t>& old_node_of_new,
                    const std::vector<std::uint8_t>& rebuilt, bool sides, Roadmap::Impl* impl) {
  const std::size_t n = old_node_of_new.size();
  for (std::size_t u = 0; u < n;) {
    if (rebuilt[u]) {
      ++u;
      continue;
    }
    // A run of kept rows whose old rows are consecutive too: one block.
    const auto first0 = static_cast<std::size_t>(old_node_of_new[u]);
    std::size_t end = u + 1;
    while (end < n && !rebuilt[end] && static_cast<std::size_t>(old_node_of_new[end]) == first0 + (end - u))
      ++end;
    const std::uint32_t ob = old.offsets[first0], oe = old.offsets[first0 + (end - u)];
    const std::uint32_t b = impl->offsets[u];
    // (Through local pointers: the stores would otherwise make the compiler
    // reload the vectors' data pointers at every entry.)
    const std::int32_t* const remap = new_node_of_old.data();
    const std::uint32_t* const from = old.targets.data() + ob;
    std::uint32_t* const to = impl->targets.data() + b;
    for (std::uint32_t k = 0; k < oe - ob; ++k) to[k] = static_cast<std::uint32_t>(remap[from[k]]);
    std::copy(old.lengths.begin() + ob, old.lengths.begin() + oe, impl->lengths.begin() + b);
    if (sides) {
      std::copy(old.depart_side.begin() + ob, old.depart_side.begin() + oe, impl->depart_side.begin() + b);
      std::copy(old.arrive_side.begin() + ob, old.arrive_side.begin() + oe, impl->arrive_side.begin() + b);
    }
    u = end;
  }
}

void recycle_adjacency(Roadmap::Impl& impl) {
  give_to_pool(std::move(impl.targets));
  give_to_pool(std::move(impl.lengths));
  give_to_pool(std::move(impl.depart_side));
  give_to_pool(std::move(impl.arrive_side));
  give_to_pool(std::move(impl.cone_choice));
}

std::size_t roadmap_memory_bytes(const Roadmap::Impl& impl) {
  return impl.space->memory_bytes() + impl.offsets.capacity() * 4 + impl.targets.capacity() * 4 +
         impl.lengths.capacity() * 8 + impl.node_location.capacity() * 4 + impl.location_node.capacity() * 4 +
         impl.node_point.capacity() * sizeof(IPoint) + impl.node_world.capacity() * sizeof(Vec2) +
         impl.depart_side.capacity() + impl.arrive_side.capacity() + impl.cone_choice.capacity() * 4 +
         impl.cone_reach2.capacity() * 8;
}

BoxSight::BoxSight(const FreeSpace& fs0, const FreeSpace& fs1, const std::vector<ChangeBox>& boxes,
                   std::size_t max_steps) {
  if (max_steps == 0) {
    blind_ = gave_up_ = true;
    return;
  }
  auto seeing = [&](const FreeSpace& fs, const ChangeBox& box) {
    std::vector<std::uint8_t> sees(fs.locations().size(), 0);
    if (fs.mesh() == nullptr ||
        !fs.mesh()->mark_locations_seeing_box(fs, {box.x0, box.y0}, {box.x1, box.y1}, sees, max_steps)) {
      sees.assign(sees.size(), 1);
      gave_up_ = true;
    }
    return sees;
  };
  for (const ChangeBox& box : boxes) {
    now_.push_back(seeing(fs1, box));
    if (boxes.size() > 1) before_.push_back(seeing(fs0, box));
  }
}

FreeSpaceDiff diff_free_spaces(const FreeSpace& fs0, const FreeSpace& fs1) {
  if (fs0.serial() == 0 || fs1.patched_from() != fs0.serial()) return diff_free_spaces_by_points(fs0, fs1);
  // fs1 was patched from fs0: its patch knows the matching. A location it
  // did not mark changed kept its point and its wedges; a marked one that
  // had an old location is compared. The item boxes come in the same order
  // as diff_free_spaces_by_points makes them (point order, an old box before
  // a new one at the same point).
  const auto locs0 = fs0.locations();
  const auto locs1 = fs1.locations();
  const auto old_of_new = fs1.patch_old_of_new();
  const auto changed = fs1.patch_changed();
  const auto removed = fs1.patch_removed();
  FreeSpaceDiff diff;
  diff.loc_new_of_old.assign(locs0.size(), -1);
  diff.loc1_unchanged.assign(locs1.size(), 0);
  for (std::uint32_t j = 0; j < old_of_new.size(); ++j) {
    const std::uint32_t i = old_of_new[j];
    if (i == kNoIndex) continue;
    diff.loc_new_of_old[i] = static_cast<std::int32_t>(j);
    diff.loc1_unchanged[j] = 1;
  }
  std::vector<ChangeBox> item_boxes;
  std::size_t r = 0, c = 0;
  while (r < removed.size() || c < changed.size()) {
    if (c == changed.size() || (r < removed.size() && locs0[removed[r]].p < locs1[changed[c]].p)) {
      item_boxes.push_back(location_box(fs0, removed[r++]));
      continue;
    }
    const std::uint32_t j = changed[c++], i = old_of_new[j];
    if (i == kNoIndex) {
      item_boxes.push_back(location_box(fs1, j));
    } else if (!same_location(fs0, i, fs1, j)) {
      diff.loc_new_of_old[i] = -1;
      diff.loc1_unchanged[j] = 0;
      item_boxes.push_back(location_box(fs0, i));
      item_boxes.push_back(location_box(fs1, j));
    }
  }
  diff.changed_items = item_boxes.size();
  diff.boxes = merge_boxes(std::move(item_boxes));
  return diff;
}

FreeSpaceDiff diff_free_spaces_by_points(const FreeSpace& fs0, const FreeSpace& fs1) {
  const auto locs0 = fs0.locations();
  const auto locs1 = fs1.locations();
  // Match locations (both sorted by point); unmatched or different ones are
  // the changed items.
  FreeSpaceDiff diff;
  diff.loc_new_of_old.assign(locs0.size(), -1);
  diff.loc1_unchanged.assign(locs1.size(), 0);
  std::vector<ChangeBox> item_boxes;
  std::size_t i = 0, j = 0;
  while (i < locs0.size() || j < locs1.size()) {
    if (j == locs1.size() || (i < locs0.size() && locs0[i].p < locs1[j].p)) {
      item_boxes.push_back(location_box(fs0, static_cast<std::uint32_t>(i++)));
    } else if (i == locs0.size() || locs1[j].p < locs0[i].p) {
      item_boxes.push_back(location_box(fs1, static_cast<std::uint32_t>(j++)));
    } else {
      if (same_location(fs0, static_cast<std::uint32_t>(i), fs1, static_cast<std::uint32_t>(j))) {
        diff.loc_new_of_old[i] = static_cast<std::int32_t>(j);
        diff.loc1_unchanged[j] = 1;
      } else {
        item_boxes.push_back(location_box(fs0, static_cast<std::uint32_t>(i)));
        item_boxes.push_back(location_box(fs1, static_cast<std::uint32_t>(j)));
      }
      ++i;
      ++j;
    }
  }
  diff.changed_items = item_boxes.size();
  diff.boxes = merge_boxes(std::move(item_boxes));
  return diff;
}

void carry_nodes(const Roadmap::Impl& old, const FreeSpace& fs1, const FreeSpaceDiff& diff,
                 std::uint64_t world_version, Roadmap::Impl* impl, std::vector<std::int32_t>* new_node_of_old,
                 std::vector<std::int32_t>* old_node_of_new) {
  const auto locs1 = fs1.locations();
  impl->options = old.options;
  impl->world_version = world_version;
  impl->location_node.assign(locs1.size(), -1);
  const std::size_t expected = old.node_location.size() + 64;  // an edit adds a few nodes
  impl->node_location.reserve(expected);
  impl->node_point.reserve(expected);
  impl->node_world.reserve(expected);
  for (std::uint32_t j = 0; j < locs1.size(); ++j) {
    if (locs1[j].hull != HullKind::convex) continue;
    impl->location_node[j] = static_cast<std::int32_t>(impl->node_location.size());
    impl->node_location.push_back(j);
    impl->node_point.push_back(locs1[j].p);
    impl->node_world.push_back(to_world(locs1[j].p));
  }
  new_node_of_old->assign(old.node_location.size(), -1);
  old_node_of_new->assign(impl->node_location.size(), -1);
  for (std::uint32_t u0 = 0; u0 < old.node_location.size(); ++u0) {
    const std::int32_t j = diff.loc_new_of_old[old.node_location[u0]];
    if (j < 0) continue;
    const std::int32_t u1 = impl->location_node[static_cast<std::size_t>(j)];
    (*new_node_of_old)[u0] = u1;  // unchanged wedges: still convex, still a node
    (*old_node_of_new)[static_cast<std::size_t>(u1)] = static_cast<std::int32_t>(u0);
  }
}

void finish_carried_roadmap(std::unique_ptr<Roadmap::Impl> impl, std::shared_ptr<const FreeSpace> space,
                            std::chrono::steady_clock::time_point t0,
                            std::chrono::steady_clock::time_point t_rows, IncrementalReport rep,
                            IncrementalReport* report, std::unique_ptr<Roadmap::Impl>* out) {
  impl->stats.ring_vertices = space->locations().size();
  impl->stats.ring_edges = space->edges().size();
  impl->stats.nodes = impl->node_location.size();
  impl->stats.edges = impl->targets.size() / 2;
  const auto t_end = std::chrono::steady_clock::now();
  rep.assemble_ms = std::chrono::duration<double, std::milli>(t_end - t_rows).count();
  impl->stats.graph_ms = std::chrono::duration<double, std::milli>(t_end - t0).count();
  impl->space = std::move(space);
  impl->stats.memory_bytes = roadmap_memory_bytes(*impl);
  impl->stats.incremental = true;
  if (report) *report = rep;
  *out = std::move(impl);
}

namespace {
// The boundary edges of fs1 that are not an edge of fs0 with the same two
// ends, both unchanged locations (diff).
std::vector<std::uint32_t> edges_not_in(const FreeSpace& fs1, const FreeSpace& fs0,
                                        const FreeSpaceDiff& diff) {
  std::vector<std::uint32_t> old_of_new(fs1.locations().size(), kNoIndex);
  for (std::size_t i = 0; i < diff.loc_new_of_old.size(); ++i) {
    if (diff.loc_new_of_old[i] >= 0)
      old_of_new[static_cast<std::size_t>(diff.loc_new_of_old[i])] = static_cast<std::uint32_t>(i);
  }
  const auto edges0 = fs0.edges();
  const auto edges1 = fs1.edges();
  std::vector<std::uint32_t> out;
  for (std::uint32_t e = 0; e < edges1.size(); ++e) {
    const std::uint32_t a0 = old_of_new[edges1[e].a], b0 = old_of_new[edges1[e].b];
    bool same = false;
    if (a0 != kNoIndex && b0 != kNoIndex) {
      for (std::uint32_t e0 : fs0.incident_edges(a0))
        same = same || (edges0[e0].a == a0 && edges0[e0].b == b0);
    }
    if (!same) out.push_back(e);
  }
  return out;
}

// Whether an old edge of node u0, at p, touches the closed box (exact). A
// node's row is two groups, by the side of its hull the edge leaves on, each
// counter-clockwise over its tangent range, which spans less than half a
// turn (build_roadmap). From p outside the box, the directions to the box's
// points form a closed arc [r, l] of less than half a turn, spanned by two
// of its corners; an edge touching the box leaves in that arc. Within a
// group, "d is counter-clockwise of r (or on it)" changes at most once (a
// sweep of less than half a turn meets at most one of r and -r), so it holds
// on a prefix or a suffix of the group, and so does "d is clockwise of l";
// their common interval is found by bisection and only its edges are tested.
bool row_touches_box(const Roadmap::Impl& old, std::uint32_t u0, IPoint p, const ChangeBox& box) {
  const std::uint32_t begin = old.offsets[u0], end = old.offsets[u0 + 1];
  if (begin == end) return false;  // (an empty row: nothing below may read its first entry)
  auto touches = [&](std::uint32_t k) { return segment_touches_box(p, old.node_point[old.targets[k]], box); };
  auto test_all = [&](std::uint32_t lo, std::uint32_t hi) {
    for (std::uint32_t k = lo; k < hi; ++k) {
      if (touches(k)) return true;
    }
    return false;
  };
  if (box.contains(p) || old.depart_side.size() != old.targets.size()) return test_all(begin, end);
  const IPoint corners[4] = {{box.x0, box.y0}, {box.x1, box.y0}, {box.x1, box.y1}, {box.x0, box.y1}};
  IPoint r = sub(corners[0], p), l = r;
  for (int i = 1; i < 4; ++i) {
    const IPoint d = sub(corners[i], p);
    if (cross_sign(r, d) < 0) r = d;
    if (cross_sign(l, d) > 0) l = d;
  }
  auto dir = [&](std::uint32_t k) { return sub(old.node_point[old.targets[k]], p); };
  // The first k in [lo, hi) where f turns true (f: false, then true).
  auto first_where = [](std::uint32_t lo, std::uint32_t hi, auto&& f) {
    while (lo < hi) {
      const std::uint32_t m = lo + (hi - lo) / 2;
      if (f(m)) {
        hi = m;
      } else {
        lo = m + 1;
      }
    }
    return lo;
  };
  // The interval of [lo, hi) where f holds, f holding on a prefix or a suffix.
  auto holding = [&](std::uint32_t lo, std::uint32_t hi,
                     auto&& f) -> std::pair<std::uint32_t, std::uint32_t> {
    if (lo == hi) return {lo, hi};
    if (f(lo)) return {lo, first_where(lo, hi, [&](std::uint32_t k) { return !f(k); })};
    return {first_where(lo, hi, f), hi};
  };
  const std::int8_t first_side = old.depart_side[begin];
  const std::uint32_t mid =
      first_where(begin, end, [&](std::uint32_t k) { return old.depart_side[k] != first_side; });
  for (const auto& [gb, ge] : {std::pair{begin, mid}, std::pair{mid, end}}) {
    const auto [a1, b1] = holding(gb, ge, [&](std::uint32_t k) { return cross_sign(r, dir(k)) >= 0; });
    const auto [a2, b2] = holding(gb, ge, [&](std::uint32_t k) { return cross_sign(dir(k), l) >= 0; });
    if (test_all(std::max(a1, a2), std::min(b1, b2))) return true;
  }
  return false;
}
}  // namespace

bool can_update_incrementally(const Roadmap::Impl& old, const FreeSpace& space) {
  const GraphKind kind = old.options.graph.kind;
  const bool supported = kind == GraphKind::visibility || kind == GraphKind::theta || kind == GraphKind::yao;
  // A cone roadmap carries its nodes' reaches (build and update both make them).
  const bool reaches = kind == GraphKind::visibility || old.cone_reach2.size() == old.node_location.size();
  return supported && reaches && old.space && old.space->mesh() != nullptr && space.mesh() != nullptr;
}

Status update_roadmap(const Roadmap::Impl& old, std::shared_ptr<const FreeSpace> space,
                      std::uint64_t world_version, unsigned threads, std::unique_ptr<Roadmap::Impl>* out,
                      const SpaceGrowth& growth) {
  if (old.options.graph.kind == GraphKind::visibility)
    return update_visibility_roadmap(old, std::move(space), world_version, threads, out, nullptr, growth);
  return update_cone_roadmap(old, std::move(space), world_version, threads, out, nullptr, growth);
}

Status update_visibility_roadmap(const Roadmap::Impl& old, std::shared_ptr<const FreeSpace> space,
                                 std::uint64_t world_version, unsigned threads,
                                 std::unique_ptr<Roadmap::Impl>* out, IncrementalReport* report,
                                 const SpaceGrowth& growth) {
  if (old.options.graph.kind != GraphKind::visibility || !can_update_incrementally(old, *space))
    return Status::invalid("incremental update: needs a visibility roadmap over triangulated free spaces");
  const auto t0 = std::chrono::steady_clock::now();
  const FreeSpace& fs0 = *old.space;
  const FreeSpace& fs1 = *space;
  const auto locs1 = fs1.locations();

  // 1. The changed items, boxed.
  const FreeSpaceDiff diff = diff_free_spaces(fs0, fs1);
  const std::vector<ChangeBox>& boxes = diff.boxes;
  const std::vector<std::uint8_t>& loc1_unchanged = diff.loc1_unchanged;
  IncrementalReport rep;
  rep.changed_items = diff.changed_items;
  rep.boxes = boxes.size();

  const auto t_matched = std::chrono::steady_clock::now();
  rep.match_ms = std::chrono::duration<double, std::milli>(t_matched - t0).count();
  // 2. The new nodes, and which old node each unchanged one was.
  auto impl = std::make_unique<Roadmap::Impl>();
  std::vector<std::int32_t> new_node_of_old, old_node_of_new;
  carry_nodes(old, fs1, diff, world_version, impl.get(), &new_node_of_old, &old_node_of_new);
  const std::size_t n = impl->node_location.size();

  // 3. Per node, in parallel: a changed node's whole row by a full expansion;
  // an unchanged node's old edges that miss every box, plus what it sees
  // towards the boxes. `rows[u]` is filled only for rows that change.
  const VisibilityMesh& mesh = *fs1.mesh();
  std::vector<std::vector<std::uint32_t>> rows(n);
  std::vector<std::uint8_t> row_changed(n, 0);
  // Per changed row: how many of its first entries are old ones, in the old order.
  std::vector<std::uint32_t> kept(n, 0);
  auto tangent = [&](std::uint32_t a, std::uint32_t b) {
    const IPoint d = sub(locs1[b].p, locs1[a].p);
    return fs1.passes_through(a, d) && fs1.passes_through(b, d);
  };
  auto touches_a_box = [&](IPoint a, IPoint b) {
    for (const ChangeBox& box : boxes) {
      if (segment_touches_box(a, b, box)) return true;
    }
    return false;
  };
  // A node that sees no point of a box, now or before, has no edge touching
  // it. On open maps, where the search would reach far, looking from every
  // node is cheaper: it is cut short there.
  const BoxSight sight(fs0, fs1, boxes, box_sight_budget(old.box_sight_misses, n));
  impl->box_sight_misses = sight.gave_up() ? old.box_sight_misses + 1 : 0;
  // The rows that may change: of the nodes that may see a box now (an edge
  // touching it may appear) or before (an old edge touching it may go), of
  // those in a padded box (looked at in full), and of the old neighbours of
  // removed nodes. Every other row is the old one.
  std::vector<std::uint8_t> may_change(n, 0);
  for (std::size_t u = 0; u < n; ++u) {
    const std::int32_t u0 = old_node_of_new[u];
    if (u0 < 0) continue;  // a new node: its row is built in full anyway
    const std::uint32_t loc = impl->node_location[u];
    const std::uint32_t old_loc = old.node_location[static_cast<std::size_t>(u0)];
    for (std::size_t b = 0; b < boxes.size() && !may_change[u]; ++b) {
      may_change[u] = sight.may_see(b, loc, old_loc) || boxes[b].padded(1).contains(locs1[loc].p);
    }
  }
  for (std::size_t v0 = 0; v0 < new_node_of_old.size(); ++v0) {
    if (new_node_of_old[v0] >= 0) continue;
    for (std::uint32_t k = old.offsets[v0]; k < old.offsets[v0 + 1]; ++k) {
      const std::int32_t w = new_node_of_old[old.targets[k]];
      if (w >= 0) may_change[static_cast<std::size_t>(w)] = 1;
    }
  }
  // An old edge between unchanged nodes is an edge still iff no boundary
  // edge of the new space blocks its segment (tangency and leaving
  // directions are the unchanged nodes' own). It was clear of the old edges,
  // and a new edge identical to an old one (same ends, which are unchanged
  // locations, so the same passing rule at each) blocks exactly what that
  // one did: only the new space's other edges can block it now. With the
  // growth known, an edge an unchanged node did not have crosses a growth
  // box (SpaceGrowth), so a node looks only towards those, and after
  // additions only it looks nowhere: its row is its old one less what those
  // edges block, plus the edges to new nodes (entered from their side).
  // Those edges by the box holding them (a segment missing that box misses
  // them); `loose_edges` lie in no one box.
  std::vector<std::vector<std::uint32_t>> box_edges(boxes.size());
  std::vector<std::uint32_t> loose_edges;
  if (growth.known) {
    for (std::uint32_t e : edges_not_in(fs1, fs0, diff)) {
      const IPoint a = fs1.edge_from(e), b = fs1.edge_to(e);
      std::size_t holder = 0;
      while (holder < boxes.size() && !(boxes[holder].contains(a) && boxes[holder].contains(b))) ++holder;
      (holder < boxes.size() ? box_edges[holder] : loose_edges).push_back(e);
    }
  }
  // Whether the old edge pq is still clear: tested against the new edges of
  // the boxes it touches (and the loose ones); one touching no box is.
  auto still_clear = [&](IPoint p, IPoint q) {
    bool touched = false;
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      if (!segment_touches_box(p, q, boxes[b])) continue;
      touched = true;
      if (!fs1.segment_clear_of_edges(p, q, box_edges[b])) return false;
    }
    return !touched || fs1.segment_clear_of_edges(p, q, loose_edges);
  };
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max<std::size_t>(1, n / 256)));
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> upper_edges(
      threads);  // per thread: (from, to)
  auto work = [&](unsigned t) {
    VisibilityMesh::Scratch scratch;
    std::vector<std::uint32_t> seen, found;
    std::vector<std::uint32_t> old_neighbour;  // stamped u + 1 for the old neighbours of node u
    if (growth.known && !growth.boxes.empty()) old_neighbour.assign(n, 0);
    for (std::size_t u = t; u < n; u += threads) {
      const std::uint32_t loc = impl->node_location[u];
      const IPoint p = locs1[loc].p;
      std::vector<std::uint32_t>& row = rows[u];
      const std::int32_t u0 = old_node_of_new[u];
      if (u0 < 0) {
        seen.clear();
        mesh.visible_nodes_from_vertex(fs1, loc, nullptr, scratch, seen);
        for (std::uint32_t w : seen) {
          if (tangent(loc, w)) row.push_back(static_cast<std::uint32_t>(impl->location_node[w]));
        }
        row_changed[u] = 1;
        continue;
      }
      if (!may_change[u]) continue;
      const std::uint32_t old_begin = old.offsets[static_cast<std::size_t>(u0)];
      const std::uint32_t old_end = old.offsets[static_cast<std::size_t>(u0) + 1];
      // Whether an old edge touches a box (an edge to a changed node does: it
      // ends in a box, at the node's old place).
      bool changed = false;
      for (std::size_t b = 0; b < boxes.size() && !changed; ++b)
        changed = row_touches_box(old, static_cast<std::uint32_t>(u0), p, boxes[b]);
      if (growth.known) {
        // The edges the node did not have, towards the growth boxes. One
        // crosses a change box too (what blocked it before changed), which
        // the node then sees.
        found.clear();
        bool sees_a_box = false;
        for (std::size_t b = 0; b < boxes.size() && !sees_a_box; ++b)
          sees_a_box = sight.may_see(b, loc, kNoIndex);
        if (sees_a_box && !growth.boxes.empty()) {
          for (const ChangeBox& g : growth.boxes) {
            const ChangeBox around = g.padded(1);
            const bool inside = around.contains(p);
            VisibilityMesh::Cone cone = inside ? VisibilityMesh::Cone{} : cone_towards(p, around);
            if (!inside && (!cut_to_upper(cone) || !cone_meets_tangent_ranges(fs1, loc, cone))) continue;
            seen.clear();
            mesh.visible_nodes_from_vertex(fs1, loc, inside ? nullptr : &cone, scratch, seen);
            for (std::uint32_t w : seen) {
              if (!loc1_unchanged[w] || !upper_direction(sub(locs1[w].p, p)) ||
                  !segment_touches_box(p, locs1[w].p, g) || !tangent(loc, w))
                continue;
              found.push_back(static_cast<std::uint32_t>(impl->location_node[w]));
            }
            if (inside) break;  // a full expansion saw every box
          }
          if (!found.empty()) {
            // Less the old neighbours (the loop below decides those).
            const auto stamp = static_cast<std::uint32_t>(u + 1);
            for (std::uint32_t k = old_begin; k < old_end; ++k) {
              const std::int32_t v1 = new_node_of_old[old.targets[k]];
              if (v1 >= 0) old_neighbour[static_cast<std::size_t>(v1)] = stamp;
            }
            found.erase(std::remove_if(found.begin(), found.end(),
                                       [&](std::uint32_t w) { return old_neighbour[w] == stamp; }),
                        found.end());
          }
        }
        if (!changed && found.empty()) continue;  // every old edge kept, none new: the old row
        row_changed[u] = 1;
        for (std::uint32_t k = old_begin; k < old_end; ++k) {
          const std::int32_t v1 = new_node_of_old[old.targets[k]];
          if (v1 < 0) continue;  // a changed node: its own row decides
          const IPoint q = impl->node_point[static_cast<std::size_t>(v1)];
          if (still_clear(p, q)) row.push_back(static_cast<std::uint32_t>(v1));
        }
        kept[u] = static_cast<std::uint32_t>(row.size());  // a part of the old row: in its order
        // Seen towards two growth boxes: once in the row.
        std::sort(found.begin(), found.end());
        found.erase(std::unique(found.begin(), found.end()), found.end());
        row.insert(row.end(), found.begin(), found.end());
        for (std::uint32_t w : found) upper_edges[t].emplace_back(static_cast<std::uint32_t>(u), w);
        continue;
      }
      // An old edge stays when its other end is unchanged and its segment
      // misses every box; the others are decided afresh (an edge to a
      // changed node by that node's own row, the rest below).
      auto stays = [&](std::uint32_t k) {
        const std::int32_t v1 = new_node_of_old[old.targets[k]];
        return v1 >= 0 && !touches_a_box(p, impl->node_point[static_cast<std::size_t>(v1)]);
      };
      // The edges to unchanged nodes whose segments touch a box, found by
      // looking towards the boxes. A tangent unchanged node seen along a
      // segment that misses every box was an old edge, and stays above.
      found.clear();
      for (std::size_t b = 0; b < boxes.size(); ++b) {
        const ChangeBox around = boxes[b].padded(1);
        const bool inside = around.contains(p);
        if (!inside && !sight.may_see(b, loc, kNoIndex)) continue;
        const VisibilityMesh::Cone cone = inside ? VisibilityMesh::Cone{} : cone_towards(p, around);
        if (!inside && !cone_meets_tangent_ranges(fs1, loc, cone)) continue;
        seen.clear();
        mesh.visible_nodes_from_vertex(fs1, loc, inside ? nullptr : &cone, scratch, seen);
        for (std::uint32_t w : seen) {
          if (!loc1_unchanged[w] || !touches_a_box(p, locs1[w].p) || !tangent(loc, w)) continue;
          found.push_back(static_cast<std::uint32_t>(impl->location_node[w]));
        }
        if (inside) break;  // a full expansion saw every box
      }
      if (found.empty() && !changed) continue;
      row_changed[u] = 1;
      for (std::uint32_t k = old_begin; k < old_end; ++k) {
        if (stays(k)) row.push_back(static_cast<std::uint32_t>(new_node_of_old[old.targets[k]]));
      }
      kept[u] = static_cast<std::uint32_t>(row.size());
      // Seen towards two boxes: once in the row.
      std::sort(found.begin(), found.end());
      row.insert(row.end(), found.begin(), std::unique(found.begin(), found.end()));
    }
  };
  if (threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work, t);
    for (auto& th : pool) th.join();
  }
  // Row w of an unchanged node, to be added to: its old row, all kept,
  // when it has not been rebuilt already.
  auto open_row = [&](std::uint32_t w) -> std::vector<std::uint32_t>& {
    auto& r = rows[w];
    if (!row_changed[w]) {
      const auto w0 = static_cast<std::size_t>(old_node_of_new[w]);
      for (std::uint32_t k = old.offsets[w0]; k < old.offsets[w0 + 1]; ++k)
        r.push_back(static_cast<std::uint32_t>(new_node_of_old[old.targets[k]]));
      kept[w] = static_cast<std::uint32_t>(r.size());
      row_changed[w] = 1;
    }
    return r;
  };
  // A new edge between unchanged nodes was found from its lower end only:
  // enter it in the upper end's row too.
  for (const auto& list : upper_edges) {
    for (const auto& [u, w] : list) open_row(w).push_back(u);
  }
  // Edges between a changed and an unchanged node were found from the
  // changed side only: enter them in the unchanged node's row too.
  for (std::size_t u = 0; u < n; ++u) {
    if (old_node_of_new[u] >= 0) continue;
    ++rep.changed_nodes;
    for (std::uint32_t w : rows[u]) {
      if (old_node_of_new[w] < 0) continue;
      open_row(w).push_back(static_cast<std::uint32_t>(u));
    }
  }
  rep.looked_nodes = n - rep.changed_nodes;
  const auto t_rows = std::chrono::steady_clock::now();
  rep.rows_ms = std::chrono::duration<double, std::milli>(t_rows - t_matched).count();

  // 4. Compressed rows: unchanged rows copied (targets renumbered; their
  // angular order and sides only depend on points and hulls, which are the
  // same), changed rows ordered and sided as build_roadmap does.
  impl->offsets.assign(n + 1, 0);
  for (std::size_t u = 0; u < n; ++u) {
    const std::int32_t u0 = old_node_of_new[u];
    const std::size_t len = row_changed[u] ? rows[u].size()
                                           : old.offsets[static_cast<std::size_t>(u0) + 1] -
                                                 old.offsets[static_cast<std::size_t>(u0)];
    impl->offsets[u + 1] = impl->offsets[u] + static_cast<std::uint32_t>(len);
  }
  const std::size_t entries = impl->offsets[n];
  size_adjacency(impl.get(), entries, true);
  copy_kept_rows(old, new_node_of_old, old_node_of_new, row_changed, true, impl.get());
  impl->added_edges_known = true;
  for (std::size_t u = 0; u < n; ++u) {
    if (!row_changed[u]) continue;
    const std::uint32_t b = impl->offsets[u];
    ++rep.rebuilt_rows;
    impl->rebuilt_rows.push_back(static_cast<std::uint32_t>(u));
    const Location& L = locs1[impl->node_location[u]];
    auto& row = rows[u];
    // Past the kept old entries: the edges that may be new.
    for (std::size_t k = kept[u]; k < row.size(); ++k) impl->added_edges.emplace_back(u, row[k]);
    order_adjacency_row(L, impl->node_point, row, kept[u]);
    for (std::uint32_t k = 0; k < row.size(); ++k) {
      const std::uint32_t w = row[k];
      const IPoint d = sub(impl->node_point[w], L.p);
      impl->targets[b + k] = w;
      impl->lengths[b + k] = world_distance(L.p, impl->node_point[w]);
      impl->depart_side[b + k] = static_cast<std::int8_t>(hull_side(L, d));
      impl->arrive_side[b + k] = static_cast<std::int8_t>(hull_side(locs1[impl->node_location[w]], d));
    }
  }
  finish_carried_roadmap(std::move(impl), std::move(space), t0, t_rows, rep, report, out);
  return Status::success();
}

}  // namespace navcore::detail
