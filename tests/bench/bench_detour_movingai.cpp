// bench_detour_movingai: navcore's exact visibility graph side by side with
// Recast/Detour (Debian's librecast-dev 1.5.1) and the published optimum, on
// the Moving AI maps in ../shared/movingai/, lattice convention (CONTRACT.md
// §2: a scenario's start and goal are the grid points (x, y)).
//
// Systems (--systems, default all, in this order):
//   navcore          NavWorld::set_grid + roadmap() (visibility), find_path per query.
//   theta:M          the same with a Θ_M roadmap (RoadmapOptions::graph), each
//                    query with PathQuery::smooth (raw and smoothed lengths).
//   detour           a navmesh built from the same grid (below), then per query
//                    findNearestPoly x2 + findPath + findStraightPath.
//   detour-anyangle  the same navmesh, initSlicedFindPath(DT_FINDPATH_ANY_ANGLE)
//                    + updateSlicedFindPath + finalizeSlicedFindPath + findStraightPath.
//
// The navmesh, as faithful to the grid as Recast allows:
//   * spans written directly, 2 x 2 per passable map cell (cs = 1/2, no
//     triangle rasterisation). Walls follow cell edges, so with
//     maxSimplificationError = 0 every wall vertex is an exact cell corner (the
//     stair steps are kept). cs = 1 would be as exact in principle, but Recast
//     drops every single-span region (rcBuildContours skips spans whose four
//     edges all border other regions), and a tile edge cuts off such 1-cell
//     regions: with cs = 1 brc202d loses 8-26 cells. With 2 x 2 spans per cell
//     no region is a single span;
//   * Recast links spans 4-way, so diagonal-only gaps are closed: the
//     contract's pinch rule;
//   * walkableRadius 0 (point agent, no erosion), minRegionArea 0 (no island is
//     ever dropped), mergeRegionArea 400 cells (RecastDemo's 20 x 20 default:
//     small regions merge into neighbours, nothing is removed);
//   * watershed regions (rcBuildRegions): the fattest polygons, so the best
//     corridors. Monotone makes long slivers (brc202d: any-angle max length
//     ratio 1.51 against 1.16; orz100d at tile 128: 2.50); layers is as exact
//     at cs = 1/2 but builds 4x slower on orz100d (with cs = 1 it loses
//     thousands of cells there);
//   * tiles of 64 x 64 cells, borderSize 3 spans (dtNavMesh::init(params) +
//     addTile): one tile per map fails on the big maps (single-tile Recast
//     reports "Bad triangulation" / "mergeHoles failed" and drops regions:
//     46623 cells on maze-400-4, 104 on Aurora; vertCount must also stay below
//     65535); 32 loses a cell on brc202d, 128 covers 2 blocked cells on Aurora,
//     64 is exact on all 12 maps;
//   * 6 vertices per polygon, every poly flag = 1, no detail mesh;
//   * the tile header's walkableRadius is set to the map's width + height: Detour
//     reads it only as the any-angle raycast limit (50 x radius), which with a
//     0 radius would switch the any-angle shortcuts off.
// After the build every poly is rasterised back onto the grid: each passable
// cell must be covered exactly once and each blocked cell never ("coverage").
// Point location: findNearestPoly with half extents (0.1, 2, 0.1); a lattice
// point is a poly corner, so a nearest point away from it counts as "snapped".
//
// navcore's rows, their tables (main, theta stretch, issue 8's targets), the
// join / search split and the CSV come from demos/movingai_bench, shared with
// `navcore bench`; this file adds the Detour rows.
//
// Timing: the monotonic clock (read without a system call, movingai_bench.h),
// per query around the query alone, point location included, the least time
// over the passes; every system runs on one thread, navcore's build too unless
// --threads says otherwise. Preprocessing: process CPU time. Lengths are
// compared to reference/polyanya-lengths/MAP.csv (the exact Euclidean optimum).
//
//   bench_detour_movingai [--movingai DIR] [--maps dao/arena2,...] [--max-queries N]
//                         [--systems navcore,theta:8,theta:12,theta:16,detour,detour-anyangle]
//                         [--csv FILE] [--threads T] [--passes P]
//                         [--tile N,M,...] [--spans-per-cell K] [--partition watershed|monotone|layers]
//
// --csv rows: map,system,index,status,length,reference,micros,
// smoothed_length,join_micros,search_micros,raw_micros (the last four navcore only).
// Detour statuses other than "found": no_poly, snapped, find_failed, partial
// (DT_PARTIAL_RESULT: goal not reached), path_buffer, straight_failed,
// straight_partial (findStraightPath stopped early: with any-angle corridors
// that is recastnavigation#745, consecutive polys that are not neighbours).
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bench_support.h"
#include "navcore/io/movingai.h"
#include "navcore/world.h"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wpedantic"
#pragma GCC diagnostic ignored "-Wnon-virtual-dtor"
#pragma GCC diagnostic ignored "-Woverloaded-virtual"
#include <recastnavigation/DetourNavMesh.h>
#include <recastnavigation/DetourNavMeshBuilder.h>
#include <recastnavigation/DetourNavMeshQuery.h>
#include <recastnavigation/DetourStatus.h>
#include <recastnavigation/Recast.h>
#pragma GCC diagnostic pop

