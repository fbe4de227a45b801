// scene.cpp: validation of obstacles and scenes (CONTRACT.md §1), and the
// contract's spelling of status codes.
//
// Every geometric decision is made on the fixed-point plane of exact.h, so a
// ring is accepted or rejected exactly as the roadmap builder will see it: no
// epsilon. The self-intersection test is a Shamos-Hoey sweep, O(n log n).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpedantic"  // exact.h spells __int128 without __extension__
#include "exact.h"
#pragma GCC diagnostic pop
#include "navcore/scene.h"
#include "navcore/status.h"

namespace navcore {

const char* to_string(StatusCode code) {
  switch (code) {
    case StatusCode::ok:
      return "found";
    case StatusCode::invalid_input:
      return "invalid_input";
    case StatusCode::unreachable:
      return "unreachable";
    case StatusCode::start_blocked:
      return "start_blocked";
    case StatusCode::goal_blocked:
      return "goal_blocked";
    case StatusCode::cancelled:
      return "cancelled";
    case StatusCode::in_progress:
      return "in_progress";
    case StatusCode::out_of_budget:
      return "out_of_budget";
    case StatusCode::not_found:
      return "not_found";
  }
  return "invalid_input";
}

bool is_valid_coordinate(double value) { return std::isfinite(value) && std::fabs(value) <= kMaxCoordinate; }

namespace {

using detail::i128;
using detail::IPoint;

std::string join(std::string_view what, std::string_view rest) {
  std::string s(what);
  s += ": ";
  s += rest;
  return s;
}

/// Why a coordinate is invalid ("not finite" / "out of range"), for messages.
const char* coordinate_problem(double v) {
  return std::isfinite(v) ? "out of range (|value| > 1e9)" : "not a finite number";
}

/// The ring's edge i runs from vertex i to vertex (i + 1) mod n.
struct Edges {
  const std::vector<IPoint>& p;
  std::size_t n;

  IPoint from(std::size_t e) const { return p[e]; }
  IPoint to(std::size_t e) const { return p[e + 1 == n ? 0 : e + 1]; }
  bool adjacent(std::size_t a, std::size_t b) const { return (a + 1) % n == b || (b + 1) % n == a; }
};

enum class Contact : std::uint8_t { none, cross, touch, overlap };

/// How edges a and b meet, beyond what a simple ring allows (adjacent edges
/// share exactly their common vertex, other edges nothing).
Contact bad_contact(const Edges& g, std::size_t a, std::size_t b) {
  if (a == b) return Contact::none;
  if (g.adjacent(a, b)) {
    // Common vertex c; other endpoints u (of one edge) and w (of the other).
    // They meet elsewhere only when u, c, w are collinear with u and w on the
    // same side of c: the ring folds back on itself.
    const std::size_t first = (a + 1) % g.n == b ? a : b;  // edge ending at c
    const std::size_t second = first == a ? b : a;         // edge starting at c
    const IPoint u = g.from(first), c = g.to(first), w = g.to(second);
    if (detail::orient(u, c, w) == 0 && detail::dot(u.x - c.x, u.y - c.y, w.x - c.x, w.y - c.y) > 0) {
      return Contact::overlap;
    }
    return Contact::none;
  }
  const IPoint a0 = g.from(a), a1 = g.to(a), b0 = g.from(b), b1 = g.to(b);
  if (!detail::segments_intersect(a0, a1, b0, b1)) return Contact::none;
  if (detail::proper_crossing(a0, a1, b0, b1)) return Contact::cross;
  if (detail::orient(a0, a1, b0) == 0 && detail::orient(a0, a1, b1) == 0) return Contact::overlap;
  return Contact::touch;
}

/// Shamos-Hoey sweep over the ring's edges in lexicographic (x, then y) order.
/// Vertices are pairwise distinct (checked before), so only the two edges of a
/// vertex have it as an endpoint. Finds a pair of edges in bad contact when one
/// exists: every pair is tested with the full closed-segment test when it
/// becomes adjacent in the sweep order, and the order is exact up to the first
/// bad contact (the classic argument, which carries over to touching pairs
/// because the only legal contacts are at shared vertices).
bool find_bad_pair(const std::vector<IPoint>& pts, std::size_t* out_a, std::size_t* out_b, Contact* kind) {
  const std::size_t n = pts.size();
  const Edges g{pts, n};
  // Left (lexicographically smaller) and right endpoint of each edge.
  std::vector<IPoint> left(n), right(n);
  for (std::size_t e = 0; e < n; ++e) {
    const IPoint a = g.from(e), b = g.to(e);
    left[e] = a < b ? a : b;
    right[e] = a < b ? b : a;
  }
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t i, std::uint32_t j) { return pts[i] < pts[j]; });

