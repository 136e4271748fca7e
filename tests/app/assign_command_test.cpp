// `lipbench assign` end to end: the built program on JSON files and standard input.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace {

struct ProgramRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string read_file(const std::filesystem::path& path) {
  std::ifstream file(path);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

class AssignCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = std::filesystem::path(::testing::TempDir()) /
                 (std::string("assign_command_") + test->name());
    std::filesystem::create_directories(directory_);
  }
  void TearDown() override { std::filesystem::remove_all(directory_); }

  std::string write(const std::string& name, const std::string& text) {
    const std::filesystem::path path = directory_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  // Runs `lipbench assign <arguments>` through the shell, capturing both output streams.
  ProgramRun run(const std::string& arguments) {
    const std::string out = (directory_ / "stdout.txt").string();
    const std::string err = (directory_ / "stderr.txt").string();
    const std::string command = std::string(LIPBENCH_BINARY_DIR) + "/app/lipbench assign " +
                                arguments + " > '" + out + "' 2> '" + err + "'";
    const int status = std::system(command.c_str());
    ProgramRun result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    result.out = read_file(out);
    result.err = read_file(err);
    return result;
  }

  std::filesystem::path directory_;
};

constexpr const char* kProblem = R"({"weights": [[0.9, 0.8, 0.0], [0.85, 0.0, 0.95]]})";

TEST_F(AssignCommand, EverySolverPrintsTheOptimalAssignmentAsJson) {
  const std::string input = write("problem.json", kProblem);
  for (const std::string solver : {"sap", "ipopt", "simplex", "greedy", "brute"}) {
    const ProgramRun result = run("--solver " + solver + " --input '" + input + "'");
    ASSERT_EQ(result.exit_code, 0) << solver << ": " << result.err;
    const nlohmann::json output = nlohmann::json::parse(result.out);
    EXPECT_EQ(output["assignment"], nlohmann::json::parse("[[0, 0], [1, 2]]")) << solver;
    EXPECT_NEAR(output["objective"].get<double>(), 1.85, 1e-12) << solver;
    EXPECT_EQ(output["solver"], solver);
    EXPECT_GE(output["solve_ms"].get<double>(), 0.0) << solver;
  }
}

TEST_F(AssignCommand, DefaultsToSapOnStandardInput) {
  const std::string input = write("problem.json", kProblem);
  for (const std::string& arguments : {"< '" + input + "'", "--input - < '" + input + "'"}) {
    const ProgramRun result = run(arguments);
    ASSERT_EQ(result.exit_code, 0) << result.err;
    const nlohmann::json output = nlohmann::json::parse(result.out);
    EXPECT_EQ(output["solver"], "sap");
    EXPECT_EQ(output["assignment"].size(), 2u);
  }
}

TEST_F(AssignCommand, NeverAssignsForbiddenOrZeroWeightPairs) {
  const std::string input = write(
      "forbidden.json",
      R"({"weights": [[5, 1], [0, 0], [1, 4]], "forbidden": [[true, false], [false, false], [false, false]]})");
  const ProgramRun result = run("--input '" + input + "'");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json output = nlohmann::json::parse(result.out);
  // Without the forbidden (0, 0) = 5 the best is (2, 1) = 4 alone, not (0, 1) + (2, 0) = 2.
  EXPECT_EQ(output["assignment"], nlohmann::json::parse("[[2, 1]]"));
  EXPECT_EQ(output["objective"], 4.0);
}

