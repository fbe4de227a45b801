// libFuzzer target: R.U.B.E. scene loading must return a status for any
// input (no crash, no Box2D assertion, no sanitizer report). A file that
// loads must leave only shapes the Box2D ingest converts, and a failed load
// must leave the b2World empty.
#include <box2d/box2d.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "navcore/box2d.h"
#include "navcore/rube.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  b2World world(b2Vec2(0.0f, 0.0f));
  navcore::box2d::RubeScene scene;
  if (!navcore::box2d::load_rube(text, "fuzz.json", world, &scene).is_ok()) {
    if (world.GetBodyCount() != 0) std::abort();
    return 0;
  }
  if (static_cast<std::size_t>(world.GetBodyCount()) != scene.bodies.size()) std::abort();
  navcore::NavWorld nav;
  navcore::box2d::ingest(world, nav);  // warnings are fine; it must not crash
  world.Step(1.0f / 60.0f, 4, 2);
  return 0;
}