  // The comparator only ever compares the edge being inserted (`inserting`,
  // whose left endpoint is the current event point) against edges already in
  // the status, all of which span the event point.
  std::size_t inserting = 0;
  const auto above = [&](std::size_t s, std::size_t t) {
    // Is s (starting at the event point) above t at the sweep line?
    int o = detail::orient(left[t], right[t], left[s]);
    if (o == 0) o = detail::orient(left[t], right[t], right[s]);
    return o > 0 || (o == 0 && s > t);
  };
  const auto less = [&](std::size_t a, std::size_t b) {
    if (a == b) return false;
    if (a == inserting) return !above(a, b);
    if (b == inserting) return above(b, a);
    return a < b;  // not reached: insertion compares against the new edge only
  };
  using Status = std::set<std::size_t, decltype(less)>;
  Status status(less);
  std::vector<Status::iterator> where(n, status.end());

  const auto check = [&](std::size_t a, std::size_t b) {
    const Contact c = bad_contact(g, a, b);
    if (c == Contact::none) return false;
    *out_a = std::min(a, b);
    *out_b = std::max(a, b);
    *kind = c;
    return true;
  };

  for (const std::uint32_t v : order) {
    const std::size_t incident[2] = {(v + n - 1) % n, v};
    // Edges ending here leave first; their former neighbours meet.
    for (const std::size_t e : incident) {
      if (right[e] != pts[v] || where[e] == status.end()) continue;
      auto it = where[e];
      auto next = std::next(it);
      if (it != status.begin() && next != status.end() && check(*std::prev(it), *next)) return true;
      status.erase(it);
      where[e] = status.end();
    }
    for (const std::size_t e : incident) {
      if (left[e] != pts[v]) continue;
      inserting = e;
      auto it = status.insert(e).first;
      where[e] = it;
      inserting = n;  // no edge has this index
      if (it != status.begin() && check(*std::prev(it), e)) return true;
      auto next = std::next(it);
      if (next != status.end() && check(e, *next)) return true;
    }
  }
  return false;
}

const char* contact_verb(Contact c) {
  switch (c) {
    case Contact::cross:
      return "cross";
    case Contact::overlap:
      return "overlap";
    case Contact::touch:
    case Contact::none:
      break;
  }
  return "touch";
}

/// Exact point-in-ring test: +1 inside, 0 on the boundary, -1 outside.
/// Edges are bucketed into horizontal strips, so a point scans only the edges
/// whose y-range meets its strip.
class RingLocator {
 public:
  explicit RingLocator(const std::vector<IPoint>& ring) : ring_(ring) {
    const std::size_t n = ring.size();
    lo_ = hi_ = ring[0].y;
    for (const IPoint& p : ring) {
      lo_ = std::min(lo_, p.y);
      hi_ = std::max(hi_, p.y);
    }
    // About sqrt(n) strips, fewer when long edges would make the index big
    // (it holds at most 16 entries per edge).
    strips_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::sqrt(static_cast<double>(n))));
    while (strips_ > 1 && entries() > 16 * n) strips_ /= 2;
    buckets_.assign(strips_, {});
    for (std::size_t e = 0; e < n; ++e) {
      const IPoint a = ring[e], b = ring[(e + 1) % n];
      const std::size_t s0 = strip(std::min(a.y, b.y)), s1 = strip(std::max(a.y, b.y));
      for (std::size_t s = s0; s <= s1; ++s) buckets_[s].push_back(static_cast<std::uint32_t>(e));
    }
  }

  int locate(IPoint q) const {
    if (q.y < lo_ || q.y > hi_) return -1;
    const std::size_t n = ring_.size();
    bool inside = false;
    for (const std::uint32_t e : buckets_[strip(q.y)]) {
      const IPoint a = ring_[e], b = ring_[(e + 1) % n];
      if (detail::on_segment(a, b, q)) return 0;
      // Crossing of the ray from q towards +x, half-open in y.
      if ((a.y > q.y) != (b.y > q.y)) {
        const int o = detail::orient(a, b, q);
        if ((b.y > a.y) ? o > 0 : o < 0) inside = !inside;
      }
    }
    return inside ? 1 : -1;
  }

 private:
  std::size_t entries() const {
    std::size_t total = 0;
    for (std::size_t e = 0; e < ring_.size(); ++e) {
      const IPoint a = ring_[e], b = ring_[(e + 1) % ring_.size()];
      total += strip(std::max(a.y, b.y)) - strip(std::min(a.y, b.y)) + 1;
    }
    return total;
  }

  std::size_t strip(detail::i64 y) const {
    if (hi_ == lo_) return 0;
    const i128 num = static_cast<i128>(y - lo_) * static_cast<i128>(strips_);
    const auto s = static_cast<std::size_t>(num / static_cast<i128>(hi_ - lo_));
    return std::min(s, strips_ - 1);
  }

  const std::vector<IPoint>& ring_;
  detail::i64 lo_ = 0, hi_ = 0;
  std::size_t strips_ = 1;
  std::vector<std::vector<std::uint32_t>> buckets_;
};

