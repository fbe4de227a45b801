// script.cpp: navcore.script/1 parsing and playing.
#include "navcore/io/script.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "navcore/io/json_write.h"
#include "navcore/io/scene_json.h"
#include "text_file.h"

namespace navcore::io {

namespace {

using nlohmann::json;

constexpr std::string_view kScriptFormat = "navcore.script/1";

Status fail(std::string_view source, const std::string& why) {
  return Status::invalid(std::string(source) + ": " + why);
}

bool read_point(const json& j, Vec2* out) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) return false;
  *out = {j[0].get<double>(), j[1].get<double>()};
  return is_valid_coordinate(out->x) && is_valid_coordinate(out->y);
}

// Reads one obstacle object with the scene parser (its rules and messages),
// by wrapping it in a one-obstacle scene.
Status read_obstacle(const json& j, const std::string& what, ObstacleDef* out) {
  json scene = {{"format", "navcore.scene/1"}, {"obstacles", json::array({j})}};
  Scene parsed;
  if (Status s = parse_scene_json(scene.dump(), what, &parsed); !s) return s;
  *out = std::move(parsed.obstacles.at(0));
  return Status::success();
}

}  // namespace

Status parse_script_json(std::string_view text, std::string_view source, const std::string& base_dir,
                         Script* out) {
  const std::string src(source.empty() ? "<script>" : source);
  try {
    const json doc = json::parse(text.begin(), text.end(), nullptr, false);
    if (doc.is_discarded()) return fail(src, "not valid JSON");
    if (!doc.is_object()) return fail(src, "the top level must be a JSON object");
    if (!doc.contains("format") || !doc["format"].is_string() ||
        doc["format"].get<std::string>() != kScriptFormat) {
      return fail(src, "missing or unknown \"format\" (expected \"navcore.script/1\")");
    }
    Script script;
    if (doc.contains("scene")) {
      if (!doc["scene"].is_object()) return fail(src, "\"scene\" must be a scene object");
      if (Status s = parse_scene_json(doc["scene"].dump(), src + ": scene", &script.scene); !s) return s;
    } else if (doc.contains("scene_file")) {
      if (!doc["scene_file"].is_string()) return fail(src, "\"scene_file\" must be a path");
      const std::filesystem::path p = std::filesystem::path(base_dir) / doc["scene_file"].get<std::string>();
      if (Status s = load_scene_file(p.string(), &script.scene); !s) return s;
    } else {
      return fail(src, "needs \"scene\" or \"scene_file\"");
    }
    if (doc.contains("graph")) {
      if (!doc["graph"].is_string()) return fail(src, "\"graph\" must be a string");
      if (Status s = parse_graph_spec(doc["graph"].get<std::string>(), &script.roadmap.graph); !s) {
        return fail(src, s.message);
      }
    }
    if (doc.contains("radius")) {
      if (!doc["radius"].is_number()) return fail(src, "\"radius\" must be a number");
      script.roadmap.radius = doc["radius"].get<double>();
      if (!std::isfinite(script.roadmap.radius) || script.roadmap.radius < 0 || script.roadmap.radius > 1e9) {
        return fail(src, "\"radius\" must be from 0 to 1e9");
      }
    }
    if (doc.contains("budget")) {
      const json& b = doc["budget"];
      if (!b.is_object())
        return fail(src, "\"budget\" must be an object with \"expansions\" and/or \"micros\"");
      if (b.contains("expansions")) {
        if (!b["expansions"].is_number_unsigned() || b["expansions"].get<std::uint64_t>() == 0) {
          return fail(src, "budget \"expansions\" must be a positive integer");
        }
        script.budget.expansions = b["expansions"].get<std::uint64_t>();
      }
      if (b.contains("micros")) {
        if (!b["micros"].is_number() || !(b["micros"].get<double>() > 0)) {
          return fail(src, "budget \"micros\" must be a positive number");
        }
        script.budget.micros = b["micros"].get<double>();
      }
    }
    if (doc.contains("ticks")) {
      if (!doc["ticks"].is_number_integer() || doc["ticks"].get<std::int64_t>() < 1 ||
          doc["ticks"].get<std::int64_t>() > 100000000) {
        return fail(src, "\"ticks\" must be an integer from 1 to 1e8");
      }
      script.ticks = doc["ticks"].get<int>();
    }
    if (doc.contains("events")) {
      const json& events = doc["events"];
      if (!events.is_array()) return fail(src, "\"events\" must be an array");
      for (std::size_t i = 0; i < events.size(); ++i) {
        const json& e = events[i];
        const std::string what = src + ": event " + std::to_string(i);
        if (!e.is_object()) return Status::invalid(what + ": must be an object");
        ScriptEvent ev;
        ev.index = i;
        if (!e.contains("tick") || !e["tick"].is_number_integer() || e["tick"].get<std::int64_t>() < 0 ||
            e["tick"].get<std::int64_t>() > 100000000) {
          return Status::invalid(what + ": \"tick\" must be an integer from 0 to 1e8");
        }
        ev.tick = e["tick"].get<int>();
        int kinds = 0;
        if (e.contains("request")) {
          ++kinds;
          const json& r = e["request"];
          ev.kind = ScriptEvent::Kind::request;
          if (!r.is_object() || !r.contains("id") || !r["id"].is_string()) {
            return Status::invalid(what + ": \"request\" needs an \"id\" string");
          }
          ev.id = r["id"].get<std::string>();
          if (!r.contains("start") || !read_point(r["start"], &ev.start) || !r.contains("goal") ||
              !read_point(r["goal"], &ev.goal)) {
            return Status::invalid(what + " (request \"" + ev.id +
                                   "\"): \"start\" and \"goal\" must be [x, y] within 1e9");
          }
          if (r.contains("priority")) {
            if (!r["priority"].is_number_integer())
              return Status::invalid(what + ": \"priority\" must be an integer");
            ev.priority = r["priority"].get<int>();
          }
        }
        if (e.contains("add") || e.contains("move")) {
          const bool add = e.contains("add");
          kinds += add && e.contains("move") ? 2 : 1;
          const json& o = add ? e["add"] : e["move"];
          ev.kind = add ? ScriptEvent::Kind::add : ScriptEvent::Kind::move;
          if (!o.is_object() || !o.contains("id") || !o["id"].is_string()) {
            return Status::invalid(what + ": the obstacle needs an \"id\" string");
          }
          ev.id = o["id"].get<std::string>();
          if (Status s = read_obstacle(o, what, &ev.obstacle); !s) return s;
        }
        if (e.contains("remove")) {
          ++kinds;
          ev.kind = ScriptEvent::Kind::remove;
          if (!e["remove"].is_string()) return Status::invalid(what + ": \"remove\" must be an obstacle id");
          ev.id = e["remove"].get<std::string>();
        }
        if (e.contains("cancel")) {
          ++kinds;
          ev.kind = ScriptEvent::Kind::cancel;
          if (!e["cancel"].is_string()) return Status::invalid(what + ": \"cancel\" must be a request id");
          ev.id = e["cancel"].get<std::string>();
        }
        // Off-mesh link toggles (an addition to the format): a door link opens or closes.
        for (const auto& [key, kind] : {std::pair{"enable_link", ScriptEvent::Kind::enable_link},
                                        std::pair{"disable_link", ScriptEvent::Kind::disable_link}}) {
          if (!e.contains(key)) continue;
          ++kinds;
          ev.kind = kind;
          if (!e[key].is_string()) return Status::invalid(what + ": \"" + key + "\" must be a link id");
          ev.id = e[key].get<std::string>();
        }
        if (kinds != 1)
          return Status::invalid(
              what + ": needs exactly one of request, add, remove, move, cancel, enable_link, disable_link");
        script.events.push_back(std::move(ev));
      }
      std::stable_sort(script.events.begin(), script.events.end(),
                       [](const ScriptEvent& a, const ScriptEvent& b) { return a.tick < b.tick; });
    }
    *out = std::move(script);
    return Status::success();
  } catch (const std::exception& e) {
    return fail(src, std::string("cannot parse (") + e.what() + ")");
  }
}

