#include "app/experiment_runner.h"
#include "app/plugin_options.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <thread>

#include "harness/planner.h"
#include "scenarios/scenario.h"
#include "scenarios/trial_setup.h"
#include "harness/trial_runner.h"
#include "llm_cache/response_cache.h"
#include "metrics/metrics.h"
#include "metrics/tables.h"

namespace lipbench::app {

namespace {

using Clock = std::chrono::steady_clock;

/// Which part of the trials this process runs.
struct Shard {
  int index = 1;
  int count = 1;
};

std::optional<Shard> parse_shard(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const auto slash = text.find('/');
  auto number = [&](const std::string& s) -> int {
    if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) {
      return -1;
    }
    return std::stoi(s);
  };
  const int k = slash == std::string::npos ? -1 : number(text.substr(0, slash));
  const int n = slash == std::string::npos ? -1 : number(text.substr(slash + 1));
  if (k < 1 || n < 1 || k > n) {
    throw std::invalid_argument("--shard " + text + " is not k/N with 1 <= k <= N");
  }
  return Shard{k, n};
}

/// Gives each repeat its own sample index (and seed), so that repeats differ exactly where the
/// backend is stochastic and each is cached on its own.
class RepeatSampleModel final : public llm::LanguageModel {
 public:
  RepeatSampleModel(llm::LanguageModel& inner, int repeat) : inner_(inner), repeat_(repeat) {}
  llm::LlmResult<llm::GenerateResponse> generate(const llm::GenerateRequest& request) override {
    if (repeat_ == 0) return inner_.generate(request);
    llm::GenerateRequest r = request;
    r.sample_index += repeat_ * kRepeatSampleStride;
    if (r.seed) *r.seed += repeat_;
    return inner_.generate(r);
  }
  llm::LlmResult<llm::ScoreResponse> score(const llm::ScoreRequest& request) override {
    return inner_.score(request);
  }
  llm::Capabilities capabilities() const override { return inner_.capabilities(); }
  llm::ModelIdentity identity() const override { return inner_.identity(); }

