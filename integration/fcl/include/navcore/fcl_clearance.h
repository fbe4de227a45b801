// navcore/fcl_clearance.h: path clearance measured by FCL 0.7, an independent
// check of navcore's paths (navcore::fcl).
//
// A ClearanceService is built once from a world's obstacles (scene polygons
// and circles, the walkable boundary, a blocked-cell grid) and then answers
// any number of path queries. Every query is read-only: many threads may query
// one service at once.
//
// How the obstacles become FCL geometry (all of it independent of navcore's
// own geometry kernel, so that it can check the planner):
//  - a polygon (with holes) is cut into horizontal slabs at its vertices'
//    y coordinates; each slab holds convex trapezoids (even-odd rule), each a
//    fcl::Convexd prism;
//  - a circle is an exact fcl::Cylinderd (navcore itself uses a circumscribed
//    polygon, which lies outside the circle);
//  - the walkable boundary's outside is a frame around it, cut into slabs the
//    same way;
//  - a grid's blocked cells are merged into rectangles (fcl::Boxd), and four
//    boxes outside its rectangle block the outside.
// Everything is a prism over the xy plane; a path segment a-b is a capsule
// (fcl::Capsuled) lying in the plane z = 0, so FCL's 3D distance equals the
// 2D distance. The capsule's radius is a small probe radius (see
// ClearanceOptions); the clearance reported is the signed distance from the
// segment itself. Where the probe stays clear of an object, that is FCL's
// GJK distance (GST_INDEP) plus the probe radius. Where it touches one
// (the segment comes within the probe radius), FCL would need EPA on a
// degenerate contact, which Debian's FCL 0.7 asserts on; the clearance to
// that object then comes from the exact 2D signed distance to its convex
// piece: 0 when the segment runs along the boundary, minus the deepest
// penetration when it enters the interior. FCL's broadphase
// (DynamicAABBTreeCollisionManager) picks the candidates.
//
// Tolerance: the GJK distances agree with a brute-force 2D computation within
// 1e-6 on the tests' scenes (tests/fcl), so validate_path accepts clearance
// >= radius - tolerance with a default of 1e-5 + 1e-7 * (the scene's extent).
//
// Limitation: a segment that runs exactly along a cut between two pieces of
// one obstacle (a slab line inside a polygon, the line between two merged
// grid boxes) reads clearance 0 although it lies inside.
#pragma once

#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "navcore/grid.h"
#include "navcore/scene.h"
#include "navcore/status.h"
#include "navcore/types.h"
#include "navcore/world.h"

namespace navcore {

/// Obstacles for a ClearanceService, gathered from any mix of sources.
/// Plain data: validated when the service is built.
struct ClearanceGeometry {
  /// Polygon (with holes) and circle obstacles; their interiors are blocked.
  std::vector<ObstacleDef> obstacles;
  /// The walkable region's outline: its outside is blocked. None: unbounded.
  std::optional<Ring> boundary;
  /// A blocked-cell layer; outside its rectangle is blocked too (as in NavWorld).
  std::optional<GridMap> grid;

  /// The obstacles and boundary of a scene (its queries are ignored).
  static ClearanceGeometry from_scene(const Scene& scene);
  /// The live obstacles and boundary of a world, in the world's order. A
  /// NavWorld does not hand out its grid layer: set `grid` yourself.
  static ClearanceGeometry from_world(const NavWorld& world);
};

struct ClearanceOptions {
  /// Radius of the capsule FCL sweeps along each segment; the clearance is
  /// measured from the segment itself, so this only keeps FCL away from
  /// degenerate zero-radius shapes. [Units: world] [Limit: > 0]
  double probe_radius = 1e-3;
};

/// The clearance of a path: the least distance from any point of it to the
/// blocked region (negative inside it).
struct PathClearance {
  /// Least signed distance over all segments; +infinity when nothing is blocked
  /// anywhere (an empty geometry). [Units: world]
  double min_clearance = std::numeric_limits<double>::infinity();
  /// The segment (index i: path[i] -> path[i+1]) where it occurs; 0 for a
  /// one-point path.
  std::size_t segment = 0;
  /// Nearest points on the path and on the blocked region (valid when finite).
  Vec2 path_point;
  Vec2 obstacle_point;
  /// Clearance of every segment, in path order (one entry for a one-point path).
  std::vector<double> segment_clearance;
};

/// The outcome of validate_path.
struct PathValidation {
  bool valid = true;
  /// First segment whose clearance is below radius - tolerance (when !valid).
  std::size_t first_bad_segment = 0;
  /// Its clearance. [Units: world]
  double bad_clearance = 0.0;
  /// The clearance of the whole path.
  PathClearance clearance;
};

/// FCL clearance queries over fixed obstacles.
class ClearanceService {
 public:
  /// Builds the FCL geometry. Errors (invalid_input) name the offending
  /// obstacle, the boundary or the grid.
  static Status build(const ClearanceGeometry& geometry, std::unique_ptr<ClearanceService>* out,
                      ClearanceOptions options = {});

  ~ClearanceService();
  ClearanceService(const ClearanceService&) = delete;
  ClearanceService& operator=(const ClearanceService&) = delete;

  /// FCL collision objects built (trapezoid prisms, cylinders, boxes).
  std::size_t object_count() const;
  /// The default tolerance of validate_path for this geometry:
  /// 1e-5 + 1e-7 * (largest coordinate magnitude of the geometry).
  double default_tolerance() const;

  /// Signed distance from a point to the blocked region (negative inside).
  Status point_clearance(Vec2 p, double* out) const;
  /// Signed distance from the segment a-b to the blocked region.
  Status segment_clearance(Vec2 a, Vec2 b, double* out) const;
  /// Clearance of a polyline (at least one point; finite coordinates).
  Status path_clearance(std::span<const Vec2> path, PathClearance* out) const;
  /// Checks that every segment keeps clearance >= radius - tolerance (a
  /// negative tolerance means default_tolerance()). With radius 0 this says
  /// that the path touches the blocked region only on its boundary.
  Status validate_path(std::span<const Vec2> path, double radius, PathValidation* out,
                       double tolerance = -1.0) const;

  struct Impl;

 private:
  explicit ClearanceService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// The convex pieces the service builds for a polygon with holes (even-odd
/// rule): horizontal trapezoids, each CCW, 3 or 4 vertices. Exposed for tests
/// and drawing; `rings` must be simple and not cross each other.
std::vector<Ring> slab_decomposition(std::span<const Ring> rings);

}  // namespace navcore
