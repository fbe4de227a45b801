// cone_roadmap.cpp: constrained Θ / Yao cone choices (see cone_roadmap.h).
#include "cone_roadmap.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "expansion.h"
#include "navcore/cone_spanner.h"
#include "parallel.h"
#include "visibility.h"

namespace navcore::detail {

bool outside_hull(const Location& L, IPoint d) {
  if (L.hull != HullKind::convex) return false;
  return !strictly_inside_wedge(d, L.hull_start, L.hull_end);
}

bool cone_visible_naive(const FreeSpace& fs, std::uint32_t u, std::uint32_t v) {
  const auto locs = fs.locations();
  if (u == v) return false;
  const IPoint d = sub(locs[v].p, locs[u].p);
  if (!outside_hull(locs[u], d) || !outside_hull(locs[v], IPoint{-d.x, -d.y})) return false;
  return fs.segment_interior_clear_naive(locs[u].p, locs[v].p);
}

bool cone_prefers(const ConeFrame& frame, GraphKind kind, int cone, IPoint apex, IPoint a, IPoint b) {
  if (kind == GraphKind::theta) return compare_by(frame.bisector(cone), frame.bisector_cw(cone), a, b) < 0;
  const IPoint da = sub(a, apex), db = sub(b, apex);
  const i128 d2a = static_cast<i128>(da.x) * da.x + static_cast<i128>(da.y) * da.y;
  const i128 d2b = static_cast<i128>(db.x) * db.x + static_cast<i128>(db.y) * db.y;
  if (d2a != d2b) return d2a < d2b;
  return compare_by(frame.boundary_normal(cone), frame.boundary(cone), a, b) < 0;
}

namespace {

// The choices of one apex node, filled from the locations it sees.
class ApexChoices {
 public:
  ApexChoices(const FreeSpace& fs, std::span<const std::int32_t> location_node, const ConeFrame& frame,
              GraphKind kind)
      : fs_(fs), location_node_(location_node), frame_(frame), kind_(kind) {
    const int m = frame.cones();
    best_.assign(static_cast<std::size_t>(m), kNoConeNeighbor);
    key_.assign(static_cast<std::size_t>(m), 0.0);
    const double half_cone = std::numbers::pi / m;
    // Θ keys are projections onto the bisector, at least |d|·cos(π/M) in the cone.
    key_per_distance_ = kind == GraphKind::theta ? std::cos(half_cone) : 1.0;
  }

  void reset(std::uint32_t apex_location) {
    apex_ = apex_location;
    q_ = fs_.locations()[apex_location].p;
    std::fill(best_.begin(), best_.end(), kNoConeNeighbor);
  }

  /// Offers location v as a competitor (ignored unless it is a node that is
  /// cone-visible by the hull conditions; the caller guarantees the segment).
  void offer(std::uint32_t v) {
    if (v == apex_ || location_node_[v] < 0) return;
    const auto locs = fs_.locations();
    const IPoint d = sub(locs[v].p, q_);
    if (!outside_hull(locs[apex_], d) || !outside_hull(locs[v], IPoint{-d.x, -d.y})) return;
    const int i = frame_.cone_of(d.x, d.y);
    auto& slot = best_[static_cast<std::size_t>(i)];
    if (slot != kNoConeNeighbor && !cone_prefers(frame_, kind_, i, q_, locs[v].p, locs[slot].p)) return;
    slot = v;
    key_[static_cast<std::size_t>(i)] = key_of(i, d);
  }

  /// May anything at distance >= lower in the directions strictly between
  /// right and left (counter-clockwise, under 180°) still beat a choice?
  bool wanted(IPoint right, IPoint left, double lower) const {
    const int m = frame_.cones();
    // Anything beyond has a key of at least this; the margin covers the
    // rounding of the stored keys, so a skipped window never held a winner
    // (nor a tie: the comparison is strict).
    const double threshold = lower * key_per_distance_ * (1.0 - 1e-9);
    const int first = float_cone(right), last = float_cone(left);
    // The cones the window spans, widened by one on each side for rounding.
    const int span = std::min(m, ((last - first) % m + m) % m + 3);
    for (int k = 0; k < span; ++k) {
      const int i = ((first - 1 + k) % m + m) % m;
      const std::size_t s = static_cast<std::size_t>(i);
      if (best_[s] == kNoConeNeighbor || !(key_[s] < threshold)) return true;
    }
    return false;
  }

