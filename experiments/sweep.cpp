#include "experiments/sweep.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <stdexcept>

#include "experiments/build_info.h"
#include "experiments/run_directory.h"
#include "experiments/run_files.h"
#include "metrics/tables.h"
#include "report/curve_chart.h"
#include "report/html_report.h"
#include "util/strings.h"
#include "util/text_file.h"
#include "util/xml.h"

namespace lipbench::experiments {

namespace fs = std::filesystem;

namespace {

/// The version of sweep.json's layout.
constexpr int kSweepFormat = 1;

/// A rate rounded to 12 decimals: the values of a range are A + i STEP, whose binary error would
/// otherwise show in names and specs (0.30000000000000004).
double rounded(double rate) { return std::round(rate * 1e12) / 1e12; }

/// A number of a range's text; throws naming the part.
double range_number(const std::string& text, const std::string& part, const char* what) {
  const std::string item(trim(part));
  char* end = nullptr;
  const double value = std::strtod(item.c_str(), &end);
  if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(value)) {
    throw std::invalid_argument("--values '" + text + "': " + what + " '" + item +
                                "' is not a number (expected A:B:STEP, e.g. 0:0.5:0.1)");
  }
  return value;
}

/// DIR/sweep.json.
fs::path sweep_file(const fs::path& dir) { return dir / "sweep.json"; }

/// The settings of a sweep that a resumed one must share (sweep.json's "run").
nlohmann::json sweep_settings(const SweepPlan& plan, const std::vector<std::uint64_t>& seeds) {
  const RunPlan& run = plan.run;
  nlohmann::json llm_for = nlohmann::json::object();
  for (const auto& [planner, spec] : run.models.per_planner) {
    llm_for[planner] = spec.to_display_string();
  }
  std::vector<std::string> rates;
  for (double r : plan.rates) rates.push_back(rate_text(r));
  return {{"channel", plan.channel},
          {"rates", rates},
          {"seeds", seeds},
          {"llm", run.models.default_model.to_display_string()},
          {"llm_for", llm_for},
          {"experiment", run.selection.experiment},
          {"envs", run.selection.envs},
          {"groups", run.selection.groups},
          {"constraints", run.selection.constraints},
          {"levels", run.selection.levels},
          {"planners", run.planners},
          {"planner_params", run.planner_params},
          {"mode", run.mode == ExecutionMode::sync ? "sync" : "async"},
          {"step_limit", run.step_limit},
          {"keep_trace", run.keep_trace},
          {"scenarios", run.scenarios.string()}};
}

/// "lip-llm 0.95, roco 0.90" of one point's outcomes.
std::string success_line(const std::vector<TrialOutcome>& outcomes) {
  std::map<std::string, std::pair<std::size_t, std::size_t>> by_planner;
  std::set<std::string> planners;
  for (const auto& o : outcomes) {
    if (is_errored(o)) continue;
    auto& [ok, n] = by_planner[o.key.planner];
    ok += o.success ? 1 : 0;
    ++n;
    planners.insert(o.key.planner);
  }
  std::vector<std::string> parts;
  for (const auto& p : order_methods(planners)) {
    const auto [ok, n] = by_planner[p];
    parts.push_back(fmt::format("{} {:.2f}", p, static_cast<double>(ok) / static_cast<double>(n)));
  }
  return join(parts);
}

/// The worse of two run statuses (failed > interrupted > incomplete > complete).
RunStatus worse(RunStatus a, RunStatus b) {
  auto rank = [](RunStatus s) {
    switch (s) {
      case RunStatus::complete:
        return 0;
      case RunStatus::incomplete:
        return 1;
      case RunStatus::interrupted:
        return 2;
      case RunStatus::failed:
        return 3;
    }
    return 3;
  };
  return rank(a) >= rank(b) ? a : b;
}

/// Replaces the intervals of `stats` by percentile-bootstrap intervals that resample trials, not
/// (trial, seed) pairs: the seeds of one trial share its instruction and world, so their
/// outcomes are correlated. Each trial contributes its mean success and mean SPL term over its
/// seeds; `outcomes` is sorted by trial, so a trial's seeds are consecutive. Both intervals draw
/// the same resamples (one bootstrap seed).
void cluster_intervals_by_trial(const std::vector<const TrialOutcome*>& outcomes,
                                CellStats& stats) {
  std::vector<double> success, spl;
  for (std::size_t begin = 0; begin < outcomes.size();) {
    std::size_t end = begin;
    double successes = 0, terms = 0;
    for (; end < outcomes.size() && outcomes[end]->key.trial == outcomes[begin]->key.trial; ++end) {
      successes += outcomes[end]->success ? 1 : 0;
      terms += spl_term(outcomes[end]->success, outcomes[end]->min_steps, outcomes[end]->steps);
    }
    const double n = static_cast<double>(end - begin);
    success.push_back(successes / n);
    spl.push_back(terms / n);
    begin = end;
  }
  stats.success_rate_ci = bootstrap_mean_interval(success);
  stats.spl_ci = bootstrap_mean_interval(spl);
}

}  // namespace

