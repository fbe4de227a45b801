// clearance_roadmap.cpp: the maximum-clearance roadmap (GraphKind::clearance),
// a polygonal approximation of the medial axis of the free space.
//
// The free space's boundary (already inflated by the agent radius) is sampled
// densely: every location, plus points every `h` along every edge. Each
// sample carries its *feature*: the location, or the edge it lies inside.
// The Voronoi diagram of the samples is built from their Delaunay
// triangulation (edge h of the triangulation is dual to the Voronoi edge
// between the circumcentres of its two triangles). As h -> 0, the Voronoi
// edges between samples of two different features converge to the medial
// axis, the locus of points with two nearest boundary points (Brandt & Algazi,
// "Continuous skeleton computation by Voronoi diagram", 1992). The Voronoi
// edges between neighbours along the boundary (two samples of one edge, a
// location and an edge ending there, the two ends of one edge) are the
// "spokes" running from the boundary to the axis, and are dropped. Between
// two edges meeting at a corner the edge is kept: that is the corner's
// bisector, part of the axis (at a reflex corner the location's own cell
// keeps the two edges' samples apart, so no such edge appears there).
//
// A Voronoi edge is kept when both ends are strictly free points, the segment
// is an exactly valid path piece (FreeSpace::segment_valid) and its distance
// to the boundary is positive, i.e. its clearance exceeds the agent radius.
// Without an outer boundary a frame of samples around the obstacles closes the
// diagram, so that the axis also runs around the outside of the obstacles.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "navcore/delaunay.h"
#include "point_roadmap.h"

