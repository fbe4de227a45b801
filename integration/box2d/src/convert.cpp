// Box2D 2.4.1 shapes -> navcore obstacles (see navcore/box2d.h for the rules).
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "navcore/box2d.h"

namespace navcore::box2d {
namespace {

// Every vertex of an inflated outline is pushed this much further out than the
// exact tangent-line intersection. The core snaps coordinates to a grid of
// step 2^-31 (kFixedPointScale), which moves a point by at most
// 2^-32 * sqrt(2) ~ 3.3e-10; the margin keeps the snapped outline outside the
// exact rounded shape. It is far below any tolerance a game would notice.
constexpr double kSnapMargin = 1e-9;

// Consecutive vertices closer than this are merged before inflation (their
// edge has no usable normal). Box2D itself welds polygon points closer than
// 0.5 * b2_linearSlop = 0.0025 in b2PolygonShape::Set, so real shapes never
// come close to it.
constexpr double kWeldDistance = 1e-9;

// Box2D's b2Mul(const b2Transform&, const b2Vec2&) evaluated in double: the
// same formula (rotation by the float cos/sin pair, then translation) without
// rounding every intermediate to float. Box2D's own float result differs by
// about 1e-7 relative, far inside the 0.01 skin.
Vec2 to_world(const b2Transform& xf, const b2Vec2& v) {
  const double c = xf.q.c;
  const double s = xf.q.s;
  const double x = v.x;
  const double y = v.y;
  return {static_cast<double>(xf.p.x) + (c * x - s * y), static_cast<double>(xf.p.y) + (s * x + c * y)};
}

Ring weld(std::span<const Vec2> in) {
  Ring out;
  out.reserve(in.size());
  for (const Vec2& p : in) {
    if (out.empty() || distance(out.back(), p) > kWeldDistance) out.push_back(p);
  }
  while (out.size() > 1 && distance(out.front(), out.back()) <= kWeldDistance) out.pop_back();
  return out;
}

// The half-width of a wall made from an edge or chain segment.
double wall_half_width(const b2Shape& shape, const IngestOptions& options) {
  if (options.include_skin) return std::max(static_cast<double>(shape.m_radius), options.min_wall_half_width);
  return options.min_wall_half_width;
}

struct Converter {
  b2Fixture& fixture;
  const IngestOptions& options;
  double tolerance;
  const std::string& name;
  FixtureConversion& out;

  void warn(int child, const std::string& what) {
    std::string message = "Box2D fixture " + name;
    if (child >= 0) message += " segment " + std::to_string(child);
    message += ": " + what + "; skipped";
    out.warnings.push_back({fixture.GetBody(), &fixture, child, std::move(message)});
  }

  std::string piece_name(int child) const { return child < 0 ? name : name + "/seg" + std::to_string(child); }

  // Adds a polygon piece if the core would accept it (validate_ring: finite,
  // in range, >= 3 distinct vertices, non-zero area, simple), else warns.
  bool add_polygon(int child, Ring ring) {
    const std::string label = piece_name(child);
    Status st = validate_ring(ring, "Box2D fixture " + label);
    if (!st) {
      warn(child, "not a valid polygon (" + st.message + ")");
      return false;
    }
    out.pieces.push_back({child, ObstacleDef::make_polygon(label, std::move(ring))});
    return true;
  }

  // A segment thickened to a capsule of radius w, approximated from outside.
  void add_wall(int child, Vec2 a, Vec2 b, double w) {
    const double len = distance(a, b);
    if (!std::isfinite(len)) {
      warn(child, "non-finite edge vertex");
      return;
    }
    if (len <= kWeldDistance) {
      warn(child, "zero-length edge");
      return;
    }
    const Vec2 seg[2] = {a, b};
    add_polygon(child, inflate_convex(seg, w, tolerance));
  }

  void polygon(const b2PolygonShape& s, const b2Transform& xf) {
    // b2PolygonShape::Set builds a convex CCW hull of at most
    // b2_maxPolygonVertices (8) vertices, or falls back to SetAsBox(1, 1) on
    // degenerate input (b2Assert is a plain assert, off in release builds), so
    // every polygon Set made is valid. Only shapes whose m_vertices / m_count
    // were written directly can fail these checks.
    if (s.m_count < 3 || s.m_count > b2_maxPolygonVertices) {
      warn(-1, "polygon with " + std::to_string(s.m_count) + " vertices (Box2D needs 3 to " +
                   std::to_string(b2_maxPolygonVertices) + ")");
      return;
    }
    // Validate() is Box2D's convexity test (every vertex left of or on every edge).
    if (!s.Validate()) {
      warn(-1, "polygon is not convex and counter-clockwise (b2PolygonShape::Validate fails)");
      return;
    }
    Ring ring;
    ring.reserve(static_cast<std::size_t>(s.m_count));
    for (int i = 0; i < s.m_count; ++i) ring.push_back(to_world(xf, s.m_vertices[i]));
    ring = weld(ring);
    double area2 = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) area2 += cross(ring[i], ring[(i + 1) % ring.size()]);
    if (ring.size() < 3 || !(area2 > 0.0)) {
      warn(-1, "polygon has zero area");
      return;
    }
    const double r = s.m_radius;
    if (options.include_skin && r > 0.0) ring = inflate_convex(ring, r, tolerance);
    add_polygon(-1, std::move(ring));
  }