std::vector<double> parse_value_range(const std::string& text) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const auto colon = text.find(':', start);
    parts.push_back(text.substr(start, colon == std::string::npos ? colon : colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  if (parts.size() != 3) {
    throw std::invalid_argument("--values '" + text +
                                "': expected A:B:STEP (first rate, last rate, step), e.g. "
                                "0:0.5:0.1");
  }
  const double first = range_number(text, parts[0], "A");
  const double last = range_number(text, parts[1], "B");
  const double step = range_number(text, parts[2], "STEP");
  if (first > last) {
    throw std::invalid_argument("--values '" + text + "': A is greater than B");
  }
  if (first == last) return {rounded(first)};
  if (!(step > 0)) throw std::invalid_argument("--values '" + text + "': STEP must be positive");
  const double span = (last - first) / step;
  if (span + 1 > static_cast<double>(kMaxSweepRates)) {
    throw std::invalid_argument(
        fmt::format("--values '{}': {} rates, more than the {} a sweep takes", text,
                    static_cast<long long>(std::floor(span + 1e-9)) + 1, kMaxSweepRates));
  }
  const auto count = static_cast<std::size_t>(std::floor(span + 1e-9)) + 1;
  std::vector<double> rates;
  for (std::size_t i = 0; i < count; ++i) {
    rates.push_back(rounded(first + static_cast<double>(i) * step));
  }
  return rates;
}

std::string rate_text(double rate) {
  std::string text = fmt::format("{:.12g}", rate);
  return text == "-0" ? "0" : text;
}

void check_channel(const std::string& channel, const std::vector<std::string>& channels) {
  if (std::find(channels.begin(), channels.end(), channel) != channels.end()) return;
  throw std::invalid_argument(
      "--channel " + channel +
      " is not an error channel of the reference model (channels: " + join(channels) + ")");
}

ModelPlan map_models(const ModelPlan& models,
                     const std::function<llm::BackendSpec(llm::BackendSpec)>& change) {
  ModelPlan out = models;
  out.default_model = change(models.default_model);
  for (auto& [planner, spec] : out.per_planner) spec = change(spec);
  return out;
}

llm::BackendSpec with_option(llm::BackendSpec spec, const std::string& key,
                             const std::string& value) {
  spec.options[key] = value;
  return spec;
}

std::vector<std::uint64_t> sweep_seeds(const SweepPlan& plan) {
  std::uint64_t first = plan.first_seed.value_or(0);
  const auto& options = plan.run.models.default_model.options;
  if (const auto it = options.find("seed"); !plan.first_seed && it != options.end()) {
    char* end = nullptr;
    const unsigned long long value = std::strtoull(it->second.c_str(), &end, 10);
    if (it->second.empty() || end != it->second.c_str() + it->second.size() ||
        it->second.front() == '-') {
      throw std::invalid_argument("--llm " + plan.run.models.default_model.to_display_string() +
                                  ": seed '" + it->second + "' is not a whole number");
    }
    first = value;
  }
  std::vector<std::uint64_t> seeds;
  for (int k = 0; k < plan.seeds; ++k) seeds.push_back(first + static_cast<std::uint64_t>(k));
  return seeds;
}

fs::path point_dir(const fs::path& sweep_dir, const std::string& channel, double rate,
                   std::uint64_t seed) {
  return sweep_dir / "points" / (channel + "-" + rate_text(rate)) /
         ("seed-" + std::to_string(seed));
}

std::vector<SweepCell> summarise_sweep(const std::vector<PointOutcomes>& points) {
  // rate -> planner -> (seed, outcome) pairs.
  std::map<double,
           std::map<std::string, std::vector<std::pair<std::uint64_t, const TrialOutcome*>>>>
      pooled;
  std::map<double, std::set<std::uint64_t>> seeds;
  for (const auto& point : points) {
    seeds[point.rate].insert(point.seed);
    for (const auto& o : point.outcomes) {
      if (!is_errored(o)) pooled[point.rate][o.key.planner].emplace_back(point.seed, &o);
    }
  }
  std::vector<SweepCell> cells;
  for (auto& [rate, by_planner] : pooled) {
    std::set<std::string> planners;
    for (const auto& [planner, list] : by_planner) planners.insert(planner);
    for (const auto& planner : order_methods(planners)) {
      auto& list = by_planner[planner];
      std::sort(list.begin(), list.end(), [](const auto& a, const auto& b) {
        return std::tie(a.second->key, a.first) < std::tie(b.second->key, b.first);
      });
      std::vector<const TrialOutcome*> outcomes;
      for (const auto& [seed, o] : list) outcomes.push_back(o);
      CellStats stats = aggregate(outcomes);
      if (seeds[rate].size() > 1) cluster_intervals_by_trial(outcomes, stats);
      cells.push_back({rate, planner, list.front().second->method_name(), seeds[rate].size(),
                       std::move(stats)});
    }
  }
  return cells;
}

std::string sweep_csv(const std::string& channel, const std::vector<SweepCell>& cells) {
  std::string out =
      "channel,rate,planner,method,seeds,trials,successes,success_rate,success_lower,"
      "success_upper,spl,spl_lower,spl_upper,interval\n";
  auto num = [](double v) { return fmt::format("{:.6f}", v); };
  for (const auto& c : cells) {
    const CellStats& s = c.stats;
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(channel),
                       rate_text(c.rate), csv_field(c.planner), csv_field(c.planner_name), c.seeds,
                       s.trials, s.successes, num(s.success_rate), num(s.success_rate_ci.lower),
                       num(s.success_rate_ci.upper), num(s.spl), num(s.spl_ci.lower),
                       num(s.spl_ci.upper), c.seeds > 1 ? "trial-bootstrap" : "wilson/bootstrap");
  }
  return out;
}

