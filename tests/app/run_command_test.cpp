// `lipbench run`, `merge` and `report` end to end, on the built program: trial counts of the
// experiments, a run killed mid-way (emulated with --stop-after and by a real SIGKILL) and
// resumed gives the records of an uninterrupted run without duplicates, shards merged give the
// unsharded run, a replay-only run from a complete cache makes no backend call and reproduces
// the process-time column, and the refusals (other settings, missing shards, corrupt lines).

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sqlite3.h>
#include <nlohmann/json.hpp>

#include "program_support.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using lipbench::test::kLipbench;
using lipbench::test::ProgramRun;
using lipbench::test::read_text;

// A small selection: Experiment 1, Environment A, G1 under C1, every default planner.
const std::string kSelection = "--experiment exp1 --env A --groups G1 --constraints C1";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

/// The key of a record as text: "trial planner repeat".
std::string key_of(const json& r) {
  return r.at("trial").get<std::string>() + " " + r.at("planner").get<std::string>() + " " +
         std::to_string(r.value("repeat", 0));
}

/// The records of DIR/trials.jsonl by key, without the fields that measure this machine or
/// depend on what the cache held (planner compute time, cache hits, the latency source). Fails
/// the test on a duplicate key or a line that is not JSON.
std::map<std::string, json> comparable_records(const fs::path& dir) {
  std::map<std::string, json> out;
  const std::string text = read_text(dir / "trials.jsonl");
  EXPECT_TRUE(text.empty() || text.back() == '\n') << "trials.jsonl ends in a torn line";
  for (const auto& line : lines_of(text)) {
    json r = json::parse(line);
    for (const char* volatile_field : {"planner_time_s", "process_time_s", "cache_hits",
                                       "llm_time_source", "llm_attempts", "llm_retry_wait_s"}) {
      r.erase(volatile_field);
    }
    const std::string key = key_of(r);
    EXPECT_FALSE(out.count(key)) << "duplicate trial " << key;
    out[key] = r;
  }
  return out;
}

json read_json(const fs::path& path) { return json::parse(read_text(path)); }

class RunCommand : public lipbench::test::ProgramTest {
 protected:
  /// Checks that the tables, report.html and trial pages of the run in `dir` are byte-equal to
  /// those `lipbench report` renders again from its trials.jsonl into `again`.
  void expect_files_rendered_again(const fs::path& dir, const fs::path& again) {
    const ProgramRun r = lipbench("report " + dir.string() + " --out " + again.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* file :
         {"tables.md", "tables.csv", "tables.tex", "tables.json", "report.html"}) {
      EXPECT_EQ(read_text(dir / file), read_text(again / file)) << file;
    }
    std::set<std::string> pages, pages_again;
    for (const auto& e : fs::directory_iterator(dir / "trials")) {
      pages.insert(e.path().filename().string());
      EXPECT_EQ(read_text(e.path()), read_text(again / "trials" / e.path().filename())) << e.path();
    }
    for (const auto& e : fs::directory_iterator(again / "trials")) {
      pages_again.insert(e.path().filename().string());
    }
    EXPECT_EQ(pages, pages_again);
    EXPECT_FALSE(pages.empty());
  }

  /// An uninterrupted run of the selection into root/name, with `flags` added.
  fs::path baseline(const std::string& name = "baseline", const std::string& flags = "") {
    const fs::path dir = root_ / name;
    const ProgramRun r =
        lipbench("run " + kSelection + " --jobs 2 " + flags + " --out " + dir.string());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return dir;
  }
};

