#include "llm/prompt_forms.h"

namespace lipbench::llm {

namespace {
constexpr std::string_view kBlankLine = "\n\n";
}  // namespace

std::vector<ChatMessage> chat_from_prompt(std::string_view prompt) {
  const auto split = prompt.find(kBlankLine);
  if (split == std::string_view::npos || split == 0 || split + kBlankLine.size() == prompt.size()) {
    return {{"user", std::string(prompt)}};
  }
  return {{"system", std::string(prompt.substr(0, split))},
          {"user", std::string(prompt.substr(split + kBlankLine.size()))}};
}

std::string prompt_from_chat(const std::vector<ChatMessage>& messages) {
  std::string out;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    if (i) out += kBlankLine;
    out += messages[i].content;
  }
  return out;
}

void fill_both_forms(GenerateRequest& request) {
  if (request.messages.empty() && !request.prompt.empty()) {
    request.messages = chat_from_prompt(request.prompt);
  } else if (request.prompt.empty() && !request.messages.empty()) {
    request.prompt = prompt_from_chat(request.messages);
  }
}

std::string prompt_text(const GenerateRequest& request) {
  return request.prompt.empty() ? prompt_from_chat(request.messages) : request.prompt;
}

}  // namespace lipbench::llm
