// libFuzzer target: navcore.script/1 parsing must return a status for any
// input; a script that parses is played for a bounded number of ticks, which
// must end with a status too (unknown ids are errors, never crashes).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "navcore/io/script.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  navcore::io::Script script;
  if (!navcore::io::parse_script_json(text, "fuzz.json", ".", &script).is_ok()) return 0;
  if (script.scene.obstacles.size() > 64 || script.events.size() > 64) return 0;  // keep runs short
  script.ticks = std::min(script.ticks, 50);
  (void)navcore::io::play_script(script, [](const navcore::io::TickLine&) {});
  return 0;
}
