#pragma once
// The three prompt templates of the SMART-LLM-style planner (planners/smart_llm/prompts/*.txt,
// embedded at build time) and their filling. Fields: {{robots}}, {{observation}},
// {{instruction}}, {{decomposition}} (coalition and allocation), {{coalition}} (allocation).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lipbench::smart_llm {

/// Stage 1: decomposition of the instruction into subtasks with the skills each needs.
std::string_view decomposition_template();
/// Stage 2: coalition formation, which robots can execute each subtask's skills.
std::string_view coalition_template();
/// Stage 3: allocation, the whole plan in the plan language.
std::string_view allocation_template();

/// Replaces every `{{name}}` of the template by its value in one pass (values are inserted
/// verbatim, never scanned for fields); throws std::invalid_argument for a field
/// without a value.
std::string fill_prompt(std::string_view text,
                        const std::vector<std::pair<std::string, std::string>>& values);

}  // namespace lipbench::smart_llm
