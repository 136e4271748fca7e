#pragma once
// How the reference model reads a prompt by its content rather than by its headings: where the
// scene (the observation text, docs/observation-format.md) is, which line is the instruction,
// which skills are listed already, and which of the documented answer forms the prompt asks for.
// Documented in docs/reference-model.md ("Prompts by content").

#include <functional>
#include <string>
#include <vector>

namespace lipbench::llm::reference {

/// The answer forms the model writes.
enum class AnswerForm {
  none,                 ///< no form the model knows
  skill_list,           ///< numbered skills "k. skill", ending with done() (also scored)
  dependencies,         ///< dependency edges "i -> j" of a numbered skill list
  joint_step,           ///< one step's joint allocation, one line "robotX: skill" per robot
  roco_execute,         ///< a RoCo dialogue turn ending in an EXECUTE block when it is due
  smart_plan,           ///< the SMART-LLM plan language (plan: / parallel: / end)
  smart_decomposition,  ///< SMART-LLM subtasks "# SubTask k: ..." with "Skills: ..."
  smart_coalition,      ///< SMART-LLM coalitions "- skill: robots" and "Team: ..."
};

/// The observation in the prompt: after a line "Environment:" when what follows reads as an
/// observation (up to the next line that starts with '['); else the text from a line
/// "Environment <name>." through the last line of its "Objects:" list. Empty when there is none.
std::string scene_of(const std::string& prompt);
/// scene_of with `reads_as_world(text)` in place of parse_world_text(text) succeeding (for a
/// caller that memoises the reading of observations).
std::string scene_of(const std::string& prompt,
                     const std::function<bool(const std::string&)>& reads_as_world);

/// The instruction the prompt asks about: the last line labelled as one ("Instruction:", "Task:",
/// "Command:", "Goal:", "Request:", "Order:", "What to do:", "User:", case-insensitive; also with
/// "Your"/"The"/"New"/"Current" before the label), the text after the colon, or the next non-empty
/// line when nothing follows it. Examples come before the real instruction, so the last one
/// counts. Empty when there is none.
std::string instruction_of(const std::string& prompt);

/// The skills already listed for the instruction: the run of numbered lines "k. skill" after the
/// instruction line that ends the prompt (only the open line the answer continues, "k. ", and
/// blank lines or an open heading such as "Reasoning:" may follow it); numbered lines followed
/// by other text, or ending with done(), are an example. The built-in prompts' "Skill list:"
/// names the list.
std::vector<std::string> listed_skills(const std::string& prompt);

/// The answer form the prompt asks for, from what it shows: its examples and its description of
/// the output (EXECUTE blocks, "plan:"/"parallel:" groups, "Team:" lines, "# SubTask" lines,
/// "i -> j" edges, "robotX: skill" lines, numbered skill lines). `scoring` is true for a score
/// request, which asks for the next skill whatever the prompt shows.
AnswerForm answer_form(const std::string& prompt, bool scoring);

}  // namespace lipbench::llm::reference
