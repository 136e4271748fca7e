#pragma once
// The studies `lipbench reproduce` adds to its run (docs/running-experiments.md, "Ablation and
// same-model tables"): the ablation, which runs a subset of the trials again with each error
// channel of the models switched off in turn (which mechanism explains which gap), and the
// same-model comparison, which runs every planner on each of a list of models (how much of a
// planner's lead comes from its method and how much from the model it ran on). Each extra run
// is an ordinary run directory under DIR/ablation/ or DIR/same-model/; the rows that the
// reproduction itself already holds are taken from it. The tables go to DIR/studies.md,
// DIR/studies.csv and DIR/studies.json, and report.html shows them (study_sections).

#include <atomic>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "experiments/experiment_runner.h"
#include "experiments/run_plan.h"
#include "llm/backend_factory.h"
#include "metrics/aggregate.h"
#include "report/html_report.h"

namespace lipbench::experiments {

/// What the studies of a reproduction run.
struct StudyPlan {
  /// Channels switched off in turn (a run each over `ablation_selection`); empty: no ablation.
  /// The command layer lists the channels that have a rate above zero in some model of the run.
  std::vector<std::string> ablation_channels;
  Selection ablation_selection;  ///< the ablation's trials (a subset of the reproduction's)
  /// Models every planner runs on, over the reproduction's selection; empty: no comparison.
  std::vector<llm::BackendSpec> same_model;
};

/// One row of a study table: a configuration and its statistics per planner.
struct StudyRow {
  std::string label;                       ///< "as run", "without name_noise", a model
  std::string experiment;                  ///< the experiment of the row's trials; "" for all
  std::map<std::string, CellStats> cells;  ///< by planner
};

/// A study table (ablation or same-model).
struct StudyTable {
  std::string id;                     ///< "ablation" or "same-model"
  std::string title;                  ///< one line
  std::string note;                   ///< what the rows are and where their trials come from
  std::vector<std::string> planners;  ///< the columns, in the tables' order
  MethodNames planner_names;          ///< how the columns are shown (the records' planner_name)
  std::vector<StudyRow> rows;
};

/// The result of run_studies.
struct StudyOutcome {
  RunStatus status = RunStatus::complete;  ///< the worst of the extra runs' statuses
  std::string failure;                     ///< one line, when status is failed
  std::vector<StudyTable> tables;          ///< empty unless every extra run finished
};

/// Runs the studies of the finished reproduction `main`: `main_trials` are the summaries of its
/// records (RunOutcome::trials of main's run, whose trial pages are written); null: its records
/// are read from main.out/trials.jsonl and its trial pages written again. The extra runs take
/// main's planners, parameters, execution, cache file and the scenarios of `components`; a
/// directory of theirs that holds a run is resumed (a fresh reproduction has removed them:
/// remove_previous_run). Writes studies.md, studies.csv and studies.json into main.out and
/// renders its report.html again with their sections (nothing when the plan has no study).
/// Throws like run_experiments.
StudyOutcome run_studies(const RunPlan& main, const StudyPlan& studies,
                         const RunComponents& components, const std::atomic<bool>& stop,
                         const std::vector<report::TrialSummary>* main_trials = nullptr);

/// The ablation table: the `as_run` outcomes (restricted to the trials the ablation runs have)
/// beside the run without each channel, success rate and SPL per planner. Errored outcomes are
/// left out.
StudyTable ablation_table(
    const std::vector<TrialOutcome>& as_run,
    const std::vector<std::pair<std::string, std::vector<TrialOutcome>>>& without_channel);

/// The same-model table: per experiment, a row for the run as paired (`paired_label`) and a row
/// per model with every planner on it.
StudyTable same_model_table(
    const std::string& paired_label, const std::vector<TrialOutcome>& paired,
    const std::vector<std::pair<std::string, std::vector<TrialOutcome>>>& per_model);

/// The tables as Markdown (a section per table: title, note, a row per configuration, a column
/// per planner with success rate [95 % Wilson] and SPL [95 % bootstrap]).
std::string studies_markdown(const std::vector<StudyTable>& tables);
/// As CSV: table, row, experiment, planner, method, trials, successes, success_rate,
/// success_wilson_lower, success_wilson_upper, spl, spl_bootstrap_lower, spl_bootstrap_upper.
std::string studies_csv(const std::vector<StudyTable>& tables);
/// As JSON (what study_sections reads back).
nlohmann::json studies_json(const std::vector<StudyTable>& tables);

/// The report.html sections of DIR/studies.json (an HTML table each); none when the file is
/// absent. A file that cannot be read gives a section saying so.
std::vector<report::PageSection> study_sections(const std::filesystem::path& dir);

}  // namespace lipbench::experiments
