#include "report/trial_view.h"

#include "harness/plan.h"
#include "harness/skill.h"

namespace lipbench::report {

Result<TrialView> parse_trial_view(const nlohmann::json& record) {
  auto outcome = parse_outcome(record);
  if (!outcome) return Unexpected<Error>{outcome.error()};
  TrialView view;
  view.outcome = std::move(*outcome);
  const std::string where = "trial " + to_string(view.outcome.key) + ": ";
  try {
    if (auto f = record.find("failure"); f != record.end() && !f->is_null()) {
      view.failure = f->get<std::string>();
    }
    view.generate_calls = record.value("llm_generate_calls", 0);
    view.score_calls = record.value("llm_score_calls", 0);
    view.spl = record.value("spl", 0.0);
    if (auto t = record.find("timeline"); t != record.end()) {
      if (!t->is_array()) return fail(where + "timeline: expected an array");
      for (std::size_t i = 0; i < t->size(); ++i) {
        auto entry = timeline_entry_from_json((*t)[i]);
        if (!entry) {
          return fail(where + "timeline[" + std::to_string(i) + "]: " + entry.error().message);
        }
        view.timeline.push_back(std::move(*entry));
      }
    }
    if (auto t = record.find("trace"); t != record.end()) {
      if (!t->is_array()) return fail(where + "trace: expected an array");
      view.trace = *t;
    }
    if (auto s = record.find("final_state"); s != record.end() && s->contains("objects")) {
      for (const auto& [name, where_it_is] : (*s)["objects"].items()) view.objects.insert(name);
    }
  } catch (const nlohmann::json::exception& error) {
    return fail(where + error.what());
  }
  return view;
}

TrialSummary summarize_trial(const nlohmann::json& record) {
  TrialSummary summary{OutcomeKey{}, parse_trial_view(record), "unknown", std::nullopt};
  if (auto key = outcome_key(record)) summary.key = std::move(*key);
  if (auto& view = summary.view) {
    view->trace = nlohmann::json();
    view->timeline = {};
    view->objects = {};
  } else if (auto outcome = parse_outcome(record)) {
    summary.outcome_without_view = std::move(*outcome);
  }
  // A kind that is not a string (a corrupt or hand-edited record) stays "unknown": the
  // summary of a record never throws.
  if (const auto error = record.find("llm_error"); error != record.end() && error->is_object()) {
    if (const auto kind = error->find("kind"); kind != error->end() && kind->is_string()) {
      summary.llm_error_kind = kind->get<std::string>();
    }
  }
  return summary;
}

std::vector<TrialSummary> summarize_trials(const std::vector<nlohmann::json>& records) {
  std::vector<TrialSummary> out;
  out.reserve(records.size());
  for (const auto& record : records) out.push_back(summarize_trial(record));
  return out;
}

bool is_idle_skill(const std::string& skill_text) {
  auto skill = parse_skill(skill_text);
  return skill && skill->is_idle();
}

TrialContext trial_context(const Trial& trial) { return {trial.text, trial.env.robot_names()}; }

std::map<std::string, TrialContext> trial_contexts(const ScenarioCatalog& catalog,
                                                   const std::set<std::string>& trial_ids) {
  std::map<std::string, TrialContext> out;
  for (const auto& id : trial_ids) {
    if (const Trial* trial = catalog.find(id)) out.emplace(id, trial_context(*trial));
  }
  return out;
}

}  // namespace lipbench::report
