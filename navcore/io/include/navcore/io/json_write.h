// navcore/io/json_write.h: small JSON writing helpers shared by the command
// line and the script runner (the core has no JSON dependency).
#pragma once

#include <string>
#include <string_view>

namespace navcore::io {

/// Appends the shortest text that reads back as the same double; null for a
/// non-finite one.
void append_json_number(std::string* out, double v);

}  // namespace navcore::io
