// movingai_bench.cpp: see movingai_bench.h.
#include "movingai_bench.h"

#include <time.h>

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "navcore/io/movingai.h"
#include "search.h"  // detail::SlicedSearch: the join / search split (navcore/src)

namespace navcore::movingai_bench {

// ---------------------------------------------------------------- timing

double cpu_micros_now() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double timer_overhead_us() {
  std::vector<double> v;
  for (int i = 0; i < 1001; ++i) {
    const double t0 = monotonic_micros_now();
    v.push_back(monotonic_micros_now() - t0);
  }
  return percentile(std::move(v), 0.5);
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

// ---------------------------------------------------------------- input

namespace {

/// Reads reference/polyanya-lengths/NAME.csv ("index;polyanya_length;scen_octile").
Status load_reference(const std::string& path, std::vector<double>* out) {
  std::ifstream in(path);
  if (!in) return Status::invalid(path + ": cannot open");
  std::string line;
  std::getline(in, line);  // header
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::size_t a = line.find(';');
    const std::size_t b = line.find(';', a + 1);
    if (a == std::string::npos) return Status::invalid(path + ":" + std::to_string(line_number) + ": no ';'");
    std::size_t index = 0;
    double length = 0;
    try {
      index = std::stoul(line.substr(0, a));
      length = std::stod(line.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1));
    } catch (const std::exception&) {
      return Status::invalid(path + ":" + std::to_string(line_number) + ": not an index and a length");
    }
    if (index > (1u << 24))
      return Status::invalid(path + ":" + std::to_string(line_number) + ": index too large");
    if (out->size() <= index) out->resize(index + 1, -1.0);
    (*out)[index] = length;
  }
  return Status::success();
}

}  // namespace

Status load_map_case(const std::string& dir, const std::string& map, std::size_t max_queries, MapCase* out) {
  out->name = map.substr(map.find('/') + 1);
  const std::string path = dir + "/" + map + ".map";
  if (Status st = io::load_movingai_map(path, &out->grid); !st) return st;
  std::vector<io::Scenario> scen;
  if (Status st = io::load_movingai_scen(path + ".scen", &scen); !st) return st;
  const std::string ref_path = dir + "/reference/polyanya-lengths/" + out->name + ".csv";
  std::vector<double> ref;
  if (Status st = load_reference(ref_path, &ref); !st) return st;
  if (ref.size() < scen.size()) {
    return Status::invalid(ref_path + ": " + std::to_string(ref.size()) + " lengths for " +
                           std::to_string(scen.size()) + " scenarios");
  }
  out->queries.clear();
  for (std::size_t i = 0; i < scen.size() && i < max_queries; ++i) {
    out->queries.push_back({io::scenario_start(scen[i], true), io::scenario_goal(scen[i], true), ref[i]});
  }
  return Status::success();
}

bool known_reference_not_optimal(const std::string& map, std::size_t index) {
  static const std::set<std::size_t> orz100d{373, 1996, 2211, 2216};
  return map == "orz100d" && orz100d.count(index) != 0;
}

// ---------------------------------------------------------------- navcore systems

Status parse_navcore_system(const std::string& name, GraphSpec* graph) {
  if (name == "navcore" || name == "visibility") {
    *graph = GraphSpec{};
    return Status::success();
  }
  if (name.rfind("theta:", 0) != 0) return Status::invalid("system \"" + name + "\" is not a navcore system");
  return parse_graph_spec(name, graph);
}

bool is_navcore_system(const std::string& name) {
  GraphSpec spec;
  return parse_navcore_system(name, &spec).is_ok();
}

namespace {

/// The system's name in tables and CSV: the visibility graph is "navcore"
/// (the name earlier runs used), the spanners their graph spec.
std::string system_name(const GraphSpec& graph) {
  return graph.kind == GraphKind::visibility ? "navcore" : to_string(graph);
}

/// Fills status and lengths of an outcome from a result.
void take_lengths(const PathResult& res, bool smoothed, Outcome* o) {
  o->status = to_string(res.status);
  o->length = smoothed ? res.unsmoothed_length : res.length;
  if (smoothed) o->smoothed_length = res.length;
}

}  // namespace

