#pragma once
// Small minimal-step cases shared by the fast and the slow minimal-step tests: the shipped
// environments restricted to one or two objects, with goals whose optimum is easy to see.

#include <string>
#include <vector>

#include "harness/goal.h"
#include "scenarios/scenario.h"
#include "tests/fixtures/shipped_environment.h"

namespace lipbench::testing_cases {

/// A shipped environment with only `objects` and the constraint applied.
inline Environment environment(const std::string& name, const std::vector<std::string>& objects,
                               const std::string& constraint = "C1") {
  Environment env = fixtures::shipped_environment(name, constraint);
  std::vector<ObjectSpec> all = std::move(env.objects);
  env.objects.clear();
  for (const auto& o : all) {
    for (const auto& keep : objects) {
      if (o.name() == keep) env.objects.push_back(o);
    }
  }
  return env;
}

/// One search problem with its known optimum.
struct Case {
  std::string name;
  Environment env;
  WorldState initial;
  Goal goal;
  int expected = 0;
};

inline Goal goal_of(const Environment& env, const char* text) {
  const std::map<std::string, std::vector<std::string>> rings{
      {"living room table",
       {"top left corner", "top right corner", "bottom right corner", "bottom left corner"}}};
  auto g = parse_goal(nlohmann::json::parse(text), {env, rings, "case", "goal"});
  if (!g) throw std::runtime_error(g.error().message);
  return *g;
}

inline std::vector<Case> small_cases() {
  const std::string table = "living room table";
  std::vector<Case> cases;
  {
    // Two arms build a two-block tower: the bottom first, then the top.
    Case c{"tower of two", environment("A", {"red block", "blue block"}), {}, {}, 2};
    c.initial.objects = {{"red block", OnSpot{table, "left side"}},
                         {"blue block", OnSpot{table, "right side"}}};
    c.goal = goal_of(c.env, R"([{"stack": ["red block", "blue block"], "at": "middle"}])");
    cases.push_back(c);
  }
  {
    // A swap: both blocks step aside together, then both go to the other's corner.
    Case c{"swap", environment("A", {"red block", "green block"}), {}, {}, 2};
    c.initial.objects = {{"red block", OnSpot{table, "top left corner"}},
                         {"green block", OnSpot{table, "bottom right corner"}}};
    c.goal = goal_of(c.env, R"([{"on": ["red block", "bottom right corner"]},
                                {"on": ["green block", "top left corner"]}])");
    cases.push_back(c);
  }
  {
    // Under C3 only robot1 grasps red and blue: two placements take two rounds.
    Case c{"constraint C3", environment("A", {"red block", "blue block"}, "C3"), {}, {}, 2};
    c.initial.objects = {{"red block", OnSpot{table, "left side"}},
                         {"blue block", OnSpot{table, "right side"}}};
    c.goal = goal_of(c.env, R"([{"on": ["red block", "bottom left corner"]},
                                {"on": ["blue block", "bottom right corner"]}])");
    cases.push_back(c);
  }
  {
    // From the shelf: the mobile robot brings the block, then an arm places it.
    Case c{"shelf", environment("B", {"red block", "blue block"}), {}, {}, 2};
    c.initial.mobile_area = {{"mobile1", table}};
    c.initial.objects = {{"red block", OnSpot{"shelf", "shelf left"}},
                         {"blue block", OnSpot{table, "middle"}}};
    c.goal = goal_of(c.env, R"([{"on": ["red block", "blue block"]}])");
    cases.push_back(c);
  }
  {
    // Into a bowl that must first be moved.
    Case c{"bowl", environment("A", {"red block", "green bowl"}), {}, {}, 2};
    c.initial.objects = {{"red block", OnSpot{table, "top left corner"}},
                         {"green bowl", OnSpot{table, "right side"}}};
    c.goal = goal_of(c.env,
                     R"([{"on": ["green bowl", "middle"]}, {"in": ["red block", "green bowl"]}])");
    cases.push_back(c);
  }
  return cases;
}

}  // namespace lipbench::testing_cases
