// Trial outcomes: trial ids, record parsing and the trials.jsonl reader (torn and corrupt lines).

#include "metrics/outcome.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace lipbench {
namespace {

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string record(const std::string& trial, const std::string& planner, bool success = true) {
  nlohmann::json j = {{"trial", trial},
                      {"planner", planner},
                      {"success", success},
                      {"failure_kind", success ? nlohmann::json(nullptr) : nlohmann::json("goal")},
                      {"steps", 3},
                      {"min_steps", 2},
                      {"process_time_s", 1.5},
                      {"llm_calls", 4}};
  return j.dump();
}

TEST(SplitTrialId, ExperimentOne) {
  auto p = split_trial_id("exp1:A:G2-07:C3");
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->experiment, "exp1");
  EXPECT_EQ(p->env, "A");
  EXPECT_EQ(p->instruction, "G2-07");
  EXPECT_EQ(p->group, "G2");
  EXPECT_EQ(p->level, "");
  EXPECT_EQ(p->constraint, "C3");
}

TEST(SplitTrialId, ExperimentTwoHasALevel) {
  auto p = split_trial_id("exp2:C:E2-07:L3:C1");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->group, "E2");
  EXPECT_EQ(p->level, "L3");
  EXPECT_EQ(p->constraint, "C1");
}

TEST(SplitTrialId, RejectsMalformedIds) {
  EXPECT_FALSE(split_trial_id("exp1:A:C3"));
  EXPECT_FALSE(split_trial_id("exp1::G1-01:C1"));
  EXPECT_FALSE(split_trial_id("a:b:c:d:e:f"));
}

TEST(ParseOutcome, ReadsTheRecordFields) {
  auto o = parse_outcome(nlohmann::json::parse(record("exp1:B:G4-01:C2", "roco", false)));
  ASSERT_TRUE(o) << o.error().message;
  EXPECT_EQ(o->key.planner, "roco");
  EXPECT_EQ(o->key.repeat, 0);
  EXPECT_EQ(o->parts.env, "B");
  EXPECT_FALSE(o->success);
  EXPECT_EQ(o->failure_kind, "goal");
  EXPECT_EQ(o->steps, 3);
  EXPECT_EQ(o->min_steps, 2);
  EXPECT_DOUBLE_EQ(o->process_time_s, 1.5);
  EXPECT_EQ(o->llm_calls, 4);
}

TEST(ParseOutcome, NamesAMissingField) {
  nlohmann::json j = nlohmann::json::parse(record("exp1:A:G1-01:C1", "lip-llm"));
  j.erase("steps");
  auto o = parse_outcome(j);
  ASSERT_FALSE(o);
  EXPECT_NE(o.error().message.find("\"steps\""), std::string::npos);
}

TEST(ReadTrialsFile, MissingFileIsEmpty) {
  auto f = read_trials_file(std::filesystem::path(::testing::TempDir()) / "no-such.jsonl");
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->records.empty());
  EXPECT_FALSE(f->torn_last_line);
}

TEST(ReadTrialsFile, DetectsATornLastLine) {
  const std::string a = record("exp1:A:G1-01:C1", "lip-llm") + "\n";
  const std::string b = record("exp1:A:G1-02:C1", "lip-llm") + "\n";
  const std::string torn = record("exp1:A:G1-03:C1", "lip-llm").substr(0, 30);
  auto f = read_trials_file(write_file("torn.jsonl", a + b + torn));
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->records.size(), 2u);
  EXPECT_TRUE(f->torn_last_line);
  EXPECT_EQ(f->complete_bytes, a.size() + b.size());
}

TEST(ReadTrialsFile, ACorruptLineInTheMiddleIsAnErrorNamingFileAndLine) {
  const std::string text = record("exp1:A:G1-01:C1", "lip-llm") + "\n{\"trial\": broken\n" +
                           record("exp1:A:G1-02:C1", "lip-llm") + "\n";
  const auto path = write_file("corrupt.jsonl", text);
  auto f = read_trials_file(path);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find(path.string() + ":2:"), std::string::npos) << f.error().message;
}

TEST(ReadTrialsFile, ARepeatedKeyIsAnError) {
  const std::string line = record("exp1:A:G1-01:C1", "lip-llm") + "\n";
  auto f = read_trials_file(write_file("dup.jsonl", line + line));
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("second time"), std::string::npos);
}

TEST(ReadTrialsFile, RepeatsAreDistinctKeys) {
  nlohmann::json a = nlohmann::json::parse(record("exp1:A:G1-01:C1", "lip-llm"));
  nlohmann::json b = a;
  b["repeat"] = 1;
  auto f = read_trials_file(write_file("repeats.jsonl", a.dump() + "\n" + b.dump() + "\n"));
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->records.size(), 2u);
}

}  // namespace
}  // namespace lipbench
