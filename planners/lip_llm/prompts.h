#pragma once
// The prompt templates of LiP-LLM (planners/lip_llm/prompts/*.txt, embedded at build time) and
// their filling. Placeholders: {{robot_count}}, {{observation}}, {{instruction}}, {{skills}}.

#include <string>
#include <string_view>
#include <vector>

#include "harness/skill.h"

namespace lipbench::lip_llm {

/// The skill-list template (Algorithm 1): purpose, rules, considerations, five examples.
std::string_view skill_list_template();
/// The dependency template (Algorithm 2, chain of thought then "i -> j" lines).
std::string_view dependency_template();

/// Replaces every `{{name}}` in the template by its value; throws std::invalid_argument when a
/// placeholder is left without a value.
std::string fill_template(std::string_view text,
                          const std::vector<std::pair<std::string, std::string>>& values);

/// "1. s0\n2. s1\n" for a skill list, then "<n+1>. " when `open_line` is set (the slot Algorithm 1
/// scores candidates for).
std::string numbered_skills(const std::vector<Skill>& skills, bool open_line);

}  // namespace lipbench::lip_llm
