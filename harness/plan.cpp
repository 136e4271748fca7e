#include "harness/plan.h"

#include "util/text_file.h"

#include <algorithm>
#include <stdexcept>

namespace lipbench {

ExecutionMode parse_execution_mode(const std::string& text) {
  if (text == "sync") return ExecutionMode::sync;
  if (text == "async") return ExecutionMode::async;
  throw std::invalid_argument("unknown execution mode '" + text + "' (expected sync or async)");
}

Result<Plan> parse_plan(const std::string& text, const std::string& source,
                        const Environment& env) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    // parse_error for bad syntax, out_of_range for a number such as 1e999.
    return fail(source + ": not valid JSON: " + e.what());
  }
  return plan_from_json(doc, source, env);
}

Result<Plan> plan_from_json(const nlohmann::json& doc, const std::string& source,
                            const Environment& env) {
  if (!doc.is_object()) return fail(source + ": expected a JSON object with \"steps\"");
  auto steps = doc.find("steps");
  if (steps == doc.end()) return fail(source + ": missing field \"steps\"");
  if (!steps->is_array()) return fail(source + ": steps: expected an array of steps");
  Plan plan;
  for (std::size_t i = 0; i < steps->size(); ++i) {
    const auto& step = (*steps)[i];
    const std::string path = source + ": steps[" + std::to_string(i) + "]";
    if (!step.is_object()) return fail(path + ": expected an object mapping robots to skills");
    std::map<std::string, Skill> assignment;
    for (const auto& [robot, value] : step.items()) {
      const std::string field = path + "." + robot;
      if (!env.find_arm(robot) && !env.find_mobile(robot)) {
        return fail(field + ": unknown robot '" + robot + "' in environment " + env.name);
      }
      if (!value.is_string()) return fail(field + ": expected a skill string");
      auto skill = parse_skill(value.get<std::string>());
      if (!skill) return fail(field + ": " + skill.error().message);
      if (auto names = check_skill_names(env, *skill); !names) {
        return fail(field + ": " + names.error().message);
      }
      assignment[robot] = *skill;
    }
    plan.steps.push_back(std::move(assignment));
  }
  return plan;
}

Result<Plan> load_plan_file(const std::string& path, const Environment& env) {
  Result<std::string> text = read_text_file(path);
  if (!text) return fail(text.error().message + " (plan file)");
  return parse_plan(*text, path, env);
}

ExecutionResult execute_plan(const Environment& env, const WorldState& initial, const Plan& plan,
                             ExecutionMode mode) {
  Simulator sim(env, initial);
  ExecutionResult result;
  if (mode == ExecutionMode::sync) {
    for (const auto& step : plan.steps) {
      ++result.steps;
      sim.run_round(step, result.steps);
      if (sim.first_failure()) break;
    }
  } else {
    std::map<std::string, std::vector<std::pair<int, Skill>>> queues;
    for (std::size_t i = 0; i < plan.steps.size(); ++i) {
      for (const auto& [robot, skill] : plan.steps[i]) {
        if (!skill.is_idle()) queues[robot].push_back({static_cast<int>(i) + 1, skill});
      }
    }
    std::map<std::string, std::size_t> next;
    result.steps = static_cast<int>(plan.steps.size());
    while (true) {
      if (!sim.first_failure()) {
        for (const auto& robot : sim.idle_robots()) {
          auto& queue = queues[robot];
          if (next[robot] < queue.size()) {
            const auto& [step, skill] = queue[next[robot]++];
            sim.start(robot, skill, step);
          }
        }
      }
      if (sim.run_until_completion().empty()) break;
    }
  }
  result.failure = sim.first_failure();
  result.success = !result.failure;
  result.timeline = sim.timeline();
  result.final_state = sim.state();
  for (const auto& e : result.timeline) result.makespan = std::max(result.makespan, e.end);
  std::map<std::string, double> busy;
  for (const auto& e : result.timeline) busy[e.robot] += e.end - e.start;
  for (const auto& robot : env.robot_names())
    result.idle_time[robot] = result.makespan - busy[robot];
  return result;
}

nlohmann::json state_to_json(const Environment& env, const WorldState& state) {
  nlohmann::json objects = nlohmann::json::object();
  for (const auto& [name, where] : state.objects)
    objects[name] = describe_location(env, state, where);
  nlohmann::json mobiles = nlohmann::json::object();
  for (const auto& [name, area] : state.mobile_area) mobiles[name] = area;
  return {{"objects", objects}, {"mobile_robots", mobiles}};
}

nlohmann::json timeline_entry_to_json(const TimelineEntry& e) {
  nlohmann::json j = {{"robot", e.robot},   {"skill", e.skill}, {"step", e.step},
                      {"start_s", e.start}, {"end_s", e.end},   {"succeeded", e.succeeded}};
  j["reason"] = e.reason.empty() ? nlohmann::json(nullptr) : nlohmann::json(e.reason);
  return j;
}

Result<TimelineEntry> timeline_entry_from_json(const nlohmann::json& j) {
  if (!j.is_object()) return fail("timeline entry: expected an object");
  TimelineEntry e;
  try {
    e.robot = j.at("robot").get<std::string>();
    e.skill = j.at("skill").get<std::string>();
    e.step = j.at("step").get<int>();
    e.start = j.at("start_s").get<double>();
    e.end = j.at("end_s").get<double>();
    e.succeeded = j.at("succeeded").get<bool>();
    if (auto r = j.find("reason"); r != j.end() && !r->is_null()) e.reason = r->get<std::string>();
  } catch (const nlohmann::json::exception& error) {
    return fail(std::string("timeline entry: ") + error.what());
  }
  return e;
}

nlohmann::json execution_to_json(const Environment& env, const ExecutionResult& result) {
  nlohmann::json timeline = nlohmann::json::array();
  for (const auto& e : result.timeline) timeline.push_back(timeline_entry_to_json(e));
  nlohmann::json failure = nullptr;
  if (result.failure) {
    failure = {{"robot", result.failure->robot},
               {"skill", result.failure->skill},
               {"reason", result.failure->reason},
               {"time_s", result.failure->time},
               {"collision", result.failure->collision}};
  }
  return {{"success", result.success}, {"failure", failure},
          {"steps", result.steps},     {"makespan_s", result.makespan},
          {"timeline", timeline},      {"final_state", state_to_json(env, result.final_state)},
          {"idle_s", result.idle_time}};
}

}  // namespace lipbench
