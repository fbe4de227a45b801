// navcore/rube.h: load R.U.B.E. (b2dJson) scene files into a b2World.
//
// R.U.B.E.'s exported JSON ("raw info", iforce2d.net/rube/json-structure) is
// the de facto Box2D scene file; navcore's bundled levels (assets/levels/)
// use it. What is read, per b2dJson's rules (a missing bool is false, a
// missing number 0, unless noted):
//
//   world   "gravity" (applied with RubeLoadOptions::apply_gravity).
//   body    "name", "type" (0 static, 1 kinematic, 2 dynamic), "position",
//           "angle", "linearVelocity", "angularVelocity", "linearDamping",
//           "angularDamping", "gravityScale" (default 1), "allowSleep"
//           (default true), "awake", "bullet", "fixedRotation", "active"
//           (default true; Box2D 2.4's bodyDef.enabled).
//   fixture "name", "density", "friction", "restitution", "sensor",
//           "filter-categoryBits" (default 1), "filter-maskBits" (default
//           65535), "filter-groupIndex", and exactly one shape:
//           "circle" {center, radius}; "polygon" {vertices} (3..8, convex;
//           2 vertices make a two-sided edge, as in b2dJson); "chain"
//           {vertices, hasPrevVertex, prevVertex, hasNextVertex, nextVertex}
//           (a chain whose last vertex repeats its first is a loop, as 2.3
//           exporters write it); "edge" {vertex1, vertex2, hasVertex0,
//           vertex0, hasVertex3, vertex3} (one-sided when both ghosts are
//           given); legacy "loop" {vertices}.
//
// Encodings: a number is a JSON number, or a string of 8 hex digits holding
// the big-endian IEEE-754 bits of a float ("3F800000" is 1.0); bools may be
// 0 / 1; a vector is {"x": .., "y": ..} or the number 0 for (0, 0); vertex
// lists are {"x": [..], "y": [..]}.
//
// Not read: joints, images, custom properties, mass data (Box2D computes the
// mass from the fixtures' densities), the simulation settings.
//
// The whole file is checked before anything is created: every shape must be
// one Box2D accepts without asserting (finite coordinates within 1e7, convex
// polygons with distinct vertices, chain vertices further apart than
// b2_linearSlop, ...). On an error the b2World is unchanged and the message
// names the body and fixture ("body 3 (\"crate\") fixture 0: polygon is not
// convex"). Never throws, never prints.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "navcore/status.h"
#include "navcore/types.h"

class b2Body;
class b2Fixture;
class b2World;

namespace navcore::box2d {

struct RubeLoadOptions {
  /// Set the world's gravity from the file's "gravity" (when present).
  bool apply_gravity = true;
  /// Added to every body's position [Units: world].
  Vec2 offset;
};

/// A fixture created by load_rube, with its R.U.B.E. name.
struct RubeFixture {
  b2Fixture* fixture = nullptr;
  std::string name;
  int body = 0;   ///< index into RubeScene::bodies
  int index = 0;  ///< position in the body's "fixture" array
};

/// A body created by load_rube, with its R.U.B.E. name.
struct RubeBody {
  b2Body* body = nullptr;
  std::string name;
};

/// What load_rube created, in file order.
struct RubeScene {
  std::vector<RubeBody> bodies;
  std::vector<RubeFixture> fixtures;
  Vec2 gravity;  ///< the file's gravity ((0, 0) when absent)

  /// The first fixture with this name, or nullptr.
  const RubeFixture* find_fixture(std::string_view name) const;
  /// The first body with this name, or nullptr.
  const RubeBody* find_body(std::string_view name) const;
};

/// Parses R.U.B.E. JSON text and creates its bodies and fixtures in `world`.
/// `source` names the text in messages (a file name). On error `world` and
/// `out` are unchanged. The world must not be locked (not inside Step).
Status load_rube(std::string_view json_text, std::string_view source, b2World& world,
                 RubeScene* out = nullptr, const RubeLoadOptions& options = {});

/// Reads a file and calls load_rube; the message names the path on failure.
Status load_rube_file(const std::string& path, b2World& world, RubeScene* out = nullptr,
                      const RubeLoadOptions& options = {});

}  // namespace navcore::box2d
