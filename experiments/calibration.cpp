#include "experiments/calibration.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <nlopt.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "experiments/experiment_runner.h"
#include "experiments/run_files.h"
#include "llm_backends/reference/error_channels.h"
#include "metrics/fidelity.h"

namespace lipbench::experiments {

namespace {

using Clock = std::chrono::steady_clock;

/// The acts a built-in planner's prompts ask of the model (docs/planners.md).
std::vector<llm::ModelAct> acts_asked_by(const std::string& planner) {
  using llm::ModelAct;
  const std::string type = planner_type(planner);
  std::vector<ModelAct> own;
  if (type == "lip-llm") {
    own = {ModelAct::scoring, ModelAct::dependency_graph};
  } else if (type == "roco") {
    own = {ModelAct::free_text_names, ModelAct::free_text_plan, ModelAct::free_text_allocation,
           ModelAct::dialogue_turn, ModelAct::feedback_reading};
  } else if (type == "smart-llm") {
    own = {ModelAct::free_text_names, ModelAct::free_text_plan, ModelAct::free_text_allocation};
  } else {
    throw std::invalid_argument("calibrate: the acts of planner " + planner +
                                " are not known; name the channels with --channels");
  }
  // Every built-in planner's prompts carry an instruction and a world description, and may plan
  // transfers between areas.
  std::vector<ModelAct> acts{ModelAct::instruction_reading, ModelAct::world_memory,
                             ModelAct::transfer_planning, ModelAct::long_context};
  acts.insert(acts.end(), own.begin(), own.end());
  return acts;
}

nlopt::algorithm nlopt_algorithm(const std::string& name) {
  if (name == "bobyqa") return nlopt::LN_BOBYQA;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  throw std::invalid_argument("calibrate: unknown algorithm '" + name +
                              "' (bobyqa, cobyla, neldermead)");
}

/// The backend spec of the reference model with these rates.
llm::BackendSpec spec_of(const llm::ReferenceNoise& noise, std::uint64_t seed,
                         const std::string& latency) {
  std::string text = "reference:";
  for (const auto& c : llm::error_channels()) {
    text += fmt::format("{}={:.6g},", c.name, noise.*c.field);
  }
  text += fmt::format("seed={},latency={}", seed, latency);
  return llm::BackendSpec::parse(text);
}

/// One fitted cell: ours against the paper's.
struct CellResidual {
  std::string table, row, env, method;
  double success = 0, paper_success = 0, spl = 0, paper_spl = 0;
};

/// Where the plan's output goes while an evaluation runs: nowhere (the runner's summary is for a
/// user, not for the calibration's log).
class SilencedStdout {
 public:
  SilencedStdout() : previous_(std::cout.rdbuf(sink_.rdbuf())) {}
  ~SilencedStdout() { std::cout.rdbuf(previous_); }
  SilencedStdout(const SilencedStdout&) = delete;
  SilencedStdout& operator=(const SilencedStdout&) = delete;

