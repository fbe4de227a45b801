// movingai_bench.h: the Moving AI benchmark driver shared by `navcore bench`
// (demos/cli) and tests/bench/bench_detour_movingai (which adds the
// Recast/Detour rows): loading a map's scenarios and reference lengths,
// running navcore's systems (visibility, theta:M) over them, the Markdown
// tables and the per-query CSV. docs/benchmarks.md says what every column
// measures. Lattice convention throughout (CONTRACT.md §2), because that is
// the convention of the reference lengths.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "navcore/grid.h"
#include "navcore/status.h"
#include "navcore/types.h"
#include "navcore/world.h"

namespace navcore::movingai_bench {

/// Every shared map, smallest suites first.
inline constexpr const char* kAllMaps =
    "dao/arena,dao/arena2,dao/den520d,dao/hrt201n,dao/lak303d,dao/brc202d,dao/orz100d,bgmaps/AR0011SR,"
    "rooms/32room_000,sc1/Caldera,gppc-maze/maze-400-4,sc1/Aurora";

// ---------------------------------------------------------------- timing

/// Process CPU time in microseconds (fair on a shared machine: time the
/// scheduler gives other processes is not counted).
double cpu_micros_now();

/// Reads both clocks when made; cpu_us() / wall_us() are the time since.
struct Stopwatch {
  double cpu0 = cpu_micros_now();
  std::chrono::steady_clock::time_point wall0 = std::chrono::steady_clock::now();
  double cpu_us() const { return cpu_micros_now() - cpu0; }
  double wall_us() const {
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall0).count();
  }
};

/// The monotonic clock in microseconds. Queries are timed with it alone: on
/// Linux it is read in user space (vDSO), while the process CPU clock is a
/// system call, whose entry and exit cost 0.3 to 1 µs and leave the caches
/// and branch predictors colder for the query timed after it (2 to 2.4 µs
/// of a den520d query in all, docs/benchmarks.md). Each query keeps its least time
/// over the passes, so time taken by other processes drops out; the run's
/// CPU / wall ratio (SystemRun::cpu_per_wall) shows how much there was.
inline double monotonic_micros_now() {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// Median cost of one empty monotonic-clock interval, in µs: what every
/// per-query time includes on top of the query.
double timer_overhead_us();

/// The q-quantile (0 <= q <= 1) by nearest rank; 0 for no values.
inline double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t k =
      std::min(values.size() - 1, static_cast<std::size_t>(q * static_cast<double>(values.size() - 1) + 0.5));
  return values[k];
}

inline double mean(const std::vector<double>& values) {
  double s = 0;
  for (const double x : values) s += x;
  return values.empty() ? 0 : s / static_cast<double>(values.size());
}

/// Splits "a,b,c" (empty items dropped).
std::vector<std::string> split_list(const std::string& text);

// ---------------------------------------------------------------- input

struct Query {
  Vec2 start, goal;
  double reference = 0;  ///< exact optimum (Polyanya), lattice convention
};

/// One map and its scenarios: `name` is the map's file name without the
/// suite ("arena2" for "dao/arena2").
struct MapCase {
  std::string name;
  GridMap grid;
  std::vector<Query> queries;
};

/// Loads DIR/MAP.map, its .scen and DIR/reference/polyanya-lengths/NAME.csv;
/// keeps the first `max_queries` scenarios. The message names the file.
Status load_map_case(const std::string& dir, const std::string& map, std::size_t max_queries, MapCase* out);

/// Scenario indices where navcore's verified-valid path is shorter than the
/// published reference (the reference is not optimal there).
bool known_reference_not_optimal(const std::string& map, std::size_t index);

// ---------------------------------------------------------------- results

constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

/// What one query gave. `found` means a complete path from the query's own
/// start to its own goal; every other status is a failure.
struct Outcome {
  std::string status = "found";
  double length = 0;                      ///< the roadmap's (or navmesh's) path, before any smoothing
  double smoothed_length = kNotMeasured;  ///< theta:M: after PathQuery::smooth
  double us = 0;                          ///< the query, monotonic clock (least over the passes)
  double join_us = kNotMeasured;          ///< navcore: SlicedSearch::begin (point location + joins)
  double search_us = kNotMeasured;        ///< navcore: SlicedSearch::step until finished (A*)
  double raw_us = kNotMeasured;           ///< theta:M: the query without smoothing
};

/// One table row: one system on one map.
struct SystemRun {
  std::string system;  ///< "navcore" (visibility), "theta:12", "detour", ...
  std::string size;    ///< "N nodes, E edges" / "N polys, T tiles"
  std::string note;    ///< build remarks (Detour: coverage, tile size)
  bool built = false;
  double prep_cpu_ms = 0, prep_wall_ms = 0;
  std::size_t memory_bytes = 0;
  std::vector<Outcome> outcomes;
  /// Process CPU time over wall time of the timed passes of find_path (1:
  /// the process never waited; below 1: other processes took the cores).
  double cpu_per_wall = kNotMeasured;
  /// Runs that did not give the first find_path's status and lengths: for
  /// navcore the sliced (join / search) and unsmoothed runs and the later
  /// timing passes, for the others their later timing passes. Must be 0.
  std::size_t split_mismatches = 0;
};

