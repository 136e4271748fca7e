#include "harness/observation.h"

#include <gtest/gtest.h>

#include "tests/harness/test_worlds.h"

namespace lipbench {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(Observation, ListsEveryObjectWithItsPositionAndWhoCanReachAndGraspIt) {
  Environment env = testing::two_arm_table(true);
  env.arms[1].allowed_colours = {Colour::red, Colour::green};
  WorldState state = testing::corners_state(env);
  state.objects["blue block"] = OnObject{"red block"};
  state.objects["green block"] = OnSpot{"shelf", "shelf left"};
  std::string text = render_observation(env, state);
  EXPECT_TRUE(contains(text, "- red block: on living room table, top left corner. Reachable by "
                             "robot1, robot2; graspable by robot1, robot2."))
      << text;
  EXPECT_TRUE(contains(text, "- blue block: on red block. Reachable by robot1, robot2; graspable "
                             "by robot1."))
      << text;
  EXPECT_TRUE(contains(text, "- green block: on shelf, shelf left. No arm can reach it; a mobile "
                             "robot must bring it."))
      << text;
  EXPECT_TRUE(contains(text, "robot2: robot arm at the living room table")) << text;
  EXPECT_TRUE(contains(text, "It can grasp only red, green objects.")) << text;
  EXPECT_TRUE(contains(text, "It can grasp objects of any colour.")) << text;
  EXPECT_TRUE(contains(text, "- mobile1: mobile robot at the living room table, carries up to 2 "
                             "objects, carrying nothing."))
      << text;
  EXPECT_TRUE(contains(text, "handover (handover)")) << text;
}

TEST(Observation, ShowsObjectsInBowlsAndOnTrays) {
  Environment env = testing::two_arm_table(true);
  WorldState state = testing::corners_state(env);
  state.objects["green bowl"] = OnSpot{"living room table", "middle"};
  state.objects["red block"] = OnObject{"green bowl"};
  state.objects["yellow block"] = OnRobot{"mobile1"};
  std::string text = render_observation(env, state);
  EXPECT_TRUE(contains(text, "- red block: in green bowl.")) << text;
  EXPECT_TRUE(contains(text, "- yellow block: on mobile1.")) << text;
  EXPECT_TRUE(contains(text, "carrying yellow block.")) << text;
}

}  // namespace
}  // namespace lipbench
