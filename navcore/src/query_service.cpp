// query_service.cpp: budgeted, sliced path requests for many agents.
#include "navcore/query_service.h"

#include <algorithm>
#include <chrono>

#include "search.h"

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
};

struct Slot {
  SearchWorkspace workspace;
  detail::SlicedSearch search;
  std::shared_ptr<const Roadmap> roadmap;
  std::uint32_t request = 0;
  bool busy = false;
  bool begun = false;
};

}  // namespace

struct QueryService::Impl {
  NavWorld* world = nullptr;
  QueryServiceDef def;
  std::vector<Request> requests;
  std::vector<std::uint32_t> free_requests;
  std::vector<std::uint32_t> waiting;  // request indices
  std::vector<Slot> slots;
  std::uint64_t ticks = 0;
  std::uint64_t next_sequence = 1;
  std::vector<std::uint32_t> order;  // active slots in service order, reused by every tick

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
  bool before(std::uint32_t a, std::uint32_t b) const {
    const std::int64_t pa = effective(requests[a]), pb = effective(requests[b]);
    if (pa != pb) return pa > pb;
    return requests[a].sequence < requests[b].sequence;
  }
  void complete(Slot& slot, std::uint32_t& finished) {
    Request& r = requests[slot.request];
    r.result = slot.search.take_result();
    r.done = true;
    r.slot = -1;
    slot.busy = false;
    slot.begun = false;
    slot.roadmap.reset();
    ++finished;
    if (r.options.on_done) r.options.on_done(id_of(slot.request), r.result);
  }
  void admit() {
    if (waiting.empty()) return;
    std::stable_sort(waiting.begin(), waiting.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return before(a, b); });
    std::size_t taken = 0;
    for (Slot& s : slots) {
      if (s.busy) continue;
      if (taken == waiting.size()) break;
      const std::uint32_t index = waiting[taken++];
      s.busy = true;
      s.begun = false;
      s.request = index;
      requests[index].slot = static_cast<int>(&s - slots.data());
    }
    waiting.erase(waiting.begin(), waiting.begin() + static_cast<std::ptrdiff_t>(taken));
  }
};

QueryService::QueryService(NavWorld& world, QueryServiceDef def) : impl_(std::make_unique<Impl>()) {
  impl_->world = &world;
  impl_->def = std::move(def);
  impl_->slots.resize(std::max(1u, impl_->def.max_active));
}

QueryService::~QueryService() = default;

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
    r->slot = -1;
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
  auto out_of_time = [&]() { return timed && m.now() - t0 >= budget.micros; };
  std::uint64_t remaining = budget.expansions;
  std::vector<std::uint32_t>& order = m.order;
  bool stop = false;
  while (!stop && remaining > 0) {
    m.admit();
    order.clear();
    for (std::uint32_t k = 0; k < m.slots.size(); ++k) {
      if (m.slots[k].busy) order.push_back(k);
    }
    if (order.empty()) break;
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return m.before(m.slots[a].request, m.slots[b].request);
    });
    // An equal share of what is left for every active search this round.
    const std::uint64_t quantum = std::max<std::uint64_t>(1, remaining / order.size());
    bool progressed = false;
    for (std::uint32_t k : order) {
      if (remaining == 0 || out_of_time()) {
        stop = true;
        break;
      }
      Slot& s = m.slots[k];
      Request& r = m.requests[s.request];
      // (Re)start on the current roadmap: first service, or the world has
      // changed since the search began. One unit of work.
      if (!s.begun || s.roadmap->world_version() != m.world->version()) {
        const Status st = m.world->roadmap(r.options.roadmap, &s.roadmap);
        PathQuery q{r.start, r.goal, r.options.algorithm, r.options.snap_to_free};
        if (!st) {
          s.search = detail::SlicedSearch{};
          r.result = PathResult{};
          r.result.status = st.code;
          r.result.message = st.message;
          r.done = true;
          r.slot = -1;
          s.busy = false;
          s.roadmap.reset();
          ++report.finished;
          if (r.options.on_done) r.options.on_done(m.id_of(s.request), r.result);
          progressed = true;
          continue;
        }
        s.search.begin(*s.roadmap, s.workspace.impl(), q);
        s.begun = true;
        progressed = true;
        if (s.search.finished()) m.complete(s, report.finished);
        continue;
      }
      const std::uint64_t share = std::min(quantum, remaining);
      std::uint64_t used = 0;
      while (used < share && !s.search.finished()) {
        if (timed && used > 0 && out_of_time()) {
          stop = true;
          break;
        }
        used += timed ? s.search.step(1) : s.search.step(share - used);
        if (!timed) break;  // an untimed step ran the whole share (or finished)
      }
      remaining -= used;
      report.expansions += used;
      progressed = progressed || used > 0 || s.search.finished();
      if (s.search.finished()) m.complete(s, report.finished);
    }
    if (!progressed) break;
  }
  ++m.ticks;
  report.micros = m.now() - t0;
  report.pending = static_cast<std::uint32_t>(pending());
  return report;
}

}  // namespace navcore
