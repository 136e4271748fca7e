#include "harness/skill.h"

#include <gtest/gtest.h>

#include <set>

#include "tests/harness/test_worlds.h"

namespace lipbench {
namespace {

TEST(SkillParsing, ParsesEveryForm) {
  EXPECT_EQ(*parse_skill("pick_and_place(red block, middle)"),
            Skill::pick_and_place("red block", "middle"));
  EXPECT_EQ(*parse_skill("transport(green block, kitchen counter)"),
            Skill::transport("green block", "kitchen counter"));
  EXPECT_EQ(*parse_skill("stay()"), Skill::stay());
  EXPECT_EQ(*parse_skill("done()"), Skill::done());
}

TEST(SkillParsing, IgnoresWhitespaceAroundNamesAndArguments) {
  EXPECT_EQ(*parse_skill("  pick_and_place (  red   block ,top left corner )  "),
            Skill::pick_and_place("red block", "top left corner"));
  EXPECT_EQ(*parse_skill("stay( )"), Skill::stay());
}

TEST(SkillParsing, PrintingAndParsingRoundTripsTheWholeSkillSet) {
  Environment env = testing::two_arm_table(true);
  for (const Skill& skill : enumerate_skill_set(env)) {
    auto parsed = parse_skill(to_string(skill));
    ASSERT_TRUE(parsed) << to_string(skill);
    EXPECT_EQ(*parsed, skill);
  }
}

TEST(SkillParsing, MalformedStringsSayWhatWasExpected) {
  for (const char* text : {"pick_and_place red block", "", "jump(red block)", "pick_and_place(a, b",
                           "f(g(x))"}) {
    auto r = parse_skill(text);
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find("expected pick_and_place(<object>, <target>)"),
              std::string::npos)
        << r.error().message;
  }
}

TEST(SkillParsing, WrongArgumentCountsAreNamed) {
  auto r = parse_skill("pick_and_place(red block)");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("pick_and_place takes 2 arguments, got 1"), std::string::npos);
  auto s = parse_skill("stay(robot1)");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("stay takes 0 arguments"), std::string::npos);
  EXPECT_FALSE(parse_skill("pick_and_place(red block, )"));
}

TEST(SkillNames, UnknownObjectsSpotsAndAreasAreNamed) {
  Environment env = testing::two_arm_table(true);
  EXPECT_TRUE(check_skill_names(env, Skill::pick_and_place("red block", "middle")));
  EXPECT_EQ(check_skill_names(env, Skill::pick_and_place("purple block", "middle")).error().message,
            "unknown object 'purple block'");
  EXPECT_EQ(check_skill_names(env, Skill::pick_and_place("red block", "moon")).error().message,
            "unknown target 'moon' (not an object or a spot)");
  EXPECT_EQ(check_skill_names(env, Skill::transport("red block", "garage")).error().message,
            "unknown area 'garage'");
}

TEST(SkillSet, EnumeratesPlacementsTransportsStayAndDone) {
  Environment env = testing::two_arm_table(true);
  auto skills = enumerate_skill_set(env);
  std::set<Skill> unique(skills.begin(), skills.end());
  EXPECT_EQ(unique.size(), skills.size()) << "no duplicates";
  // Reachable spots: 5 table spots + handover (the far end and the shelf are out of reach).
  const std::size_t spots = 6, blocks = 4, bowls = 1, objects = blocks + bowls;
  const std::size_t placements = objects * spots + blocks * (objects - 1);
  const std::size_t transports = objects * env.areas.size();
  EXPECT_EQ(skills.size(), placements + transports + 2);
  EXPECT_EQ(skills[skills.size() - 2], Skill::stay());
  EXPECT_EQ(skills.back(), Skill::done());
  EXPECT_TRUE(unique.count(Skill::pick_and_place("red block", "green bowl")));
  EXPECT_FALSE(unique.count(Skill::pick_and_place("green bowl", "red block")));
  EXPECT_FALSE(unique.count(Skill::pick_and_place("red block", "far end")));
}

TEST(SkillSet, HasNoTransportsWithoutMobileRobots) {
  Environment env = testing::two_arm_table(false);
  for (const Skill& s : enumerate_skill_set(env)) EXPECT_NE(s.kind, SkillKind::transport);
}

}  // namespace
}  // namespace lipbench