namespace {

using namespace navcore;

using movingai_bench::Outcome;
using movingai_bench::Query;
using movingai_bench::Stopwatch;
using movingai_bench::SystemRun;

// ---------------------------------------------------------------- Recast/Detour

/// Recast's build log, errors and warnings only, to stderr.
class LogContext : public rcContext {
 public:
  LogContext() : rcContext(true) { enableTimer(false); }

 protected:
  void doLog(const rcLogCategory category, const char* msg, const int len) override {
    if (category == RC_LOG_PROGRESS) return;
    std::fprintf(stderr, "  recast: %.*s\n", len, msg);
  }
};

struct RecastDeleter {
  void operator()(rcHeightfield* p) const { rcFreeHeightField(p); }
  void operator()(rcCompactHeightfield* p) const { rcFreeCompactHeightfield(p); }
  void operator()(rcContourSet* p) const { rcFreeContourSet(p); }
  void operator()(rcPolyMesh* p) const { rcFreePolyMesh(p); }
  void operator()(dtNavMesh* p) const { dtFreeNavMesh(p); }
  void operator()(dtNavMeshQuery* p) const { dtFreeNavMeshQuery(p); }
};
template <class T>
using RcPtr = std::unique_ptr<T, RecastDeleter>;

constexpr float kCellHeight = 0.2f;  // irrelevant in 2D: every span is [0, 1] voxels
constexpr int kWalkableHeight = 10;
constexpr int kWalkableClimb = 1;
constexpr int kMergeRegionCells = 400;  // RecastDemo's 20 x 20 default, in map cells
constexpr int kMaxVertsPerPoly = 6;
constexpr int kBorderSize = 3;  // walkableRadius + 3, as RecastDemo's tiled build
constexpr int kMaxNodes = 65535;
constexpr int kMaxPath = 16384;

/// How Recast partitions the walkable cells into regions (one region's
/// contour becomes convex polys).
enum class Partition { watershed, monotone, layers };

struct RecastSettings {
  Partition partition = Partition::watershed;
  std::vector<int> tile_sizes{64, 32};  ///< map cells, tried in order; 0 = the whole map as one tile
  int spans_per_cell = 2;               ///< k: each map cell is k x k spans, cs = 1 / k
};

/// One tile's navmesh data (owned until handed to dtNavMesh::addTile) and its
/// polygons in map cell coordinates, for the coverage check.
struct TileData {
  unsigned char* data = nullptr;
  int size = 0;
  int polys = 0, verts = 0;
  std::vector<std::vector<std::array<int, 2>>> poly_spans;
};

void free_tiles(std::vector<TileData>& tiles) {
  for (TileData& t : tiles) dtFree(t.data);
  tiles.clear();
}

/// Builds the tile of `tile` x `tile` map cells at (tx, ty); tile = 0 is the
/// whole map as one tile, without a border. Each map cell is k x k spans
/// (cs = 1 / k). Returns false when Recast or Detour refuses; an empty tile
/// gives true with data == nullptr.
bool build_tile(const GridMap& grid, const RecastSettings& settings, int tile, int tx, int ty,
                float radius_field, TileData* out) {
  LogContext ctx;
  const int k = settings.spans_per_cell;
  const bool whole = tile == 0;
  const int border = whole ? 0 : kBorderSize;
  const int x0 = whole ? 0 : tx * tile, y0 = whole ? 0 : ty * tile;  // tile origin, map cells
  const int tw = whole ? grid.width : tile, th = whole ? grid.height : tile;
  const int sx0 = x0 * k - border, sy0 = y0 * k - border;  // padded origin, global span units

  rcConfig c{};
  c.cs = 1.0f / static_cast<float>(k);
  c.ch = kCellHeight;
  c.tileSize = whole ? 0 : tile * k;
  c.borderSize = border;
  c.width = tw * k + 2 * border;
  c.height = th * k + 2 * border;
  c.walkableSlopeAngle = 45.0f;
  c.walkableHeight = kWalkableHeight;
  c.walkableClimb = kWalkableClimb;
  c.walkableRadius = 0;
  c.maxEdgeLen = 0;
  c.maxSimplificationError = 0.0f;
  c.minRegionArea = 0;
  c.mergeRegionArea = kMergeRegionCells * k * k;
  c.maxVertsPerPoly = kMaxVertsPerPoly;
  c.bmin[0] = static_cast<float>(sx0) * c.cs;
  c.bmin[1] = 0.0f;
  c.bmin[2] = static_cast<float>(sy0) * c.cs;
  c.bmax[0] = static_cast<float>(sx0 + c.width) * c.cs;
  c.bmax[1] = 4.0f;
  c.bmax[2] = static_cast<float>(sy0 + c.height) * c.cs;

  auto floor_div = [k](int v) { return v >= 0 ? v / k : -((-v + k - 1) / k); };
  RcPtr<rcHeightfield> hf(rcAllocHeightfield());
  if (!hf || !rcCreateHeightfield(&ctx, *hf, c.width, c.height, c.bmin, c.bmax, c.cs, c.ch)) return false;
  bool any = false;
  for (int lz = 0; lz < c.height; ++lz) {
    for (int lx = 0; lx < c.width; ++lx) {
      if (grid.is_blocked(floor_div(sx0 + lx), floor_div(sy0 + lz))) continue;
      if (!rcAddSpan(&ctx, *hf, lx, lz, 0, 1, RC_WALKABLE_AREA, 1)) return false;
      any = true;
    }
  }
  *out = TileData{};
  if (!any) return true;

  RcPtr<rcCompactHeightfield> chf(rcAllocCompactHeightfield());
  if (!chf || !rcBuildCompactHeightfield(&ctx, c.walkableHeight, c.walkableClimb, *hf, *chf)) return false;
  hf.reset();
  bool regions = false;
  switch (settings.partition) {
    case Partition::watershed:
      regions = rcBuildDistanceField(&ctx, *chf) &&
                rcBuildRegions(&ctx, *chf, c.borderSize, c.minRegionArea, c.mergeRegionArea);
      break;
    case Partition::monotone:
      regions = rcBuildRegionsMonotone(&ctx, *chf, c.borderSize, c.minRegionArea, c.mergeRegionArea);
      break;
    case Partition::layers:
      regions = rcBuildLayerRegions(&ctx, *chf, c.borderSize, c.minRegionArea);
      break;
  }
  if (!regions) return false;
  RcPtr<rcContourSet> cset(rcAllocContourSet());
  if (!cset || !rcBuildContours(&ctx, *chf, c.maxSimplificationError, c.maxEdgeLen, *cset)) return false;
  chf.reset();
  if (cset->nconts == 0) return true;
  RcPtr<rcPolyMesh> pm(rcAllocPolyMesh());
  if (!pm || !rcBuildPolyMesh(&ctx, *cset, c.maxVertsPerPoly, *pm)) return false;
  cset.reset();
  if (pm->npolys == 0) return true;
  for (int i = 0; i < pm->npolys; ++i) pm->flags[i] = 1;  // flags 0 = rejected by every filter

  dtNavMeshCreateParams p{};
  p.verts = pm->verts;
  p.vertCount = pm->nverts;
  p.polys = pm->polys;
  p.polyAreas = pm->areas;
  p.polyFlags = pm->flags;
  p.polyCount = pm->npolys;
  p.nvp = pm->nvp;
  p.walkableHeight = static_cast<float>(c.walkableHeight) * c.ch;
  p.walkableRadius = radius_field;
  p.walkableClimb = static_cast<float>(c.walkableClimb) * c.ch;
  p.tileX = whole ? 0 : tx;
  p.tileY = whole ? 0 : ty;
  p.tileLayer = 0;
  rcVcopy(p.bmin, pm->bmin);
  rcVcopy(p.bmax, pm->bmax);
  p.cs = c.cs;
  p.ch = c.ch;
  p.buildBvTree = true;
  if (!dtCreateNavMeshData(&p, &out->data, &out->size)) return false;
  out->polys = pm->npolys;
  out->verts = pm->nverts;

  // Polygons in global span units: vertex v is at the tile's unpadded corner
  // (x0, y0) cells plus v spans.
  const int nvp = pm->nvp;
  out->poly_spans.resize(static_cast<std::size_t>(pm->npolys));
  for (int i = 0; i < pm->npolys; ++i) {
    const unsigned short* poly = &pm->polys[i * 2 * nvp];
    for (int j = 0; j < nvp && poly[j] != RC_MESH_NULL_IDX; ++j) {
      const unsigned short* v = &pm->verts[poly[j] * 3];
      out->poly_spans[static_cast<std::size_t>(i)].push_back({x0 * k + v[0], y0 * k + v[2]});
    }
  }
  return true;
}

/// How well the polys cover the grid: passable cells in no poly, passable
/// cells in two or more, blocked cells in any.
struct Coverage {
  std::size_t missing = 0, overlapped = 0, blocked_covered = 0;
  bool exact() const { return missing == 0 && overlapped == 0 && blocked_covered == 0; }
  std::string describe() const {
    if (exact()) return "exact";
    return std::to_string(missing) + " passable cells uncovered, " + std::to_string(overlapped) +
           " covered twice, " + std::to_string(blocked_covered) + " blocked cells covered";
  }
};

/// Each passable cell must lie in exactly one poly, each blocked cell in none,
/// tested at a point near the cell centre (region portals are straight lines
/// that may split a cell between two polys, so one point per cell is the
/// test). When that point lies on the line of some poly edge, the cell is
/// judged at a second point instead. Exact: span coordinates are integers and
/// the sample points dyadic.
Coverage coverage(const GridMap& grid, const std::vector<TileData>& tiles, int k) {
  const std::size_t cells = static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height);
  constexpr double kSample[2][2] = {{0.5 + 1.0 / 64.0, 0.5 + 1.0 / 256.0},
                                    {0.5 - 1.0 / 128.0, 0.5 + 1.0 / 32.0}};
  std::vector<std::uint8_t> count[2], on_edge[2];
  for (int s = 0; s < 2; ++s) {
    count[s].assign(cells, 0);
    on_edge[s].assign(cells, 0);
    for (const TileData& t : tiles) {
      for (const auto& poly : t.poly_spans) {
        int minx = grid.width * k, maxx = 0, miny = grid.height * k, maxy = 0;
        for (const auto& v : poly) {
          minx = std::min(minx, v[0]), maxx = std::max(maxx, v[0]);
          miny = std::min(miny, v[1]), maxy = std::max(maxy, v[1]);
        }
        for (int y = std::max(0, miny / k); y < std::min(grid.height, (maxy + k - 1) / k); ++y) {
          for (int x = std::max(0, minx / k); x < std::min(grid.width, (maxx + k - 1) / k); ++x) {
            const double px = (x + kSample[s][0]) * k, py = (y + kSample[s][1]) * k;
            bool pos = false, neg = false, zero = false;
            for (std::size_t e = 0; e < poly.size(); ++e) {
              const auto& a = poly[e];
              const auto& b = poly[(e + 1) % poly.size()];
              const double cr = (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
              pos |= cr > 0;
              neg |= cr < 0;
              zero |= cr == 0;
            }
            const std::size_t c = static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width) +
                                  static_cast<std::size_t>(x);
            if (pos != neg) count[s][c] = static_cast<std::uint8_t>(std::min(count[s][c] + 1, 255));
            if (zero) on_edge[s][c] = 1;
          }
        }
      }
    }
  }
  Coverage cov;
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const std::size_t c =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(grid.width) + static_cast<std::size_t>(x);
      const std::uint8_t n = on_edge[0][c] && !on_edge[1][c] ? count[1][c] : count[0][c];
      if (grid.is_blocked(x, y)) {
        if (n != 0) ++cov.blocked_covered;
      } else if (n == 0) {
        ++cov.missing;
      } else if (n > 1) {
        ++cov.overlapped;
      }
    }
  }
  return cov;
}