// ---------------------------------------------------------------- navcore systems

/// "navcore" or "visibility" (the exact visibility graph, reported as
/// "navcore") or "theta:M". Other names give invalid_input.
Status parse_navcore_system(const std::string& name, GraphSpec* graph);
bool is_navcore_system(const std::string& name);

/// Builds the roadmap of `graph` for the grid on a fresh NavWorld (prep =
/// set_grid + roadmap, on `threads` build threads), then runs every query
/// through find_path, timed around the call (theta: with PathQuery::smooth,
/// as a game would use it: `length` is the roadmap path's, `smoothed_length`
/// the result's). A second pass drives detail::SlicedSearch by hand, timing
/// begin() (joins) and the step() loop (search) apart, and checks that it
/// gives the same result. Spanner queries run a third time without smoothing
/// (`raw_us`; the same roadmap path). With `passes` > 1 each of these loops
/// runs that many times and every query keeps its least time (later passes
/// must give the same results, counted in split_mismatches otherwise). A
/// failed build gives a row with built = false and the status.
Status run_navcore(const GridMap& grid, const std::vector<Query>& queries, const GraphSpec& graph,
                   unsigned threads, unsigned passes, SystemRun* out);

/// Splits a --systems list into navcore systems (in the order given) and the
/// other names, left to the caller.
Status parse_systems(const std::string& list, std::vector<GraphSpec>* navcore,
                     std::vector<std::string>* others);

/// run_navcore for each system on the map, appended to `runs`; a failed build
/// is a row with built = false and the status in `note`. `log` gets one
/// progress line per system (null: none).
void run_navcore_systems(const MapCase& map, const std::vector<GraphSpec>& systems, unsigned threads,
                         unsigned passes, std::FILE* log, std::vector<SystemRun>* runs);

// ---------------------------------------------------------------- report

/// Per-row figures of the main table.
struct Summary {
  double mean = 0, median = 0, p99 = 0, cpu_per_wall = kNotMeasured;
  double join_mean = kNotMeasured, join_median = kNotMeasured;
  double search_mean = kNotMeasured, search_median = kNotMeasured;
  double ratio_mean = 0, ratio_max = 0;  ///< length / reference over found queries
  /// Stretch (length / reference) of theta rows: before and after smoothing.
  double raw_mean = 0, raw_p99 = 0, raw_max = 0;
  double smoothed_mean = kNotMeasured, smoothed_p99 = kNotMeasured, smoothed_max = kNotMeasured;
  double raw_query_median = kNotMeasured;  ///< theta rows: median query time without smoothing
  std::size_t found = 0, differ = 0, ref_not_optimal = 0;
  std::string failures;  ///< "0" or "status count, ..."
};

Summary summarize(const std::string& map, const SystemRun& run, const std::vector<Query>& queries);

class Report;

/// Adds the map's runs to the report and to the CSV (when not null) and
/// returns what is wrong with navcore's rows (empty: nothing): a failed build,
/// a visibility query not found or whose length differs from the reference by
/// more than 1e-6 relative, a sliced run that differs from find_path.
std::vector<std::string> record_map(Report& report, std::ostream* csv, const MapCase& map,
                                    const std::vector<SystemRun>& runs);

/// The Markdown report: the main table row by row as runs come in, then
/// the theta stretch table and the summary against issue 8's targets.
class Report {
 public:
  explicit Report(std::FILE* out) : out_(out) {}
  /// The conventions line; `passes`: how many times each query was timed (run_navcore).
  void print_preamble(unsigned passes = 1);
  void print_header();
  /// Prints the run's row and keeps its summary for the later tables.
  Summary add(const std::string& map, const SystemRun& run, const std::vector<Query>& queries);
  void print_stretch_table();
  void print_targets_table();

 private:
  struct Row {
    std::string map;
    SystemRun run;  ///< without outcomes
    Summary summary;
  };
  const Row* find(const std::string& map, const std::string& system) const;
  std::FILE* out_;
  std::vector<Row> rows_;
  std::vector<std::string> maps_;  ///< in order of appearance
};

/// The per-query CSV: header, then one line per query of a run. Columns:
/// map,system,index,status,length,reference,micros (monotonic clock),
/// smoothed_length,join_micros,search_micros,raw_micros (the last four empty
/// where not measured).
void write_csv_header(std::ostream& csv);
void write_csv_rows(std::ostream& csv, const std::string& map, const SystemRun& run,
                    const std::vector<Query>& queries);

}  // namespace navcore::movingai_bench
