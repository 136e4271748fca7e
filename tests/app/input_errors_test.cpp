// Wrong command lines and unreadable inputs, run as the program: one clear line each and the
// documented exit status (2 for a usage or input error; docs/reliability.md).

#include <algorithm>
#include <filesystem>
#include <string>

#include "program_support.h"

namespace lipbench::test {
namespace {

class InputErrors : public ProgramTest {};

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(InputErrors, UnknownCommandSaysSoAndListsTheCommands) {
  const ProgramRun run = lipbench("frobnicate --fast");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_TRUE(has(run.err, "lipbench: error: unknown command 'frobnicate'")) << run.err;
  EXPECT_TRUE(has(run.err, "execute, plan")) << run.err;
}

TEST_F(InputErrors, UsageErrorsExitWithTwo) {
  for (const std::string arguments :
       {"", "assign --no-such-option", "execute", "assign --solver", "run --mode sideways"}) {
    const ProgramRun run = lipbench(arguments);
    EXPECT_EQ(run.exit_code, 2) << arguments << ": " << run.err;
    EXPECT_FALSE(run.err.empty()) << arguments;
  }
  EXPECT_EQ(lipbench("--help").exit_code, 0);
  EXPECT_EQ(lipbench("assign --help").exit_code, 0);
}

TEST_F(InputErrors, LlmForIsParsedAlikeByPlanAndRun) {
  for (const std::string command : {"plan --scenario exp1:A:G1-01:C1 --planner roco", "run"}) {
    const ProgramRun malformed = lipbench(command + " --llm-for roco");
    EXPECT_EQ(malformed.exit_code, 2) << command << ": " << malformed.err;
    EXPECT_TRUE(has(malformed.err, "--llm-for 'roco': expected PLANNER=SPEC")) << malformed.err;
    const ProgramRun twice =
        lipbench(command + " --llm-for roco=reference --llm-for roco=reference:seed=2");
    EXPECT_EQ(twice.exit_code, 2) << command << ": " << twice.err;
    EXPECT_TRUE(has(twice.err, "--llm-for names roco twice")) << twice.err;
  }
}

TEST_F(InputErrors, AValueGivenToAnOnOffFlagIsAUsageErrorNamingTheFlag) {
  const std::string out = " --out '" + root_.string() + "/r'";
  for (const std::string arguments :
       {"run --no-trace=--list" + out, "run --no-trace=maybe" + out,
        "sweep --channel edge_drop --values 0:0.2:0.1 --trace=often" + out}) {
    const ProgramRun run = lipbench(arguments);
    EXPECT_EQ(run.exit_code, 2) << arguments << ": " << run.err;
    EXPECT_TRUE(has(run.err, "Could not convert")) << arguments << ": " << run.err;
    EXPECT_TRUE(has(run.err, "trace")) << arguments << ": " << run.err;
    EXPECT_FALSE(has(run.err, "stoll")) << arguments << ": " << run.err;
  }
}

TEST_F(InputErrors, CountsOutOfRangeSayTheRangeInWords) {
  const ProgramRun repeats = lipbench("run --repeats 10000000 --out '" + root_.string() + "/r'");
  EXPECT_EQ(repeats.exit_code, 2);
  EXPECT_TRUE(has(repeats.err, "must be a whole number from 1 to 1000, got '10000000'"))
      << repeats.err;
  const ProgramRun zero = lipbench("run --repeats 0 --out '" + root_.string() + "/r'");
  EXPECT_EQ(zero.exit_code, 2);
  EXPECT_TRUE(has(zero.err, "from 1 to 1000")) << zero.err;
  EXPECT_FALSE(has(zero.err, "179769313486231570")) << zero.err;
  const ProgramRun port = lipbench("serve --port 70000");
  EXPECT_EQ(port.exit_code, 2);
  EXPECT_TRUE(has(port.err, "must be a whole number from 0 to 65535, got '70000'")) << port.err;
  const ProgramRun jobs = lipbench("run --jobs 1.5 --out '" + root_.string() + "/r'");
  EXPECT_EQ(jobs.exit_code, 2);
  EXPECT_TRUE(has(jobs.err, "from 0 to 4096, got '1.5'")) << jobs.err;
}

TEST_F(InputErrors, SweepRefusesAnUnknownChannelOrABadRangeInOneLine) {
  const std::string out = " --out '" + root_.string() + "/sweep'";
  const ProgramRun channel = lipbench("sweep --channel edge_dorp --values 0:0.5:0.1" + out);
  EXPECT_EQ(channel.exit_code, 2);
  EXPECT_TRUE(has(channel.err,
                  "lipbench: error: --channel edge_dorp is not an error channel of the reference "
                  "model (channels: "))
      << channel.err;
  EXPECT_TRUE(has(channel.err, "edge_drop")) << channel.err;
  const ProgramRun range = lipbench("sweep --channel edge_drop --values 0.5:0.1:0.1" + out);
  EXPECT_EQ(range.exit_code, 2);
  EXPECT_TRUE(has(range.err, "lipbench: error: --values '0.5:0.1:0.1': A is greater than B"))
      << range.err;
  const ProgramRun rate = lipbench("sweep --channel edge_drop --values 0:2:0.5" + out);
  EXPECT_EQ(rate.exit_code, 2);
  EXPECT_TRUE(has(rate.err,
                  "--values 2 of edge_drop: reference backend: error channel edge_drop must be "
                  "in [0, 1], not 2"))
      << rate.err;
  const ProgramRun backend =
      lipbench("sweep --channel edge_drop --values 0:1:0.5 --llm openai:model=x" + out);
  EXPECT_EQ(backend.exit_code, 2);
  for (const ProgramRun* run : {&channel, &range, &rate, &backend}) {
    EXPECT_EQ(std::count(run->err.begin(), run->err.end(), '\n'), 1) << run->err;
  }
  EXPECT_FALSE(std::filesystem::exists(root_ / "sweep" / "points"));
}

TEST_F(InputErrors, APlanThatIsADirectoryOrEndlessIsNamed) {
  const ProgramRun directory = lipbench("execute --plan '" + root_.string() + "'");
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_TRUE(has(directory.err, root_.string() + ": is a directory, not a file")) << directory.err;
  const ProgramRun endless = lipbench("execute --plan /dev/zero");
  EXPECT_EQ(endless.exit_code, 2);
  EXPECT_TRUE(has(endless.err, "/dev/zero: larger than the limit")) << endless.err;
}

}  // namespace
}  // namespace lipbench::test
