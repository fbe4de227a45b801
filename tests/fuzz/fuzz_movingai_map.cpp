// libFuzzer target: Moving AI .map parsing returns a status for any input, and
// a parsed grid is consistent with its size.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "navcore/io/movingai.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  navcore::GridMap grid;
  if (!navcore::io::parse_movingai_map(text, "fuzz.map", &grid).is_ok()) return 0;
  if (grid.width < 1 || grid.height < 1 ||
      grid.blocked.size() != static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height)) {
    std::abort();
  }
  return 0;
}
