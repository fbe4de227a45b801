// FCL clearance service: obstacles as prisms over the plane, path segments
// as capsules in the plane z = 0 (see navcore/fcl_clearance.h).
#include "navcore/fcl_clearance.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

namespace navcore {
namespace {

// An axis-aligned rectangle in the plane.
struct Rect {
  Vec2 lo;
  Vec2 hi;
  bool contains(Vec2 p) const { return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y; }
  double distance_outside(Vec2 p) const {
    const double dx = std::max({lo.x - p.x, 0.0, p.x - hi.x});
    const double dy = std::max({lo.y - p.y, 0.0, p.y - hi.y});
    return std::hypot(dx, dy);
  }
};

Rect bounds_of(std::span<const Vec2> points) {
  Rect r{points.front(), points.front()};
  for (const Vec2 p : points) {
    r.lo = {std::min(r.lo.x, p.x), std::min(r.lo.y, p.y)};
    r.hi = {std::max(r.hi.x, p.x), std::max(r.hi.y, p.y)};
  }
  return r;
}

double signed_area(std::span<const Vec2> ring) {
  double twice = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) twice += cross(ring[i], ring[(i + 1) % ring.size()]);
  return 0.5 * twice;
}

// True when the ring is strictly convex or has collinear vertices only
// (every turn the same way or straight).
bool is_convex(std::span<const Vec2> ring) {
  const std::size_t n = ring.size();
  int sign = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double turn = cross(ring[(i + 1) % n] - ring[i], ring[(i + 2) % n] - ring[(i + 1) % n]);
    const int s = turn > 0 ? 1 : (turn < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign != 0 && s != sign) return false;
    sign = s;
  }
  return sign != 0;
}

// x where the edge a-b meets the line y; the endpoints' own x at their y, so
// that trapezoids of neighbouring slabs share corners exactly.
double x_at(Vec2 a, Vec2 b, double y) {
  if (y == a.y) return a.x;
  if (y == b.y) return b.x;
  return a.x + (b.x - a.x) * ((y - a.y) / (b.y - a.y));
}

using Shape = std::shared_ptr<fcl::CollisionGeometryd>;

// A convex CCW polygon extruded to z in [-h/2, h/2] (ECOSYSTEM.md §2.2).
Shape make_prism(std::span<const Vec2> ccw, double height) {
  const int n = static_cast<int>(ccw.size());
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  auto faces = std::make_shared<std::vector<int>>();
  vertices->reserve(2 * ccw.size());
  for (const Vec2 p : ccw) vertices->emplace_back(p.x, p.y, -0.5 * height);
  for (const Vec2 p : ccw) vertices->emplace_back(p.x, p.y, 0.5 * height);
  faces->push_back(n);  // top, CCW seen from +z
  for (int i = 0; i < n; ++i) faces->push_back(n + i);
  faces->push_back(n);  // bottom, CCW seen from -z
  for (int i = n - 1; i >= 0; --i) faces->push_back(i);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    faces->insert(faces->end(), {4, i, j, n + j, n + i});
  }
  return std::make_shared<fcl::Convexd>(vertices, n + 2, faces);
}

fcl::Transform3d translation(double x, double y) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.translation() = fcl::Vector3d(x, y, 0.0);
  return t;
}

Status check_ring(std::span<const Vec2> ring, const std::string& what) { return validate_ring(ring, what); }

