// sim.cpp: the headless agent simulation (see sim.h).
#include "sim.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#if NAVCORE_SIM_HAS_FCL
#include "navcore/fcl_clearance.h"
#endif

namespace navcore::sim {
namespace {

Vec2 to_nav(const b2Vec2& v) { return {v.x, v.y}; }
b2Vec2 to_b2(Vec2 v) { return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y)); }

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = dot(d, d);
  const double t = len2 > 0.0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return distance(p, a + t * d);
}

// Even-odd point in ring test.
bool inside_ring(Vec2 p, const Ring& ring) {
  bool in = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
  return values[std::min(k, values.size() - 1)];
}

// The obstacle geometry as flat lists for brute-force distances, each
// polygon with its box so that far ones are skipped cheaply.
struct WallGeometry {
  struct Polygon {
    std::vector<Ring> rings;  // outer ring, then holes
    Bounds box;
  };
  std::vector<Polygon> polygons;
  std::vector<std::pair<Vec2, double>> circles;
  std::optional<Ring> boundary;

  void build(const NavWorld& world) {
    for (const ObstacleId id : world.obstacle_ids()) {
      const ObstacleDef* o = world.obstacle(id);
      if (o->kind == ObstacleDef::Kind::circle) {
        circles.push_back({o->center, o->radius});
        continue;
      }
      Polygon p;
      p.rings.push_back(o->polygon);
      p.rings.insert(p.rings.end(), o->holes.begin(), o->holes.end());
      for (const Vec2& v : o->polygon) p.box.add(v);
      polygons.push_back(std::move(p));
    }
    boundary = world.boundary();
  }

  double distance_to(Vec2 q) const {
    double best = std::numeric_limits<double>::infinity();
    if (boundary) {
      if (!inside_ring(q, *boundary)) return 0.0;
      for (std::size_t i = 0; i < boundary->size(); ++i)
        best = std::min(best,
                        point_segment_distance(q, (*boundary)[i], (*boundary)[(i + 1) % boundary->size()]));
    }
    for (const auto& [c, r] : circles) best = std::min(best, std::max(0.0, distance(q, c) - r));
    for (const Polygon& p : polygons) {
      const double dx = std::max({p.box.lo.x - q.x, 0.0, q.x - p.box.hi.x});
      const double dy = std::max({p.box.lo.y - q.y, 0.0, q.y - p.box.hi.y});
      if (std::hypot(dx, dy) >= best) continue;
      bool inside = false;
      for (const Ring& r : p.rings) inside = inside_ring(q, r) != inside;
      if (inside) return 0.0;
      for (const Ring& r : p.rings)
        for (std::size_t i = 0; i < r.size(); ++i)
          best = std::min(best, point_segment_distance(q, r[i], r[(i + 1) % r.size()]));
    }
    return best;
  }
};

}  // namespace

struct Simulation::Impl {
  SimConfig config;
  b2World world{b2Vec2(0.0f, 0.0f)};
  box2d::RubeScene scene;
  NavWorld nav;
  std::unique_ptr<box2d::Box2DWorldAdapter> adapter;
  std::unique_ptr<QueryService> service;
  RoadmapOptions roadmap_options;
  std::shared_ptr<const Roadmap> roadmap;
  WallGeometry walls;
  Bounds bounds;
  std::vector<Agent> agents;
  std::vector<TickReport> ticks;
  std::mt19937 rng;
  int frame = 0;
  int requests = 0;
  double roadmap_ms = 0.0;
  double min_path_fcl = std::numeric_limits<double>::infinity();
#if NAVCORE_SIM_HAS_FCL
  std::unique_ptr<ClearanceService> fcl;
#endif

  Vec2 random_point() {
    std::uniform_real_distribution<double> ux(bounds.lo.x, bounds.hi.x), uy(bounds.lo.y, bounds.hi.y);
    return {ux(rng), uy(rng)};
  }

  // A free point (for the planning radius) at least `spacing` from `others`.
  std::optional<Vec2> free_point(const std::vector<Vec2>& others, double spacing,
                                 std::optional<Vec2> far_from, double min_far) {
    for (int attempt = 0; attempt < 20000; ++attempt) {
      const Vec2 p = random_point();
      if (roadmap->is_blocked(p)) continue;
      if (far_from && distance(p, *far_from) < min_far) continue;
      bool ok = true;
      for (const Vec2& o : others) ok = ok && distance(p, o) >= spacing;
      if (ok) return p;
    }
    return std::nullopt;
  }

