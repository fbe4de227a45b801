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

// Adapts ConeChooser to the triangular expansion's visitor interface.
class ExpansionVisitor final : public VisibilityMesh::WindowVisitor {
 public:
  explicit ExpansionVisitor(ConeChooser& choices) : choices_(choices) {}
  void seen(std::uint32_t v) override { choices_.offer(v); }
  bool wanted(IPoint right, IPoint left, double lower) override {
    return choices_.wanted(right, left, lower);
  }

 private:
  ConeChooser& choices_;
};

}  // namespace

void offer_node_competitors(const FreeSpace& fs, std::span<const std::uint32_t> node_location,
                            BuildMethod method, std::uint32_t apex, ConeChooser& chooser,
                            VisibilityMesh::Scratch& mesh_scratch, SweepScratch& sweep_scratch,
                            std::vector<std::uint32_t>& seen) {
  if (method == BuildMethod::naive) {
    for (std::uint32_t v : node_location) {
      if (cone_visible_naive(fs, apex, v)) chooser.offer(v);
    }
    return;
  }
  const VisibilityMesh* mesh = method == BuildMethod::expansion ? fs.mesh() : nullptr;
  ExpansionVisitor visitor(chooser);
  if (mesh != nullptr) {
    mesh->visible_nodes_best_first_from_vertex(fs, apex, mesh_scratch, visitor);
  } else {
    // The sweep reports every node with a clear open segment; offer()
    // applies the hull conditions.
    sweep_visible_nodes(fs, fs.locations()[apex].p, sweep_scratch, seen);
    for (std::uint32_t v : seen) chooser.offer(v);
  }
}

void build_cone_choices(const FreeSpace& fs, std::span<const std::uint32_t> node_location,
                        std::span<const std::int32_t> location_node, int cones, GraphKind kind,
                        BuildMethod method, unsigned threads, std::vector<std::uint32_t>* out) {
  const std::size_t n = node_location.size(), m = static_cast<std::size_t>(cones);
  out->assign(n * m, kNoConeNeighbor);
  if (n < 2) return;
  const ConeFrame frame(cones);
  threads = worker_count(threads, n);
  auto work = [&](unsigned t) {
    ConeChooser choices(fs, location_node, frame, kind);
    VisibilityMesh::Scratch mesh_scratch;
    SweepScratch sweep_scratch;
    std::vector<std::uint32_t> seen;
    for (std::size_t u = t; u < n; u += threads) {
      choices.reset(node_location[u]);
      offer_node_competitors(fs, node_location, method, node_location[u], choices, mesh_scratch,
                             sweep_scratch, seen);
      choices.store(out->data() + u * m);
    }
  };
  run_on_threads(threads, work);
}

}  // namespace navcore::detail
