// rube.cpp: R.U.B.E. (b2dJson) scene files into a b2World.
//
// Two passes: read and check the whole document into plain Box2D definitions
// (nothing touches the world), then create the bodies. So a malformed file
// leaves the world as it was, and every check that would otherwise be a
// b2Assert inside Box2D (or silent garbage with NDEBUG) is a Status here.
#include "navcore/rube.h"

#include <box2d/box2d.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <variant>

#include <nlohmann/json.hpp>

namespace navcore::box2d {
namespace {

using nlohmann::json;

// Coordinates, radii and velocities beyond this lose too much float precision
// to be a level (Box2D's own tolerances are millimetres).
constexpr double kMaxMagnitude = 1e7;

struct ChainDef {
  std::vector<b2Vec2> vertices;  // for a loop: without the repeated first vertex
  bool loop = false;
  b2Vec2 prev, next;  // ghost vertices of an open chain
};
using ShapeDef = std::variant<b2CircleShape, b2PolygonShape, b2EdgeShape, ChainDef>;

struct FixtureRecord {
  b2FixtureDef def;
  ShapeDef shape;
  std::string name;
};

struct BodyRecord {
  b2BodyDef def;
  std::string name;
  std::vector<FixtureRecord> fixtures;
};

std::string quote_name(const std::string& name) {
  constexpr std::size_t kMax = 40;
  std::string s =
      json(name.substr(0, std::min(name.size(), kMax))).dump(-1, ' ', true, json::error_handler_t::replace);
  if (name.size() > kMax) s.insert(s.size() - 1, "...");
  return s;
}

class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source.empty() ? "<input>" : source) {}

  Status fail(const std::string& why) const {
    std::string m(source_);
    m += ": ";
    if (!where_.empty()) m += where_ + ": ";
    m += why;
    return Status::invalid(std::move(m));
  }

  Status read(std::string_view text, std::vector<BodyRecord>* bodies, Vec2* gravity, bool* has_gravity) {
    json doc;
    try {
      doc = json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {
      // "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
      std::string_view what = e.what();
      if (const std::size_t at = what.find("parse error"); at != std::string_view::npos)
        what.remove_prefix(at);
      return fail("not valid JSON: " + std::string(what));
    }
    if (!doc.is_object()) return fail("expected a JSON object (a R.U.B.E. world)");
    *has_gravity = doc.contains("gravity");
    if (*has_gravity) {
      b2Vec2 g;
      if (Status s = vec(doc, "gravity", &g); !s) return s;
      *gravity = {g.x, g.y};
    }
    if (!doc.contains("body")) return Status::success();
    const json& list = doc["body"];
    if (!list.is_array()) return fail("\"body\" must be an array");
    bodies->reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
      BodyRecord b;
      where_ = "body " + std::to_string(i);
      if (Status s = body(list[i], &b); !s) return s;
      bodies->push_back(std::move(b));
    }
    return Status::success();
  }

 private:
  // --- values --------------------------------------------------------------

  // A number: a JSON number, or 8 hex digits of float bits (big-endian, as
  // b2dJson's floatToHex writes them).
  Status number_value(const json& v, const std::string& key, double* out) const {
    if (v.is_number()) {
      *out = v.get<double>();
    } else if (v.is_string()) {
      const std::string& s = v.get_ref<const std::string&>();
      std::uint32_t bits = 0;
      bool ok = s.size() == 8;
      for (std::size_t k = 0; ok && k < 8; ++k) {
        const char c = s[k];
        const int d = c >= '0' && c <= '9'   ? c - '0'
                      : c >= 'a' && c <= 'f' ? c - 'a' + 10
                      : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                             : -1;
        ok = d >= 0;
        bits = (bits << 4) | static_cast<std::uint32_t>(d < 0 ? 0 : d);
      }
      if (!ok)
        return fail("\"" + key + "\" is the string " + quote_name(s) +
                    ", not a number or 8 hex digits of a float");
      float f;
      std::memcpy(&f, &bits, sizeof f);
      *out = static_cast<double>(f);
    } else {
      return fail("\"" + key + "\" must be a number");
    }
    if (!std::isfinite(*out) || std::fabs(*out) > kMaxMagnitude)
      return fail("\"" + key + "\" is not finite or beyond 1e7 in magnitude");
    return Status::success();
  }

