#pragma once
// The SMART-LLM plan language (docs/planners.md, "SMART-LLM plan language"): the restricted
// language the single-shot planner's allocation prompt asks for instead of executable code. A
// plan is a list of groups; a `parallel:` group is one step in which each listed robot starts
// one skill, a `sequence:` group makes each of its lines a step of its own. The text is parsed
// and checked against the environment, never executed.

#include <cstddef>
#include <string>
#include <string_view>

#include "harness/plan.h"
#include "harness/world.h"
#include "util/result.h"

namespace lipbench::smart_llm {

/// Lines longer than this many bytes are rejected (hostile or runaway model output).
inline constexpr std::size_t kMaxPlanLineLength = 1000;

/// Parses a plan-language text into a harness Plan (stay() lines are left out of their step).
/// Checks, in line order: every line at most kMaxPlanLineLength bytes, valid UTF-8 without
/// control characters (tabs allowed); one `plan:` line, then groups, then `end`; groups never
/// nested and never empty; every robot line `<robot>: <skill>` naming a robot of `env`, at most
/// once per parallel group, with a skill parse_skill accepts (done() excluded) whose objects,
/// spots and areas exist (check_skill_names). Blank lines, `#` comments and Markdown code fences
/// outside the plan are ignored. The error is the first problem found, "line N: ...".
Result<Plan> parse_plan_language(std::string_view text, const Environment& env);

/// Renders a plan in the plan language, one `parallel:` group per step (an empty step is a group
/// of stay() lines for every robot of `env`); parse_plan_language reads it back unchanged.
std::string render_plan_language(const Plan& plan, const Environment& env);

}  // namespace lipbench::smart_llm