 private:
  std::ostringstream sink_;
  std::streambuf* previous_;
};

}  // namespace

const std::map<std::string, std::string>& paper_model_pairing() {
  static const std::map<std::string, std::string> pairing{
      {"lip-llm", "text-davinci-003"}, {"roco", "gpt-4-0613"}, {"smart-llm", "gpt-4-0613"}};
  return pairing;
}

std::vector<std::string> channels_asked_by(const std::vector<std::string>& planners) {
  std::set<llm::ModelAct> acts;
  for (const auto& p : planners) {
    for (auto act : acts_asked_by(p)) acts.insert(act);
  }
  std::vector<std::string> names;
  for (const auto& c : llm::error_channels()) {
    if (acts.count(c.act)) names.emplace_back(c.name);
  }
  return names;
}

std::shared_ptr<const ScenarioCatalog> load_calibration_scenarios(const CalibrationPlan& plan) {
  return load_plan_scenarios(plan.scenarios, std::string(kCalibrationExperiment));
}

CalibrationResult calibrate(const CalibrationPlan& plan, const RunComponents& components,
                            const std::atomic<bool>& stop, std::ostream& log) {
  if (plan.planners.empty()) throw std::invalid_argument("calibrate: --planners is empty");
  if (plan.max_evaluations < 1) throw std::invalid_argument("calibrate: --max-evals must be >= 1");
  if (plan.repeats < 1) throw std::invalid_argument("calibrate: --repeats must be >= 1");
  if (!(plan.initial_step > 0 && plan.initial_step <= 1)) {
    throw std::invalid_argument("calibrate: --initial-step must be in (0, 1]");
  }
  if (plan.work_dir.empty()) throw std::invalid_argument("calibrate: a work directory is needed");
  if (plan.check_seed && *plan.check_seed == plan.seed) {
    throw std::invalid_argument(fmt::format(
        "calibrate: the check seed {} is the fit's seed; a check needs draws the fit has not seen",
        plan.seed));
  }
  const std::vector<std::string> channels =
      plan.channels.empty() ? channels_asked_by(plan.planners) : plan.channels;
  std::vector<const llm::ErrorChannelInfo*> fitted;
  for (const auto& name : channels) {
    const auto* channel = llm::find_error_channel(name);
    if (!channel) {
      llm::ReferenceNoise probe;
      llm::set_channel_rate(probe, name, 0);  // throws, naming the known channels
    }
    fitted.push_back(channel);
  }
  TablesOutput paper_output;
  paper_output.paper_file = plan.paper_file;
  const PaperTables paper = load_paper_tables(paper_output);
  const std::filesystem::path run_dir = plan.work_dir / "evaluation";
  std::filesystem::create_directories(plan.work_dir);

  RunPlan run;
  run.selection.experiment = kCalibrationExperiment;
  run.selection.groups = plan.groups;
  run.planners = plan.planners;
  run.models.cache_mode = llm::CacheMode::off;
  run.repeats = plan.repeats;
  run.jobs = plan.jobs;
  run.out = run_dir;
  run.scenarios = plan.scenarios;
  run.keep_trace = false;
  run.write_report = false;
  run.quiet = true;
  run.fresh = true;

  nlohmann::json trace = nlohmann::json::array();
  double best_objective = std::numeric_limits<double>::infinity();
  llm::ReferenceNoise best_noise = plan.start.noise;
  std::vector<CellResidual> best_cells;
  int evaluations = 0;
  const auto started = Clock::now();

  auto noise_at = [&](const std::vector<double>& x) {
    llm::ReferenceNoise noise = plan.start.noise;
    for (std::size_t i = 0; i < fitted.size(); ++i) {
      noise.*fitted[i]->field = std::clamp(x[i], 0.0, 1.0) * fitted[i]->maximum;
    }
    noise.seed = plan.seed;
    return noise;
  };

  // The fitted cells and their weighted squared error at `noise` with the model's seed `seed`.
  struct Scored {
    double objective = 0;
    std::vector<CellResidual> cells;
    nlohmann::json tables;
  };
  auto score = [&](const llm::ReferenceNoise& noise, std::uint64_t seed) {
    run.models.default_model = spec_of(noise, seed, plan.start.latency);
    RunOutcome outcome;
    {
      SilencedStdout quiet;
      outcome = run_experiments(run, components, stop);
    }
    if (outcome.status == RunStatus::interrupted) throw nlopt::forced_stop();
    if (outcome.status != RunStatus::complete) {
      throw std::runtime_error("calibrate: an evaluation's run did not complete (" +
                               std::string(to_string(outcome.status)) + ") in " + run_dir.string() +
                               ": " + outcome.failure);
    }
    Scored scored;
    std::ifstream in(run_dir / "tables.json");
    scored.tables = nlohmann::json::parse(in);
    for (const auto& table : scored.tables.value("tables", nlohmann::json::array())) {
      const std::string id = table.value("id", std::string());
      if (std::find(kFittedTables.begin(), kFittedTables.end(), id) == kFittedTables.end())
        continue;
      for (const auto& cell : table.value("cells", nlohmann::json::array())) {
        const std::string method = cell.value("method", std::string());
        if (std::find(plan.planners.begin(), plan.planners.end(), method) == plan.planners.end())
          continue;
        const PaperCell* published = paper.find(id, cell.value("row", std::string()), method,
                                                cell.value("env", std::string()));
        if (!published || !published->success_rate || !published->spl) continue;
        CellResidual r{id,
                       cell.value("row", std::string()),
                       cell.value("env", std::string()),
                       method,
                       cell.value("success_rate", 0.0),
                       *published->success_rate,
                       cell.value("spl", 0.0),
                       *published->spl};
        scored.objective += plan.success_weight * std::pow(r.success - r.paper_success, 2) +
                            plan.spl_weight * std::pow(r.spl - r.paper_spl, 2);
        scored.cells.push_back(r);
      }
    }
    if (scored.cells.empty()) throw std::runtime_error("calibrate: no fitted cell has trials");
    return scored;
  };

  // An evaluation that fails stops the optimiser; the evaluations before it are kept.
  std::string failure;
  std::function<double(const std::vector<double>&)> guarded;
  std::function<double(const std::vector<double>&)> evaluate = [&](const std::vector<double>& x) {
    const llm::ReferenceNoise noise = noise_at(x);
    Scored scored = score(noise, plan.seed);
    const double objective = scored.objective;
    ++evaluations;
    nlohmann::json rates = nlohmann::json::object();
    for (const auto* c : fitted) rates[std::string(c->name)] = noise.*c->field;
    const std::vector<TableFidelity> fidelity = table_fidelity(scored.tables, paper);
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    trace.push_back({{"evaluation", evaluations},
                     {"rates", rates},
                     {"objective", objective},
                     {"fidelity", fidelity_to_json(fidelity)},
                     {"elapsed_s", elapsed}});
    std::string shown;
    for (const auto& [name, rate] : rates.items())
      shown += fmt::format(" {}={:.3f}", name, rate.get<double>());
    log << fmt::format("evaluation {:>3}  objective {:.4f}  ({:.0f} s){}\n", evaluations, objective,
                       elapsed, shown)
        << std::flush;
    if (objective < best_objective) {
      best_objective = objective;
      best_noise = noise;
      best_cells = std::move(scored.cells);
    }
    return objective;
  };

  guarded = [&](const std::vector<double>& x) -> double {
    try {
      return evaluate(x);
    } catch (const nlopt::forced_stop&) {
      throw;
    } catch (const std::exception& e) {
      failure = e.what();
      throw nlopt::forced_stop();
    }
  };
  std::vector<double> x;
  for (const auto* c : fitted) x.push_back(plan.start.noise.*c->field / c->maximum);
  nlopt::opt optimizer(nlopt_algorithm(plan.algorithm), static_cast<unsigned>(fitted.size()));
  optimizer.set_lower_bounds(0.0);
  optimizer.set_upper_bounds(1.0);
  optimizer.set_maxeval(plan.max_evaluations);
  optimizer.set_initial_step(plan.initial_step);
  if (plan.max_time_s > 0) optimizer.set_maxtime(plan.max_time_s);
  std::string stopped_by = "maximum evaluations";
  optimizer.set_min_objective(
      [](const std::vector<double>& point, std::vector<double>&, void* data) {
        return (*static_cast<std::function<double(const std::vector<double>&)>*>(data))(point);
      },
      &guarded);
  try {
    double minimum = 0;
    const nlopt::result result = optimizer.optimize(x, minimum);
    if (result == nlopt::MAXTIME_REACHED) {
      stopped_by = "maximum time";
    } else if (result != nlopt::MAXEVAL_REACHED) {
      stopped_by = fmt::format("nlopt result {}", static_cast<int>(result));
    }
  } catch (const nlopt::forced_stop&) {
    stopped_by = failure.empty() ? "interrupted" : "error: " + failure;
  } catch (const nlopt::roundoff_limited&) {
    stopped_by = "round-off limited";
  }
  if (evaluations == 0) {
    throw std::runtime_error("calibrate: no evaluation finished" +
                             (failure.empty() ? std::string() : ": " + failure));
  }
  if (!failure.empty()) log << "calibrate: stopped by an error: " << failure << "\n";

  // The fitted rates on draws no evaluation saw: how much of the fit is its own seed's luck. A
  // check that fails or is interrupted is recorded as such; the fit is kept.
  nlohmann::json check = nullptr;
  if (plan.check_seed && failure.empty() && !stop.load()) {
    try {
      const Scored checked = score(best_noise, *plan.check_seed);
      check = {{"model_seed", *plan.check_seed},
               {"repeats", plan.repeats},
               {"objective", checked.objective},
               {"fidelity", fidelity_to_json(table_fidelity(checked.tables, paper))}};
      log << fmt::format("check on model seed {}: objective {:.4f} (fitted on seed {}: {:.4f})\n",
                         *plan.check_seed, checked.objective, plan.seed, best_objective)
          << std::flush;
    } catch (const nlopt::forced_stop&) {
      check = {{"model_seed", *plan.check_seed}, {"error", "interrupted"}};
    } catch (const std::exception& e) {
      check = {{"model_seed", *plan.check_seed}, {"error", e.what()}};
      log << "calibrate: the check on model seed " << *plan.check_seed << " failed: " << e.what()
          << "\n";
    }
  }

  CalibrationResult result;
  result.profile = plan.start;
  result.profile.noise = best_noise;
  result.objective = best_objective;
  result.evaluations = evaluations;
  nlohmann::json residuals = nlohmann::json::array();
  for (const auto& r : best_cells) {
    residuals.push_back({{"table", r.table},
                         {"row", r.row},
                         {"env", r.env},
                         {"method", r.method},
                         {"success_rate", r.success},
                         {"paper_success_rate", r.paper_success},
                         {"success_residual", r.success - r.paper_success},
                         {"spl", r.spl},
                         {"paper_spl", r.paper_spl},
                         {"spl_residual", r.spl - r.paper_spl}});
  }
  std::vector<std::string> fitted_names;
  for (const auto* c : fitted) fitted_names.emplace_back(c->name);
  result.profile.calibration = {
      {"fitted_tables", kFittedTables},
      {"planners", plan.planners},
      {"channels", fitted_names},
      {"algorithm", plan.algorithm},
      {"max_evaluations", plan.max_evaluations},
      {"max_time_s", plan.max_time_s},
      {"evaluations", evaluations},
      {"stopped_by", stopped_by},
      {"initial_step", plan.initial_step},
      {"repeats", plan.repeats},
      {"seeds",
       {{"model_seed", plan.seed},
        {"repeats", plan.repeats},
        {"note",
         "every evaluation runs the same trials with the model seed and repeats "
         "0..repeats-1 (common random numbers)"}}},
      {"groups",
       plan.groups.empty() ? std::vector<std::string>{"G1", "G2", "G3", "G4"} : plan.groups},
      {"weights", {{"success_rate", plan.success_weight}, {"spl", plan.spl_weight}}},
      {"objective", best_objective},
      {"start_rates",
       [&] {
         nlohmann::json rates = nlohmann::json::object();
         for (const auto* c : fitted) rates[std::string(c->name)] = plan.start.noise.*c->field;
         return rates;
       }()},
      {"residuals", residuals},
      {"trace", trace},
      {"check", check},
  };
  return result;
}

}  // namespace lipbench::experiments
