// `lipbench --help` and each command's --help, run as the program, against the docs: README names
// every command, and an option that several commands share reads the same in each.

#include <regex>
#include <string>
#include <vector>

#include "program_support.h"

namespace lipbench::test {
namespace {

class Help : public ProgramTest {
 protected:
  /// The help of `lipbench <command> --help`; fails the test unless it exits with 0.
  std::string help(const std::string& command) {
    const ProgramRun run = lipbench(command + " --help");
    EXPECT_EQ(run.exit_code, 0) << command << ": " << run.err;
    return run.out;
  }
};

TEST_F(Help, TheReadmeNamesEveryCommandOfTheProgram) {
  const std::string top = help("");
  const auto section = top.find("Subcommands:");
  ASSERT_NE(section, std::string::npos) << top;
  const std::regex line(R"(\n  ([a-z]+) )");
  std::vector<std::string> commands;
  for (std::sregex_iterator it(top.begin() + section, top.end(), line), end; it != end; ++it) {
    commands.push_back((*it)[1]);
  }
  EXPECT_GE(commands.size(), 13u) << top;
  const std::string readme = read_text(std::string(LIPBENCH_SOURCE_DIR) + "/README.md");
  for (const auto& command : commands) {
    EXPECT_NE(readme.find("lipbench " + command), std::string::npos)
        << "README.md does not name `lipbench " << command << "`";
  }
}

TEST_F(Help, EveryCommandThatReadsTrialsDescribesScenariosTheSameWay) {
  std::string first;
  for (const char* command : {"execute", "plan", "run", "reproduce", "calibrate", "sweep",
                              "scenarios list", "scenarios show", "scenarios validate"}) {
    const std::string text = help(command);
    const auto at = text.find("  --scenarios ");
    ASSERT_NE(at, std::string::npos) << command << ":\n" << text;
    std::string option = text.substr(at, text.find("\n  -", at + 1) - at);
    while (!option.empty() && option.back() == '\n') option.pop_back();  // the last option's
    EXPECT_NE(option.find("(Env:LIPBENCH_SCENARIOS)"), std::string::npos) << command << option;
    // The installed program's data comes before the source tree (docs/architecture.md).
    EXPECT_NE(option.find("PREFIX/share/lipbench/scenarios"), std::string::npos)
        << command << option;
    if (first.empty()) first = option;
    EXPECT_EQ(option, first) << command;
  }
}

TEST_F(Help, RunSweepAndReproduceShareTheirPlannerAndExecutionOptions) {
  for (const char* command : {"run", "sweep", "reproduce"}) {
    EXPECT_NE(help(command).find("PLANNER@LABEL adds a variant row"), std::string::npos) << command;
  }
  for (const char* command : {"run", "sweep"}) {
    const std::string text = help(command);
    EXPECT_NE(text.find("--mode TEXT:{sync,async}=sync"), std::string::npos) << command << text;
    EXPECT_NE(text.find("(default 0: max(3 l_i, 10))"), std::string::npos) << command << text;
  }
  for (const char* command : {"plan", "execute"}) {
    EXPECT_NE(help(command).find("--mode TEXT:{sync,async}=sync"), std::string::npos) << command;
  }
}

}  // namespace
}  // namespace lipbench::test