TEST_F(AssignCommand, BadWeightsAreOneLineErrorsNamingTheFileAndField) {
  struct Case {
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {R"({"weights": [[1, 2], [3]]})",
       "weights[1] has 1 entries but weights[0] has 2 (every row must have one entry per skill)"},
      {R"({"weights": [[1, 2], [3, -4]]})", "weights[1][1] is negative (-4)"},
      {R"({"weights": [[1, NaN]]})", "NaN is not a valid weight"},
      {R"({"weights": [[1, Infinity]]})", "infinite weights are not allowed"},
      {R"({"weights": [[1, 1e999]]})", "number overflow"},
      {R"({"weights": [[1, "x"]]})", "weights[0][1] must be a number"},
      {R"({"weigths": [[1]]})", "unknown field \"weigths\""},
  };
  int index = 0;
  for (const Case& bad : cases) {
    const std::string input = write("bad" + std::to_string(index++) + ".json", bad.text);
    const ProgramRun result = run("--input '" + input + "'");
    EXPECT_EQ(result.exit_code, 2) << bad.text;
    EXPECT_EQ(result.out, "") << bad.text;
    EXPECT_EQ(result.err.rfind("lipbench: error: " + input + ": ", 0), 0u) << result.err;
    EXPECT_NE(result.err.find(bad.message), std::string::npos) << result.err;
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
  }
}

TEST_F(AssignCommand, MissingFileAndUnknownSolverAreErrors) {
  const ProgramRun missing = run("--input '" + (directory_ / "absent.json").string() + "'");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("absent.json: cannot open"), std::string::npos) << missing.err;
  const std::string input = write("problem.json", kProblem);
  const ProgramRun unknown = run("--solver hungarian --input '" + input + "'");
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.err.find("hungarian"), std::string::npos) << unknown.err;
}

TEST_F(AssignCommand, DirectoriesAndEndlessInputsAreClearErrors) {
  const ProgramRun directory = run("--input '" + directory_.string() + "'");
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_NE(directory.err.find("is a directory, not a file"), std::string::npos) << directory.err;
  const ProgramRun endless = run("--input /dev/zero");
  EXPECT_EQ(endless.exit_code, 2);
  EXPECT_NE(endless.err.find("/dev/zero: larger than the limit of 64.0 MiB"), std::string::npos)
      << endless.err;
}

TEST_F(AssignCommand, WeightsWhoseSumOverflowsAreRefusedNotPrintedAsNull) {
  const std::string input = write("huge.json", R"({"weights": [[1.7e308, 1.0], [1.0, 1.7e308]]})");
  for (const std::string solver : {"sap", "ipopt", "simplex", "greedy", "brute"}) {
    const ProgramRun result = run("--solver " + solver + " --input '" + input + "'");
    EXPECT_EQ(result.exit_code, 2) << solver;
    EXPECT_EQ(result.out, "") << solver;
    EXPECT_NE(result.err.find("the weights are too large"), std::string::npos) << result.err;
  }
}

TEST_F(AssignCommand, HugeAndSubnormalWeightsGiveTheOptimum) {
  const std::string huge = write("huge.json", R"({"weights": [[1e308, 7e307], [7e307, 1e300]]})");
  const std::string tiny =
      write("tiny.json", R"({"weights": [[1e-320, 2e-320], [3e-320, 1e-320]]})");
  for (const std::string solver : {"sap", "ipopt", "simplex", "brute"}) {
    const ProgramRun big = run("--solver " + solver + " --input '" + huge + "'");
    ASSERT_EQ(big.exit_code, 0) << solver << ": " << big.err;
    // 7e307 + 7e307 = 1.4e308 beats 1e308 + 1e300.
    EXPECT_EQ(nlohmann::json::parse(big.out)["assignment"],
              nlohmann::json::parse("[[0, 1], [1, 0]]"))
        << solver;
    const ProgramRun small = run("--solver " + solver + " --input '" + tiny + "'");
    ASSERT_EQ(small.exit_code, 0) << solver << ": " << small.err;
    EXPECT_EQ(nlohmann::json::parse(small.out)["assignment"],
              nlohmann::json::parse("[[0, 1], [1, 0]]"))
        << solver;
    EXPECT_GT(nlohmann::json::parse(small.out)["objective"].get<double>(), 0.0) << solver;
  }
}

}  // namespace