  void request(Agent& a) {
    RequestOptions o;
    o.snap_to_free = true;
    o.roadmap = roadmap_options;
    // A spanner's paths zigzag across open ground: pull them taut.
    o.smooth = roadmap_options.graph.kind == GraphKind::theta || roadmap_options.graph.kind == GraphKind::yao;
    a.request = service->request(to_nav(a.body->GetPosition()), a.goal, o);
    a.phase = Agent::Phase::planning;
    ++requests;
  }

  double remaining(const Agent& a, Vec2 pos) const {
    double r = distance(pos, a.path[a.next]);
    for (std::size_t k = a.next; k + 1 < a.path.size(); ++k) r += distance(a.path[k], a.path[k + 1]);
    return r;
  }

  void take_results() {
    for (Agent& a : agents) {
      if (a.phase != Agent::Phase::planning || a.request.is_null()) continue;
      const StatusCode st = service->status(a.request);
      if (st == StatusCode::in_progress) continue;
      const PathResult* r = service->result(a.request);
      const bool found = st == StatusCode::ok && r && !r->path.empty();
      if (found) {
        a.path = r->path;
        a.next = a.path.size() > 1 ? 1 : 0;
        if (a.planned_length == 0.0) {
          a.planned_length = r->length;
          a.straight_length = distance(r->path.front(), r->path.back());
        }
      }
      service->release(a.request);  // r is invalid from here on
      a.request = RequestId{};
      if (!found) {
        // Unreachable (or blocked) goal: choose another one and ask again.
        std::vector<Vec2> goals;
        for (const Agent& b : agents)
          if (&b != &a) goals.push_back(b.goal);
        if (auto g = free_point(goals, 2.5 * config.radius, std::nullopt, 0.0)) a.goal = *g;
        ++a.replans;
        request(a);
        continue;
      }
#if NAVCORE_SIM_HAS_FCL
      PathClearance c;
      if (fcl && fcl->path_clearance(a.path, &c).is_ok())
        min_path_fcl = std::min(min_path_fcl, c.min_clearance - roadmap_options.radius);
#endif
      a.phase = Agent::Phase::moving;
      a.best_remaining = remaining(a, to_nav(a.body->GetPosition()));
      a.progress_frame = frame;
    }
  }

  void steer(Agent& a) {
    const Vec2 pos = to_nav(a.body->GetPosition());
    const Vec2 vel = to_nav(a.body->GetLinearVelocity());
    Vec2 desired{0.0, 0.0};
    if (a.phase == Agent::Phase::moving) {
      const double waypoint_radius = std::max(config.radius, 0.25);
      while (a.next + 1 < a.path.size() && distance(pos, a.path[a.next]) < waypoint_radius) ++a.next;
      const bool last = a.next + 1 >= a.path.size();
      const Vec2 target = a.path[a.next];
      const double d = distance(pos, target);
      if (last && distance(pos, a.goal) <= config.arrive_fraction * config.radius) {
        a.phase = Agent::Phase::arrived;
        a.arrival_frame = frame;
        a.trail.push_back(pos);
        a.body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
        a.body->SetEnabled(false);  // it leaves the level at its goal
        return;
      }
      // Arrival: full speed until slow_radius from the goal, then proportional.
      const double slow_radius = 1.5;
      const double speed =
          last ? std::min(config.max_speed, config.max_speed * d / slow_radius) : config.max_speed;
      if (d > 1e-9) desired = (speed / d) * (target - pos);
      const double left = remaining(a, pos);
      if (left < a.best_remaining - 0.05) {
        a.best_remaining = left;
        a.progress_frame = frame;
      } else if ((frame - a.progress_frame) * config.dt > config.stuck_seconds) {
        ++a.replans;  // no progress: plan again from here
        request(a);
        return;
      }
    }
    // Separation: a push away from every close neighbour, stronger when closer.
    const double range = 2.0 * config.radius + 0.4;
    for (const Agent& b : agents) {
      if (&b == &a || b.phase == Agent::Phase::arrived) continue;
      const Vec2 diff = pos - to_nav(b.body->GetPosition());
      const double dist = length(diff);
      if (dist >= range || dist < 1e-9) continue;
      desired = desired + (0.8 * config.max_speed * (range - dist) / (range * dist)) * diff;
    }
    if (const double s = length(desired); s > config.max_speed) desired = (config.max_speed / s) * desired;
    Vec2 dv = desired - vel;
    const double max_dv = config.max_accel * config.dt;
    if (const double s = length(dv); s > max_dv) dv = (max_dv / s) * dv;
    a.body->SetLinearVelocity(to_b2(vel + dv));
  }