TEST_F(RunCommand, TrialCountsOfTheExperiments) {
  const ProgramRun all = lipbench("run --experiment all --list");
  ASSERT_EQ(all.exit_code, 0) << all.err;
  std::map<std::string, int> per_planner;
  std::set<std::string> keys;
  for (const auto& line : lines_of(all.out)) {
    ++per_planner[line.substr(line.find(' ') + 1)];
    EXPECT_TRUE(keys.insert(line).second) << "listed twice: " << line;
  }
  ASSERT_FALSE(per_planner.empty());
  EXPECT_TRUE(per_planner.count("lip-llm"));
  for (const auto& [planner, count] : per_planner) {
    // Experiments 1 and 2, and the generality dev set (dev, dev-c).
    EXPECT_EQ(count, 378 + 135 + 5826 + 3636) << planner;
    const ProgramRun exp1 = lipbench("run --experiment exp1 --list --planners " + planner);
    EXPECT_EQ(lines_of(exp1.out).size(), 378u) << planner;
    const ProgramRun exp2 = lipbench("run --experiment exp2 --list --planners " + planner);
    EXPECT_EQ(lines_of(exp2.out).size(), 135u) << planner;
  }
  // The shards of a run partition it.
  std::set<std::string> union_of_shards;
  for (int k = 1; k <= 4; ++k) {
    const ProgramRun shard =
        lipbench("run --experiment all --list --shard " + std::to_string(k) + "/4");
    for (const auto& line : lines_of(shard.out)) {
      EXPECT_TRUE(union_of_shards.insert(line).second) << "in two shards: " << line;
    }
  }
  EXPECT_EQ(union_of_shards, keys);
}

TEST_F(RunCommand, ARunWritesItsFiles) {
  const fs::path dir = baseline();
  for (const char* name :
       {"manifest.json", "trials.jsonl", "tables.md", "tables.csv", "tables.tex", "tables.json"}) {
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  }
  const json manifest = read_json(dir / "manifest.json");
  EXPECT_EQ(manifest["status"], "complete");
  EXPECT_EQ(manifest["run"]["llm"]["identity"]["kind"], "reference");
  EXPECT_TRUE(manifest["command_line"].is_array());
  EXPECT_FALSE(manifest["run"]["git_revision"].get<std::string>().empty());
  const auto records = comparable_records(dir);
  EXPECT_EQ(records.size(), 15u * manifest["run"]["planners"].size());
  const std::string tables = read_text(dir / "tables.md");
  EXPECT_NE(tables.find("## Table II:"), std::string::npos);
  EXPECT_NE(tables.find("## Table III:"), std::string::npos);
  EXPECT_EQ(tables.find("## Table IV:"), std::string::npos);  // no Experiment 2 trial
}

TEST_F(RunCommand, TheReferenceModelIsNotCachedUnlessACacheIsAskedFor) {
  const fs::path plain = baseline();
  EXPECT_FALSE(fs::exists(plain / "llm-cache.sqlite"));
  const json manifest = read_json(plain / "manifest.json");
  EXPECT_EQ(manifest["cache"]["mode"], "off");
  EXPECT_TRUE(manifest["cache"]["file"].is_null());

  const fs::path recorded = baseline("recorded", "--cache-mode rw");
  EXPECT_TRUE(fs::exists(recorded / "llm-cache.sqlite"));
  EXPECT_EQ(read_json(recorded / "manifest.json")["cache"]["mode"], "rw");
  EXPECT_EQ(comparable_records(recorded), comparable_records(plain));

  // A named cache file is used in rw mode without --cache-mode.
  const fs::path file = root_ / "named.sqlite";
  baseline("named", "--cache " + file.string());
  EXPECT_TRUE(fs::exists(file));
  EXPECT_EQ(read_json(root_ / "named" / "manifest.json")["cache"]["mode"], "rw");
}

