#pragma once
// The `oracle` calibration baseline: executes the trial's optimal reference plan (the
// minimal-step plan of scenarios/min_steps.json, handed over as the privileged
// PlannerContext::reference_plan). In sync mode it succeeds in exactly l_i steps on every trial,
// so its rows of the tables must read success rate 1 and SPL 1: a check of the metrics.

#include "harness/planner.h"

namespace lipbench {

/// Registers `oracle` (no parameters, no language-model calls).
void register_oracle_planner(PlannerRegistry& registry);

}  // namespace lipbench
