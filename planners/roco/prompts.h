#pragma once
// The prompt templates of the RoCo-style dialogue (planners/roco/prompts/*.txt, embedded at build
// time), filled with smart_llm::fill_prompt. System fields: {{history}}, {{failed_plans}},
// {{robot}}, {{others}}, {{order}}, {{instruction}}, {{view}}, {{previous_chat}}, {{feedback}},
// {{current_chat}}; turn fields: {{robot}}.

#include <string_view>

namespace lipbench::roco {

/// The system message: action options, output instruction, [History], failed plans, the agent's
/// situation and private view, [Previous Chat], [Environment Feedback] and [Current Chat].
std::string_view system_template();
/// The user message of an ordinary turn.
std::string_view turn_template();
/// The user message of the round's last call, which must output EXECUTE.
std::string_view last_turn_template();

}  // namespace lipbench::roco