Vec2 closest_on_segment(Vec2 a, Vec2 b, Vec2 p) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  if (len2 == 0) return a;
  const double t = std::clamp(dot(p - a, ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

double segment_point_distance(Vec2 a, Vec2 b, Vec2 p) { return distance(closest_on_segment(a, b, p), p); }

// Distance between segments a-b and c-d: 0 when they meet (orientation
// signs), else the least endpoint-to-segment distance.
double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return 0.0;
  return std::min({segment_point_distance(a, b, c), segment_point_distance(a, b, d),
                   segment_point_distance(c, d, a), segment_point_distance(c, d, b)});
}

// The 2D shape behind one FCL object: a convex CCW polygon or a disc. Used
// where FCL's own answer degenerates (see contact_distance).
struct Piece {
  Ring ccw;  // empty for a disc
  Vec2 center;
  double radius = 0.0;
};

// Exact-in-doubles signed distance from the segment a-b to a convex piece:
// the least distance when the segment stays outside it (0 when it only
// touches), minus the deepest penetration otherwise. Penetration depth at a
// point s is min over edges of its inward distance, a concave piecewise
// linear function of s along the segment, so its maximum lies at an endpoint
// or where two edges' distances are equal.
double contact_distance(const Piece& piece, Vec2 a, Vec2 b) {
  if (piece.ccw.empty()) return segment_point_distance(a, b, piece.center) - piece.radius;
  const Ring& poly = piece.ccw;
  const std::size_t n = poly.size();
  std::vector<Vec2> normals(n);  // inward unit normals (left of each CCW edge)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e = poly[(i + 1) % n] - poly[i];
    normals[i] = (1.0 / length(e)) * Vec2{-e.y, e.x};
  }
  const auto depth = [&](Vec2 p) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) d = std::min(d, dot(normals[i], p - poly[i]));
    return d;
  };
  const Vec2 ab = b - a;
  double deepest = std::max(depth(a), depth(b));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      // dot(n_i, a + t ab - v_i) = dot(n_j, a + t ab - v_j)
      const double slope = dot(normals[i], ab) - dot(normals[j], ab);
      if (slope == 0) continue;
      const double t = (dot(normals[j], a - poly[j]) - dot(normals[i], a - poly[i])) / slope;
      if (t > 0 && t < 1) deepest = std::max(deepest, depth(a + t * ab));
    }
  }
  if (deepest > 0) return -deepest;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i)
    nearest = std::min(nearest, segment_segment_distance(a, b, poly[i], poly[(i + 1) % n]));
  return nearest;
}

}  // namespace

std::vector<Ring> slab_decomposition(std::span<const Ring> rings) {
  struct Edge {
    Vec2 low;   // endpoint with the smaller y
    Vec2 high;  // endpoint with the larger y
  };
  std::vector<Edge> edges;
  std::vector<double> ys;
  for (const Ring& ring : rings) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i];
      const Vec2 b = ring[(i + 1) % ring.size()];
      ys.push_back(a.y);
      if (a.y == b.y) continue;  // horizontal edges bound slabs, never cross one
      edges.push_back(a.y < b.y ? Edge{a, b} : Edge{b, a});
    }
  }
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  std::sort(edges.begin(), edges.end(), [](const Edge& l, const Edge& r) { return l.low.y < r.low.y; });

  // Sweep the slabs bottom-up with the edges spanning the current one. No
  // vertex lies strictly inside a slab, so every edge either spans it or
  // misses it, and the spanning edges (which do not cross) have one left to
  // right order throughout the slab.
  std::vector<Ring> pieces;
  std::vector<Edge> active;
  struct Crossing {
    double x_mid, x_bottom, x_top;
  };
  std::vector<Crossing> crossings;
  std::size_t next_edge = 0;
  for (std::size_t s = 0; s + 1 < ys.size(); ++s) {
    const double y0 = ys[s];
    const double y1 = ys[s + 1];
    std::erase_if(active, [&](const Edge& e) { return e.high.y <= y0; });
    while (next_edge < edges.size() && edges[next_edge].low.y <= y0) active.push_back(edges[next_edge++]);
    crossings.clear();
    const double y_mid = 0.5 * (y0 + y1);
    for (const Edge& e : active) {
      crossings.push_back({x_at(e.low, e.high, y_mid), x_at(e.low, e.high, y0), x_at(e.low, e.high, y1)});
    }
    std::sort(crossings.begin(), crossings.end(),
              [](const Crossing& l, const Crossing& r) { return l.x_mid < r.x_mid; });
    // Even-odd: the region between crossings 2k and 2k+1 is inside.
    for (std::size_t k = 0; k + 1 < crossings.size(); k += 2) {
      const Crossing& left = crossings[k];
      const Crossing& right = crossings[k + 1];
      Ring piece;
      piece.push_back({left.x_bottom, y0});
      if (right.x_bottom != left.x_bottom) piece.push_back({right.x_bottom, y0});
      piece.push_back({right.x_top, y1});
      if (left.x_top != right.x_top) piece.push_back({left.x_top, y1});
      if (piece.size() >= 3) pieces.push_back(std::move(piece));
    }
  }
  return pieces;
}