Status run_navcore(const GridMap& grid, const std::vector<Query>& queries, const GraphSpec& graph,
                   unsigned threads, unsigned passes, SystemRun* out) {
  passes = std::max(1u, passes);
  SystemRun& r = *out;
  r = SystemRun{};
  r.system = system_name(graph);
  WorldDef def;
  def.build_threads = threads;
  NavWorld world(def);
  RoadmapOptions options;
  options.graph = graph;
  std::shared_ptr<const Roadmap> rm;
  const Stopwatch watch;
  Status st = world.set_grid(grid);
  if (st) st = world.roadmap(options, &rm);
  r.prep_cpu_ms = watch.cpu_us() / 1000.0;
  r.prep_wall_ms = watch.wall_us() / 1000.0;
  if (!st) return st;
  r.built = true;
  const Roadmap::Stats& s = rm->stats();
  r.memory_bytes = s.memory_bytes;
  r.size = std::to_string(s.nodes) + " nodes, " + std::to_string(s.edges) + " edges";

  // Spanner paths are smoothed, as a game would use them; the visibility
  // graph's are taut already.
  const bool smooth = uses_cones(graph.kind);
  SearchWorkspace ws;
  r.outcomes.reserve(queries.size());
  // Each pass runs every query once; a query keeps its least time over the
  // passes (the machine's slow phases then miss most of them), and every
  // later pass must give the first one's result.
  const Stopwatch passes_watch;
  for (unsigned pass = 0; pass < passes; ++pass) {
    for (std::size_t i = 0; i < queries.size(); ++i) {
      PathQuery pq{queries[i].start, queries[i].goal};
      pq.smooth = smooth;
      const double t0 = monotonic_micros_now();
      const PathResult res = find_path(*rm, ws, pq);
      Outcome o;
      o.us = monotonic_micros_now() - t0;
      take_lengths(res, smooth, &o);
      if (pass == 0) {
        r.outcomes.push_back(std::move(o));
        continue;
      }
      Outcome& first = r.outcomes[i];
      if (o.status != first.status || o.length != first.length ||
          (smooth && o.smoothed_length != first.smoothed_length))  // (unsmoothed: NaN, never equal)
        ++r.split_mismatches;
      first.us = std::min(first.us, o.us);
    }
  }
  r.cpu_per_wall = passes_watch.cpu_us() / passes_watch.wall_us();

  // The same queries again, begin() (checks, point location, start and goal
  // joins) and the step() loop (A*, path reading, smoothing) timed apart with
  // one clock read between them. find_path is exactly this loop, so the
  // results must be equal to the last bit.
  for (std::size_t k = 0; k < passes * queries.size(); ++k) {
    const std::size_t i = k % queries.size();
    PathQuery pq{queries[i].start, queries[i].goal};
    pq.smooth = smooth;
    detail::SlicedSearch search;
    const double t0 = monotonic_micros_now();
    search.begin(*rm, ws.impl(), pq);
    const double t1 = monotonic_micros_now();
    while (!search.finished()) search.step(std::numeric_limits<std::uint64_t>::max());
    const double t2 = monotonic_micros_now();
    Outcome& o = r.outcomes[i];
    o.join_us = k < queries.size() ? t1 - t0 : std::min(o.join_us, t1 - t0);
    o.search_us = k < queries.size() ? t2 - t1 : std::min(o.search_us, t2 - t1);
    Outcome sliced;
    take_lengths(search.result(), smooth, &sliced);
    const bool same_smoothed = !smooth || sliced.smoothed_length == o.smoothed_length;
    if (sliced.status != o.status || sliced.length != o.length || !same_smoothed) ++r.split_mismatches;
  }

  // Spanners: the query once more without smoothing, to show what smoothing
  // costs. The roadmap path is the same one.
  for (std::size_t k = 0; smooth && k < passes * queries.size(); ++k) {
    const std::size_t i = k % queries.size();
    const PathQuery pq{queries[i].start, queries[i].goal};
    const double t0 = monotonic_micros_now();
    const PathResult res = find_path(*rm, ws, pq);
    const double raw = monotonic_micros_now() - t0;
    Outcome& o = r.outcomes[i];
    o.raw_us = k < queries.size() ? raw : std::min(o.raw_us, raw);
    if (to_string(res.status) != o.status || res.length != o.length) ++r.split_mismatches;
  }
  return Status::success();
}

