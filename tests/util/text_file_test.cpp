// Tests of util/text_file.h's replace_file: the file is replaced whole or not at all.

#include "util/text_file.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace lipbench {
namespace {

namespace fs = std::filesystem;

/// A fresh directory under the system's temporary directory, removed at the end of the test.
class ReplaceFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("lipbench-replace-file-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string read(const fs::path& path) {
    auto text = read_text_file(path);
    return text ? *text : "(unreadable: " + text.error().message + ")";
  }

  fs::path dir_;
};

TEST_F(ReplaceFile, ReplacesTheTextAndLeavesNoTemporaryFile) {
  const fs::path file = dir_ / "records.json";
  ASSERT_TRUE(replace_file(file, std::string("old\n")));
  ASSERT_TRUE(replace_file(file, std::string("new\n")));
  EXPECT_EQ(read(file), "new\n");
  ASSERT_TRUE(replace_file(file, std::string("newer\n"), SyncToDisk::no));
  EXPECT_EQ(read(file), "newer\n");
  EXPECT_FALSE(fs::exists(replacement_path(file)));
}

TEST_F(ReplaceFile, OverwritesATemporaryFileLeftByAKilledWrite) {
  const fs::path file = dir_ / "records.json";
  ASSERT_TRUE(replace_file(file, std::string("old\n")));
  ASSERT_TRUE(replace_file(replacement_path(file), std::string("half a reco")));
  ASSERT_TRUE(replace_file(file, std::string("new\n")));
  EXPECT_EQ(read(file), "new\n");
  EXPECT_FALSE(fs::exists(replacement_path(file)));
}

TEST_F(ReplaceFile, AStreamErrorHalfWayKeepsTheOldFile) {
  const fs::path file = dir_ / "records.json";
  ASSERT_TRUE(replace_file(file, std::string("record 1\nrecord 2\n")));
  const Status<> written = replace_file(file, [](std::ostream& out) {
    out << "record 1\nrec";
    out.setstate(std::ios::badbit);
  });
  ASSERT_FALSE(written);
  ASSERT_FALSE(replace_file(
      file, [](std::ostream& out) { out.setstate(std::ios::failbit); }, SyncToDisk::no));
  EXPECT_NE(written.error().message.find(file.string() + ": cannot be written"), std::string::npos)
      << written.error().message;
  EXPECT_EQ(read(file), "record 1\nrecord 2\n");
  EXPECT_FALSE(fs::exists(replacement_path(file)));
}

/// A file-size limit (`ulimit -f`) stops the write part-way (with SIGXFSZ ignored the
/// system refuses the write with EFBIG instead of killing the process).
TEST_F(ReplaceFile, AWriteRefusedPartWayByTheSystemKeepsTheOldFile) {
  const fs::path file = dir_ / "min_steps.json";
  const std::string old_text(8192, 'o');
  ASSERT_TRUE(replace_file(file, old_text));

  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto saved_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit limited = saved;
  limited.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  const Status<> written = replace_file(file, std::string(1 << 20, 'n'));
  ::setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, saved_handler);

  ASSERT_FALSE(written);
  EXPECT_NE(written.error().message.find("File too large"), std::string::npos)
      << written.error().message;
  EXPECT_EQ(read(file), old_text);
  EXPECT_FALSE(fs::exists(replacement_path(file)));
}

TEST_F(ReplaceFile, AFailedRenameKeepsWhatIsThereAndRemovesTheTemporaryFile) {
  // A non-empty directory where the file should go: the rename over it fails.
  const fs::path file = dir_ / "taken";
  fs::create_directories(file / "inside");
  const Status<> written = replace_file(file, std::string("text\n"));
  ASSERT_FALSE(written);
  EXPECT_TRUE(fs::is_directory(file / "inside"));
  EXPECT_FALSE(fs::exists(replacement_path(file)));
}

TEST_F(ReplaceFile, AMissingDirectoryIsAnErrorNamingTheFile) {
  const fs::path file = dir_ / "absent" / "records.json";
  const Status<> written = replace_file(file, std::string("text\n"));
  ASSERT_FALSE(written);
  EXPECT_NE(written.error().message.find(file.string()), std::string::npos);
  EXPECT_NE(written.error().message.find("No such file or directory"), std::string::npos)
      << written.error().message;
}

TEST_F(ReplaceFile, OrThrowThrowsTheErrorNamingTheFile) {
  const fs::path file = dir_ / "absent" / "report.html";
  try {
    replace_file_or_throw(file, "text\n");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ": cannot be written"), std::string::npos)
        << e.what();
  }
  replace_file_or_throw(dir_ / "report.html", "text\n");
  EXPECT_EQ(read_text_file(dir_ / "report.html").value(), "text\n");
}

}  // namespace
}  // namespace lipbench
