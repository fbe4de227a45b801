// Shared scene builders and an independent Box2D-based path oracle for the
// navcore::box2d tests.
#pragma once

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "navcore/types.h"

namespace navcore::box2d::test {

inline b2Vec2 to_b2(Vec2 v) { return {static_cast<float>(v.x), static_cast<float>(v.y)}; }
inline Vec2 to_nav(const b2Vec2& v) { return {v.x, v.y}; }

// World-space point of a shape point, in double (as the library computes it).
inline Vec2 world_point(const b2Body& body, const b2Vec2& local) {
  const b2Transform& xf = body.GetTransform();
  const double c = xf.q.c;
  const double s = xf.q.s;
  return {xf.p.x + (c * local.x - s * local.y), xf.p.y + (s * local.x + c * local.y)};
}

inline double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  double t = len2 > 0.0 ? dot(p - a, d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return distance(p, a + t * d);
}

inline bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const auto orient = [](Vec2 p, Vec2 q, Vec2 r) {
    const double v = cross(q - p, r - p);
    return (v > 0.0) - (v < 0.0);
  };
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 != o2 && o3 != o4) return true;
  const auto on = [](Vec2 p, Vec2 q, Vec2 r) {  // r on segment pq, given collinear
    return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
           r.y <= std::max(p.y, q.y);
  };
  return (o1 == 0 && on(a, b, c)) || (o2 == 0 && on(a, b, d)) || (o3 == 0 && on(c, d, a)) ||
         (o4 == 0 && on(c, d, b));
}

inline double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

// Crossing-number point-in-polygon (either orientation).
inline bool point_in_ring(Vec2 p, const std::vector<Vec2>& ring) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (b.x - a.x) * (p.y - a.y) / (b.y - a.y)) inside = !inside;
  }
  return inside;
}

// Distance from a segment to a filled ring (0 when they meet).
inline double segment_ring_distance(Vec2 a, Vec2 b, const std::vector<Vec2>& ring) {
  if (point_in_ring(a, ring) || point_in_ring(b, ring)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ring.size(); ++i) {
    best = std::min(best, segment_segment_distance(a, b, ring[i], ring[(i + 1) % ring.size()]));
  }
  return best;
}

// An oracle built from Box2D itself and from the core shapes' geometry,
// independent of navcore::box2d. A fixture counts when it is not a sensor,
// its body is static and enabled, and (categoryBits & mask) != 0.
struct Oracle {
  b2World* world = nullptr;
  std::uint16_t mask = 0xFFFF;
  // Loop chains whose interior is blocked (their world rings); filled by scan().
  std::vector<std::vector<Vec2>> loop_interiors;
  // Loop chain used as the boundary (walkable inside), if any.
  const b2Fixture* boundary = nullptr;
  std::vector<Vec2> boundary_ring;

  bool counts(const b2Fixture& f) const {
    const b2Body& b = *f.GetBody();
    if (&f == boundary) return true;
    return !f.IsSensor() && b.GetType() == b2_staticBody && b.IsEnabled() &&
           (f.GetFilterData().categoryBits & mask) != 0;
  }

  static bool is_loop(const b2ChainShape& c) {
    return c.m_count >= 4 && c.m_vertices[0] == c.m_vertices[c.m_count - 1];
  }

  void scan() {
    loop_interiors.clear();
    boundary_ring.clear();
    for (const b2Body* b = world->GetBodyList(); b != nullptr; b = b->GetNext()) {
      for (const b2Fixture* f = b->GetFixtureList(); f != nullptr; f = f->GetNext()) {
        if (!counts(*f) || f->GetType() != b2Shape::e_chain) continue;
        const auto& c = *static_cast<const b2ChainShape*>(f->GetShape());
        if (!is_loop(c)) continue;
        std::vector<Vec2> ring;
        for (int i = 0; i + 1 < c.m_count; ++i) ring.push_back(world_point(*b, c.m_vertices[i]));
        if (f == boundary) {
          boundary_ring = ring;
        } else {
          loop_interiors.push_back(ring);
        }
      }
    }
  }

