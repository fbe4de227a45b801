// The `navcore` command line (CONTRACT.md §4).
//
//   navcore path --scene FILE [--graph visibility|theta:M|yao:M|clearance|gabriel|rng] [--radius R]
//   navcore path --map FILE.map --scen FILE.scen [--lattice] [...]
//
// prints one JSON object a line, one per query, in input order.
//
//   navcore bench [--movingai DIR] [--maps dao/arena2,...] [--systems navcore,theta:12]
//                 [--max-queries N] [--csv FILE] [--threads T] [--passes P]
//
// prints the Moving AI benchmark tables (docs/benchmarks.md) in Markdown.
//
// Exit status: 0 when the input was read, 2 for an input or usage error (one
// line on stderr naming the file and the item), 1 for anything else (out of
// memory, output failure; for bench also a navcore row that is wrong, e.g. a
// visibility length off the reference). Each subcommand is a pair
// add_X_command / run_X; main only dispatches.
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "movingai_bench.h"
#include "navcore/cone_spanner.h"
#include "navcore/delaunay.h"
#include "navcore/io/json_write.h"
#include "navcore/io/movingai.h"
#include "navcore/io/points_json.h"
#include "navcore/io/scene_json.h"
#include "navcore/io/script.h"
#include "navcore/navcore.h"

namespace {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitInputError = 2;

/// Prints one line to stderr ("navcore: " + message, newlines flattened) and
/// returns the input-error exit status.
int input_error(std::string_view message) {
  std::string line = "navcore: ";
  for (const char c : message) line.push_back(c == '\n' || c == '\r' ? ' ' : c);
  while (line.size() > 9 && line.back() == ' ') line.pop_back();
  std::fprintf(stderr, "%s\n", line.c_str());
  return kExitInputError;
}

// ---- JSON output ----------------------------------------------------------

/// Shortest text that reads back as the same double; null for a non-finite one.
void append_number(std::string* out, double v) { navcore::io::append_json_number(out, v); }

void append_string(std::string* out, std::string_view s) {
  static const char hex[] = "0123456789abcdef";
  out->push_back('"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out->push_back('\\');
      out->push_back(ch);
    } else if (c < 0x20) {
      *out += "\\u00";
      out->push_back(hex[c >> 4]);
      out->push_back(hex[c & 15]);
    } else {
      out->push_back(ch);
    }
  }
  out->push_back('"');
}

/// Writes to stdout; false once the output is gone (closed pipe, full disk).
bool write_out(const std::string& text) {
  return std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
}

// ---- navcore path -----------------------------------------------------------

struct PathOptions {
  std::string scene;
  std::string map;
  std::string scen;
  bool lattice = false;
  std::string graph = "visibility";
  double radius = 0.0;
  bool no_path = false;
  std::string algorithm = "astar";
  bool snap = false;
  bool smooth = false;
  std::string build = "expansion";
};

CLI::App* add_path_command(CLI::App& app, PathOptions* o) {
  CLI::App* cmd =
      app.add_subcommand("path", "Shortest paths for the queries of a scene or a Moving AI scenario file");
  auto* scene = cmd->add_option("--scene", o->scene, "Scene file (navcore.scene/1 JSON)");
  auto* map = cmd->add_option("--map", o->map, "Moving AI .map file");
  auto* scen = cmd->add_option("--scen", o->scen, "Moving AI .scen file (queries on --map)");
  map->needs(scen);
  scen->needs(map);
  scene->excludes(map)->excludes(scen);
  cmd->add_flag("--lattice", o->lattice, "Read scenario endpoints as grid points (x, y), not cell centres");
  cmd->add_option("--graph", o->graph,
                  "Roadmap: visibility, theta:M, yao:M, clearance (medial axis), gabriel or rng (over the "
                  "scene's waypoints)")
      ->capture_default_str();
  cmd->add_option("--radius", o->radius, "Agent radius (world units)")->capture_default_str();
  cmd->add_flag("--no-path", o->no_path, "Leave the \"path\" member out");
  cmd->add_option("--algorithm", o->algorithm, "Search: astar or dijkstra")
      ->check(CLI::IsMember({"astar", "dijkstra"}))
      ->capture_default_str();
  cmd->add_flag("--snap", o->snap, "Move a blocked start or goal to the nearest free point");
  cmd->add_flag("--smooth", o->smooth,
                "Shortcut the bends of spanner (theta/yao) paths where the straight piece is valid; adds "
                "\"unsmoothed_length\"");
  cmd->add_option("--build", o->build, "Roadmap builder: expansion, sweep or naive (same graph)")
      ->check(CLI::IsMember({"expansion", "sweep", "naive"}))
      ->capture_default_str();
  return cmd;
}

