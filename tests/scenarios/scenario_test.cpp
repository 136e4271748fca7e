#include "scenarios/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "harness/plan.h"
#include "scenarios/min_steps_cache.h"

namespace lipbench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kScenarios = std::string(LIPBENCH_SOURCE_DIR) + "/scenarios";

/// The shipped catalog, loaded once for the whole test program.
const ScenarioCatalog& shipped() {
  static const ScenarioCatalog catalog = [] {
    auto c = ScenarioCatalog::load(kScenarios);
    if (!c) throw std::runtime_error(c.error().message);
    return std::move(*c);
  }();
  return catalog;
}

json read(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}

/// A scratch copy of the shipped scenarios directory that a test may edit.
class ScratchScenarios : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(LIPBENCH_BINARY_DIR) / "scenario_test_scratch" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy(kScenarios, dir_, fs::copy_options::recursive);
    fs::remove(dir_ / "min_steps.json");
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& rel, const json& doc) {
    std::ofstream out(dir_ / rel);
    out << doc.dump(2);
  }
  std::string error() const {
    auto c = ScenarioCatalog::load(dir_.string());
    return c ? std::string() : c.error().message;
  }
  fs::path dir_;
};

TEST(ShippedScenarios, LoadWithTheTrialCountsOfThePaper) {
  const ScenarioCatalog& c = shipped();
  int a = 0, b = 0;
  for (const Trial* t : c.trials_of("exp1")) (t->env_name == "A" ? a : b)++;
  EXPECT_EQ(a, 189);
  EXPECT_EQ(b, 189);
  EXPECT_EQ(c.trials_of("exp2").size(), 135u);
  // Besides the paper's 513: the generality dev set (docs/reference-model.md).
  EXPECT_EQ(c.trials_of("dev").size(), 5826u);
  EXPECT_EQ(c.trials_of("dev-c").size(), 3636u);
  EXPECT_EQ(c.trials().size(), 513u + 5826u + 3636u);
}

TEST(ShippedScenarios, GroupsHaveTheirSizesAndTrialIdsTheirForm) {
  std::map<std::string, std::set<std::string>> instructions;
  for (const auto& t : shipped().trials()) instructions[t.group].insert(t.instruction_id);
  EXPECT_EQ(instructions["G1"].size(), 15u);
  EXPECT_EQ(instructions["G2"].size(), 15u);
  EXPECT_EQ(instructions["G3"].size(), 15u);
  EXPECT_EQ(instructions["G4"].size(), 18u);
  EXPECT_EQ(instructions["E2"].size(), 15u);
  ASSERT_NE(shipped().find("exp1:A:G2-07:C3"), nullptr);
  const Trial* t = shipped().find("exp2:C:E2-07:L3:C1");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->level, "L3");
  EXPECT_EQ(t->constraint, "C1");
  auto parts = parse_trial_id("exp2:C:E2-07:L3:C1");
  ASSERT_TRUE(parts);
  EXPECT_EQ(make_trial_id(*parts), "exp2:C:E2-07:L3:C1");
  EXPECT_FALSE(parse_trial_id("exp1:A:G2-07"));
}

TEST(ShippedScenarios, TableOneExamplesAreVerbatim) {
  auto text = [](const char* id) { return shipped().find(id)->text; };
  EXPECT_EQ(text("exp1:A:G1-01:C1"),
            "Stack the blocks in the order of red, yellow on the middle, and put green block and "
            "blue block on the different corner of the table.");
  EXPECT_EQ(text("exp1:A:G2-01:C1"),
            "Put green cube on the lower right edge, and stack cubes in order of red, blue on the "
            "upper right edge.");
  EXPECT_EQ(text("exp1:A:G3-01:C1"),
            "Put the blocks in the order of red, blue, yellow, and green clockwise starting from "
            "the top right corner.");
  EXPECT_EQ(text("exp1:A:G4-01:C1"),
            "Put bowl to the middle, then put red, green, and blue block in the bowl.");
}

TEST(ShippedScenarios, ConstraintsAreThePapersConditions) {
  auto colours = [](const Trial& t, const std::string& arm) {
    std::set<Colour> out;
    for (Colour c : t.env.find_arm(arm)->allowed_colours) out.insert(c);
    return out;
  };
  const Trial& c2 = *shipped().find("exp2:C:E2-01:L1:C2");
  EXPECT_EQ(colours(c2, "robot1"), (std::set<Colour>{Colour::red, Colour::blue, Colour::yellow}));
  EXPECT_EQ(colours(c2, "robot2"), (std::set<Colour>{Colour::red, Colour::green}));
  EXPECT_EQ(colours(c2, "robot3").size(), 4u);
  const Trial& c3 = *shipped().find("exp1:B:G1-01:C3");
  EXPECT_EQ(colours(c3, "robot1"), (std::set<Colour>{Colour::red, Colour::blue}));
  EXPECT_EQ(colours(c3, "robot2"), (std::set<Colour>{Colour::yellow, Colour::green}));
}

