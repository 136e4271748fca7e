// Selection of trials, planner rows (variants, parameters) and the work units of shards.

#include "experiments/selection.h"

#include <gtest/gtest.h>

#include <set>

#include "planners/planners.h"

namespace lipbench::experiments {
namespace {

const ScenarioCatalog& catalog() {
  static const ScenarioCatalog loaded = [] {
    auto c = ScenarioCatalog::load(default_scenarios_dir());
    if (!c) throw std::runtime_error(c.error().message);
    return std::move(*c);
  }();
  return loaded;
}

TEST(ParseShard, AcceptsKOfNAndRejectsTheRest) {
  EXPECT_EQ(parse_shard("2/5"), (Shard{2, 5}));
  EXPECT_EQ(parse_shard("1/1"), (Shard{1, 1}));
  for (const char* bad : {"0/3", "4/3", "3", "/3", "1/", "a/b", "-1/3", "1/9999999"}) {
    EXPECT_THROW(parse_shard(bad), std::invalid_argument) << bad;
  }
}

TEST(MakeWorkUnits, ShardsPartitionTheRunInCatalogOrder) {
  const std::vector<std::string> trials = {"t1", "t2", "t3"};
  const std::vector<std::string> planners = {"a", "b"};
  const WorkUnits whole = make_work_units(trials, planners, 2, std::nullopt);
  ASSERT_EQ(whole.units.size(), 12u);
  EXPECT_EQ(whole.all, 12u);
  EXPECT_EQ(whole.units[0].key, (OutcomeKey{"t1", "a", 0}));
  EXPECT_EQ(whole.units[1].key, (OutcomeKey{"t1", "a", 1}));
  EXPECT_EQ(whole.units[2].key, (OutcomeKey{"t1", "b", 0}));
  EXPECT_EQ(whole.units[11].trial, 2u);
  std::vector<WorkUnit> joined;
  for (int k = 1; k <= 5; ++k) {
    const WorkUnits shard = make_work_units(trials, planners, 2, Shard{k, 5});
    EXPECT_EQ(shard.all, 12u);
    for (const auto& u : shard.units) joined.push_back(u);
  }
  std::sort(joined.begin(), joined.end(),
            [](const WorkUnit& a, const WorkUnit& b) { return a.key < b.key; });
  std::vector<WorkUnit> expected = whole.units;
  std::sort(expected.begin(), expected.end(),
            [](const WorkUnit& a, const WorkUnit& b) { return a.key < b.key; });
  EXPECT_EQ(joined, expected);
}

TEST(SelectTrials, FiltersEveryDimensionAndNamesUnknownValues) {
  Selection s;
  s.experiment = "exp1";
  s.envs = {"A"};
  s.groups = {"G1"};
  s.constraints = {"C1"};
  const SelectedTrials selected = select_trials(catalog(), s);
  EXPECT_EQ(selected.experiments, std::vector<std::string>{"exp1"});
  EXPECT_EQ(selected.trials.size(), 15u);
  for (const Trial* t : selected.trials) {
    EXPECT_EQ(t->env_name, "A");
    EXPECT_EQ(t->constraint, "C1");
  }
  Selection paper;
  paper.experiment = "exp2,exp1,exp2";  // a list, in the order given, each once
  const SelectedTrials both = select_trials(catalog(), paper);
  EXPECT_EQ(both.experiments, (std::vector<std::string>{"exp2", "exp1"}));
  EXPECT_EQ(both.trials.size(), 378u + 135u);
  std::size_t every = 0;
  for (const auto& e : catalog().experiments()) every += catalog().trials_of(e.id).size();
  EXPECT_EQ(select_trials(catalog(), Selection{}).trials.size(), every);
  s.envs = {"Z"};
  try {
    select_trials(catalog(), s);
    FAIL() << "an unknown environment was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--env Z"), std::string::npos) << e.what();
  }
  Selection unknown;
  unknown.experiment = "exp9";
  EXPECT_THROW(select_trials(catalog(), unknown), std::invalid_argument);
  unknown.experiment = "exp1,";
  EXPECT_THROW(select_trials(catalog(), unknown), std::invalid_argument);
}

TEST(ResolvePlanners, DefaultsVariantsAndParameters) {
  PlannerRegistry registry;
  register_planners(registry);
  const auto defaults = resolve_planners(registry, {}, {}, {});
  ASSERT_EQ(defaults.size(), 3u);
  EXPECT_EQ(defaults[0].name, "lip-llm");
  EXPECT_EQ(defaults[1].name, "roco");
  EXPECT_EQ(defaults[2].name, "smart-llm");

  const auto rows = resolve_planners(registry, {"lip-llm", "lip-llm@greedy", "lip-llm"},
                                     {{"lip-llm@greedy", {{"solver", "greedy"}}}}, {});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].name, "lip-llm@greedy");
  EXPECT_EQ(rows[1].type, "lip-llm");
  EXPECT_EQ(rows[1].params.at("solver"), "greedy");
  EXPECT_TRUE(rows[0].params.empty());

  EXPECT_THROW(resolve_planners(registry, {"nope"}, {}, {}), std::invalid_argument);
  EXPECT_THROW(resolve_planners(registry, {"lip-llm@"}, {}, {}), std::invalid_argument);
  EXPECT_THROW(resolve_planners(registry, {"roco"}, {{"lip-llm", {{"x", "1"}}}}, {}),
               std::invalid_argument);
}

TEST(SelectedExperiments, ListsEachNamedExperimentOnceAndNoneForAll) {
  EXPECT_EQ(selected_experiments("exp2,exp1,exp2"), (std::vector<std::string>{"exp2", "exp1"}));
  EXPECT_EQ(selected_experiments("dev"), (std::vector<std::string>{"dev"}));
  EXPECT_TRUE(selected_experiments("all").empty());
}

TEST(SelectTrials, AnExperimentTheCatalogWasLoadedWithoutIsAProgrammingError) {
  auto exp1 = ScenarioCatalog::load(default_scenarios_dir(), {}, {"exp1"});
  ASSERT_TRUE(exp1) << exp1.error().message;
  Selection selection;
  selection.experiment = "exp1";
  EXPECT_EQ(select_trials(*exp1, selection).trials.size(), 378u);
  selection.experiment = "exp1,exp2";
  EXPECT_THROW(select_trials(*exp1, selection), std::logic_error);
  selection.experiment = "all";
  EXPECT_THROW(select_trials(*exp1, selection), std::logic_error);
  // An unknown experiment is still the user's error, naming every experiment of the directory.
  selection.experiment = "exp9";
  try {
    select_trials(*exp1, selection);
    FAIL() << "exp9 was selected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(known: dev, dev-c, exp1, exp2, all)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lipbench::experiments