Status parse_systems(const std::string& list, std::vector<GraphSpec>* navcore,
                     std::vector<std::string>* others) {
  for (const std::string& name : split_list(list)) {
    GraphSpec spec;
    if (is_navcore_system(name)) {
      if (Status st = parse_navcore_system(name, &spec); !st) return st;
      navcore->push_back(spec);
    } else if (name.rfind("theta:", 0) == 0) {
      return parse_navcore_system(name, &spec);  // the graph spec's own message
    } else {
      others->push_back(name);
    }
  }
  return Status::success();
}

void run_navcore_systems(const MapCase& map, const std::vector<GraphSpec>& systems, unsigned threads,
                         unsigned passes, std::FILE* log, std::vector<SystemRun>* runs) {
  for (const GraphSpec& spec : systems) {
    SystemRun r;
    const Status st = run_navcore(map.grid, map.queries, spec, threads, passes, &r);
    if (!st) r.note = st.message;
    if (log && st) std::fprintf(log, "  %s: %s, %.1f ms\n", r.system.c_str(), r.size.c_str(), r.prep_wall_ms);
    if (log && !st) std::fprintf(log, "  %s: %s\n", r.system.c_str(), st.message.c_str());
    runs->push_back(std::move(r));
  }
}

std::vector<std::string> record_map(Report& report, std::ostream* csv, const MapCase& map,
                                    const std::vector<SystemRun>& runs) {
  std::vector<std::string> problems;
  for (const SystemRun& r : runs) {
    const Summary s = report.add(map.name, r, map.queries);
    if (csv) write_csv_rows(*csv, map.name, r, map.queries);
    const std::string what = map.name + " " + r.system + ": ";
    // Any system's later timing passes (--passes) must repeat the first.
    if (!is_navcore_system(r.system)) {
      if (r.split_mismatches != 0)
        problems.push_back(what + std::to_string(r.split_mismatches) + " later passes differ from the first");
      continue;
    }
    if (!r.built) problems.push_back(what + "no roadmap: " + r.note);
    if (r.split_mismatches != 0)
      problems.push_back(what + std::to_string(r.split_mismatches) +
                         " sliced or unsmoothed runs differ from find_path");
    if (r.system == "navcore" && r.built && s.found != r.outcomes.size())
      problems.push_back(what + std::to_string(r.outcomes.size() - s.found) + " queries not found");
    if (r.system == "navcore" && s.differ != 0)
      problems.push_back(what + std::to_string(s.differ) +
                         " lengths differ from the reference by more than 1e-6");
  }
  return problems;
}

// ---------------------------------------------------------------- report

Summary summarize(const std::string& map, const SystemRun& run, const std::vector<Query>& queries) {
  Summary s;
  std::vector<double> times, join, search, raw_times, ratios, smoothed;
  std::vector<std::pair<std::string, std::size_t>> fails;
  for (std::size_t i = 0; i < run.outcomes.size(); ++i) {
    const Outcome& o = run.outcomes[i];
    times.push_back(o.us);
    if (!std::isnan(o.join_us)) join.push_back(o.join_us);
    if (!std::isnan(o.search_us)) search.push_back(o.search_us);
    if (!std::isnan(o.raw_us)) raw_times.push_back(o.raw_us);
    if (o.status != "found") {
      auto it = std::find_if(fails.begin(), fails.end(), [&](const auto& f) { return f.first == o.status; });
      if (it == fails.end())
        fails.emplace_back(o.status, 1);
      else
        ++it->second;
      continue;
    }
    ++s.found;
    const double ref = queries[i].reference;
    auto ratio = [ref](double length) { return ref > 0 ? length / ref : (length == 0 ? 1.0 : INFINITY); };
    ratios.push_back(ratio(o.length));
    if (!std::isnan(o.smoothed_length)) smoothed.push_back(ratio(o.smoothed_length));
    const double tol = 1e-6 * std::max(ref, 1.0);
    if (o.length < ref - tol && known_reference_not_optimal(map, i))
      ++s.ref_not_optimal;
    else if (std::fabs(o.length - ref) > tol)
      ++s.differ;
  }
  s.mean = mean(times);
  s.median = percentile(times, 0.5);
  s.p99 = percentile(times, 0.99);
  s.cpu_per_wall = run.cpu_per_wall;
  if (!join.empty()) s.join_mean = mean(join), s.join_median = percentile(join, 0.5);
  if (!search.empty()) s.search_mean = mean(search), s.search_median = percentile(search, 0.5);
  if (!raw_times.empty()) s.raw_query_median = percentile(raw_times, 0.5);
  s.ratio_mean = mean(ratios);
  s.ratio_max = ratios.empty() ? 0 : *std::max_element(ratios.begin(), ratios.end());
  s.raw_mean = s.ratio_mean;
  s.raw_p99 = percentile(ratios, 0.99);
  s.raw_max = s.ratio_max;
  if (!smoothed.empty()) {
    s.smoothed_mean = mean(smoothed);
    s.smoothed_p99 = percentile(smoothed, 0.99);
    s.smoothed_max = *std::max_element(smoothed.begin(), smoothed.end());
  }
  for (const auto& [name, n] : fails) {
    if (!s.failures.empty()) s.failures += ", ";
    s.failures += name + " " + std::to_string(n);
  }
  if (s.failures.empty()) s.failures = "0";
  return s;
}