unsigned ilog2_ceil(unsigned v) {
  unsigned bits = 0;
  while ((1u << bits) < v) ++bits;
  return bits;
}

struct DetourMesh {
  RcPtr<dtNavMesh> nav;
  std::size_t bytes = 0;
  int polys = 0, verts = 0, tiles = 0, tile_size = 0;
  Coverage coverage;
};

/// The navmesh for the grid with the first tile size in settings.tile_sizes
/// that Recast and Detour accept. `prep` gets the CPU and wall time of the
/// successful attempt only (from the grid to a ready dtNavMesh).
bool build_detour(const GridMap& grid, const RecastSettings& settings, DetourMesh* mesh, double prep[2]) {
  const float radius_field = static_cast<float>(grid.width + grid.height);
  for (int tile : settings.tile_sizes) {
    const Stopwatch watch;
    const int ntx = tile == 0 ? 1 : (grid.width + tile - 1) / tile;
    const int nty = tile == 0 ? 1 : (grid.height + tile - 1) / tile;
    std::vector<TileData> tiles;
    bool ok = true;
    int max_polys = 1;
    for (int ty = 0; ty < nty && ok; ++ty) {
      for (int tx = 0; tx < ntx && ok; ++tx) {
        TileData t;
        ok = build_tile(grid, settings, tile, tx, ty, radius_field, &t);
        if (ok && t.data) {
          max_polys = std::max(max_polys, t.polys);
          tiles.push_back(std::move(t));
        }
      }
    }
    if (!ok || tiles.empty()) {
      free_tiles(tiles);
      std::fprintf(stderr, "  detour: build with tile size %d failed, trying smaller tiles\n", tile);
      continue;
    }
    RcPtr<dtNavMesh> nav(dtAllocNavMesh());
    dtStatus st = DT_FAILURE;
    DetourMesh result;
    if (tile == 0) {
      result.bytes = static_cast<std::size_t>(tiles[0].size);
      st = nav->init(tiles[0].data, tiles[0].size, DT_TILE_FREE_DATA);
      if (dtStatusSucceed(st)) tiles[0].data = nullptr;  // owned by the navmesh now
    } else {
      dtNavMeshParams params{};
      params.orig[0] = params.orig[1] = params.orig[2] = 0.0f;
      params.tileWidth = params.tileHeight = static_cast<float>(tile);  // map cells
      params.maxTiles = ntx * nty;
      params.maxPolys = max_polys;
      if (ilog2_ceil(static_cast<unsigned>(params.maxTiles)) + ilog2_ceil(static_cast<unsigned>(max_polys)) >
          22) {
        free_tiles(tiles);
        std::fprintf(stderr, "  detour: tile size %d leaves too few poly-ref bits\n", tile);
        continue;
      }
      st = nav->init(&params);
      for (TileData& t : tiles) {
        if (dtStatusFailed(st)) break;
        st = nav->addTile(t.data, t.size, DT_TILE_FREE_DATA, 0, nullptr);
        if (dtStatusSucceed(st)) {
          result.bytes += static_cast<std::size_t>(t.size);
          t.data = nullptr;
        }
      }
    }
    if (dtStatusFailed(st)) {
      free_tiles(tiles);
      std::fprintf(stderr, "  detour: dtNavMesh init/addTile failed (0x%x), tile size %d\n", st, tile);
      continue;
    }
    prep[0] = watch.cpu_us() / 1000.0;
    prep[1] = watch.wall_us() / 1000.0;
    result.nav = std::move(nav);
    result.tiles = static_cast<int>(tiles.size());
    result.tile_size = tile;
    for (const TileData& t : tiles) result.polys += t.polys, result.verts += t.verts;
    result.coverage = coverage(grid, tiles, settings.spans_per_cell);
    free_tiles(tiles);
    *mesh = std::move(result);
    return true;
  }
  return false;
}

