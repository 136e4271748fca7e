#include "planners/planners.h"

#include "planners/lip_llm/lip_llm_planner.h"

namespace lipbench {

void register_planners(PlannerRegistry& registry) { register_lip_llm_planner(registry); }

}  // namespace lipbench
