// headless_sim: agents on a bundled level, driven by navcore's budgeted query
// service, with pictures. See sim.h for what happens each frame.
//
//   headless_sim [--level assets/levels/arena.json] [--agents 24] [--radius 0.4]
//                [--graph visibility|theta:M|yao:M] [--budget-us 1000]
//                [--budget-expansions N] [--seed 1] [--frames 3600]
//                [--animation 60] [--animation-every 6] [--no-gif] [--width 900]
//                [--out build/pictures]
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "pictures.h"
#include "sim.h"

namespace {

std::string fmt(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace navcore;
  sim::SimConfig config;
  config.level = std::string(NAVCORE_SIM_ASSETS_DIR) + "/levels/arena.json";
  std::string graph = "visibility", out_dir = "build/pictures";
  double budget_us = 1000.0;
  std::uint64_t budget_expansions = 0;
  int animation = 60, animation_every = 6, width = 900;
  CLI::App app{"navcore headless simulation: agents on a Box2D level, pictures of what navcore computed"};
  app.add_option("--level", config.level, "R.U.B.E. JSON level")->capture_default_str();
  app.add_option("--agents", config.agents, "number of agents")->capture_default_str();
  app.add_option("--radius", config.radius, "agent radius (m)")->capture_default_str();
  app.add_option("--graph", graph, "roadmap: visibility, theta:M or yao:M")->capture_default_str();
  app.add_option("--budget-us", budget_us, "navigation time budget per tick (microseconds, 0 = none)")
      ->capture_default_str();
  app.add_option("--budget-expansions", budget_expansions, "node expansions per tick (0 = no limit)");
  app.add_option("--seed", config.seed, "random seed for starts and goals")->capture_default_str();
  app.add_option("--frames", config.max_frames, "frame limit (60 frames = 1 s)")->capture_default_str();
  app.add_option("--animation", animation, "animation frames to write (numbered PNGs, 0 = none)")
      ->capture_default_str();
  app.add_option("--animation-every", animation_every, "simulation frames between animation frames")
      ->capture_default_str();
  bool gif = true;
  app.add_flag("--gif,!--no-gif", gif, "also write the animation frames as animation.gif (PNG builds)");
  app.add_option("--width", width, "picture width in pixels")->capture_default_str();
  app.add_option("--out", out_dir, "output directory for the pictures")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  if (Status s = parse_graph_spec(graph, &config.graph); !s) {
    std::fprintf(stderr, "headless_sim: %s\n", s.message.c_str());
    return 2;
  }
  config.budget.micros = budget_us > 0.0 ? budget_us : std::numeric_limits<double>::infinity();
  if (budget_expansions > 0) config.budget.expansions = budget_expansions;

  sim::Simulation simulation;
  if (Status s = simulation.setup(config); !s) {
    std::fprintf(stderr, "headless_sim: %s\n", s.message.c_str());
    return 1;
  }
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(out_dir) / "frames", ec);
  if (ec) {
    std::fprintf(stderr, "headless_sim: cannot create %s: %s\n", out_dir.c_str(), ec.message().c_str());
    return 1;
  }
  const auto& rm = *simulation.roadmap();
  std::printf("level %s: %zu obstacles, roadmap %s r=%.2f: %zu nodes, %zu edges (built in %.1f ms)\n",
              config.level.c_str(), simulation.nav().obstacle_count(), to_string(config.graph).c_str(),
              rm.options().radius, rm.node_count(), rm.stats().edges, simulation.summary().roadmap_build_ms);
  std::printf("%d agents, radius %.2f, budget %s us / %s expansions per tick, seed %u\n", config.agents,
              config.radius, budget_us > 0 ? fmt("%.0f", budget_us).c_str() : "unlimited",
              budget_expansions > 0 ? std::to_string(budget_expansions).c_str() : "unlimited", config.seed);

