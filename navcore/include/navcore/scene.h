// navcore/scene.h: obstacles and scenes as plain data, and their validation
// (CONTRACT.md §1). A Scene is what the scene file holds; a NavWorld is built
// from one (or from a Box2D world through navcore::box2d).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "navcore/status.h"
#include "navcore/types.h"

namespace navcore {

/// One obstacle: a simple polygon (optionally with holes) or a circle.
/// What is blocked is the union of all obstacles' interiors.
struct ObstacleDef {
  enum class Kind : std::uint8_t { polygon, circle };

  /// Name used in messages, scripts and files (the scene file's "id"); may be empty.
  std::string id;
  Kind kind = Kind::polygon;
  /// Outer ring (Kind::polygon): simple, >= 3 distinct vertices, non-zero area, either orientation.
  Ring polygon;
  /// Holes (Kind::polygon, optional, an extension of the contract): each a simple
  /// ring inside `polygon`; their interiors are free unless another obstacle covers them.
  std::vector<Ring> holes;
  /// Circle (Kind::circle). [Units: world] [Limit: radius >= 0]
  Vec2 center;
  double radius = 0.0;

  static ObstacleDef make_polygon(std::string id, Ring ring) {
    ObstacleDef d;
    d.id = std::move(id);
    d.polygon = std::move(ring);
    return d;
  }
  static ObstacleDef make_circle(std::string id, Vec2 center, double radius) {
    ObstacleDef d;
    d.id = std::move(id);
    d.kind = Kind::circle;
    d.center = center;
    d.radius = radius;
    return d;
  }
};

/// A path request as stored in a scene file.
struct QueryDef {
  std::string id;
  Vec2 start;
  Vec2 goal;
};

/// The contents of a `navcore.scene/1` file.
struct Scene {
  /// Walkable region's outline; without it the plane is unbounded.
  std::optional<Ring> boundary;
  std::vector<ObstacleDef> obstacles;
  std::vector<QueryDef> queries;
  /// Designer-placed waypoints (optional, an extension of the contract; see
  /// docs/scene-format-extensions.md): the nodes of gabriel / rng roadmaps.
  std::vector<Vec2> waypoints;
};

/// Checks a coordinate: finite and |value| <= kMaxCoordinate.
bool is_valid_coordinate(double value);

/// Validates one ring: finite coordinates in range, >= 3 distinct vertices,
/// non-zero area, no self-intersection (exact). `what` names the ring in the
/// message, e.g. "obstacle 3 (\"crate-1\")".
Status validate_ring(std::span<const Vec2> ring, std::string_view what);

/// Validates an obstacle (ring rules, or a finite centre and radius >= 0 in range).
/// `index` is its position in the scene, used with its id in the message.
Status validate_obstacle(const ObstacleDef& obstacle, std::size_t index);

/// Validates waypoints: coordinates in range, no two equal (names the indices).
Status validate_waypoints(std::span<const Vec2> waypoints);

/// Validates a whole scene: boundary, every obstacle, every query point, the waypoints.
Status validate_scene(const Scene& scene);

/// "obstacle 3 (\"crate-1\")", or "obstacle 3" when the id is empty.
std::string describe_obstacle(std::size_t index, std::string_view id);

}  // namespace navcore
