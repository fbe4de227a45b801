// scene_json.cpp: the `navcore.scene/1` format (CONTRACT.md §1).
//
// nlohmann-json is used without exceptions: the document is parsed with
// allow_exceptions = false, every type is checked by hand, and a syntax error
// is located by a second, SAX-only pass. Messages are one line, "SOURCE: ITEM:
// what is wrong".
#include <charconv>
#include <cmath>
#include <exception>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "navcore/io/scene_json.h"
#include "text_file.h"

namespace navcore::io {
namespace {

using nlohmann::json;

constexpr std::string_view kFormat = "navcore.scene/1";

/// A SAX handler that accepts everything and keeps the first syntax error.
struct SyntaxErrorFinder final : nlohmann::json_sax<json> {
  std::string message;

  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return true; }
  bool key(string_t&) override { return true; }
  bool end_object() override { return true; }
  bool start_array(std::size_t) override { return true; }
  bool end_array() override { return true; }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& ex) override {
    // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..."
    std::string_view what = ex.what();
    constexpr std::string_view marker = "parse error at ";
    if (const std::size_t at = what.find(marker); at != std::string_view::npos) {
      what.remove_prefix(at + marker.size());
    }
    message = what;
    return false;
  }
};

/// A JSON string for messages: quoted, escaped, cut to a readable length.
std::string quote(std::string_view text) {
  constexpr std::size_t kMax = 60;
  const bool cut = text.size() > kMax;
  std::string s = json(std::string(text.substr(0, cut ? kMax : text.size())))
                      .dump(-1, ' ', true, json::error_handler_t::replace);
  if (cut) s.insert(s.size() - 1, "...");
  return s;
}

class SceneReader {
 public:
  explicit SceneReader(std::string_view source) : source_(detail::source_name(source)) {}

  Status fail(std::string_view item, std::string_view why) const {
    std::string m(source_);
    m += ": ";
    if (!item.empty()) {
      m += item;
      m += ": ";
    }
    m += why;
    return Status::invalid(std::move(m));
  }

  Status read(std::string_view text, Scene* out) const {
    if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
      return fail("", "empty file (expected a navcore.scene/1 JSON object)");
    }
    const json doc = json::parse(text.begin(), text.end(), nullptr, false);
    if (doc.is_discarded()) {
      SyntaxErrorFinder finder;
      json::sax_parse(text.begin(), text.end(), &finder);
      return fail("", "not valid JSON: " + (finder.message.empty() ? "syntax error" : finder.message));
    }
    if (!doc.is_object()) return fail("", "the top level must be a JSON object");

    const auto format = doc.find("format");
    if (format == doc.end()) return fail("", "missing \"format\" (expected \"navcore.scene/1\")");
    if (!format->is_string()) return fail("", "\"format\" must be a string (\"navcore.scene/1\")");
    if (format->get_ref<const std::string&>() != kFormat) {
      return fail("", "unknown format " + quote(format->get_ref<const std::string&>()) +
                          " (expected \"navcore.scene/1\")");
    }