TEST_F(RunCommand, ResumeAfterAnEmulatedKillGivesTheUninterruptedRun) {
  const auto expected = comparable_records(baseline());
  const fs::path dir = root_ / "killed";
  const std::string args = "run " + kSelection + " --jobs 2 --out " + dir.string();
  const ProgramRun killed = lipbench(args + " --stop-after 7");
  EXPECT_EQ(killed.exit_code, 137) << killed.err;
  const std::string partial = read_text(dir / "trials.jsonl");
  ASSERT_FALSE(partial.empty());
  EXPECT_NE(partial.back(), '\n') << "the emulated kill leaves a torn last line";
  EXPECT_EQ(std::count(partial.begin(), partial.end(), '\n'), 7);

  const ProgramRun again = lipbench(args);
  EXPECT_EQ(again.exit_code, 2) << "a second run into the directory needs --resume";
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;

  const ProgramRun resumed = lipbench(args + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("incomplete last line"), std::string::npos) << resumed.err;
  EXPECT_NE(resumed.out.find("from before"), std::string::npos);
  EXPECT_EQ(comparable_records(dir), expected);
  EXPECT_EQ(read_json(dir / "manifest.json")["status"], "complete");
  EXPECT_EQ(read_json(dir / "manifest.json")["sessions"].size(), 2u);

  // The tables, report.html and trial pages of the resumed run (made of the summaries of the
  // records kept and of those run now) are those rendered again from its trials.jsonl.
  expect_files_rendered_again(dir, root_ / "killed-again");

  // Resuming a complete run runs nothing and changes no record.
  const ProgramRun nothing = lipbench(args + " --resume");
  ASSERT_EQ(nothing.exit_code, 0) << nothing.err;
  EXPECT_EQ(comparable_records(dir), expected);
  expect_files_rendered_again(dir, root_ / "nothing-again");
}

TEST_F(RunCommand, ResumeAfterARealSigkillGivesTheUninterruptedRun) {
  const auto expected = comparable_records(baseline());
  const fs::path dir = root_ / "sigkilled";
  const std::vector<std::string> args = {
      kLipbench, "run",           "--experiment", "exp1",   "--env", "A",     "--groups",
      "G1",      "--constraints", "C1",           "--jobs", "1",     "--out", dir.string()};
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execv(argv[0], argv.data());
    std::_Exit(127);
  }
  // Bounded polling: kill as soon as a few records are on disk (or when the run ends first).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string text = read_text(dir / "trials.jsonl");
    if (std::count(text.begin(), text.end(), '\n') >= 3) break;
    if (waitpid(child, &status, WNOHANG) == child) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (!exited) {
    kill(child, SIGKILL);
    waitpid(child, &status, 0);
  }
  const std::string args_text = "run " + kSelection + " --jobs 1 --out " + dir.string();
  const ProgramRun resumed = lipbench(args_text + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(comparable_records(dir), expected);
}

TEST_F(RunCommand, ResumeRefusesOtherSettings) {
  const fs::path dir = baseline();
  const ProgramRun r =
      lipbench("run " + kSelection + " --mode async --resume --out " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("run.mode"), std::string::npos) << r.err;
}

