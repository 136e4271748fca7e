#pragma once
// A trial as the report pictures it: the fields of one trial record (a trials.jsonl line or
// `lipbench plan --json`, docs/trial-record.md) that the graph, the Gantt chart and the trial's
// page section need, and what the scenario catalog adds (the instruction, the robots).

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "harness/simulator.h"
#include "metrics/outcome.h"
#include "scenarios/scenario.h"
#include "util/result.h"

namespace lipbench::report {

/// One trial record, parsed for pictures.
struct TrialView {
  TrialOutcome outcome;                 ///< the metric fields (key, success, steps, LLM use, ...)
  std::optional<std::string> failure;   ///< the failure reason; nullopt on success
  int generate_calls = 0;               ///< LLM generate calls (0 when the record has none)
  int score_calls = 0;                  ///< LLM score calls
  double spl = 0;                       ///< this trial's SPL term
  std::vector<TimelineEntry> timeline;  ///< executed skills in the order they ended
  nlohmann::json trace = nlohmann::json::array();  ///< the planner's trace events
  std::set<std::string> objects;  ///< object names of the final state (to tell objects from spots)
};

/// Parses a trial record; an error naming the first missing or mistyped field. Records without a
/// timeline, trace or final state (written with --no-trace) parse with those empty.
Result<TrialView> parse_trial_view(const nlohmann::json& record);

/// What the run's report and tables need of one trial record, made when the trial ends so that
/// they need not read the record back: the record's key, its view without the timeline, trace and
/// final state (most of a record's memory; the trial's own page shows them), and the kind of its
/// LLM error. A few hundred bytes a trial.
struct TrialSummary {
  OutcomeKey key;              ///< outcome_key of the record; a default key when it has none
  Result<TrialView> view;      ///< parse_trial_view of the record, timeline/trace/objects left out
  std::string llm_error_kind;  ///< the record's llm_error.kind; "unknown" when none or not a string
  /// parse_outcome of the record when `view` is an error and it is not (a record whose metric
  /// fields are sound but whose timeline or trace is not still counts in the tables).
  std::optional<TrialOutcome> outcome_without_view;

  /// The record's outcome; null when its metric fields cannot be parsed.
  const TrialOutcome* outcome() const {
    return view ? &view->outcome : outcome_without_view ? &*outcome_without_view : nullptr;
  }
};

/// The summary of a trial record (as read from trials.jsonl, or as written to it).
TrialSummary summarize_trial(const nlohmann::json& record);

/// summarize_trial of each record, in order.
std::vector<TrialSummary> summarize_trials(const std::vector<nlohmann::json>& records);

/// True for the text of stay() and done(), which move nothing (and are no graph nodes or bars).
bool is_idle_skill(const std::string& skill_text);

/// What the scenario catalog knows about a trial and its record does not hold.
struct TrialContext {
  std::string instruction;          ///< the instruction text given to the planner
  std::vector<std::string> robots;  ///< every robot of the environment, in environment order
};

/// The context of a catalog trial.
TrialContext trial_context(const Trial& trial);

/// Contexts of the catalog trials named in `trial_ids`; ids the catalog lacks are left out.
std::map<std::string, TrialContext> trial_contexts(const ScenarioCatalog& catalog,
                                                   const std::set<std::string>& trial_ids);

}  // namespace lipbench::report
