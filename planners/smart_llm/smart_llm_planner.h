#pragma once
// The SMART-LLM-style single-shot planner (Kannan, Venkatesh, Min, IROS 2024) on lipbench's
// interfaces: three few-shot prompts in sequence (task decomposition, coalition formation, task
// allocation), the allocated plan parsed from the restricted plan language (plan_language.h,
// never executed as code), then open-loop execution of its steps without replanning.

#include "harness/planner.h"

namespace lipbench {

/// Registers `smart-llm` with parameters max_tokens (1024 per call) and temperature (0).
void register_smart_llm_planner(PlannerRegistry& registry);

}  // namespace lipbench
