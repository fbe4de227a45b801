// demos/game_loop: navcore in a small interactive SDL2 game loop.
//
//   game_loop [--scene FILE | --level RUBE.json] [--agents N] [--radius R] [--graph G]
//             [--budget-expansions E] [--budget-micros U] [--frames N]
//             [--click X,Y@F] [--right-click X,Y@F] [--drag X0,Y0,X1,Y1@F]
//             [--key K@F] [--screenshot FILE.png|FILE.bmp] [--screenshot-frame F]
//
// A level (a navcore.scene/1 file, by default assets/scenes/rooms.json, or a
// R.U.B.E. level from assets/levels through navcore::box2d), a
// few agents, and the budgeted QueryService ticked once per frame:
//   left drag      select the agents inside the box (a left click: the one under it)
//   right click    send the selected agents there (in a small formation)
//   G              switch the roadmap (visibility / theta:12 / clearance) and replan
//   1..6           toggle layers: obstacles, inflated obstacles, roadmap,
//                  paths, pending searches, trails
//   A              select all     SPACE pause     P screenshot     ESC/Q quit
// The top line shows the last tick's navigation time and work against the
// budget. Everything is drawn through navcore's DebugDraw interface
// (SdlDraw, the SDL backend) into a software-rendered surface, which the
// window shows; so a headless run (SDL_VIDEODRIVER=dummy, --frames N, scripted
// input) and its screenshot draw exactly what the window would.
//
// At the end it prints one summary line (arrivals, requests, tick time p50 /
// p99 / max, largest tick work against the budget, the agents' least FCL
// clearance) that the CTest test checks. Exit status 0, 2 for bad options or
// an unreadable level, 1 when SDL cannot start.
#define SDL_MAIN_HANDLED
#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bitmap_font.h"
#include "navcore/debug_draw.h"
#include "navcore/io/scene_json.h"
#include "navcore/navcore.h"
#include "navcore/query_service.h"
#include "sdl_draw.h"
#if NAVCORE_GAME_LOOP_HAVE_FCL
#include "navcore/fcl_clearance.h"
#endif
#if NAVCORE_GAME_LOOP_HAVE_CAIRO
#include <cairo.h>
#endif
#if NAVCORE_GAME_LOOP_HAVE_BOX2D
#include <box2d/box2d.h>

#include "navcore/box2d.h"
#include "navcore/rube.h"
#endif

