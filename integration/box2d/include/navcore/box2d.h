// navcore/box2d.h: ingest the static geometry of a Box2D 2.4.1 world into a
// NavWorld, and keep it in step with the b2World afterwards.
//
// Box2D never reaches the core: this library (navcore::box2d) reads the
// b2World's bodies and fixtures and adds plain ObstacleDef polygons and
// circles to a NavWorld. It never modifies the b2World, never touches the
// game's user data (b2Body/b2Fixture::GetUserData().pointer belongs to the
// game) and, like the core, never throws, never prints: every fallible call
// returns a Status, and shapes it cannot represent become IngestWarning entries.
//
// What becomes what (every vertex through the body transform, b2Mul):
//
//   b2PolygonShape  one convex polygon obstacle. With `include_skin` it is
//                   inflated by the shape's skin m_radius (b2_polygonRadius =
//                   0.01 m), because that rounded polygon is what Box2D's
//                   contacts keep bodies out of. The inflation is polygonal and
//                   conservative: it CONTAINS the exact rounded polygon and lies
//                   outside it by at most WorldDef::arc_tolerance (round corners
//                   replaced by circumscribed arcs).
//   b2CircleShape   ObstacleDef::make_circle(centre, m_radius); the core turns it
//                   into a circumscribed polygon within WorldDef::circle_tolerance.
//                   A circle has no extra skin: m_radius is its radius, so a
//                   path may run along a tangent of the circle (where the
//                   polygon's edges touch it), as a body would touch it.
//   b2EdgeShape,    a thin wall: the segment thickened to a capsule of radius
//   open chain      max(skin, min_wall_half_width) (min_wall_half_width alone
//                   without include_skin), approximated from outside by a
//                   polygon (rectangle with circumscribed round end caps). A
//                   chain gives one wall per segment (child edge).
//   loop chain      its interior is BLOCKED: one polygon obstacle for the loop
//                   (child -1), plus, with include_skin, one wall per segment
//                   for the skin around it (without the skin, walls only when
//                   the loop's ring is not a simple polygon, so that its curve
//                   still blocks). A loop used as a level outline that agents
//                   walk INSIDE must be named in IngestOptions::boundary_fixture
//                   (or passed to ingest_boundary_loop) instead: it then becomes
//                   NavWorld::set_boundary, plus skin walls along it.
//
// Why walls have a thickness: CONTRACT.md §3 blocks the union of obstacle
// INTERIORS, and a zero-thickness segment has no interior, so it would block
// nothing. Walls therefore get the thickness Box2D itself collides with (the
// 0.01 m skin on each side), or `min_wall_half_width` when the skin is ignored.
// One-sided edges and chains are walls from both sides (navigation does not
// know which way an agent comes from; physics would let a body through from
// behind, navigation conservatively does not).
//
// Obstacle id strings (ObstacleDef::id, also ObstacleSource::name):
//   "<prefix>body<B>/fixture<F>"          polygon, circle, edge, loop interior
//   "<prefix>body<B>/fixture<F>/seg<S>"   chain segment S (child edge index)
// B is the body's position in creation order among ALL bodies of the world
// (0 = the oldest; dynamic and filtered bodies count too), F the fixture's
// position in creation order on its body (0 = the first created). Box2D keeps
// both lists newest-first; navcore walks them backwards. The numbers are given
// at first sight and kept while the body/fixture lives, so ids stay stable when
// things are created or destroyed later (new ones get the next free number,
// numbers of destroyed ones are not reused while the adapter lives).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "navcore/scene.h"
#include "navcore/status.h"
#include "navcore/types.h"
#include "navcore/world.h"

class b2Body;
class b2Fixture;
class b2World;

namespace navcore::box2d {

/// Which fixtures of a b2World are obstacles, and how they are shaped.
/// Every field has a working default.
struct IngestOptions {
  /// A fixture blocks iff it is not a sensor and (categoryBits & mask) != 0.
  /// The default takes every non-sensor fixture (Box2D's default categoryBits
  /// is 0x0001). Games that keep a "navigation obstacle" collision category
  /// put just that bit here.
  std::uint16_t obstacle_category_mask = 0xFFFF;
  /// When set, decides alone whether a fixture blocks (the sensor and category
  /// tests above are NOT applied; check IsSensor() yourself if you care). Body
  /// type and enabled rules below still apply first. Called on every sync, so
  /// it may look at the game's user data; it must not modify the world.
  /// Box2D 2.4.1 declares b2Fixture::GetUserData() non-const only, so read it
  /// with const_cast<b2Fixture&>(f).GetUserData().pointer (reading is safe).
  std::function<bool(const b2Fixture&)> fixture_filter;
  /// Kinematic bodies' fixtures block too (at their current transform; sync()
  /// moves them). Dynamic bodies never do: they are agents or debris, not map.
  bool include_kinematic = false;
  /// Fixtures of disabled bodies (b2Body::SetEnabled(false)) block too. Box2D
  /// keeps a disabled body's fixtures but removes their broadphase proxies, so
  /// nothing collides with them: the default leaves them out.
  bool include_disabled = false;
  /// Inflate polygons, edges and chains by their skin b2Shape::m_radius
  /// (b2_polygonRadius = 0.01 m unless the game changed it): Box2D keeps bodies
  /// that far away from the core shape, so paths then agree with physics
  /// contacts (a path may graze the inflated outline, never the skin). false:
  /// polygons and loops keep their exact core outline, walls get
  /// min_wall_half_width.
  bool include_skin = true;
  /// Half-width of walls built from edges and chains when the skin is ignored,
  /// and the least half-width when it is not (a wall is
  /// max(skin, min_wall_half_width) wide on each side with include_skin).
  /// [Units: world] [Limit: > 0]
  double min_wall_half_width = 0.01;
  /// A loop chain fixture to use as the world's boundary (agents walk inside)
  /// instead of as a blocked loop. Used whatever its body type, enabled state
  /// or filter. nullptr: none, the NavWorld's boundary is left alone.
  const b2Fixture* boundary_fixture = nullptr;
  /// Prepended to every obstacle id string, e.g. "level1/" when several
  /// b2Worlds feed one NavWorld.
  std::string id_prefix;

