#pragma once
// Helpers of the tests that run programs (the built `lipbench`, cmake) through the shell.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lipbench::test {

/// The built program.
inline const std::string kLipbench = std::string(LIPBENCH_BINARY_DIR) + "/app/lipbench";

/// The bytes of a file, empty when it cannot be read.
inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The exit status (-1 when killed) and the output streams of a command.
struct ProgramRun {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs a shell command with no input; its output goes through files in `dir`.
inline ProgramRun run_program(const std::string& command, const std::filesystem::path& dir) {
  const std::string out = (dir / "stdout.txt").string();
  const std::string err = (dir / "stderr.txt").string();
  const int status =
      std::system((command + " > '" + out + "' 2> '" + err + "' < /dev/null").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(out), read_text(err)};
}

/// A fresh directory per test under GoogleTest's temporary directory, removed afterwards.
class ProgramTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = std::filesystem::path(::testing::TempDir()) /
            (std::string(test->test_suite_name()) + "_" + test->name() + "_" +
             std::to_string(getpid()));
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }

  /// Runs `lipbench <arguments>`.
  ProgramRun lipbench(const std::string& arguments) {
    return run_program(kLipbench + " " + arguments, root_);
  }

  std::filesystem::path root_;
};

}  // namespace lipbench::test
