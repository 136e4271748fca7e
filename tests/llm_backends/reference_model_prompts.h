// Shared helpers of the reference model's tests: observation texts of Environments A-C
// (docs/observation-format.md), prompts in the built-in planners' formats, Algorithm 1's skill
// list by scoring, and the fixture with the noiseless model.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "llm/token_counter.h"
#include "llm_backends/reference/reference_model.h"

namespace lipbench::llm {

inline const std::vector<std::string> kColours{"red", "blue", "yellow", "green"};

// --- Observation texts (docs/observation-format.md) -----------------------------------------

inline const std::string kLivingRoomTable =
    "- living room table (in the living room). Spots: top left corner, top right corner, bottom "
    "left corner, bottom right corner, middle, top side, bottom side, left side, right side, "
    "handover (handover).\n";

// An arm line; `colours` empty: any colour.
inline std::string arm(const std::string& name, const std::string& area, double x,
                       const std::string& colours) {
  std::ostringstream line;
  line << "- " << name << ": robot arm at the " << area << ", base at (" << x
       << ", -0.55) m, reach 1.10 m. "
       << "It can grasp "
       << (colours.empty() ? "objects of any colour" : "only " + colours + " objects") << ".\n";
  return line.str();
}

// An object line reachable and graspable by the named arms.
inline std::string object(const std::string& name, const std::string& where,
                          const std::string& arms) {
  return "- " + name + ": " + where + ". Reachable by " + arms + "; graspable by " + arms + ".\n";
}

// Environment A: two unconstrained arms and the given object lines.
inline std::string env_a(const std::string& objects, const std::string& robot1_colours = "",
                         const std::string& robot2_colours = "") {
  return "Environment A.\nAreas:\n" + kLivingRoomTable + "Robots:\n" +
         arm("robot1", "living room table", -0.35, robot1_colours) +
         arm("robot2", "living room table", 0.35, robot2_colours) + "Objects:\n" + objects;
}

// The four blocks of Environment A on the sides of the table: every corner and the middle free.
inline std::string blocks_on_sides() {
  return object("red block", "on living room table, left side", "robot1, robot2") +
         object("blue block", "on living room table, right side", "robot1, robot2") +
         object("yellow block", "on living room table, top side", "robot1, robot2") +
         object("green block", "on living room table, bottom side", "robot1, robot2");
}

// Environment B: A's table and arms, a shelf out of reach and a mobile robot; the green block is on
// the shelf.
inline std::string env_b() {
  return "Environment B.\nAreas:\n" + kLivingRoomTable +
         "- shelf (in the living room). Spots: shelf left (handover), shelf middle (handover), "
         "shelf right (handover), shelf bottom (handover).\n"
         "Robots:\n" +
         arm("robot1", "living room table", -0.35, "") +
         arm("robot2", "living room table", 0.35, "") +
         "- mobile1: mobile robot at the living room table, carries up to 2 objects, carrying "
         "nothing. It moves "
         "objects between areas' handover spots.\n"
         "Objects:\n" +
         object("red block", "on living room table, left side", "robot1, robot2") +
         "- green block: on shelf, shelf left. No arm can reach it; a mobile robot must bring "
         "it.\n";
}

// Environment C: the living room table with two arms, the kitchen counter with robot3, two mobile
// robots; the green block is on the kitchen counter.
inline std::string env_c() {
  return "Environment C.\nAreas:\n" + kLivingRoomTable +
         "- kitchen counter (in the kitchen). Spots: top left corner, top right corner, bottom "
         "left corner, "
         "bottom right corner, middle, handover (handover).\n"
         "Robots:\n" +
         arm("robot1", "living room table", -0.35, "") +
         arm("robot2", "living room table", 0.35, "") + arm("robot3", "kitchen counter", 6.0, "") +
         "- mobile1: mobile robot at the living room table, carries up to 2 objects, carrying "
         "nothing. It moves "
         "objects between areas' handover spots.\n"
         "- mobile2: mobile robot at the kitchen counter, carries up to 2 objects, carrying "
         "nothing. It moves "
         "objects between areas' handover spots.\n"
         "Objects:\n" +
         object("red block", "on living room table, left side", "robot1, robot2") +
         object("green block", "on kitchen counter, middle", "robot3");
}

// --- Prompts in the planners' formats ---------------------------------------------------------

// LiP-LLM's skill-list prompt (planners/lip_llm/prompts/skill_list.txt, shortened), with the
// skills chosen so far and the open line Algorithm 1 scores candidates for.
inline std::string skill_list_prompt(const std::string& observation, const std::string& instruction,
                                     const std::vector<std::string>& chosen) {
  std::string p =
      "### LiP-LLM skill list generation\n[Purpose and description]\nYou plan for a team of "
      "robots.\n"
      "Environment:\n" +
      observation +
      "[Rules]\n- Use only skills of the skill set.\n[Examples]\n"
      "Instruction: Put the red block on the middle.\nSkill list:\n1. pick_and_place(red block, "
      "middle)\n"
      "2. done()\n\nInstruction: " +
      instruction + "\nSkill list:\n";
  for (std::size_t i = 0; i < chosen.size(); ++i)
    p += std::to_string(i + 1) + ". " + chosen[i] + "\n";
  return p + std::to_string(chosen.size() + 1) + ". ";
}

// LiP-LLM's dependency prompt (planners/lip_llm/prompts/dependencies.txt, shortened).
inline std::string dependency_prompt(const std::string& observation, const std::string& instruction,
                                     const std::vector<std::string>& skills) {
  std::string p =
      "### LiP-LLM dependency graph generation\n[Purpose and description]\nYou analyse a skill "
      "list.\n"
      "Environment:\n" +
      observation +
      "[Rules]\n- List every dependency as \"i -> j\".\n[Examples]\nInstruction: " + instruction +
      "\nSkill list:\n";
  for (std::size_t i = 0; i < skills.size(); ++i)
    p += std::to_string(i + 1) + ". " + skills[i] + "\n";
  return p + "Reasoning:";
}

// The skill set Π of a world: every pick_and_place of a listed object on a spot or another object,
// transports to the areas, stay() and done().
inline std::vector<std::string> skill_set(const std::vector<std::string>& objects,
                                          const std::vector<std::string>& spots,
                                          const std::vector<std::string>& areas = {}) {
  std::vector<std::string> out;
  for (const auto& o : objects) {
    for (const auto& s : spots) out.push_back("pick_and_place(" + o + ", " + s + ")");
    for (const auto& t : objects) {
      if (t != o) out.push_back("pick_and_place(" + o + ", " + t + ")");
    }
    for (const auto& a : areas) out.push_back("transport(" + o + ", " + a + ")");
  }
  out.push_back("stay()");
  out.push_back("done()");
  return out;
}

inline const std::vector<std::string> kTableSpots{
    "top left corner", "top right corner", "bottom left corner", "bottom right corner", "middle",
    "top side",        "bottom side",      "left side",          "right side",          "handover"};

inline std::vector<std::string> four_blocks() {
  std::vector<std::string> out;
  for (const auto& c : kColours) out.push_back(c + " block");
  return out;
}

// Algorithm 1: scores the whole skill set each step and appends the best until done().
inline std::vector<std::string> skill_list(LanguageModel& model, const std::string& observation,
                                           const std::string& instruction,
                                           const std::vector<std::string>& candidates) {
  std::vector<std::string> chosen;
  for (int step = 0; step < 12; ++step) {
    auto scored = model.score({skill_list_prompt(observation, instruction, chosen), candidates});
    EXPECT_TRUE(scored.ok());
    if (!scored) break;
    const auto best = std::max_element(scored->logprobs.begin(), scored->logprobs.end()) -
                      scored->logprobs.begin();
    if (candidates[static_cast<std::size_t>(best)] == "done()") break;
    chosen.push_back(candidates[static_cast<std::size_t>(best)]);
  }
  return chosen;
}

// A SMART-LLM-style prompt (planners/smart_llm/prompts/, shortened) of the format `marker`.
inline std::string smart_prompt(const std::string& marker, const std::string& observation,
                                const std::string& instruction, const std::string& tail) {
  return marker +
         "\n[Purpose and description]\nYou work for a team of robots (robot1, "
         "robot2).\nEnvironment:\n" +
         observation +
         "[Rules]\n- Use the names exactly as written.\n[Task]\nInstruction: " + instruction +
         "\n" + tail;
}

inline std::string generate(LanguageModel& model, const std::string& prompt, int sample = 0) {
  GenerateRequest r;
  r.prompt = prompt;
  r.max_tokens = 512;
  r.sample_index = sample;
  auto out = model.generate(r);
  EXPECT_TRUE(out.ok());
  return out ? out->texts.at(0) : "";
}

// The first answer to a request (a chat turn), "" after a failure.
inline std::string generate(LanguageModel& model, const GenerateRequest& request) {
  auto out = model.generate(request);
  EXPECT_TRUE(out.ok());
  return out ? out->texts.at(0) : "";
}

// The "i -> j" lines after "Dependencies:".
inline std::vector<std::string> dependency_lines(const std::string& answer) {
  std::vector<std::string> out;
  auto at = answer.find("Dependencies:\n");
  if (at == std::string::npos) return out;
  std::istringstream lines(answer.substr(at + 14));
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

/// The environment feedback of a RoCo round in which every robot of `robots` stayed.
inline std::string all_stayed_feedback(const std::vector<std::string>& robots) {
  std::string text = "[Environment Feedback]\nThe plan below is not feasible:\n";
  for (const auto& robot : robots) text += "NAME " + robot + " ACTION stay()\n";
  return text +
         "Reasons:\nYou cannot all stay: the task is not complete, at least one robot must act.\n";
}

// One agent's turn: the system prompt with its private view and the user prompt with the dialogue
// (planners/roco/roco_planner.cpp), sent as chat messages.
// A dialogue turn in the structure of planners/roco/prompts/ (system message, then the turn).
inline GenerateRequest roco_turn(const std::string& agent, const std::string& view,
                                 const std::string& instruction, const std::string& dialogue,
                                 bool must_execute,
                                 const std::string& speaking_order = "robot1, robot2") {
  GenerateRequest r;
  r.messages = {
      {"system",
       "### RoCo dialogue\n[Action Options]\n1) pick_and_place(<object>, <target>)\n"
       "[Action Output Instruction]\nWrite EXECUTE and one line per robot.\n[Your Situation]\nYou "
       "are " +
           agent + ". You work with the others. You speak in the order " + speaking_order +
           ".\nInstruction: " + instruction + "\nAt the current round:\nEnvironment:\n" + view +
           "[Response Instruction]\nPropose one action.\n" +
           (dialogue.empty() ? "" : "[Current Chat]\n" + dialogue)},
      {"user",
       must_execute
           ? "You are " + agent +
                 ", this is the last call: end your response with EXECUTE.\nYour response is:\n"
           : "You are " + agent + ", your response is:\n"}};
  r.max_tokens = 512;
  return r;
}

// `turn` with `feedback` (an [Environment Feedback] block) written before its [Current Chat], where
// RoCo's planner puts the previous round's feedback; the turn must have a chat.
inline void add_feedback_before_chat(GenerateRequest& turn, const std::string& feedback) {
  std::string& system = turn.messages.at(0).content;
  system.insert(system.find("[Current Chat]"), feedback);
}

// The feasibility check's answer to a round that placed on an occupied spot, as RoCo's planner
// writes it into the next prompt (planners/roco/roco_planner.cpp).
inline std::string occupied_feedback(const std::string& action, const std::string& reason) {
  return "[Environment Feedback]\nThe plan below is not feasible:\nNAME robot1 ACTION " + action +
         "\nNAME robot2 ACTION stay()\nReasons:\n" + reason + "\n";
}

class ReferenceModelTest : public ::testing::Test {
 protected:
  std::unique_ptr<LanguageModel> model = make_reference_model({});
};

using Skills = std::vector<std::string>;

}  // namespace lipbench::llm
