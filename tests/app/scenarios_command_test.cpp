// `lipbench scenarios validate FILE` run as a program: the separate report of trials whose
// minimal steps are not recorded, the progress lines on a non-terminal stderr, and
// `--update-min-steps FILE`, which writes only the records of the files' trials.

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "program_support.h"

namespace lipbench::test {
namespace {

const std::string kScenarios = std::string(LIPBENCH_SOURCE_DIR) + "/scenarios";

class ScenariosCommand : public ProgramTest {};

/// The lines of a text, without their newlines.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The trial id of a line of min_steps.json ("" for a line that is no record).
std::string record_id(const std::string& line) {
  const std::string key = "\"id\":\"";
  const auto at = line.find(key);
  if (at == std::string::npos) return "";
  return line.substr(at + key.size(), line.find('"', at + key.size()) - at - key.size());
}

/// A scratch copy of the shipped scenario documents and min_steps.json, which
/// `--update-min-steps` may write.
class UpdateMinSteps : public ProgramTest {
 protected:
  void SetUp() override {
    ProgramTest::SetUp();
    dir_ = root_ / "scenarios";
    std::filesystem::create_directories(dir_);
    for (const char* part : {"environments", "experiments", "exp1", "exp2", "dev"}) {
      std::filesystem::copy(std::filesystem::path(kScenarios) / part, dir_ / part,
                            std::filesystem::copy_options::recursive);
    }
    shipped_ = read_text(kScenarios + "/min_steps.json");
    std::ofstream(dir_ / "min_steps.json", std::ios::binary) << shipped_;
  }
  /// `scenarios validate --update-min-steps FILE` on the scratch directory.
  ProgramRun update(const std::string& file) {
    return lipbench("scenarios validate --update-min-steps --scenarios '" + dir_.string() + "' '" +
                    file + "'");
  }
  std::string cache() const { return read_text(dir_ / "min_steps.json"); }

  std::filesystem::path dir_;
  std::string shipped_;
};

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

TEST_F(UpdateMinSteps, ANewFileAddsItsRecordsAndLeavesEveryOtherLineByteIdentical) {
  // A new suite of exp1 with one instruction: six new trials (A, B x C1-C3).
  auto suite = nlohmann::json::parse(read_text(kScenarios + "/exp1/g1.json"));
  suite["id"] = "G9";
  suite["instructions"] = nlohmann::json::array({suite["instructions"][0]});
  suite["instructions"][0]["id"] = "G9-01";
  const std::string file = (root_ / "g9.json").string();
  std::ofstream(file) << suite.dump(2);
  const ProgramRun r = update(file);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto before = lines_of(shipped_);
  const std::size_t records = std::count_if(
      before.begin(), before.end(), [](const auto& line) { return !record_id(line).empty(); });
  EXPECT_NE(r.out.find("6 records added, 0 changed, " + std::to_string(records) + " kept"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("6 trials validated"), std::string::npos) << r.out;
  // Without the six new lines the file is the old one, line for line; each new line follows the
  // record of the trial before it in catalog order.
  std::vector<std::string> others;
  std::vector<std::string> added_after;
  const auto after = lines_of(cache());
  for (std::size_t i = 0; i < after.size(); ++i) {
    if (record_id(after[i]).find(":G9-01:") == std::string::npos) {
      others.push_back(after[i]);
    } else {
      added_after.push_back(record_id(after[i - 1]));
    }
  }
  EXPECT_EQ(others, before);
  EXPECT_EQ(added_after,
            (std::vector<std::string>{"exp1:A:G4-18:C3", "exp1:A:G9-01:C1", "exp1:A:G9-01:C2",
                                      "exp1:B:G4-18:C3", "exp1:B:G9-01:C1", "exp1:B:G9-01:C2"}));
}

TEST_F(UpdateMinSteps, OnlyTheChangedRecordsOfTheFileAreRewrittenInPlace) {
  // G1-01 reworded: its six records are stale. G1-02 A C1's record gets a wrong l_i by hand.
  auto suite = nlohmann::json::parse(read_text(kScenarios + "/exp1/g1.json"));
  suite["instructions"][0]["text"] = "Put the red block on the yellow block in the middle.";
  const std::string file = (root_ / "g1.json").string();
  std::ofstream(file) << suite.dump(2);
  auto before = lines_of(shipped_);
  const auto wrong = std::find_if(before.begin(), before.end(), [](const std::string& line) {
    return record_id(line) == "exp1:A:G1-02:C1";
  });
  ASSERT_NE(wrong, before.end());
  const auto steps_at = wrong->find("\"min_steps\":") + 12;
  ASSERT_LT((*wrong)[steps_at], '9') << *wrong;
  (*wrong)[steps_at] = static_cast<char>((*wrong)[steps_at] + 1);
  std::ostringstream edited;
  for (const auto& line : before) edited << line << "\n";
  std::ofstream(dir_ / "min_steps.json", std::ios::binary) << edited.str();

  const ProgramRun r = update(file);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::size_t records = std::count_if(
      before.begin(), before.end(), [](const auto& line) { return !record_id(line).empty(); });
  EXPECT_NE(r.out.find("0 records added, 7 changed, " + std::to_string(records - 7) + " kept"),
            std::string::npos)
      << r.out;
  const auto after = lines_of(cache());
  ASSERT_EQ(after.size(), before.size());
  int rewritten = 0;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const std::string id = record_id(before[i]);
    EXPECT_EQ(record_id(after[i]), id) << i;
    if (id.find(":G1-01:") == std::string::npos && id != "exp1:A:G1-02:C1") {
      EXPECT_EQ(after[i], before[i]) << i;
      continue;
    }
    ++rewritten;
    EXPECT_NE(after[i], before[i]) << id;
  }
  EXPECT_EQ(rewritten, 7);
}

TEST_F(UpdateMinSteps, AMalformedCacheIsOneErrorNamingTheFileAndLineAndNothingIsWritten) {
  const std::string file = (dir_ / "exp1/g1.json").string();
  const std::string cache_file = (dir_ / "min_steps.json").string();
  // Not JSON: the comma after the fourth record (line 9) is missing.
  auto lines = lines_of(shipped_);
  lines[8].pop_back();
  std::ostringstream broken;
  for (const auto& line : lines) broken << line << "\n";
  std::ofstream(cache_file, std::ios::binary) << broken.str();
  ProgramRun r = update(file);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find(cache_file + ": not valid JSON: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("line 10"), std::string::npos) << r.out;
  EXPECT_EQ(cache(), broken.str());

  // JSON, but a record over two lines: the layout the update rewrites line by line is not there.
  lines = lines_of(shipped_);
  const auto plan_at = lines[6].find(",\"plan\"");
  lines.insert(lines.begin() + 7, lines[6].substr(plan_at + 1));
  lines[6].erase(plan_at + 1);
  std::ostringstream split;
  for (const auto& line : lines) split << line << "\n";
  ASSERT_TRUE(nlohmann::json::accept(split.str()));
  std::ofstream(cache_file, std::ios::binary) << split.str();
  r = update(file);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find(cache_file + ":7: not one whole record with an \"id\""), std::string::npos)
      << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 2) << r.out;  // and "not written"
  EXPECT_EQ(r.err.find("validating"), std::string::npos) << r.err;      // before the search
  EXPECT_EQ(cache(), split.str());
}

}  // namespace
}  // namespace lipbench::test
