// navcore/io/points_json.h: the point-set file of `navcore graph`
// (CONTRACT.md §6): {"points": [[x, y], ...]}.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "navcore/status.h"
#include "navcore/types.h"

namespace navcore::io {

/// Parses a point-set document. Errors (invalid_input) name the source and the
/// point index: not JSON, no "points" array, a point that is not [x, y] with
/// finite numbers, a coordinate beyond 1e9. Duplicates are left to the graph
/// builders, which name both indices.
Status parse_points_json(std::string_view text, std::string_view source, std::vector<Vec2>* out);
Status load_points_file(const std::string& path, std::vector<Vec2>* out);

}  // namespace navcore::io