 private:
  llm::LanguageModel& inner_;
  int repeat_;
};

/// One trial with one planner, one repeat.
struct WorkUnit {
  std::size_t trial;  ///< index into the selected trials
  OutcomeKey key;
};

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

/// Keeps the trials whose value of one dimension is listed; every listed value must exist.
void filter(std::vector<const Trial*>& trials, const std::vector<std::string>& wanted,
            const char* option, std::string Trial::*field) {
  if (wanted.empty()) return;
  std::set<std::string> known;
  for (const Trial* t : trials) {
    if (!(t->*field).empty()) known.insert(t->*field);
  }
  for (const auto& w : wanted) {
    if (!known.count(w)) {
      throw std::invalid_argument(
          std::string(option) + " " + w + " matches no trial of the selected experiments (known: " +
          (known.empty() ? std::string("none") : join({known.begin(), known.end()})) + ")");
    }
  }
  const std::set<std::string> keep(wanted.begin(), wanted.end());
  std::erase_if(trials, [&](const Trial* t) { return !keep.count(t->*field); });
}

std::vector<const Trial*> select_trials(const ScenarioCatalog& catalog, const RunOptions& o,
                                        std::vector<std::string>& experiments) {
  std::vector<std::string> known;
  for (const auto& e : catalog.experiments()) known.push_back(e.id);
  if (o.experiment == "all") {
    experiments = known;
  } else if (std::find(known.begin(), known.end(), o.experiment) != known.end()) {
    experiments = {o.experiment};
  } else {
    throw std::invalid_argument("--experiment " + o.experiment +
                                " is unknown (known: " + join(known) + ", all)");
  }
  std::vector<const Trial*> trials;
  for (const auto& e : experiments) {
    auto of = catalog.trials_of(e);
    trials.insert(trials.end(), of.begin(), of.end());
  }
  filter(trials, o.envs, "--env", &Trial::env_name);
  filter(trials, o.groups, "--groups", &Trial::group);
  filter(trials, o.constraints, "--constraints", &Trial::constraint);
  filter(trials, o.levels, "--levels", &Trial::level);
  if (trials.empty()) throw std::invalid_argument("no trial matches the selection");
  return trials;
}

/// --planners, or by default lip-llm, roco, smart-llm (where registered) and every planner the
/// plugins added.
std::vector<std::string> resolve_planners(const PlannerRegistry& registry, const RunOptions& o,
                                          const std::vector<LoadedPlugin>& plugins) {
  std::vector<std::string> planners;
  if (o.planners.empty()) {
    for (const char* name : {"lip-llm", "roco", "smart-llm"}) {
      if (registry.contains(name)) planners.push_back(name);
    }
    if (planners.empty())
      throw std::invalid_argument("none of lip-llm, roco, smart-llm is registered");
    for (const auto& plugin : plugins) {
      planners.insert(planners.end(), plugin.planners.begin(), plugin.planners.end());
    }
    return planners;
  }
  std::set<std::string> seen;
  for (const auto& p : o.planners) {
    if (!registry.contains(p)) {
      std::vector<std::string> names;
      for (const auto& info : registry.list()) names.push_back(info.name);
      throw std::invalid_argument("--planners: unknown planner '" + p + "' (known: " + join(names) +
                                  ")");
    }
    if (seen.insert(p).second) planners.push_back(p);
  }
  return planners;
}

nlohmann::json identity_json(const llm::ModelIdentity& id) {
  return {{"kind", id.kind},
          {"base_url", id.base_url},
          {"model", id.model},
          {"settings", id.settings},
          {"version", id.version}};
}

std::vector<std::string> distinct(const std::vector<const Trial*>& trials,
                                  std::string Trial::*field) {
  std::set<std::string> values;
  for (const Trial* t : trials) {
    if (!(t->*field).empty()) values.insert(t->*field);
  }
  return {values.begin(), values.end()};
}

std::string duration_text(double seconds) {
  const auto s = static_cast<long>(std::max(0.0, seconds) + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

/// The progress line on stderr, redrawn at most ten times a second; silent when stderr is not a
/// terminal. Not thread-safe: the caller holds the writer's lock.
class Progress {
 public:
  Progress(std::size_t total, std::size_t resumed)
      : enabled_(isatty(STDERR_FILENO) == 1), total_(total), done_(resumed), resumed_(resumed) {}

  void trial_done(const TrialRecord& record) {
    ++done_;
    calls_ += record.usage.calls;
    hits_ += record.usage.cache_hits;
    const auto now = Clock::now();
    if (now - last_ < std::chrono::milliseconds(100) && done_ < total_) return;
    last_ = now;
    draw(now);
  }

  void finish() {
    if (enabled_ && drawn_) std::cerr << "\n";
  }

 private:
  void draw(Clock::time_point now) {
    if (!enabled_) return;
    drawn_ = true;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0 ? static_cast<double>(done_ - resumed_) / elapsed : 0;
    const std::string eta =
        rate > 0 ? duration_text(static_cast<double>(total_ - done_) / rate) : "?";
    std::cerr << fmt::format("\r\033[K{}/{} trials  {:.1f}/s  ETA {}  LLM calls {}  cache hits {}",
                             done_, total_, rate, eta, calls_, hits_)
              << std::flush;
  }

  bool enabled_;
  std::size_t total_, done_, resumed_;
  long long calls_ = 0, hits_ = 0;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_{};
  bool drawn_ = false;
};

/// The records already in DIR/trials.jsonl of a run being resumed, with a torn last line cut off.
std::set<OutcomeKey> resume_keys(const std::filesystem::path& dir,
                                 const std::set<OutcomeKey>& wanted) {
  const auto path = trials_path(dir);
  auto file = read_trials_file(path);
  if (!file) throw std::runtime_error(file.error().message);
  if (file->torn_last_line) {
    std::cerr << "lipbench: warning: " << path.string()
              << ": dropping the incomplete last line (the run was killed while writing it)\n";
    std::error_code ec;
    std::filesystem::resize_file(path, file->complete_bytes, ec);
    if (ec) throw std::runtime_error(path.string() + ": cannot be truncated: " + ec.message());
  }
  std::set<OutcomeKey> done;
  for (const auto& record : file->records) {
    OutcomeKey key = *outcome_key(record);
    if (!wanted.count(key)) {
      throw std::runtime_error(path.string() + ": trial " + to_string(key) +
                               " is not part of this run (another shard's or selection's file?)");
    }
    done.insert(std::move(key));
  }
  return done;
}

void remove_file(const std::filesystem::path& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  if (ec) throw std::runtime_error(path.string() + ": cannot be removed: " + ec.message());
}

/// Removes the files of a previous run from DIR. Its default response cache goes too when that
/// run used the reference model: an offline deterministic model's cache holds nothing that cannot
/// be recomputed in seconds, and a stale one would hide a change to the model that did not raise
/// its version (the version is part of the cache key). A cache of any other backend is kept.
void remove_previous_run(const std::filesystem::path& dir, bool default_cache) {
  if (default_cache && std::filesystem::exists(manifest_path(dir))) {
    nlohmann::json previous;
    try {
      previous = read_manifest(dir);
    } catch (const std::runtime_error&) {
      previous = nlohmann::json::object();
    }
    const nlohmann::json run = previous.value("run", nlohmann::json::object());
    const nlohmann::json llm = run.value("llm", nlohmann::json::object());
    if (llm.value("identity", nlohmann::json::object()).value("kind", std::string()) ==
        "reference") {
      const std::string cache = llm::default_cache_path(dir).string();
      for (const char* suffix : {"", "-wal", "-shm"}) remove_file(cache + suffix);
    }
  }
  for (const char* name : {"trials.jsonl", "manifest.json", "tables.md", "tables.csv", "tables.tex",
                           "tables.json", "report.html"}) {
    remove_file(dir / name);
  }
}

}  // namespace

RunOutcome run_experiments(const RunOptions& o, const std::atomic<bool>& stop) {
  if (o.repeats < 1) throw std::invalid_argument("--repeats must be at least 1");
  if (o.jobs < 0) throw std::invalid_argument("--jobs must be non-negative");
  if (o.mode != "sync" && o.mode != "async") {
    throw std::invalid_argument("--mode " + o.mode + " is not sync or async");
  }
  if (o.resume && o.fresh) throw std::invalid_argument("--resume cannot start a fresh run");
  const std::optional<Shard> shard = parse_shard(o.shard);

  auto loaded = ScenarioCatalog::load(o.scenarios.empty() ? default_scenarios_dir() : o.scenarios);
  if (!loaded) throw std::runtime_error(loaded.error().message);
  const ScenarioCatalog catalog = std::move(*loaded);
  std::vector<LoadedPlugin> plugins;
  const PlannerRegistry registry = make_planner_registry(o.plugins, &plugins);
  const std::vector<std::string> planners = resolve_planners(registry, o, plugins);
  std::vector<std::string> experiments;
  const std::vector<const Trial*> trials = select_trials(catalog, o, experiments);

  // Every (trial, planner, repeat) in catalog order; shard k of N takes every N-th from the k-th.
  std::vector<WorkUnit> units;
  std::size_t index = 0, all_units = 0;
  for (std::size_t t = 0; t < trials.size(); ++t) {
    for (const auto& p : planners) {
      for (int r = 0; r < o.repeats; ++r, ++index) {
        ++all_units;
        if (shard && static_cast<int>(index % shard->count) != shard->index - 1) continue;
        units.push_back({t, {trials[t]->id, p, r}});
      }
    }
  }

  if (o.list) {
    for (const auto& u : units) {
      std::cout << u.key.trial << " " << u.key.planner;
      if (o.repeats > 1) std::cout << " " << u.key.repeat;
      std::cout << "\n";
    }
    std::cerr << units.size() << " trials (" << trials.size() << " scenario trials x "
              << planners.size() << " planners x " << o.repeats << " repeats"
              << (shard ? fmt::format(", shard {}/{}", shard->index, shard->count) : "") << ")\n";
    return {units.size(), 0, 0, false};
  }
  if (o.out.empty()) throw std::invalid_argument("--out DIR is required");

  std::vector<std::string> missing;
  for (const Trial* t : trials) {
    if (!t->min_steps) missing.push_back(t->id);
  }
  if (!missing.empty()) {
    throw std::runtime_error(fmt::format(
        "{} selected trials have no minimal step count in {} (first: {}); run `lipbench "
        "scenarios validate --update-min-steps`",
        missing.size(), catalog.min_steps_file(), missing.front()));
  }
  std::vector<TrialSetup> setups;
  setups.reserve(trials.size());
  for (const Trial* t : trials) setups.push_back(make_trial_setup(*t));
  for (const auto& p : planners) registry.create(p);  // parameter errors before any trial runs

  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  if (o.fresh) remove_previous_run(dir, o.llm.cache_file.empty());
  const auto llm_registry = make_llm_registry();
  const std::unique_ptr<llm::LanguageModel> model =
      open_language_model(o.llm, llm_registry, llm::default_cache_path(dir));
  auto* cached = dynamic_cast<llm::CachedLanguageModel*>(model.get());

  std::string fingerprints;
  for (const Trial* t : trials) fingerprints += t->id + "=" + t->fingerprint + "\n";
  const llm::ModelIdentity identity = model->identity();
  nlohmann::json run = {
      {"experiments", experiments},
      {"envs", distinct(trials, &Trial::env_name)},
      {"groups", distinct(trials, &Trial::group)},
      {"constraints", distinct(trials, &Trial::constraint)},
      {"levels", distinct(trials, &Trial::level)},
      {"planners", planners},
      {"mode", o.mode},
      {"step_limit", o.step_limit},
      {"repeats", o.repeats},
      {"keep_trace", o.keep_trace},
      {"llm", {{"spec", llm_spec(o.llm).to_string()}, {"identity", identity_json(identity)}}},
      {"scenarios_fingerprint", llm::request_key(fingerprints)},
      {"trials", all_units},
      {"lipbench_version", build_versions()["lipbench"]},
      {"git_revision", git_revision()},
  };
  const std::string cache_file =
      o.llm.cache_mode == "off"
          ? std::string()
          : (o.llm.cache_file.empty() ? llm::default_cache_path(dir).string() : o.llm.cache_file);
  nlohmann::json manifest = {
      {"format", kManifestFormat},
      {"command_line", process_command_line()},
      {"run", run},
      {"shard", shard ? nlohmann::json{{"index", shard->index}, {"count", shard->count}}
                      : nlohmann::json(nullptr)},
      {"trials_in_shard", units.size()},
      {"seeds",
       {{"llm", identity.settings.count("seed") ? nlohmann::json(identity.settings.at("seed"))
                                                : nlohmann::json(nullptr)},
        {"repeat_sample_stride", kRepeatSampleStride},
        {"bootstrap", lipbench::BootstrapOptions().seed}}},
      {"versions", build_versions()},
      {"plugins",
       [&] {
         nlohmann::json list = nlohmann::json::array();
         for (const auto& p : plugins) {
           list.push_back(
               {{"path", std::filesystem::absolute(p.path).string()}, {"planners", p.planners}});
         }
         return list;
       }()},
      {"scenarios_dir", catalog.directory()},
      {"cache",
       {{"file", cache_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(cache_file)},
        {"mode", o.llm.cache_mode}}},
      {"sessions", nlohmann::json::array()},
  };

  // Resume: the settings must be those of the run being finished; its records are kept.
  std::set<OutcomeKey> done;
  const auto trials_file = trials_path(dir);
  const bool has_trials =
      std::filesystem::exists(trials_file) && std::filesystem::file_size(trials_file) > 0;
  if (o.resume && std::filesystem::exists(manifest_path(dir))) {
    const nlohmann::json previous = read_manifest(dir);
    const auto diff = run_differences(previous, manifest);
    if (!diff.empty()) {
      throw std::runtime_error("cannot resume " + dir.string() +
                               ": its run was made with other settings: " + join(diff, "; "));
    }
    if (previous.value("shard", nlohmann::json()) != manifest["shard"]) {
      throw std::runtime_error("cannot resume " + dir.string() + ": it holds another shard (" +
                               previous.value("shard", nlohmann::json()).dump() + ")");
    }
    manifest["sessions"] = previous.value("sessions", nlohmann::json::array());
    std::set<OutcomeKey> wanted;
    for (const auto& u : units) wanted.insert(u.key);
    done = resume_keys(dir, wanted);
  } else if (has_trials) {
    throw std::runtime_error(dir.string() +
                             (o.resume ? " has trials.jsonl but no manifest.json to resume from"
                                       : " already holds a run (trials.jsonl); pass --resume to "
                                         "finish it, or choose another --out"));
  }
  std::vector<const WorkUnit*> pending;
  for (const auto& u : units) {
    if (!done.count(u.key)) pending.push_back(&u);
  }

  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t jobs =
      std::min<std::size_t>(o.jobs > 0 ? static_cast<std::size_t>(o.jobs) : hardware,
                            std::max<std::size_t>(1, pending.size()));
  nlohmann::json session = {
      {"command_line", manifest["command_line"]}, {"started_at", utc_now()}, {"jobs", jobs},
      {"cache_mode", o.llm.cache_mode},           {"status", "running"},     {"trials_run", 0}};
  manifest["sessions"].push_back(session);
  manifest["status"] = "running";
  manifest["trials_done"] = done.size();
  write_manifest(dir, manifest);

  std::FILE* out = std::fopen(trials_file.c_str(), "ab");
  if (!out) throw std::runtime_error(trials_file.string() + ": cannot be opened for appending");

  TrialOptions trial_options;
  trial_options.mode = o.mode == "sync" ? ExecutionMode::sync : ExecutionMode::async;
  trial_options.step_limit = o.step_limit;
  trial_options.keep_trace = o.keep_trace;

  std::mutex write_mutex;
  std::size_t written = 0;
  bool write_failed = false;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> abort{false};
  std::exception_ptr error;
  Progress progress(units.size(), done.size());
  const auto started = Clock::now();

  auto worker = [&] {
    while (!stop.load() && !abort.load()) {
      const std::size_t i = next.fetch_add(1);
      if (i >= pending.size()) return;
      const WorkUnit& unit = *pending[i];
      try {
        const TrialSetup& setup = setups[unit.trial];
        auto planner = registry.create(unit.key.planner);
        RepeatSampleModel repeat_model(*model, unit.key.repeat);
        const TrialRecord record =
            run_trial(setup, unit.key.planner, *planner, repeat_model, trial_options);
        nlohmann::json line = record.to_json(setup.env);
        if (o.repeats > 1) line["repeat"] = unit.key.repeat;
        const std::string text =
            line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
        std::lock_guard lock(write_mutex);
        if (write_failed) return;
        if (o.stop_after > 0 && written == static_cast<std::size_t>(o.stop_after)) {
          // Testing: die as a killed process would, in the middle of writing a line.
          std::fwrite(text.data(), 1, text.size() / 2, out);
          std::fflush(out);
          std::_Exit(137);
        }
        if (std::fwrite(text.data(), 1, text.size(), out) != text.size() || std::fflush(out) != 0) {
          write_failed = true;
          throw std::runtime_error(trials_file.string() + ": write failed");
        }
        ++written;
        progress.trial_done(record);
      } catch (...) {
        std::lock_guard lock(write_mutex);
        if (!error) error = std::current_exception();
        abort = true;
        return;
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (std::size_t j = 0; j < jobs; ++j) pool.emplace_back(worker);
  }
  progress.finish();
  std::fclose(out);
  const double wall = std::chrono::duration<double>(Clock::now() - started).count();

  RunOutcome outcome{units.size(), done.size(), written, done.size() + written < units.size()};
  const std::string status = error ? "failed" : outcome.interrupted ? "interrupted" : "complete";
  auto& last = manifest["sessions"].back();
  last["finished_at"] = utc_now();
  last["wall_s"] = wall;
  last["trials_run"] = written;
  last["status"] = status;
  if (cached) {
    const llm::CacheCounters c = cached->counters();
    last["llm"] = {{"cache_hits", c.hits},
                   {"cache_misses", c.misses},
                   {"backend_calls", c.backend_calls},
                   {"cache_stored", c.stored}};
  }
  manifest["status"] = status;
  manifest["trials_done"] = done.size() + written;
  write_manifest(dir, manifest);
  if (error) std::rethrow_exception(error);

  const std::vector<TrialOutcome> outcomes = load_outcomes(dir);
  write_tables(dir, outcomes, manifest, o.tables);
  write_report(dir, dir, manifest, o.tables, &catalog);

  // The summary: always printed, on stdout.
  std::map<std::string, std::pair<std::size_t, std::size_t>> by_planner;  // successes, trials
  long long calls = 0, hits = 0;
  std::set<std::string> sources;
  for (const auto& t : outcomes) {
    auto& [ok, n] = by_planner[t.key.planner];
    ok += t.success ? 1 : 0;
    ++n;
    calls += t.llm_calls;
    hits += t.cache_hits;
    if (t.llm_time_source != "none") sources.insert(t.llm_time_source);
  }
  std::cout << fmt::format(
      "lipbench: {} {} of {} trials in {:.1f} s with {} jobs ({} run now, {} "
      "from before)\n",
      outcome.interrupted ? "interrupted after" : "finished", done.size() + written, units.size(),
      wall, jobs, written, done.size());
  for (const auto& p : order_methods([&] {
         std::set<std::string> s;
         for (const auto& [name, v] : by_planner) s.insert(name);
         return s;
       }())) {
    const auto [ok, n] = by_planner[p];
    std::cout << fmt::format("  {:<10} {:>4} / {:<4} succeeded ({:.2f})\n", method_display_name(p),
                             ok, n, static_cast<double>(ok) / static_cast<double>(n));
  }
  std::cout << fmt::format(
      "  LLM calls {}, cache hits {} ({:.0f} %), LLM time {}\n", calls, hits,
      calls ? 100.0 * static_cast<double>(hits) / static_cast<double>(calls) : 0.0,
      sources.empty() ? std::string("none") : join({sources.begin(), sources.end()}));
  if (cached) {
    const llm::CacheCounters c = cached->counters();
    std::cout << fmt::format("  this session: {} backend calls, {} cache hits, cache {}\n",
                             c.backend_calls, c.hits, cache_file);
  }
  std::cout << "  wrote " << (dir / "tables.md").string() << " (and tables.csv, tables.tex, "
            << "tables.json, trials.jsonl, manifest.json)\n";
  if (outcome.interrupted) {
    std::cout << "  resume with the same command and --resume\n";
  }
  if (cached && cached->mode() == llm::CacheMode::replay) {
    outcome.replay_misses = cached->counters().misses;
    if (outcome.replay_misses > 0) {
      std::cerr << "lipbench: error: " << outcome.replay_misses << " requests were not in the "
                << "cache " << cache_file << " (replay mode); their trials failed with failure "
                << "kind llm, so the tables are not a faithful replay\n";
    }
  }
  return outcome;
}

}  // namespace lipbench::app
