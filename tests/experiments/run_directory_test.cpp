// The run directory: one torn-line policy, records validated with their line number, resume
// keeping good records and dropping errored ones and a torn line, and the lock.

#include "experiments/run_directory.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace lipbench::experiments {
namespace {

namespace fs = std::filesystem;

class RunDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           ("run_directory_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string record(const std::string& trial, const std::string& planner,
                            const std::string& failure_kind = "") {
    nlohmann::json r = {{"trial", trial}, {"planner", planner}, {"success", failure_kind.empty()},
                        {"steps", 2},     {"min_steps", 2},     {"process_time_s", 1.5}};
    if (!failure_kind.empty()) r["failure_kind"] = failure_kind;
    if (failure_kind == "errored") r["llm_error"] = {{"kind", "connection"}};
    return r.dump() + "\n";
  }
  void write(const std::string& text) {
    std::ofstream(trials_path(dir_), std::ios::binary) << text;
  }
  std::string contents() const {
    std::ifstream in(trials_path(dir_), std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path dir_;
};

TEST_F(RunDirectory, ATornLastLineIsLeftOutAndTheRestRead) {
  const std::string a = record("exp1:A:G1-01:C1", "roco"), b = record("exp1:A:G1-02:C1", "roco");
  write(a + b + b.substr(0, 10));
  const RunRecords r = read_run_records(trials_path(dir_));
  EXPECT_TRUE(r.torn_last_line);
  ASSERT_EQ(r.outcomes.size(), 2u);
  EXPECT_EQ(r.outcomes[1].key.trial, "exp1:A:G1-02:C1");
  EXPECT_EQ(contents(), a + b + b.substr(0, 10)) << "reading never changes the file";
}

TEST_F(RunDirectory, ARecordMissingAFieldIsAnErrorWithItsLineNumber) {
  nlohmann::json incomplete = {{"trial", "exp1:A:G1-03:C1"}, {"planner", "roco"}};
  write(record("exp1:A:G1-01:C1", "roco") + "\n" + incomplete.dump() + "\n");
  try {
    read_run_records(trials_path(dir_));
    FAIL() << "an incomplete record was accepted";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(trials_path(dir_).string() + ":3:"), std::string::npos) << message;
    EXPECT_NE(message.find("success"), std::string::npos) << message;
  }
  // Resume validates before deciding what to run, and leaves the file alone.
  const std::string before = contents();
  EXPECT_THROW(
      prepare_resume(dir_, {{"exp1:A:G1-01:C1", "roco", 0}, {"exp1:A:G1-03:C1", "roco", 0}}),
      std::runtime_error);
  EXPECT_EQ(contents(), before);
}

TEST_F(RunDirectory, ResumeKeepsGoodRecordsAndDropsErroredOnesAndATornLine) {
  const std::string good = record("exp1:A:G1-01:C1", "roco");
  const std::string failed = record("exp1:A:G1-02:C1", "roco", "goal");
  const std::string errored = record("exp1:A:G1-03:C1", "roco", "errored");
  write(good + errored + failed + good.substr(0, 7));
  const std::set<OutcomeKey> wanted = {{"exp1:A:G1-01:C1", "roco", 0},
                                       {"exp1:A:G1-02:C1", "roco", 0},
                                       {"exp1:A:G1-03:C1", "roco", 0},
                                       {"exp1:A:G1-04:C1", "roco", 0}};
  const ResumeState state = prepare_resume(dir_, wanted);
  EXPECT_TRUE(state.torn_last_line);
  EXPECT_EQ(state.errored, 1u);
  EXPECT_EQ(state.done,
            (std::set<OutcomeKey>{{"exp1:A:G1-01:C1", "roco", 0}, {"exp1:A:G1-02:C1", "roco", 0}}));
  const RunRecords after = read_run_records(trials_path(dir_));
  EXPECT_FALSE(after.torn_last_line);
  EXPECT_EQ(after.records.size(), 2u);
  EXPECT_EQ(contents().back(), '\n');
}

TEST_F(RunDirectory, ResumeRefusesARecordOfAnotherRun) {
  write(record("exp1:A:G1-01:C1", "roco"));
  try {
    prepare_resume(dir_, {{"exp1:A:G1-02:C1", "roco", 0}});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not part of this run"), std::string::npos) << e.what();
  }
}

TEST_F(RunDirectory, ASecondLockNamesTheHoldersPid) {
  const RunLock held(dir_);
  // Another process (the lock is per open file description, so a child must try).
  int pipe_fds[2];
  ASSERT_EQ(pipe(pipe_fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::string message = "locked";
    try {
      const RunLock second(dir_);
    } catch (const std::runtime_error& e) {
      message = e.what();
    }
    (void)!::write(pipe_fds[1], message.data(), message.size());
    _exit(0);
  }
  ::close(pipe_fds[1]);
  std::string message;
  char buffer[256];
  for (ssize_t n; (n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, n);
  ::close(pipe_fds[0]);
  waitpid(child, nullptr, 0);
  EXPECT_NE(
      message.find("in use by another lipbench process (PID " + std::to_string(getpid()) + ")"),
      std::string::npos)
      << message;
}

TEST_F(RunDirectory, TheLockIsReleasedWithItsObject) {
  { const RunLock first(dir_); }
  EXPECT_NO_THROW(RunLock second(dir_));
}

}  // namespace
}  // namespace lipbench::experiments
