#pragma once
// The Gantt chart of a trial's execution (docs/report.md): one lane per robot, one bar per
// executed skill over simulated time, stay() shown as a dashed grey gap to the end of its step,
// sync-mode step boundaries, failed skills and collisions in red with their reasons listed
// under the chart, and the trial's own failure (goal not reached, planner failure) as a caption.

#include <string>
#include <vector>

#include "report/trial_view.h"

namespace lipbench::report {

/// What a Gantt chart shows.
struct GanttInput {
  std::vector<std::string> robots;      ///< lanes in this order; robots only in the timeline follow
  std::vector<TimelineEntry> timeline;  ///< the executed skills (stay() and done() included)
  bool sync = true;                     ///< sync mode: steps are rounds with common boundaries
  std::string failure_kind;             ///< the trial's failure kind; empty on success
  std::string failure;                  ///< the trial's failure reason; empty on success
  std::string title;                    ///< the picture's label
};

/// The chart input of a parsed trial; `robots` from its context (may be empty).
GanttInput gantt_input(const TrialView& trial, const std::vector<std::string>& robots);

/// The chart as an SVG document: each lane is a <g class="lane" data-robot=...>, each executed
/// skill a <g class="bar"> (class "bar failed" when it failed, "bar failed collision" for a
/// collision) with its tooltip, each stay() a <g class="stay">.
std::string gantt_svg(const GanttInput& input);

/// Tick spacing [s] for an axis of `span` seconds: 1, 2 or 5 times a power of ten giving about
/// `target` ticks (span <= 0 gives 1).
double tick_step(double span, int target = 8);

}  // namespace lipbench::report
