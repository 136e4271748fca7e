// The example plugin end to end: lipbench installed into a fresh prefix (`cmake --install`),
// examples/planner-plugin/ configured and built against that prefix alone as a separate CMake
// project, and its planner run through `lipbench planners list|plan|run --plugin`.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "program_support.h"

namespace {

namespace fs = std::filesystem;
using lipbench::test::kLipbench;
using lipbench::test::read_text;

class ExamplePlugin : public lipbench::test::ProgramTest {
 protected:
  /// Runs a shell command; returns its exit status and its output (stdout, then stderr).
  std::pair<int, std::string> sh(const std::string& command) {
    const auto run = lipbench::test::run_program(command, root_);
    return {run.exit_code, run.out + run.err};
  }
};

TEST_F(ExamplePlugin, BuildsAgainstAFreshInstallAndRunsThroughPlugin) {
  const fs::path prefix = root_ / "prefix";
  const fs::path build = root_ / "build";
  const std::string cmake = CMAKE_COMMAND;
  auto [install_status, install_log] =
      sh(cmake + " --install '" + LIPBENCH_BINARY_DIR + "' --prefix '" + prefix.string() + "'");
  ASSERT_EQ(install_status, 0) << install_log;
  for (const char* file :
       {"include/lipbench/harness/planner.h", "include/lipbench/harness/plugin_api.h",
        "include/lipbench/llm/language_model.h", "include/lipbench/util/result.h",
        "lib/cmake/lipbench/lipbenchConfig.cmake", "lib/cmake/lipbench/lipbenchTargets.cmake"}) {
    EXPECT_TRUE(fs::exists(prefix / file)) << file;
  }

  auto [configure_status, configure_log] =
      sh(cmake + " -S '" + LIPBENCH_SOURCE_DIR + "/examples/planner-plugin' -B '" + build.string() +
         "' -DCMAKE_BUILD_TYPE=Release -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DCMAKE_CXX_COMPILER='" +
         CMAKE_CXX_COMPILER + "' -DCMAKE_PREFIX_PATH='" + prefix.string() + "'");
  ASSERT_EQ(configure_status, 0) << configure_log;
  // The example found the installed package, and compiles with the installed headers only.
  EXPECT_NE(read_text(build / "CMakeCache.txt")
                .find("lipbench_DIR:PATH=" + (prefix / "lib/cmake/lipbench").string()),
            std::string::npos);
  const auto commands = nlohmann::json::parse(read_text(build / "compile_commands.json"));
  ASSERT_EQ(commands.size(), 1u);
  const std::string compile = commands[0].at("command");
  EXPECT_NE(compile.find((prefix / "include/lipbench").string()), std::string::npos) << compile;
  EXPECT_EQ(compile.find(std::string(LIPBENCH_SOURCE_DIR) + "/harness"), std::string::npos);
  EXPECT_EQ(compile.find("-I" + std::string(LIPBENCH_SOURCE_DIR) + " "), std::string::npos)
      << compile;
  auto [build_status, build_log] = sh(cmake + " --build '" + build.string() + "'");
  ASSERT_EQ(build_status, 0) << build_log;
  const std::string plugin = (build / "libstepwise_planner.so").string();
  ASSERT_TRUE(fs::exists(plugin)) << build_log;

  auto [list_status, list] = sh(kLipbench + " planners list --plugin '" + plugin + "'");
  ASSERT_EQ(list_status, 0) << list;
  EXPECT_NE(list.find("stepwise  example plugin"), std::string::npos) << list;

  auto [plan_status, plan] = sh(kLipbench + " plan --plugin '" + plugin +
                                "' --planner stepwise --scenario exp1:B:G1-03:C2 --cache-mode off");
  EXPECT_EQ(plan_status, 0) << plan;
  EXPECT_NE(plan.find("Result: success  steps 4 (minimal 2)  SPL 0.50"), std::string::npos) << plan;

  const fs::path run = root_ / "run";
  auto [run_status, run_log] =
      sh(kLipbench + " run --plugin '" + plugin +
         "' --experiment exp1 --groups G1 --constraints C1 --planners stepwise,oracle --jobs 2 "
         "--out '" +
         run.string() + "'");
  ASSERT_EQ(run_status, 0) << run_log;
  EXPECT_NE(run_log.find("Stepwise (example)   30 / 30   succeeded (1.00)"), std::string::npos)
      << run_log;
  const std::string tables = read_text(run / "tables.md");
  EXPECT_NE(tables.find("|  | Stepwise (example) | **1.00** |"), std::string::npos) << tables;
  const auto manifest = nlohmann::json::parse(read_text(run / "manifest.json"));
  ASSERT_EQ(manifest["plugins"].size(), 1u) << manifest.dump(1);
  EXPECT_EQ(manifest["plugins"][0]["path"], plugin);
  EXPECT_EQ(manifest["plugins"][0]["planners"], nlohmann::json::array({"stepwise"}));

  // The installed program is self-contained: moved elsewhere, it reads the scenarios from its own
  // prefix (PREFIX/share/lipbench), not from the source tree. The moved copy lacks exp2, so a
  // program that read the source tree would list exp2's trials.
  const fs::path moved = root_ / "moved-prefix";
  fs::copy(prefix, moved, fs::copy_options::recursive);
  fs::remove_all(prefix);
  ASSERT_TRUE(fs::exists(moved / "share/lipbench/results/paper/tables.json"));
  ASSERT_TRUE(fs::remove(moved / "share/lipbench/scenarios/experiments/exp2.json"));
  const std::string installed =
      "env -u LIPBENCH_SCENARIOS '" + (moved / "bin/lipbench").string() + "'";
  auto [moved_list_status, moved_list] = sh(installed + " planners list --plugin '" + plugin + "'");
  ASSERT_EQ(moved_list_status, 0) << moved_list;
  EXPECT_NE(moved_list.find("stepwise  example plugin"), std::string::npos) << moved_list;
  auto [scenarios_status, scenarios] = sh(installed + " scenarios list");
  ASSERT_EQ(scenarios_status, 0) << scenarios;
  EXPECT_NE(scenarios.find("exp1:A:G1-01:C1"), std::string::npos) << scenarios;
  EXPECT_EQ(scenarios.find("exp2:"), std::string::npos) << scenarios;
}

}  // namespace