ClearanceGeometry ClearanceGeometry::from_scene(const Scene& scene) {
  ClearanceGeometry g;
  g.obstacles = scene.obstacles;
  g.boundary = scene.boundary;
  return g;
}

ClearanceGeometry ClearanceGeometry::from_world(const NavWorld& world) {
  ClearanceGeometry g;
  for (const ObstacleId id : world.obstacle_ids()) g.obstacles.push_back(*world.obstacle(id));
  g.boundary = world.boundary();
  return g;
}

struct ClearanceService::Impl {
  ClearanceOptions options;
  std::vector<Piece> pieces;  // pieces[i] is objects[i]'s 2D shape
  std::vector<Shape> shapes;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
  double extent = 1.0;  // largest coordinate magnitude of the geometry (>= 1)
  double prism_height = 2.0;
  // Every point outside this rectangle is blocked (outside the boundary's or
  // the grid's frame, which FCL only models up to a finite margin).
  std::optional<Rect> walkable_limit;
  double frame_margin = 0.0;

  void add(Shape shape, const fcl::Transform3d& pose, Piece piece) {
    auto object = std::make_unique<fcl::CollisionObjectd>(shape, pose);
    object->computeAABB();
    // The object's user data is its index (into pieces).
    object->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(objects.size())));
    pieces.push_back(std::move(piece));
    shapes.push_back(std::move(shape));
    objects.push_back(std::move(object));
  }
  void add_convex(std::span<const Vec2> ring) {
    Ring ccw(ring.begin(), ring.end());
    if (signed_area(ring) < 0) std::reverse(ccw.begin(), ccw.end());
    add(make_prism(ccw, prism_height), fcl::Transform3d::Identity(), Piece{ccw, {}, 0.0});
  }
  void add_region(std::span<const Ring> rings) {
    if (rings.size() == 1 && is_convex(rings[0])) {
      add_convex(rings[0]);
      return;
    }
    for (const Ring& piece : slab_decomposition(rings)) add_convex(piece);
  }
  void add_box(Vec2 lo, Vec2 hi) {
    add(std::make_shared<fcl::Boxd>(hi.x - lo.x, hi.y - lo.y, prism_height),
        translation(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y)),
        Piece{{lo, {hi.x, lo.y}, hi, {lo.x, hi.y}}, {}, 0.0});
  }
  void limit_to(Rect r) {
    if (!walkable_limit) {
      walkable_limit = r;
    } else {
      walkable_limit->lo = {std::max(walkable_limit->lo.x, r.lo.x), std::max(walkable_limit->lo.y, r.lo.y)};
      walkable_limit->hi = {std::min(walkable_limit->hi.x, r.hi.x), std::min(walkable_limit->hi.y, r.hi.y)};
    }
  }
  void add_grid(const GridMap& grid);

  // Signed distance from the segment a-b (a == b: the point) to the blocked
  // region, with the nearest points.
  double segment_distance(Vec2 a, Vec2 b, Vec2* path_point, Vec2* obstacle_point) const;
  static bool distance_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* data,
                                double& bound);
};

