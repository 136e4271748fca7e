// `--plugin` on the built program: the baselines and a plugin's planners in `planners list`, a
// run of the baselines whose oracle rows read 1.00, broken plugins refused with one line naming
// the file, and docs/adding-a-planner.md quoting the example plugin's files verbatim.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>

#include <nlohmann/json.hpp>

#include "program_support.h"

namespace {

namespace fs = std::filesystem;
using lipbench::test::ProgramRun;
using lipbench::test::read_text;

class PluginCommand : public lipbench::test::ProgramTest {
 protected:
  /// Expects `arguments` to fail with status 2 and one stderr line naming the plugin `path` and
  /// containing `expected`.
  void expect_refused(const std::string& arguments, const std::string& path,
                      const std::string& expected) {
    const ProgramRun r = lipbench(arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.out << r.err;
    EXPECT_EQ(r.err.rfind("lipbench: error: plugin " + path + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << r.err;
  }
};

TEST_F(PluginCommand, PlannersListShowsTheBaselinesAndThePluginsPlanners) {
  const ProgramRun builtin = lipbench("planners list");
  ASSERT_EQ(builtin.exit_code, 0) << builtin.err;
  for (const char* name : {"lip-llm", "roco", "smart-llm", "oracle", "sequential"}) {
    EXPECT_NE(("\n" + builtin.out).find(std::string("\n") + name + "  "), std::string::npos)
        << name;
  }
  EXPECT_EQ(builtin.out.find("test-idle"), std::string::npos);
  const ProgramRun with = lipbench("planners list --plugin " + std::string(TEST_GOOD_PLUGIN));
  ASSERT_EQ(with.exit_code, 0) << with.err;
  EXPECT_NE(with.out.find("test-idle  test plugin: finishes at once\n    unused=1  a parameter"),
            std::string::npos)
      << with.out;
  EXPECT_NE(with.out.find("oracle  "), std::string::npos);
}

TEST_F(PluginCommand, BrokenPluginsAreOneLineErrorsThatNameTheFile) {
  const std::string no_entry = TEST_NO_ENTRY_PLUGIN;
  const std::string wrong = TEST_WRONG_VERSION_PLUGIN;
  const std::string missing = (root_ / "missing.so").string();
  expect_refused("planners list --plugin " + no_entry, no_entry,
                 "does not export the entry point lipbench_register_planners");
  expect_refused("plan --scenario exp1:A:G1-01:C1 --cache-mode off --plugin " + wrong, wrong,
                 "was built for planner plugin API version");
  expect_refused("run --experiment exp1 --env A --groups G1 --constraints C1 --out " +
                     (root_ / "run").string() + " --plugin " + missing,
                 missing, "no such file");
  EXPECT_FALSE(fs::exists(root_ / "run" / "trials.jsonl"));
  expect_refused("reproduce --out " + (root_ / "reproduce").string() + " --plugin " + wrong, wrong,
                 "rebuild it against this lipbench");
  expect_refused("planners list --plugin " + std::string(TEST_GOOD_PLUGIN) + " --plugin " +
                     std::string(TEST_GOOD_PLUGIN),
                 TEST_GOOD_PLUGIN, "planner 'test-idle' is already registered");
}

TEST_F(PluginCommand, RunOfTheBaselinesPutsOracleRowsAtOne) {
  const fs::path dir = root_ / "run";
  const ProgramRun r = lipbench(
      "run --experiment exp1 --env A,B --groups G1 --constraints C2 --planners oracle,sequential "
      "--jobs 2 --out " +
      dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Oracle       30 / 30   succeeded (1.00)"), std::string::npos) << r.out;
  const std::string tables = read_text(dir / "tables.md");
  EXPECT_NE(tables.find("| G1 | Oracle | **1.00** | **1.00** |"), std::string::npos) << tables;
  EXPECT_NE(tables.find("| Sequential |"), std::string::npos) << tables;
  const auto manifest = nlohmann::json::parse(read_text(dir / "manifest.json"));
  EXPECT_EQ(manifest["plugins"], nlohmann::json::array());
}

TEST_F(PluginCommand, PluginPlannersJoinTheDefaultPlannersOfARun) {
  const ProgramRun r = lipbench(
      "run --experiment exp1 --env A --groups G1 --constraints C1 --list "
      "--plugin " +
      std::string(TEST_GOOD_PLUGIN));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* planner : {" lip-llm\n", " roco\n", " smart-llm\n", " test-idle\n"}) {
    EXPECT_NE(r.out.find(std::string("exp1:A:G1-01:C1") + planner), std::string::npos) << planner;
  }
  EXPECT_EQ(r.out.find(" oracle\n"), std::string::npos) << "baselines run only when asked for";
}

/// Every block of docs/adding-a-planner.md under a `<!-- file: PATH -->` line is that file.
TEST(AddingAPlannerDoc, QuotesTheExampleFilesVerbatim) {
  const std::string root = LIPBENCH_SOURCE_DIR;
  const std::string doc = read_text(root + "/docs/adding-a-planner.md");
  const std::regex block("<!-- file: ([^ ]+) -->\n```[a-z]*\n([\\s\\S]*?)```\n");
  int blocks = 0;
  for (std::sregex_iterator it(doc.begin(), doc.end(), block), end; it != end; ++it, ++blocks) {
    const std::string path = (*it)[1];
    EXPECT_EQ((*it)[2].str(), read_text(root + "/" + path))
        << "docs/adding-a-planner.md quotes " << path << " out of date";
  }
  EXPECT_EQ(blocks, 2);
}

}  // namespace