Status load_script_file(const std::string& path, Script* out) {
  std::string text;
  if (Status s = detail::read_text_file(path, &text); !s) return s;
  return parse_script_json(text, path, std::filesystem::path(path).parent_path().string(), out);
}

Status play_script(const Script& script, const std::function<void(const TickLine&)>& emit) {
  NavWorld world;
  if (Status s = world.load_scene(script.scene); !s) return s;
  QueryService service(world);
  std::map<std::string, RequestId> requests;
  std::vector<TickLine::Done> finished;
  std::map<std::uint64_t, std::string> names;  // request handle -> id
  std::uint64_t version = 0;
  std::size_t next_event = 0;
  auto name_of = [&](const ScriptEvent& ev) {
    return "event " + std::to_string(ev.index) + " (tick " + std::to_string(ev.tick) + ")";
  };
  for (int tick = 0; tick < script.ticks; ++tick) {
    TickLine line;
    line.tick = tick;
    for (; next_event < script.events.size() && script.events[next_event].tick == tick; ++next_event) {
      const ScriptEvent& ev = script.events[next_event];
      switch (ev.kind) {
        case ScriptEvent::Kind::add: {
          if (Status s = world.add_obstacle(ev.obstacle); !s)
            return Status::invalid(name_of(ev) + ": " + s.message);
          ++version;
          line.world_changed = true;
          break;
        }
        case ScriptEvent::Kind::remove:
        case ScriptEvent::Kind::move: {
          const ObstacleId id = world.find_obstacle(ev.id);
          if (id.is_null()) return Status::invalid(name_of(ev) + ": no obstacle \"" + ev.id + "\"");
          const Status s = ev.kind == ScriptEvent::Kind::remove ? world.remove_obstacle(id)
                                                                : world.move_obstacle(id, ev.obstacle);
          if (!s) return Status::invalid(name_of(ev) + ": " + s.message);
          ++version;
          line.world_changed = true;
          break;
        }
        case ScriptEvent::Kind::cancel: {
          const auto it = requests.find(ev.id);
          if (it == requests.end()) return Status::invalid(name_of(ev) + ": no request \"" + ev.id + "\"");
          if (service.status(it->second) == StatusCode::in_progress) {
            service.cancel(it->second);
            PathResult r;
            r.status = StatusCode::cancelled;
            line.done.push_back({ev.id, r});
          }
          break;
        }
        case ScriptEvent::Kind::enable_link:
        case ScriptEvent::Kind::disable_link: {
          const OffMeshLinkId id = world.find_offmesh_link(ev.id);
          if (id.is_null()) return Status::invalid(name_of(ev) + ": no link \"" + ev.id + "\"");
          if (Status s = world.set_offmesh_link_enabled(id, ev.kind == ScriptEvent::Kind::enable_link); !s)
            return Status::invalid(name_of(ev) + ": " + s.message);
          line.world_changed = true;  // not a roadmap change: `version` stays
          break;
        }
        case ScriptEvent::Kind::request:
          break;
      }
    }
    // New requests join after the tick's edits (file order).
    for (std::size_t k = 0; k < next_event; ++k) {
      const ScriptEvent& ev = script.events[k];
      if (ev.tick != tick || ev.kind != ScriptEvent::Kind::request) continue;
      if (requests.count(ev.id))
        return Status::invalid(name_of(ev) + ": request id \"" + ev.id + "\" used twice");
      RequestOptions opts;
      opts.priority = ev.priority;
      opts.roadmap = script.roadmap;
      opts.on_done = [&finished, &names](RequestId rid, const PathResult& r) {
        finished.push_back({names[rid.value], r});
      };
      const RequestId rid = service.request(ev.start, ev.goal, std::move(opts));
      requests[ev.id] = rid;
      names[rid.value] = ev.id;
    }
    finished.clear();
    line.report = service.tick(script.budget);
    for (auto& d : finished) line.done.push_back(std::move(d));
    line.version = version;
    line.world = &world;
    if (!line.done.empty() || line.world_changed) emit(line);
    if (service.pending() == 0 && next_event == script.events.size()) break;
  }
  return Status::success();
}

