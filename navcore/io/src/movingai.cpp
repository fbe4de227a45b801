// movingai.cpp: Moving AI `.map` and `.scen` files (CONTRACT.md §2).
//
// Both parsers walk the text line by line without copying it, tolerate "\r\n"
// and trailing white space, and report errors as "SOURCE:LINE: what". Sizes
// are checked against the header limits and against the text actually present
// before anything is allocated, so a lying header cannot make them allocate
// much.
#include <charconv>
#include <cmath>
#include <exception>
#include <string>
#include <system_error>
#include <vector>

#include "navcore/io/movingai.h"
#include "text_file.h"

namespace navcore::io {
namespace {

constexpr int kMaxSide = 65536;
constexpr std::size_t kMaxCells = std::size_t{1} << 28;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Hands out the lines of a text one at a time, with 1-based numbers.
class Lines {
 public:
  explicit Lines(std::string_view text) : rest_(text) {}

  /// The next line without its "\n" (a "\r" before it is kept; callers trim).
  bool next(std::string_view* line) {
    if (done_) return false;
    const std::size_t end = rest_.find('\n');
    if (end == std::string_view::npos) {
      *line = rest_;
      done_ = true;
      if (rest_.empty()) return false;  // the text ended with "\n"
    } else {
      *line = rest_.substr(0, end);
      rest_.remove_prefix(end + 1);
    }
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }
  std::size_t remaining_bytes() const { return done_ ? 0 : rest_.size(); }

 private:
  std::string_view rest_;
  std::size_t number_ = 0;
  bool done_ = false;
};

/// The fields of a line split at runs of white space.
std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> fields;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    if (i == s.size()) break;
    const std::size_t start = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    fields.push_back(s.substr(start, i - start));
  }
  return fields;
}

std::vector<std::string_view> split_tabs(std::string_view s) {
  std::vector<std::string_view> fields;
  for (;;) {
    const std::size_t tab = s.find('\t');
    fields.push_back(trim(s.substr(0, tab)));
    if (tab == std::string_view::npos) break;
    s.remove_prefix(tab + 1);
  }
  return fields;
}

bool parse_int(std::string_view s, int* out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_double(std::string_view s, double* out) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*out);
}

/// A short, printable excerpt of a line for messages.
std::string excerpt(std::string_view s) {
  constexpr std::size_t kMax = 40;
  std::string out = "\"";
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out.push_back(c < 0x20 || c >= 0x7f || c == '"' ? '?' : s[i]);
  }
  if (s.size() > kMax) out += "...";
  out += "\"";
  return out;
}

class Reporter {
 public:
  explicit Reporter(std::string_view source) : source_(detail::source_name(source)) {}
  Status at(std::size_t line, std::string_view why) const {
    return Status::invalid(source_ + ":" + std::to_string(line) + ": " + std::string(why));
  }
  Status whole(std::string_view why) const { return Status::invalid(source_ + ": " + std::string(why)); }

 private:
  std::string source_;
};

Status parse_map(std::string_view text, std::string_view source, GridMap* out) {
  const Reporter report(source);
  Lines lines(text);
  std::string_view line;
  int width = 0, height = 0;
  bool saw_map = false;
  while (!saw_map && lines.next(&line)) {
    line = trim(line);
    if (line.empty()) continue;
    const std::vector<std::string_view> f = split_ws(line);
    const std::size_t n = lines.number();
    if (f[0] == "type") {
      if (f.size() != 2 || f[1] != "octile") {
        return report.at(n, "unsupported map type " + excerpt(line) + " (expected \"type octile\")");
      }
    } else if (f[0] == "height" || f[0] == "width") {
      int v = 0;
      if (f.size() != 2 || !parse_int(f[1], &v)) {
        return report.at(n, std::string(f[0]) + " must be one whole number, got " + excerpt(line));
      }
      if (v < 1 || v > kMaxSide) {
        return report.at(n, std::string(f[0]) + " " + std::to_string(v) + " is out of range (1..65536)");
      }
      (f[0] == "height" ? height : width) = v;
    } else if (f[0] == "map" && f.size() == 1) {
      saw_map = true;
    } else {
      return report.at(n,
                       "unexpected header line " + excerpt(line) + " (expected type, height, width or map)");
    }
  }
  if (!saw_map) {
    return report.whole(text.empty() ? "empty file (expected a Moving AI map header)"
                                     : "truncated header: no \"map\" line");
  }
  if (width == 0 || height == 0) {
    return report.at(lines.number(), width == 0 ? "missing \"width\" line before \"map\""
                                                : "missing \"height\" line before \"map\"");
  }
  const std::size_t w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  if (w * h > kMaxCells) {
    return report.whole("map " + std::to_string(width) + "x" + std::to_string(height) +
                        " has more than 2^28 cells");
  }
  if (w * h > lines.remaining_bytes()) {
    return report.whole("truncated: the header says " + std::to_string(width) + "x" + std::to_string(height) +
                        " but the file holds fewer cells");
  }
  GridMap grid;
  grid.width = width;
  grid.height = height;
  grid.blocked.resize(w * h);
  for (std::size_t y = 0; y < h; ++y) {
    if (!lines.next(&line)) {
      return report.whole("truncated: " + std::to_string(y) + " of " + std::to_string(height) + " map rows");
    }
    line = trim(line);
    if (line.size() != w) {
      return report.at(lines.number(), "map row " + std::to_string(y) + " has " +
                                           std::to_string(line.size()) + " cells, expected " +
                                           std::to_string(width));
    }
    std::uint8_t* row = grid.blocked.data() + y * w;
    for (std::size_t x = 0; x < w; ++x) {
      const char c = line[x];
      row[x] = (c == '.' || c == 'G' || c == 'S') ? 0 : 1;
    }
  }
  while (lines.next(&line)) {
    if (!trim(line).empty()) {
      return report.at(lines.number(), "unexpected text after the last map row (the header says " +
                                           std::to_string(height) + " rows)");
    }
  }
  *out = std::move(grid);
  return Status::success();
}

