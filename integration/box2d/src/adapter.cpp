// Box2DWorldAdapter: snapshot diffing of a b2World against a NavWorld, and the
// one-shot ingest functions built on it.
#include <box2d/box2d.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "navcore/box2d.h"

namespace navcore::box2d {
namespace {

constexpr std::size_t kNone = static_cast<std::size_t>(-1);

// The exact bits of everything that determines a fixture's navigation
// geometry: body transform and shape data. Floats are compared bit for bit so
// that NaN data does not look changed on every sync.
using Signature = std::vector<std::uint32_t>;

void put(Signature& s, float f) { s.push_back(std::bit_cast<std::uint32_t>(f)); }
void put(Signature& s, const b2Vec2& v) {
  put(s, v.x);
  put(s, v.y);
}

void signature(const b2Fixture& fixture, const b2Transform& xf, Signature& s) {
  s.clear();
  put(s, xf.p);
  put(s, xf.q.s);
  put(s, xf.q.c);
  const b2Shape* shape = fixture.GetShape();
  s.push_back(static_cast<std::uint32_t>(shape->GetType()));
  put(s, shape->m_radius);
  switch (shape->GetType()) {
    case b2Shape::e_polygon: {
      const auto& p = *static_cast<const b2PolygonShape*>(shape);
      s.push_back(static_cast<std::uint32_t>(p.m_count));
      const int n = std::clamp(p.m_count, 0, b2_maxPolygonVertices);
      for (int i = 0; i < n; ++i) put(s, p.m_vertices[i]);
      break;
    }
    case b2Shape::e_circle:
      put(s, static_cast<const b2CircleShape*>(shape)->m_p);
      break;
    case b2Shape::e_edge: {
      const auto& e = *static_cast<const b2EdgeShape*>(shape);
      put(s, e.m_vertex1);
      put(s, e.m_vertex2);
      break;
    }
    case b2Shape::e_chain: {
      const auto& c = *static_cast<const b2ChainShape*>(shape);
      s.push_back(static_cast<std::uint32_t>(c.m_count));
      if (c.m_vertices != nullptr) {
        for (int i = 0; i < c.m_count; ++i) put(s, c.m_vertices[i]);
      }
      // The ghosts decide whether the chain is a loop (is_loop_chain).
      put(s, c.m_prevVertex);
      put(s, c.m_nextVertex);
      break;
    }
    case b2Shape::e_typeCount:
      break;
  }
}

struct Piece {
  int child = -1;
  ObstacleId id;
  std::string name;
};

// One obstacle-making fixture as of the last sync.
struct Record {
  b2Body* body = nullptr;
  b2Fixture* fixture = nullptr;
  bool is_boundary = false;
  Signature sig;
  std::vector<Piece> pieces;
  std::optional<Ring> boundary;  // is_boundary only
};

struct BodyInfo {
  int ordinal = 0;
  int next_fixture = 0;
  struct Number {
    int ordinal = 0;
    std::uint64_t stamp = 0;
  };
  std::unordered_map<const b2Fixture*, Number> fixtures;
  std::uint64_t stamp = 0;
};

}  // namespace

struct Box2DWorldAdapter::Impl {
  b2World* world;
  NavWorld* nav;
  IngestOptions options;
  std::vector<Record> records;  // current world's creation order
  std::unordered_map<const b2Fixture*, std::size_t> by_fixture;
  std::unordered_map<std::uint64_t, std::pair<std::size_t, std::size_t>> by_id;
  std::unordered_map<const b2Body*, BodyInfo> bodies;
  int next_body = 0;
  std::uint64_t stamp = 0;
  bool boundary_owned = false;  // this adapter set the NavWorld's boundary

  // One blocking fixture found by a sync, and what to do with it.
  struct Planned {
    std::size_t record = kNone;  // index into records, or kNone for a new fixture
    bool changed = true;
    b2Body* body = nullptr;
    b2Fixture* fixture = nullptr;
    bool is_boundary = false;
    Signature sig;           // changed only
    FixtureConversion conv;  // changed only
  };
  // Scratch kept between syncs so that an unchanged world costs no allocation.
  std::vector<Planned> plan;
  std::vector<b2Body*> body_list;
  std::vector<b2Fixture*> fixture_list;
  Signature scratch;

  void reindex() {
    by_fixture.clear();
    by_id.clear();
    for (std::size_t r = 0; r < records.size(); ++r) {
      by_fixture[records[r].fixture] = r;
      for (std::size_t p = 0; p < records[r].pieces.size(); ++p) {
        by_id[records[r].pieces[p].id.value] = {r, p};
      }
    }
  }

