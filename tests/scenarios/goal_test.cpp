#include "harness/goal.h"

#include <gtest/gtest.h>

#include "scenarios/scenario.h"

namespace lipbench {
namespace {

using nlohmann::json;

const std::string kScenarios = std::string(LIPBENCH_SOURCE_DIR) + "/scenarios";

/// Environment A (and C for areas) from the shipped files, with every object.
class GoalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto a = load_environment_file(kScenarios + "/environments/A.json");
    ASSERT_TRUE(a) << a.error().message;
    a_ = *a;
    auto c = load_environment_file(kScenarios + "/environments/C.json");
    ASSERT_TRUE(c) << c.error().message;
    c_ = *c;
  }

  Result<Goal> parse(const json& goal, const EnvironmentData& data) const {
    return parse_goal(goal, {data.env, data.clockwise_rings, "g.json", "instructions[0].goal"});
  }
  Goal goal(const json& j, const EnvironmentData* data = nullptr) const {
    auto g = parse(j, data ? *data : a_);
    EXPECT_TRUE(g) << (g ? "" : g.error().message);
    return g ? *g : Goal{};
  }
  /// All objects off the table's goal spots: blocks and bowls on the sides and the handover.
  WorldState base() const {
    WorldState s;
    s.objects["red block"] = OnSpot{kTable, "left side"};
    s.objects["blue block"] = OnSpot{kTable, "right side"};
    s.objects["yellow block"] = OnSpot{kTable, "top side"};
    s.objects["green block"] = OnSpot{kTable, "bottom side"};
    s.objects["red bowl"] = OnSpot{kTable, "handover"};
    s.objects["blue bowl"] = OnRobot{"nobody"};
    s.objects["yellow bowl"] = OnRobot{"nobody"};
    s.objects["green bowl"] = OnRobot{"nobody"};
    return s;
  }
  bool holds(const Goal& g, const WorldState& s) const { return evaluate(g, a_.env, s).satisfied; }

  static inline const std::string kTable = "living room table";
  EnvironmentData a_, c_;
};

TEST_F(GoalTest, OnSpotHoldsOnlyDirectlyOnThatSpot) {
  Goal g = goal(json::parse(R"([{"on": ["red block", "middle"]}])"));
  WorldState s = base();
  EXPECT_FALSE(holds(g, s));
  s.objects["red block"] = OnSpot{kTable, "middle"};
  EXPECT_TRUE(holds(g, s));
  // On top of a block that stands on the middle is not directly on the spot.
  s.objects["blue block"] = OnSpot{kTable, "middle"};
  s.objects["red block"] = OnObject{"blue block"};
  EXPECT_FALSE(holds(g, s));
}

TEST_F(GoalTest, AreaQualifiedSpotNeedsTheRightArea) {
  Goal g = goal(
      json::parse(
          R"([{"on_spot": {"object": "red block", "area": "kitchen counter", "spot": "middle"}}])"),
      &c_);
  WorldState s = base();
  s.objects["red block"] = OnSpot{kTable, "middle"};
  EXPECT_FALSE(evaluate(g, c_.env, s).satisfied);
  s.objects["red block"] = OnSpot{"kitchen counter", "middle"};
  EXPECT_TRUE(evaluate(g, c_.env, s).satisfied);
}

TEST_F(GoalTest, OnObjectHoldsOnlyDirectlyOnIt) {
  Goal g = goal(json::parse(R"([{"on": ["yellow block", "red block"]}])"));
  WorldState s = base();
  s.objects["yellow block"] = OnObject{"red block"};
  EXPECT_TRUE(holds(g, s));
  s.objects["blue block"] = OnObject{"red block"};
  s.objects["yellow block"] = OnObject{"blue block"};
  EXPECT_FALSE(holds(g, s));
}

TEST_F(GoalTest, StackChecksOrderBaseSpotAndClearTop) {
  Goal g = goal(json::parse(R"([{"stack": ["red block", "yellow block"], "at": "middle"}])"));
  WorldState s = base();
  s.objects["red block"] = OnSpot{kTable, "middle"};
  s.objects["yellow block"] = OnObject{"red block"};
  EXPECT_TRUE(holds(g, s));
  // Wrong order.
  s.objects["yellow block"] = OnSpot{kTable, "middle"};
  s.objects["red block"] = OnObject{"yellow block"};
  EXPECT_FALSE(holds(g, s));
  // Right order on the wrong spot.
  s.objects["red block"] = OnSpot{kTable, "top left corner"};
  s.objects["yellow block"] = OnObject{"red block"};
  EXPECT_FALSE(holds(g, s));
  // Something on the top: the tower is not exactly these blocks.
  s.objects["red block"] = OnSpot{kTable, "middle"};
  s.objects["green block"] = OnObject{"yellow block"};
  EXPECT_FALSE(holds(g, s));
}