void ClearanceService::Impl::add_grid(const GridMap& grid) {
  const double c = grid.cell_size;
  const auto corner = [&](int x, int y) { return Vec2{grid.origin.x + c * x, grid.origin.y + c * y}; };
  // Maximal horizontal runs of blocked cells, stacked into rectangles while
  // the next row has the same run. open[(x0, x1)] = first row of the rectangle.
  std::map<std::pair<int, int>, int> open;
  std::map<std::pair<int, int>, int> still_open;
  for (int y = 0; y <= grid.height; ++y) {
    still_open.clear();
    if (y < grid.height) {
      for (int x = 0; x < grid.width;) {
        if (!grid.is_blocked(x, y)) {
          ++x;
          continue;
        }
        int end = x;
        while (end < grid.width && grid.is_blocked(end, y)) ++end;
        const auto key = std::make_pair(x, end);
        const auto it = open.find(key);
        still_open[key] = it == open.end() ? y : it->second;
        x = end;
      }
    }
    for (const auto& [run, first_row] : open) {
      if (!still_open.contains(run)) add_box(corner(run.first, first_row), corner(run.second, y));
    }
    std::swap(open, still_open);
  }
  // Outside the grid is blocked: four boxes of thickness `frame_margin`.
  const Vec2 lo = corner(0, 0);
  const Vec2 hi = corner(grid.width, grid.height);
  const double m = frame_margin;
  add_box({lo.x - m, lo.y - m}, {hi.x + m, lo.y});
  add_box({lo.x - m, hi.y}, {hi.x + m, hi.y + m});
  add_box({lo.x - m, lo.y}, {lo.x, hi.y});
  add_box({hi.x, lo.y}, {hi.x + m, hi.y});
  limit_to({{lo.x - m, lo.y - m}, {hi.x + m, hi.y + m}});
}

namespace {

struct DistanceQuery {
  const ClearanceService::Impl* service = nullptr;
  const fcl::CollisionObjectd* probe = nullptr;
  Vec2 a, b;  // the segment
  double probe_radius = 0.0;
  fcl::DistanceRequestd request{true, false, 0.0, 0.0, 1e-9, fcl::GST_INDEP};
  double best = std::numeric_limits<double>::infinity();  // least clearance so far
  Vec2 obstacle_point;
};

}  // namespace

// Broadphase callback: the clearance to one candidate object. Separated from
// the probe capsule, FCL's GJK distance plus the probe radius is the answer.
// Within the probe radius (touching or penetrating), FCL's signed distance
// would run EPA on a degenerate contact (Debian's FCL 0.7 asserts there), so
// the exact 2D contact_distance of the object's piece answers instead.
// `bound` is the manager's pruning distance in probe units; kept positive,
// because the manager prunes a subtree unless its box distance is strictly
// below it, and overlapping boxes (distance 0) must be visited while the
// clearance found so far is within the probe radius.
bool ClearanceService::Impl::distance_callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2,
                                               void* data, double& bound) {
  auto& q = *static_cast<DistanceQuery*>(data);
  const fcl::CollisionObjectd* obstacle = o1 == q.probe ? o2 : o1;
  fcl::DistanceResultd result;
  const double d = fcl::distance(obstacle, q.probe, q.request, result);
  double clearance;
  Vec2 obstacle_point;
  if (d > 0) {
    clearance = d + q.probe_radius;
    obstacle_point = {result.nearest_points[0].x(), result.nearest_points[0].y()};
  } else {
    const auto index = reinterpret_cast<std::uintptr_t>(obstacle->getUserData());
    clearance = contact_distance(q.service->pieces[index], q.a, q.b);
    obstacle_point = q.a;  // within the probe radius of the segment; refined by the caller
  }
  if (clearance < q.best) {
    q.best = clearance;
    q.obstacle_point = obstacle_point;
  }
  const double probe_bound = q.best - q.probe_radius;
  bound = probe_bound > 0 ? probe_bound : std::numeric_limits<double>::min();
  return false;
}

