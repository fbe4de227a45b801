// text_file.h (internal to navcore::io): whole-file reading for the parsers.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "navcore/status.h"

namespace navcore::io::detail {

/// The largest file the parsers read: room for the largest grid the map limits
/// allow (2^28 cells), and a guard against /dev/zero and friends.
inline constexpr std::size_t kMaxFileBytes = std::size_t{512} << 20;

/// Reads a whole file. Errors name the path: "PATH: cannot open (No such file or directory)".
Status read_text_file(const std::string& path, std::string* out);

/// The file name used in messages: the path as given.
inline std::string_view source_name(std::string_view source) { return source.empty() ? "<input>" : source; }

}  // namespace navcore::io::detail