  Status number(const json& obj, const std::string& key, double fallback, double* out) const {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      *out = fallback;
      return Status::success();
    }
    return number_value(*it, key, out);
  }

  Status real(const json& obj, const std::string& key, float fallback, float* out) const {
    double d;
    if (Status s = number(obj, key, fallback, &d); !s) return s;
    *out = static_cast<float>(d);
    return Status::success();
  }

  Status non_negative(const json& obj, const std::string& key, float fallback, float* out) const {
    if (Status s = real(obj, key, fallback, out); !s) return s;
    if (*out < 0.0f) return fail("\"" + key + "\" must not be negative");
    return Status::success();
  }

  Status boolean(const json& obj, const std::string& key, bool fallback, bool* out) const {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      *out = fallback;
    } else if (it->is_boolean()) {
      *out = it->get<bool>();
    } else if (it->is_number_integer() && (*it == 0 || *it == 1)) {
      *out = *it == 1;
    } else {
      return fail("\"" + key + "\" must be true, false, 0 or 1");
    }
    return Status::success();
  }

  Status integer(const json& obj, const std::string& key, std::int64_t fallback, std::int64_t lo,
                 std::int64_t hi, std::int64_t* out) const {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      *out = fallback;
      return Status::success();
    }
    if (!it->is_number_integer()) return fail("\"" + key + "\" must be an integer");
    if (it->is_number_unsigned() ? it->get<std::uint64_t>() > static_cast<std::uint64_t>(hi)
                                 : (it->get<std::int64_t>() < lo || it->get<std::int64_t>() > hi))
      return fail("\"" + key + "\" must be in " + std::to_string(lo) + ".." + std::to_string(hi));
    *out = it->get<std::int64_t>();
    return Status::success();
  }

  Status vec_value(const json& v, const std::string& key, b2Vec2* out) const {
    if (v.is_number() && v.get<double>() == 0.0) {
      *out = b2Vec2(0.0f, 0.0f);
      return Status::success();
    }
    if (!v.is_object() || !v.contains("x") || !v.contains("y"))
      return fail("\"" + key + "\" must be {\"x\": .., \"y\": ..} or 0");
    double x, y;
    if (Status s = number_value(v["x"], key + ".x", &x); !s) return s;
    if (Status s = number_value(v["y"], key + ".y", &y); !s) return s;
    *out = b2Vec2(static_cast<float>(x), static_cast<float>(y));
    return Status::success();
  }

  Status vec(const json& obj, const std::string& key, b2Vec2* out) const {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      *out = b2Vec2(0.0f, 0.0f);
      return Status::success();
    }
    return vec_value(*it, key, out);
  }

  Status vertices(const json& shape, const std::string& kind, std::vector<b2Vec2>* out) const {
    const auto it = shape.find("vertices");
    if (it == shape.end() || !it->is_object())
      return fail(kind + " needs \"vertices\": {\"x\": [..], \"y\": [..]}");
    const auto xs = it->find("x"), ys = it->find("y");
    if (xs == it->end() || ys == it->end() || !xs->is_array() || !ys->is_array())
      return fail(kind + " \"vertices\" needs arrays \"x\" and \"y\"");
    if (xs->size() != ys->size())
      return fail(kind + " has " + std::to_string(xs->size()) + " x and " + std::to_string(ys->size()) +
                  " y values");
    out->clear();
    for (std::size_t k = 0; k < xs->size(); ++k) {
      double x, y;
      const std::string name = kind + " vertex " + std::to_string(k);
      if (Status s = number_value((*xs)[k], name + " x", &x); !s) return s;
      if (Status s = number_value((*ys)[k], name + " y", &y); !s) return s;
      out->push_back(b2Vec2(static_cast<float>(x), static_cast<float>(y)));
    }
    return Status::success();
  }

  // --- shapes --------------------------------------------------------------

  static double dist2(b2Vec2 a, b2Vec2 b) {
    const double dx = static_cast<double>(a.x) - b.x, dy = static_cast<double>(a.y) - b.y;
    return dx * dx + dy * dy;
  }
  static double orient(b2Vec2 a, b2Vec2 b, b2Vec2 c) {
    return (static_cast<double>(b.x) - a.x) * (static_cast<double>(c.y) - a.y) -
           (static_cast<double>(b.y) - a.y) * (static_cast<double>(c.x) - a.x);
  }

  // Consecutive vertices further apart than b2_linearSlop (b2ChainShape asserts it).
  Status spaced(const std::vector<b2Vec2>& v, bool closed, const std::string& kind) const {
    const double slop2 = static_cast<double>(b2_linearSlop) * b2_linearSlop;
    const std::size_t n = v.size();
    for (std::size_t k = 0; k + (closed ? 0 : 1) < n; ++k) {
      if (dist2(v[k], v[(k + 1) % n]) <= slop2)
        return fail(kind + " vertices " + std::to_string(k) + " and " + std::to_string((k + 1) % n) +
                    " are closer than b2_linearSlop (0.005)");
    }
    return Status::success();
  }

  Status polygon(const json& shape, ShapeDef* out) const {
    std::vector<b2Vec2> v;
    if (Status s = vertices(shape, "polygon", &v); !s) return s;
    if (v.size() == 2) {  // b2dJson: a two-vertex polygon is an edge
      if (dist2(v[0], v[1]) == 0.0) return fail("polygon has 2 equal vertices");
      b2EdgeShape e;
      e.SetTwoSided(v[0], v[1]);
      *out = e;
      return Status::success();
    }
    if (v.size() < 3 || v.size() > static_cast<std::size_t>(b2_maxPolygonVertices))
      return fail("polygon has " + std::to_string(v.size()) + " vertices (Box2D takes 3..8)");
    // Box2D welds vertices closer than half the slop; require them apart.
    const double weld2 = 0.25 * b2_linearSlop * b2_linearSlop;
    for (std::size_t a = 0; a < v.size(); ++a)
      for (std::size_t b = a + 1; b < v.size(); ++b)
        if (dist2(v[a], v[b]) <= weld2)
          return fail("polygon vertices " + std::to_string(a) + " and " + std::to_string(b) + " coincide");
    // Strictly convex in the given order (either orientation): every other
    // vertex strictly on one side of every edge. Then Box2D's hull keeps them all.
    const std::size_t n = v.size();
    double area2 = 0.0;
    for (std::size_t k = 0; k < n; ++k) area2 += orient(v[0], v[k], v[(k + 1) % n]);
    const double sign = area2 > 0.0 ? 1.0 : -1.0;
    for (std::size_t k = 0; k < n; ++k) {
      for (std::size_t j = 0; j < n; ++j) {
        if (j == k || j == (k + 1) % n) continue;
        if (sign * orient(v[k], v[(k + 1) % n], v[j]) <= 0.0)
          return fail("polygon is not strictly convex (vertex " + std::to_string(j) + " against edge " +
                      std::to_string(k) + ")");
      }
    }
    if (std::fabs(area2) < 1e-6) return fail("polygon has (almost) no area");
    b2PolygonShape p;
    p.Set(v.data(), static_cast<int32>(n));
    *out = p;
    return Status::success();
  }

  Status chain(const json& shape, bool legacy_loop, ShapeDef* out) const {
    ChainDef c;
    const std::string kind = legacy_loop ? "loop" : "chain";
    if (Status s = vertices(shape, kind, &c.vertices); !s) return s;
    auto& v = c.vertices;
    // A loop written by a Box2D 2.3 exporter repeats its first vertex at the end.
    c.loop = legacy_loop || (v.size() >= 4 && v.front() == v.back());
    if (c.loop && !legacy_loop) v.pop_back();
    if (c.loop && v.size() < 3)
      return fail(kind + " loop has " + std::to_string(v.size()) + " vertices (needs 3)");
    if (!c.loop && v.size() < 2) return fail("chain has " + std::to_string(v.size()) + " vertices (needs 2)");
    if (Status s = spaced(v, c.loop, kind); !s) return s;
    if (!c.loop) {
      bool has_prev, has_next;
      if (Status s = boolean(shape, "hasPrevVertex", false, &has_prev); !s) return s;
      if (Status s = boolean(shape, "hasNextVertex", false, &has_next); !s) return s;
      if (Status s = vec(shape, "prevVertex", &c.prev); !s) return s;
      if (Status s = vec(shape, "nextVertex", &c.next); !s) return s;
      // Box2D 2.4 needs ghosts; without one, extend the end segment straight.
      const std::size_t n = v.size();
      if (!has_prev) c.prev = v[0] + (v[0] - v[1]);
      if (!has_next) c.next = v[n - 1] + (v[n - 1] - v[n - 2]);
    }
    *out = std::move(c);
    return Status::success();
  }

  Status edge(const json& shape, ShapeDef* out) const {
    b2Vec2 v0, v1, v2, v3;
    bool has0, has3;
    if (Status s = vec(shape, "vertex1", &v1); !s) return s;
    if (Status s = vec(shape, "vertex2", &v2); !s) return s;
    if (Status s = vec(shape, "vertex0", &v0); !s) return s;
    if (Status s = vec(shape, "vertex3", &v3); !s) return s;
    if (Status s = boolean(shape, "hasVertex0", false, &has0); !s) return s;
    if (Status s = boolean(shape, "hasVertex3", false, &has3); !s) return s;
    if (dist2(v1, v2) == 0.0) return fail("edge has zero length (vertex1 == vertex2)");
    b2EdgeShape e;
    if (has0 && has3)
      e.SetOneSided(v0, v1, v2, v3);
    else
      e.SetTwoSided(v1, v2);
    *out = e;
    return Status::success();
  }

  Status circle(const json& shape, ShapeDef* out) const {
    b2CircleShape c;
    if (Status s = vec(shape, "center", &c.m_p); !s) return s;
    if (Status s = non_negative(shape, "radius", 0.0f, &c.m_radius); !s) return s;
    *out = c;
    return Status::success();
  }

  // --- bodies and fixtures -------------------------------------------------

  Status fixture(const json& f, FixtureRecord* out) const {
    if (!f.is_object()) return fail("must be a JSON object");
    if (const auto it = f.find("name"); it != f.end()) {
      if (!it->is_string()) return fail("\"name\" must be a string");
      out->name = it->get<std::string>();
    }
    b2FixtureDef& d = out->def;
    if (Status s = non_negative(f, "density", 0.0f, &d.density); !s) return s;
    if (Status s = non_negative(f, "friction", 0.0f, &d.friction); !s) return s;
    if (Status s = non_negative(f, "restitution", 0.0f, &d.restitution); !s) return s;
    if (Status s = boolean(f, "sensor", false, &d.isSensor); !s) return s;
    std::int64_t category, mask, group;
    if (Status s = integer(f, "filter-categoryBits", 0x0001, 0, 0xFFFF, &category); !s) return s;
    if (Status s = integer(f, "filter-maskBits", 0xFFFF, 0, 0xFFFF, &mask); !s) return s;
    if (Status s = integer(f, "filter-groupIndex", 0, -32768, 32767, &group); !s) return s;
    d.filter.categoryBits = static_cast<uint16>(category);
    d.filter.maskBits = static_cast<uint16>(mask);
    d.filter.groupIndex = static_cast<int16>(group);

    int shapes = 0;
    for (const char* key : {"circle", "polygon", "chain", "edge", "loop"}) shapes += f.contains(key) ? 1 : 0;
    if (shapes != 1)
      return fail(shapes == 0 ? "has no shape (circle, polygon, chain, edge or loop)"
                              : "has more than one shape key (circle, polygon, chain, edge, loop)");
    for (const char* key : {"circle", "polygon", "chain", "edge", "loop"}) {
      const auto it = f.find(key);
      if (it == f.end()) continue;
      if (!it->is_object()) return fail("\"" + std::string(key) + "\" must be a JSON object");
      const std::string k = key;
      if (k == "circle") return circle(*it, &out->shape);
      if (k == "polygon") return polygon(*it, &out->shape);
      if (k == "edge") return edge(*it, &out->shape);
      return chain(*it, k == "loop", &out->shape);
    }
    return Status::success();
  }

  Status body(const json& b, BodyRecord* out) {
    if (!b.is_object()) return fail("must be a JSON object");
    if (const auto it = b.find("name"); it != b.end()) {
      if (!it->is_string()) return fail("\"name\" must be a string");
      out->name = it->get<std::string>();
      where_ += " (" + quote_name(out->name) + ")";
    }
    const std::string body_where = where_;
    b2BodyDef& d = out->def;
    std::int64_t type;
    if (Status s = integer(b, "type", 0, 0, 2, &type); !s) return s;
    d.type = static_cast<b2BodyType>(type);
    if (Status s = vec(b, "position", &d.position); !s) return s;
    if (Status s = real(b, "angle", 0.0f, &d.angle); !s) return s;
    if (Status s = vec(b, "linearVelocity", &d.linearVelocity); !s) return s;
    if (Status s = real(b, "angularVelocity", 0.0f, &d.angularVelocity); !s) return s;
    if (Status s = non_negative(b, "linearDamping", 0.0f, &d.linearDamping); !s) return s;
    if (Status s = non_negative(b, "angularDamping", 0.0f, &d.angularDamping); !s) return s;
    if (Status s = real(b, "gravityScale", 1.0f, &d.gravityScale); !s) return s;
    if (Status s = boolean(b, "allowSleep", true, &d.allowSleep); !s) return s;
    if (Status s = boolean(b, "awake", false, &d.awake); !s) return s;
    if (Status s = boolean(b, "bullet", false, &d.bullet); !s) return s;
    if (Status s = boolean(b, "fixedRotation", false, &d.fixedRotation); !s) return s;
    if (Status s = boolean(b, "active", true, &d.enabled); !s) return s;
    const auto it = b.find("fixture");
    if (it == b.end()) return Status::success();
    if (!it->is_array()) return fail("\"fixture\" must be an array");
    for (std::size_t k = 0; k < it->size(); ++k) {
      FixtureRecord f;
      where_ = body_where + " fixture " + std::to_string(k);
      const json& fj = (*it)[k];
      if (fj.is_object() && fj.contains("name") && fj["name"].is_string())
        where_ += " (" + quote_name(fj["name"].get<std::string>()) + ")";
      if (Status s = fixture(fj, &f); !s) return s;
      out->fixtures.push_back(std::move(f));
    }
    where_ = body_where;
    return Status::success();
  }

  std::string source_;
  std::string where_;
};

}  // namespace