  void measure() {
    for (Agent& a : agents) {
      if (a.phase == Agent::Phase::arrived) continue;
      const Vec2 pos = to_nav(a.body->GetPosition());
      a.min_clearance = std::min(a.min_clearance, walls.distance_to(pos) - config.radius);
      if (frame % config.trail_every == 0) a.trail.push_back(pos);
#if NAVCORE_SIM_HAS_FCL
      double c;
      if (fcl && config.fcl_every > 0 && frame % config.fcl_every == 0 &&
          fcl->point_clearance(pos, &c).is_ok())
        a.min_fcl_clearance = std::min(a.min_fcl_clearance, c - config.radius);
#endif
    }
  }
};

Simulation::Simulation() : impl_(std::make_unique<Impl>()) {}
Simulation::~Simulation() = default;

Status Simulation::setup(const SimConfig& config) {
  Impl& m = *impl_;
  m.config = config;
  if (config.agents < 1 || config.agents > 1000) return Status::invalid("agents must be in 1..1000");
  if (!(config.radius > 0.0) || !(config.plan_margin >= 0.0)) return Status::invalid("radius must be > 0");
  if (config.max_frames < 1 || !(config.dt > 0.0) || config.trail_every < 1)
    return Status::invalid("frames, dt and trail interval must be positive");
  m.rng.seed(config.seed);
  box2d::RubeLoadOptions load;
  load.apply_gravity = false;  // top-down: agents walk on the floor
  if (Status s = box2d::load_rube_file(config.level, m.world, &m.scene, load); !s) return s;

  box2d::IngestOptions ingest;
  if (const box2d::RubeFixture* b = m.scene.find_fixture("boundary")) ingest.boundary_fixture = b->fixture;
  m.adapter = std::make_unique<box2d::Box2DWorldAdapter>(m.world, m.nav, ingest);
  if (Status s = m.adapter->sync(); !s) return Status::invalid(config.level + ": " + s.message);
  m.bounds = world_bounds(m.nav);
  if (m.bounds.empty()) return Status::invalid(config.level + ": the level has no static obstacles");
  m.walls.build(m.nav);

  // The roadmap is built before the first tick, as a game builds it at level load.
  m.roadmap_options = RoadmapOptions{config.graph, config.radius + config.plan_margin};
  const auto t0 = std::chrono::steady_clock::now();
  if (Status s = m.nav.roadmap(m.roadmap_options, &m.roadmap); !s) return s;
  m.roadmap_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  m.service = std::make_unique<QueryService>(m.nav);
  if (Status s = m.service->prepare(m.roadmap_options); !s) return s;  // its search memory, before any tick
#if NAVCORE_SIM_HAS_FCL
  if (Status s = ClearanceService::build(ClearanceGeometry::from_world(m.nav), &m.fcl); !s) return s;
#endif

  const double diagonal = distance(m.bounds.lo, m.bounds.hi);
  std::vector<Vec2> starts, goals;
  for (int i = 0; i < config.agents; ++i) {
    const auto start = m.free_point(starts, 2.5 * config.radius, std::nullopt, 0.0);
    if (!start)
      return Status::invalid("no free place for agent " + std::to_string(i) + " (too many agents?)");
    const auto goal = m.free_point(goals, 2.5 * config.radius, start, config.min_trip_fraction * diagonal);
    if (!goal) return Status::invalid("no goal far enough for agent " + std::to_string(i));
    starts.push_back(*start);
    goals.push_back(*goal);
  }
  for (int i = 0; i < config.agents; ++i) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = to_b2(starts[static_cast<std::size_t>(i)]);
    bd.fixedRotation = true;
    b2Body* body = m.world.CreateBody(&bd);
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(config.radius);
    b2FixtureDef fd;
    fd.shape = &circle;
    fd.density = 1.0f;
    fd.friction = 0.0f;
    body->CreateFixture(&fd);
    Agent a;
    a.body = body;
    a.start = starts[static_cast<std::size_t>(i)];
    a.goal = goals[static_cast<std::size_t>(i)];
    a.trail.push_back(a.start);
    m.agents.push_back(std::move(a));
  }
  for (Agent& a : m.agents) m.request(a);
  return Status::success();
}