/// One query to run: its id, already rendered as JSON, and the request.
struct Job {
  std::string id_json;
  navcore::PathQuery query;
};

/// Loads a scene into the world; fills the jobs from its queries.
int load_scene_input(const PathOptions& o, navcore::NavWorld* world, std::vector<Job>* jobs) {
  navcore::Scene scene;
  if (navcore::Status s = navcore::io::load_scene_file(o.scene, &scene); !s) return input_error(s.message);
  if (navcore::Status s = world->load_scene(scene); !s) return input_error(o.scene + ": " + s.message);
  for (std::size_t i = 0; i < scene.queries.size(); ++i) {
    const navcore::QueryDef& q = scene.queries[i];
    Job job;
    // A query without an id is named by its index, as .scen queries are.
    if (q.id.empty()) {
      job.id_json = std::to_string(i);
    } else {
      append_string(&job.id_json, q.id);
    }
    job.query.start = q.start;
    job.query.goal = q.goal;
    jobs->push_back(std::move(job));
  }
  return kExitOk;
}

/// Loads a Moving AI map into the world; fills the jobs from the scenarios.
int load_movingai_input(const PathOptions& o, navcore::NavWorld* world, std::vector<Job>* jobs) {
  navcore::GridMap grid;
  if (navcore::Status s = navcore::io::load_movingai_map(o.map, &grid); !s) return input_error(s.message);
  std::vector<navcore::io::Scenario> scenarios;
  if (navcore::Status s = navcore::io::load_movingai_scen(o.scen, &scenarios); !s)
    return input_error(s.message);
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const navcore::io::Scenario& sc = scenarios[i];
    if (sc.map_width != grid.width || sc.map_height != grid.height) {
      return input_error(o.scen + ": scenario " + std::to_string(i) + " is for a " +
                         std::to_string(sc.map_width) + "x" + std::to_string(sc.map_height) + " map, but " +
                         o.map + " is " + std::to_string(grid.width) + "x" + std::to_string(grid.height));
    }
    Job job;
    job.id_json = std::to_string(i);
    job.query.start = navcore::io::scenario_start(sc, o.lattice);
    job.query.goal = navcore::io::scenario_goal(sc, o.lattice);
    jobs->push_back(std::move(job));
  }
  if (navcore::Status s = world->set_grid(std::move(grid)); !s) return input_error(o.map + ": " + s.message);
  return kExitOk;
}

void append_result(std::string* line, const Job& job, const navcore::PathResult& r, double micros,
                   bool with_path, bool smoothed) {
  *line += "{\"id\":";
  *line += job.id_json;
  *line += ",\"status\":";
  append_string(line, navcore::to_string(r.status));
  *line += ",\"length\":";
  if (r.status == navcore::StatusCode::ok) {
    append_number(line, r.length);
  } else {
    *line += "null";
  }
  if (smoothed) {
    *line += ",\"unsmoothed_length\":";
    if (r.status == navcore::StatusCode::ok) {
      append_number(line, r.unsmoothed_length);
    } else {
      *line += "null";
    }
  }
  if (with_path) {
    *line += ",\"path\":[";
    for (std::size_t k = 0; k < r.path.size(); ++k) {
      if (k) line->push_back(',');
      line->push_back('[');
      append_number(line, r.path[k].x);
      line->push_back(',');
      append_number(line, r.path[k].y);
      line->push_back(']');
    }
    line->push_back(']');
    if (!r.links.empty()) {  // the pieces that take an off-mesh link (an addition to §4)
      *line += ",\"links\":[";
      for (std::size_t k = 0; k < r.links.size(); ++k) {
        if (k) line->push_back(',');
        *line += std::to_string(r.links[k].piece);
      }
      line->push_back(']');
    }
  }
  *line += ",\"expanded\":";
  *line += std::to_string(r.expanded);
  *line += ",\"micros\":";
  append_number(line, micros);
  if (r.status != navcore::StatusCode::ok && !r.message.empty()) {
    *line += ",\"message\":";
    append_string(line, r.message);
  }
  *line += "}\n";
}