  /// ok, or invalid_input naming the bad field.
  Status validate() const;
};

/// Where an obstacle came from. Pointers are the b2World's and only valid
/// while those objects live: do not dereference one after destroying it.
struct ObstacleSource {
  b2Body* body = nullptr;
  b2Fixture* fixture = nullptr;
  /// Chain segment (child edge index, 0..m_count-2) for walls of a chain;
  /// -1 for a polygon, circle, edge, or the interior of a loop chain.
  int child = -1;
  /// The obstacle in the NavWorld.
  ObstacleId id;
  /// Its id string (see the file comment), as stored in the NavWorld.
  std::string name;
};

/// A shape that could not be represented (zero-length edge, polygon Box2D
/// would reject, self-intersecting loop, non-finite coordinates...). It was
/// skipped; everything else was ingested.
struct IngestWarning {
  b2Body* body = nullptr;
  b2Fixture* fixture = nullptr;
  int child = -1;       ///< the chain segment concerned, -1 for the whole fixture
  std::string message;  ///< names the fixture ("body3/fixture1") and the problem
};

/// What a one-shot ingest() did.
struct Ingestion {
  /// Every obstacle added, in creation order of bodies, then fixtures, then segments.
  std::vector<ObstacleSource> obstacles;
  std::vector<IngestWarning> warnings;
  /// The fixture that became the NavWorld's boundary, or nullptr.
  const b2Fixture* boundary = nullptr;
};

/// What one Box2DWorldAdapter::sync() changed in the NavWorld.
struct SyncReport {
  std::size_t added = 0;               ///< obstacles added
  std::size_t removed = 0;             ///< obstacles removed
  std::size_t moved = 0;               ///< obstacles given a new shape (moved body, changed fixture)
  std::size_t unchanged_fixtures = 0;  ///< obstacle fixtures found as they were
  bool boundary_changed = false;       ///< the NavWorld boundary was set or cleared
  /// Warnings for fixtures converted in this sync (new or changed ones).
  std::vector<IngestWarning> warnings;
};

/// True when the body's fixtures may block: static always, kinematic with
/// include_kinematic, dynamic never; disabled bodies only with include_disabled.
bool body_counts(const b2Body& body, const IngestOptions& options);

/// True when the fixture blocks (the filter rule or fixture_filter; the body
/// rule is separate, see body_counts).
bool fixture_blocks(const b2Fixture& fixture, const IngestOptions& options);

/// One obstacle built from a fixture, before it enters a NavWorld.
struct FixturePiece {
  int child = -1;  ///< chain segment, or -1 (see ObstacleSource::child)
  ObstacleDef def;
};

/// A fixture converted to navigation geometry in world coordinates.
struct FixtureConversion {
  std::vector<FixturePiece> pieces;  ///< valid obstacles (validated with the core's rules)
  std::optional<Ring> boundary;      ///< set when converted as a boundary loop
  std::vector<IngestWarning> warnings;
};

/// Converts one fixture at its body's current transform. `name` is the id
/// stem ("body3/fixture1", prefix included); segment pieces get "/seg<S>"
/// appended. `as_boundary` converts a loop chain into a boundary ring (plus
/// skin walls) instead of a blocked loop; it is invalid_input for any other
/// shape. Unrepresentable shapes give warnings, not errors. The filters are
/// not applied here.
Status convert_fixture(b2Fixture& fixture, const IngestOptions& options, const WorldDef& world_def,
                       const std::string& name, bool as_boundary, FixtureConversion* out);

/// The polygonal outer approximation of the Minkowski sum of a convex polygon
/// with a disc: every edge pushed out by `radius`, every round corner replaced
/// by a circumscribed polyline of its arc (pieces tangent to the arc, their
/// corners at most `tolerance` outside it; one piece, the plain miter at
/// radius / cos(turn / 2), when that is within tolerance). `ccw` is convex,
/// counter-clockwise, at least 2 vertices (2 = a segment, which gives a capsule
/// with round caps). The result contains the exact rounded shape and is
/// counter-clockwise. [Limit: radius > 0, tolerance > 0]
Ring inflate_convex(std::span<const Vec2> ccw, double radius, double tolerance);

/// True when a chain shape is a loop made by b2ChainShape::CreateLoop. Box2D
/// 2.4.1 has no loop flag: CreateLoop(v, n) stores n + 1 vertices with
/// m_vertices[n] == m_vertices[0], m_prevVertex = v[n-1] and m_nextVertex = v[1];
/// all three are checked (a CreateChain whose first and last vertex coincide
/// but whose ghosts differ is treated as an open chain: its walls still close
/// the curve, only its interior stays free).
bool is_loop_chain(const b2Fixture& fixture);

/// One-shot ingest: every blocking fixture of the world becomes obstacles of
/// `nav` (and options.boundary_fixture its boundary). Validates first: on an
/// error (bad options, boundary fixture not in the world or not a valid loop)
/// the NavWorld is unchanged. `out` receives the sources and warnings. For
/// later updates keep a Box2DWorldAdapter instead.
Status ingest(b2World& world, NavWorld& nav, const IngestOptions& options = {}, Ingestion* out = nullptr);

/// Makes one loop chain fixture the NavWorld's boundary (agents walk inside),
/// plus, with include_skin, its skin as walls along the inside (obstacles
/// named after `name_stem`, e.g. "boundary/seg4"). invalid_input when the
/// fixture is not a CreateLoop chain or its ring is not a simple polygon; the
/// NavWorld is then unchanged. options.boundary_fixture is ignored.
Status ingest_boundary_loop(NavWorld& nav, b2Fixture& loop, const IngestOptions& options = {},
                            const std::string& name_stem = "boundary", Ingestion* out = nullptr);

/// Keeps a NavWorld in step with a b2World.
///
/// Box2D 2.4.1 reports no creation, movement, filter or enable changes (only
/// b2DestructionListener::SayGoodbye(b2Fixture*), and only for fixtures
/// destroyed implicitly by b2World::DestroyBody). So sync() diffs: it walks
/// every body and fixture, compares (body, transform, shape data, filter
/// result, enabled, type) with the last snapshot, and applies add / remove /
/// move_obstacle to the NavWorld for what changed. Unchanged fixtures cost a
/// comparison, no core call. The first sync() is the full ingest.
///
/// Box2D reuses the memory of destroyed bodies and fixtures for new ones, so a
/// pointer alone does not identify a fixture across a destroy + create. sync()
/// compares the shape data too, so the geometry is right regardless; only the
/// id string could be inherited. Call notify_fixture_destroyed /
/// notify_body_destroyed (e.g. from your b2DestructionListener and before
/// b2Body::DestroyFixture, which calls no listener) to drop the records at once.
///
/// Lifetime: the adapter keeps references to both worlds; both must outlive
/// it. Destroying the adapter leaves the NavWorld's obstacles in place (clear()
/// removes them). Not thread-safe; call it between physics steps, never from a
/// Box2D callback.
class Box2DWorldAdapter {
 public:
  Box2DWorldAdapter(b2World& world, NavWorld& nav, IngestOptions options = {});
  ~Box2DWorldAdapter();
  Box2DWorldAdapter(Box2DWorldAdapter&&) noexcept;
  Box2DWorldAdapter& operator=(Box2DWorldAdapter&&) noexcept;
  Box2DWorldAdapter(const Box2DWorldAdapter&) = delete;
  Box2DWorldAdapter& operator=(const Box2DWorldAdapter&) = delete;