/// Runs queries on one navmesh with one dtNavMeshQuery (maxNodes 65535).
class DetourRunner {
 public:
  explicit DetourRunner(const dtNavMesh* nav) : query_(dtAllocNavMeshQuery()) {
    ok_ = query_ && dtStatusSucceed(query_->init(nav, kMaxNodes));
    path_.resize(kMaxPath);
    straight_.resize(3 * static_cast<std::size_t>(kMaxPath));
  }
  bool ok() const { return ok_; }

  Outcome run(const Query& q, bool any_angle) {
    const float start[3] = {static_cast<float>(q.start.x), 0.0f, static_cast<float>(q.start.y)};
    const float goal[3] = {static_cast<float>(q.goal.x), 0.0f, static_cast<float>(q.goal.y)};
    const float half[3] = {0.1f, 2.0f, 0.1f};
    dtPolyRef sref = 0, gref = 0;
    float spt[3] = {0, 0, 0}, gpt[3] = {0, 0, 0};
    int npath = 0, nstraight = 0;
    dtStatus find = 0, straight = 0;

    const double t0 = movingai_bench::monotonic_micros_now();
    query_->findNearestPoly(start, half, &filter_, &sref, spt);
    query_->findNearestPoly(goal, half, &filter_, &gref, gpt);
    if (sref && gref) {
      if (any_angle) {
        find = query_->initSlicedFindPath(sref, gref, spt, gpt, &filter_, DT_FINDPATH_ANY_ANGLE);
        while (dtStatusInProgress(find)) find = query_->updateSlicedFindPath(1 << 30, nullptr);
        if (dtStatusSucceed(find)) {
          const dtStatus fin = query_->finalizeSlicedFindPath(path_.data(), &npath, kMaxPath);
          find = dtStatusFailed(fin) ? fin : (find | fin);
        }
      } else {
        find = query_->findPath(sref, gref, spt, gpt, &filter_, path_.data(), &npath, kMaxPath);
      }
      if (dtStatusSucceed(find) && npath > 0) {
        straight = query_->findStraightPath(spt, gpt, path_.data(), npath, straight_.data(), nullptr, nullptr,
                                            &nstraight, kMaxPath);
      }
    }
    Outcome o;
    o.us = movingai_bench::monotonic_micros_now() - t0;

    auto snapped = [](const float* want, const float* got) {
      return std::fabs(want[0] - got[0]) > 1e-4f || std::fabs(want[2] - got[2]) > 1e-4f;
    };
    if (!sref || !gref) {
      o.status = "no_poly";
    } else if (dtStatusFailed(find) || npath == 0) {
      o.status = "find_failed";
    } else if (dtStatusDetail(find, DT_PARTIAL_RESULT)) {
      o.status = "partial";
    } else if (dtStatusDetail(find, DT_BUFFER_TOO_SMALL)) {
      o.status = "path_buffer";
    } else if (dtStatusFailed(straight) || nstraight == 0) {
      o.status = "straight_failed";
    } else if (dtStatusDetail(straight, DT_BUFFER_TOO_SMALL | DT_PARTIAL_RESULT)) {
      o.status = "straight_partial";
    } else if (snapped(start, spt) || snapped(goal, gpt)) {
      o.status = "snapped";
    }
    for (int i = 1; i < nstraight; ++i) {
      const float* a = &straight_[3 * static_cast<std::size_t>(i - 1)];
      const float* b = &straight_[3 * static_cast<std::size_t>(i)];
      o.length += std::hypot(static_cast<double>(b[0]) - a[0], static_cast<double>(b[2]) - a[2]);
    }
    return o;
  }