int run_path(const PathOptions& o) {
  if (o.scene.empty() && o.map.empty()) {
    return input_error("path: give --scene FILE, or --map FILE.map --scen FILE.scen");
  }
  navcore::RoadmapOptions options;
  if (navcore::Status s = navcore::parse_graph_spec(o.graph, &options.graph); !s) {
    return input_error("--graph: " + s.message);
  }
  if (!std::isfinite(o.radius) || o.radius < 0.0 || o.radius > navcore::kMaxCoordinate) {
    return input_error("--radius: must be a finite number from 0 to 1e9");
  }
  options.radius = o.radius;
  options.method = o.build == "sweep"   ? navcore::BuildMethod::sweep
                   : o.build == "naive" ? navcore::BuildMethod::naive
                                        : navcore::BuildMethod::expansion;
  const navcore::SearchAlgorithm algorithm =
      o.algorithm == "dijkstra" ? navcore::SearchAlgorithm::dijkstra : navcore::SearchAlgorithm::astar;

  navcore::NavWorld world;
  std::vector<Job> jobs;
  const int loaded =
      o.scene.empty() ? load_movingai_input(o, &world, &jobs) : load_scene_input(o, &world, &jobs);
  if (loaded != kExitOk) return loaded;
  const std::string& input = o.scene.empty() ? o.map : o.scene;

  // The roadmap is built once, before the first query, so that `micros`
  // measures the query alone.
  std::shared_ptr<const navcore::Roadmap> roadmap;
  if (navcore::Status s = world.roadmap(options, &roadmap); !s) {
    return input_error(input + ": cannot build the roadmap: " + s.message);
  }
  // The scene's off-mesh links (if any), joined to the roadmap once as well.
  std::shared_ptr<const navcore::OffMeshLinks> links;
  if (navcore::Status s = world.offmesh_links(roadmap, &links); !s) {
    return input_error(input + ": cannot join the off-mesh links: " + s.message);
  }
  navcore::SearchWorkspace workspace;
  std::string line;
  for (Job& job : jobs) {
    job.query.algorithm = algorithm;
    job.query.snap_to_free = o.snap;
    job.query.smooth = o.smooth;
    const auto t0 = std::chrono::steady_clock::now();
    const navcore::PathResult r = navcore::find_path(*roadmap, links.get(), workspace, job.query);
    const auto t1 = std::chrono::steady_clock::now();
    line.clear();
    append_result(&line, job, r, std::chrono::duration<double, std::micro>(t1 - t0).count(), !o.no_path,
                  o.smooth);
    if (!write_out(line)) break;
  }
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "navcore: cannot write the output\n");
    return kExitFailure;
  }
  return kExitOk;
}

// ---- graph (CONTRACT.md §6) ---------------------------------------------

struct GraphOptions {
  std::string points;
  std::string kind;
};

CLI::App* add_graph_command(CLI::App& app, GraphOptions* o) {
  CLI::App* cmd = app.add_subcommand(
      "graph", "A geometric graph of a bare point set: theta:M, yao:M, delaunay, gabriel, rng");
  cmd->add_option("--points", o->points, "Point-set file: {\"points\": [[x, y], ...]}")->required();
  cmd->add_option("--kind", o->kind, "theta:M, yao:M (M >= 2), delaunay, gabriel or rng")->required();
  return cmd;
}

