#include "scenarios/trial_setup.h"

#include <stdexcept>

namespace lipbench {

TrialSetup make_trial_setup(const Trial& trial) {
  if (!trial.min_steps) {
    throw std::invalid_argument("trial " + trial.id +
                                " has no minimal step count in min_steps.json (run `lipbench "
                                "scenarios validate` to compute it)");
  }
  return {trial.id,
          trial.env,
          trial.initial,
          trial.text,
          trial.min_steps->min_steps,
          trial.goal,
          trial.min_steps->plan};
}

}  // namespace lipbench