 private:
  RcPtr<dtNavMeshQuery> query_;
  dtQueryFilter filter_;  // include 0xffff, exclude 0, all area costs 1
  std::vector<dtPolyRef> path_;
  std::vector<float> straight_;
  bool ok_ = false;
};

const char* to_string(Partition p) {
  switch (p) {
    case Partition::watershed:
      return "watershed";
    case Partition::monotone:
      return "monotone";
    case Partition::layers:
      return "layers";
  }
  return "?";
}

void run_detour(const GridMap& grid, const RecastSettings& settings, const std::vector<Query>& queries,
                bool want_plain, bool want_any, unsigned passes, std::vector<SystemRun>* runs) {
  DetourMesh mesh;
  double prep[2] = {0, 0};
  SystemRun base;
  if (!build_detour(grid, settings, &mesh, prep)) {
    std::fprintf(stderr, "  detour: no navmesh could be built\n");
    if (want_plain) base.system = "detour", runs->push_back(base);
    if (want_any) base.system = "detour-anyangle", runs->push_back(base);
    return;
  }
  base.built = true;
  base.prep_cpu_ms = prep[0];
  base.prep_wall_ms = prep[1];
  base.memory_bytes = mesh.bytes;
  base.size = std::to_string(mesh.polys) + " polys, " + std::to_string(mesh.tiles) + " tile" +
              (mesh.tiles == 1 ? "" : "s");
  base.note = std::string(to_string(settings.partition)) + ", " +
              (mesh.tile_size == 0 ? std::string("single tile") : "tile " + std::to_string(mesh.tile_size)) +
              ", " + std::to_string(mesh.verts) + " verts, coverage " + mesh.coverage.describe();
  std::fprintf(stderr, "  detour: %s (%s), %.1f ms\n", base.size.c_str(), base.note.c_str(), prep[1]);
  DetourRunner runner(mesh.nav.get());
  if (!runner.ok()) {
    std::fprintf(stderr, "  detour: dtNavMeshQuery::init failed\n");
    return;
  }
  for (int pass = 0; pass < 2; ++pass) {
    const bool any = pass == 1;
    if ((any && !want_any) || (!any && !want_plain)) continue;
    SystemRun r = base;
    r.system = any ? "detour-anyangle" : "detour";
    r.outcomes.reserve(queries.size());
    const Stopwatch passes_watch;
    for (const Query& q : queries) r.outcomes.push_back(runner.run(q, any));
    // Later passes as navcore's (run_navcore): each query keeps its least time.
    for (unsigned again_pass = 1; again_pass < passes; ++again_pass) {
      for (std::size_t i = 0; i < queries.size(); ++i) {
        const Outcome again = runner.run(queries[i], any);
        if (again.status != r.outcomes[i].status || again.length != r.outcomes[i].length)
          ++r.split_mismatches;
        r.outcomes[i].us = std::min(r.outcomes[i].us, again.us);
      }
    }
    r.cpu_per_wall = passes_watch.cpu_us() / passes_watch.wall_us();
    runs->push_back(std::move(r));
  }
}

}  // namespace