  // The least, over every counted fixture, of the distance from segment ab to
  // its core geometry minus the clearance physics keeps from it: the skin
  // b2Shape::m_radius for polygons, edges and chains, nothing for a circle
  // (its m_radius is the radius itself). >= 0 means the segment stays where
  // Box2D would let a point be; -skin when it touches a core shape or enters a
  // loop interior; -infinity outside the boundary loop.
  double margin(Vec2 a, Vec2 b) const {
    double best = std::numeric_limits<double>::infinity();
    for (const b2Body* body = world->GetBodyList(); body != nullptr; body = body->GetNext()) {
      for (const b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext()) {
        if (!counts(*f)) continue;
        const b2Shape* s = f->GetShape();
        switch (s->GetType()) {
          case b2Shape::e_polygon: {
            const auto& p = *static_cast<const b2PolygonShape*>(s);
            std::vector<Vec2> ring;
            for (int i = 0; i < p.m_count; ++i) ring.push_back(world_point(*body, p.m_vertices[i]));
            best = std::min(best, segment_ring_distance(a, b, ring) - p.m_radius);
            break;
          }
          case b2Shape::e_circle: {
            const auto& c = *static_cast<const b2CircleShape*>(s);
            const double d = point_segment_distance(world_point(*body, c.m_p), a, b) - c.m_radius;
            best = std::min(best, std::max(0.0, d));
            break;
          }
          case b2Shape::e_edge: {
            const auto& e = *static_cast<const b2EdgeShape*>(s);
            best = std::min(best, segment_segment_distance(a, b, world_point(*body, e.m_vertex1),
                                                           world_point(*body, e.m_vertex2)) -
                                      e.m_radius);
            break;
          }
          case b2Shape::e_chain: {
            const auto& c = *static_cast<const b2ChainShape*>(s);
            for (int i = 0; i + 1 < c.m_count; ++i) {
              best = std::min(best, segment_segment_distance(a, b, world_point(*body, c.m_vertices[i]),
                                                             world_point(*body, c.m_vertices[i + 1])) -
                                        c.m_radius);
            }
            break;
          }
          case b2Shape::e_typeCount:
            break;
        }
      }
    }
    for (const auto& ring : loop_interiors) {
      best = std::min(best, segment_ring_distance(a, b, ring) - b2_polygonRadius);
    }
    if (!boundary_ring.empty() && (!point_in_ring(a, boundary_ring) || !point_in_ring(b, boundary_ring))) {
      best = -std::numeric_limits<double>::infinity();
    }
    return best;
  }
  double margin(Vec2 p) const { return margin(p, p); }

  // Box2D's own verdict on segment ab: b2World::RayCast both ways (rays that
  // start inside a polygon or circle do not report it, and sensors and
  // filtered fixtures are reported too, so the callback filters), plus
  // b2Fixture::TestPoint at sample points for polygons and circles (chains
  // always answer false there) and the loop interiors.
  bool box2d_blocks(Vec2 a, Vec2 b, std::string* why) const {
    struct Callback : b2RayCastCallback {
      const Oracle* oracle = nullptr;
      const b2Fixture* hit = nullptr;
      Vec2 a, b;
      float ReportFixture(b2Fixture* f, const b2Vec2&, const b2Vec2&, float) override {
        if (!oracle->counts(*f)) return -1.0f;
        // Circles have no skin, so a path may run along a tangent of one (the
        // core's circumscribed polygon touches the circle at its edges'
        // midpoints); the float ray cast may then report the graze. Only a
        // real entry (deeper than float noise) counts.
        if (f->GetType() == b2Shape::e_circle) {
          const auto& c = *static_cast<const b2CircleShape*>(f->GetShape());
          const Vec2 centre = world_point(*f->GetBody(), c.m_p);
          if (point_segment_distance(centre, a, b) >= c.m_radius - 1e-5) return -1.0f;
        }
        hit = f;
        return 0.0f;
      }
    };
    const b2Vec2 pa = to_b2(a), pb = to_b2(b);
    if (b2DistanceSquared(pa, pb) > 0.0f) {
      for (int dir = 0; dir < 2; ++dir) {
        Callback cb;
        cb.oracle = this;
        cb.a = a;
        cb.b = b;
        if (dir == 0) {
          world->RayCast(&cb, pa, pb);
        } else {
          world->RayCast(&cb, pb, pa);
        }
        if (cb.hit != nullptr) {
          if (why) *why = "b2World::RayCast hit a fixture of type " + std::to_string(cb.hit->GetType());
          return true;
        }
      }
    }
    constexpr int kSamples = 8;
    for (int i = 0; i <= kSamples; ++i) {
      const Vec2 p = a + (static_cast<double>(i) / kSamples) * (b - a);
      for (const b2Body* body = world->GetBodyList(); body != nullptr; body = body->GetNext()) {
        for (const b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext()) {
          if (!counts(*f)) continue;
          bool inside = f->TestPoint(to_b2(p));
          if (inside && f->GetType() == b2Shape::e_circle) {
            // b2CircleShape::TestPoint counts the circle itself as inside
            // (|d|^2 <= r^2 in float); a tangent graze is allowed (see above).
            const auto& c = *static_cast<const b2CircleShape*>(f->GetShape());
            inside = distance(p, world_point(*body, c.m_p)) < c.m_radius - 1e-5;
          }
          if (inside) {
            if (why) *why = "b2Fixture::TestPoint inside at sample " + std::to_string(i);
            return true;
          }
        }
      }
      for (const auto& ring : loop_interiors) {
        if (point_in_ring(p, ring)) {
          if (why) *why = "inside a loop chain's interior";
          return true;
        }
      }
      if (!boundary_ring.empty() && !point_in_ring(p, boundary_ring)) {
        if (why) *why = "outside the boundary loop";
        return true;
      }
    }
    return false;
  }
};

