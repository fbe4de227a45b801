// grid_union.h (internal): the blocked region of a grid layer plus polygon
// obstacles, unioned locally (agent radius 0, no explicit boundary).
//
// The grid's own union U0 (its blocked cells and a frame around its
// rectangle G, Clipper, StrictlySimple; each hole knows its outer ring)
// is made once per grid and kept. The obstacles are then grouped:
//  - with the U0 rings they may touch (a ring edge's bounding box meets the
//    obstacle's) and with each other (bounding boxes meet);
//  - a hole in a group brings its outer ring, an outer ring its holes, so
//    that every group's rings have the right winding on their own.
// Each group alone is unioned; every U0 ring outside all groups passes
// through unchanged. An obstacle that touches no ring lies inside one face
// of U0: kept when that face is free, dropped when it is blocked. Rings
// outside G are dropped at the end (the frame's outer ring among them).
//
// The result is a deterministic function of the grid and the SET of
// obstacle shapes (groups are connected components, their inputs sorted by
// content), so a world that changes obstacles one by one and a fresh world
// holding the same obstacles get the same rings, and only the groups that an
// edit touches need a new Clipper union (the last call's are kept). An
// obstacle touching a wall of the component around the grid's frame pulls
// in that whole component (every room's outline): that case is as costly as
// a full union; a crate inside a room, or one touching a free-standing
// block, stays local.
#pragma once

#include <clipper.hpp>

#include <cstdint>
#include <span>
#include <vector>

#include "exact.h"
#include "navcore/grid.h"

namespace navcore::detail {

/// Closed paths grown by delta (shrunk when negative) with round joins of
/// the given arc tolerance (world.cpp's free_space explains the values).
ClipperLib::Paths round_offset(const ClipperLib::Paths& paths, double delta, double chord_tolerance);
/// Writes Clipper paths as rings (reversed when `reverse`) into out[used],
/// out[used + 1], ..., reusing the vectors there (out grows as needed);
/// `used` advances past them.
void append_rings(const ClipperLib::Paths& paths, bool reverse, std::vector<std::vector<IPoint>>& out,
                  std::size_t& used);
/// Appends Clipper paths as rings after out's last (reversed when `reverse`).
inline void append_rings(const ClipperLib::Paths& paths, bool reverse,
                         std::vector<std::vector<IPoint>>& out) {
  std::size_t used = out.size();
  append_rings(paths, reverse, out, used);
}

/// A closed box of Clipper coordinates.
struct ClipBox {
  ClipperLib::cInt x0, y0, x1, y1;
  bool overlaps(const ClipBox& b) const { return x0 <= b.x1 && b.x0 <= x1 && y0 <= b.y1 && b.y0 <= y1; }
};

class GridUnion {
 public:
  /// Unions the grid's blocked cells with a frame around its rectangle
  /// (lattice point (x, y) at origin + unit * (x, y)), then inflates that
  /// union by `delta` fixed-point units (an agent radius, round joins of
  /// `chord_tolerance`; 0: none). With an inflation, rings_with takes the
  /// obstacles inflated by the same amount: the inflation of a union is the
  /// union of the inflations, so the groups stay local.
  void build(const GridMap& grid, i64 unit, IPoint origin, double delta = 0.0, double chord_tolerance = 0.0);

  /// The rings (blocked on the left) of the free region's boundary inside
  /// the grid rectangle, with the obstacles added to the blocked region (one
  /// entry per obstacle: its outer rings positive, its holes negative).
  std::vector<std::vector<IPoint>> rings_with(const std::vector<ClipperLib::Paths>& obstacles);

 private:
  using Box = ClipBox;
  // Calls f(ring) for every U0 ring with an edge whose bounding box meets `b` (repeats possible).
  template <class F>
  void for_each_ring_near(const Box& b, F&& f) const;
  // parent_ and holes_ from the rings' orientation and containment.
  void find_nesting();
  // Whether a point strictly inside a face of U0 is blocked.
  bool blocked_at(IPoint p) const;