std::string sweep_figures_html(const std::string& channel, const std::vector<SweepCell>& cells) {
  std::vector<std::string> planners;
  std::map<std::string, std::string> names;  // planner -> how it is shown
  std::vector<double> rates;
  for (const auto& c : cells) {
    names.emplace(c.planner, c.planner_name);
    if (std::find(planners.begin(), planners.end(), c.planner) == planners.end()) {
      planners.push_back(c.planner);
    }
    if (rates.empty() || rates.back() != c.rate) rates.push_back(c.rate);
  }
  const bool clustered =
      std::any_of(cells.begin(), cells.end(), [](const SweepCell& c) { return c.seeds > 1; });
  std::string out;
  for (const bool success : {true, false}) {
    report::CurveChart chart;
    chart.title = clustered ? (success ? "Success rate (whiskers: 95 % bootstrap over trials)"
                                       : "SPL (whiskers: 95 % bootstrap over trials)")
                  : success ? "Success rate (whiskers: 95 % Wilson)"
                            : "SPL (whiskers: 95 % percentile bootstrap)";
    chart.x_label = channel + " rate";
    chart.metric = success ? "success_rate" : "spl";
    for (const auto& planner : planners) {
      report::Curve curve{planner, {}, planner};
      for (const auto& c : cells) {
        if (c.planner != planner) continue;
        curve.name = c.planner_name;
        curve.points.push_back({c.rate, success ? c.stats.success_rate : c.stats.spl,
                                success ? c.stats.success_rate_ci : c.stats.spl_ci});
      }
      chart.curves.push_back(std::move(curve));
    }
    out += "<figure class=\"chart\" data-metric=\"" + chart.metric + "\">\n<figcaption>" +
           xml_escape(chart.title) + " per method against the rate of " + xml_escape(channel) +
           ", over every trial of every seed.</figcaption>\n" + report::curve_chart(chart) +
           "</figure>\n";
  }
  out += "<table class=\"sweep\">\n<thead><tr><th>Rate</th>";
  for (const auto& p : planners) {
    out += "<th>" + xml_escape(names[p]) + " success [95 % " +
           (clustered ? "bootstrap over trials" : "Wilson") + "]</th><th>" + xml_escape(names[p]) +
           " SPL [95 % bootstrap" + (clustered ? " over trials" : "") + "]</th>";
  }
  out += "</tr></thead>\n<tbody>\n";
  for (double rate : rates) {
    out +=
        "<tr data-rate=\"" + rate_text(rate) + "\"><td class=\"num\">" + rate_text(rate) + "</td>";
    for (const auto& p : planners) {
      const auto it = std::find_if(cells.begin(), cells.end(), [&](const SweepCell& c) {
        return c.rate == rate && c.planner == p;
      });
      if (it == cells.end()) {
        out += "<td></td><td></td>";
        continue;
      }
      const CellStats& s = it->stats;
      out += fmt::format(
          "<td class=\"num\">{:.2f} [{:.2f}, {:.2f}] ({}/{})</td><td class=\"num\">{:.2f} "
          "[{:.2f}, {:.2f}]</td>",
          s.success_rate, s.success_rate_ci.lower, s.success_rate_ci.upper, s.successes, s.trials,
          s.spl, s.spl_ci.lower, s.spl_ci.upper);
    }
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

SweepOutcome run_sweep(const SweepPlan& plan, const RunComponents& components,
                       const std::atomic<bool>& stop) {
  if (plan.rates.empty()) throw std::invalid_argument("a sweep needs at least one rate");
  if (plan.seeds < 1) throw std::invalid_argument("--seeds must be at least 1");
  if (plan.run.repeats != 1) {
    throw std::invalid_argument("a sweep repeats with --seeds, not --repeats");
  }
  if (plan.run.shard) throw std::invalid_argument("a sweep cannot be sharded");
  if (plan.run.out.empty()) throw std::invalid_argument("--out DIR is required");
  if (plan.run.models.default_model.kind != "reference") {
    throw std::invalid_argument("--llm " + plan.run.models.default_model.to_display_string() +
                                ": a sweep varies an error channel of the reference model; "
                                "give a reference spec");
  }
  for (const auto& [planner, spec] : plan.run.models.per_planner) {
    if (spec.kind != "reference") {
      throw std::invalid_argument("--llm-for " + planner + "=" + spec.to_display_string() +
                                  ": a sweep varies an error channel of the reference model; "
                                  "give a reference spec");
    }
  }
  const std::vector<std::uint64_t> seeds = sweep_seeds(plan);
  const fs::path dir = plan.run.out;
  fs::create_directories(dir);
  const RunLock lock(dir);

  nlohmann::json state = {{"format", kSweepFormat},
                          {"command_line", process_command_line()},
                          {"run", sweep_settings(plan, seeds)},
                          {"status", "running"},
                          {"points", nlohmann::json::array()}};
  if (fs::exists(sweep_file(dir))) {
    if (!plan.run.resume) {
      throw std::runtime_error(dir.string() +
                               " already holds a sweep (sweep.json); pass --resume to finish it, "
                               "or choose another --out");
    }
    const auto text = read_text_file(sweep_file(dir));
    if (!text) throw std::runtime_error(text.error().message);
    nlohmann::json previous;
    try {
      previous = nlohmann::json::parse(*text);
    } catch (const nlohmann::json::exception& e) {
      throw std::runtime_error(sweep_file(dir).string() + ": not JSON: " + e.what());
    }
    const auto diff = run_differences(previous, state);
    if (!diff.empty()) {
      throw std::runtime_error("cannot resume " + dir.string() +
                               ": its sweep was made with other settings: " + join(diff, "; "));
    }
  }
  write_text(sweep_file(dir), state.dump(2) + "\n");

  // Every point's models share the sweep's cache file.
  const fs::path cache_file = plan.run.models.cache_file.empty() ? llm::default_cache_path(dir)
                                                                 : plan.run.models.cache_file;
  RunComponents point_components{components.planners, components.plugins,
                                 [&](const llm::BackendSpec& spec, const fs::path&) {
                                   return components.open_model(spec, cache_file);
                                 },
                                 components.scenarios};

  SweepOutcome outcome;
  outcome.points = plan.rates.size() * seeds.size();
  std::vector<PointOutcomes> points;
  const auto started = std::chrono::steady_clock::now();
  bool halted = false;
  for (std::size_t r = 0; r < plan.rates.size() && !halted; ++r) {
    const double rate = plan.rates[r];
    for (std::size_t k = 0; k < seeds.size() && !halted; ++k) {
      const std::uint64_t seed = seeds[k];
      if (stop) {
        outcome.status = worse(outcome.status, RunStatus::interrupted);
        halted = true;
        break;
      }
      RunPlan run = plan.run;
      run.models = map_models(plan.run.models, [&](llm::BackendSpec spec) {
        return with_option(with_option(std::move(spec), plan.channel, rate_text(rate)), "seed",
                           std::to_string(seed));
      });
      run.models.cache_file = cache_file;
      run.out = point_dir(dir, plan.channel, rate, seed);
      run.resume = fs::exists(manifest_path(run.out));
      run.fresh = false;
      run.write_report = false;
      run.quiet = true;
      const auto point_started = std::chrono::steady_clock::now();
      const RunOutcome ran = run_experiments(run, point_components, stop);
      outcome.status = worse(outcome.status, ran.status);
      state["points"].push_back({{"rate", rate_text(rate)},
                                 {"seed", seed},
                                 {"dir", fs::relative(run.out, dir).string()},
                                 {"status", to_string(ran.status)}});
      if (ran.status == RunStatus::failed) {
        outcome.failure =
            fmt::format("{}={} seed {}: {}", plan.channel, rate_text(rate), seed, ran.failure);
      }
      if (ran.status != RunStatus::complete && ran.status != RunStatus::incomplete) {
        halted = true;
        break;
      }
      ++outcome.finished;
      PointOutcomes point{rate, seed, read_run_records(trials_path(run.out)).outcomes};
      std::cout << fmt::format(
          "lipbench: sweep {}={} seed {}: {} ({} trials, {} run now, {:.1f} s)\n", plan.channel,
          rate_text(rate), seed, success_line(point.outcomes), ran.total, ran.ran,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - point_started).count());
      points.push_back(std::move(point));
    }
  }
  state["status"] = to_string(outcome.status);
  write_text(sweep_file(dir), state.dump(2) + "\n");
  if (outcome.finished < outcome.points) {
    std::cout << "lipbench: sweep " << to_string(outcome.status) << " after " << outcome.finished
              << " of " << outcome.points << " points; finish it with the same command and "
              << "--resume\n";
    return outcome;
  }

  outcome.cells = summarise_sweep(points);
  write_text(dir / "sweep.csv", sweep_csv(plan.channel, outcome.cells));
  std::vector<std::string> rates;
  for (double r : plan.rates) rates.push_back(rate_text(r));
  const std::string description = fmt::format(
      "Channel {} of the reference model at rates {}; model {}; seeds {} (every rate uses the "
      "same seeds: common random numbers); {} trials per point. Success rate and SPL over every "
      "trial of every seed; with one seed the success rate has its 95 % Wilson score interval "
      "and SPL its 95 % percentile-bootstrap interval, with several seeds both intervals are 95 "
      "% percentile bootstraps (2000 resamples) that resample trials, each with all its seeds, "
      "since the seeds of one trial are correlated. Each point is a run directory under points/ "
      "with its tables.",
      plan.channel, join(rates), plan.run.models.default_model.to_display_string(), join([&] {
        std::vector<std::string> s;
        for (auto seed : seeds) s.push_back(std::to_string(seed));
        return s;
      }()),
      points.empty() ? 0 : points.front().outcomes.size());
  std::string points_list = "<ul class=\"points\">\n";
  for (const auto& p : state["points"]) {
    const std::string d = p["dir"].get<std::string>();
    points_list += "<li><a href=\"" + xml_escape(d) + "/tables.md\">" + xml_escape(d) + "</a> (" +
                   xml_escape(p["status"].get<std::string>()) + ")</li>\n";
  }
  points_list += "</ul>\n";
  const std::vector<report::PageSection> sections = {
      {"curves", "Success rate and SPL against " + plan.channel,
       sweep_figures_html(plan.channel, outcome.cells)},
      {"points", "Points", points_list}};
  write_text(dir / "report.html",
             report::sections_page_html(
                 fs::absolute(dir).lexically_normal().string() + " (sweep of " + plan.channel + ")",
                 description, sections));
  std::cout << fmt::format(
      "lipbench: sweep {} finished: {} points in {:.1f} s\n  wrote {} and {}\n", plan.channel,
      outcome.points,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(),
      (dir / "sweep.csv").string(), (dir / "report.html").string());
  return outcome;
}

}  // namespace lipbench::experiments
