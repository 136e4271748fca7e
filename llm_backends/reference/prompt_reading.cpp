#include "llm_backends/reference/prompt_reading.h"

#include <algorithm>
#include <cctype>
#include <string_view>

#include "llm_backends/reference/formats.h"
#include "llm_backends/reference/world_text.h"
#include "util/strings.h"

namespace lipbench::llm::reference {

namespace {

/// The lines of the text (views into it), without their line ends ("\n" or "\r\n").
std::vector<std::string_view> lines_of(std::string_view text) {
  std::vector<std::string_view> lines;
  for (std::size_t begin = 0; begin < text.size();) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    std::string_view line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    begin = end + 1;
  }
  return lines;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string_view trim_spaces(std::string_view s) { return trim(s, " \t"); }

/// True for a skill call: pick_and_place(...), transport(...), stay() or done().
bool is_skill_text(std::string_view s) {
  for (const char* name : {"pick_and_place(", "transport(", "stay()", "done()"}) {
    if (s.starts_with(name)) return true;
  }
  return false;
}

/// The skill of a numbered line "k. skill" ("k) skill"), or empty.
std::string numbered_skill(std::string_view raw) {
  const std::string_view line = trim_spaces(raw);
  std::size_t digits = 0;
  while (digits < line.size() && std::isdigit(static_cast<unsigned char>(line[digits]))) ++digits;
  if (digits == 0 || digits + 1 >= line.size()) return "";
  if (line[digits] != '.' && line[digits] != ')') return "";
  const std::string_view rest = trim_spaces(line.substr(digits + 1));
  return is_skill_text(rest) ? std::string(rest) : "";
}

/// What labels an instruction line (instruction_line adds determiners before them).
constexpr std::string_view kInstructionLabels[] = {
    "instruction", "instructions", "task", "command", "goal", "request", "order", "what to do"};

/// False when the label read from the text before a line's colon (lower case, without "*#_",
/// trimmed; see instruction_line) cannot end in one of the labels: most lines with a colon are
/// ruled out without reading their label.
bool may_end_in_a_label(std::string_view raw) {
  constexpr std::string_view kDecorations = "*#_";
  std::size_t end = raw.size();
  while (end > 0 && (raw[end - 1] == ' ' || raw[end - 1] == '\t' ||
                     kDecorations.find(raw[end - 1]) != std::string_view::npos))
    --end;
  // The label's last characters, last first.
  char tail[12];
  std::size_t n = 0;
  for (std::size_t i = end; i > 0 && n < sizeof tail; --i) {
    if (kDecorations.find(raw[i - 1]) != std::string_view::npos) continue;
    tail[n++] = static_cast<char>(std::tolower(static_cast<unsigned char>(raw[i - 1])));
  }
  return std::any_of(std::begin(kInstructionLabels), std::end(kInstructionLabels),
                     [&](std::string_view label) {
                       return label.size() <= n && std::equal(label.rbegin(), label.rend(), tail);
                     });
}

/// The index of the instruction line among the lines, or npos.
std::size_t instruction_line(const std::vector<std::string_view>& lines) {
  // Every label with every determiner: "instruction", "your instruction", ...
  static const std::vector<std::string> words = [] {
    const std::vector<std::string> determiners{"",         "your ",     "the ", "new ",
                                               "current ", "language ", "user "};
    std::vector<std::string> all;
    for (const auto& d : determiners) {
      for (const auto l : kInstructionLabels) all.push_back(d + std::string(l));
    }
    return all;
  }();
  for (std::size_t i = lines.size(); i-- > 0;) {
    const auto colon = lines[i].find(':');
    if (colon == std::string_view::npos) continue;
    if (!may_end_in_a_label(lines[i].substr(0, colon))) continue;
    std::string label = lower(std::string(trim_spaces(lines[i].substr(0, colon))));
    // Markdown and list decorations: "**Task**:", "- Instruction:", "## Goal:".
    label.erase(std::remove_if(label.begin(), label.end(),
                               [](char c) { return c == '*' || c == '#' || c == '_'; }),
                label.end());
    label = std::string(trim_spaces(label));
    if (label.rfind("- ", 0) == 0) label = label.substr(2);
    // The label, or its last words after other words ("What the user wants -> Request").
    for (const auto& word : words) {
      if (label == word ||
          (label.size() > word.size() && label.ends_with(word) &&
           !std::isalnum(static_cast<unsigned char>(label[label.size() - word.size() - 1]))))
        return i;
    }
  }
  return std::string::npos;
}

}  // namespace

std::string scene_of(const std::string& prompt) {
  return scene_of(
      prompt, [](const std::string& text) { return static_cast<bool>(parse_world_text(text)); });
}

std::string scene_of(const std::string& prompt,
                     const std::function<bool(const std::string&)>& reads_as_world) {
  if (std::string after = section_after(prompt, "Environment:"); !after.empty()) {
    if (reads_as_world(after)) return after;
  }
  const std::vector<std::string_view> lines = lines_of(prompt);
  for (std::size_t i = lines.size(); i-- > 0;) {
    const std::string_view line = lines[i];
    if (line.rfind("Environment ", 0) != 0 || line.empty() || line.back() != '.') continue;
    if (i + 1 >= lines.size() || lines[i + 1] != "Areas:") continue;
    std::string text;
    bool in_objects = false;
    for (std::size_t j = i; j < lines.size(); ++j) {
      if (in_objects && lines[j].rfind("- ", 0) != 0) break;
      if (lines[j] == "Objects:") in_objects = true;
      text += lines[j];
      text += '\n';
    }
    if (reads_as_world(text)) return text;
  }
  return "";
}

std::string instruction_of(const std::string& prompt) {
  const std::vector<std::string_view> lines = lines_of(prompt);
  const std::size_t at = instruction_line(lines);
  if (at == std::string::npos) return "";
  std::string text(trim_spaces(lines[at].substr(lines[at].find(':') + 1)));
  for (std::size_t j = at + 1; text.empty() && j < lines.size(); ++j)
    text = std::string(trim_spaces(lines[j]));
  // Quotes and markup around the instruction are not part of it.
  while (!text.empty() && (text.front() == '"' || text.front() == '*' || text.front() == '`'))
    text.erase(0, 1);
  while (!text.empty() && (text.back() == '"' || text.back() == '*' || text.back() == '`'))
    text.pop_back();
  return text;
}

std::vector<std::string> listed_skills(const std::string& prompt) {
  const std::vector<std::string_view> lines = lines_of(prompt);
  const std::size_t at = instruction_line(lines);
  std::vector<std::string> skills;
  if (at == std::string::npos) return skills;
  // The run of numbered skill lines that ends the prompt (before the open line the answer
  // continues, "k. ", and blank lines); a run followed by other text is an example.
  // The built-in prompts name the list: the numbered lines after the last "Skill list:".
  if (prompt.find("\nSkill list:\n") != std::string::npos)
    return numbered_after(prompt, "Skill list:");
  std::size_t end = lines.size();
  for (bool trimmed = true; trimmed && end > at + 1;) {
    const std::string_view last = trim_spaces(lines[end - 1]);
    const bool open_line = !last.empty() && std::isdigit(static_cast<unsigned char>(last[0])) &&
                           last.find_first_not_of("0123456789.) ") == std::string::npos;
    // Blank lines, the open line, and an open heading ("Reasoning:", "Answer:") may follow.
    trimmed =
        last.empty() || open_line || (last.back() == ':' && last.find(' ') == std::string::npos);
    if (trimmed) --end;
  }
  std::size_t begin = end;
  while (begin > at + 1 && !numbered_skill(lines[begin - 1]).empty()) --begin;
  for (std::size_t j = begin; j < end; ++j) skills.push_back(numbered_skill(lines[j]));
  // A list that ends with done() is a finished example, not the one the answer continues.
  if (!skills.empty() && skills.back() == "done()") skills.clear();
  return skills;
}

AnswerForm answer_form(const std::string& prompt, bool scoring) {
  if (scoring) return AnswerForm::skill_list;
  bool plan_line = false, group_line = false, end_line = false, team = false, subtask = false,
       skills_line = false, edge = false, joint = false, numbered = false, execute = false,
       name_action = false;
  for (const std::string_view raw : lines_of(prompt)) {
    const std::string_view line = trim_spaces(raw);
    plan_line = plan_line || line == "plan:";
    group_line = group_line || line == "parallel:" || line == "sequence:";
    end_line = end_line || line == "end";
    team = team || line.rfind("Team:", 0) == 0;
    subtask = subtask || line.rfind("# SubTask", 0) == 0;
    skills_line = skills_line || line.rfind("Skills:", 0) == 0;
    execute = execute || line == "EXECUTE";
    name_action =
        name_action || (line.rfind("NAME ", 0) == 0 && line.find(" ACTION ") != std::string::npos);
    numbered = numbered || !numbered_skill(line).empty();
    // "1 -> 2"
    if (auto arrow = line.find(" -> "); arrow != std::string::npos && arrow > 0) {
      const std::string_view a = trim_spaces(line.substr(0, arrow)),
                             b = trim_spaces(line.substr(arrow + 4));
      edge =
          edge || (!a.empty() && !b.empty() && std::all_of(a.begin(), a.end(), [](unsigned char c) {
            return std::isdigit(c);
          }) && std::all_of(b.begin(), b.end(), [](unsigned char c) { return std::isdigit(c); }));
    }
    // "robot1: pick_and_place(...)", "- mobile1: stay()"
    const std::string_view entry = line.starts_with("- ") ? line.substr(2) : line;
    if (auto colon = entry.find(": "); colon != std::string_view::npos && colon > 0 &&
                                       entry.find(' ') > colon &&
                                       is_skill_text(entry.substr(colon + 2)))
      joint = true;
  }
  if (plan_line && group_line && end_line) return AnswerForm::smart_plan;
  if (execute && name_action) return AnswerForm::roco_execute;
  if (subtask && team) return AnswerForm::smart_coalition;
  if (subtask && skills_line) return AnswerForm::smart_decomposition;
  if (edge) return AnswerForm::dependencies;
  if (joint) return AnswerForm::joint_step;
  if (numbered) return AnswerForm::skill_list;
  return AnswerForm::none;
}

}  // namespace lipbench::llm::reference
