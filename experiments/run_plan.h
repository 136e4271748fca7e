#pragma once
// The typed plan of a run of the experiments (`lipbench run`, `lipbench reproduce`): what to
// select, which planners with which parameters and models, how to execute and where to write.
// app/ builds it from the command line; nothing here decodes a flag.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "harness/plan.h"
#include "harness/planner.h"
#include "harness/plugin.h"
#include "llm/backend_factory.h"
#include "llm_cache/response_cache.h"
#include "metrics/tables.h"

namespace lipbench {
class ScenarioCatalog;
}  // namespace lipbench

namespace lipbench::experiments {

/// Every generate request of repeat r > 0 has its sample index raised by r times this stride
/// (and its seed, when set, by r), so that each repeat is a distinct request for the backend and
/// the cache while repeat 0 is the plain request.
inline constexpr int kRepeatSampleStride = llm::kRepeatSampleStride;

/// The part of the work units one process runs: of the units in catalog order, those whose
/// position p satisfies p % count == index - 1. Invariant: 1 <= index <= count.
struct Shard {
  int index = 1;
  int count = 1;
  bool operator==(const Shard&) const = default;
};

/// Parses "k/N" with 1 <= k <= N (at most six digits each); throws std::invalid_argument naming
/// the text otherwise.
Shard parse_shard(const std::string& text);

/// Which trials of the catalog a run takes. Every listed value must match some trial.
struct Selection {
  /// Experiment ids of the catalog, comma-separated, in the order given; or "all" (every one).
  std::string experiment = "all";
  std::vector<std::string> envs;         ///< environments; empty: all
  std::vector<std::string> groups;       ///< instruction groups (suite ids); empty: all
  std::vector<std::string> constraints;  ///< C1..C3; empty: all
  std::vector<std::string> levels;       ///< L1..L3 of Experiment 2; empty: all
};

/// The separator of a planner variant's name: "lip-llm@greedy" is a row of its own made by the
/// registered planner "lip-llm" with its own parameters.
inline constexpr char kVariantSeparator = '@';

/// The registered planner of a planner name: "lip-llm@greedy" -> "lip-llm", "roco" -> "roco".
std::string planner_type(const std::string& name);

/// One planner row of a run, resolved against the registry.
struct PlannerSpec {
  std::string name;      ///< in the records and tables: "lip-llm" or a variant "lip-llm@greedy"
  std::string type;      ///< the registered planner that makes it
  PlannerParams params;  ///< its parameters (the registry fills in the defaults)
  bool operator==(const PlannerSpec&) const = default;
};

/// How tables show a planner row: the registered planner's display name, with a variant's
/// suffix ("LiP-LLM@greedy" for "lip-llm@greedy"). Throws std::invalid_argument for an unknown
/// planner type.
std::string planner_display_name(const PlannerRegistry& registry, const PlannerSpec& spec);

/// The language models of a run and their cache.
struct ModelPlan {
  llm::BackendSpec default_model;  ///< --llm with --model/--base-url/--api-key-env merged in
  /// --llm-for PLANNER=SPEC: the model of one planner (by its name, variants included).
  std::map<std::string, llm::BackendSpec> per_planner;
  /// How the models' answers are cached. `lipbench run` and `reproduce` choose off when no cache
  /// file is named and every model is the reference backend, else rw (docs/llm-backends.md).
  llm::CacheMode cache_mode = llm::CacheMode::read_write;
  std::filesystem::path cache_file;  ///< empty: DIR/llm-cache.sqlite of the run directory

  /// The model of a planner: its --llm-for spec, else the default.
  const llm::BackendSpec& for_planner(const std::string& planner) const;
};

/// How the tables are rendered.
struct TablesOutput {
  bool paper = false;                ///< show the paper's values and the differences
  std::filesystem::path paper_file;  ///< empty: default_paper_file()
  /// The tables to build; empty: Tables II-V (paper_table_specs). A run fills them from its
  /// catalog (experiment_table_specs), so every experiment of the scenarios directory gets its
  /// own tables.
  std::vector<TableSpec> specs;
  /// The tables.json of a run shown beside this one in the fidelity section (the noiseless
  /// model's run of `reproduce`); empty: the manifest's "fidelity_baseline", if any.
  std::filesystem::path baseline;
  /// A sentence on the models for the top of the tables (reproduce: the paper's pairing).
  std::string models_note;
};

/// Everything a run needs to know.
struct RunPlan {
  Selection selection;
  /// Planner names (variants allowed); empty: lip-llm, roco, smart-llm (where registered) and
  /// every planner the plugins added.
  std::vector<std::string> planners;
  /// Parameters by planner name (a variant's name or a plain planner's).
  std::map<std::string, PlannerParams> planner_params;
  ModelPlan models;
  ExecutionMode mode = ExecutionMode::sync;
  int step_limit = 0;  ///< 0: the trial runner's default
  int repeats = 1;     ///< runs of every (trial, planner), >= 1
  int jobs = 0;        ///< trials in parallel; 0: one per hardware thread
  std::optional<Shard> shard;
  bool resume = false;              ///< finish the run in `out`
  bool fresh = false;               ///< replace a previous run in `out` (reproduce)
  std::filesystem::path out;        ///< the run directory
  std::filesystem::path scenarios;  ///< scenarios directory; empty: the default
  bool keep_trace = true;           ///< planner traces and timelines in the records
  bool list = false;                ///< print the trial keys of the selection and stop
  TablesOutput tables;
  /// The run stops starting trials after this many errored trials in a row (>= 1).
  int max_consecutive_errors = 5;
  int stop_after = 0;  ///< testing: after this many records, write a torn line and _Exit(137)
  /// Write report.html and its trial pages (the points of a sweep leave them out: the sweep has
  /// its own report, and `lipbench report` renders a point's when wanted).
  bool write_report = true;
  bool quiet = false;  ///< no summary on stdout (a sweep prints one line per point instead)
};

/// Opens the language model of one backend spec behind the response cache in the plan's mode
/// (every mode, `off` included, so that its counters are always there). `default_cache` is the
/// run directory's cache file. Models of one run share one cache file. Throws
/// std::invalid_argument or std::runtime_error with a one-line message.
using ModelOpener = std::function<std::unique_ptr<llm::CachedLanguageModel>(
    const llm::BackendSpec& spec, const std::filesystem::path& default_cache)>;

/// What app/ hands the runner besides the plan: the planners it knows (built-ins and plugins)
/// and how to open a model.
struct RunComponents {
  const PlannerRegistry& planners;
  std::vector<LoadedPlugin> plugins;  ///< what each --plugin added, for the manifest
  ModelOpener open_model;
  /// The scenarios of the plan's directory (load_plan_scenarios), loaded once for every run made
  /// with these components (a reproduction's runs and studies, a calibration's evaluations);
  /// null: each run loads them.
  std::shared_ptr<const ScenarioCatalog> scenarios = nullptr;
};

}  // namespace lipbench::experiments