namespace {

/// "%.<digits>f" of v, or an empty cell for a value not measured.
std::string cell(double v, int digits) {
  if (std::isnan(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// "–" where a figure is missing (a system not run), else cell().
std::string or_dash(double v, int digits) { return std::isnan(v) ? "–" : cell(v, digits); }

/// The median query targets for navcore `visibility`, in µs.
double target_median_us(const std::string& map) {
  if (map == "arena2" || map == "den520d") return 15;
  if (map == "brc202d") return 60;
  if (map == "Aurora") return 150;
  return kNotMeasured;
}

constexpr double kSmoothedP99Target = 1.01;
constexpr const char* kTargetSpanner = "theta:12";

}  // namespace

void Report::print_preamble(unsigned passes) {
  std::fprintf(out_,
               "Lattice convention; one thread; query times on the monotonic clock (read without a system "
               "call), timer overhead %.2f us per query",
               timer_overhead_us());
  if (passes > 1) std::fprintf(out_, "; every query timed in %u passes, its least time kept", passes);
  std::fprintf(out_, ".\n\n");
}

void Report::print_header() {
  std::fprintf(
      out_,
      "| map | system | size | prep ms | memory KiB | queries | mean us | median us | p99 us | cpu / "
      "wall | join mean us | join median us | search mean us | search median us | ratio mean | "
      "ratio max | > 1e-6 | ref not optimal | failures |\n");
  std::fprintf(out_, "|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|---|\n");
}

Summary Report::add(const std::string& map, const SystemRun& run, const std::vector<Query>& queries) {
  Row row{map, run, summarize(map, run, queries)};
  row.run.outcomes.clear();
  if (std::find(maps_.begin(), maps_.end(), map) == maps_.end()) maps_.push_back(map);
  if (!run.built) {
    std::fprintf(out_, "| %s | %s | build failed | | | | | | | | | | | | | | | | |\n", map.c_str(),
                 run.system.c_str());
  } else {
    const Summary& s = row.summary;
    std::fprintf(out_,
                 "| %s | %s | %s | %.1f | %.0f | %zu | %.1f | %.1f | %.1f | %s | %s | %s | %s | %s | %.6f | "
                 "%.6f | %zu | %zu | %s |\n",
                 map.c_str(), run.system.c_str(), run.size.c_str(), run.prep_cpu_ms,
                 static_cast<double>(run.memory_bytes) / 1024.0, run.outcomes.size(), s.mean, s.median, s.p99,
                 cell(s.cpu_per_wall, 2).c_str(), cell(s.join_mean, 1).c_str(),
                 cell(s.join_median, 1).c_str(), cell(s.search_mean, 1).c_str(),
                 cell(s.search_median, 1).c_str(), s.ratio_mean, s.ratio_max, s.differ, s.ref_not_optimal,
                 s.failures.c_str());
  }
  std::fflush(out_);
  rows_.push_back(std::move(row));
  return rows_.back().summary;
}

const Report::Row* Report::find(const std::string& map, const std::string& system) const {
  for (const Row& r : rows_)
    if (r.map == map && r.run.system == system && r.run.built) return &r;
  return nullptr;
}

void Report::print_stretch_table() {
  bool any = false;
  for (const Row& r : rows_) any |= r.run.built && !std::isnan(r.summary.smoothed_mean);
  if (!any) return;
  std::fprintf(
      out_,
      "\nStretch (length / reference) of the spanner rows, raw (the roadmap path) and smoothed (what "
      "the query returns), and the median query time with smoothing (as in the table above) and "
      "without:\n\n");
  std::fprintf(
      out_,
      "| map | system | raw mean | raw p99 | raw max | smoothed mean | smoothed p99 | smoothed max | "
      "smoothed p99 <= %.2f | median us | median us unsmoothed |\n",
      kSmoothedP99Target);
  std::fprintf(out_, "|---|---|--:|--:|--:|--:|--:|--:|---|--:|--:|\n");
  for (const Row& r : rows_) {
    const Summary& s = r.summary;
    if (!r.run.built || std::isnan(s.smoothed_mean)) continue;
    std::fprintf(out_, "| %s | %s | %.6f | %.6f | %.6f | %.6f | %.6f | %.6f | %s | %.1f | %s |\n",
                 r.map.c_str(), r.run.system.c_str(), s.raw_mean, s.raw_p99, s.raw_max, s.smoothed_mean,
                 s.smoothed_p99, s.smoothed_max, s.smoothed_p99 <= kSmoothedP99Target ? "yes" : "no",
                 s.median, cell(s.raw_query_median, 1).c_str());
  }
  std::fflush(out_);
}

void Report::print_targets_table() {
  std::fprintf(
      out_,
      "\nAgainst issue 8's targets (medians): navcore `visibility` against the target and "
      "against Detour findPath + findStraightPath (whose mean / max length ratio says how much longer "
      "its paths are), %s against `visibility` and its smoothed p99 stretch (target %.2f):\n\n",
      kTargetSpanner, kSmoothedP99Target);
  std::fprintf(
      out_,
      "| map | navcore median us | target us | navcore / target | detour median us | navcore / detour | "
      "detour length ratio mean / max | %s median us | speedup over navcore | %s smoothed p99 | %s "
      "prep ms | %s memory / detour |\n",
      kTargetSpanner, kTargetSpanner, kTargetSpanner, kTargetSpanner);
  std::fprintf(out_, "|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|\n");
  const double nan = kNotMeasured;
  for (const std::string& map : maps_) {
    const Row* vis = find(map, "navcore");
    const Row* detour = find(map, "detour");
    const Row* spanner = find(map, kTargetSpanner);
    const double vis_median = vis ? vis->summary.median : nan;
    const double target = target_median_us(map);
    const double detour_median = detour ? detour->summary.median : nan;
    const std::string detour_ratio =
        detour ? cell(detour->summary.ratio_mean, 4) + " / " + cell(detour->summary.ratio_max, 4) : "–";
    const double spanner_median = spanner ? spanner->summary.median : nan;
    const double memory_ratio = spanner && detour ? static_cast<double>(spanner->run.memory_bytes) /
                                                        static_cast<double>(detour->run.memory_bytes)
                                                  : nan;
    std::fprintf(out_, "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", map.c_str(),
                 or_dash(vis_median, 1).c_str(), or_dash(target, 0).c_str(),
                 or_dash(vis_median / target, 2).c_str(), or_dash(detour_median, 1).c_str(),
                 or_dash(vis_median / detour_median, 2).c_str(), detour_ratio.c_str(),
                 or_dash(spanner_median, 1).c_str(), or_dash(vis_median / spanner_median, 2).c_str(),
                 or_dash(spanner ? spanner->summary.smoothed_p99 : nan, 4).c_str(),
                 or_dash(spanner ? spanner->run.prep_cpu_ms : nan, 1).c_str(),
                 or_dash(memory_ratio, 2).c_str());
  }
  std::fflush(out_);
}

void write_csv_header(std::ostream& csv) {
  csv << "map,system,index,status,length,reference,micros,smoothed_length,join_micros,"
         "search_micros,raw_micros\n";
  csv.precision(17);
}

void write_csv_rows(std::ostream& csv, const std::string& map, const SystemRun& run,
                    const std::vector<Query>& queries) {
  auto optional = [&csv](double v) {
    csv << ',';
    if (!std::isnan(v)) csv << v;
  };
  for (std::size_t i = 0; i < run.outcomes.size(); ++i) {
    const Outcome& o = run.outcomes[i];
    csv << map << ',' << run.system << ',' << i << ',' << o.status << ',' << o.length << ','
        << queries[i].reference << ',' << o.us;
    optional(o.smoothed_length);
    optional(o.join_us);
    optional(o.search_us);
    optional(o.raw_us);
    csv << '\n';
  }
}

}  // namespace navcore::movingai_bench
