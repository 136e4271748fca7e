// The command line of `lipbench run` (the flags `reproduce` and `sweep` share with it): the
// input is the argument list, one argument a line. It is parsed by the program's own options
// (app/run_flags.h), made into a run plan (--planner-param PLANNER:NAME=VALUE, --llm-for
// PLANNER=SPEC, --llm specs, --shard, --mode), and the plan resolved as a run resolves it before
// its first trial: planner rows and variants, the selection against the shipped scenarios, the
// work units, every planner made from its parameters and every model from its spec. A wrong
// command line must end in a usage error or an std::invalid_argument / std::runtime_error with a
// message; any other exception, or an empty message, is a finding. --plugin is not loaded (the
// plugin loader has its own tests).

#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/llm_options.h"
#include "app/plugin_options.h"
#include "app/run_flags.h"
#include "experiments/selection.h"
#include "fuzz/fuzz_support.h"
#include "scenarios/scenario.h"

namespace {

// At most this many arguments: a longer line only repeats options.
constexpr std::size_t kMaxArguments = 40;

const lipbench::ScenarioCatalog& shipped_catalog() {
  static const lipbench::ScenarioCatalog catalog = [] {
    auto loaded = lipbench::ScenarioCatalog::load(lipbench::default_scenarios_dir());
    if (!loaded) {
      std::fprintf(stderr, "%s\n", loaded.error().message.c_str());
      std::abort();
    }
    return std::move(*loaded);
  }();
  return catalog;
}

void require_message(const std::exception& e) {
  if (std::strlen(e.what()) > 0) return;
  std::fprintf(stderr, "an error without a message\n");
  std::abort();
}

// The checks of a run plan before its first trial; throws what a run would throw.
void resolve(const lipbench::experiments::RunPlan& plan) {
  namespace ex = lipbench::experiments;
  static const lipbench::PlannerRegistry planners = lipbench::app::make_planner_registry({});
  static const lipbench::llm::LanguageModelRegistry models = lipbench::app::make_llm_registry();
  const auto specs = ex::resolve_planners(planners, plan.planners, plan.planner_params, {});
  const auto selected = ex::select_trials(shipped_catalog(), plan.selection);
  std::vector<std::string> ids, names;
  for (const auto* trial : selected.trials) ids.push_back(trial->id);
  for (const auto& spec : specs) names.push_back(spec.name);
  (void)ex::make_work_units(ids, names, plan.repeats, plan.shard);
  for (const auto& spec : specs) (void)planners.create(spec.type, spec.params);
  (void)models.create(plan.models.default_model);
  for (const auto& [planner, model] : plan.models.per_planner) (void)models.create(model);
}

}  // namespace

// Loads the shipped scenarios once before the first input: the catalog holds every experiment's
// trials (thousands), and under the sanitizers its loading takes seconds that libFuzzer's
// per-input timeout must not count against the first input.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  (void)shipped_catalog();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> arguments{"run"};
  const std::string text = lipbench::fuzz::text_of(data, size);
  for (std::size_t start = 0; start <= text.size() && arguments.size() <= kMaxArguments;) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    arguments.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  std::vector<char*> argv;
  for (auto& argument : arguments) argv.push_back(argument.data());

  CLI::App command{"run"};
  lipbench::app::RunFlags flags;
  lipbench::app::add_run_options(command, flags);
  try {
    command.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    // Help (exit code 0) is no error; every other parse error is the usage error main prints.
    if (e.get_exit_code() != 0) require_message(e);
    return 0;
  }
  flags.plugins.clear();
  try {
    resolve(lipbench::app::make_plan(flags));
  } catch (const std::invalid_argument& e) {
    require_message(e);
  } catch (const std::runtime_error& e) {
    require_message(e);
  }
  return 0;
}