  const IngestOptions& options() const;

  /// Brings the NavWorld up to date with the b2World (see the class comment).
  /// Errors (invalid options; boundary fixture missing from the world, not a
  /// loop or not simple) leave the NavWorld unchanged and the snapshot as it was.
  Status sync(SyncReport* report = nullptr);

  /// Removes every obstacle this adapter added and the boundary if it set one;
  /// the next sync() ingests afresh.
  Status clear();

  /// Chooses another boundary loop fixture (nullptr: none); applied by the next
  /// sync(), which clears the NavWorld boundary this adapter had set if any.
  void set_boundary_fixture(const b2Fixture* fixture);

  /// Removes the fixture's obstacles now and forgets it. Safe for fixtures the
  /// adapter never saw; the pointer is not dereferenced.
  Status notify_fixture_destroyed(const b2Fixture* fixture);
  /// Same for every fixture of a body, and forgets the body's number.
  Status notify_body_destroyed(const b2Body* body);

  /// Every live obstacle the adapter owns, in creation order.
  std::vector<ObstacleSource> sources() const;
  /// The source of one obstacle, or nullopt when the adapter does not own it.
  std::optional<ObstacleSource> find(ObstacleId id) const;
  /// The obstacles made from one fixture (empty when none).
  std::vector<ObstacleId> obstacles_of(const b2Fixture* fixture) const;
  /// Number of obstacles the adapter owns.
  std::size_t obstacle_count() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace navcore::box2d