double ClearanceService::Impl::segment_distance(Vec2 a, Vec2 b, Vec2* path_point,
                                                Vec2* obstacle_point) const {
  const double probe_radius = options.probe_radius;
  if (walkable_limit) {
    const double outside = std::max(walkable_limit->distance_outside(a), walkable_limit->distance_outside(b));
    if (outside > 0) {
      // Beyond the frame FCL models: deeper than the frame's own margin.
      const Vec2 p = walkable_limit->distance_outside(a) >= walkable_limit->distance_outside(b) ? a : b;
      *path_point = p;
      *obstacle_point = {std::clamp(p.x, walkable_limit->lo.x, walkable_limit->hi.x),
                         std::clamp(p.y, walkable_limit->lo.y, walkable_limit->hi.y)};
      return -(frame_margin + outside);
    }
  }
  const double len = distance(a, b);
  Shape shape;
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  if (len > 0) {
    shape = std::make_shared<fcl::Capsuled>(probe_radius, len);
    const fcl::Vector3d dir((b.x - a.x) / len, (b.y - a.y) / len, 0.0);
    pose.linear() = fcl::Quaterniond::FromTwoVectors(fcl::Vector3d::UnitZ(), dir).toRotationMatrix();
  } else {
    shape = std::make_shared<fcl::Sphered>(probe_radius);
  }
  pose.translation() = fcl::Vector3d(0.5 * (a.x + b.x), 0.5 * (a.y + b.y), 0.0);
  fcl::CollisionObjectd probe(shape, pose);
  probe.computeAABB();
  DistanceQuery q;
  q.service = this;
  q.probe = &probe;
  q.a = a;
  q.b = b;
  q.probe_radius = probe_radius;
  manager.distance(&probe, &q, distance_callback);
  *obstacle_point = q.obstacle_point;
  *path_point = closest_on_segment(a, b, *obstacle_point);
  return q.best;
}

ClearanceService::ClearanceService(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ClearanceService::~ClearanceService() = default;

Status ClearanceService::build(const ClearanceGeometry& geometry, std::unique_ptr<ClearanceService>* out,
                               ClearanceOptions options) {
  if (!(options.probe_radius > 0) || !std::isfinite(options.probe_radius)) {
    return Status::invalid("clearance options: probe_radius must be finite and > 0, got " +
                           std::to_string(options.probe_radius));
  }
  // Validate everything first, and find the extent for the prism height.
  double extent = 1.0;
  const auto widen = [&](std::span<const Vec2> points) {
    for (const Vec2 p : points) extent = std::max({extent, std::abs(p.x), std::abs(p.y)});
  };
  for (std::size_t i = 0; i < geometry.obstacles.size(); ++i) {
    const ObstacleDef& o = geometry.obstacles[i];
    if (Status s = validate_obstacle(o, i); !s) return s;
    if (o.kind == ObstacleDef::Kind::polygon) {
      widen(o.polygon);
    } else {
      extent = std::max({extent, std::abs(o.center.x) + o.radius, std::abs(o.center.y) + o.radius});
    }
  }
  if (geometry.boundary) {
    if (Status s = check_ring(*geometry.boundary, "boundary"); !s) return s;
    widen(*geometry.boundary);
  }
  if (geometry.grid) {
    const GridMap& g = *geometry.grid;
    if (g.width <= 0 || g.height <= 0) {
      return Status::invalid("grid: width and height must be > 0, got " + std::to_string(g.width) + " x " +
                             std::to_string(g.height));
    }
    if (g.blocked.size() != static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height)) {
      return Status::invalid(
          "grid: blocked has " + std::to_string(g.blocked.size()) + " cells, expected width * height = " +
          std::to_string(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height)));
    }
    if (!(g.cell_size > 0) || !std::isfinite(g.cell_size) || !is_valid_coordinate(g.origin.x) ||
        !is_valid_coordinate(g.origin.y)) {
      return Status::invalid("grid: cell_size must be finite and > 0 and the origin finite and in range");
    }
    const Vec2 far{g.origin.x + g.cell_size * g.width, g.origin.y + g.cell_size * g.height};
    if (!is_valid_coordinate(far.x) || !is_valid_coordinate(far.y)) {
      return Status::invalid("grid: its far corner lies beyond the coordinate range");
    }
    const Vec2 corners[] = {g.origin, far};
    widen(corners);
  }

  auto impl = std::make_unique<Impl>();
  impl->options = options;
  impl->extent = extent;
  // Prisms as tall as the scene is wide: flat slivers are worse for GJK/EPA
  // (ECOSYSTEM.md §2.2), and the probe capsule (radius << extent) stays inside
  // their z range, where the 3D distance is the 2D one.
  impl->prism_height = 2.0 * extent;
  impl->frame_margin = extent;
  for (const ObstacleDef& o : geometry.obstacles) {
    if (o.kind == ObstacleDef::Kind::circle) {
      if (o.radius > 0) {
        impl->add(std::make_shared<fcl::Cylinderd>(o.radius, impl->prism_height),
                  translation(o.center.x, o.center.y), Piece{{}, o.center, o.radius});
      }
      continue;  // a zero-radius circle has no interior and blocks nothing
    }
    std::vector<Ring> rings;
    rings.push_back(o.polygon);
    rings.insert(rings.end(), o.holes.begin(), o.holes.end());
    impl->add_region(rings);
  }
  if (geometry.boundary) {
    // The outside of the boundary, within a frame `frame_margin` beyond its box.
    const Rect box = bounds_of(*geometry.boundary);
    const double m = impl->frame_margin;
    const Ring frame{{box.lo.x - m, box.lo.y - m},
                     {box.hi.x + m, box.lo.y - m},
                     {box.hi.x + m, box.hi.y + m},
                     {box.lo.x - m, box.hi.y + m}};
    const Ring rings[] = {frame, *geometry.boundary};
    for (const Ring& piece : slab_decomposition(rings)) impl->add_convex(piece);
    impl->limit_to({frame[0], frame[2]});
  }
  if (geometry.grid) impl->add_grid(*geometry.grid);

  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(impl->objects.size());
  for (const auto& o : impl->objects) raw.push_back(o.get());
  impl->manager.registerObjects(raw);
  impl->manager.setup();
  out->reset(new ClearanceService(std::move(impl)));
  return Status::success();
}

