// landmarks.cpp: choosing landmarks and computing their distance tables
// (landmarks.h says why the bounds they give are admissible and consistent).
#include "landmarks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <thread>

#include "array_pool.h"
#include "parallel.h"
#include "search.h"

namespace navcore::detail {

LandmarkTable::~LandmarkTable() { give_to_pool(std::move(distance)); }

void roadmap_distances(const Roadmap::Impl& rm, std::uint32_t source, std::vector<double>& dist) {
  const std::size_t n = rm.node_point.size();
  dist.assign(n, std::numeric_limits<double>::infinity());
  std::vector<std::uint8_t> closed(n, 0);
  using Item = std::pair<double, std::uint32_t>;
  std::vector<Item> heap;
  heap.reserve(n);
  auto reach = [&](std::uint32_t w, double d) {
    if (closed[w] || d >= dist[w]) return;
    dist[w] = d;
    heap.push_back({d, w});
    std::push_heap(heap.begin(), heap.end(), std::greater<Item>());
  };
  // The source is a path's start, not a bend: it is joined like a query
  // start, to every node it sees (roadmap edges are tangent at both ends,
  // and a path may leave its start in a direction no edge takes).
  dist[source] = 0.0;
  closed[source] = 1;
  {
    SearchWorkspace::Impl scratch;
    std::vector<JoinEdge> joins;
    const IPoint p = rm.node_point[source];
    join_point(rm, scratch, p, rm.space->classify(p), joins);
    for (const JoinEdge& j : joins) {
      if (j.to != source) reach(j.to, j.length);
    }
  }
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), std::greater<Item>());
    const auto [d, u] = heap.back();
    heap.pop_back();
    if (closed[u] || d > dist[u]) continue;
    closed[u] = 1;
    // Every edge, no taut pruning: that keeps only what can be on a path to
    // a free goal, and these are distances to the nodes themselves.
    for (std::uint32_t k = rm.offsets[u]; k < rm.offsets[u + 1]; ++k) reach(rm.targets[k], d + rm.lengths[k]);
  }
}

namespace {
constexpr std::uint32_t kNoPart = 0xffffffffu;
}  // namespace

