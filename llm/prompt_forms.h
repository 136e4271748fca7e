#pragma once
// The two forms of one generate request: a completion prompt and chat messages. A planner writes
// its prompt once (as the paper's planners do, a completion prompt, or as RoCo does, a system and
// a user message) and fills the other form with these functions, so that every backend can serve
// it: completion servers get the prompt, chat-only models (GPT-4-class, llama-server chat
// templates) get the messages. The two conversions are inverse:
// prompt_from_chat(chat_from_prompt(p))
// == p for every prompt p.

#include <string>
#include <string_view>
#include <vector>

#include "llm/language_model.h"

namespace lipbench::llm {

/// The chat form of a completion prompt: a system message holding the prompt's leading
/// instructions (the text before its first blank line, "\n\n") and a user message holding the
/// rest. A prompt with no blank line, one that starts with a blank line, or one whose rest is
/// empty is a single user message.
std::vector<ChatMessage> chat_from_prompt(std::string_view prompt);

/// The completion form of a conversation: the messages' contents joined by blank lines ("\n\n");
/// roles are not written. The inverse of chat_from_prompt.
std::string prompt_from_chat(const std::vector<ChatMessage>& messages);

/// Fills whichever form of the request is missing from the other (nothing when both or neither
/// are given).
void fill_both_forms(GenerateRequest& request);

/// The request's text as one prompt: `prompt` when given, else prompt_from_chat(messages). What a
/// backend that reads one text (the reference model) reads, whichever form a caller sent.
std::string prompt_text(const GenerateRequest& request);

}  // namespace lipbench::llm