    Scene scene;
    if (const auto it = doc.find("boundary"); it != doc.end()) {
      Ring ring;
      if (Status s = read_ring(*it, "boundary", "\"boundary\"", &ring); !s) return s;
      scene.boundary = std::move(ring);
    }
    if (const auto it = doc.find("obstacles"); it != doc.end()) {
      if (!it->is_array()) return fail("", "\"obstacles\" must be an array");
      scene.obstacles.reserve(it->size());
      for (std::size_t i = 0; i < it->size(); ++i) {
        ObstacleDef obstacle;
        if (Status s = read_obstacle((*it)[i], i, &obstacle); !s) return s;
        scene.obstacles.push_back(std::move(obstacle));
      }
    }
    if (const auto it = doc.find("queries"); it != doc.end()) {
      if (!it->is_array()) return fail("", "\"queries\" must be an array");
      scene.queries.reserve(it->size());
      for (std::size_t i = 0; i < it->size(); ++i) {
        QueryDef query;
        if (Status s = read_query((*it)[i], i, &query); !s) return s;
        scene.queries.push_back(std::move(query));
      }
    }
    if (const auto it = doc.find("waypoints"); it != doc.end()) {
      // An extension (docs/scene-format-extensions.md): [[x, y], ...].
      if (!it->is_array()) return fail("", "\"waypoints\" must be an array of [x, y] pairs");
      scene.waypoints.resize(it->size());
      for (std::size_t i = 0; i < it->size(); ++i) {
        if (!read_point((*it)[i], &scene.waypoints[i]))
          return fail("waypoint " + std::to_string(i), "must be [x, y] with two numbers");
      }
    }
    if (Status s = validate_scene(scene); !s) return fail("", s.message);
    *out = std::move(scene);
    return Status::success();
  }

 private:
  static bool read_point(const json& j, Vec2* out) {
    if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) return false;
    *out = {j[0].get<double>(), j[1].get<double>()};
    return true;
  }

  Status read_ring(const json& j, std::string_view item, std::string_view key, Ring* out) const {
    const std::string shape = std::string(key) + " must be an array of [x, y] pairs";
    if (!j.is_array()) return fail(item, shape);
    out->resize(j.size());
    for (std::size_t i = 0; i < j.size(); ++i) {
      if (!read_point(j[i], &(*out)[i])) {
        return fail(item,
                    std::string(key) + " vertex " + std::to_string(i) + " must be [x, y] with two numbers");
      }
    }
    return Status::success();
  }

  Status read_obstacle(const json& j, std::size_t index, ObstacleDef* out) const {
    if (!j.is_object()) return fail(describe_obstacle(index, {}), "must be a JSON object");
    if (const auto id = j.find("id"); id != j.end()) {
      if (!id->is_string()) return fail(describe_obstacle(index, {}), "\"id\" must be a string");
      out->id = id->get<std::string>();
    }
    const std::string item = describe_obstacle(index, out->id);
    const auto polygon = j.find("polygon");
    const auto circle = j.find("circle");
    const auto holes = j.find("holes");
    if (polygon != j.end() && circle != j.end()) return fail(item, "has both \"polygon\" and \"circle\"");
    if (polygon == j.end() && circle == j.end()) return fail(item, "needs a \"polygon\" or a \"circle\"");
    if (circle != j.end()) {
      if (holes != j.end()) return fail(item, "\"holes\" are only allowed with a \"polygon\"");
      constexpr std::string_view shape = "\"circle\" must be {\"center\": [x, y], \"radius\": r}";
      if (!circle->is_object()) return fail(item, shape);
      const auto center = circle->find("center");
      const auto radius = circle->find("radius");
      if (center == circle->end() || radius == circle->end()) return fail(item, shape);
      out->kind = ObstacleDef::Kind::circle;
      if (!read_point(*center, &out->center)) return fail(item, "\"center\" must be [x, y] with two numbers");
      if (!radius->is_number()) return fail(item, "\"radius\" must be a number");
      out->radius = radius->get<double>();
      return Status::success();
    }
    out->kind = ObstacleDef::Kind::polygon;
    if (Status s = read_ring(*polygon, item, "\"polygon\"", &out->polygon); !s) return s;
    if (holes != j.end()) {
      if (!holes->is_array()) return fail(item, "\"holes\" must be an array of polygons");
      out->holes.resize(holes->size());
      for (std::size_t h = 0; h < holes->size(); ++h) {
        const std::string key = "\"holes\" " + std::to_string(h);
        if (Status s = read_ring((*holes)[h], item, key, &out->holes[h]); !s) return s;
      }
    }
    return Status::success();
  }

  Status read_query(const json& j, std::size_t index, QueryDef* out) const {
    std::string item = "query " + std::to_string(index);
    if (!j.is_object()) return fail(item, "must be a JSON object");
    if (const auto id = j.find("id"); id != j.end()) {
      if (!id->is_string()) return fail(item, "\"id\" must be a string");
      out->id = id->get<std::string>();
      item += " (" + quote(out->id) + ")";
    }
    for (const auto& [key, point] : {std::pair{"start", &out->start}, std::pair{"goal", &out->goal}}) {
      const auto it = j.find(key);
      if (it == j.end()) return fail(item, std::string("missing \"") + key + "\"");
      if (!read_point(*it, point))
        return fail(item, std::string("\"") + key + "\" must be [x, y] with two numbers");
    }
    return Status::success();
  }

  std::string source_;
};