std::string tick_line_json(const TickLine& line, bool with_paths) {
  std::string out = "{\"tick\":" + std::to_string(line.tick) +
                    ",\"version\":" + std::to_string(line.version) +
                    ",\"expansions\":" + std::to_string(line.report.expansions) + ",\"micros\":";
  append_json_number(&out, line.report.micros);
  out += ",\"done\":[";
  for (std::size_t i = 0; i < line.done.size(); ++i) {
    const auto& d = line.done[i];
    if (i) out += ',';
    out += "{\"id\":" + json(d.id).dump(-1, ' ', false, json::error_handler_t::replace) + ",\"status\":\"" +
           to_string(d.result.status) + "\"";
    if (d.result.status == StatusCode::ok) {
      out += ",\"length\":";
      append_json_number(&out, d.result.length);
      if (with_paths) {
        out += ",\"path\":[";
        for (std::size_t k = 0; k < d.result.path.size(); ++k) {
          if (k) out += ',';
          out += '[';
          append_json_number(&out, d.result.path[k].x);
          out += ',';
          append_json_number(&out, d.result.path[k].y);
          out += ']';
        }
        out += ']';
        if (!d.result.links.empty()) {  // pieces taking an off-mesh link (an addition to §5)
          out += ",\"links\":[";
          for (std::size_t k = 0; k < d.result.links.size(); ++k) {
            if (k) out += ',';
            out += std::to_string(d.result.links[k].piece);
          }
          out += ']';
        }
      }
    }
    out += '}';
  }
  out += "]}";
  return out;
}

}  // namespace navcore::io
