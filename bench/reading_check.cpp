// Reading accuracy of the reference model (docs/reference-model.md, "Measuring generality"): for
// every trial of the named experiments it renders the observation a planner would put into its
// prompt, lets the model read the instruction (parse_instruction, resolve_goal) and plan for its
// reading (derive_skill_list), and checks the formal goal of the trial on the final state of that
// plan. One JSON line per trial on stdout:
//   {"trial", "reading": "right"|"wrong"|"not_understood"|"no_plan", "claims_done", "detail",
//    "read_us", "normalized"}  (normalized: the instruction in the model's canonical words)
// "claims_done" is true when the model's plan is empty (it would answer that the instruction is
// accomplished) although the goal does not hold. read_us is the time of the reading [µs]
// (normalization and parse, uncached; the first reading of a word also looks it up in WordNet).
//
// Usage: lipbench_reading_check [--scenarios DIR] EXPERIMENT...

#include <chrono>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/goal.h"
#include "harness/observation.h"
#include "llm_backends/reference/instruction.h"
#include "llm_backends/reference/lexicon.h"
#include "llm_backends/reference/symbolic_plan.h"
#include "llm_backends/reference/world_text.h"
#include "scenarios/scenario.h"

namespace {

using namespace lipbench;
using namespace lipbench::llm::reference;

/// The harness state a text world describes (names are the same on both sides).
WorldState to_state(const TextWorld& world, const WorldState& initial) {
  WorldState state = initial;
  for (const auto& o : world.objects) {
    switch (o.location.kind) {
      case TextLocation::Kind::spot:
        state.objects[o.name] = OnSpot{o.location.area, o.location.name};
        break;
      case TextLocation::Kind::object:
        state.objects[o.name] = OnObject{o.location.name};
        break;
      case TextLocation::Kind::robot:
        state.objects[o.name] = OnRobot{o.location.name};
        break;
    }
  }
  return state;
}

nlohmann::json check(const Trial& trial, const Lexicon& lexicon) {
  nlohmann::json line{{"trial", trial.id}, {"claims_done", false}};
  auto world = parse_world_text(render_observation(trial.env, trial.initial));
  if (!world) {
    line["reading"] = "not_understood";
    line["detail"] = "observation: " + world.error().message;
    return line;
  }
  const auto start = std::chrono::steady_clock::now();
  const std::string normalized = normalize_instruction(trial.text, lexicon);
  auto goal = parse_normalized_instruction(normalized, *world);
  line["read_us"] = std::chrono::duration_cast<std::chrono::microseconds>(
                        std::chrono::steady_clock::now() - start)
                        .count();
  line["normalized"] = normalized;
  if (!goal) {
    line["reading"] = "not_understood";
    line["detail"] = goal.error().message;
    return line;
  }
  auto plan = derive_skill_list(*world, resolve_goal(*world, *goal));
  if (!plan) {
    line["reading"] = "no_plan";
    line["detail"] = "the model finds no plan for its reading";
    return line;
  }
  TextWorld final_world = *world;
  for (const auto& skill : *plan) apply_skill(final_world, skill);
  GoalCheck result = evaluate(trial.goal, trial.env, to_state(final_world, trial.initial));
  line["reading"] = result.satisfied ? "right" : "wrong";
  line["claims_done"] = plan->empty() && !result.satisfied;
  std::string detail;
  for (const auto& u : result.unsatisfied) detail += (detail.empty() ? "" : "; ") + u;
  line["detail"] = detail;
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = default_scenarios_dir();
  std::vector<std::string> experiments;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--scenarios" && i + 1 < argc) {
      dir = argv[++i];
    } else {
      experiments.push_back(arg);
    }
  }
  auto catalog = ScenarioCatalog::load(dir);
  if (!catalog) {
    std::cerr << catalog.error().message << "\n";
    return 1;
  }
  const Lexicon lexicon;
  for (const auto& e : experiments) {
    auto trials = catalog->trials_of(e);
    if (trials.empty()) {
      std::cerr << "no trial in experiment '" << e << "'\n";
      return 1;
    }
    for (const Trial* t : trials) std::cout << check(*t, lexicon).dump() << "\n";
  }
  return 0;
}