  void circle(const b2CircleShape& s, const b2Transform& xf) {
    const Vec2 c = to_world(xf, s.m_p);
    const double r = s.m_radius;
    if (!is_valid_coordinate(c.x) || !is_valid_coordinate(c.y)) {
      warn(-1, "circle centre is not finite or out of range");
      return;
    }
    // A circle of radius 0 has an empty interior: it would block nothing.
    if (!(r > 0.0) || !is_valid_coordinate(r)) {
      warn(-1, "circle radius " + std::to_string(r) + " is not positive and finite");
      return;
    }
    out.pieces.push_back({-1, ObstacleDef::make_circle(name, c, r)});
  }

  void edge(const b2EdgeShape& s, const b2Transform& xf) {
    // m_vertex0 / m_vertex3 are ghost vertices (smooth collision of one-sided
    // edges), not part of the surface: only v1-v2 is solid.
    add_wall(-1, to_world(xf, s.m_vertex1), to_world(xf, s.m_vertex2), wall_half_width(s, options));
  }

  Status chain(const b2ChainShape& s, const b2Transform& xf, bool as_boundary) {
    const bool loop = is_loop_chain(fixture);
    if (as_boundary && !loop) {
      return Status::invalid("Box2D fixture " + name +
                             " is not a loop chain (b2ChainShape::CreateLoop); it cannot be the boundary");
    }
    if (s.m_vertices == nullptr || s.m_count < 2) {
      warn(-1, "chain with " + std::to_string(s.m_count) + " vertices");
      return Status::success();
    }
    std::vector<Vec2> v;
    v.reserve(static_cast<std::size_t>(s.m_count));
    for (int i = 0; i < s.m_count; ++i) v.push_back(to_world(xf, s.m_vertices[i]));
    const double w = wall_half_width(s, options);
    // A chain's child edge i is m_vertices[i] -> m_vertices[i + 1]
    // (GetChildCount() = m_count - 1); the ghost m_prevVertex / m_nextVertex
    // only smooth collisions at the ends and are not solid.
    const auto walls = [&] {
      for (int i = 0; i + 1 < s.m_count; ++i) {
        add_wall(i, v[static_cast<std::size_t>(i)], v[static_cast<std::size_t>(i) + 1], w);
      }
    };
    if (!loop) {
      walls();
      return Status::success();
    }
    // CreateLoop repeats the first vertex at the end; the ring drops it.
    Ring ring(v.begin(), v.end() - 1);
    if (as_boundary) {
      Status st = validate_ring(ring, "Box2D boundary fixture " + name);
      if (!st) return st;
      out.boundary = std::move(ring);
      // The skin along the boundary is collided with from the inside: walls
      // (their outer half lies outside the boundary, which is blocked anyway).
      if (options.include_skin && s.m_radius > 0.0f) walls();
      return Status::success();
    }
    // A blocked loop: its interior, plus the skin around it as walls.
    const bool interior_ok = add_polygon(-1, std::move(ring));
    if (options.include_skin && s.m_radius > 0.0f) {
      walls();
    } else if (!interior_ok) {
      // Without the interior nothing would block: fall back to the outline as
      // walls so that at least the loop's curve stays closed.
      walls();
    }
    return Status::success();
  }
};

}  // namespace

Status IngestOptions::validate() const {
  if (!(min_wall_half_width > 0.0) || !is_valid_coordinate(min_wall_half_width)) {
    return Status::invalid("IngestOptions::min_wall_half_width must be positive and at most 1e9, got " +
                           std::to_string(min_wall_half_width));
  }
  return Status::success();
}

bool body_counts(const b2Body& body, const IngestOptions& options) {
  switch (body.GetType()) {
    case b2_staticBody:
      break;
    case b2_kinematicBody:
      if (!options.include_kinematic) return false;
      break;
    case b2_dynamicBody:
      return false;
  }
  return body.IsEnabled() || options.include_disabled;
}