TEST_F(GoalTest, StackWithoutSpotNeedsTheBottomDirectlyOnSomeSpot) {
  Goal g = goal(json::parse(R"([{"stack": ["blue block", "green block"]}])"));
  WorldState s = base();
  s.objects["green block"] = OnObject{"blue block"};
  EXPECT_TRUE(holds(g, s));
  s.objects["blue block"] = OnObject{"red block"};
  EXPECT_FALSE(holds(g, s));
}

TEST_F(GoalTest, InBowlHoldsOnlyInsideThatBowl) {
  Goal g = goal(json::parse(R"([{"in": ["red block", "red bowl"]}])"));
  WorldState s = base();
  EXPECT_FALSE(holds(g, s));
  s.objects["red block"] = OnObject{"red bowl"};
  EXPECT_TRUE(holds(g, s));
}

TEST_F(GoalTest, DistinctSpotsAcceptsAnyDifferentChoiceAmongTheSet) {
  Goal g = goal(json::parse(R"([{"distinct_spots": {"objects": ["green block", "blue block"],
      "among": ["top left corner", "top right corner", "bottom right corner", "bottom left corner"]}}])"));
  WorldState s = base();
  s.objects["green block"] = OnSpot{kTable, "bottom right corner"};
  s.objects["blue block"] = OnSpot{kTable, "top left corner"};
  EXPECT_TRUE(holds(g, s));
  s.objects["blue block"] = OnSpot{kTable, "top right corner"};
  EXPECT_TRUE(holds(g, s));
  s.objects["blue block"] = OnSpot{kTable, "middle"};
  EXPECT_FALSE(holds(g, s));
  s.objects["blue block"] = OnObject{"green block"};  // same corner, stacked
  EXPECT_FALSE(holds(g, s));
}

TEST_F(GoalTest, ClockwiseFollowsTheRingFromTheStart) {
  Goal g = goal(json::parse(R"([{"clockwise": {"objects": ["red block", "blue block",
      "yellow block", "green block"], "start": "top right corner"}}])"));
  ASSERT_EQ(g.atoms.size(), 1u);
  EXPECT_EQ(g.atoms[0].spots, (std::vector<std::string>{"top right corner", "bottom right corner",
                                                        "bottom left corner", "top left corner"}));
  WorldState s = base();
  s.objects["red block"] = OnSpot{kTable, "top right corner"};
  s.objects["blue block"] = OnSpot{kTable, "bottom right corner"};
  s.objects["yellow block"] = OnSpot{kTable, "bottom left corner"};
  s.objects["green block"] = OnSpot{kTable, "top left corner"};
  EXPECT_TRUE(holds(g, s));
  // Counterclockwise placement from the same start is rejected.
  s.objects["blue block"] = OnSpot{kTable, "top left corner"};
  s.objects["green block"] = OnSpot{kTable, "bottom right corner"};
  EXPECT_FALSE(holds(g, s));
}

TEST_F(GoalTest, CounterclockwiseRunsTheRingBackwards) {
  Goal g = goal(json::parse(R"([{"counterclockwise": {"objects": ["green block", "yellow block",
      "blue block"], "start": "bottom left corner"}}])"));
  EXPECT_EQ(g.atoms[0].spots, (std::vector<std::string>{"bottom left corner", "bottom right corner",
                                                        "top right corner"}));
}

TEST_F(GoalTest, InRoomNeedsTheObjectToRestThereNotOnARobot) {
  Goal g = goal(json::parse(R"([{"in_room": ["red block", "kitchen"]}])"), &c_);
  WorldState s = base();
  EXPECT_FALSE(evaluate(g, c_.env, s).satisfied);
  s.objects["red block"] = OnRobot{"mobile2"};
  EXPECT_FALSE(evaluate(g, c_.env, s).satisfied);
  s.objects["red block"] = OnSpot{"kitchen counter", "handover"};
  EXPECT_TRUE(evaluate(g, c_.env, s).satisfied);
  s.objects["blue block"] = OnSpot{"kitchen counter", "middle"};
  s.objects["red block"] = OnObject{"blue block"};
  EXPECT_TRUE(evaluate(g, c_.env, s).satisfied);
}

TEST_F(GoalTest, EvaluateDescribesEachUnsatisfiedAtom) {
  Goal g = goal(
      json::parse(R"([{"on": ["red block", "middle"]}, {"on": ["blue block", "red block"]}])"));
  GoalCheck check = evaluate(g, a_.env, base());
  ASSERT_EQ(check.unsatisfied.size(), 2u);
  EXPECT_EQ(check.unsatisfied[0],
            "red block on living room table, middle: red block is on living room table, left side");
}

