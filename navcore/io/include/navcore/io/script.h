// navcore/io/script.h: scripted scenarios, `navcore.script/1` (CONTRACT.md
// §5): a timeline of obstacle edits and path requests played against one
// navigation world tick by tick, through the budgeted query service.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "navcore/query_service.h"
#include "navcore/scene.h"
#include "navcore/status.h"
#include "navcore/world.h"

namespace navcore::io {

struct ScriptEvent {
  enum class Kind : std::uint8_t { request, add, remove, move, cancel, enable_link, disable_link };
  int tick = 0;
  Kind kind = Kind::request;
  std::string id;         ///< request id (request, cancel), obstacle id (add, remove, move) or link id
  Vec2 start, goal;       ///< request
  int priority = 0;       ///< request
  ObstacleDef obstacle;   ///< add, move (the new shape)
  std::size_t index = 0;  ///< position in the file's "events", for messages
};

struct Script {
  Scene scene;
  RoadmapOptions roadmap;           ///< "graph" and "radius"
  TickBudget budget;                ///< per tick: "expansions" and/or "micros"
  int ticks = 1000;                 ///< the run ends after this many ticks at the latest
  std::vector<ScriptEvent> events;  ///< sorted by tick, file order within a tick
};

/// Parses a script. `source` names it in messages; `base_dir` resolves a
/// "scene_file" given relative to the script.
Status parse_script_json(std::string_view text, std::string_view source, const std::string& base_dir,
                         Script* out);
Status load_script_file(const std::string& path, Script* out);

/// What a tick produced: one per tick in which something finished or the world changed.
struct TickLine {
  int tick = 0;
  std::uint64_t version = 0;  ///< roadmap changes applied so far by the script's edits
  TickReport report;
  struct Done {
    std::string id;
    PathResult result;
  };
  std::vector<Done> done;
  bool world_changed = false;
  /// The world as it stands in this tick, for checks from the callback
  /// (valid only during it; do not edit it).
  NavWorld* world = nullptr;
};

/// Plays a script: each tick applies that tick's edits, then its new
/// requests join, then the searches advance within the budget. Calls `emit`
/// for every tick in which something finished or the world changed. Errors
/// (an edit naming an unknown obstacle or request, an invalid shape) stop the
/// run with a message naming the event.
Status play_script(const Script& script, const std::function<void(const TickLine&)>& emit);

/// One contract §5 output line (without the newline).
std::string tick_line_json(const TickLine& line, bool with_paths = true);

}  // namespace navcore::io