int main(int argc, char** argv) {
  namespace mb = navcore::movingai_bench;
  std::string dir = navcore::bench::movingai_dir();
  std::string maps = mb::kAllMaps;
  std::string systems = "navcore,theta:8,theta:12,theta:16,detour,detour-anyangle";
  std::size_t max_queries = static_cast<std::size_t>(-1);
  std::string csv_path;
  unsigned threads = 1;
  unsigned passes = 1;
  RecastSettings settings;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    if (a == "--movingai") {
      dir = next();
    } else if (a == "--maps") {
      maps = next();
    } else if (a == "--max-queries") {
      max_queries = std::stoul(next());
    } else if (a == "--systems") {
      systems = next();
    } else if (a == "--csv") {
      csv_path = next();
    } else if (a == "--threads") {
      threads = static_cast<unsigned>(std::stoul(next()));
    } else if (a == "--passes") {
      passes = static_cast<unsigned>(std::max(1, std::stoi(next())));
    } else if (a == "--tile") {
      settings.tile_sizes.clear();
      for (const std::string& t : mb::split_list(next())) settings.tile_sizes.push_back(std::stoi(t));
    } else if (a == "--spans-per-cell") {
      settings.spans_per_cell = std::max(1, std::stoi(next()));
    } else if (a == "--partition") {
      const std::string p = next();
      if (p == "watershed") {
        settings.partition = Partition::watershed;
      } else if (p == "monotone") {
        settings.partition = Partition::monotone;
      } else if (p == "layers") {
        settings.partition = Partition::layers;
      } else {
        std::fprintf(stderr, "unknown partition '%s' (watershed, monotone, layers)\n", p.c_str());
        return 2;
      }
    } else if (a == "--lattice") {
      continue;  // the only convention the reference lengths use
    } else {
      std::fprintf(stderr,
                   "usage: %s [--movingai DIR] [--maps a,b] [--max-queries N] [--systems "
                   "navcore,theta:M,...,detour,detour-anyangle] [--csv FILE] [--threads T] [--passes P] "
                   "[--tile N,M,...] "
                   "[--spans-per-cell K] [--partition "
                   "watershed|monotone|layers]\n",
                   argv[0]);
      return 2;
    }
  }
  std::vector<navcore::GraphSpec> navcore_systems;  // in the order given
  std::vector<std::string> others;
  if (Status st = mb::parse_systems(systems, &navcore_systems, &others); !st) {
    std::fprintf(stderr, "--systems: %s\n", st.message.c_str());
    return 2;
  }
  bool want_detour = false, want_any = false;
  for (const std::string& s : others) {
    if (s == "detour") {
      want_detour = true;
    } else if (s == "detour-anyangle") {
      want_any = true;
    } else {
      std::fprintf(stderr, "unknown system '%s' (navcore, theta:M, detour, detour-anyangle)\n", s.c_str());
      return 2;
    }
  }
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    if (!csv) {
      std::fprintf(stderr, "cannot write %s\n", csv_path.c_str());
      return 1;
    }
    mb::write_csv_header(csv);
  }
  mb::Report report(stdout);
  report.print_preamble(passes);
  report.print_header();
  int exit_code = 0;
  std::vector<std::string> notes;  // one line per map: how the navmesh came out
  for (const std::string& m : mb::split_list(maps)) {
    mb::MapCase mc;
    if (Status st = mb::load_map_case(dir, m, max_queries, &mc); !st) {
      std::fprintf(stderr, "%s\n", st.message.c_str());
      exit_code = 1;
      continue;
    }
    const std::string& name = mc.name;
    std::fprintf(stderr, "%s: %dx%d, %zu queries\n", name.c_str(), mc.grid.width, mc.grid.height,
                 mc.queries.size());
    std::vector<SystemRun> runs;
    mb::run_navcore_systems(mc, navcore_systems, threads, passes, stderr, &runs);
    if (want_detour || want_any)
      run_detour(mc.grid, settings, mc.queries, want_detour, want_any, passes, &runs);
    for (const std::string& problem : mb::record_map(report, csv.is_open() ? &csv : nullptr, mc, runs)) {
      std::fprintf(stderr, "%s\n", problem.c_str());
      exit_code = 1;
    }
    for (const SystemRun& r : runs) {
      const bool first_detour_row = r.system == "detour" || (r.system == "detour-anyangle" && !want_detour);
      if (r.built && first_detour_row) notes.push_back(name + ": " + r.note);
    }
  }
  report.print_stretch_table();
  report.print_targets_table();
  if (!notes.empty()) {
    std::printf("\nDetour navmeshes:\n\n");
    for (const std::string& n : notes) std::printf("- %s\n", n.c_str());
  }
  return exit_code;
}
