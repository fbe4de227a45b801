// points_json.cpp: {"points": [[x, y], ...]}.
#include "navcore/io/points_json.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "navcore/scene.h"
#include "text_file.h"

namespace navcore::io {

Status parse_points_json(std::string_view text, std::string_view source, std::vector<Vec2>* out) {
  const std::string where(source.empty() ? "<points>" : source);
  try {
    const nlohmann::json doc = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
    if (doc.is_discarded()) return Status::invalid(where + ": not valid JSON");
    if (!doc.is_object() || !doc.contains("points") || !doc["points"].is_array()) {
      return Status::invalid(where + ": expected an object with a \"points\" array of [x, y] pairs");
    }
    const auto& pts = doc["points"];
    std::vector<Vec2> points;
    points.reserve(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto& p = pts[i];
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        return Status::invalid(where + ": point " + std::to_string(i) + " must be [x, y] with two numbers");
      }
      const Vec2 v{p[0].get<double>(), p[1].get<double>()};
      if (!is_valid_coordinate(v.x) || !is_valid_coordinate(v.y)) {
        return Status::invalid(where + ": point " + std::to_string(i) +
                               ": coordinate not finite or beyond 1e9");
      }
      points.push_back(v);
    }
    *out = std::move(points);
    return Status::success();
  } catch (const std::exception& e) {
    return Status::invalid(where + ": cannot parse (" + e.what() + ")");
  }
}

Status load_points_file(const std::string& path, std::vector<Vec2>* out) {
  std::string text;
  if (Status s = detail::read_text_file(path, &text); !s) return s;
  return parse_points_json(text, path, out);
}

}  // namespace navcore::io