  GridMap grid_;
  IPoint origin_;
  i64 unit_ = 1, width_ = 0, height_ = 0;
  ClipperLib::Paths rings_;                        // U0
  std::vector<std::int32_t> parent_;               // a hole's outer ring (-1 for outer rings)
  std::vector<std::vector<std::uint32_t>> holes_;  // an outer ring's holes
  // Buckets of ring edges: a uniform grid of square buckets over the frame.
  i64 bucket_ = 1, bucket_x0_ = 0, bucket_y0_ = 0;
  int bucket_cols_ = 0, bucket_rows_ = 0;
  struct EdgeRef {
    std::uint32_t ring;
    std::uint32_t edge;
  };
  std::vector<std::uint32_t> bucket_offsets_;
  std::vector<EdgeRef> bucket_items_;
  // The last call's groups and their unions, reused when a group's inputs
  // are the same again.
  struct Group {
    std::vector<std::uint32_t> rings;
    ClipperLib::Paths obstacle_paths;  // sorted by content
    ClipperLib::Paths output;
  };
  std::vector<Group> previous_;
};

/// The content hash of an obstacle's paths, by which PolygonUnion orders and
/// matches them (the world keeps it with the obstacle's paths).
std::uint64_t paths_hash(const ClipperLib::Paths& paths);
/// The bounding box of an obstacle's points; false when it has none.
bool paths_box(const ClipperLib::Paths& paths, ClipBox* box);

/// The blocked region of polygon obstacles without a grid (any agent
/// radius, with or without a walkable outline), unioned locally in the same
/// way. Obstacles whose boxes, grown by the inflation and two units, meet
/// form a group; each group is unioned and inflated on its own. Grown boxes
/// of different groups are disjoint, so their unions and inflations cannot
/// touch: together they are the union and inflation of everything at once.
/// With a walkable outline, the groups that meet its edges' boxes are
/// subtracted from it in one difference; a group inside it stays the holes
/// its union gives (blocked on the left already, as the difference would
/// give them), one outside it is dropped. The last call's group unions and
/// difference are kept and reused where their inputs are the same again (a
/// group's input is its obstacles sorted by content), so an edit unions only
/// the groups it touches, and the outline again only when it touches the
/// groups at the outline. When the obstacles carry keys and revisions (the
/// world's slots), a call that follows a few edits does not even form the
/// groups again: it finds the changed obstacles by revision, forms again
/// only the groups they leave or may join, and says which output rings are
/// the last output's (previous_positions), so that the free space need not
/// compare them.
class PolygonUnion {
 public:
  /// One obstacle as the union reads it: its paths (not copied; they must
  /// outlive the call) and their paths_hash.
  struct Obstacle {
    const ClipperLib::Paths* paths;
    std::uint64_t hash;
    const ClipBox* box = nullptr;  // paths_box of the paths, when the caller keeps it (null: found here)
    // Optional, for the shortcut between calls (update_groups): `key`
    // orders the obstacles (strictly increasing along the list) and names
    // one from call to call; `revision` changes whenever its paths do, and
    // is never reused for other paths. 0 (unknown): every call starts over.
    std::uint64_t key = 0, revision = 0;
  };
  /// The free region's boundary rings (blocked on the left). `delta`: the
  /// inflation in fixed-point units (0: none), `chord_tolerance` its arc
  /// tolerance; `outline`: the walkable outline (positive), null when the
  /// plane is open. The rings stay in the union until its next call, which
  /// reuses their storage (a caller may change them meanwhile).
  std::vector<std::vector<IPoint>>& rings(std::span<const Obstacle> obstacles, double delta,
                                          double chord_tolerance, const ClipperLib::Path* outline);

  /// Per ring of the last call's output: its position in the output of the
  /// call before (same content, as given out), or kNoIndex when the union
  /// does not know it there (new, or from a group it formed again).
  std::span<const std::uint32_t> previous_positions() const { return previous_position_; }
  /// Numbers the calls' outputs: the last call's, and the one before it.
  std::uint64_t serial() const { return serial_; }
  std::uint64_t previous_serial() const { return previous_serial_; }
  /// Whether the last call took the shortcut (update_groups).
  bool updated_in_place() const { return updated_in_place_; }

 private:
  struct Group {
    std::uint64_t hash = 0;
    ClipperLib::Paths input;   // the obstacles' paths, sorted by content
    ClipperLib::Paths output;  // unioned, inflated
    std::int8_t inside = -1;   // off the outline's edges: inside the walkable region (-1: not asked)
    bool at_border = false;    // its grown box meets an outline edge's box: in the difference
    ClipBox box{};             // the bounding box of its members' grown boxes
    std::uint32_t members = 0;
    std::uint32_t first_ring = 0, ring_count = 0;  // its rings' positions in the last output
  };
  // The shortcut when few obstacles changed since the last call (by key and
  // revision): only the groups they touch are formed and unioned again, the
  // others are kept as they are. False (nothing changed) when it does not
  // apply: no usable last call, too many changes, or a change at the outline.
  bool update_groups(std::span<const Obstacle> inputs, const ClipperLib::Path* outline);
  // Writes the groups' rings (and the border difference's) into out_, with
  // their positions; kept[g]: group g's rings are those of the last output.
  void write_rings(bool has_outline, std::span<const std::uint8_t> kept, bool border_kept);
  // Keeps the inputs' keys, revisions, grown boxes and groups for the next
  // call, when `inputs_keyed` (keyed(): every input has a revision, in key
  // order; the shortcut has checked it already).
  void remember_inputs(std::span<const Obstacle> inputs, bool inputs_keyed, std::vector<ClipBox> boxes,
                       std::vector<std::uint32_t> group_of);

  std::vector<Group> previous_;  // the last call's groups, in the order of its output
  // The last call's inputs, when each had a key and a revision (last_valid_).
  bool last_valid_ = false;
  std::vector<std::uint64_t> last_keys_, last_revisions_;
  std::vector<ClipBox> last_boxes_;           // grown
  std::vector<std::uint32_t> last_group_of_;  // into previous_ (kNoIndex: no points)
  std::vector<ClipBox> edge_boxes_;           // the walkable outline's edges
  std::uint32_t border_first_ = 0, border_count_ = 0;
  std::uint64_t serial_ = 0, previous_serial_ = 0;
  std::vector<std::uint32_t> previous_position_;
  bool updated_in_place_ = false;
  double delta_ = -1.0, tolerance_ = -1.0;
  bool has_outline_ = false;
  ClipperLib::Path outline_;
  ClipperLib::Paths walkable_;                // the outline, shrunk by delta
  std::vector<std::uint64_t> border_hashes_;  // the last difference's groups
  std::vector<ClipperLib::Paths> border_inputs_;
  ClipperLib::Paths border_output_;
  bool border_valid_ = false;
  std::vector<std::vector<IPoint>> out_;  // the last call's rings
};

}  // namespace navcore::detail
