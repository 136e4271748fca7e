// Every prompt template, rendered, ends exactly as docs/planners.md ("Prompt endings") says.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "harness/skill.h"
#include "planners/lip_llm/prompts.h"
#include "planners/smart_llm/prompts.h"

namespace lipbench {
namespace {

constexpr const char* kInstruction = "Put the red block in the blue bowl.";

// template path -> documented ending, from the table of docs/planners.md.
std::map<std::string, std::string> documented_endings() {
  std::ifstream doc(std::string(LIPBENCH_SOURCE_DIR) + "/docs/planners.md");
  EXPECT_TRUE(doc) << "docs/planners.md cannot be read";
  const std::regex row(R"(^\| `([a-z_/]+\.txt)` \| `([^`]*)` \|$)");
  std::map<std::string, std::string> out;
  for (std::string line; std::getline(doc, line);) {
    std::smatch m;
    if (std::regex_match(line, m, row)) out[m[1]] = m[2];
  }
  return out;
}

// The documented ending as a regular expression anchored at the end of the prompt.
std::regex ending_pattern(const std::string& documented) {
  std::string pattern;
  for (std::size_t i = 0; i < documented.size(); ++i) {
    if (documented.compare(i, 2, "\\n") == 0) {
      pattern += "\\n";
      ++i;
    } else if (documented.compare(i, 3, "<k>") == 0) {
      pattern += "[0-9]+";
      i += 2;
    } else if (documented.compare(i, 13, "<instruction>") == 0) {
      pattern += std::regex_replace(std::string(kInstruction), std::regex(R"([.^$|()\[\]{}*+?\\])"),
                                    R"(\$&)");
      i += 12;
    } else if (std::string(".^$|()[]{}*+?\\").find(documented[i]) != std::string::npos) {
      pattern += std::string("\\") + documented[i];
    } else {
      pattern += documented[i];
    }
  }
  return std::regex(pattern + "$");
}

std::string last_characters(const std::string& text) {
  return text.size() > 40 ? text.substr(text.size() - 40) : text;
}

TEST(PromptEndings, EveryTemplateEndsAsDocumented) {
  const std::vector<Skill> skills = {Skill::pick_and_place("red block", "blue bowl")};
  const std::map<std::string, std::string> rendered = {
      {"lip_llm/prompts/skill_list.txt",
       lip_llm::fill_template(lip_llm::skill_list_template(),
                              {{"robot_count", "2"},
                               {"observation", "Robots: alice (arm)"},
                               {"instruction", kInstruction},
                               {"skills", lip_llm::numbered_skills(skills, true)}})},
      {"lip_llm/prompts/dependencies.txt",
       lip_llm::fill_template(lip_llm::dependency_template(),
                              {{"robot_count", "2"},
                               {"observation", "Robots: alice (arm)"},
                               {"instruction", kInstruction},
                               {"skills", lip_llm::numbered_skills(skills, false)},
                               {"regeneration", ""}})},
  };
  std::map<std::string, std::string> all = rendered;
  const std::vector<std::pair<std::string, std::string>> values = {
      {"robots", "alice, bob"},
      {"observation", "Robots: alice (arm)"},
      {"instruction", kInstruction},
      {"decomposition", "# SubTask 1: Put the red block in the blue bowl."},
      {"coalition", "Team: alice"}};
  all["smart_llm/prompts/decomposition.txt"] =
      smart_llm::fill_prompt(smart_llm::decomposition_template(), values);
  all["smart_llm/prompts/coalition.txt"] =
      smart_llm::fill_prompt(smart_llm::coalition_template(), values);
  all["smart_llm/prompts/allocation.txt"] =
      smart_llm::fill_prompt(smart_llm::allocation_template(), values);

  const auto documented = documented_endings();
  for (const auto& [path, prompt] : all) {
    const auto doc = documented.find(path);
    ASSERT_NE(doc, documented.end()) << path << " has no row in docs/planners.md, Prompt endings";
    EXPECT_TRUE(std::regex_search(prompt, ending_pattern(doc->second)))
        << path << " ends with \"" << last_characters(prompt) << "\", documented: " << doc->second;
  }
  EXPECT_EQ(documented.size(), all.size()) << "a documented template is not rendered here";
}

TEST(PromptEndings, SkillListPromptEndsWithTheOpenItemAndNoNewline) {
  const std::string prompt = lip_llm::fill_template(
      lip_llm::skill_list_template(), {{"robot_count", "1"},
                                       {"observation", "Robots: alice (arm)"},
                                       {"instruction", kInstruction},
                                       {"skills", lip_llm::numbered_skills({}, true)}});
  ASSERT_GE(prompt.size(), 4u);
  EXPECT_EQ(prompt.substr(prompt.size() - 4), "\n1. ");
}

}  // namespace
}  // namespace lipbench