  /// Writes the choices as node indices.
  void store(std::uint32_t* row) const {
    for (std::size_t i = 0; i < best_.size(); ++i)
      row[i] = best_[i] == kNoConeNeighbor ? kNoConeNeighbor
                                           : static_cast<std::uint32_t>(location_node_[best_[i]]);
  }

 private:
  double key_of(int i, IPoint d) const {
    const double dx = static_cast<double>(d.x), dy = static_cast<double>(d.y);
    if (kind_ == GraphKind::theta) {
      const ConeDirection& b = frame_.bisector(i);
      return dx * b.c + dy * b.s;
    }
    return std::hypot(dx, dy);
  }
  int float_cone(IPoint d) const {
    double a = std::atan2(static_cast<double>(d.y), static_cast<double>(d.x));
    if (a < 0) a += 2.0 * std::numbers::pi;
    const int m = frame_.cones();
    return std::clamp(static_cast<int>(a / (2.0 * std::numbers::pi) * m), 0, m - 1);
  }

  const FreeSpace& fs_;
  std::span<const std::int32_t> location_node_;
  const ConeFrame& frame_;
  GraphKind kind_;
  double key_per_distance_ = 1.0;
  std::uint32_t apex_ = 0;
  IPoint q_;
  std::vector<std::uint32_t> best_;  // location index per cone
  std::vector<double> key_;          // the choice's projection (Θ) or distance (Yao), fixed-point units
};

// Adapts ApexChoices to the triangular expansion's visitor interface.
class ExpansionVisitor final : public VisibilityMesh::WindowVisitor {
 public:
  explicit ExpansionVisitor(ApexChoices& choices) : choices_(choices) {}
  void seen(std::uint32_t v) override { choices_.offer(v); }
  bool wanted(IPoint right, IPoint left, double lower) override {
    return choices_.wanted(right, left, lower);
  }

 private:
  ApexChoices& choices_;
};

}  // namespace

void build_cone_choices(const FreeSpace& fs, std::span<const std::uint32_t> node_location,
                        std::span<const std::int32_t> location_node, int cones, GraphKind kind,
                        BuildMethod method, unsigned threads, std::vector<std::uint32_t>* out) {
  const std::size_t n = node_location.size(), m = static_cast<std::size_t>(cones);
  out->assign(n * m, kNoConeNeighbor);
  if (n < 2) return;
  const ConeFrame frame(cones);
  const VisibilityMesh* mesh = method == BuildMethod::expansion ? fs.mesh() : nullptr;
  threads = worker_count(threads, n);
  auto work = [&](unsigned t) {
    ApexChoices choices(fs, location_node, frame, kind);
    VisibilityMesh::Scratch mesh_scratch;
    SweepScratch sweep_scratch;
    std::vector<std::uint32_t> seen;
    const auto locs = fs.locations();
    for (std::size_t u = t; u < n; u += threads) {
      const std::uint32_t apex = node_location[u];
      choices.reset(apex);
      ExpansionVisitor visitor(choices);
      if (method == BuildMethod::naive) {
        for (std::uint32_t v : node_location) {
          if (cone_visible_naive(fs, apex, v)) choices.offer(v);
        }
      } else if (mesh == nullptr ||
                 !mesh->visible_nodes_best_first(fs, locs[apex].p, mesh_scratch, visitor)) {
        // The sweep reports every node with a clear open segment; offer()
        // applies the hull conditions.
        sweep_visible_nodes(fs, locs[apex].p, sweep_scratch, seen);
        for (std::uint32_t v : seen) choices.offer(v);
      }
      choices.store(out->data() + u * m);
    }
  };
  run_on_threads(threads, work);
}

}  // namespace navcore::detail
