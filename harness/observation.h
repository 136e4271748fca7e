#pragma once
// The text rendering of an observation that planners put into prompts: areas and spots, robots
// with their reach and colour constraints, and every object with its position and which robots can
// reach and grasp it. The format is documented in docs/observation-format.md.

#include <string>

#include "harness/world.h"

namespace lipbench {

/// Renders the observation as plain text lines (see docs/observation-format.md).
std::string render_observation(const Environment& env, const WorldState& state);

}  // namespace lipbench
