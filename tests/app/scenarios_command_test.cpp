// `lipbench scenarios validate FILE` run as a program: the separate report of trials whose
// minimal steps are not recorded, and the progress lines on a non-terminal stderr.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>

#include "program_support.h"

namespace lipbench::test {
namespace {

const std::string kScenarios = std::string(LIPBENCH_SOURCE_DIR) + "/scenarios";

class ScenariosCommand : public ProgramTest {};

TEST_F(ScenariosCommand, ValidateFileReportsTheTrialsWithoutRecordedMinimalStepsApart) {
  // G1 with its first instruction reworded: that instruction's six trials (A, B x C1-C3) have
  // no current record any more; the other 84 trials of the suite keep theirs.
  auto suite = nlohmann::json::parse(read_text(kScenarios + "/exp1/g1.json"));
  suite["instructions"][0]["text"] = "Put the red block in the middle of the table.";
  const std::string file = (root_ / "g1.json").string();
  std::ofstream(file) << suite.dump(2);
  const ProgramRun r =
      lipbench("scenarios validate --scenarios '" + kScenarios + "' '" + file + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("Minimal steps missing from " + kScenarios +
                       "/min_steps.json for 6 of the 90 trials checked"),
            std::string::npos)
      << r.out;
  for (const char* id : {"exp1:A:G1-01:C1", "exp1:A:G1-01:C3", "exp1:B:G1-01:C2"}) {
    EXPECT_NE(r.out.find(std::string("  ") + id + "  l_i = "), std::string::npos) << id << r.out;
  }
  EXPECT_EQ(r.out.find("G1-02"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--update-min-steps"), std::string::npos) << r.out;
  // stderr is a file here: a line at the first trial and at every tenth, not one per trial.
  EXPECT_NE(r.err.find("validating 1/90: exp1:A:G1-01:C1\n"), std::string::npos) << r.err;
  const auto lines = std::count(r.err.begin(), r.err.end(), '\n');
  EXPECT_GE(lines, 10);
  EXPECT_LE(lines, 11);
}

TEST_F(ScenariosCommand, ValidateFileWithEveryRecordCurrentPrintsNoMissingReport) {
  const ProgramRun r = lipbench("scenarios validate --scenarios '" + kScenarios + "' '" +
                                kScenarios + "/exp1/g1.json'");
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.find("Minimal steps missing"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("90 trials validated"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace lipbench::test
