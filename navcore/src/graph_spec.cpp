// graph_spec.cpp: "visibility", "theta:M", "yao:M", "clearance", "gabriel", "rng".
#include <charconv>
#include <string>

#include "navcore/world.h"

namespace navcore {

Status parse_graph_spec(std::string_view text, GraphSpec* out) {
  if (text == "visibility") {
    *out = {GraphKind::visibility, 0};
    return Status::success();
  }
  if (text == "clearance" || text == "gabriel" || text == "rng") {
    *out = {text == "clearance" ? GraphKind::clearance
            : text == "gabriel" ? GraphKind::gabriel
                                : GraphKind::rng,
            0};
    return Status::success();
  }
  const auto colon = text.find(':');
  const std::string_view kind = text.substr(0, colon);
  if (colon == std::string_view::npos || (kind != "theta" && kind != "yao")) {
    return Status::invalid("unknown graph \"" + std::string(text) +
                           "\": expected visibility, theta:M, yao:M, clearance, gabriel or rng");
  }
  const std::string_view digits = text.substr(colon + 1);
  int m = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), m);
  if (ec != std::errc() || ptr != digits.data() + digits.size() || m < 2 || m > 1024) {
    return Status::invalid("graph \"" + std::string(text) +
                           "\": the cone count M must be an integer from 2 to 1024");
  }
  *out = {kind == "theta" ? GraphKind::theta : GraphKind::yao, m};
  return Status::success();
}

std::string to_string(const GraphSpec& spec) {
  switch (spec.kind) {
    case GraphKind::visibility:
      return "visibility";
    case GraphKind::theta:
      return "theta:" + std::to_string(spec.cones);
    case GraphKind::yao:
      return "yao:" + std::to_string(spec.cones);
    case GraphKind::clearance:
      return "clearance";
    case GraphKind::gabriel:
      return "gabriel";
    case GraphKind::rng:
      return "rng";
  }
  return "visibility";
}

}  // namespace navcore