int run_graph(const GraphOptions& o) {
  std::vector<navcore::Vec2> points;
  if (navcore::Status s = navcore::io::load_points_file(o.points, &points); !s) return input_error(s.message);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  navcore::Status built;
  if (o.kind == "delaunay") {
    built = navcore::delaunay_edges(points, &edges);
  } else if (o.kind == "gabriel") {
    built = navcore::gabriel_edges(points, &edges);
  } else if (o.kind == "rng") {
    built = navcore::rng_edges(points, &edges);
  } else {
    navcore::GraphSpec spec;
    if (navcore::Status s = navcore::parse_graph_spec(o.kind, &spec); !s || !navcore::uses_cones(spec.kind)) {
      return input_error("--kind: \"" + o.kind + "\" is not one of theta:M, yao:M, delaunay, gabriel, rng");
    }
    built = spec.kind == navcore::GraphKind::theta ? navcore::theta_graph_edges(points, spec.cones, &edges)
                                                   : navcore::yao_graph_edges(points, spec.cones, &edges);
  }
  if (!built) return input_error(o.points + ": " + built.message);
  std::string out = "{\"edges\": [";
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (i) out += ", ";
    out += "[" + std::to_string(edges[i].first) + ", " + std::to_string(edges[i].second) + "]";
  }
  out += "]}\n";
  if (!write_out(out) || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "navcore: cannot write the output\n");
    return kExitFailure;
  }
  return kExitOk;
}

// ---- run (CONTRACT.md §5) ------------------------------------------------

struct RunOptions {
  std::string script;
  bool no_path = false;
};

CLI::App* add_run_command(CLI::App& app, RunOptions* o) {
  CLI::App* cmd =
      app.add_subcommand("run", "Play a navcore.script/1 timeline of edits and requests, tick by tick");
  cmd->add_option("script", o->script, "Script file (navcore.script/1 JSON)")->required();
  cmd->add_flag("--no-path", o->no_path, "Leave the \"path\" members out");
  return cmd;
}

int run_run(const RunOptions& o) {
  navcore::io::Script script;
  if (navcore::Status s = navcore::io::load_script_file(o.script, &script); !s) return input_error(s.message);
  bool write_failed = false;
  const navcore::Status played = navcore::io::play_script(script, [&](const navcore::io::TickLine& line) {
    if (!write_failed && !write_out(navcore::io::tick_line_json(line, !o.no_path) + "\n"))
      write_failed = true;
  });
  if (!played) return input_error(o.script + ": " + played.message);
  if (write_failed || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "navcore: cannot write the output\n");
    return kExitFailure;
  }
  return kExitOk;
}

// ---- bench (issue 8: the Moving AI benchmark table) -------------------------

struct BenchOptions {
  std::string movingai = "../shared/movingai";
  std::string maps = navcore::movingai_bench::kAllMaps;
  std::string systems = "navcore,theta:8,theta:12,theta:16";
  std::size_t max_queries = static_cast<std::size_t>(-1);
  std::string csv;
  unsigned threads = 1;
  unsigned passes = 1;
};

