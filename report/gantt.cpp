#include "report/gantt.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "report/svg.h"

namespace lipbench::report {

namespace {

// Layout [px].
constexpr double kLeft = 84;
constexpr double kPlotWidth = 760;
constexpr double kRight = 24;
constexpr double kTop = 30;
constexpr double kLane = 30;
constexpr double kBar = 20;
constexpr double kLine = 16;
constexpr double kFont = 11;

bool is_collision(const TimelineEntry& e) {
  return !e.succeeded && e.reason.find("collision") != std::string::npos;
}

}  // namespace

GanttInput gantt_input(const TrialView& trial, const std::vector<std::string>& robots) {
  GanttInput input;
  input.robots = robots;
  input.timeline = trial.timeline;
  input.sync = trial.outcome.mode != "async";
  input.failure_kind = trial.outcome.failure_kind;
  input.failure = trial.failure.value_or("");
  input.title = "Gantt chart of " + to_string(trial.outcome.key);
  return input;
}

double tick_step(double span, int target) {
  if (!(span > 0) || target < 1) return 1;
  const double raw = span / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10 * power;
}

std::string gantt_svg(const GanttInput& input) {
  std::vector<std::string> lanes = input.robots;
  for (const auto& e : input.timeline) {
    if (std::find(lanes.begin(), lanes.end(), e.robot) == lanes.end()) lanes.push_back(e.robot);
  }
  double end_time = 0;
  for (const auto& e : input.timeline) end_time = std::max(end_time, e.end);
  const double span = end_time > 0 ? end_time : 1;
  const double step = tick_step(span);
  const double axis_end = std::ceil(span / step - 1e-9) * step;
  const double scale = kPlotWidth / axis_end;
  auto x_of = [&](double t) { return kLeft + t * scale; };

  // Sync rounds: the span of each step, for stay() gaps and step boundaries.
  std::map<int, std::pair<double, double>> rounds;
  for (const auto& e : input.timeline) {
    auto [it, fresh] = rounds.try_emplace(e.step, e.start, e.end);
    if (!fresh) {
      it->second.first = std::min(it->second.first, e.start);
      it->second.second = std::max(it->second.second, e.end);
    }
  }
  // The failures listed under the chart.
  std::vector<std::string> notes;
  for (const auto& e : input.timeline) {
    if (e.succeeded) continue;
    notes.push_back(fmt::format("✗ {} step {} {} at {:.1f} s: {}", e.robot, e.step, e.skill, e.end,
                                e.reason.empty() ? "failed" : e.reason));
  }
  const bool tied_to_skill = !notes.empty();
  if (!input.failure.empty() &&
      !(tied_to_skill && (input.failure_kind == "skill" || input.failure_kind == "collision"))) {
    notes.push_back(fmt::format("Trial failed ({}): {}",
                                input.failure_kind.empty() ? "failure" : input.failure_kind,
                                input.failure));
  }

  const double plot_top = kTop;
  const double plot_bottom =
      plot_top + static_cast<double>(std::max<std::size_t>(lanes.size(), 1)) * kLane;
  const double width = kLeft + kPlotWidth + kRight;
  const double height = plot_bottom + 28 + static_cast<double>(notes.size()) * kLine + 8;
  Svg svg(width, height, "gantt", input.title);

  // Lanes with the robot names.
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    const double y = plot_top + static_cast<double>(i) * kLane;
    svg.begin_group("lane", {}, attribute("data-robot", lanes[i]));
    svg.rect(kLeft, y, kPlotWidth, kLane, i % 2 ? " fill=\"#ffffff\"" : " fill=\"#f4f6f8\"");
    svg.text(kLeft - 8, y + kLane / 2 + 4, lanes[i],
             std::string(kMonospaceFont) + " font-size=\"12\" fill=\"#222222\"", Anchor::end);
    svg.end_group();
  }
  if (lanes.empty()) {
    svg.text(kLeft + kPlotWidth / 2, plot_top + kLane / 2 + 4, "no skill was executed",
             " font-size=\"12\" fill=\"#555555\"", Anchor::middle);
  }
  // Time axis.
  svg.begin_group("axis");
  for (double t = 0; t <= axis_end + 1e-9; t += step) {
    const double x = x_of(t);
    svg.line(x, plot_top, x, plot_bottom, " stroke=\"#dddddd\" stroke-width=\"1\"");
    svg.text(x, plot_bottom + 14, fmt::format("{:g}", std::round(t * 1000) / 1000),
             " font-size=\"10\" fill=\"#444444\"", Anchor::middle);
  }
  svg.text(kLeft + kPlotWidth, plot_bottom + 26, "simulated time [s]",
           " font-size=\"10\" fill=\"#444444\"", Anchor::end);
  svg.end_group();
  // Step boundaries (sync rounds start together).
  if (input.sync) {
    svg.begin_group("steps");
    for (const auto& [number_of_step, extent] : rounds) {
      const double x = x_of(extent.first);
      svg.line(x, plot_top - 4, x, plot_bottom,
               " stroke=\"#8899aa\" stroke-width=\"1\" stroke-dasharray=\"3 3\"");
      svg.text(x + 2, plot_top - 8, "step " + std::to_string(number_of_step),
               " font-size=\"10\" fill=\"#556677\"");
    }
    svg.end_group();
  }
  // stay() gaps, then the bars.
  auto lane_y = [&](const std::string& robot) {
    const auto i = std::find(lanes.begin(), lanes.end(), robot) - lanes.begin();
    return plot_top + static_cast<double>(i) * kLane + (kLane - kBar) / 2;
  };
  for (const auto& e : input.timeline) {
    if (!is_idle_skill(e.skill)) continue;
    const double until = input.sync ? std::max(e.end, rounds[e.step].second) : e.end;
    const double x = x_of(e.start), w = std::max(3.0, (until - e.start) * scale);
    svg.begin_group("stay", fmt::format("{} step {}: {} ({:.1f} s – {:.1f} s)", e.robot, e.step,
                                        e.skill, e.start, until));
    svg.rect(x, lane_y(e.robot) + 3, w, kBar - 6,
             " fill=\"#eeeeee\" stroke=\"#aaaaaa\" stroke-dasharray=\"3 2\"", 3);
    if (w > 40) {
      svg.text(x + 5, lane_y(e.robot) + kBar / 2 + 4, "stay",
               std::string(kMonospaceFont) + " font-size=\"10\" fill=\"#777777\"");
    }
    svg.end_group();
  }
  int shade = 0;
  std::map<int, int> shade_of_step;
  for (const auto& [s, extent] : rounds) shade_of_step[s] = shade++ % 2;
  for (const auto& e : input.timeline) {
    if (is_idle_skill(e.skill)) continue;
    const bool collision = is_collision(e);
    const std::string cls = e.succeeded ? "bar" : collision ? "bar failed collision" : "bar failed";
    const double x = x_of(e.start), w = std::max(4.0, (e.end - e.start) * scale);
    const double y = lane_y(e.robot);
    std::string tooltip = fmt::format("{} step {}: {} ({:.2f} s – {:.2f} s)", e.robot, e.step,
                                      e.skill, e.start, e.end);
    if (!e.succeeded) tooltip += " FAILED: " + e.reason;
    svg.begin_group(
        cls, tooltip,
        attribute("data-robot", e.robot) + attribute("data-step", std::to_string(e.step)));
    const char* fill = !e.succeeded ? "#d62728" : shade_of_step[e.step] ? "#6baed6" : "#2f7fc1";
    svg.rect(x, y, w, kBar, fmt::format(" fill=\"{}\" stroke=\"#ffffff\" stroke-width=\"1\"", fill),
             3);
    const int chars = static_cast<int>((w - 8) / monospace_width(1, kFont));
    if (chars >= 6) {
      svg.text(x + 4, y + kBar / 2 + 4, truncate(e.skill, chars),
               std::string(kMonospaceFont) + " font-size=\"11\" fill=\"#ffffff\"");
    }
    if (!e.succeeded) {
      svg.text(x + w + 3, y + kBar / 2 + 4, collision ? "✗ collision" : "✗",
               " font-size=\"11\" font-weight=\"bold\" fill=\"#b00000\"");
    }
    svg.end_group();
  }
  // Failures and the trial's failure under the chart.
  double y = plot_bottom + 28 + kLine - 4;
  for (const auto& note : notes) {
    svg.begin_group("failure-note", note);
    svg.text(kLeft, y, truncate(note, 130), " font-size=\"11\" fill=\"#b00000\"");
    svg.end_group();
    y += kLine;
  }
  return svg.str();
}

}  // namespace lipbench::report