Status parse_scen(std::string_view text, std::string_view source, std::vector<Scenario>* out) {
  const Reporter report(source);
  Lines lines(text);
  std::string_view line;
  bool saw_version = false;
  std::vector<Scenario> scenarios;
  while (lines.next(&line)) {
    line = trim(line);
    if (line.empty()) continue;
    const std::size_t n = lines.number();
    if (!saw_version) {
      const std::vector<std::string_view> f = split_ws(line);
      double version = 0.0;
      if (f.size() != 2 || f[0] != "version" || !parse_double(f[1], &version)) {
        return report.at(n, "expected \"version 1\", got " + excerpt(line));
      }
      if (version != 1.0)
        return report.at(n, "unsupported scenario version " + excerpt(f[1]) + " (expected 1)");
      saw_version = true;
      continue;
    }
    std::vector<std::string_view> f = split_ws(line);
    if (f.size() != 9) {
      // A tab-separated file may have a map name with spaces in it.
      std::vector<std::string_view> tabs = split_tabs(line);
      if (tabs.size() == 9) f = std::move(tabs);
    }
    if (f.size() != 9) {
      return report.at(n,
                       "expected 9 columns (bucket, map, width, height, start x, start y, goal x, goal y, "
                       "optimal length), found " +
                           std::to_string(f.size()));
    }
    Scenario s;
    s.map = std::string(f[1]);
    if (s.map.empty()) return report.at(n, "empty map name");
    const char* names[] = {"bucket",  nullptr,   "map width", "map height",
                           "start x", "start y", "goal x",    "goal y"};
    int* fields[] = {&s.bucket,  nullptr,    &s.map_width, &s.map_height,
                     &s.start_x, &s.start_y, &s.goal_x,    &s.goal_y};
    for (std::size_t k = 0; k < 8; ++k) {
      if (fields[k] != nullptr && !parse_int(f[k], fields[k])) {
        return report.at(n, std::string(names[k]) + " must be a whole number, got " + excerpt(f[k]));
      }
    }
    if (!parse_double(f[8], &s.optimal_length) || s.optimal_length < 0.0) {
      return report.at(n, "optimal length must be a finite number >= 0, got " + excerpt(f[8]));
    }
    if (s.bucket < 0) return report.at(n, "bucket must be >= 0");
    if (s.map_width < 1 || s.map_width > kMaxSide || s.map_height < 1 || s.map_height > kMaxSide) {
      return report.at(n, "map size " + std::to_string(s.map_width) + "x" + std::to_string(s.map_height) +
                              " is out of range (1..65536)");
    }
    const auto inside = [&](int x, int y) { return x >= 0 && y >= 0 && x < s.map_width && y < s.map_height; };
    const std::string size = std::to_string(s.map_width) + "x" + std::to_string(s.map_height) + " map";
    if (!inside(s.start_x, s.start_y)) {
      return report.at(n, "start (" + std::to_string(s.start_x) + ", " + std::to_string(s.start_y) +
                              ") lies outside the " + size);
    }
    if (!inside(s.goal_x, s.goal_y)) {
      return report.at(n, "goal (" + std::to_string(s.goal_x) + ", " + std::to_string(s.goal_y) +
                              ") lies outside the " + size);
    }
    scenarios.push_back(std::move(s));
  }
  if (!saw_version) return report.whole("empty file (expected \"version 1\")");
  *out = std::move(scenarios);
  return Status::success();
}

}  // namespace

Status parse_movingai_map(std::string_view text, std::string_view source, GridMap* out) {
  try {
    return parse_map(text, source, out);
  } catch (const std::exception& e) {  // allocation failure only
    return Status::invalid(std::string(detail::source_name(source)) + ": cannot parse (" + e.what() + ")");
  }
}

Status load_movingai_map(const std::string& path, GridMap* out) {
  std::string text;
  if (Status s = detail::read_text_file(path, &text); !s) return s;
  return parse_movingai_map(text, path, out);
}

Status parse_movingai_scen(std::string_view text, std::string_view source, std::vector<Scenario>* out) {
  try {
    return parse_scen(text, source, out);
  } catch (const std::exception& e) {  // allocation failure only
    return Status::invalid(std::string(detail::source_name(source)) + ": cannot parse (" + e.what() + ")");
  }
}

Status load_movingai_scen(const std::string& path, std::vector<Scenario>* out) {
  std::string text;
  if (Status s = detail::read_text_file(path, &text); !s) return s;
  return parse_movingai_scen(text, path, out);
}

Vec2 scenario_start(const Scenario& s, bool lattice) {
  const double d = lattice ? 0.0 : 0.5;
  return {s.start_x + d, s.start_y + d};
}

Vec2 scenario_goal(const Scenario& s, bool lattice) {
  const double d = lattice ? 0.0 : 0.5;
  return {s.goal_x + d, s.goal_y + d};
}

}  // namespace navcore::io
