#pragma once
// Plans as files and their execution in the simulator: a plan is a list of steps, each a map from
// robot to skill (robots left out of a step stay), as in `lipbench execute --plan FILE`.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "harness/simulator.h"
#include "harness/skill.h"
#include "harness/world.h"
#include "util/result.h"

namespace lipbench {

/// A step-by-step plan: steps[i][robot] is the skill robot starts in step i + 1.
struct Plan {
  std::vector<std::map<std::string, Skill>> steps;
};

/// `sync`: a step is one round, all its skills start together and the next starts when all have
/// ended. `async`: each robot starts its next skill as soon as it is idle.
enum class ExecutionMode { sync, async };

/// Parses "sync" or "async"; throws std::invalid_argument otherwise.
ExecutionMode parse_execution_mode(const std::string& text);

/// Parses a plan document `{"steps": [{"robot1": "pick_and_place(red block, middle)"}, ...]}`.
/// Robots and skill names are checked against the environment. Errors name `source` (a file name)
/// and the JSON path of the offending field, e.g. "plan.json: steps[2].robot1: ...".
Result<Plan> parse_plan(const std::string& text, const std::string& source, const Environment& env);
/// parse_plan of a document already parsed (the same checks and errors, without the text).
Result<Plan> plan_from_json(const nlohmann::json& doc, const std::string& source,
                            const Environment& env);

/// Reads and parses a plan file; a missing or unreadable file is an error naming it.
Result<Plan> load_plan_file(const std::string& path, const Environment& env);

/// What executing a plan produced.
struct ExecutionResult {
  bool success = false;            ///< every skill succeeded and nothing collided
  std::optional<Failure> failure;  ///< the first failed skill or the collision
  int steps = 0;                   ///< rounds executed (sync) or plan steps dispatched (async)
  double makespan = 0;             ///< [s] simulated time until the last skill ended
  std::vector<TimelineEntry> timeline;
  WorldState final_state;
  std::map<std::string, double> idle_time;  ///< per robot [s]: makespan minus busy time
};

/// Executes the plan from the initial state. In sync mode execution stops after the round in
/// which a skill fails; in async mode no skill starts after a failure.
ExecutionResult execute_plan(const Environment& env, const WorldState& initial, const Plan& plan,
                             ExecutionMode mode);

/// JSON of a world state: {"objects": {name: description}, "mobile_robots": {name: area}}.
nlohmann::json state_to_json(const Environment& env, const WorldState& state);
/// JSON of a timeline entry.
nlohmann::json timeline_entry_to_json(const TimelineEntry& entry);
/// The timeline entry of timeline_entry_to_json's JSON; an error naming the first missing or
/// mistyped field ("reason" may be null or absent).
Result<TimelineEntry> timeline_entry_from_json(const nlohmann::json& json);
/// JSON of an execution result: success, failure, steps, makespan_s, timeline, final_state, idle_s.
nlohmann::json execution_to_json(const Environment& env, const ExecutionResult& result);

}  // namespace lipbench
