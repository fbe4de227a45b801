// query_service.cpp: budgeted, sliced path requests for many agents.
#include "navcore/query_service.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "search.h"
#include "shared_goal.h"

namespace navcore {

namespace {

struct Request {
  std::uint32_t generation = 1;
  bool live = false;
  bool done = false;  // finished or cancelled
  bool cancelled = false;
  Vec2 start, goal;
  RequestOptions options;
  PathResult result;
  std::uint64_t sequence = 0;  // arrival order: the final tie-break
  std::uint64_t since_tick = 0;
  int slot = -1;  // the active slot serving it, or -1 while waiting
  int tree = -1;  // the shared-goal tree serving it, or -1
  bool shares_goal() const { return options.shared_goal && !options.allow_partial; }
};

struct Slot {
  SearchWorkspace workspace;
  detail::SlicedSearch search;
  std::shared_ptr<const Roadmap> roadmap;
  std::shared_ptr<const OffMeshLinks> links;
  std::uint64_t links_version = 0;
  std::uint32_t request = 0;
  bool busy = false;
  bool begun = false;
  // The roadmap and links its last search began on (kept past the search,
  // not kept alive): getting the same ones again built and joined nothing.
  std::weak_ptr<const Roadmap> last_roadmap;
  std::weak_ptr<const OffMeshLinks> last_links;
};

// The two name one object (the same control block, so never a new one that
// reused a freed one's address).
template <class T>
bool same_object(const std::weak_ptr<T>& a, const std::shared_ptr<T>& b) {
  return !a.owner_before(b) && !b.owner_before(a);
}

constexpr std::uint32_t kNoRequest = std::numeric_limits<std::uint32_t>::max();

// A shared-goal tree and the requests it serves.
struct Tree {
  detail::SharedGoalTree tree;
  std::shared_ptr<const Roadmap> roadmap;
  std::shared_ptr<const OffMeshLinks> links;
  std::uint64_t links_version = 0;
  Vec2 goal;
  RoadmapOptions options;
  bool snap = false;
  bool in_use = false;
  bool begun = false;
  std::vector<std::uint32_t> attached;          // pending requests it serves
  std::vector<std::uint32_t> to_join;           // of those, the ones whose start is not joined yet
  std::size_t join_cursor = 0;                  // to_join before it are joined (or cancelled)
  std::vector<std::uint32_t> request_of_start;  // tree start index -> request, or kNoRequest
  std::uint64_t last_used_tick = 0;
  std::weak_ptr<const Roadmap> last_roadmap;  // (as for a slot)
  std::weak_ptr<const OffMeshLinks> last_links;

  bool serves(const Request& r) const {
    return in_use && goal == r.goal && snap == r.options.snap_to_free &&
           options.graph == r.options.roadmap.graph && options.radius == r.options.roadmap.radius &&
           options.method == r.options.roadmap.method;
  }
};

bool same_world(const NavWorld& world, const std::shared_ptr<const Roadmap>& roadmap,
                std::uint64_t links_version) {
  return roadmap && roadmap->world_version() == world.version() && links_version == world.links_version();
}

}  // namespace

// What one kind of indivisible unit of work is expected to cost, so that a
// time-budgeted tick starts it only when it fits in what is left: the largest
// cost measured lately, each older measurement counting for 0.5 % less per
// later one (costs shift as requests and roadmaps change). A measurement over
// twice the estimate counts as twice it: a real rise is believed within a few
// units, a lone outlier (the clock jumping, the thread preempted) is not, and
// could otherwise keep units of its kind waiting for hundreds of ticks. On
// Aurora's Θ_12 roadmap a smoothing then runs longer than expected in 3 % of
// cases, by at most 107 us (docs/query-service.md). Zero until measured: the
// first such unit runs wherever it falls, and its cost is taken as it is.
struct UnitCost {
  double micros = 0.0;
  void note(double measured) {
    if (micros > 0.0) measured = std::min(measured, 2.0 * micros);
    micros = std::max(measured, micros * 0.995);
  }
};

struct QueryService::Impl {
  NavWorld* world = nullptr;
  QueryServiceDef def;
  std::vector<Request> requests;
  std::vector<std::uint32_t> free_requests;
  std::vector<std::uint32_t> waiting;  // request indices
  std::vector<Slot> slots;
  std::vector<Tree> trees;
  std::uint64_t ticks = 0;
  std::uint64_t next_sequence = 1;
  // Jobs (slot k, or tree t as slots.size() + t) in service order, with their
  // ranks, reused by every tick.
  std::vector<std::uint32_t> order;
  struct Rank {
    std::int64_t priority;
    std::uint64_t sequence;
  };
  std::vector<Rank> ranks;
  // The units a tick may put off (tick() says how): joining a request's start
  // and goal (SlicedSearch::begin, or a tree's goal), joining a start to a
  // shared-goal tree, and smoothing a found path.
  UnitCost join_cost, attach_cost, smoothing_cost;