inline std::string describe(Vec2 a, Vec2 b) {
  std::ostringstream os;
  os.precision(17);
  os << "(" << a.x << ", " << a.y << ") -> (" << b.x << ", " << b.y << ")";
  return os.str();
}

// Small deterministic generator (std::mt19937 distributions differ across
// standard libraries; this one does not).
struct Rng {
  std::uint64_t state;
  explicit Rng(std::uint64_t seed) : state(seed) {}
  std::uint64_t next() {
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * static_cast<double>(next() >> 11) * (1.0 / 9007199254740992.0);
  }
};

inline b2Body* make_body(b2World& world, b2BodyType type, b2Vec2 position, float angle) {
  b2BodyDef def;
  def.type = type;
  def.position = position;
  def.angle = angle;
  return world.CreateBody(&def);
}

inline b2Fixture* add_box(b2Body* body, float hx, float hy, b2Vec2 center = {0.0f, 0.0f}, float angle = 0.0f,
                          std::uint16_t category = 0x0001, bool sensor = false) {
  b2PolygonShape shape;
  shape.SetAsBox(hx, hy, center, angle);
  b2FixtureDef fd;
  fd.shape = &shape;
  fd.isSensor = sensor;
  fd.filter.categoryBits = category;
  return body->CreateFixture(&fd);
}

// The main mixed scene (see the comments for each body's index = its number
// in obstacle ids). Obstacles are well apart, so the free space outside the
// room (body 11) is connected.
struct MixedScene {
  b2World world{b2Vec2(0.0f, -10.0f)};
  b2Body* body[15] = {};
  b2Fixture* sensor = nullptr;
  b2Fixture* filtered = nullptr;
  b2Fixture* loop = nullptr;
  b2Fixture* chain = nullptr;
  // The closed room's inside (walls 0.2 thick around it).
  double room_lo_x = 35.2, room_hi_x = 38.8, room_lo_y = 13.2, room_hi_y = 16.8;
  static constexpr std::uint16_t kMask = 0x0003;

