// expansion.h (internal): visibility by triangular expansion over a
// constrained triangulation of the free space (Bungiu, Hemmer, Hershberger,
// Huang & Kröller, "Efficient computation of visibility polygons", 2014).
//
// The triangulation's vertices are the free space's locations and its
// constrained edges are the boundary edges, so a segment from a query point
// is clear exactly when it reaches its end through triangle interiors and
// unconstrained edges, passing through vertices only where the location lets
// it (fact 1 of free_space.h). Expanding the visible angular window from
// triangle to triangle costs the size of the visible region, not n log n,
// which is what makes joining a start and a goal cheap on big maps.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "free_space.h"
#include "navcore/delaunay.h"

namespace navcore::detail {

class VisibilityMesh {
 public:
  /// Builds the constrained triangulation of the free space's locations and
  /// boundary edges and marks its free triangles. Leaves the mesh unusable
  /// (callers then use the rotational sweep) when the fixed-point coordinates
  /// exceed 2^53 (not exact as doubles) or the triangulation cannot be made.
  void build(const FreeSpace& fs);
  /// The same triangulation's job for `fs`, made from `old` (the mesh of
  /// `old_fs`, which `fs` was patched from, `change` saying how) by
  /// re-triangulating only the triangles that meet boxes around what changed
  /// (mesh_patch.cpp); everything else is kept in place. The result is a
  /// constrained triangulation of `fs` (not necessarily the Delaunay one a
  /// build gives), which is all visibility needs. False, and this mesh
  /// unusable, when the change cannot be patched locally (a hull vertex
  /// removed, a new location outside the old hull, coordinates beyond 2^53);
  /// the caller then builds.
  bool patch(const VisibilityMesh& old, const FreeSpace& old_fs, const FreeSpace& fs,
             const SpaceChange& change);
  bool usable() const { return usable_; }
  /// Whether the last patch() succeeded (the mesh was not built from scratch).
  bool patched() const { return patched_; }
  std::size_t memory_bytes() const;

  struct Scratch {
    struct Item {
      std::uint32_t half_edge;  // entered through this half-edge (its triangle is the new one)
      IPoint right, left;       // open window: strictly counter-clockwise from right to left
    };
    struct Keyed {
      double lower;  // lower bound on the distance from q beyond the window (fixed-point units)
      Item item;
    };
    /// Heap order of the best-first expansion: nearest window first, ties by half-edge.
    static bool later(const Keyed& a, const Keyed& b);
    std::vector<Item> stack;
    std::vector<Keyed> heap;
    std::vector<std::uint32_t> stamp;
    std::uint32_t current = 0;
  };

  /// What a best-first expansion reports to and asks of its caller.
  class WindowVisitor {
   public:
    /// Location v is seen from q along a clear open segment (each once).
    virtual void seen(std::uint32_t v) = 0;
    /// Should the window strictly counter-clockwise from `right` to `left`
    /// (directions from q) be looked through, given that everything beyond it
    /// is at least `lower` away from q (fixed-point units)?
    virtual bool wanted(IPoint right, IPoint left, double lower) = 0;

   protected:
    ~WindowVisitor() = default;
  };

  /// Every roadmap node w whose open segment from q is clear and leaves q in a
  /// free direction (q itself must not be blocked). Appends nothing twice.
  void visible_nodes(const FreeSpace& fs, IPoint q, Scratch& scratch, std::vector<std::uint32_t>& out) const;

  /// The nodes a query point must be joined to (location_node[v] >= 0 marks
  /// the roadmap's nodes): visible_nodes without following a sight line
  /// beyond a node it grazes. A node w seen only along such a line, past
  /// node v (q, v, w collinear, the line passing v), is left out.
  /// - Visibility graph: no shortest length changes. q -> v -> w is as long
  ///   as q -> w; v is joined (the line passes v, so the join edge is
  ///   tangent there); v -> w is a roadmap edge leaving v straight ahead, on
  ///   the side the path arrived, so the taut search takes it. Likewise at
  ///   the goal, w -> v -> goal.
  /// - Θ / Yao: the query's stretch bound stays (cone_roadmap.h). v lies in
  ///   w's direction and nearer, so w is no cone choice of the query point,
  ///   and the point none of w's.
  /// On grid maps, where corners line up, those walks were about 40 % of
  /// the join.
  /// `near_triangle`: a triangle at or near q where its point location
  /// starts (PointContext::mesh_triangle), kNoIndex for the hint grid's.
  void visible_nodes_to_join(const FreeSpace& fs, IPoint q, std::span<const std::int32_t> location_node,
                             Scratch& scratch, std::vector<std::uint32_t>& out,
                             std::uint32_t near_triangle = kNoIndex) const;

  /// The same expansion from location `v` (a vertex of the mesh: no point
  /// location), nearest windows first and only through the windows the
  /// visitor wants; every location seen is reported (not only nodes).
  /// Windows are skipped, never cut, so a skipped window hides only what lies
  /// beyond its lower bound.
  void visible_nodes_best_first_from_vertex(const FreeSpace& fs, std::uint32_t v, Scratch& scratch,
                                            WindowVisitor& visitor) const;

  /// A superset of the locations that see a point of the closed box [lo, hi]
  /// along a clear open segment (the box's own corners count too): sets
  /// out[v] = 1 for them (out holds one entry per location; the others are
  /// left as they are). False, marking nothing, when it cannot tell (the box
  /// reaches outside the triangulated hull, or the outside of the hull is
  /// free, or the search would take more than `max_steps` triangle steps):
  /// the caller then treats every location as marked. Costs the triangles
  /// near the sight lines through the box, not the whole mesh.
  bool mark_locations_seeing_box(const FreeSpace& fs, IPoint lo, IPoint hi, std::vector<std::uint8_t>& out,
                                 std::size_t max_steps = SIZE_MAX) const;