TEST(ShippedScenarios, TrialsHoldOnlyTheInstructionsObjects) {
  const Trial& g1 = *shipped().find("exp1:A:G1-01:C1");
  EXPECT_EQ(g1.env.objects.size(), 4u);
  EXPECT_EQ(g1.initial.objects.size(), 4u);
  const Trial& g4 = *shipped().find("exp1:A:G4-01:C1");
  EXPECT_EQ(g4.env.objects.size(), 5u);
  EXPECT_NE(g4.env.find_object("yellow bowl"), nullptr);
}

TEST(ShippedScenarios, EnvironmentBStartsSomeObjectsOnTheShelf) {
  int on_shelf = 0;
  for (const Trial* t : shipped().trials_of("exp1")) {
    if (t->env_name != "B" || t->constraint != "C1") continue;
    bool any = false;
    for (const auto& [name, where] : t->initial.objects) {
      if (auto* s = std::get_if<OnSpot>(&where); s && s->area == "shelf") any = true;
    }
    on_shelf += any;
  }
  EXPECT_EQ(on_shelf, 63);
}

TEST(ShippedScenarios, NoGoalHoldsAtStepZero) {
  for (const auto& t : shipped().trials()) {
    EXPECT_FALSE(evaluate(t.goal, t.env, t.initial).satisfied) << t.id;
  }
}

TEST(ShippedScenarios, EveryCachedReferencePlanSucceedsInExactlyMinSteps) {
  for (const auto& t : shipped().trials()) {
    ASSERT_TRUE(t.min_steps) << t.id << ": no current record in min_steps.json";
    EXPECT_GE(t.min_steps->min_steps, 1);
    EXPECT_EQ(t.min_steps->plan.steps.size(), static_cast<std::size_t>(t.min_steps->min_steps));
    for (const auto& error : check_cached_min_steps(t)) ADD_FAILURE() << error;
    EXPECT_NE(t.min_steps->method.find("verified with execute_plan"), std::string::npos);
  }
}