  MixedScene() {
    // 0: axis-aligned box.
    body[0] = make_body(world, b2_staticBody, {5.0f, 5.0f}, 0.0f);
    add_box(body[0], 1.0f, 0.5f);
    // 1: rotated body with an offset, rotated box.
    body[1] = make_body(world, b2_staticBody, {12.0f, 5.0f}, 0.3f);
    add_box(body[1], 1.5f, 0.4f, {0.5f, 0.2f}, 0.7f);
    // 2: convex pentagon on a rotated body.
    body[2] = make_body(world, b2_staticBody, {20.0f, 6.0f}, -0.5f);
    {
      b2Vec2 v[5];
      for (int i = 0; i < 5; ++i) {
        const float a = 2.0f * b2_pi * static_cast<float>(i) / 5.0f;
        v[i].Set(1.5f * std::cos(a), 1.5f * std::sin(a));
      }
      b2PolygonShape shape;
      shape.Set(v, 5);
      body[2]->CreateFixture(&shape, 0.0f);
    }
    // 3: one body, two fixtures (ids body3/fixture0 and body3/fixture1).
    body[3] = make_body(world, b2_staticBody, {5.0f, 13.0f}, 0.0f);
    add_box(body[3], 0.5f, 2.0f);
    add_box(body[3], 2.0f, 0.5f, {0.0f, 3.0f}, 0.0f);
    // 4: circle with an offset centre.
    body[4] = make_body(world, b2_staticBody, {14.0f, 14.0f}, 0.0f);
    {
      b2CircleShape shape;
      shape.m_p.Set(0.5f, 0.0f);
      shape.m_radius = 1.2f;
      body[4]->CreateFixture(&shape, 0.0f);
    }
    // 5: open zig-zag chain with ghost vertices (4 segments).
    body[5] = make_body(world, b2_staticBody, {22.0f, 14.0f}, 0.0f);
    {
      const b2Vec2 v[5] = {{0, 0}, {2, 1.5f}, {4, 0}, {6, 1.5f}, {8, 0}};
      b2ChainShape shape;
      shape.CreateChain(v, 5, b2Vec2(-1.0f, -1.0f), b2Vec2(9.0f, -1.0f));
      chain = body[5]->CreateFixture(&shape, 0.0f);
    }
    // 6: concave L-shaped loop on a rotated body (interior blocked).
    body[6] = make_body(world, b2_staticBody, {30.0f, 3.0f}, 0.2f);
    {
      const b2Vec2 v[6] = {{0, 0}, {4, 0}, {4, 1.5f}, {1.5f, 1.5f}, {1.5f, 4}, {0, 4}};
      b2ChainShape shape;
      shape.CreateLoop(v, 6);
      loop = body[6]->CreateFixture(&shape, 0.0f);
    }
    // 7: two-sided edge.
    body[7] = make_body(world, b2_staticBody, {3.0f, 22.0f}, 0.0f);
    {
      b2EdgeShape shape;
      shape.SetTwoSided({0.0f, 0.0f}, {4.0f, 1.0f});
      body[7]->CreateFixture(&shape, 0.0f);
    }
    // 8: sensor (skipped).
    body[8] = make_body(world, b2_staticBody, {12.0f, 24.0f}, 0.0f);
    sensor = add_box(body[8], 2.0f, 2.0f, {0.0f, 0.0f}, 0.0f, 0x0001, true);
    // 9: category 0x0004, outside kMask (skipped).
    body[9] = make_body(world, b2_staticBody, {20.0f, 24.0f}, 0.0f);
    filtered = add_box(body[9], 1.5f, 1.5f, {0.0f, 0.0f}, 0.0f, 0x0004);
    // 10: dynamic (skipped; the world is never stepped, so it stays put).
    body[10] = make_body(world, b2_dynamicBody, {28.0f, 24.0f}, 0.0f);
    add_box(body[10], 1.0f, 1.0f);
    // 11: closed room of four overlapping walls (inside unreachable from outside).
    body[11] = make_body(world, b2_staticBody, {37.0f, 15.0f}, 0.0f);
    add_box(body[11], 2.0f, 0.2f, {0.0f, -2.0f}, 0.0f);
    add_box(body[11], 2.0f, 0.2f, {0.0f, 2.0f}, 0.0f);
    add_box(body[11], 0.2f, 2.0f, {-2.0f, 0.0f}, 0.0f);
    add_box(body[11], 0.2f, 2.0f, {2.0f, 0.0f}, 0.0f);
    // 12: kinematic (skipped by default).
    body[12] = make_body(world, b2_kinematicBody, {30.0f, 28.0f}, 0.0f);
    add_box(body[12], 1.0f, 1.0f);
    // 13: disabled static body (skipped by default).
    {
      b2BodyDef def;
      def.position.Set(8.0f, 28.0f);
      def.enabled = false;
      body[13] = world.CreateBody(&def);
      add_box(body[13], 1.0f, 1.0f);
    }
    // 14: one-sided edge with ghost vertices.
    body[14] = make_body(world, b2_staticBody, {40.0f, 5.0f}, 0.0f);
    {
      b2EdgeShape shape;
      shape.SetOneSided({0.0f, -1.0f}, {0.0f, 0.0f}, {0.0f, 4.0f}, {0.0f, 5.0f});
      body[14]->CreateFixture(&shape, 0.0f);
    }
  }

  bool in_room(Vec2 p) const {
    return p.x > room_lo_x && p.x < room_hi_x && p.y > room_lo_y && p.y < room_hi_y;
  }
};

}  // namespace navcore::box2d::test
