#pragma once
// The bridge from a catalog trial (scenarios/scenario.h) to what the trial runner needs
// (harness/trial_runner.h).

#include "harness/trial_runner.h"
#include "scenarios/scenario.h"

namespace lipbench {

/// The setup of a catalog trial. Throws std::invalid_argument when the trial has no minimal step
/// count (scenarios/min_steps.json does not cover it; `lipbench scenarios validate` computes it).
TrialSetup make_trial_setup(const Trial& trial);

}  // namespace lipbench