  void remove_pieces(Record& rec, SyncReport* report) {
    for (const Piece& p : rec.pieces) {
      // The handle may already be gone if the game removed it from the
      // NavWorld itself; that is not an error here.
      if (nav->remove_obstacle(p.id).is_ok() && report != nullptr) ++report->removed;
    }
    rec.pieces.clear();
  }

  void warn(SyncReport* report, const Record& rec, int child, std::string message) {
    if (report != nullptr) report->warnings.push_back({rec.body, rec.fixture, child, std::move(message)});
  }

  // Adds one piece, recording it in rec.
  void add_piece(Record& rec, FixturePiece&& piece, SyncReport* report) {
    std::string name = piece.def.id;
    ObstacleId id;
    Status st = nav->add_obstacle(std::move(piece.def), &id);
    if (!st) {
      warn(report, rec, piece.child, "NavWorld rejected " + name + ": " + st.message);
      return;
    }
    rec.pieces.push_back({piece.child, id, std::move(name)});
    if (report != nullptr) ++report->added;
  }

  // Replaces rec's pieces with the conversion's, moving obstacles whose child
  // index survives (so handles stay valid for a moved body) and adding or
  // removing the rest.
  void apply(Record& rec, FixtureConversion&& conv, SyncReport* report) {
    std::vector<Piece> old = std::move(rec.pieces);
    rec.pieces.clear();
    std::unordered_map<int, std::size_t> old_by_child;
    for (std::size_t i = 0; i < old.size(); ++i) old_by_child.emplace(old[i].child, i);
    std::vector<char> reused(old.size(), 0);
    for (FixturePiece& piece : conv.pieces) {
      const auto it = old_by_child.find(piece.child);
      if (it != old_by_child.end() && !reused[it->second]) {
        Piece& p = old[it->second];
        std::string name = piece.def.id;
        if (nav->move_obstacle(p.id, piece.def).is_ok()) {
          reused[it->second] = 1;
          p.name = std::move(name);
          rec.pieces.push_back(p);
          if (report != nullptr) ++report->moved;
          continue;
        }
      }
      add_piece(rec, std::move(piece), report);
    }
    for (std::size_t i = 0; i < old.size(); ++i) {
      if (!reused[i] && nav->remove_obstacle(old[i].id).is_ok() && report != nullptr) ++report->removed;
    }
    std::sort(rec.pieces.begin(), rec.pieces.end(),
              [](const Piece& a, const Piece& b) { return a.child < b.child; });
    if (report != nullptr) {
      for (IngestWarning& w : conv.warnings) report->warnings.push_back(std::move(w));
    }
    rec.boundary = std::move(conv.boundary);
  }

  BodyInfo& body_info(const b2Body* body) {
    auto [it, inserted] = bodies.try_emplace(body);
    if (inserted) it->second.ordinal = next_body++;
    it->second.stamp = stamp;
    return it->second;
  }

  int fixture_ordinal(BodyInfo& info, const b2Fixture* fixture) {
    auto [it, inserted] = info.fixtures.try_emplace(fixture);
    if (inserted) it->second.ordinal = info.next_fixture++;
    it->second.stamp = stamp;
    return it->second.ordinal;
  }