TEST_F(GoalTest, ParseErrorsNameFileAndJsonPath) {
  auto unknown = parse(
      json::parse(R"([{"on": ["red block", "middle"]}, {"on": ["purple block", "red block"]}])"),
      a_);
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().message,
            "g.json: instructions[0].goal[1].on[0]: unknown object 'purple block'");
  auto spot = parse(json::parse(R"([{"on": ["red block", "upper edge"]}])"), a_);
  ASSERT_FALSE(spot);
  EXPECT_NE(spot.error().message.find("goal[0].on[1]: unknown object or spot 'upper edge'"),
            std::string::npos);
  auto ambiguous = parse(json::parse(R"([{"on": ["red block", "middle"]}])"), c_);
  ASSERT_FALSE(ambiguous);
  EXPECT_NE(ambiguous.error().message.find("ambiguous"), std::string::npos);
  auto kind = parse(json::parse(R"([{"beside": ["red block", "blue block"]}])"), a_);
  ASSERT_FALSE(kind);
  EXPECT_NE(kind.error().message.find("goal[0].beside: unknown goal atom"), std::string::npos);
  auto type = parse(json::parse(R"({"on": ["red block", "middle"]})"), a_);
  ASSERT_FALSE(type);
  EXPECT_NE(type.error().message.find("expected an array of goal atoms"), std::string::npos);
  auto bowl = parse(json::parse(R"([{"on": ["red block", "red bowl"]}])"), a_);
  ASSERT_FALSE(bowl);
  EXPECT_NE(bowl.error().message.find("use {\"in\""), std::string::npos);
}

TEST_F(GoalTest, ConsistencyRejectsContradictions) {
  auto check = [&](const char* text) {
    Goal g = goal(json::parse(text));
    auto st = check_goal_consistency(g, a_.env, "g.json");
    return st ? std::string() : st.error().message;
  };
  EXPECT_EQ(check(R"([{"on": ["red block", "middle"]}, {"stack": ["blue block", "red block"]}])"),
            "g.json: instructions[0].goal[1]: contradictory goal: red block must be on blue block "
            "and directly on living room table, middle (instructions[0].goal[0])");
  EXPECT_NE(check(R"([{"on": ["red block", "middle"]}, {"on": ["red block", "left side"]}])"), "");
  EXPECT_NE(check(R"([{"on": ["red block", "middle"]}, {"on": ["blue block", "middle"]}])"), "");
  EXPECT_NE(
      check(R"([{"on": ["red block", "green block"]}, {"on": ["blue block", "green block"]}])"),
      "");
  EXPECT_NE(check(R"([{"on": ["red block", "blue block"]}, {"on": ["blue block", "red block"]}])"),
            "");
  EXPECT_NE(
      check(R"([{"stack": ["red block", "blue block"]}, {"on": ["green block", "blue block"]}])"),
      "");
  EXPECT_NE(check(R"([{"in": ["red block", "red bowl"]}, {"on": ["blue block", "red block"]}])"),
            "");
  EXPECT_NE(check(R"([{"distinct_spots": {"objects": ["red block", "blue block", "green block"],
      "among": ["top left corner", "top right corner"]}}])"),
            "");
  EXPECT_NE(check(R"([{"on": ["red block", "top left corner"]}, {"distinct_spots": {"objects":
      ["blue block", "green block"], "among": ["top left corner", "top right corner"]}}])"),
            "");
  EXPECT_NE(check(R"([{"on": ["red block", "middle"]}, {"distinct_spots": {"objects":
      ["red block"], "among": ["top left corner"]}}])"),
            "");
  // Consistent goals pass.
  EXPECT_EQ(check(R"([{"stack": ["red block", "yellow block"], "at": "middle"}, {"distinct_spots":
      {"objects": ["green block", "blue block"], "among": ["top left corner", "top right corner",
      "bottom right corner", "bottom left corner"]}}])"),
            "");
  EXPECT_EQ(check(R"([{"on": ["red bowl", "middle"]}, {"in": ["red block", "red bowl"]},
      {"in": ["blue block", "red bowl"]}])"),
            "");
}

TEST_F(GoalTest, RoomsMustAgreeWithSpots) {
  Goal g = goal(json::parse(R"([{"on_spot": {"object": "red block", "area": "kitchen counter",
      "spot": "middle"}}, {"in_room": ["red block", "living room"]}])"),
                &c_);
  EXPECT_FALSE(check_goal_consistency(g, c_.env, "g.json"));
}

TEST_F(GoalTest, GoalJsonRoundTripsThroughParse) {
  Goal g = goal(json::parse(R"([{"stack": ["red block", "yellow block"], "at": "middle"},
      {"clockwise": {"objects": ["green block", "blue block"], "start": "top left corner"}},
      {"in": ["blue block", "red bowl"]}])"));
  Goal again = goal(goal_to_json(g));
  EXPECT_EQ(describe(g), describe(again));
}

}  // namespace
}  // namespace lipbench