namespace navcore::detail {
namespace {

// Bounds the work on huge boundaries: the spacing grows to keep under this
// many samples.
constexpr double kMaxSamples = 2e6;
// Sides of the frame placed around an unbounded scene, and samples per side.
constexpr int kFrameSamplesPerSide = 32;
// A dead-end branch shorter than this many times the clearance at the
// junction it hangs from is a hair and is pruned (see below); passes of it.
constexpr double kHairRatio = 1.5;
constexpr int kHairPasses = 2;

struct Sample {
  Vec2 p;
  std::uint32_t feature;
};

}  // namespace

Status build_clearance_roadmap(std::shared_ptr<const FreeSpace> space,
                               std::shared_ptr<const FreeSpace> axis_space, const RoadmapOptions& options,
                               std::uint64_t world_version, double spacing,
                               std::unique_ptr<Roadmap::Impl>* out) {
  if (!std::isfinite(spacing) || spacing < 0) {
    return Status::invalid("clearance_spacing must be a finite number >= 0");
  }
  const auto t0 = std::chrono::steady_clock::now();
  auto impl = std::make_unique<Roadmap::Impl>();
  impl->options = options;
  impl->world_version = world_version;
  impl->space = space;
  auto index = std::make_shared<PointNodeIndex>();
  // The nearest few visible axis vertices are enough: the axis is connected
  // wherever the free space is, and nearer joins keep the joining pieces short.
  index->max_links = 4;
  index->max_tests = 256;
  index->direct_first = false;
  const FreeSpace& fs = *space;         // where the roadmap must be valid
  const FreeSpace& base = *axis_space;  // whose boundary is sampled
  const auto locs = base.locations();
  const auto edges = base.edges();
  const auto nl = static_cast<std::uint32_t>(locs.size());
  const auto ne = static_cast<std::uint32_t>(edges.size());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> kept;
  double min_clearance = std::numeric_limits<double>::infinity();
  std::size_t sample_count = 0;

  if (ne > 0) {
    std::vector<Vec2> world(nl);
    Vec2 lo = to_world(locs[0].p), hi = lo;
    for (std::uint32_t i = 0; i < nl; ++i) {
      world[i] = to_world(locs[i].p);
      lo = {std::min(lo.x, world[i].x), std::min(lo.y, world[i].y)};
      hi = {std::max(hi.x, world[i].x), std::max(hi.y, world[i].y)};
    }
    std::vector<double> lengths(ne);
    double total = 0;
    for (std::uint32_t e = 0; e < ne; ++e) {
      lengths[e] = distance(world[edges[e].a], world[edges[e].b]);
      total += lengths[e];
    }
    const double extent = std::max(hi.x - lo.x, hi.y - lo.y);
    // The spacing h: given, or automatic, then refined per edge near narrow
    // places. Automatic: half the median edge (grid maps: half a cell), at
    // most 1/256 of the extent (long polygon edges still get dense samples).
    // Powers of two: on grid maps (integer edge lengths) samples on facing
    // walls then line up, and corridor midlines come out exactly straight
    // (merged below).
    auto power_of_two_below = [](double x) { return std::exp2(std::floor(std::log2(x))); };
    const bool automatic = spacing == 0;
    const double finest = std::max({extent / 8192.0, total / kMaxSamples, 1e-9});
    double h = spacing;
    if (automatic) {
      std::vector<double> sorted = lengths;
      std::nth_element(sorted.begin(), sorted.begin() + ne / 2, sorted.end());
      h = power_of_two_below(std::clamp(0.5 * sorted[ne / 2], extent / 8192.0, extent / 256.0));
    }
    h = std::max(h, finest);

    // Distances to the sampled boundary (for the spacing) and to the
    // roadmap's own (for the clearance; the same one when the radius is 0).
    auto walls_of = [&](const FreeSpace& f) {
      std::vector<std::pair<Vec2, Vec2>> walls;
      walls.reserve(f.edges().size());
      for (std::uint32_t e = 0; e < f.edges().size(); ++e)
        walls.emplace_back(to_world(f.edge_from(e)), to_world(f.edge_to(e)));
      auto distances = std::make_shared<SegmentDistance>();
      distances->build(std::move(walls), 2 * h);
      return distances;
    };
    const std::shared_ptr<SegmentDistance> base_walls = walls_of(base);
    index->walls = &base == &fs ? base_walls : walls_of(fs);
    const SegmentDistance& wall_distance = *index->walls;

    // Near a narrow place (a one-cell door between long walls) an edge gets
    // half its distance to the nearest boundary edge it does not touch, so
    // both sides of the gap are sampled finer than its width.
    std::vector<double> edge_spacing(ne, h);
    if (automatic) {
      for (std::uint32_t e = 0; e < ne; ++e) {
        const double gap = base_walls->segment_distance(world[edges[e].a], world[edges[e].b], 2 * h, true);
        if (gap < 2 * h) edge_spacing[e] = std::max(finest, power_of_two_below(0.5 * gap));
      }
    }

    std::vector<Sample> samples;
    samples.reserve(nl + static_cast<std::size_t>(total / h) + ne + 4 * kFrameSamplesPerSide);
    for (std::uint32_t i = 0; i < nl; ++i) samples.push_back({world[i], i});
    for (std::uint32_t e = 0; e < ne; ++e) {
      const Vec2 a = world[edges[e].a], b = world[edges[e].b];
      const auto pieces = static_cast<std::uint32_t>(std::ceil(lengths[e] / edge_spacing[e]));
      for (std::uint32_t k = 1; k < pieces; ++k) {
        samples.push_back({a + (static_cast<double>(k) / pieces) * (b - a), nl + e});
      }
    }
    if (!base.bounded()) {
      const double margin = std::max(0.5 * extent, 8 * h);
      const Vec2 corner[4] = {{lo.x - margin, lo.y - margin},
                              {hi.x + margin, lo.y - margin},
                              {hi.x + margin, hi.y + margin},
                              {lo.x - margin, hi.y + margin}};
      for (std::uint32_t s = 0; s < 4; ++s) {
        for (int k = 0; k < kFrameSamplesPerSide; ++k) {
          const double t = static_cast<double>(k) / kFrameSamplesPerSide;
          samples.push_back({corner[s] + t * (corner[(s + 1) % 4] - corner[s]), nl + ne + s});
        }
      }
    }
    // Equal points (rounding along nearly touching edges) would be an error
    // for the triangulation: keep the first, locations before edge samples.
    std::stable_sort(samples.begin(), samples.end(), [](const Sample& x, const Sample& y) {
      return x.p.x < y.p.x || (x.p.x == y.p.x && x.p.y < y.p.y);
    });
    samples.erase(std::unique(samples.begin(), samples.end(),
                              [](const Sample& x, const Sample& y) { return x.p == y.p; }),
                  samples.end());
    sample_count = samples.size();
    std::vector<Vec2> points(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) points[i] = samples[i].p;
    Triangulation tri;
    if (Status s = delaunay_triangulation(points, &tri); !s) {
      return Status::invalid("clearance roadmap: cannot triangulate the boundary samples: " + s.message);
    }

    // Neighbours along the boundary: their Voronoi edge is a spoke.
    auto edge_has_end = [&](std::uint32_t f, std::uint32_t v) {
      return f >= nl && f < nl + ne && (edges[f - nl].a == v || edges[f - nl].b == v);
    };
    auto separates = [&](std::uint32_t fa, std::uint32_t fb) {
      if (fa == fb) return false;
      if (fa < nl && edge_has_end(fb, fa)) return false;
      if (fb < nl && edge_has_end(fa, fb)) return false;
      if (fa < nl && fb < nl) {
        for (std::uint32_t e : base.incident_edges(fa)) {
          if (edges[e].a == fb || edges[e].b == fb) return false;
        }
      }
      return true;
    };

    // Circumcentres (rounded once, in long double), snapped to the fixed grid.
    const std::uint32_t T = tri.triangle_count();
    std::vector<IPoint> centre(T);
    std::vector<std::uint8_t> centre_ok(T, 0);
    std::vector<double> radius(T, 0.0);  // circumradius: the distance to the nearest samples
    const double reach = std::max(extent, 1.0);
    for (std::uint32_t t = 0; t < T; ++t) {
      const Vec2 a = tri.points[tri.triangles[3 * t]], b = tri.points[tri.triangles[3 * t + 1]],
                 c = tri.points[tri.triangles[3 * t + 2]];
      const long double bx = static_cast<long double>(b.x) - a.x, by = static_cast<long double>(b.y) - a.y;
      const long double cx = static_cast<long double>(c.x) - a.x, cy = static_cast<long double>(c.y) - a.y;
      const long double d = 2 * (bx * cy - by * cx);
      if (d == 0) continue;
      const long double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
      const auto ux = static_cast<double>(a.x + (cy * b2 - by * c2) / d);
      const auto uy = static_cast<double>(a.y + (bx * c2 - cx * b2) / d);
      // Far-away centres (flat triangles along the hull) lie outside the
      // region anyway; skipping them keeps the snapping in range.
      if (!std::isfinite(ux) || !std::isfinite(uy) || ux < lo.x - 2 * reach || ux > hi.x + 2 * reach ||
          uy < lo.y - 2 * reach || uy > hi.y + 2 * reach || std::abs(ux) > kMaxCoordinate ||
          std::abs(uy) > kMaxCoordinate)
        continue;
      centre[t] = to_fixed(Vec2{ux, uy});
      centre_ok[t] = 1;
      radius[t] = distance({ux, uy}, a);
    }
    // Candidate axis edges, with the circumradius at each end.
    struct Candidate {
      IPoint p, q;
      double rp, rq;
    };
    std::vector<Candidate> candidates;
    for (std::uint32_t hh = 0; hh < 3 * T; ++hh) {
      const std::uint32_t g = tri.twins[hh];
      if (g == kNoIndex || g < hh) continue;
      const std::uint32_t t1 = hh / 3, t2 = g / 3;
      if (!centre_ok[t1] || !centre_ok[t2] || centre[t1] == centre[t2]) continue;
      const std::uint32_t a = tri.triangles[hh], b = tri.triangles[next_half_edge(hh)];
      if (!separates(samples[a].feature, samples[b].feature)) continue;
      const bool first = centre[t1] < centre[t2];
      candidates.push_back({first ? centre[t1] : centre[t2], first ? centre[t2] : centre[t1],
                            first ? radius[t1] : radius[t2], first ? radius[t2] : radius[t1]});
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const Candidate& x, const Candidate& y) { return x.p < y.p || (x.p == y.p && x.q < y.q); });
    candidates.erase(
        std::unique(candidates.begin(), candidates.end(),
                    [](const Candidate& x, const Candidate& y) { return x.p == y.p && x.q == y.q; }),
        candidates.end());

    // Vertices: the distinct centres of the candidate edges, free or not.
    std::vector<IPoint> vertex;
    vertex.reserve(2 * candidates.size());
    for (const Candidate& c : candidates) {
      vertex.push_back(c.p);
      vertex.push_back(c.q);
    }
    std::sort(vertex.begin(), vertex.end());
    vertex.erase(std::unique(vertex.begin(), vertex.end()), vertex.end());
    auto vertex_of = [&](IPoint p) {
      return static_cast<std::uint32_t>(std::lower_bound(vertex.begin(), vertex.end(), p) - vertex.begin());
    };
    std::vector<double> vertex_radius(vertex.size(), 0.0);
    for (const Candidate& c : candidates) {
      vertex_radius[vertex_of(c.p)] = std::max(vertex_radius[vertex_of(c.p)], c.rp);
      vertex_radius[vertex_of(c.q)] = std::max(vertex_radius[vertex_of(c.q)], c.rq);
    }
    std::vector<std::int8_t> vertex_free(vertex.size(), -1);
    auto is_free = [&](std::uint32_t v) {
      if (vertex_free[v] < 0)
        vertex_free[v] = fs.classify(vertex[v]).kind == PointContext::Kind::free ? 1 : 0;
      return vertex_free[v] == 1;
    };

    std::vector<std::vector<std::uint32_t>> adjacent(vertex.size());
    for (const Candidate& c : candidates) {
      const std::uint32_t u = vertex_of(c.p), v = vertex_of(c.q);
      if (!is_free(u) || !is_free(v) || !fs.segment_valid(c.p, c.q)) continue;
      // Only the sign of the clearance matters here: stop the search at h.
      if (!(wall_distance.segment_distance(to_world(c.p), to_world(c.q), h) > 0)) continue;
      adjacent[u].push_back(v);
      adjacent[v].push_back(u);
    }
    auto unlink = [&](std::uint32_t a, std::uint32_t b) {
      adjacent[a].erase(std::find(adjacent[a].begin(), adjacent[a].end(), b));
      adjacent[b].erase(std::find(adjacent[b].begin(), adjacent[b].end(), a));
    };

    // Prune the hairs: a dead-end branch (a chain from a leaf to a junction of
    // degree >= 3) shorter than kHairRatio times the clearance at its junction
    // ends in a corner near the junction's disk: every step of a staircase
    // wall and every room corner has one, and no path needs it (a point there
    // sees the junction's neighbourhood). Long dead ends (corridors) stay, and
    // so does everything else: only dead ends go, so every cycle and the
    // connectivity of the rest are kept. (A branch-length form of the
    // pruning of Voronoi skeletons, e.g. Attali & Montanvert 1996.)
    // Each pass judges every dead end against the degrees at its start, then
    // removes the hairs together (removing one first would turn its sibling
    // into a long chain). A junction whose branches are all hairs (a square
    // room's axis) keeps the longest, so no part of the axis vanishes.
    struct Hair {
      std::uint32_t junction;
      double length;
      std::size_t first, last;  // the chain's vertices in `chains`, leaf first
    };
    std::vector<std::uint32_t> chains;
    std::vector<Hair> hairs;
    for (int pass = 0; pass < kHairPasses; ++pass) {
      chains.clear();
      hairs.clear();
      for (std::uint32_t leaf = 0; leaf < vertex.size(); ++leaf) {
        if (adjacent[leaf].size() != 1) continue;
        const std::size_t first = chains.size();
        chains.push_back(leaf);
        double length = 0;
        std::uint32_t prev = leaf, cur = adjacent[leaf][0];
        for (;;) {
          length += world_distance(vertex[prev], vertex[cur]);
          chains.push_back(cur);
          if (adjacent[cur].size() != 2) break;
          const std::uint32_t next = adjacent[cur][0] == prev ? adjacent[cur][1] : adjacent[cur][0];
          prev = cur;
          cur = next;
        }
        if (adjacent[cur].size() >= 3 && length < kHairRatio * vertex_radius[cur]) {
          hairs.push_back({cur, length, first, chains.size()});
        } else {
          chains.resize(first);
        }
      }
      std::sort(hairs.begin(), hairs.end(), [](const Hair& x, const Hair& y) {
        return x.junction < y.junction || (x.junction == y.junction && x.length < y.length);
      });
      for (std::size_t i = 0; i < hairs.size();) {
        std::size_t j = i;
        while (j < hairs.size() && hairs[j].junction == hairs[i].junction) ++j;
        const bool all = j - i == adjacent[hairs[i].junction].size();
        for (std::size_t k = i; k < j - (all ? 1 : 0); ++k) {
          for (std::size_t c = hairs[k].first; c + 1 < hairs[k].last; ++c) unlink(chains[c], chains[c + 1]);
        }
        i = j;
      }
    }

    // Merge straight runs: a vertex of degree 2 strictly between its two
    // neighbours on one line is dropped, the two edges becoming one (the same
    // point set, so just as valid and as clear). Corridor midlines on grid
    // maps are long straight runs of short Voronoi edges.
    auto replace = [&](std::uint32_t at, std::uint32_t from, std::uint32_t to) {
      *std::find(adjacent[at].begin(), adjacent[at].end(), from) = to;
    };
    for (std::uint32_t w = 0; w < vertex.size(); ++w) {
      if (adjacent[w].size() != 2) continue;
      const std::uint32_t a = adjacent[w][0], b = adjacent[w][1];
      if (orient(vertex[a], vertex[w], vertex[b]) != 0 || !strictly_between(vertex[a], vertex[b], vertex[w]))
        continue;
      if (std::find(adjacent[a].begin(), adjacent[a].end(), b) != adjacent[a].end()) continue;
      replace(a, w, b);
      replace(b, w, a);
      adjacent[w].clear();
    }

    std::vector<std::uint32_t> node_of(vertex.size(), kNoIndex);
    for (std::uint32_t u = 0; u < vertex.size(); ++u) {
      for (const std::uint32_t v : adjacent[u]) {
        if (v < u) continue;
        // The statistic: exact below the smallest clearance found so far.
        min_clearance = std::min(min_clearance, wall_distance.segment_distance(
                                                    to_world(vertex[u]), to_world(vertex[v]), min_clearance));
        for (const std::uint32_t w : {u, v}) {
          if (node_of[w] != kNoIndex) continue;
          node_of[w] = static_cast<std::uint32_t>(impl->node_point.size());
          impl->node_point.push_back(vertex[w]);
          impl->node_world.push_back(to_world(vertex[w]));
        }
        kept.emplace_back(node_of[u], node_of[v]);
      }
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
  finish_point_roadmap(*impl, std::move(kept), std::move(index));
  impl->stats.boundary_samples = sample_count;
  impl->stats.min_clearance = impl->stats.edges > 0 ? min_clearance : 0.0;
  impl->stats.graph_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  *out = std::move(impl);
  return Status::success();
}

}  // namespace navcore::detail