  Status sync(SyncReport* report);
  void drop_record(std::size_t index, SyncReport* report);
};

Status Box2DWorldAdapter::Impl::sync(SyncReport* report) {
  if (Status st = options.validate(); !st) return st;
  ++stamp;
  plan.clear();
  bool boundary_found = false;
  bool dirty = false;  // anything to apply (else records and indexes stay as they are)

  // Box2D keeps bodies (and each body's fixtures) newest first:
  // b2World::CreateBody and b2Body::CreateFixture push at the list head. Walk
  // them oldest first so numbering and obstacle order follow creation order.
  body_list.clear();
  for (b2Body* b = world->GetBodyList(); b != nullptr; b = b->GetNext()) body_list.push_back(b);
  std::reverse(body_list.begin(), body_list.end());
  for (b2Body* body : body_list) {
    BodyInfo& info = body_info(body);
    const bool eligible = body_counts(*body, options);
    fixture_list.clear();
    for (b2Fixture* f = body->GetFixtureList(); f != nullptr; f = f->GetNext()) fixture_list.push_back(f);
    std::reverse(fixture_list.begin(), fixture_list.end());
    for (b2Fixture* f : fixture_list) {
      const int ordinal = fixture_ordinal(info, f);
      const bool is_boundary = options.boundary_fixture != nullptr && f == options.boundary_fixture;
      boundary_found = boundary_found || is_boundary;
      if (!is_boundary && !(eligible && fixture_blocks(*f, options))) continue;
      Planned p;
      p.body = body;
      p.fixture = f;
      p.is_boundary = is_boundary;
      signature(*f, body->GetTransform(), scratch);
      if (const auto it = by_fixture.find(f); it != by_fixture.end()) {
        p.record = it->second;
        const Record& old = records[p.record];
        p.changed = old.body != body || old.is_boundary != is_boundary || old.sig != scratch;
      }
      if (p.changed) {
        dirty = true;
        p.sig = scratch;
        const std::string name =
            options.id_prefix + "body" + std::to_string(info.ordinal) + "/fixture" + std::to_string(ordinal);
        if (Status st = convert_fixture(*f, options, nav->def(), name, is_boundary, &p.conv); !st) return st;
      }
      plan.push_back(std::move(p));
    }
    // Forget numbers of fixtures that are gone from this body.
    std::erase_if(info.fixtures, [&](const auto& entry) { return entry.second.stamp != stamp; });
  }
  if (options.boundary_fixture != nullptr && !boundary_found) {
    return Status::error(StatusCode::not_found,
                         "IngestOptions::boundary_fixture is not a fixture of the b2World (destroyed?)");
  }
  // Forget numbers of bodies that are gone (a later body at the same address
  // then gets a fresh number).
  std::erase_if(bodies, [&](const auto& entry) { return entry.second.stamp != stamp; });
  // Every planned fixture matched a record and nothing changed: fixtures that
  // stopped blocking (or were destroyed) are the only other change.
  if (!dirty && plan.size() != records.size()) dirty = true;
  const bool boundary_wanted = options.boundary_fixture != nullptr;
  if (!dirty && boundary_wanted == boundary_owned) {
    if (report != nullptr) report->unchanged_fixtures = plan.size();
    return Status::success();
  }

  // Apply. Nothing below fails as a whole: individual rejections are warnings.
  std::vector<char> kept(records.size(), 0);
  std::vector<Record> next;
  next.reserve(plan.size());
  for (Planned& p : plan) {
    Record rec;
    if (p.record != kNone) {
      kept[p.record] = 1;
      rec = std::move(records[p.record]);
    }
    if (!p.changed) {
      if (report != nullptr) ++report->unchanged_fixtures;
    } else {
      rec.body = p.body;
      rec.fixture = p.fixture;
      rec.is_boundary = p.is_boundary;
      rec.sig = std::move(p.sig);
      apply(rec, std::move(p.conv), report);
    }
    next.push_back(std::move(rec));
  }
  for (std::size_t i = 0; i < records.size(); ++i) {
    if (!kept[i]) remove_pieces(records[i], report);
  }
  records = std::move(next);
  plan.clear();
  const Record* boundary = nullptr;
  for (const Record& rec : records) {
    if (rec.is_boundary) boundary = &rec;
  }
  if (boundary != nullptr && boundary->boundary.has_value()) {
    if (!boundary_owned || nav->boundary() != boundary->boundary) {
      Status st = nav->set_boundary(*boundary->boundary);
      if (st.is_ok()) {
        boundary_owned = true;
        if (report != nullptr) report->boundary_changed = true;
      } else if (report != nullptr) {
        report->warnings.push_back(
            {boundary->body, boundary->fixture, -1, "NavWorld rejected the boundary: " + st.message});
      }
    }
  } else if (boundary_owned) {
    nav->clear_boundary();
    boundary_owned = false;
    if (report != nullptr) report->boundary_changed = true;
  }
  reindex();
  return Status::success();
}

void Box2DWorldAdapter::Impl::drop_record(std::size_t index, SyncReport* report) {
  Record& rec = records[index];
  if (rec.is_boundary) {
    if (boundary_owned) nav->clear_boundary();
    boundary_owned = false;
    options.boundary_fixture = nullptr;
  }
  remove_pieces(rec, report);
  records.erase(records.begin() + static_cast<std::ptrdiff_t>(index));
}

Box2DWorldAdapter::Box2DWorldAdapter(b2World& world, NavWorld& nav, IngestOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->world = &world;
  impl_->nav = &nav;
  impl_->options = std::move(options);
}

Box2DWorldAdapter::~Box2DWorldAdapter() = default;
Box2DWorldAdapter::Box2DWorldAdapter(Box2DWorldAdapter&&) noexcept = default;
Box2DWorldAdapter& Box2DWorldAdapter::operator=(Box2DWorldAdapter&&) noexcept = default;

const IngestOptions& Box2DWorldAdapter::options() const { return impl_->options; }

Status Box2DWorldAdapter::sync(SyncReport* report) {
  if (report != nullptr) *report = {};
  return impl_->sync(report);
}

Status Box2DWorldAdapter::clear() {
  for (Record& rec : impl_->records) impl_->remove_pieces(rec, nullptr);
  impl_->records.clear();
  if (impl_->boundary_owned) impl_->nav->clear_boundary();
  impl_->boundary_owned = false;
  impl_->reindex();
  return Status::success();
}

void Box2DWorldAdapter::set_boundary_fixture(const b2Fixture* fixture) {
  impl_->options.boundary_fixture = fixture;
}

Status Box2DWorldAdapter::notify_fixture_destroyed(const b2Fixture* fixture) {
  Impl& m = *impl_;
  if (const auto it = m.by_fixture.find(fixture); it != m.by_fixture.end()) {
    m.drop_record(it->second, nullptr);
    m.reindex();
  }
  if (fixture != nullptr && fixture == m.options.boundary_fixture) m.options.boundary_fixture = nullptr;
  for (auto& [body, info] : m.bodies) info.fixtures.erase(fixture);
  return Status::success();
}

Status Box2DWorldAdapter::notify_body_destroyed(const b2Body* body) {
  Impl& m = *impl_;
  for (std::size_t i = m.records.size(); i-- > 0;) {
    if (m.records[i].body == body) m.drop_record(i, nullptr);
  }
  m.bodies.erase(body);
  m.reindex();
  return Status::success();
}

std::vector<ObstacleSource> Box2DWorldAdapter::sources() const {
  std::vector<ObstacleSource> out;
  for (const Record& rec : impl_->records) {
    for (const Piece& p : rec.pieces) out.push_back({rec.body, rec.fixture, p.child, p.id, p.name});
  }
  return out;
}

std::optional<ObstacleSource> Box2DWorldAdapter::find(ObstacleId id) const {
  const auto it = impl_->by_id.find(id.value);
  if (it == impl_->by_id.end()) return std::nullopt;
  const Record& rec = impl_->records[it->second.first];
  const Piece& p = rec.pieces[it->second.second];
  return ObstacleSource{rec.body, rec.fixture, p.child, p.id, p.name};
}

std::vector<ObstacleId> Box2DWorldAdapter::obstacles_of(const b2Fixture* fixture) const {
  std::vector<ObstacleId> out;
  if (const auto it = impl_->by_fixture.find(fixture); it != impl_->by_fixture.end()) {
    for (const Piece& p : impl_->records[it->second].pieces) out.push_back(p.id);
  }
  return out;
}

std::size_t Box2DWorldAdapter::obstacle_count() const { return impl_->by_id.size(); }

Status ingest(b2World& world, NavWorld& nav, const IngestOptions& options, Ingestion* out) {
  Box2DWorldAdapter adapter(world, nav, options);
  SyncReport report;
  if (Status st = adapter.sync(&report); !st) return st;
  if (out != nullptr) {
    out->obstacles = adapter.sources();
    out->warnings = std::move(report.warnings);
    out->boundary = options.boundary_fixture;
  }
  return Status::success();
}

Status ingest_boundary_loop(NavWorld& nav, b2Fixture& loop, const IngestOptions& options,
                            const std::string& name_stem, Ingestion* out) {
  FixtureConversion conv;
  if (Status st = convert_fixture(loop, options, nav.def(), name_stem, true, &conv); !st) return st;
  if (Status st = nav.set_boundary(*conv.boundary); !st) return st;
  Ingestion result;
  result.boundary = &loop;
  result.warnings = std::move(conv.warnings);
  for (FixturePiece& piece : conv.pieces) {
    std::string name = piece.def.id;
    ObstacleId id;
    if (Status st = nav.add_obstacle(std::move(piece.def), &id); !st) {
      result.warnings.push_back(
          {loop.GetBody(), &loop, piece.child, "NavWorld rejected " + name + ": " + st.message});
      continue;
    }
    result.obstacles.push_back({loop.GetBody(), &loop, piece.child, id, std::move(name)});
  }
  if (out != nullptr) *out = std::move(result);
  return Status::success();
}

}  // namespace navcore::box2d