  Request* find(RequestId id) {
    if (id.is_null()) return nullptr;
    const std::uint32_t index = static_cast<std::uint32_t>(id.value & 0xffffffffu) - 1u;
    if (index >= requests.size()) return nullptr;
    Request& r = requests[index];
    if (!r.live || r.generation != static_cast<std::uint32_t>(id.value >> 32)) return nullptr;
    return &r;
  }
  RequestId id_of(std::uint32_t index) const {
    return RequestId{(static_cast<std::uint64_t>(requests[index].generation) << 32) | (index + 1u)};
  }
  double now() const {
    if (def.clock) return def.clock();
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  // Effective priority: the request's own plus one level per ageing_ticks waited.
  std::int64_t effective(const Request& r) const {
    return static_cast<std::int64_t>(r.options.priority) +
           static_cast<std::int64_t>((ticks - r.since_tick) / std::max(1u, def.ageing_ticks));
  }
  Rank rank_of(const Request& r) const { return {effective(r), r.sequence}; }
  static bool rank_before(const Rank& a, const Rank& b) {
    if (a.priority != b.priority) return a.priority > b.priority;
    return a.sequence < b.sequence;
  }
  // A total order (sequences are unique): sorting needs no stability, so no buffer.
  bool before(std::uint32_t a, std::uint32_t b) const {
    return rank_before(rank_of(requests[a]), rank_of(requests[b]));
  }
  // Finishes a request with its result (from a search, a tree or an error).
  void deliver(std::uint32_t index, PathResult result, std::uint32_t& finished) {
    Request& r = requests[index];
    r.result = std::move(result);
    r.done = true;
    r.slot = -1;
    r.tree = -1;
    ++finished;
    if (r.options.on_done) r.options.on_done(id_of(index), r.result);
  }
  void complete(Slot& slot, std::uint32_t& finished) {
    slot.busy = false;
    slot.begun = false;
    slot.roadmap.reset();
    slot.links.reset();
    deliver(slot.request, slot.search.take_result(), finished);
  }
  // A tree for this request: the one serving its goal, else a free record,
  // else the idle tree used longest ago; -1 when every tree is busy elsewhere.
  int tree_for(const Request& r) {
    int free = -1, idle = -1;
    for (std::size_t t = 0; t < trees.size(); ++t) {
      const Tree& tr = trees[t];
      if (tr.serves(r)) return static_cast<int>(t);
      if (!tr.in_use) {
        if (free < 0) free = static_cast<int>(t);
      } else if (tr.attached.empty() &&
                 (idle < 0 || tr.last_used_tick < trees[static_cast<std::size_t>(idle)].last_used_tick)) {
        idle = static_cast<int>(t);
      }
    }
    const int t = free >= 0 ? free : idle;
    if (t < 0) return -1;
    Tree& tr = trees[static_cast<std::size_t>(t)];
    tr.in_use = true;
    tr.begun = false;
    tr.goal = r.goal;
    tr.snap = r.options.snap_to_free;
    tr.options = r.options.roadmap;
    tr.request_of_start.clear();
    tr.to_join.clear();  // only cancelled entries can be left in an idle tree's
    tr.join_cursor = 0;
    return t;
  }
  void admit() {
    if (waiting.empty()) return;
    std::sort(waiting.begin(), waiting.end(), [&](std::uint32_t a, std::uint32_t b) { return before(a, b); });
    std::size_t kept = 0;
    std::size_t next_slot = 0;
    for (std::size_t w = 0; w < waiting.size(); ++w) {
      const std::uint32_t index = waiting[w];
      Request& r = requests[index];
      if (r.shares_goal()) {
        const int t = tree_for(r);
        if (t >= 0) {
          Tree& tr = trees[static_cast<std::size_t>(t)];
          tr.attached.push_back(index);
          tr.to_join.push_back(index);
          r.tree = t;
          continue;
        }
      } else {
        while (next_slot < slots.size() && slots[next_slot].busy) ++next_slot;
        if (next_slot < slots.size()) {
          Slot& s = slots[next_slot];
          s.busy = true;
          s.begun = false;
          s.request = index;
          r.slot = static_cast<int>(next_slot);
          continue;
        }
      }
      waiting[kept++] = index;  // no room yet: waits, in order
    }
    waiting.resize(kept);
  }
  // The job's rank: a slot's request's, a tree's best attached request's.
  Rank job_rank(std::uint32_t job) const {
    if (job < slots.size()) return rank_of(requests[slots[job].request]);
    const Tree& tr = trees[job - slots.size()];
    Rank best = rank_of(requests[tr.attached.front()]);
    for (std::uint32_t index : tr.attached) {
      const Rank r = rank_of(requests[index]);
      if (rank_before(r, best)) best = r;
    }
    return best;
  }
  void forget_in_tree(Tree& tr, std::uint32_t index) {
    auto drop = [index](std::vector<std::uint32_t>& v) {
      v.erase(std::remove(v.begin(), v.end(), index), v.end());
    };
    drop(tr.attached);
    std::replace(tr.to_join.begin(), tr.to_join.end(), index, kNoRequest);
    std::replace(tr.request_of_start.begin(), tr.request_of_start.end(), index, kNoRequest);
  }
  // Gets a slot's or tree's roadmap and links for `options` (the world
  // builds the roadmap, or joins the links to it, if it has none yet).
  // `reused`: they are the objects the holder got last time, so that nothing
  // was built or joined (that would not be a join's cost).
  template <class Holder>
  Status fetch(Holder& h, const RoadmapOptions& options, bool& reused) {
    Status st = world->roadmap(options, &h.roadmap);
    if (st) st = world->offmesh_links(h.roadmap, &h.links);
    reused = same_object(h.last_roadmap, h.roadmap) && same_object(h.last_links, h.links);
    h.last_roadmap = h.roadmap;
    h.last_links = h.links;
    return st;
  }
  // Hands the tree's settled starts to their requests, one unit of work
  // each (reading its path, and smoothing it if asked), while `may_work`
  // allows, and for a path to smooth `may_smooth` too; `ran` is told of each.
  template <class MayWork, class MaySmooth, class Ran>
  void deliver_settled(Tree& tr, std::uint32_t& finished, MayWork&& may_work, MaySmooth&& may_smooth,
                       Ran&& ran) {
    std::uint32_t k;
    while (tr.tree.has_settled()) {
      const std::uint32_t index = tr.request_of_start[tr.tree.peek_settled()];
      if (index == kNoRequest) {  // cancelled meanwhile
        tr.tree.next_settled(&k);
        continue;
      }
      const bool smooth = requests[index].options.smooth;
      if (!may_work() || (smooth && tr.tree.path_bends(tr.tree.peek_settled()) && !may_smooth())) break;
      tr.tree.next_settled(&k);
      tr.request_of_start[k] = kNoRequest;
      tr.attached.erase(std::find(tr.attached.begin(), tr.attached.end(), index));
      deliver(index, tr.tree.take_result(k, smooth), finished);
      ran();
    }
    // A long-lived tree keeps a record per start it ever served: once idle
    // with many, it is grown afresh on its next use, which starts the records
    // over (in the blocks they had).
    constexpr std::size_t kStartsKept = 4096;
    if (tr.attached.empty() && tr.tree.start_count() > kStartsKept) tr.begun = false;
  }
};

QueryService::QueryService(NavWorld& world, QueryServiceDef def) : impl_(std::make_unique<Impl>()) {
  impl_->world = &world;
  impl_->def = std::move(def);
  impl_->slots.resize(std::max(1u, impl_->def.max_active));
  impl_->trees.resize(std::max(1u, impl_->def.max_shared_goals));
}

QueryService::~QueryService() = default;

Status QueryService::prepare(const RoadmapOptions& options) {
  Impl& m = *impl_;
  std::shared_ptr<const Roadmap> roadmap;
  Status st = m.world->roadmap(options, &roadmap);
  std::shared_ptr<const OffMeshLinks> links;
  if (st) st = m.world->offmesh_links(roadmap, &links);
  if (!st) return st;
  for (Slot& s : m.slots) s.workspace.reserve(*roadmap, links.get());
  // A crowd of this many attaches to a prepared tree without allocating.
  constexpr std::size_t kPreparedCrowd = 256;
  for (Tree& t : m.trees) {
    t.tree.reserve(*roadmap, links.get(), kPreparedCrowd);
    t.attached.reserve(kPreparedCrowd);
    t.to_join.reserve(kPreparedCrowd);
    t.request_of_start.reserve(kPreparedCrowd);
  }
  m.order.reserve(m.slots.size() + m.trees.size());
  m.ranks.resize(m.slots.size() + m.trees.size());
  return Status::success();
}

RequestId QueryService::request(Vec2 start, Vec2 goal, RequestOptions options) {
  Impl& m = *impl_;
  std::uint32_t index;
  if (!m.free_requests.empty()) {
    index = m.free_requests.back();
    m.free_requests.pop_back();
  } else {
    index = static_cast<std::uint32_t>(m.requests.size());
    m.requests.emplace_back();
  }
  Request& r = m.requests[index];
  const std::uint32_t generation = r.generation;
  r = Request{};
  r.generation = generation;
  r.live = true;
  r.start = start;
  r.goal = goal;
  r.options = std::move(options);
  r.sequence = m.next_sequence++;
  r.since_tick = m.ticks;
  m.waiting.push_back(index);
  return m.id_of(index);
}

StatusCode QueryService::status(RequestId id) const {
  const Request* r = impl_->find(id);
  if (!r) return StatusCode::not_found;
  if (r->cancelled) return StatusCode::cancelled;
  if (!r->done) return StatusCode::in_progress;
  return r->result.status;
}

const PathResult* QueryService::result(RequestId id) const {
  const Request* r = impl_->find(id);
  return r && r->done && !r->cancelled ? &r->result : nullptr;
}

Status QueryService::cancel(RequestId id) {
  Impl& m = *impl_;
  Request* r = m.find(id);
  if (!r) return Status::error(StatusCode::not_found, "request " + std::to_string(id.value) + " is not live");
  if (r->done) return Status::success();
  const auto index = static_cast<std::uint32_t>(r - m.requests.data());
  if (r->slot >= 0) {
    Slot& s = m.slots[static_cast<std::size_t>(r->slot)];
    s.busy = false;
    s.begun = false;
    s.roadmap.reset();
    s.links.reset();
    r->slot = -1;
  } else if (r->tree >= 0) {
    m.forget_in_tree(m.trees[static_cast<std::size_t>(r->tree)], index);
    r->tree = -1;
  } else {
    m.waiting.erase(std::remove(m.waiting.begin(), m.waiting.end(), index), m.waiting.end());
  }
  r->done = true;
  r->cancelled = true;
  r->result = PathResult{};
  r->result.status = StatusCode::cancelled;
  return Status::success();
}

Status QueryService::release(RequestId id) {
  Impl& m = *impl_;
  Request* r = m.find(id);
  if (!r) return Status::error(StatusCode::not_found, "request " + std::to_string(id.value) + " is not live");
  if (!r->done) cancel(id);
  r->live = false;
  ++r->generation;  // the handle stays invalid for ever
  r->result = PathResult{};
  m.free_requests.push_back(static_cast<std::uint32_t>(r - m.requests.data()));
  return Status::success();
}

Status QueryService::set_priority(RequestId id, int priority) {
  Request* r = impl_->find(id);
  if (!r) return Status::error(StatusCode::not_found, "request " + std::to_string(id.value) + " is not live");
  r->options.priority = priority;
  return Status::success();
}

std::size_t QueryService::pending() const {
  std::size_t n = 0;
  for (const Request& r : impl_->requests) n += (r.live && !r.done) ? 1 : 0;
  return n;
}

std::vector<PendingRequestView> QueryService::pending_requests() const {
  const Impl& m = *impl_;
  std::vector<PendingRequestView> out;
  for (std::uint32_t i = 0; i < m.requests.size(); ++i) {
    const Request& r = m.requests[i];
    if (!r.live || r.done) continue;
    PendingRequestView v;
    v.id = m.id_of(i);
    v.start = r.start;
    v.goal = r.goal;
    v.active = r.slot >= 0;
    if (v.active) {
      const Slot& s = m.slots[static_cast<std::size_t>(r.slot)];
      v.expanded = s.begun ? s.search.expanded() : 0;
    }
    out.push_back(v);
  }
  return out;
}

TickReport QueryService::tick(const TickBudget& budget) {
  Impl& m = *impl_;
  TickReport report;
  const double t0 = m.now();
  const bool timed = budget.micros < std::numeric_limits<double>::infinity();
  // Under a time budget every unit of work is preceded by a clock reading.
  // A large unit (UnitCost) is measured from the reading before it to the
  // next one, so measuring reads the clock no more often.
  double last_reading = t0;
  UnitCost* measuring = nullptr;
  double measured_from = 0.0;
  auto read_clock = [&] {
    last_reading = m.now();
    if (measuring) {
      measuring->note(last_reading - measured_from);
      measuring = nullptr;
    }
    return last_reading;
  };
  auto out_of_time = [&]() { return timed && read_clock() - t0 >= budget.micros; };
  std::uint64_t remaining = budget.expansions;
  bool stop = false;
  bool tick_worked = false;  // some unit of work has run in this tick
  // Under a time budget the clock is read before every unit of work but the
  // first of a job's turn (the turn itself starts after a reading): `worked`
  // says whether the turn has done one yet.
  auto may_work = [&](bool& worked) {
    if (worked && out_of_time()) {
      stop = true;
      return false;
    }
    worked = true;
    return true;
  };
  // Whether a large unit of the kind `cost` measures may start now (just
  // after a reading). Under a time budget it
  // waits when it would end past the budget, unless the tick has done
  // nothing yet: every tick makes progress, and a unit larger than the
  // budget runs first in a tick. The job's turn then ends; cheaper work of
  // other jobs may still use the time left. A unit that starts is measured.
  auto may_start = [&](UnitCost& cost) {
    if (!timed) return true;
    if (tick_worked && last_reading - t0 + cost.micros > budget.micros) return false;
    measuring = &cost;
    measured_from = last_reading;
    return true;
  };
  // Spends up to `share` expansions on one job: one at a time under a time
  // budget, in one call otherwise. `may_start_next` says whether the next
  // unit may start (see may_start) once the clock allows work.
  auto expand = [&](auto&& step, auto&& has_work, auto&& may_start_next, std::uint64_t share, bool& worked) {
    std::uint64_t used = 0;
    while (used < share && has_work()) {
      if (timed && (!may_work(worked) || !may_start_next())) break;
      tick_worked = true;
      used += step(timed ? 1 : share - used);
      if (!timed) break;  // an untimed step ran the whole share (or ran out of work)
    }
    remaining -= used;
    report.expansions += used;
    return used;
  };
  // A failed roadmap or link join answers the request with its status.
  auto failure = [](const Status& st) {
    PathResult r;
    r.status = st.code;
    r.message = st.message;
    return r;
  };
  std::vector<std::uint32_t>& order = m.order;
  m.ranks.resize(m.slots.size() + m.trees.size());
  while (!stop && remaining > 0) {
    // (A large unit that ended the last round is measured before admitting
    // and ordering, which are not its cost.)
    if (measuring) read_clock();
    m.admit();
    order.clear();
    for (std::uint32_t k = 0; k < m.slots.size(); ++k) {
      if (m.slots[k].busy) order.push_back(k);
    }
    for (std::uint32_t t = 0; t < m.trees.size(); ++t) {
      if (m.trees[t].in_use && !m.trees[t].attached.empty())
        order.push_back(static_cast<std::uint32_t>(m.slots.size()) + t);
    }
    if (order.empty()) break;
    for (std::uint32_t job : order) m.ranks[job] = m.job_rank(job);
    std::sort(order.begin(), order.end(),
              [&](std::uint32_t a, std::uint32_t b) { return Impl::rank_before(m.ranks[a], m.ranks[b]); });
    // An equal share of what is left for every active job this round.
    const std::uint64_t quantum = std::max<std::uint64_t>(1, remaining / order.size());
    bool progressed = false;
    for (std::uint32_t job : order) {
      if (remaining == 0 || out_of_time()) {
        stop = true;
        break;
      }
      if (job < m.slots.size()) {
        Slot& s = m.slots[job];
        Request& r = m.requests[s.request];
        // (Re)start on the current roadmap and links: first service, or the
        // world has changed since the search began. One unit of work.
        if (!s.begun || !same_world(*m.world, s.roadmap, s.links_version)) {
          if (!may_start(m.join_cost)) continue;  // joins in a later tick
          tick_worked = true;
          bool reused = false;
          Status st = m.fetch(s, r.options.roadmap, reused);
          if (!reused) measuring = nullptr;
          progressed = true;
          if (!st) {
            s.search = detail::SlicedSearch{};
            s.busy = false;
            s.begun = false;
            s.roadmap.reset();
            s.links.reset();
            m.deliver(s.request, failure(st), report.finished);
            continue;
          }
          s.links_version = m.world->links_version();
          PathQuery q{r.start, r.goal, r.options.algorithm, r.options.snap_to_free};
          q.allow_partial = r.options.allow_partial;
          q.max_expansions = r.options.max_expansions;
          q.smooth = r.options.smooth;
          s.search.begin(*s.roadmap, s.workspace.impl(), q, s.links.get());
          s.begun = true;
          if (s.search.finished()) m.complete(s, report.finished);
          continue;
        }
        bool worked = false;
        // Under a time budget the search pauses once found, before its
        // smoothing, which then waits like a join.
        const std::uint64_t used = expand(
            [&](std::uint64_t n) { return s.search.step(n, timed); }, [&] { return !s.search.finished(); },
            [&] { return !s.search.smoothing_next() || may_start(m.smoothing_cost); },
            std::min(quantum, remaining), worked);
        progressed = progressed || used > 0 || s.search.finished();
        if (s.search.finished()) m.complete(s, report.finished);
        continue;
      }
      Tree& tr = m.trees[job - m.slots.size()];
      tr.last_used_tick = m.ticks;
      if (!tr.begun || !same_world(*m.world, tr.roadmap, tr.links_version)) {
        // (Re)grow the tree on the current roadmap; every pending start joins again.
        if (!may_start(m.join_cost)) continue;  // joins its goal in a later tick
        tick_worked = true;
        bool reused = false;
        Status st = m.fetch(tr, tr.options, reused);
        if (!reused) measuring = nullptr;
        progressed = true;
        if (!st) {
          const std::vector<std::uint32_t> failed = std::move(tr.attached);
          tr.attached.clear();
          tr.to_join.clear();
          tr.in_use = false;
          tr.roadmap.reset();
          tr.links.reset();
          for (std::uint32_t index : failed) m.deliver(index, failure(st), report.finished);
          continue;
        }
        tr.links_version = m.world->links_version();
        tr.tree.begin(*tr.roadmap, tr.links.get(), tr.goal, tr.snap);
        tr.request_of_start.clear();
        tr.to_join = tr.attached;
        tr.join_cursor = 0;
        tr.begun = true;
        continue;
      }
      // Hand out what is settled first, then join waiting starts (one unit
      // of work each), grow, and hand out again. (First: a path waiting for
      // room to be smoothed is then the first unit of the turn, so it runs
      // in a tick that the tree begins, rather than behind attaches forever.)
      const std::uint32_t before = report.finished;
      bool worked = false;
      auto deliver = [&] {
        m.deliver_settled(
            tr, report.finished, [&] { return may_work(worked); },
            [&] { return may_start(m.smoothing_cost); }, [&] { tick_worked = true; });
      };
      deliver();
      bool joined = false;
      while (!stop && tr.join_cursor < tr.to_join.size()) {
        if (tr.to_join[tr.join_cursor] == kNoRequest) {  // cancelled
          ++tr.join_cursor;
          continue;
        }
        if (!may_work(worked) || !may_start(m.attach_cost)) break;
        tick_worked = true;
        const std::uint32_t index = tr.to_join[tr.join_cursor++];
        const Request& r = m.requests[index];
        const std::uint32_t k = tr.tree.attach(r.start, r.options.snap_to_free);
        if (tr.request_of_start.size() <= k) tr.request_of_start.resize(k + 1, kNoRequest);
        tr.request_of_start[k] = index;
        joined = true;
      }
      if (tr.join_cursor == tr.to_join.size()) {
        tr.to_join.clear();
        tr.join_cursor = 0;
      }
      progressed = progressed || joined;
      if (!stop) {
        const std::uint64_t used =
            expand([&](std::uint64_t n) { return tr.tree.step(n); }, [&] { return tr.tree.needs_work(); },
                   [] { return true; }, std::min(quantum, remaining), worked);
        progressed = progressed || used > 0;
      }
      if (!stop) deliver();
      progressed = progressed || report.finished != before;
    }
    if (!progressed) break;
  }
  ++m.ticks;
  report.micros = read_clock() - t0;
  report.pending = static_cast<std::uint32_t>(pending());
  return report;
}

}  // namespace navcore