TEST_F(RunCommand, ShardsMergedEqualTheUnshardedRun) {
  const fs::path whole = baseline();
  std::string dirs;
  for (int k = 1; k <= 3; ++k) {
    const fs::path dir = root_ / ("shard" + std::to_string(k));
    const ProgramRun r = lipbench("run " + kSelection + " --jobs 2 --shard " + std::to_string(k) +
                                  "/3 --out " + dir.string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    dirs.append(" ").append(dir.string());
  }
  const ProgramRun missing =
      lipbench("merge " + (root_ / "shard1").string() + " " + (root_ / "shard2").string() +
               " --out " + (root_ / "incomplete").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("shards missing: 3/3"), std::string::npos) << missing.err;

  const fs::path merged = root_ / "merged";
  const ProgramRun r = lipbench("merge" + dirs + " --out " + merged.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(comparable_records(merged), comparable_records(whole));
  const json manifest = read_json(merged / "manifest.json");
  EXPECT_EQ(manifest["status"], "complete");
  EXPECT_TRUE(manifest["shard"].is_null());
  EXPECT_EQ(manifest["run"], read_json(whole / "manifest.json")["run"]);
  // The same tables, but for the measured planner compute time inside process time.
  const json a = read_json(whole / "tables.json"), b = read_json(merged / "tables.json");
  ASSERT_EQ(a["tables"].size(), b["tables"].size());
  for (std::size_t t = 0; t < a["tables"].size(); ++t) {
    const json& ca = a["tables"][t]["cells"];
    const json& cb = b["tables"][t]["cells"];
    ASSERT_EQ(ca.size(), cb.size());
    for (std::size_t c = 0; c < ca.size(); ++c) {
      for (const char* field : {"row", "method", "env", "trials", "successes", "success_rate",
                                "success_rate_ci", "spl", "spl_ci", "llm_time_s", "failures"}) {
        EXPECT_EQ(ca[c][field], cb[c][field]) << field;
      }
    }
  }

  // A shard made with other settings is refused.
  const fs::path other = root_ / "other";
  ASSERT_EQ(lipbench("run " + kSelection + " --step-limit 9 --shard 3/3 --out " + other.string())
                .exit_code,
            0);
  const ProgramRun refused =
      lipbench("merge " + (root_ / "shard1").string() + " " + (root_ / "shard2").string() + " " +
               other.string() + " --out " + (root_ / "refused").string());
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("run.step_limit"), std::string::npos) << refused.err;
}

TEST_F(RunCommand, ReplayFromACompleteCacheMakesNoBackendCall) {
  const fs::path recorded = baseline("recorded", "--cache-mode rw");
  const fs::path replay = root_ / "replay";
  const ProgramRun r = lipbench("run " + kSelection + " --jobs 2 --cache " +
                                (recorded / "llm-cache.sqlite").string() +
                                " --cache-mode replay --out " + replay.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json session = read_json(replay / "manifest.json")["sessions"].back();
  EXPECT_EQ(session["llm"]["backend_calls"], 0);
  EXPECT_EQ(session["llm"]["cache_misses"], 0);
  EXPECT_EQ(comparable_records(replay), comparable_records(recorded));
  std::map<std::string, json> original;
  for (const auto& line : lines_of(read_text(recorded / "trials.jsonl"))) {
    json j = json::parse(line);
    original[key_of(j)] = j;
  }
  for (const auto& line : lines_of(read_text(replay / "trials.jsonl"))) {
    const json j = json::parse(line);
    if (j["llm_calls"] == 0) continue;
    EXPECT_EQ(j["llm_time_source"], "replayed");
    EXPECT_EQ(j["llm_time_s"], original[key_of(j)]["llm_time_s"]);  // the recorded latencies
  }
  // The process-time column: the recorded LLM time plus this machine's planner compute time,
  // which is measured (larger under a sanitizer or a loaded machine), so only the LLM part is
  // compared exactly.
  const json a = read_json(recorded / "tables.json"), b = read_json(replay / "tables.json");
  for (std::size_t t = 0; t < a["tables"].size(); ++t) {
    for (std::size_t c = 0; c < a["tables"][t]["cells"].size(); ++c) {
      const json& ca = a["tables"][t]["cells"][c];
      const json& cb = b["tables"][t]["cells"][c];
      if (ca["time_s"].is_null()) {
        EXPECT_TRUE(cb["time_s"].is_null());
        continue;
      }
      EXPECT_EQ(ca["llm_time_s"], cb["llm_time_s"]);
      EXPECT_GE(cb["time_s"].get<double>(), cb["llm_time_s"].get<double>());
    }
  }

  // Replay of another model (other latency preset, so other cache keys): every request misses,
  // and the run says so and fails.
  const ProgramRun misses = lipbench(
      "run " + kSelection + " --planners lip-llm --llm reference:latency=instant --cache " +
      (recorded / "llm-cache.sqlite").string() + " --cache-mode replay --out " +
      (root_ / "misses").string());
  // Every trial errors (cache_miss): the run stops after five in a row and says why.
  EXPECT_EQ(misses.exit_code, 2);
  EXPECT_NE(misses.err.find("not in the cache"), std::string::npos) << misses.err;
  EXPECT_NE(misses.err.find("5 trials in a row errored"), std::string::npos) << misses.err;
  EXPECT_EQ(read_json(root_ / "misses" / "manifest.json")["status"], "failed");
}

/// Runs one statement on an SQLite file; the first column of its first row as text ("" when none).
std::string sql(const fs::path& file, const std::string& statement) {
  sqlite3* db = nullptr;
  std::string first;
  EXPECT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  const int rc = sqlite3_exec(
      db, statement.c_str(),
      [](void* out, int columns, char** values, char**) {
        auto& text = *static_cast<std::string*>(out);
        if (text.empty() && columns > 0 && values[0]) text = values[0];
        return 0;
      },
      &first, &error);
  EXPECT_EQ(rc, SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
  return first;
}

TEST_F(RunCommand, DamagedCacheEntriesAreCountedInTheManifestAndReplacedInReadWriteMode) {
  const std::string selection = kSelection + " --planners roco --jobs 2";
  const fs::path recorded = root_ / "recorded";
  ASSERT_EQ(lipbench("run " + selection + " --cache-mode rw --out " + recorded.string()).exit_code,
            0);
  const fs::path cache = recorded / "llm-cache.sqlite";
  // Every recorded latency made negative, as a tampered file shows it (Time -560 s replayed).
  sql(cache, "UPDATE responses SET latency_s = -560");
  const int entries = std::stoi(sql(cache, "SELECT COUNT(*) FROM responses"));
  ASSERT_GT(entries, 0);

  // Replay: a damaged entry is no answer; its trial errors, and the run says how many.
  const ProgramRun replay = lipbench("run " + selection + " --cache " + cache.string() +
                                     " --cache-mode replay --out " + (root_ / "replay").string());
  EXPECT_NE(replay.exit_code, 0);
  EXPECT_NE(replay.err.find("damaged cache entries in " + cache.string() +
                            " could not be replaced (replay mode)"),
            std::string::npos)
      << replay.err;
  const json replay_llm = read_json(root_ / "replay" / "manifest.json")["sessions"].back()["llm"];
  EXPECT_GT(replay_llm["cache_damaged"].get<int>(), 0);
  EXPECT_EQ(replay_llm["cache_damaged_replaced"], 0);
  EXPECT_EQ(replay_llm["backend_calls"], 0);

  // Read-write: each damaged entry is asked again and replaced, counted, and the run is the
  // run that recorded them.
  const fs::path rw = root_ / "rw";
  const ProgramRun again =
      lipbench("run " + selection + " --cache " + cache.string() + " --out " + rw.string());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find(std::to_string(entries) +
                           " damaged cache entries were asked again and "
                           "replaced in " +
                           cache.string()),
            std::string::npos)
      << again.out;
  const json rw_llm = read_json(rw / "manifest.json")["sessions"].back()["llm"];
  EXPECT_EQ(rw_llm["cache_damaged"], entries);
  EXPECT_EQ(rw_llm["cache_damaged_replaced"], entries);
  EXPECT_EQ(rw_llm["backend_calls"], entries);
  EXPECT_EQ(sql(cache, "SELECT COUNT(*) FROM responses WHERE latency_s < 0"), "0");
  EXPECT_EQ(comparable_records(rw), comparable_records(recorded));
}

TEST_F(RunCommand, ReportRendersTheSameTablesAgain) {
  const fs::path dir = baseline();
  const fs::path again = root_ / "again";
  const ProgramRun r = lipbench("report " + dir.string() + " --out " + again.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(again / "tables.md"), read_text(dir / "tables.md"));
  EXPECT_EQ(r.out, read_text(dir / "tables.md"));
  EXPECT_EQ(read_text(again / "tables.csv"), read_text(dir / "tables.csv"));
  expect_files_rendered_again(dir, root_ / "again-files");
  const ProgramRun paper = lipbench("report " + dir.string() + " --paper --format csv --out " +
                                    (root_ / "paper").string());
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  EXPECT_NE(paper.out.find("paper_success_rate"), std::string::npos);
}

TEST_F(RunCommand, ACorruptLineIsAnErrorNamingFileAndLine) {
  const fs::path dir = baseline();
  std::vector<std::string> lines = lines_of(read_text(dir / "trials.jsonl"));
  lines[1] = lines[1].substr(0, lines[1].size() / 2);
  std::ofstream out(dir / "trials.jsonl", std::ios::binary | std::ios::trunc);
  for (const auto& line : lines) out << line << "\n";
  out.close();
  const ProgramRun r = lipbench("report " + dir.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir / "trials.jsonl").string() + ":2:"), std::string::npos) << r.err;
  const ProgramRun resume = lipbench("run " + kSelection + " --resume --out " + dir.string());
  EXPECT_EQ(resume.exit_code, 2);
  EXPECT_NE(resume.err.find(":2:"), std::string::npos) << resume.err;
}