Status validate_ring_points(std::span<const Vec2> ring, std::string_view what, std::vector<IPoint>* fixed) {
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 v = ring[i];
    if (!is_valid_coordinate(v.x) || !is_valid_coordinate(v.y)) {
      const double bad = is_valid_coordinate(v.x) ? v.y : v.x;
      return Status::invalid(
          join(what, "vertex " + std::to_string(i) + " coordinate is " + coordinate_problem(bad)));
    }
  }
  if (n < 3) {
    return Status::invalid(join(what, "polygon has " + std::to_string(n) + " vertices, needs at least 3"));
  }
  std::vector<IPoint>& p = *fixed;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = detail::to_fixed(ring[i]);

  // Consecutive repeats, the closing one included (a ring is not closed by
  // repeating its first vertex).
  for (std::size_t i = 1; i < n; ++i) {
    if (p[i] == p[i - 1]) {
      return Status::invalid(join(
          what, "repeated vertex " + std::to_string(i) + " (equal to vertex " + std::to_string(i - 1) + ")"));
    }
  }
  if (p[n - 1] == p[0]) {
    return Status::invalid(join(what, "repeated closing vertex (vertex " + std::to_string(n - 1) +
                                          " equals vertex 0; the ring closes by itself)"));
  }

  // Distinct vertices, and the first pair of coinciding ones.
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t a, std::uint32_t b) { return p[a] < p[b] || (p[a] == p[b] && a < b); });
  std::size_t distinct = 1;
  std::size_t dup_a = n, dup_b = n;
  for (std::size_t k = 1; k < n; ++k) {
    if (p[order[k]] != p[order[k - 1]]) {
      ++distinct;
    } else if (dup_a == n || std::min(order[k - 1], order[k]) < dup_a) {
      dup_a = std::min(order[k - 1], order[k]);
      dup_b = std::max(order[k - 1], order[k]);
    }
  }
  if (distinct < 3) {
    return Status::invalid(
        join(what, "polygon has " + std::to_string(distinct) + " distinct vertices, needs at least 3"));
  }

  // Zero area: all vertices on one line.
  // (p[1] != p[0]: consecutive vertices differ.)
  bool collinear = true;
  for (std::size_t i = 2; i < n && collinear; ++i) collinear = detail::orient(p[0], p[1], p[i]) == 0;
  if (collinear) return Status::invalid(join(what, "polygon has zero area (all vertices on one line)"));

  if (dup_a != n) {
    return Status::invalid(join(what, "self-intersecting polygon (vertices " + std::to_string(dup_a) +
                                          " and " + std::to_string(dup_b) + " coincide)"));
  }
  std::size_t ea = 0, eb = 0;
  Contact kind = Contact::none;
  if (find_bad_pair(p, &ea, &eb, &kind)) {
    return Status::invalid(join(what, "self-intersecting polygon (edges " + std::to_string(ea) + " and " +
                                          std::to_string(eb) + " " + contact_verb(kind) + ")"));
  }

  // Twice the signed area, about vertex 0. Partial sums may exceed int128, but
  // the total of a simple ring is below twice its bounding box (< 2^125), so
  // wrap-around arithmetic gives it exactly.
  __extension__ typedef unsigned __int128 u128;
  u128 twice_area = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const i128 c = detail::cross(p[i].x - p[0].x, p[i].y - p[0].y, p[i + 1].x - p[0].x, p[i + 1].y - p[0].y);
    twice_area += static_cast<u128>(c);
  }
  if (twice_area == 0) return Status::invalid(join(what, "polygon has zero area"));
  return Status::success();
}

