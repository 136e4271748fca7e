#pragma once
// LiP-LLM's skill-list generation (paper §III-A, Algorithm 1): the language model scores every
// skill of the skill set Π as the next line of the list, the most likely one is appended, until
// done() wins. Shared by `lip-llm` and the `sequential` baseline.

#include <string>
#include <vector>

#include "harness/planner.h"
#include "harness/skill.h"
#include "util/result.h"

namespace lipbench::lip_llm {

/// How the candidates are scored.
struct SkillListOptions {
  bool batched = true;  ///< one score request per line (true) or one per candidate (false)
  int max_skills = 40;  ///< list length at which generation fails without done(); >= 1
};

/// Parses the `scoring` planner parameter: "batched" (true) or "per-candidate" (false); throws
/// std::invalid_argument naming `planner` otherwise.
bool parse_scoring_mode(const std::string& planner, const std::string& mode);

/// Why generation failed: `kind` is the StepProposal failure kind ("llm" for a failed request,
/// "planner" when the list reached max_skills), `message` says what happened.
struct SkillListFailure {
  std::string kind;
  std::string message;
};

/// Runs Algorithm 1 with LiP-LLM's skill-list prompt for the context's instruction and robots and
/// the given observation. The list is returned without done() (it may contain stay()), and one
/// trace event {"event": "skill_list", "skills", "choices"} is appended to context.trace.
Result<std::vector<Skill>, SkillListFailure> generate_skill_list(PlannerContext& context,
                                                                 const std::string& observation,
                                                                 const SkillListOptions& options);

}  // namespace lipbench::lip_llm
