#include "planners/planners.h"

#include "planners/baselines/oracle.h"
#include "planners/baselines/sequential.h"
#include "planners/lip_llm/lip_llm_planner.h"
#include "planners/roco/roco_planner.h"
#include "planners/smart_llm/smart_llm_planner.h"

namespace lipbench {

void register_planners(PlannerRegistry& registry) {
  register_lip_llm_planner(registry);
  register_roco_planner(registry);
  register_smart_llm_planner(registry);
  register_oracle_planner(registry);
  register_sequential_planner(registry);
}

}  // namespace lipbench
