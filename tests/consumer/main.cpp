// Builds against the installed package and finds one exact path.
#include <cmath>
#include <cstdio>

#include <navcore/box2d.h>
#include <navcore/io/scene_json.h>
#include <navcore/navcore.h>

int main() {
  navcore::NavWorld world;
  if (!world.add_obstacle(navcore::ObstacleDef::make_polygon("box", {{1, -1}, {2, -1}, {2, 1}, {1, 1}})))
    return 1;
  const navcore::PathResult r = world.find_path({{0, 0}, {3, 0}});
  const double expected = 2.0 * std::sqrt(2.0) + 1.0;
  std::printf("consumer: status %s, length %.12f (expected %.12f)\n", navcore::to_string(r.status), r.length,
              expected);
  return r.status == navcore::StatusCode::ok && std::abs(r.length - expected) < 1e-9 ? 0 : 1;
}
