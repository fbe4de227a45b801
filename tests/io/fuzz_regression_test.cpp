// Inputs found by the libFuzzer targets (tests/fuzz, scripts/fuzz.sh), kept
// for ever: each must give a status (or round-trip) exactly as the fuzz
// target's checks demand.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "io_test_util.h"
#include "navcore/io/scene_json.h"

namespace navcore::io {
namespace {

using test::IsOk;

/// The fuzz_scene_json property: a scene that parses is written and read back
/// to the same text.
void expect_round_trip(const std::string& text) {
  Scene scene;
  ASSERT_TRUE(IsOk(parse_scene_json(text, "fuzz.json", &scene)));
  const std::string written = scene_to_json(scene);
  Scene back;
  ASSERT_TRUE(IsOk(parse_scene_json(written, "rewritten.json", &back))) << written;
  EXPECT_EQ(scene_to_json(back), written);
}

// fuzz_scene_json: -0.0 was written as "-0", which reads back as the integer 0.
TEST(FuzzRegression, NegativeZeroRoundTrips) {
  expect_round_trip(R"({"format":"navcore.scene/1","queries":[{"start":[-0.0,1],"goal":[1,1]}]})");
  Scene scene;
  ASSERT_TRUE(IsOk(parse_scene_json(
      scene_to_json(Scene{{}, {ObstacleDef::make_circle("", {-0.0, 0}, -0.0)}, {}, {}}), "w", &scene)));
  EXPECT_TRUE(std::signbit(scene.obstacles[0].center.x));
  EXPECT_TRUE(std::signbit(scene.obstacles[0].radius));
}

}  // namespace
}  // namespace navcore::io