namespace {

using namespace navcore;
using navcore::demo::SdlDraw;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitInputError = 2;
constexpr double kTickSeconds = 1.0 / 60.0;
constexpr int kHudHeight = 44;     // two lines of 2x text
constexpr int kLegendHeight = 14;  // one line of 1x text

struct Options {
  std::string scene = std::string(NAVCORE_ASSETS_DIR) + "/scenes/rooms.json";
  std::string level;  // a R.U.B.E. level (assets/levels/); replaces the scene
  int agents = 6;
  double radius = 0.3;
  std::string graph = "visibility";
  std::uint64_t budget_expansions = 200;
  double budget_micros = 2000.0;
  double speed = 6.0;  // world units per second
  int frames = 0;      // 0: run until the window is closed
  int width = 960;
  int height = 540;
  unsigned seed = 1;
  std::vector<std::string> clicks, right_clicks, drags, keys;
  std::string screenshot;
  int screenshot_frame = -1;  // -1: the last frame
};

// ---- scripted input: synthetic SDL events pushed at a given frame ----------

struct ScriptedEvent {
  int frame = 0;
  std::vector<SDL_Event> events;
};

SDL_Event mouse_button(Uint32 type, Uint8 button, int x, int y) {
  SDL_Event e{};
  e.type = type;
  e.button.button = button;
  e.button.x = x;
  e.button.y = y;
  e.button.clicks = 1;
  return e;
}

SDL_Event mouse_motion(int x, int y) {
  SDL_Event e{};
  e.type = SDL_MOUSEMOTION;
  e.motion.x = x;
  e.motion.y = y;
  return e;
}

// Parses "n1,n2,...@frame" into `count` integers and a frame.
bool parse_at(const std::string& text, std::size_t count, std::vector<int>* numbers, int* frame) {
  const auto at = text.rfind('@');
  if (at == std::string::npos) return false;
  numbers->clear();
  std::size_t pos = 0;
  const std::string head = text.substr(0, at);
  while (!head.empty() && pos <= head.size()) {
    const auto comma = head.find(',', pos);
    const std::string part = head.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    try {
      std::size_t used = 0;
      numbers->push_back(std::stoi(part, &used));
      if (used != part.size()) return false;
    } catch (...) {
      return false;
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  try {
    std::size_t used = 0;
    *frame = std::stoi(text.substr(at + 1), &used);
    if (used != text.size() - at - 1 || *frame < 0) return false;
  } catch (...) {
    return false;
  }
  return numbers->size() == count;
}

// Turns the --click / --right-click / --drag / --key options into events;
// false (with a message) for a malformed one.
bool build_script(const Options& o, std::vector<ScriptedEvent>* script, std::string* error) {
  std::vector<int> n;
  int frame = 0;
  const auto malformed = [&](const char* option, const char* form, const std::string& text) {
    *error = std::string(option) + " wants " + form + ", got \"" + text + "\"";
    return false;
  };
  // A press and release of one button at one pixel.
  const auto clicks = [&](const std::vector<std::string>& specs, Uint8 button, const char* option) {
    for (const std::string& c : specs) {
      if (!parse_at(c, 2, &n, &frame)) return malformed(option, "X,Y@FRAME", c);
      script->push_back({frame,
                         {mouse_button(SDL_MOUSEBUTTONDOWN, button, n[0], n[1]),
                          mouse_button(SDL_MOUSEBUTTONUP, button, n[0], n[1])}});
    }
    return true;
  };
  if (!clicks(o.clicks, SDL_BUTTON_LEFT, "--click") ||
      !clicks(o.right_clicks, SDL_BUTTON_RIGHT, "--right-click")) {
    return false;
  }
  for (const std::string& d : o.drags) {
    if (!parse_at(d, 4, &n, &frame)) return malformed("--drag", "X0,Y0,X1,Y1@FRAME", d);
    script->push_back(
        {frame,
         {mouse_button(SDL_MOUSEBUTTONDOWN, SDL_BUTTON_LEFT, n[0], n[1]), mouse_motion(n[2], n[3]),
          mouse_button(SDL_MOUSEBUTTONUP, SDL_BUTTON_LEFT, n[2], n[3])}});
  }
  for (const std::string& k : o.keys) {
    std::vector<int> none;
    if (k.size() < 3 || k[1] != '@' || !parse_at(k.substr(1), 0, &none, &frame)) {
      return malformed("--key", "one character and @FRAME, e.g. g@120", k);
    }
    SDL_Event e{};
    e.type = SDL_KEYDOWN;
    e.key.keysym.sym = k[0] == ' ' ? SDLK_SPACE : static_cast<SDL_Keycode>(k[0]);
    script->push_back({frame, {e}});
  }
  return true;
}

// ---- the game --------------------------------------------------------------

struct Agent {
  Vec2 position;
  Vec2 target;  // where the player sent it (the formation's centre)
  Vec2 goal;    // its own spot in the formation, or the target
  bool has_goal = false;
  bool arrived = false;
  bool selected = false;
  std::vector<Vec2> path;  // the planned path; path[next] is the next corner
  std::size_t next = 0;
  RequestId request;  // the pending request, or null
  std::vector<Vec2> trail;
};

struct Layers {
  bool obstacles = true, inflated = true, roadmap = false, paths = true, pending = true, trails = true;
};

struct Stats {
  int frames = 0;
  int requests = 0;
  int found = 0;
  int failed = 0;
  int graph_switches = 0;
  std::vector<double> tick_micros;
  std::uint64_t max_tick_expansions = 0;
  double min_clearance = std::numeric_limits<double>::infinity();
};

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(std::ceil(q * static_cast<double>(values.size()))) - 1;
  return values[std::min(index, values.size() - 1)];
}

class Game {
 public:
  Game(const Options& options, NavWorld& world, std::vector<GraphSpec> graphs)
      : options_(options), world_(world), service_(world), graphs_(std::move(graphs)) {}

  Status start(Bounds bounds);
  void handle(const SDL_Event& e);
  void step();
  void render(SdlDraw& draw);
  bool quit() const { return quit_; }
  bool screenshot_requested() {
    const bool r = screenshot_requested_;
    screenshot_requested_ = false;
    return r;
  }
  void print_summary() const;
#if NAVCORE_GAME_LOOP_HAVE_FCL
  void set_clearance(std::unique_ptr<ClearanceService> c) { clearance_ = std::move(c); }
#endif

 private:
  RoadmapOptions roadmap_options() const { return {graphs_[graph_], options_.radius}; }
  std::shared_ptr<const Roadmap> roadmap() {
    std::shared_ptr<const Roadmap> rm;
    if (!world_.roadmap(roadmap_options(), &rm).is_ok()) return nullptr;
    return rm;
  }
  void send_selected(Vec2 target);
  void plan(Agent& a);
  void collect_results();
  void move_agents();

  const Options& options_;
  NavWorld& world_;
  QueryService service_;
  std::vector<GraphSpec> graphs_;
  std::size_t graph_ = 0;
  std::vector<Agent> agents_;
  Layers layers_;
  Stats stats_;
  TickReport last_tick_;
  ViewTransform view_;
  bool paused_ = false;
  bool quit_ = false;
  bool screenshot_requested_ = false;
  bool dragging_ = false;
  Vec2 drag_from_, drag_to_;  // pixels
  std::optional<Vec2> last_target_;
  std::string message_;
#if NAVCORE_GAME_LOOP_HAVE_FCL
  std::unique_ptr<ClearanceService> clearance_;
#endif
};

Status Game::start(Bounds bounds) {
  view_ =
      ViewTransform::fit(bounds, {0.0, static_cast<double>(kHudHeight), static_cast<double>(options_.width),
                                  static_cast<double>(options_.height - kHudHeight - kLegendHeight)});
  // Level load: the roadmap and the service's search memory, before the first frame's tick.
  if (Status st = service_.prepare(roadmap_options()); !st)
    return Status::invalid("the level has no roadmap for radius " + std::to_string(options_.radius) + ": " +
                           st.message);
  const auto rm = roadmap();
  if (!rm) return Status::invalid("the level has no roadmap for radius " + std::to_string(options_.radius));
  // Agents at random free spots, apart from each other.
  std::mt19937 rng(options_.seed);
  std::uniform_real_distribution<double> x(bounds.lo.x, bounds.hi.x), y(bounds.lo.y, bounds.hi.y);
  for (int tries = 0; tries < 100000 && static_cast<int>(agents_.size()) < options_.agents; ++tries) {
    const Vec2 p{x(rng), y(rng)};
    if (rm->is_blocked(p)) continue;
    const bool crowded = std::any_of(agents_.begin(), agents_.end(), [&](const Agent& a) {
      return distance(a.position, p) < 3.0 * std::max(options_.radius, 0.1);
    });
    if (crowded) continue;
    Agent a;
    a.position = p;
    a.trail.push_back(p);
    agents_.push_back(std::move(a));
  }
  if (static_cast<int>(agents_.size()) < options_.agents) {
    return Status::invalid("found room for only " + std::to_string(agents_.size()) + " of " +
                           std::to_string(options_.agents) + " agents");
  }
  return Status::success();
}

void Game::plan(Agent& a) {
  if (!a.request.is_null()) {
    service_.cancel(a.request);
    service_.release(a.request);
  }
  RequestOptions ro;
  ro.roadmap = roadmap_options();
  ro.snap_to_free = true;
  // A spanner's paths zigzag across open ground: pull them taut.
  ro.smooth = ro.roadmap.graph.kind == GraphKind::theta || ro.roadmap.graph.kind == GraphKind::yao;
  a.request = service_.request(a.position, a.goal, ro);
  a.arrived = false;
  ++stats_.requests;
}

void Game::send_selected(Vec2 target) {
  last_target_ = target;
  const auto rm = roadmap();
  // Goals in a small hexagonal formation around the target, nearest first,
  // skipping spots inside the inflated obstacles.
  const double spacing = 2.5 * std::max(options_.radius, 0.1);
  std::vector<Vec2> spots;
  for (int ring = 0; ring < 12; ++ring) {
    for (int i = -ring; i <= ring; ++i) {
      for (int j = -ring; j <= ring; ++j) {
        if (std::max({std::abs(i), std::abs(j), std::abs(i + j)}) != ring) continue;
        const Vec2 p = target + spacing * Vec2{i + 0.5 * j, 0.8660254037844386 * j};
        if (!rm || !rm->is_blocked(p)) spots.push_back(p);
      }
    }
  }
  std::size_t next_spot = 0;
  for (Agent& a : agents_) {
    if (!a.selected) continue;
    a.target = target;
    a.goal = next_spot < spots.size() ? spots[next_spot++] : target;
    a.has_goal = true;
    plan(a);
  }
}

void Game::handle(const SDL_Event& e) {
  switch (e.type) {
    case SDL_QUIT:
      quit_ = true;
      break;
    case SDL_MOUSEBUTTONDOWN:
      if (e.button.button == SDL_BUTTON_LEFT) {
        dragging_ = true;
        drag_from_ = drag_to_ = {static_cast<double>(e.button.x), static_cast<double>(e.button.y)};
      } else if (e.button.button == SDL_BUTTON_RIGHT) {
        send_selected(view_.to_world({static_cast<double>(e.button.x), static_cast<double>(e.button.y)}));
      }
      break;
    case SDL_MOUSEMOTION:
      if (dragging_) drag_to_ = {static_cast<double>(e.motion.x), static_cast<double>(e.motion.y)};
      break;
    case SDL_MOUSEBUTTONUP:
      if (e.button.button == SDL_BUTTON_LEFT && dragging_) {
        dragging_ = false;
        drag_to_ = {static_cast<double>(e.button.x), static_cast<double>(e.button.y)};
        const bool click = distance(drag_from_, drag_to_) < 4.0;
        const Vec2 lo{std::min(drag_from_.x, drag_to_.x), std::min(drag_from_.y, drag_to_.y)};
        const Vec2 hi{std::max(drag_from_.x, drag_to_.x), std::max(drag_from_.y, drag_to_.y)};
        const double pick_px = std::max(6.0, view_.pixels(options_.radius) + 3.0);
        for (Agent& a : agents_) {
          const Vec2 p = view_.to_pixels(a.position);
          a.selected = click ? distance(p, drag_to_) <= pick_px
                             : (p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y);
        }
      }
      break;
    case SDL_KEYDOWN: {
      const SDL_Keycode k = e.key.keysym.sym;
      if (k == SDLK_ESCAPE || k == SDLK_q) quit_ = true;
      if (k == SDLK_SPACE) paused_ = !paused_;
      if (k == SDLK_p) screenshot_requested_ = true;
      if (k == SDLK_a) {
        for (Agent& a : agents_) a.selected = true;
      }
      if (k == SDLK_1) layers_.obstacles = !layers_.obstacles;
      if (k == SDLK_2) layers_.inflated = !layers_.inflated;
      if (k == SDLK_3) layers_.roadmap = !layers_.roadmap;
      if (k == SDLK_4) layers_.paths = !layers_.paths;
      if (k == SDLK_5) layers_.pending = !layers_.pending;
      if (k == SDLK_6) layers_.trails = !layers_.trails;
      if (k == SDLK_g && graphs_.size() > 1) {
        graph_ = (graph_ + 1) % graphs_.size();
        ++stats_.graph_switches;
        // The new roadmap and its search memory now, not inside the next tick.
        if (Status st = service_.prepare(roadmap_options()); !st)
          std::fprintf(stderr, "graph %s: %s\n", to_string(graphs_[graph_]).c_str(), st.message.c_str());
        // Replan every agent still under way on the new roadmap.
        for (Agent& a : agents_) {
          if (a.has_goal && !a.arrived) plan(a);
        }
      } else if (k == SDLK_g) {
        message_ = "ONE ROADMAP ONLY";
      }
      break;
    }
    default:
      break;
  }
}

void Game::collect_results() {
  for (Agent& a : agents_) {
    if (a.request.is_null()) continue;
    const PathResult* r = service_.result(a.request);
    if (!r) continue;  // still pending (or cancelled, which plan() released)
    if (r->status == StatusCode::ok) {
      ++stats_.found;
      a.path = r->path;
      a.next = a.path.size() > 1 ? 1 : a.path.size();
      a.goal = r->goal_used;
      // The path starts where the agent stood when it asked; it has not moved since.
    } else if (r->status == StatusCode::unreachable && !(a.goal == a.target)) {
      // Its formation spot is free but cut off (e.g. inside a closed room):
      // head for the target itself instead.
      service_.release(a.request);
      a.request = {};
      a.goal = a.target;
      plan(a);
      continue;
    } else {
      ++stats_.failed;
      a.path.clear();
      a.has_goal = false;
      message_ = std::string("PATH ") + to_string(r->status);
    }
    service_.release(a.request);
    a.request = {};
  }
}

void Game::move_agents() {
  for (Agent& a : agents_) {
    if (!a.has_goal || a.arrived || !a.request.is_null()) continue;
    double left = options_.speed * kTickSeconds;
    while (left > 0 && a.next < a.path.size()) {
      const Vec2 to = a.path[a.next];
      const double d = distance(a.position, to);
      if (d <= left) {
        a.position = to;
        left -= d;
        ++a.next;
      } else {
        a.position = a.position + (left / d) * (to - a.position);
        left = 0;
      }
    }
    if (a.next >= a.path.size()) a.arrived = true;
    if (distance(a.trail.back(), a.position) > 0.05) a.trail.push_back(a.position);
  }
#if NAVCORE_GAME_LOOP_HAVE_FCL
  // Every agent's distance to the obstacles, moving or not, measured by FCL.
  for (const Agent& a : agents_) {
    double c = 0.0;
    if (clearance_ && clearance_->point_clearance(a.position, &c).is_ok()) {
      stats_.min_clearance = std::min(stats_.min_clearance, c);
    }
  }
#endif
}

void Game::step() {
  ++stats_.frames;
  if (paused_) return;
  TickBudget budget;
  budget.expansions = options_.budget_expansions;
  budget.micros = options_.budget_micros;
  last_tick_ = service_.tick(budget);
  stats_.tick_micros.push_back(last_tick_.micros);
  stats_.max_tick_expansions = std::max(stats_.max_tick_expansions, last_tick_.expansions);
  collect_results();
  move_agents();
}

void Game::render(SdlDraw& draw) {
  DrawStyle style;
  style.background = {0.96f, 0.96f, 0.94f, 1.0f};
  draw.set_view(view_);
  draw.clear(style.background);
  const auto rm = roadmap();
  if (layers_.inflated && rm && options_.radius > 0) draw_inflated(draw, *rm, style);
  if (layers_.obstacles) draw_obstacles(draw, world_, style);
  if (layers_.roadmap && rm) draw_roadmap(draw, *rm, style);
  if (layers_.pending) draw_pending(draw, service_, style);
  const Color trail{0.45f, 0.45f, 0.75f, 0.6f};
  const Color agent_fill{0.15f, 0.55f, 0.85f, 1.0f};
  const Color selected{1.0f, 0.75f, 0.05f, 1.0f};
  for (const Agent& a : agents_) {
    if (layers_.trails && a.trail.size() > 1) draw_path(draw, a.trail, trail, 1.0);
    if (layers_.paths && a.has_goal && !a.arrived && a.next < a.path.size()) {
      std::vector<Vec2> rest = {a.position};
      rest.insert(rest.end(), a.path.begin() + static_cast<std::ptrdiff_t>(a.next), a.path.end());
      draw_path(draw, rest, style.path, style.path_px);
    }
    if (a.has_goal) {
      const double s = 4.0 / view_.scale;  // a 4-pixel cross
      draw.segment(a.goal - Vec2{s, s}, a.goal + Vec2{s, s}, style.path, 1.5);
      draw.segment(a.goal - Vec2{s, -s}, a.goal + Vec2{s, -s}, style.path, 1.5);
    }
  }
  for (const Agent& a : agents_) {
    const double r = std::max(options_.radius, 2.5 / view_.scale);  // at least 5 pixels across
    draw.solid_circle(a.position, r, agent_fill);
    draw.circle(a.position, r, a.selected ? selected : Color{0.05f, 0.2f, 0.35f, 1.0f},
                a.selected ? 2.5 : 1.0);
  }
  if (dragging_) {
    draw.pixel_rect(drag_from_.x, drag_from_.y, drag_to_.x, drag_to_.y, selected.with_alpha(0.15f), true);
    draw.pixel_rect(drag_from_.x, drag_from_.y, drag_to_.x, drag_to_.y, selected, false);
  }

  // The HUD: tick time and work against the budget, then the state.
  draw.pixel_rect(0, 0, options_.width, kHudHeight - 4, {0.12f, 0.13f, 0.16f, 0.92f}, true);
  char line[256];
  // The last tick, and the slowest of the last second (a single tick is
  // usually too quick to read).
  const std::size_t recent = std::min<std::size_t>(stats_.tick_micros.size(), 60);
  const double recent_max =
      recent ? *std::max_element(stats_.tick_micros.end() - static_cast<std::ptrdiff_t>(recent),
                                 stats_.tick_micros.end())
             : 0.0;
  std::snprintf(line, sizeof line,
                "TICK %6.1f US (1S MAX %6.1f) / BUDGET %.0f US  EXP %3llu / %llu  PENDING %u",
                last_tick_.micros, recent_max, options_.budget_micros,
                static_cast<unsigned long long>(last_tick_.expansions),
                static_cast<unsigned long long>(options_.budget_expansions), last_tick_.pending);
  draw.pixel_text(8, 4, line, 2, {0.95f, 0.95f, 0.95f, 1.0f});
  int arrived = 0, chosen = 0;
  for (const Agent& a : agents_) {
    arrived += a.has_goal && a.arrived ? 1 : 0;
    chosen += a.selected ? 1 : 0;
  }
  std::string clear_text = "-";
  if (std::isfinite(stats_.min_clearance)) {
    char c[32];
    std::snprintf(c, sizeof c, "%.3f", stats_.min_clearance);
    clear_text = c;
  }
  std::snprintf(line, sizeof line, "FRAME %d  %s  R %.2f  AGENTS %zu SEL %d ARRIVED %d  MIN CLEAR %s%s",
                stats_.frames, to_string(graphs_[graph_]).c_str(), options_.radius, agents_.size(), chosen,
                arrived, clear_text.c_str(), paused_ ? "  PAUSED" : "");
  draw.pixel_text(8, 22, line, 2, {0.75f, 0.85f, 1.0f, 1.0f});
  draw.pixel_text(
      8, options_.height - kLegendHeight + 4,
      "DRAG SELECT  RIGHT CLICK GO  G ROADMAP  1 OBST 2 INFL 3 GRAPH 4 PATHS 5 PENDING 6 TRAILS  A ALL  "
      "SPACE PAUSE  P SHOT  Q QUIT",
      1, {0.3f, 0.3f, 0.35f, 1.0f});
  if (!message_.empty()) {  // the last notice, above the legend's right end
    draw.pixel_text(options_.width - 8 - 2 * demo::text_width(message_), options_.height - kLegendHeight - 16,
                    message_, 2, {0.75f, 0.1f, 0.2f, 1.0f});
  }
}

void Game::print_summary() const {
  int with_goal = 0, arrived = 0;
  for (const Agent& a : agents_) {
    with_goal += a.has_goal ? 1 : 0;
    arrived += a.has_goal && a.arrived ? 1 : 0;
  }
  char clearance[32] = "n/a";
  if (std::isfinite(stats_.min_clearance))
    std::snprintf(clearance, sizeof clearance, "%.6f", stats_.min_clearance);
  std::printf(
      "game_loop: frames=%d agents=%zu arrived=%d/%d requests=%d found=%d failed=%d graph_switches=%d "
      "tick_us_p50=%.1f tick_us_p99=%.1f tick_us_max=%.1f budget_us=%.0f max_tick_expansions=%llu "
      "budget_expansions=%llu radius=%g min_clearance=%s roadmaps=%zu\n",
      stats_.frames, agents_.size(), arrived, with_goal, stats_.requests, stats_.found, stats_.failed,
      stats_.graph_switches, percentile(stats_.tick_micros, 0.5), percentile(stats_.tick_micros, 0.99),
      percentile(stats_.tick_micros, 1.0), options_.budget_micros,
      static_cast<unsigned long long>(stats_.max_tick_expansions),
      static_cast<unsigned long long>(options_.budget_expansions), options_.radius, clearance,
      graphs_.size());
}

// Writes the canvas (ARGB8888, opaque) as a PNG through cairo when the name
// ends in ".png" and cairo is built in, else as a BMP (SDL's own format).
bool save_canvas(SDL_Surface* canvas, const std::string& path) {
  const bool png = path.size() > 4 && path.compare(path.size() - 4, 4, ".png") == 0;
  if (!png) return SDL_SaveBMP(canvas, path.c_str()) == 0;
#if NAVCORE_GAME_LOOP_HAVE_CAIRO
  // SDL's ARGB8888 is one native-endian 32-bit word per pixel, as cairo's
  // ARGB32; every pixel is opaque, so premultiplication changes nothing.
  if (SDL_LockSurface(canvas) != 0) return false;
  cairo_surface_t* image = cairo_image_surface_create_for_data(
      static_cast<unsigned char*>(canvas->pixels), CAIRO_FORMAT_ARGB32, canvas->w, canvas->h, canvas->pitch);
  const bool ok = cairo_surface_write_to_png(image, path.c_str()) == CAIRO_STATUS_SUCCESS;
  cairo_surface_destroy(image);
  SDL_UnlockSurface(canvas);
  return ok;
#else
  SDL_SetError("this build writes BMP screenshots only (no cairo)");
  return false;
#endif
}

int input_error(const std::string& message) {
  std::fprintf(stderr, "game_loop: %s\n", message.c_str());
  return kExitInputError;
}

struct SdlSession {
  SDL_Window* window = nullptr;
  SDL_Surface* canvas = nullptr;
  SDL_Renderer* renderer = nullptr;
  ~SdlSession() {
    if (renderer) SDL_DestroyRenderer(renderer);
    if (canvas) SDL_FreeSurface(canvas);
    if (window) SDL_DestroyWindow(window);
    SDL_Quit();
  }
};

int run(const Options& o) {
  std::vector<ScriptedEvent> script;
  std::string error;
  if (!build_script(o, &script, &error)) return input_error(error);
  GraphSpec first;
  if (Status s = parse_graph_spec(o.graph, &first); !s) return input_error("--graph: " + s.message);

  NavWorld world;
  std::string level_name = o.scene;
#if NAVCORE_GAME_LOOP_HAVE_BOX2D
  // A R.U.B.E. level: its static bodies ingested from a b2World, the
  // "boundary" loop (when there is one) as the walkable outline.
  b2World physics(b2Vec2(0.0f, 0.0f));
  std::unique_ptr<box2d::Box2DWorldAdapter> adapter;
  if (!o.level.empty()) {
    level_name = o.level;
    box2d::RubeScene rube;
    box2d::RubeLoadOptions load;
    load.apply_gravity = false;  // top-down
    if (Status s = box2d::load_rube_file(o.level, physics, &rube, load); !s) return input_error(s.message);
    box2d::IngestOptions ingest;
    if (const box2d::RubeFixture* b = rube.find_fixture("boundary")) ingest.boundary_fixture = b->fixture;
    adapter = std::make_unique<box2d::Box2DWorldAdapter>(physics, world, ingest);
    if (Status s = adapter->sync(); !s) return input_error(o.level + ": " + s.message);
  }
#else
  if (!o.level.empty())
    return input_error("--level needs the Box2D integration (libbox2d-dev), not in this build");
#endif
  if (o.level.empty()) {
    Scene scene;
    if (Status s = io::load_scene_file(o.scene, &scene); !s) return input_error(s.message);
    if (Status s = world.load_scene(scene); !s) return input_error(o.scene + ": " + s.message);
  }
  // The roadmaps to switch between: the chosen one, then visibility / theta:12 / clearance
  // where this build of navcore has them.
  std::vector<GraphSpec> graphs = {first};
  for (const char* other : {"visibility", "theta:12", "clearance"}) {
    GraphSpec g;
    std::shared_ptr<const Roadmap> rm;
    if (parse_graph_spec(other, &g).is_ok() && !(g == first) && world.roadmap({g, o.radius}, &rm).is_ok()) {
      graphs.push_back(g);
    }
  }
  Bounds bounds = world_bounds(world);
  if (bounds.empty()) bounds = Bounds{{0, 0}, {10, 10}};
  if (!world.boundary())
    bounds = bounds.expanded(0.15 * std::max(bounds.hi.x - bounds.lo.x, bounds.hi.y - bounds.lo.y));

  Game game(o, world, graphs);
  if (Status s = game.start(bounds); !s) return input_error(level_name + ": " + s.message);
#if NAVCORE_GAME_LOOP_HAVE_FCL
  std::unique_ptr<ClearanceService> clearance;
  if (Status s = ClearanceService::build(ClearanceGeometry::from_world(world), &clearance); !s) {
    return input_error(level_name + ": clearance: " + s.message);
  }
  game.set_clearance(std::move(clearance));
#endif

  SdlSession sdl;
  if (SDL_Init(SDL_INIT_VIDEO) != 0) {
    std::fprintf(stderr, "game_loop: SDL_Init: %s\n", SDL_GetError());
    return kExitFailure;
  }
  sdl.window = SDL_CreateWindow("navcore game loop", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, o.width,
                                o.height, 0);
  sdl.canvas = SDL_CreateRGBSurfaceWithFormat(0, o.width, o.height, 32, SDL_PIXELFORMAT_ARGB8888);
  if (!sdl.window || !sdl.canvas || !(sdl.renderer = SDL_CreateSoftwareRenderer(sdl.canvas))) {
    std::fprintf(stderr, "game_loop: SDL: %s\n", SDL_GetError());
    return kExitFailure;
  }
  SdlDraw draw(sdl.renderer, o.width, o.height);

  const auto save = [&](const std::string& path) {
    if (!save_canvas(sdl.canvas, path)) {
      std::fprintf(stderr, "game_loop: cannot write %s: %s\n", path.c_str(), SDL_GetError());
      return false;
    }
    std::fprintf(stderr, "game_loop: wrote %s\n", path.c_str());
    return true;
  };
  bool ok = true;
  for (int frame = 0; o.frames == 0 || frame < o.frames; ++frame) {
    const auto frame_start = std::chrono::steady_clock::now();
    for (const ScriptedEvent& s : script) {
      if (s.frame != frame) continue;
      for (SDL_Event e : s.events) SDL_PushEvent(&e);
    }
    SDL_Event e;
    while (SDL_PollEvent(&e)) game.handle(e);
    if (game.quit()) break;
    game.step();
    game.render(draw);
    SDL_RenderPresent(sdl.renderer);
    if (SDL_Surface* screen = SDL_GetWindowSurface(sdl.window)) {
      SDL_BlitSurface(sdl.canvas, nullptr, screen, nullptr);
      SDL_UpdateWindowSurface(sdl.window);
    }
    const bool last = o.frames != 0 && frame + 1 == o.frames;
    if (!o.screenshot.empty() && (frame == o.screenshot_frame || (o.screenshot_frame < 0 && last))) {
      ok = save(o.screenshot) && ok;
    }
    if (game.screenshot_requested()) ok = save("game_loop_" + std::to_string(frame) + ".bmp") && ok;
    if (o.frames == 0) {  // interactive: hold 60 frames a second
      const auto spent = std::chrono::steady_clock::now() - frame_start;
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(
          std::chrono::duration<double>(kTickSeconds) - spent);
      if (wait.count() > 0) SDL_Delay(static_cast<Uint32>(wait.count()));
    }
  }
  game.print_summary();
  return ok ? kExitOk : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"navcore game loop: agents on a level, budgeted path queries every frame, SDL2 window",
               "game_loop"};
  app.add_option("--scene", o.scene, "navcore.scene/1 level file");
  app.add_option("--level", o.level,
                 "R.U.B.E. (b2dJson) level file, e.g. assets/levels/arena.json; replaces --scene");
  app.add_option("--agents", o.agents, "number of agents")->check(CLI::Range(1, 200));
  app.add_option("--radius", o.radius, "agent radius (world units)")->check(CLI::Range(0.0, 1e6));
  app.add_option("--graph", o.graph, "roadmap: visibility, theta:M or yao:M");
  app.add_option("--budget-expansions", o.budget_expansions, "search expansions per frame");
  app.add_option("--budget-micros", o.budget_micros, "search time per frame (microseconds)")
      ->check(CLI::PositiveNumber);
  app.add_option("--speed", o.speed, "agent speed (world units per second)")->check(CLI::PositiveNumber);
  app.add_option("--frames", o.frames, "run this many frames and exit (0: until the window closes)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--width", o.width, "window width (pixels)")->check(CLI::Range(200, 8192));
  app.add_option("--height", o.height, "window height (pixels)")->check(CLI::Range(150, 8192));
  app.add_option("--seed", o.seed, "agent placement seed");
  app.add_option("--click", o.clicks, "scripted left click X,Y@FRAME (pixels)");
  app.add_option("--right-click", o.right_clicks,
                 "scripted right click X,Y@FRAME (pixels): send the selection");
  app.add_option("--drag", o.drags, "scripted left drag X0,Y0,X1,Y1@FRAME (pixels): box selection");
  app.add_option("--key", o.keys, "scripted key K@FRAME, e.g. g@300");
  app.add_option("--screenshot", o.screenshot, "write the canvas to this file (.png with cairo, else BMP)");
  app.add_option("--screenshot-frame", o.screenshot_frame, "frame of the screenshot (default: the last)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    return input_error(e.what());
  }
  return run(o);
}
