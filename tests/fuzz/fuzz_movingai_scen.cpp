// libFuzzer target: Moving AI .scen parsing returns a status for any input, and
// every parsed scenario lies on its map.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "navcore/io/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<navcore::io::Scenario> scenarios;
  if (!navcore::io::parse_movingai_scen(text, "fuzz.scen", &scenarios).is_ok()) return 0;
  for (const navcore::io::Scenario& s : scenarios) {
    const bool on_map = s.start_x >= 0 && s.start_y >= 0 && s.goal_x >= 0 && s.goal_y >= 0 &&
                        s.start_x < s.map_width && s.goal_x < s.map_width && s.start_y < s.map_height &&
                        s.goal_y < s.map_height;
    if (!on_map || !std::isfinite(s.optimal_length) || s.map.empty()) std::abort();
  }
  return 0;
}