  /// Whether q, a point on no location and no boundary edge, lies in the
  /// blocked region (1) or not (0), read off the triangle containing it (exact
  /// point location); -1 when the mesh cannot tell (outside its hull, beyond
  /// 2^53), and the caller falls back to ray-crossing parity. `triangle`,
  /// when given, receives the triangle that holds q (kNoIndex when none).
  int blocked_at(IPoint q, std::uint32_t* triangle = nullptr) const;

  /// Scratch of taut_path.
  struct FunnelScratch {
    struct Portal {
      IPoint left, right;
    };
    std::vector<Portal> portals;
    std::vector<std::uint32_t> around;
  };
  /// The shortest path homotopic to `path` (a valid path whose interior
  /// points are corners) through the triangles it runs in: funnel.cpp. False
  /// when the corridor has a case it does not handle (the ends on a boundary
  /// edge, a U-turn, a point beyond 2^53); the caller checks a result's
  /// validity before using it.
  bool taut_path(const FreeSpace& fs, std::span<const IPoint> path, FunnelScratch& scratch,
                 std::vector<IPoint>& out) const;

  /// An open cone of directions, counter-clockwise from `right` to `left`,
  /// spanning less than 180 degrees.
  struct Cone {
    IPoint right;
    IPoint left;
  };
  /// The nodes location `v` sees (as visible_nodes from its point), restricted
  /// to sight lines leaving v strictly inside `cone` (null: every direction):
  /// every window is cut down to the cone. Everything appended is visible
  /// from v; every visible node strictly inside the cone is appended. The
  /// incremental update (incremental.cpp) looks only towards what changed.
  void visible_nodes_from_vertex(const FreeSpace& fs, std::uint32_t v, const Cone* cone, Scratch& scratch,
                                 std::vector<std::uint32_t>& out) const;

 private:
  // Follows the ray from q through vertex v onwards, reporting the vertices on
  // it while each one lets the ray pass and no boundary edge is crossed.
  // With `cone`, every window is cut down to it and only vertices strictly
  // inside it are reported directly (depth-first expansion only).
  // `at_vertex`: q is that location's point (a mesh vertex), so the walk
  // that locates q is skipped; kNoIndex: q is located, the walk starting at
  // `near_triangle` (kNoIndex: at the hint grid's triangle).
  template <bool kBestFirst, class Visitor>
  void expand(const FreeSpace& fs, IPoint q, Scratch& scratch, Visitor& visitor, const Cone* cone = nullptr,
              std::uint32_t at_vertex = kNoIndex, std::uint32_t near_triangle = kNoIndex) const;

  template <class Report>
  void walk_ray(const FreeSpace& fs, IPoint q, std::uint32_t v, Report&& report) const;

  // The vertex index (every vertex's half-edges leaving it, increasing),
  // the hull's half-edges (increasing) and the point-location hints, made
  // from the triangles.
  void index_vertices(std::span<const Location> locs);
  // The same after a patch (mesh_patch.cpp), equal to index_vertices: a
  // triangle id below T0 outside the cavity holds the same triangle as in
  // `old`, so only the vertices of the cavity's triangles, of the triangles
  // moved into its holes and of the new ones are listed again.
  void index_vertices_after_patch(const VisibilityMesh& old, std::span<const Location> locs,
                                  std::span<const std::uint32_t> old_of_new,
                                  std::span<const std::uint8_t> in_cavity,
                                  std::span<const std::uint32_t> cavity);
  void index_hints(std::span<const Location> locs);
  void label_free(const FreeSpace& fs, std::span<const std::uint32_t> triangles);

 public:
  /// Tests: whether the vertex index and the hull's half-edges equal what
  /// index_vertices makes from the triangles.
  bool vertex_index_is_fresh(std::span<const Location> locs) const;
  /// Tests: whether every point-location hint names a triangle of the mesh,
  /// and how many patches ago the hints were made from the vertices.
  bool hints_are_valid() const {
    return std::all_of(hint_triangle_.begin(), hint_triangle_.end(),
                       [&](std::uint32_t t) { return t == kNoIndex || t < tri_.triangle_count(); });
  }
  std::uint32_t hints_patched() const { return hints_patched_; }
  /// Whether triangle t (an index of the mesh) holds q in its closed area
  /// (boundary included), exactly; false for an index out of range.
  bool triangle_holds(const FreeSpace& fs, std::uint32_t t, IPoint q) const;

 private:
  bool usable_ = false;
  bool patched_ = false;
  Triangulation tri_;
  std::vector<std::uint8_t> free_;             // per triangle
  std::vector<std::uint32_t> vertex_offsets_;  // incident triangles per vertex (CSR)
  std::vector<std::uint32_t> vertex_triangles_;
  std::vector<std::uint32_t> hull_half_edges_;  // half-edges without a twin
  // Point-location hints: a coarse grid over the vertices, each cell holding
  // a triangle at one of its vertices, so the locating walk starts nearby.
  std::uint32_t hint_for(IPoint q) const;
  i64 hint_x0_ = 0, hint_y0_ = 0;
  double hint_cell_ = 1.0;
  int hint_nx_ = 0, hint_ny_ = 0;
  std::vector<std::uint32_t> hint_triangle_;
  std::uint32_t hints_patched_ = 0;  // patches since the hints were last made from the vertices
};

}  // namespace navcore::detail