TEST(ShippedScenarios, SummaryJsonHasTheListedFields) {
  json j = trial_summary_json(*shipped().find("exp2:C:E2-07:L3:C1"));
  for (const char* key : {"id", "experiment", "env", "instruction_id", "group", "level",
                          "constraint", "text", "min_steps"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["min_steps"].is_number_integer());
  EXPECT_FALSE(trial_summary_json(*shipped().find("exp1:A:G1-01:C1")).contains("level"));
}

TEST_F(ScratchScenarios, ACopyOfTheShippedFilesLoads) { EXPECT_EQ(error(), ""); }

TEST_F(ScratchScenarios, NamesWithTheTrialIdSeparatorAreRejected) {
  json env = read((dir_ / "environments/A.json").string());
  env["name"] = "A:1";
  write("environments/A.json", env);
  json suite = read((dir_ / "exp1/g2.json").string());
  suite["instructions"][3]["id"] = "G2:04";
  write("exp1/g2.json", suite);
  const std::string message = error();
  EXPECT_NE(message.find("environments/A.json: name: 'A:1' must not contain ':' (it separates "
                         "the parts of a trial id)"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("exp1/g2.json: instructions[3].id: 'G2:04' must not contain ':'"),
            std::string::npos)
      << message;
}

TEST_F(ScratchScenarios, OverflowingNumbersNameTheFileAndOtherErrorsStillShow) {
  std::ofstream(dir_ / "environments/B.json") << R"({"kind": "environment", "x": 1e999})";
  json suite = read((dir_ / "exp1/g2.json").string());
  suite["instructions"][6].erase("text");
  write("exp1/g2.json", suite);
  const std::string message = error();
  EXPECT_NE(message.find("environments/B.json: not valid JSON: "), std::string::npos) << message;
  EXPECT_NE(message.find("number overflow"), std::string::npos) << message;
  EXPECT_NE(message.find("exp1/g2.json: instructions[6]: missing field \"text\""),
            std::string::npos)
      << message;
}

TEST_F(ScratchScenarios, AnEnvironmentFileThatIsADirectoryIsAnError) {
  fs::create_directories(dir_ / "environments/D.json");
  const std::string message = error();
  EXPECT_NE(message.find("environments/D.json: is a directory, not a file"), std::string::npos)
      << message;
}

TEST_F(ScratchScenarios, AbsurdGeometryFailsTheStaticChecksAtOnce) {
  json env = read((dir_ / "environments/C.json").string());
  env["areas"][0]["spots"][0]["position"] = {1e300, 0.3};
  env["areas"][0]["spots"][1]["position"] = {40.0, 0.3};
  env["links"] = json::array();
  write("environments/C.json", env);
  const std::string message = error();
  EXPECT_NE(message.find("environments/C.json: areas[0].spots[0].position: coordinates must lie "
                         "within 1000 m of the origin"),
            std::string::npos)
      << message;
  // The first error stops the environment's reader; fix it to see the next checks.
  env["areas"][0]["spots"][0]["position"] = {-0.3, 0.3};
  write("environments/C.json", env);
  const std::string next = error();
  EXPECT_NE(next.find("environments/C.json: areas[0].spots[1]: spot 'top right corner' on living "
                      "room table is out of the reach of every arm"),
            std::string::npos)
      << next;
  EXPECT_NE(next.find("environments/C.json: links: no route of links leads mobile1 from"),
            std::string::npos)
      << next;
}

TEST_F(ScratchScenarios, MissingFieldIsNamedWithItsPath) {
  json doc = read((dir_ / "exp1/g2.json").string());
  doc["instructions"][6].erase("text");
  write("exp1/g2.json", doc);
  EXPECT_NE(error().find("exp1/g2.json: instructions[6]: missing field \"text\""),
            std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, WrongTypeIsNamedWithItsPath) {
  json doc = read((dir_ / "environments/A.json").string());
  doc["arms"][1]["reach"] = "far";
  write("environments/A.json", doc);
  EXPECT_NE(error().find("environments/A.json: arms[1].reach: expected a number, got a string"),
            std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, UnknownObjectInAGoalIsNamedWithItsPath) {
  json doc = read((dir_ / "exp1/g2.json").string());
  doc["instructions"][6]["goal"][1]["on_spot"]["object"] = "purple block";
  write("exp1/g2.json", doc);
  EXPECT_NE(error().find("exp1/g2.json: instructions[6].goal[1].on_spot.object: unknown object "
                         "'purple block'"),
            std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, UnknownSpotAreaAndRobotInPlacementsAreNamed) {
  json doc = read((dir_ / "exp1/g1.json").string());
  doc["instructions"][0]["placements"][0]["objects"]["red block"] = {{"spot", "lower edge"}};
  doc["instructions"][1]["placements"][1]["objects"]["blue block"] = {{"robot", "mobile9"}};
  doc["instructions"][2]["placements"][0]["objects"]["red block"] = {{"spot", "middle"},
                                                                     {"area", "garage"}};
  write("exp1/g1.json", doc);
  const std::string e = error();
  EXPECT_NE(
      e.find("instructions[0].placements[0].objects.red block.spot: unknown spot 'lower edge'"),
      std::string::npos)
      << e;
  EXPECT_NE(
      e.find("instructions[1].placements[1].objects.blue block.robot: unknown robot 'mobile9'"),
      std::string::npos)
      << e;
  EXPECT_NE(e.find("instructions[2].placements[0].objects.red block.area: unknown area 'garage'"),
            std::string::npos)
      << e;
}

TEST_F(ScratchScenarios, DuplicateInstructionIdsAreRejected) {
  json doc = read((dir_ / "exp1/g3.json").string());
  doc["instructions"][4]["id"] = "G3-02";
  write("exp1/g3.json", doc);
  EXPECT_NE(error().find("exp1/g3.json: instructions[4].id: duplicate instruction id 'G3-02'"),
            std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, InstructionIdsOfAnotherFormAreRejected) {
  json doc = read((dir_ / "exp1/g3.json").string());
  const std::vector<std::string> ids{"G3-2", "G3-002", "g3-02", "G3_02",
                                     std::string(100'000, 'G') + "-02"};
  for (const std::string& id : ids) {
    doc["instructions"][4]["id"] = id;
    write("exp1/g3.json", doc);
    EXPECT_NE(error().find("exp1/g3.json: instructions[4].id: instruction id '"), std::string::npos)
        << id.substr(0, 20) << ": " << error().substr(0, 200);
  }
}

TEST_F(ScratchScenarios, AnInstructionTextOverTwoThousandCharactersIsRejected) {
  json doc = read((dir_ / "exp1/g3.json").string());
  doc["instructions"][4]["text"] = std::string(2000, 'a');
  write("exp1/g3.json", doc);
  EXPECT_EQ(error().find("instructions[4].text"), std::string::npos) << error().substr(0, 300);
  doc["instructions"][4]["text"] = std::string(2001, 'a');
  write("exp1/g3.json", doc);
  EXPECT_NE(error().find("exp1/g3.json: instructions[4].text: an instruction of 2001 characters; "
                         "at most 2000 are read"),
            std::string::npos)
      << error().substr(0, 300);
}

TEST_F(ScratchScenarios, DuplicateSpotNamesAreRejected) {
  json doc = read((dir_ / "environments/B.json").string());
  doc["areas"][1]["spots"][1]["name"] = "shelf left";
  write("environments/B.json", doc);
  EXPECT_NE(
      error().find("environments/B.json: areas[1].spots[1].name: duplicate spot 'shelf left'"),
      std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, GoalAlreadyHoldingAtStepZeroIsRejected) {
  json doc = read((dir_ / "exp1/g1.json").string());
  // G1-10 asks for red on blue and yellow on green; start it that way in A.
  json& objects = doc["instructions"][9]["placements"][0]["objects"];
  objects["red block"] = {{"on", "blue block"}};
  objects["yellow block"] = {{"on", "green block"}};
  write("exp1/g1.json", doc);
  EXPECT_NE(error().find("instructions[9].goal: the goal already holds at step 0 in environment A"),
            std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, ContradictoryGoalIsRejected) {
  json doc = read((dir_ / "exp1/g1.json").string());
  doc["instructions"][1]["goal"].push_back({{"on", {"red block", "middle"}}});
  write("exp1/g1.json", doc);
  EXPECT_NE(error().find("instructions[1].goal[2]: contradictory goal: red block must be on"),
            std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, PhysicallyInvalidPlacementsAreRejected) {
  json doc = read((dir_ / "exp1/g1.json").string());
  json& objects = doc["instructions"][0]["placements"][0]["objects"];
  objects["red block"] = {{"spot", "top side"}};  // shared with the green block
  write("exp1/g1.json", doc);
  EXPECT_NE(error().find("both stand on top side"), std::string::npos) << error();
}

TEST_F(ScratchScenarios, MissingPlacementForAnEnvironmentIsRejected) {
  json doc = read((dir_ / "exp1/g4.json").string());
  doc["instructions"][3]["placements"].erase(1);
  write("exp1/g4.json", doc);
  EXPECT_NE(
      error().find("exp1/g4.json: instructions[3].placements: no placement for environment B"),
      std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, UnknownFieldsAndKindsAreRejected) {
  json doc = read((dir_ / "experiments/exp2.json").string());
  doc["levls"] = {"L1"};
  write("experiments/exp2.json", doc);
  EXPECT_NE(error().find("experiments/exp2.json: levls: unknown field 'levls'"), std::string::npos)
      << error();
}

TEST_F(ScratchScenarios, StaleCacheRecordsAreIgnored) {
  fs::copy(fs::path(kScenarios) / "min_steps.json", dir_ / "min_steps.json");
  json doc = read((dir_ / "exp1/g1.json").string());
  doc["instructions"][0]["text"] = "Stack red then yellow in the middle.";
  write("exp1/g1.json", doc);
  auto c = ScenarioCatalog::load(dir_.string());
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_FALSE(c->find("exp1:A:G1-01:C1")->min_steps);
  EXPECT_TRUE(c->find("exp1:A:G1-02:C1")->min_steps);
}

TEST_F(ScratchScenarios, AConstraintAnEnvironmentDoesNotDefineIsNamedWithWhatItDefines) {
  json doc = read((dir_ / "environments/A.json").string());
  doc["constraints"].erase("C3");
  write("environments/A.json", doc);
  const std::string e = error();
  EXPECT_NE(e.find("exp1.json: constraints[2]: environment A defines no constraint 'C3'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("defines C1, C2)"), std::string::npos) << e;
}

TEST_F(ScratchScenarios, AConstraintNamingAnUnknownArmOrColourIsRejectedWithItsPath) {
  json doc = read((dir_ / "environments/A.json").string());
  doc["constraints"]["C2"]["grasp"]["robot9"] = json::array({"red"});
  doc["constraints"]["C3"]["grasp"]["robot1"] = json::array({"red", "purple", "red"});
  doc["constraints"]["C4:x"] = {{"grasp", json::object()}};
  write("environments/A.json", doc);
  const std::string e = error();
  EXPECT_NE(e.find("constraints.C2.grasp.robot9: unknown arm 'robot9'"), std::string::npos) << e;
  EXPECT_NE(e.find("constraints.C3.grasp.robot1[1]: unknown colour 'purple'"), std::string::npos)
      << e;
  EXPECT_NE(e.find("constraints.C3.grasp.robot1[2]: 'red' is listed twice"), std::string::npos)
      << e;
  EXPECT_NE(e.find("must not contain ':'"), std::string::npos) << e;
}

TEST_F(ScratchScenarios, ANewConstraintAddsTrialsAndLeavesTheOtherRecordsCurrent) {
  fs::copy(fs::path(kScenarios) / "min_steps.json", dir_ / "min_steps.json");
  for (const char* env : {"A", "B"}) {
    const std::string file = std::string("environments/") + env + ".json";
    json doc = read((dir_ / file).string());
    doc["constraints"]["C4"] = {{"description", "robot2 grasps only red"},
                                {"grasp", {{"robot2", json::array({"red"})}}}};
    write(file, doc);
  }
  json exp1 = read((dir_ / "experiments/exp1.json").string());
  exp1["constraints"].push_back("C4");
  write("experiments/exp1.json", exp1);
  auto c = ScenarioCatalog::load(dir_.string());
  ASSERT_TRUE(c) << c.error().message;
  const Trial* c4 = c->find("exp1:A:G1-01:C4");
  ASSERT_NE(c4, nullptr);
  EXPECT_FALSE(c4->min_steps);  // never computed
  EXPECT_EQ(c4->env.find_arm("robot2")->allowed_colours, std::vector<Colour>{Colour::red});
  EXPECT_EQ(c4->env.find_arm("robot1")->allowed_colours.size(), 4u);
  EXPECT_TRUE(c->find("exp1:A:G1-01:C1")->min_steps);
  EXPECT_TRUE(c->find("exp1:B:G1-01:C3")->min_steps);
}

TEST_F(ScratchScenarios, ChangingAConstraintMakesOnlyTheRecordsOfItsTrialsStale) {
  fs::copy(fs::path(kScenarios) / "min_steps.json", dir_ / "min_steps.json");
  json doc = read((dir_ / "environments/A.json").string());
  doc["constraints"]["C2"]["grasp"]["robot2"] = json::array({"red", "green", "blue"});
  doc["constraints"]["C3"]["description"] = "reworded; the grasp is unchanged";
  write("environments/A.json", doc);
  auto c = ScenarioCatalog::load(dir_.string());
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_FALSE(c->find("exp1:A:G1-01:C2")->min_steps);
  EXPECT_TRUE(c->find("exp1:A:G1-01:C1")->min_steps);
  EXPECT_TRUE(c->find("exp1:A:G1-01:C3")->min_steps);
  EXPECT_TRUE(c->find("exp1:B:G1-01:C2")->min_steps);
}

TEST_F(ScratchScenarios, OverrideFileReplacesTheSuiteOfTheSameId) {
  json doc = read((dir_ / "exp2/e2.json").string());
  doc["instructions"][0]["text"] = "Changed text.";
  const std::string file = (dir_ / "e2_edit.json").string();
  std::ofstream(file) << doc.dump();
  auto c = ScenarioCatalog::load(dir_.string(), {file});
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->find("exp2:C:E2-01:L1:C1")->text, "Changed text.");
  EXPECT_EQ(c->trials().size(), 513u + 5826u + 3636u);
}

TEST_F(ScratchScenarios, ReferencePlansAreExecutedByTheValidator) {
  json doc = read((dir_ / "exp1/g1.json").string());
  // A plan that fails: robot1 may not grasp green under C3.
  doc["instructions"][0]["reference_plans"] = json::array(
      {{{"env", "A"},
        {"constraint", "C3"},
        {"steps", json::array({{{"robot1", "pick_and_place(green block, top left corner)"}}})}}});
  write("exp1/g1.json", doc);
  auto c = ScenarioCatalog::load(dir_.string());
  ASSERT_TRUE(c) << c.error().message;
  const Trial* t = c->find("exp1:A:G1-01:C3");
  ValidationOptions options;
  options.check_cache = false;
  auto results = validate_trials(*c, {t}, options);
  ASSERT_EQ(results.size(), 1u);
  ASSERT_TRUE(results[0].computed);
  ASSERT_EQ(results[0].errors.size(), 1u);
  EXPECT_NE(results[0].errors[0].find("instructions[0].reference_plans[0]: reference plan fails"),
            std::string::npos)
      << results[0].errors[0];
}

TEST(ShippedScenarios, ALoadOfSomeExperimentsHasTheFullLoadsTrialsOfThem) {
  auto some = ScenarioCatalog::load(kScenarios, {}, {"exp2", "exp1"});
  ASSERT_TRUE(some) << some.error().message;
  // Every experiment is named; only the chosen ones have their suites and trials.
  std::vector<std::string> ids;
  for (const auto& e : some->experiments()) ids.push_back(e.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"dev", "dev-c", "exp1", "exp2"}));
  EXPECT_TRUE(some->loaded("exp1"));
  EXPECT_TRUE(some->loaded("exp2"));
  EXPECT_FALSE(some->loaded("dev"));
  EXPECT_TRUE(some->trials_of("dev").empty());
  for (const auto& s : some->suites())
    EXPECT_TRUE(s.experiment == "exp1" || s.experiment == "exp2");
  std::vector<const Trial*> full = shipped().trials_of("exp1");
  for (const Trial* t : shipped().trials_of("exp2")) full.push_back(t);
  ASSERT_EQ(some->trials().size(), full.size());
  for (std::size_t i = 0; i < full.size(); ++i) {
    const Trial& a = some->trials()[i];
    const Trial& b = *full[i];
    ASSERT_EQ(a.id, b.id);
    EXPECT_EQ(some->find(a.id), &a);
    EXPECT_EQ(trial_summary_json(a), trial_summary_json(b)) << a.id;
    EXPECT_EQ(a.fingerprint, b.fingerprint) << a.id;
    EXPECT_EQ(a.initial, b.initial) << a.id;
    EXPECT_EQ(a.file, b.file) << a.id;
    EXPECT_EQ(a.path, b.path) << a.id;
    EXPECT_EQ(some->files_of(a), shipped().files_of(b)) << a.id;
    ASSERT_EQ(a.env.objects.size(), b.env.objects.size()) << a.id;
    for (std::size_t k = 0; k < a.env.objects.size(); ++k) {
      EXPECT_EQ(a.env.objects[k].name(), b.env.objects[k].name()) << a.id;
    }
    ASSERT_EQ(a.reference_plans.size(), b.reference_plans.size()) << a.id;
    for (std::size_t k = 0; k < a.reference_plans.size(); ++k) {
      EXPECT_EQ(a.reference_plans[k].steps, b.reference_plans[k].steps) << a.id;
    }
    ASSERT_TRUE(a.min_steps && b.min_steps) << a.id;
    EXPECT_EQ(a.min_steps->min_steps, b.min_steps->min_steps) << a.id;
    EXPECT_EQ(a.min_steps->method, b.min_steps->method) << a.id;
    EXPECT_EQ(a.min_steps->plan_json, b.min_steps->plan_json) << a.id;
    EXPECT_EQ(a.min_steps->plan.steps.size(), b.min_steps->plan.steps.size()) << a.id;
  }
  EXPECT_EQ(experiment_layouts(*some).size(), 2u);
  EXPECT_EQ(experiment_layouts(shipped()).size(), 4u);
}

TEST_F(ScratchScenarios, ALoadOfOneExperimentReadsNoSuiteOfTheOthers) {
  // A suite of another experiment that is not JSON, one whose instruction has no text, a
  // min-steps record of another experiment's trial that is malformed.
  std::ofstream(dir_ / "dev/dev-tune.json") << "{ not JSON";
  json suite = read((dir_ / "dev/dev-c-test.json").string());
  suite["instructions"][0].erase("text");
  write("dev/dev-c-test.json", suite);
  write("min_steps.json",
        {{"kind", "min_steps"},
         {"format_version", 1},
         {"trials", json::array({{{"id", "dev:A:DT-01:C1"}, {"min_steps", "two"}}})}});
  auto exp1 = ScenarioCatalog::load(dir_.string(), {}, {"exp1"});
  ASSERT_TRUE(exp1) << exp1.error().message;
  EXPECT_EQ(exp1->trials().size(), 378u);
  EXPECT_EQ(exp1->experiments().size(), 4u);
  // The full load and a load of the experiment with the broken files name each problem.
  for (const std::vector<std::string>& scope :
       {std::vector<std::string>{}, std::vector<std::string>{"dev", "dev-c"}}) {
    auto all = ScenarioCatalog::load(dir_.string(), {}, scope);
    ASSERT_FALSE(all);
    const std::string& message = all.error().message;
    EXPECT_NE(message.find("dev/dev-tune.json: not valid JSON"), std::string::npos) << message;
    EXPECT_NE(message.find("dev/dev-c-test.json: instructions[0]: missing field \"text\""),
              std::string::npos)
        << message;
  }
  auto dev = ScenarioCatalog::load(dir_.string(), {}, {"dev-c"});
  ASSERT_FALSE(dev);
  EXPECT_EQ(dev.error().message.find("dev-tune.json"), std::string::npos) << dev.error().message;
}

TEST_F(ScratchScenarios, EveryExperimentDocumentIsCheckedWhateverTheLoadReads) {
  json experiment = read((dir_ / "experiments/dev.json").string());
  experiment["environments"].push_back("Z");
  write("experiments/dev.json", experiment);
  auto exp1 = ScenarioCatalog::load(dir_.string(), {}, {"exp1"});
  ASSERT_FALSE(exp1);
  EXPECT_NE(exp1.error().message.find("experiments/dev.json: environments[2]: unknown "
                                      "environment 'Z'"),
            std::string::npos)
      << exp1.error().message;
}

TEST_F(ScratchScenarios, AMinStepsCacheReadForSomeExperimentsHasTheFullReadsRecordsOfThem) {
  // Besides two records of exp1 and exp2: records of other experiments, one with its id after
  // a nested plan and one malformed, and a record without an id (an error either way).
  const std::string file = (dir_ / "min_steps.json").string();
  std::ofstream(file) << R"json({"kind": "min_steps", "format_version": 1, "trials": [
    {"fingerprint": "f1", "id": "exp1:A:G1-01:C1", "method": "m", "min_steps": 1,
     "plan": [{"robot1": "pick_and_place(red block, blue block)"}]},
    {"fingerprint": "f1", "id": "dev:A:DT-01:C1", "method": "m", "min_steps": 1,
     "plan": [{"robot1": "pick_and_place(red block, blue block)"}]},
    {"plan": [[{"a": [1, {"b": [2, null, true]}]}]], "id": "dev:A:DT-01:C2",
     "fingerprint": "f2", "method": "m", "min_steps": 3},
    {"id": "dev-c:C:DCT-01:L1:C1", "min_steps": "two"},
    {"fingerprint": "f4", "id": "exp2:C:E2-01:L1:C1", "method": "m", "min_steps": 4,
     "plan": [{"robot1": "pick_and_place(red block, blue block)"}, {}]},
    {"min_steps": 5}
  ]})json";
  std::vector<std::string> full_errors, some_errors;
  const auto full = scenario_detail::read_min_steps_cache(file, full_errors);
  const auto some = scenario_detail::read_min_steps_cache(
      file, some_errors, [](std::string_view e) { return e == "exp1" || e == "exp2"; });
  EXPECT_EQ(full.records.size(), 4u);
  // The malformed record's four errors and the four of the record without an id; of them a
  // read of exp1 and exp2 has the latter only.
  EXPECT_EQ(full_errors.size(), 8u);
  ASSERT_EQ(some.records.size(), 2u);
  ASSERT_EQ(some_errors.size(), 4u);
  EXPECT_NE(some_errors[0].find("trials[5]: missing field \"id\""), std::string::npos)
      << some_errors[0];
  for (const auto& e : some_errors) EXPECT_NE(e.find("trials[5]"), std::string::npos) << e;
  for (const auto& [id, r] : some.records) {
    ASSERT_TRUE(full.records.count(id)) << id;
    const MinStepsRecord& f = full.records.at(id);
    EXPECT_EQ(r.min_steps, f.min_steps) << id;
    EXPECT_EQ(r.method, f.method) << id;
    EXPECT_EQ(r.fingerprint, f.fingerprint) << id;
    EXPECT_EQ(r.plan_json, f.plan_json) << id;
  }
  EXPECT_EQ(some.records.at("exp2:C:E2-01:L1:C1").min_steps, 4);
  // A file that is not JSON is the same error either way.
  std::ofstream(file) << R"({"kind": "min_steps", "trials": [{"id": "dev:A:DT-01:C1", )";
  std::vector<std::string> full_broken, some_broken;
  scenario_detail::read_min_steps_cache(file, full_broken);
  scenario_detail::read_min_steps_cache(file, some_broken,
                                        [](std::string_view e) { return e == "exp1"; });
  ASSERT_EQ(full_broken.size(), 1u);
  EXPECT_EQ(some_broken, full_broken);
  EXPECT_NE(full_broken[0].find("min_steps.json: not valid JSON"), std::string::npos);
}

/// The shipped min_steps.json's text.
std::string shipped_min_steps_text() {
  std::ifstream in(kScenarios + "/min_steps.json", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(MinStepsUpdate, NothingSearchedKeepsTheTextAndAnUnknownRecordIsRemovedOnlyWhenAsked) {
  const std::string text = shipped_min_steps_text();
  auto same = update_min_steps_text(shipped(), {}, "min_steps.json", text, true);
  ASSERT_TRUE(same) << same.error().message;
  EXPECT_EQ(same->text, text);
  EXPECT_EQ(same->kept, static_cast<int>(shipped().trials().size()));
  EXPECT_EQ(same->added + same->changed + same->removed, 0);
  // A record of a trial that no longer exists, after the last one.
  std::string orphaned = text;
  const std::string end = "\n  ]\n}\n";
  ASSERT_EQ(orphaned.compare(orphaned.size() - end.size(), end.size(), end), 0);
  orphaned.insert(orphaned.size() - end.size(), ",\n    {\"id\":\"exp1:A:G1-99:C1\"}");
  auto kept = update_min_steps_text(shipped(), {}, "min_steps.json", orphaned, false);
  ASSERT_TRUE(kept) << kept.error().message;
  EXPECT_EQ(kept->text, orphaned);
  auto removed = update_min_steps_text(shipped(), {}, "min_steps.json", orphaned, true);
  ASSERT_TRUE(removed) << removed.error().message;
  EXPECT_EQ(removed->removed, 1);
  EXPECT_EQ(removed->text, text);  // the last record without its comma again
}

TEST(MinStepsUpdate, ATextOutOfTheOneRecordPerLineLayoutIsAnErrorAtItsLine) {
  const std::string head = "{\n  \"kind\": \"min_steps\",\n  \"trials\": [\n";
  const auto error = [&](const std::string& records) {
    auto update =
        update_min_steps_text(shipped(), {}, "m.json", head + records + "  ]\n}\n", false);
    return update ? std::string() : update.error().message;
  };
  EXPECT_EQ(error("    {\"id\":\"a\"},\n    {\"id\":\"b\"}\n"), "");
  EXPECT_EQ(
      error("    {\"id\":\"a\"},\n    {\"id\":\"a\"}\n").rfind("m.json:5: a second record of a", 0),
      0u);
  EXPECT_EQ(error("    {\"id\":\"a\"},\n").rfind("m.json:4: a comma after the last record", 0), 0u);
  EXPECT_EQ(error("    {\"id\":\"a\"}\n    {\"id\":\"b\"}\n").rfind("m.json:4: no comma", 0), 0u);
  EXPECT_EQ(error("    {\"id\":\n    \"a\"}\n").rfind("m.json:4: not one whole record", 0), 0u);
  EXPECT_EQ(error("    {\"min_steps\":1}\n").rfind("m.json:4: not one whole record", 0), 0u);
  auto no_list = update_min_steps_text(shipped(), {}, "m.json", "{\"trials\": []}\n", false);
  ASSERT_FALSE(no_list);
  EXPECT_NE(no_list.error().message.find("one record of \"trials\" per line"), std::string::npos)
      << no_list.error().message;
}

TEST(MinStepsUpdate, AFileWrittenFromNothingHoldsTheSearchedRecordsInCatalogOrder) {
  const ScenarioCatalog& c = shipped();
  ValidationOptions options;
  options.check_cache = false;
  auto results =
      validate_trials(c, {c.find("exp1:B:G1-01:C1"), c.find("exp1:A:G1-02:C3")}, options);
  auto update = update_min_steps_text(c, results, "m.json", "", false);
  ASSERT_TRUE(update) << update.error().message;
  EXPECT_EQ(update->added, 2);
  const json doc = json::parse(update->text);
  EXPECT_EQ(doc["kind"], "min_steps");
  EXPECT_EQ(doc["format_version"], 1);
  ASSERT_EQ(doc["trials"].size(), 2u);
  EXPECT_EQ(doc["trials"][0]["id"], "exp1:A:G1-02:C3");
  EXPECT_EQ(doc["trials"][1]["id"], "exp1:B:G1-01:C1");
  EXPECT_EQ(doc["trials"][1]["fingerprint"], c.find("exp1:B:G1-01:C1")->fingerprint);
  EXPECT_EQ(doc["trials"][1]["min_steps"], results[0].computed->steps);
  // Read back as the next update reads it: every line kept.
  auto again = update_min_steps_text(c, results, "m.json", update->text, false);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->kept, 2);
  EXPECT_EQ(again->text, update->text);
  EXPECT_NE(update->text.find("\n  \"trials\": [\n    {\"fingerprint\""), std::string::npos);
}

}  // namespace
}  // namespace lipbench