bool Simulation::step() {
  Impl& m = *impl_;
  if (m.frame >= m.config.max_frames) return false;
  m.ticks.push_back(m.service->tick(m.config.budget));
  m.take_results();
  for (Agent& a : m.agents)
    if (a.phase != Agent::Phase::arrived) m.steer(a);
  m.world.Step(static_cast<float>(m.config.dt), 8, 3);
  ++m.frame;
  m.measure();
  return std::any_of(m.agents.begin(), m.agents.end(),
                     [](const Agent& a) { return a.phase != Agent::Phase::arrived; }) &&
         m.frame < m.config.max_frames;
}

void Simulation::run(const std::function<void(const Simulation&)>& after_frame) {
  bool more = true;
  while (more) {
    more = step();
    if (after_frame) after_frame(*this);
  }
}

const SimConfig& Simulation::config() const { return impl_->config; }
int Simulation::frame() const { return impl_->frame; }
const std::vector<Agent>& Simulation::agents() const { return impl_->agents; }
NavWorld& Simulation::nav() { return impl_->nav; }
const NavWorld& Simulation::nav() const { return impl_->nav; }
const QueryService& Simulation::service() const { return *impl_->service; }
const std::vector<TickReport>& Simulation::ticks() const { return impl_->ticks; }
std::shared_ptr<const Roadmap> Simulation::roadmap() const { return impl_->roadmap; }
Bounds Simulation::bounds() const { return impl_->bounds; }
double Simulation::wall_distance(Vec2 p) const { return impl_->walls.distance_to(p); }

SimSummary Simulation::summary() const {
  const Impl& m = *impl_;
  SimSummary s;
  s.agents = static_cast<int>(m.agents.size());
  s.frames = m.frame;
  s.requests = m.requests;
  s.roadmap_build_ms = m.roadmap_ms;
  double ratio_sum = 0.0;
  int ratio_count = 0;
  s.min_agent_clearance = std::numeric_limits<double>::infinity();
  double fcl_min = std::numeric_limits<double>::infinity();
  for (const Agent& a : m.agents) {
    s.arrived += a.phase == Agent::Phase::arrived ? 1 : 0;
    if (a.straight_length > 0.0) {
      ratio_sum += a.planned_length / a.straight_length;
      ++ratio_count;
    }
    s.min_agent_clearance = std::min(s.min_agent_clearance, a.min_clearance);
    fcl_min = std::min(fcl_min, a.min_fcl_clearance);
  }
  s.stuck = s.agents - s.arrived;
  s.mean_path_ratio = ratio_count > 0 ? ratio_sum / ratio_count : 0.0;
  std::vector<double> micros;
  for (const TickReport& t : m.ticks) {
    micros.push_back(t.micros);
    s.tick_max_expansions = std::max(s.tick_max_expansions, t.expansions);
    if (t.micros > m.config.budget.micros) {
      ++s.ticks_over_time_budget;
      if (s.first_overruns.size() < 4)
        s.first_overruns.push_back({static_cast<int>(micros.size()) - 1, t.micros});
    }
  }
  s.tick_p50_us = percentile(micros, 0.50);
  s.tick_p99_us = percentile(micros, 0.99);
  s.tick_max_us = micros.empty() ? 0.0 : *std::max_element(micros.begin(), micros.end());
#if NAVCORE_SIM_HAS_FCL
  s.fcl = m.fcl != nullptr;
  if (s.fcl) {
    s.min_agent_fcl_clearance = fcl_min;
    s.min_path_fcl_clearance = m.min_path_fcl;
  }
#endif
  return s;
}

}  // namespace navcore::sim