Status check_point(Vec2 v, std::string_view what, std::string_view name) {
  if (is_valid_coordinate(v.x) && is_valid_coordinate(v.y)) return Status::success();
  const double bad = is_valid_coordinate(v.x) ? v.y : v.x;
  return Status::invalid(join(what, std::string(name) + " coordinate is " + coordinate_problem(bad)));
}

/// Appends `id` quoted and escaped, so a message stays one printable line.
void append_quoted(std::string* out, std::string_view id) {
  static const char hex[] = "0123456789abcdef";
  out->push_back('"');
  for (const char ch : id) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(ch);
    } else if (c < 0x20 || c == 0x7f) {
      out->append("\\u00");
      out->push_back(hex[c >> 4]);
      out->push_back(hex[c & 15]);
    } else {
      out->push_back(ch);
    }
  }
  out->push_back('"');
}

}  // namespace

Status validate_ring(std::span<const Vec2> ring, std::string_view what) {
  std::vector<IPoint> fixed;
  return validate_ring_points(ring, what, &fixed);
}

std::string describe_obstacle(std::size_t index, std::string_view id) {
  std::string s = "obstacle " + std::to_string(index);
  if (!id.empty()) {
    s += " (";
    append_quoted(&s, id);
    s += ")";
  }
  return s;
}

Status validate_obstacle(const ObstacleDef& obstacle, std::size_t index) {
  const std::string what = describe_obstacle(index, obstacle.id);
  if (obstacle.kind == ObstacleDef::Kind::circle) {
    if (Status s = check_point(obstacle.center, what, "circle center"); !s) return s;
    const double r = obstacle.radius;
    if (!std::isfinite(r)) return Status::invalid(join(what, "circle radius is not a finite number"));
    if (r < 0.0) return Status::invalid(join(what, "circle radius is negative"));
    if (r > kMaxCoordinate) return Status::invalid(join(what, "circle radius is out of range (> 1e9)"));
    return Status::success();
  }
  std::vector<IPoint> outer;
  if (Status s = validate_ring_points(obstacle.polygon, what, &outer); !s) return s;
  if (obstacle.holes.empty()) return Status::success();
  const RingLocator locator(outer);
  std::vector<IPoint> hole;
  for (std::size_t h = 0; h < obstacle.holes.size(); ++h) {
    const std::string hole_what = what + ": hole " + std::to_string(h);
    if (Status s = validate_ring_points(obstacle.holes[h], hole_what, &hole); !s) return s;
    for (std::size_t i = 0; i < hole.size(); ++i) {
      if (locator.locate(hole[i]) < 0) {
        return Status::invalid(join(hole_what, "vertex " + std::to_string(i) + " lies outside the polygon"));
      }
    }
  }
  return Status::success();
}

Status validate_waypoints(std::span<const Vec2> waypoints) {
  for (std::size_t i = 0; i < waypoints.size(); ++i) {
    if (Status s = check_point(waypoints[i], "waypoint " + std::to_string(i), "its"); !s) return s;
  }
  std::vector<std::size_t> order(waypoints.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto less = [&](std::size_t a, std::size_t b) {
    const Vec2 p = waypoints[a], q = waypoints[b];
    return p.x < q.x || (p.x == q.x && (p.y < q.y || (p.y == q.y && a < b)));
  };
  std::sort(order.begin(), order.end(), less);
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (waypoints[order[k - 1]] == waypoints[order[k]]) {
      return Status::invalid("waypoints " + std::to_string(order[k - 1]) + " and " +
                             std::to_string(order[k]) + " are the same point");
    }
  }
  return Status::success();
}

Status validate_scene(const Scene& scene) {
  if (scene.boundary) {
    if (Status s = validate_ring(*scene.boundary, "boundary"); !s) return s;
  }
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    if (Status s = validate_obstacle(scene.obstacles[i], i); !s) return s;
  }
  for (std::size_t i = 0; i < scene.queries.size(); ++i) {
    const QueryDef& q = scene.queries[i];
    std::string what = "query " + std::to_string(i);
    if (!q.id.empty()) {
      what += " (";
      append_quoted(&what, q.id);
      what += ")";
    }
    if (Status s = check_point(q.start, what, "start"); !s) return s;
    if (Status s = check_point(q.goal, what, "goal"); !s) return s;
  }
  return validate_waypoints(scene.waypoints);
}

}  // namespace navcore
