// libFuzzer target: navcore.scene/1 parsing (and validation) must return a
// status for any input: no crash, no hang, no sanitizer report. A scene that
// parses must round-trip through scene_to_json.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "navcore/io/scene_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  navcore::Scene scene;
  if (!navcore::io::parse_scene_json(text, "fuzz.json", &scene).is_ok()) return 0;
  const std::string written = navcore::io::scene_to_json(scene);
  navcore::Scene back;
  if (!navcore::io::parse_scene_json(written, "rewritten.json", &back).is_ok()) std::abort();
  if (navcore::io::scene_to_json(back) != written) std::abort();
  return 0;
}