const RubeFixture* RubeScene::find_fixture(std::string_view name) const {
  for (const RubeFixture& f : fixtures)
    if (f.name == name) return &f;
  return nullptr;
}

const RubeBody* RubeScene::find_body(std::string_view name) const {
  for (const RubeBody& b : bodies)
    if (b.name == name) return &b;
  return nullptr;
}

Status load_rube(std::string_view json_text, std::string_view source, b2World& world, RubeScene* out,
                 const RubeLoadOptions& options) {
  if (world.IsLocked()) return Status::invalid("load_rube: the b2World is locked (called inside Step)");
  std::vector<BodyRecord> bodies;
  Vec2 gravity;
  bool has_gravity = false;
  Reader reader(source);
  if (Status s = reader.read(json_text, &bodies, &gravity, &has_gravity); !s) return s;
  if (!std::isfinite(options.offset.x) || !std::isfinite(options.offset.y))
    return Status::invalid("load_rube: the offset is not finite");

  RubeScene scene;
  scene.gravity = gravity;
  if (has_gravity && options.apply_gravity)
    world.SetGravity(b2Vec2(static_cast<float>(gravity.x), static_cast<float>(gravity.y)));
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    BodyRecord& rec = bodies[i];
    rec.def.position += b2Vec2(static_cast<float>(options.offset.x), static_cast<float>(options.offset.y));
    b2Body* body = world.CreateBody(&rec.def);
    scene.bodies.push_back({body, rec.name});
    for (std::size_t k = 0; k < rec.fixtures.size(); ++k) {
      FixtureRecord& f = rec.fixtures[k];
      b2ChainShape chain;  // must outlive CreateFixture (which clones it)
      if (auto* c = std::get_if<ChainDef>(&f.shape)) {
        const auto n = static_cast<int32>(c->vertices.size());
        if (c->loop)
          chain.CreateLoop(c->vertices.data(), n);
        else
          chain.CreateChain(c->vertices.data(), n, c->prev, c->next);
        f.def.shape = &chain;
      } else {
        std::visit(
            [&](const auto& shape) {
              if constexpr (!std::is_same_v<std::decay_t<decltype(shape)>, ChainDef>) f.def.shape = &shape;
            },
            f.shape);
      }
      b2Fixture* fixture = body->CreateFixture(&f.def);
      scene.fixtures.push_back({fixture, f.name, static_cast<int>(i), static_cast<int>(k)});
    }
  }
  if (out) *out = std::move(scene);
  return Status::success();
}

Status load_rube_file(const std::string& path, b2World& world, RubeScene* out,
                      const RubeLoadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::invalid(path + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return Status::invalid(path + ": read error");
  return load_rube(text.str(), path, world, out, options);
}

}  // namespace navcore::box2d