  const std::string ext = sim::picture_extension();
  int written_frames = 0;
  // Animation frames: one every `stride` simulation frames, at most `animation` of them.
  const int stride = animation > 0 ? std::max(1, animation_every) : 0;
  bool write_failed = false;
  sim::GifWriter gif_writer;
  const std::string gif_path = (std::filesystem::path(out_dir) / "animation.gif").string();
  if (gif && sim::can_write_gif() && stride > 0) {
    // 60 simulation frames per second, one animation frame every `stride`: real time.
    const int delay_cs = std::max(2, static_cast<int>(std::lround(100.0 * stride * config.dt)));
    if (Status s = gif_writer.open(gif_path, width, sim::picture_height(simulation, width), delay_cs); !s) {
      std::fprintf(stderr, "headless_sim: %s\n", s.message.c_str());
      return 1;
    }
  }
  simulation.run([&](const sim::Simulation& s) {
    if (s.frame() % 60 == 0) {
      int arrived = 0, moving = 0;
      for (const auto& a : s.agents()) {
        arrived += a.phase == sim::Agent::Phase::arrived ? 1 : 0;
        moving += a.phase == sim::Agent::Phase::moving ? 1 : 0;
      }
      std::printf("  t=%5.1f s  arrived %3d  moving %3d  planning %3zu\n", s.frame() * config.dt, arrived,
                  moving, s.service().pending());
      std::fflush(stdout);
    }
    if (stride > 0 && written_frames < animation && (s.frame() - 1) % stride == 0 && !write_failed) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%04d", written_frames);
      const std::string path = (std::filesystem::path(out_dir) / "frames" / name).string() + ext;
      if (Status w = sim::write_frame_picture(s, path, width, gif_writer.is_open() ? &gif_writer : nullptr);
          !w) {
        std::fprintf(stderr, "headless_sim: %s\n", w.message.c_str());
        write_failed = true;
      }
      ++written_frames;
    }
  });

  if (Status g = gif_writer.close(); !g) std::fprintf(stderr, "headless_sim: %s\n", g.message.c_str());
  const sim::SimSummary sum = simulation.summary();
  std::printf("\nsummary after %d frames (%.1f s simulated):\n", sum.frames, sum.frames * config.dt);
  std::printf("  agents arrived      %d / %d (stuck %d), %d path requests\n", sum.arrived, sum.agents,
              sum.stuck, sum.requests);
  std::printf("  path length         %.3f x the straight line (mean over agents)\n", sum.mean_path_ratio);
  std::printf(
      "  navigation per tick p50 %.1f us, p99 %.1f us, max %.1f us (budget %s us; %d ticks over), max %llu "
      "expansions\n",
      sum.tick_p50_us, sum.tick_p99_us, sum.tick_max_us,
      budget_us > 0 ? fmt("%.0f", budget_us).c_str() : "unlimited", sum.ticks_over_time_budget,
      static_cast<unsigned long long>(sum.tick_max_expansions));
  for (const auto& [tick, us] : sum.first_overruns)
    std::printf("    over budget: tick %d took %.1f us\n", tick, us);
  std::printf("  agent clearance     min %.3f m (centre to walls minus radius, brute force)\n",
              sum.min_agent_clearance);
  if (sum.fcl) {
    std::printf(
        "  FCL clearance       agents min %.3f m, planned paths min %.4f m beyond the planning radius\n",
        *sum.min_agent_fcl_clearance, *sum.min_path_fcl_clearance);
  }
  std::string note;
  const std::string roadmap_path = (std::filesystem::path(out_dir) / "roadmap").string() + ext;
  const std::string trails_path = (std::filesystem::path(out_dir) / "trails").string() + ext;
  Status a = sim::write_roadmap_picture(simulation, roadmap_path, width / 2 + width / 4, &note);
  Status b = sim::write_trails_picture(simulation, trails_path, width);
  if (!a || !b) {
    std::fprintf(stderr, "headless_sim: %s\n", (!a ? a : b).message.c_str());
    return 1;
  }
  std::printf(
      "\npictures: %s (roadmaps side by side), %s (trails), %s/frames/frame_*%s (%d animation frames)\n",
      roadmap_path.c_str(), trails_path.c_str(), out_dir.c_str(), ext.c_str(), written_frames);
  if (gif_writer.frames() > 0) std::printf("  animation: %s\n", gif_path.c_str());
  if (!note.empty()) std::printf("  note: %s\n", note.c_str());
  return sum.stuck == 0 ? 0 : 3;
}