CLI::App* add_bench_command(CLI::App& app, BenchOptions* o) {
  CLI::App* cmd = app.add_subcommand(
      "bench", "Time navcore's roadmaps on Moving AI maps (lattice convention) against the optimal lengths");
  cmd->add_option("--movingai", o->movingai,
                  "Moving AI folder (suites, .scen files, reference/polyanya-lengths/)")
      ->capture_default_str();
  cmd->add_option("--maps", o->maps, "Maps, comma-separated, as suite/name (dao/arena2,sc1/Aurora)")
      ->capture_default_str();
  cmd->add_option("--systems", o->systems,
                  "navcore (the visibility graph; also: visibility) and theta:M, comma-separated")
      ->capture_default_str();
  cmd->add_option("--max-queries", o->max_queries, "The first N scenarios of each map")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--csv", o->csv, "Write one line per query to this file");
  cmd->add_option("--threads", o->threads, "Roadmap build threads (0: all cores)")->capture_default_str();
  cmd->add_option("--passes", o->passes,
                  "Time every query this many times and keep its least time (results must agree)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return cmd;
}

int run_bench(const BenchOptions& o) {
  namespace mb = navcore::movingai_bench;
  std::vector<navcore::GraphSpec> systems;
  std::vector<std::string> others;
  if (navcore::Status s = mb::parse_systems(o.systems, &systems, &others); !s) {
    return input_error("--systems: " + s.message);
  }
  if (!others.empty()) {
    return input_error("--systems: \"" + others.front() +
                       "\" is not a navcore system (navcore, visibility, theta:M; the Detour rows are "
                       "tests/bench/bench_detour_movingai's)");
  }
  if (systems.empty()) return input_error("--systems: no system");
  // Every map is read before the first is timed, so that a bad name fails at once.
  std::vector<mb::MapCase> maps;
  for (const std::string& m : mb::split_list(o.maps)) {
    mb::MapCase mc;
    if (navcore::Status s = mb::load_map_case(o.movingai, m, o.max_queries, &mc); !s) {
      return input_error(s.message);
    }
    maps.push_back(std::move(mc));
  }
  if (maps.empty()) return input_error("--maps: no map");
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) return input_error(o.csv + ": cannot write");
    mb::write_csv_header(csv);
  }
  mb::Report report(stdout);
  report.print_preamble(o.passes);
  report.print_header();
  std::vector<std::string> problems;
  for (mb::MapCase& mc : maps) {
    std::vector<mb::SystemRun> runs;
    mb::run_navcore_systems(mc, systems, o.threads, o.passes, nullptr, &runs);
    for (std::string& p : mb::record_map(report, csv.is_open() ? &csv : nullptr, mc, runs)) {
      problems.push_back(std::move(p));
    }
    mc = mb::MapCase{};  // done with its grid and queries
  }
  report.print_stretch_table();
  report.print_targets_table();
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "navcore: cannot write the output\n");
    return kExitFailure;
  }
  if (csv.is_open() && !csv.flush()) {
    std::fprintf(stderr, "navcore: %s: cannot write\n", o.csv.c_str());
    return kExitFailure;
  }
  for (const std::string& p : problems) std::fprintf(stderr, "navcore: bench: %s\n", p.c_str());
  return problems.empty() ? kExitOk : kExitFailure;
}

// ---- main ---------------------------------------------------------------

int run(int argc, char** argv) {
  CLI::App app{"navcore: exact 2D navigation over polygon obstacles and grids", "navcore"};
  app.require_subcommand(1);
  PathOptions path_options;
  CLI::App* path_cmd = add_path_command(app, &path_options);
  GraphOptions graph_options;
  CLI::App* graph_cmd = add_graph_command(app, &graph_options);
  RunOptions run_options;
  CLI::App* run_cmd = add_run_command(app, &run_options);
  BenchOptions bench_options;
  CLI::App* bench_cmd = add_bench_command(app, &bench_options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);  // --help
    return input_error(e.what());
  }
  if (path_cmd->parsed()) return run_path(path_options);
  if (graph_cmd->parsed()) return run_graph(graph_options);
  if (run_cmd->parsed()) return run_run(run_options);
  if (bench_cmd->parsed()) return run_bench(bench_options);
  return input_error("no subcommand (try --help)");
}

}  // namespace

int main(int argc, char** argv) {
  // A closed output pipe is reported as a write error, not a signal.
  std::signal(SIGPIPE, SIG_IGN);
  static char out_buffer[1 << 16];
  std::setvbuf(stdout, out_buffer, _IOFBF, sizeof out_buffer);
  try {
    return run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "navcore: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "navcore: internal error: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "navcore: internal error\n");
  }
  return kExitFailure;
}