TEST_F(RunCommand, ResumeValidatesEveryRecordBeforeRunning) {
  const fs::path dir = baseline();
  std::vector<std::string> lines = lines_of(read_text(dir / "trials.jsonl"));
  json r = json::parse(lines[3]);
  r.erase("steps");
  lines[3] = r.dump();
  {
    std::ofstream out(dir / "trials.jsonl", std::ios::binary | std::ios::trunc);
    for (const auto& line : lines) out << line << "\n";
  }
  const std::string before = read_text(dir / "trials.jsonl");
  const ProgramRun resume = lipbench("run " + kSelection + " --resume --out " + dir.string());
  EXPECT_EQ(resume.exit_code, 2);
  EXPECT_NE(resume.err.find("trials.jsonl:4:"), std::string::npos) << resume.err;
  EXPECT_NE(resume.err.find("steps"), std::string::npos) << resume.err;
  EXPECT_EQ(read_text(dir / "trials.jsonl"), before) << "nothing ran";
}

TEST_F(RunCommand, ASecondWriterOnOneDirectoryIsRefused) {
  const fs::path dir = root_ / "locked";
  fs::create_directories(dir);
  // Hold the lock from a child process the way a run does (flock on DIR/.lipbench.lock).
  const std::string hold = "exec 9>'" + (dir / ".lipbench.lock").string() +
                           "'; flock -x 9; echo $$ >&9; echo ready; read line";
  FILE* holder = popen(("bash -c \"" + hold + "\"").c_str(), "w");
  ASSERT_NE(holder, nullptr);
  // Bounded wait for the holder to have the lock.
  for (int i = 0; i < 5000 && read_text(dir / ".lipbench.lock").empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const ProgramRun second = lipbench("run " + kSelection + " --out " + dir.string());
  EXPECT_EQ(second.exit_code, 2);
  EXPECT_NE(second.err.find("in use by another lipbench process (PID "), std::string::npos)
      << second.err;
  EXPECT_EQ(lines_of(second.err).size(), 1u) << second.err;
  EXPECT_FALSE(fs::exists(dir / "trials.jsonl"));
  std::fputs("done\n", holder);
  pclose(holder);
  const ProgramRun after = lipbench("run " + kSelection + " --planners roco --out " + dir.string());
  EXPECT_EQ(after.exit_code, 0) << after.err;
}

TEST_F(RunCommand, PlannerVariantsFillTheirOwnRows) {
  const fs::path dir = root_ / "variants";
  const ProgramRun r = lipbench("run " + kSelection +
                                " --planners lip-llm,lip-llm@greedy --planner-param "
                                "lip-llm@greedy:solver=greedy --out " +
                                dir.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, int> per_planner;
  for (const auto& [key, record] : comparable_records(dir)) {
    ++per_planner[record["planner"].get<std::string>()];
    EXPECT_EQ(record["llm"], "reference");
  }
  EXPECT_EQ(per_planner["lip-llm"], 15);
  EXPECT_EQ(per_planner["lip-llm@greedy"], 15);
  const json manifest = read_json(dir / "manifest.json");
  EXPECT_EQ(manifest["run"]["planner_params"]["lip-llm@greedy"]["solver"], "greedy");
  // A variant is shown by its planner's display name with the variant's suffix.
  EXPECT_NE(read_text(dir / "tables.md").find("| LiP-LLM@greedy |"), std::string::npos);
  for (const auto& [key, record] : comparable_records(dir)) {
    EXPECT_EQ(record["planner_name"],
              record["planner"] == "lip-llm" ? "LiP-LLM" : "LiP-LLM@greedy");
  }
  const ProgramRun bad = lipbench("run " + kSelection +
                                  " --planners lip-llm@greedy --planner-param "
                                  "lip-llm@greedy:no_such_parameter=1 --out " +
                                  (root_ / "bad").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("lip-llm@greedy"), std::string::npos) << bad.err;
}

/// `lipbench serve` on a loopback port as a child process, stopped with SIGKILL.
class ServedModel {
 public:
  /// `chat_only`: OpenAI's 404 on /v1/completions, as for a chat model.
  ServedModel(const fs::path& dir, int port, const std::string& model_name = "served-reference",
              bool chat_only = false) {
    const std::string out =
        (dir / ("serve-" + model_name + "-" + std::to_string(port) + ".txt")).string();
    pid_ = fork();
    if (pid_ == 0) {
      std::freopen(out.c_str(), "w", stdout);
      std::freopen("/dev/null", "w", stderr);
      const std::string port_text = std::to_string(port);
      execl(kLipbench.c_str(), kLipbench.c_str(), "serve", "--host", "127.0.0.1", "--port",
            port_text.c_str(), "--cache-mode", "off", "--served-model-name", model_name.c_str(),
            chat_only ? "--chat-only" : static_cast<char*>(nullptr), static_cast<char*>(nullptr));
      std::_Exit(127);
    }
    // Bounded wait for the line that names the URL.
    for (int i = 0; i < 10000 && url_.empty(); ++i) {
      const std::string text = read_text(out);
      const auto at = text.find(" at http://");
      const auto end = text.find_first_of("; ", at == std::string::npos ? 0 : at + 4);
      if (at != std::string::npos && end != std::string::npos)
        url_ = text.substr(at + 4, end - at - 4);
      if (url_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  ~ServedModel() { kill(); }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  const std::string& url() const { return url_; }
  int port() const {
    const auto colon = url_.rfind(':');
    return std::stoi(url_.substr(colon + 1));
  }

 private:
  pid_t pid_ = -1;
  std::string url_;
};

TEST_F(RunCommand, ThePapersPairingRunsWithLlmForOnACompletionAndAChatOnlyServer) {
  // LiP-LLM on a vLLM-like server (completions, scoring by echo), RoCo and SMART-LLM on a
  // chat-only one, as the paper ran them on text-davinci-003 and gpt-4-0613.
  ServedModel completions(root_, 0, "text-davinci-003");
  ServedModel chat(root_, 0, "gpt-4-0613", /*chat_only=*/true);
  ASSERT_FALSE(completions.url().empty() || chat.url().empty()) << "lipbench serve did not start";
  const fs::path dir = root_ / "pairing";
  const std::string chat_spec = "openai:base_url=" + chat.url() + ",model=gpt-4-0613,retries=0";
  const std::string completion_spec =
      "openai:base_url=" + completions.url() + ",model=text-davinci-003,retries=0";
  const ProgramRun run = lipbench(
      "run " + kSelection + " --planners lip-llm,roco,smart-llm --jobs 1 --llm " + chat_spec +
      " --llm-for lip-llm=" + completion_spec + " --shard 1/5 --out " + dir.string());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json manifest = read_json(dir / "manifest.json");
  EXPECT_EQ(manifest["status"], "complete");
  ASSERT_TRUE(manifest["run"]["llm_for"].contains("lip-llm")) << manifest["run"].dump(1);
  EXPECT_FALSE(manifest["run"]["llm_for"].contains("roco"));
  std::map<std::string, int> records, successes;
  for (const auto& line : lines_of(read_text(dir / "trials.jsonl"))) {
    const json r = json::parse(line);
    const std::string planner = r["planner"];
    const std::string spec = r["llm"].dump();
    EXPECT_NE(spec.find(planner == "lip-llm" ? "text-davinci-003" : "gpt-4-0613"),
              std::string::npos)
        << planner << ": " << spec;
    EXPECT_NE(r["failure_kind"], "errored") << line;
    ++records[planner];
    if (r["success"].get<bool>()) ++successes[planner];
  }
  for (const std::string planner : {"lip-llm", "roco", "smart-llm"}) {
    EXPECT_GT(records[planner], 0) << planner;
    EXPECT_GT(successes[planner], 0) << planner << " succeeded in none of its trials";
  }
}

TEST_F(RunCommand, AServerThatDiesMidRunFailsTheRunAndResumeFinishesIt) {
  ServedModel server(root_, 0);
  ASSERT_FALSE(server.url().empty()) << "lipbench serve did not start";
  const int port = server.port();
  const std::string args = "run " + kSelection +
                           " --planners roco --jobs 1 --llm openai:base_url=" + server.url() +
                           ",model=served-reference,retries=0,connect_timeout=2,read_timeout=10";
  const fs::path whole = root_ / "whole";
  const ProgramRun uninterrupted = lipbench(args + " --out " + whole.string());
  ASSERT_EQ(uninterrupted.exit_code, 0) << uninterrupted.err;

  // The run: the server is killed once a few records are on disk.
  const fs::path dir = root_ / "dies";
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl("/bin/sh", "sh", "-c", (kLipbench + " " + args + " --out " + dir.string()).c_str(),
          static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string text = read_text(dir / "trials.jsonl");
    if (std::count(text.begin(), text.end(), '\n') >= 3) break;
    if (waitpid(child, &status, WNOHANG) == child) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_FALSE(exited) << "the run ended before the server could be killed";
  server.kill();
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const json manifest = read_json(dir / "manifest.json");
  EXPECT_EQ(manifest["status"], "failed");
  EXPECT_GE(manifest["sessions"].back()["trials_errored"].get<int>(), 5);
  const std::string tables = read_text(dir / "tables.md");
  EXPECT_NE(tables.find("errored trials left out"), std::string::npos) << tables;
  std::size_t errored = 0;
  for (const auto& line : lines_of(read_text(dir / "trials.jsonl"))) {
    const json r = json::parse(line);
    if (r["failure_kind"] == "errored") {
      ++errored;
      EXPECT_TRUE(r["llm_error"]["kind"] == "connection" || r["llm_error"]["kind"] == "timeout")
          << line;
    }
  }
  EXPECT_GE(errored, 5u);
  const json partial = read_json(dir / "tables.json");
  long long tabulated = 0;
  for (const auto& cell : partial["tables"][0]["cells"])
    tabulated += cell["trials"].get<long long>();
  EXPECT_EQ(static_cast<std::size_t>(tabulated) + errored,
            lines_of(read_text(dir / "trials.jsonl")).size())
      << "errored trials are not in the tables";

  // The server back on the same port: --resume gives the uninterrupted run's tables.
  ServedModel again(root_, port);
  ASSERT_EQ(again.url(), server.url());
  const ProgramRun resumed = lipbench(args + " --resume --out " + dir.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(read_json(dir / "manifest.json")["status"], "complete");
  auto without_live_time = [](std::map<std::string, json> records) {
    for (auto& [key, r] : records) r.erase("llm_time_s");  // measured on the wire
    return records;
  };
  EXPECT_EQ(without_live_time(comparable_records(dir)),
            without_live_time(comparable_records(whole)));
  const json a = read_json(whole / "tables.json"), b = read_json(dir / "tables.json");
  ASSERT_EQ(a["tables"].size(), b["tables"].size());
  for (std::size_t t = 0; t < a["tables"].size(); ++t) {
    const json& ca = a["tables"][t]["cells"];
    const json& cb = b["tables"][t]["cells"];
    ASSERT_EQ(ca.size(), cb.size());
    for (std::size_t c = 0; c < ca.size(); ++c) {
      for (const char* field :
           {"row", "method", "env", "trials", "successes", "success_rate", "spl", "failures"}) {
        EXPECT_EQ(ca[c][field], cb[c][field]) << field;
      }
    }
  }
}

}  // namespace
