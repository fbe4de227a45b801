// navcore/io/scene_json.h: the `navcore.scene/1` file format (CONTRACT.md §1).
#pragma once

#include <string>
#include <string_view>

#include "navcore/scene.h"
#include "navcore/status.h"

namespace navcore::io {

/// Parses a scene document. `source` names the file in messages
/// ("level.json: obstacle 3 (\"crate\"): ..."). Never throws; any malformed,
/// truncated or out-of-range input gives invalid_input with one clear line.
/// The scene is validated (validate_scene) before it is returned.
Status parse_scene_json(std::string_view text, std::string_view source, Scene* out);

/// Reads and parses a scene file.
Status load_scene_file(const std::string& path, Scene* out);

/// Writes a scene as `navcore.scene/1` JSON (round-trips through parse_scene_json).
std::string scene_to_json(const Scene& scene);

}  // namespace navcore::io