std::size_t ClearanceService::object_count() const { return impl_->objects.size(); }

double ClearanceService::default_tolerance() const { return 1e-5 + 1e-7 * impl_->extent; }

namespace {
Status check_point(Vec2 p, std::size_t index) {
  if (!is_valid_coordinate(p.x) || !is_valid_coordinate(p.y)) {
    return Status::invalid("path point " + std::to_string(index) + " is not finite or beyond |1e9|");
  }
  return Status::success();
}
}  // namespace

Status ClearanceService::point_clearance(Vec2 p, double* out) const { return segment_clearance(p, p, out); }

Status ClearanceService::segment_clearance(Vec2 a, Vec2 b, double* out) const {
  if (Status s = check_point(a, 0); !s) return s;
  if (Status s = check_point(b, 1); !s) return s;
  Vec2 on_path, on_obstacle;
  *out = impl_->objects.empty() ? std::numeric_limits<double>::infinity()
                                : impl_->segment_distance(a, b, &on_path, &on_obstacle);
  return Status::success();
}

Status ClearanceService::path_clearance(std::span<const Vec2> path, PathClearance* out) const {
  if (path.empty()) return Status::invalid("path: empty (a path has at least one point)");
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (Status s = check_point(path[i], i); !s) return s;
  }
  PathClearance result;
  const std::size_t segments = path.size() == 1 ? 1 : path.size() - 1;
  result.segment_clearance.reserve(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec2 a = path[i];
    const Vec2 b = path.size() == 1 ? path[0] : path[i + 1];
    Vec2 on_path, on_obstacle;
    const double d = impl_->objects.empty() ? std::numeric_limits<double>::infinity()
                                            : impl_->segment_distance(a, b, &on_path, &on_obstacle);
    result.segment_clearance.push_back(d);
    if (d < result.min_clearance) {
      result.min_clearance = d;
      result.segment = i;
      result.path_point = on_path;
      result.obstacle_point = on_obstacle;
    }
  }
  *out = std::move(result);
  return Status::success();
}

Status ClearanceService::validate_path(std::span<const Vec2> path, double radius, PathValidation* out,
                                       double tolerance) const {
  if (!(radius >= 0) || !std::isfinite(radius)) {
    return Status::invalid("radius must be finite and >= 0, got " + std::to_string(radius));
  }
  if (tolerance < 0) tolerance = default_tolerance();
  PathValidation v;
  if (Status s = path_clearance(path, &v.clearance); !s) return s;
  for (std::size_t i = 0; i < v.clearance.segment_clearance.size(); ++i) {
    if (v.clearance.segment_clearance[i] < radius - tolerance) {
      v.valid = false;
      v.first_bad_segment = i;
      v.bad_clearance = v.clearance.segment_clearance[i];
      break;
    }
  }
  *out = std::move(v);
  return Status::success();
}

}  // namespace navcore
