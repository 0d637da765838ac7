// The panel's light colour and strength (app/viewer_core/light_colour.h): split and join give the
// intensity back, the colour's largest channel is 1, a dark light stays white, and a new colour or
// strength changes only what it says.
#include <gtest/gtest.h>

#include "app/viewer_core/light_colour.h"

namespace oc {
namespace {

TEST(LightColour, SplitAndJoinRoundTrip) {
  for (const Vec3& i : {Vec3(30.0f, 28.7f, 26.0f), Vec3(2.0f), Vec3(0.0f, 5.0f, 1.0f)}) {
    const LightColour c = split_light(i);
    EXPECT_FLOAT_EQ(std::max({c.colour.x, c.colour.y, c.colour.z}), 1.0f);
    const Vec3 back = join_light(c);
    EXPECT_NEAR(back.x, i.x, 1e-5f * (1.0f + i.x));
    EXPECT_NEAR(back.y, i.y, 1e-5f * (1.0f + i.y));
    EXPECT_NEAR(back.z, i.z, 1e-5f * (1.0f + i.z));
  }
  const LightColour dark = split_light(Vec3(0.0f));
  EXPECT_EQ(dark.strength, 0.0f);
  EXPECT_EQ(dark.colour.x, 1.0f);
}

TEST(LightColour, ColourAndStrengthChangeOnlyTheirPart) {
  LightColour c = split_light(Vec3(30.0f, 28.7f, 26.0f));
  c.strength = 60.0f;  // twice as bright, same colour
  const Vec3 twice = join_light(c);
  EXPECT_NEAR(twice.x, 60.0f, 1e-4f);
  EXPECT_NEAR(twice.y / twice.x, 28.7f / 30.0f, 1e-6f);
  c.colour = Vec3(0.5f, 0.25f, 0.0f);  // a colour whose largest channel is not 1: rescaled
  const Vec3 orange = join_light(c);
  EXPECT_NEAR(orange.x, 60.0f, 1e-4f);
  EXPECT_NEAR(orange.y, 30.0f, 1e-4f);
  EXPECT_EQ(orange.z, 0.0f);
  c.colour = Vec3(0.0f);  // all black: white at that strength, never a NaN
  const Vec3 white = join_light(c);
  EXPECT_EQ(white.x, 60.0f);
  EXPECT_EQ(white.z, 60.0f);
}

}  // namespace
}  // namespace oc