/// Shortest text that reads back as the same double (std::to_chars); null for
/// a non-finite one, which JSON cannot hold (and validation rejects anyway).
void append_number(std::string* out, double v) {
  if (!std::isfinite(v)) {
    *out += "null";
    return;
  }
  if (v == 0.0 && std::signbit(v)) {
    *out += "-0.0";  // "-0" would read back as the integer 0 (found by fuzz_scene_json)
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ec == std::errc() ? r.ptr : buf);
}

void append_point(std::string* out, Vec2 p) {
  out->push_back('[');
  append_number(out, p.x);
  out->push_back(',');
  append_number(out, p.y);
  out->push_back(']');
}

void append_ring(std::string* out, const Ring& ring) {
  out->push_back('[');
  for (std::size_t i = 0; i < ring.size(); ++i) {
    if (i) out->push_back(',');
    append_point(out, ring[i]);
  }
  out->push_back(']');
}

void append_string(std::string* out, const std::string& s) {
  *out += json(s).dump(-1, ' ', false, json::error_handler_t::replace);
}

}  // namespace

Status parse_scene_json(std::string_view text, std::string_view source, Scene* out) {
  try {
    return SceneReader(source).read(text, out);
  } catch (const std::exception& e) {
    // Only allocation failure can get here: the parser runs without exceptions.
    return Status::invalid(std::string(detail::source_name(source)) + ": cannot parse (" + e.what() + ")");
  }
}

Status load_scene_file(const std::string& path, Scene* out) {
  std::string text;
  if (Status s = detail::read_text_file(path, &text); !s) return s;
  return parse_scene_json(text, path, out);
}

std::string scene_to_json(const Scene& scene) {
  // One obstacle and one query a line: diffable, and still valid JSON.
  std::string out = "{\n  \"format\": \"navcore.scene/1\"";
  if (scene.boundary) {
    out += ",\n  \"boundary\": ";
    append_ring(&out, *scene.boundary);
  }
  out += ",\n  \"obstacles\": [";
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const ObstacleDef& o = scene.obstacles[i];
    out += i ? ",\n    {" : "\n    {";
    if (!o.id.empty()) {
      out += "\"id\": ";
      append_string(&out, o.id);
      out += ", ";
    }
    if (o.kind == ObstacleDef::Kind::circle) {
      out += "\"circle\": {\"center\": ";
      append_point(&out, o.center);
      out += ", \"radius\": ";
      append_number(&out, o.radius);
      out += "}";
    } else {
      out += "\"polygon\": ";
      append_ring(&out, o.polygon);
      if (!o.holes.empty()) {
        out += ", \"holes\": [";
        for (std::size_t h = 0; h < o.holes.size(); ++h) {
          if (h) out += ", ";
          append_ring(&out, o.holes[h]);
        }
        out += "]";
      }
    }
    out += "}";
  }
  out += scene.obstacles.empty() ? "]" : "\n  ]";
  if (!scene.queries.empty()) {
    out += ",\n  \"queries\": [";
    for (std::size_t i = 0; i < scene.queries.size(); ++i) {
      const QueryDef& q = scene.queries[i];
      out += i ? ",\n    {" : "\n    {";
      if (!q.id.empty()) {
        out += "\"id\": ";
        append_string(&out, q.id);
        out += ", ";
      }
      out += "\"start\": ";
      append_point(&out, q.start);
      out += ", \"goal\": ";
      append_point(&out, q.goal);
      out += "}";
    }
    out += "\n  ]";
  }
  if (!scene.waypoints.empty()) {
    out += ",\n  \"waypoints\": ";
    append_ring(&out, scene.waypoints);
  }
  out += "\n}\n";
  return out;
}

}  // namespace navcore::io