bool fixture_blocks(const b2Fixture& fixture, const IngestOptions& options) {
  if (options.fixture_filter) return options.fixture_filter(fixture);
  return !fixture.IsSensor() && (fixture.GetFilterData().categoryBits & options.obstacle_category_mask) != 0;
}

bool is_loop_chain(const b2Fixture& fixture) {
  if (fixture.GetType() != b2Shape::e_chain) return false;
  const auto& s = *static_cast<const b2ChainShape*>(fixture.GetShape());
  // CreateLoop(v, n) requires n >= 3 and stores n + 1 vertices.
  if (s.m_vertices == nullptr || s.m_count < 4) return false;
  const b2Vec2* v = s.m_vertices;
  const int n = s.m_count;
  return v[0] == v[n - 1] && s.m_prevVertex == v[n - 2] && s.m_nextVertex == v[1];
}

Ring inflate_convex(std::span<const Vec2> ccw, double radius, double tolerance) {
  const Ring v = weld(ccw);
  const std::size_t n = v.size();
  if (n < 2 || !(radius > 0.0)) return v;
  if (!(tolerance > 0.0)) tolerance = radius;
  // A circumscribed piece of angle phi has its corner at radius / cos(phi / 2)
  // from the centre, i.e. radius * (1 / cos(phi / 2) - 1) outside the arc:
  // within the tolerance when cos(phi / 2) >= radius / (radius + tolerance).
  // Capped at a quarter turn so that miters stay short (at most r * sqrt(2)).
  constexpr double kPi = std::numbers::pi;
  const double phi_max = std::min(kPi / 2.0, 2.0 * std::acos(radius / (radius + tolerance)));

  // Outward normal of edge i (v[i] -> v[i+1]): the right-hand perpendicular,
  // outward for a counter-clockwise polygon.
  std::vector<Vec2> normal(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 d = v[(i + 1) % n] - v[i];
    const double len = length(d);
    normal[i] = {d.y / len, -d.x / len};
  }
  Ring out;
  out.reserve(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 n0 = normal[(i + n - 1) % n];
    const Vec2 n1 = normal[i];
    // The corner's arc turns counter-clockwise from n0 to n1. For a segment
    // (n == 2) both ends turn exactly half a circle; atan2 of the computed
    // (+-0, -1) would give +-pi, so it is set directly.
    const double turn = n == 2 ? kPi : std::atan2(cross(n0, n1), dot(n0, n1));
    int pieces = 1;
    if (turn > phi_max) pieces = static_cast<int>(std::min(4096.0, std::ceil(turn / phi_max)));
    // turn <= 0 only for collinear (or, after rounding, nearly collinear)
    // corners; one vertex at the offset lines' intersection is then exact.
    const double phi = turn / pieces;
    const double dist = radius / std::cos(phi / 2.0) + kSnapMargin;
    const double a0 = std::atan2(n0.y, n0.x);
    for (int j = 0; j < pieces; ++j) {
      const double a = a0 + (j + 0.5) * phi;
      out.push_back(v[i] + dist * Vec2{std::cos(a), std::sin(a)});
    }
  }
  return out;
}

Status convert_fixture(b2Fixture& fixture, const IngestOptions& options, const WorldDef& world_def,
                       const std::string& name, bool as_boundary, FixtureConversion* out) {
  if (out == nullptr) return Status::invalid("convert_fixture: null output");
  if (Status st = options.validate(); !st) return st;
  *out = {};
  const double tolerance = world_def.arc_tolerance > 0.0 ? world_def.arc_tolerance : WorldDef{}.arc_tolerance;
  Converter conv{fixture, options, tolerance, name, *out};
  const b2Transform& xf = fixture.GetBody()->GetTransform();
  const b2Shape* shape = fixture.GetShape();
  if (as_boundary && fixture.GetType() != b2Shape::e_chain) {
    return Status::invalid("Box2D fixture " + name +
                           " is not a loop chain (b2ChainShape::CreateLoop); it cannot be the boundary");
  }
  switch (fixture.GetType()) {
    case b2Shape::e_polygon:
      conv.polygon(*static_cast<const b2PolygonShape*>(shape), xf);
      break;
    case b2Shape::e_circle:
      conv.circle(*static_cast<const b2CircleShape*>(shape), xf);
      break;
    case b2Shape::e_edge:
      conv.edge(*static_cast<const b2EdgeShape*>(shape), xf);
      break;
    case b2Shape::e_chain:
      return conv.chain(*static_cast<const b2ChainShape*>(shape), xf, as_boundary);
    case b2Shape::e_typeCount:
      conv.warn(-1, "unknown shape type");
      break;
  }
  return Status::success();
}

}  // namespace navcore::box2d