double attach_landmarks(Roadmap::Impl& rm, unsigned count, unsigned threads) {
  rm.landmarks.reset();
  const std::size_t n = rm.node_point.size();
  count = std::min(count, kMaxLandmarks);
  if (count == 0 || n == 0 || rm.point_nodes) return 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  // The roadmap's largest connected part: landmarks elsewhere (an island
  // at the map's edge) would bound nothing for most queries.
  std::vector<std::uint32_t> part(n, kNoPart);
  std::uint32_t largest = 0, largest_size = 0, parts = 0;
  {
    std::vector<std::uint32_t> stack;
    for (std::uint32_t root = 0; root < n; ++root) {
      if (part[root] != kNoPart) continue;
      std::uint32_t size = 0;
      part[root] = parts;
      stack.assign(1, root);
      while (!stack.empty()) {
        const std::uint32_t u = stack.back();
        stack.pop_back();
        ++size;
        for (std::uint32_t e = rm.offsets[u]; e < rm.offsets[u + 1]; ++e) {
          const std::uint32_t w = rm.targets[e];
          if (part[w] == kNoPart) {
            part[w] = parts;
            stack.push_back(w);
          }
        }
      }
      if (size > largest_size) {
        largest_size = size;
        largest = parts;
      }
      ++parts;
    }
  }
  // The extreme node of that part in each of `count` directions around its centre.
  double cx = 0.0, cy = 0.0;
  for (std::uint32_t v = 0; v < n; ++v) {
    if (part[v] != largest) continue;
    cx += rm.node_world[v].x;
    cy += rm.node_world[v].y;
  }
  cx /= static_cast<double>(largest_size);
  cy /= static_cast<double>(largest_size);
  auto table = std::make_shared<LandmarkTable>();
  for (unsigned k = 0; k < count; ++k) {
    const double a = 2.0 * std::numbers::pi * k / count;
    const double dx = std::cos(a), dy = std::sin(a);
    std::uint32_t best = 0;
    double best_dot = -std::numeric_limits<double>::infinity();
    for (std::uint32_t v = 0; v < n; ++v) {
      if (part[v] != largest) continue;
      const double dot = (rm.node_world[v].x - cx) * dx + (rm.node_world[v].y - cy) * dy;
      if (dot > best_dot) {
        best_dot = dot;
        best = v;
      }
    }
    if (std::find(table->nodes.begin(), table->nodes.end(), best) == table->nodes.end())
      table->nodes.push_back(best);
  }
  const auto m = static_cast<unsigned>(table->nodes.size());
  std::vector<std::vector<double>> columns(m);
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = std::min(threads, m);
  run_on_threads(threads, [&](unsigned t) {
    for (unsigned k = t; k < m; k += threads) roadmap_distances(rm, table->nodes[k], columns[k]);
  });
  table->count = m;
  table->distance.resize(n * m);
  for (std::size_t v = 0; v < n; ++v) {
    for (unsigned k = 0; k < m; ++k) table->distance[v * m + k] = columns[k][v];
  }
  rm.stats.memory_bytes += table->memory_bytes();
  rm.landmarks = std::move(table);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double repair_landmarks(const Roadmap::Impl& old, Roadmap::Impl& rm) {
  rm.landmarks.reset();
  if (!old.landmarks || rm.point_nodes || rm.node_point.empty()) return 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  const LandmarkTable& before = *old.landmarks;
  const unsigned m = before.count;
  const std::size_t n = rm.node_point.size();
  const double inf = std::numeric_limits<double>::infinity();
  auto table = std::make_shared<LandmarkTable>();
  table->count = m;
  table->nodes = before.nodes;
  table->repairs = before.repairs + 1;
  resize_from_pool(table->distance, n * m);
  // Nodes are in location order, which is point order: match by merging.
  // Matched nodes come in long runs (an edit renumbers by a shift), each
  // copied in one block; a new node starts unbounded.
  const std::size_t n0 = old.node_point.size();
  std::size_t i = 0, j = 0;
  while (j < n) {
    if (i < n0 && old.node_point[i] < rm.node_point[j]) {
      ++i;
    } else if (i == n0 || rm.node_point[j] < old.node_point[i]) {
      std::fill_n(&table->distance[j * m], m, inf);
      ++j;
    } else {
      std::size_t run = 1;
      while (i + run < n0 && j + run < n && old.node_point[i + run] == rm.node_point[j + run]) ++run;
      std::copy_n(&before.distance[i * m], run * m, &table->distance[j * m]);
      i += run;
      j += run;
    }
  }
  // Lower every potential to min(P(w), P(u) + |uw|) until no edge is
  // violated. Only an edge the old roadmap did not have can be violated (the
  // old potentials were 1-Lipschitz on the old edges, whose ends kept their
  // points and values), and each such edge lies in a rebuilt row (a row not
  // rebuilt holds old edges only, and the roadmap is symmetric). One pass
  // over those rows, both ways along each edge, finds the violated edges for
  // all landmarks at once (a node's potentials share a cache line); then a
  // Dijkstra per landmark spreads the lowering from their far ends
  // (everything else keeps its value, so that work is local to the change).
  using Item = std::pair<double, std::uint32_t>;
  std::vector<std::vector<Item>> seeds(m);
  double* P = table->distance.data();
  auto relax = [&](std::uint32_t from, std::uint32_t to, double length) {
    const double* pf = P + static_cast<std::size_t>(from) * m;
    double* pt = P + static_cast<std::size_t>(to) * m;
    for (unsigned k = 0; k < m; ++k) {
      if (pf[k] + length < pt[k]) {
        pt[k] = pf[k] + length;
        seeds[k].push_back({pt[k], to});
      }
    }
  };
  if (rm.added_edges_known) {
    // The update listed the edges that may be new: only those.
    for (const auto& [u, w] : rm.added_edges) {
      const double length = world_distance(rm.node_point[u], rm.node_point[w]);
      relax(u, w, length);
      relax(w, u, length);
    }
  } else {
    for (std::uint32_t u : rm.rebuilt_rows) {
      for (std::uint32_t e = rm.offsets[u]; e < rm.offsets[u + 1]; ++e) {
        relax(u, rm.targets[e], rm.lengths[e]);
        relax(rm.targets[e], u, rm.lengths[e]);
      }
    }
  }
  for (unsigned k = 0; k < m; ++k) {
    std::vector<Item>& heap = seeds[k];
    std::make_heap(heap.begin(), heap.end(), std::greater<Item>());
    while (!heap.empty()) {
      std::pop_heap(heap.begin(), heap.end(), std::greater<Item>());
      const auto [d, u] = heap.back();
      heap.pop_back();
      if (d > P[static_cast<std::size_t>(u) * m + k]) continue;  // lowered again since
      for (std::uint32_t e = rm.offsets[u]; e < rm.offsets[u + 1]; ++e) {
        double& pw = P[static_cast<std::size_t>(rm.targets[e]) * m + k];
        if (d + rm.lengths[e] < pw) {
          pw = d + rm.lengths[e];
          heap.push_back({pw, rm.targets[e]});
          std::push_heap(heap.begin(), heap.end(), std::greater<Item>());
        }
      }
    }
  }
  rm.stats.memory_bytes += table->memory_bytes();
  rm.landmarks = std::move(table);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace navcore::detail
