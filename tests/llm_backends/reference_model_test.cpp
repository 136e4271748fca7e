// Tests of the embedded reference model on hand-written prompts in the formats of the built-in
// planners: LiP-LLM's skill-list scoring (Algorithm 1) and dependency graph for each instruction
// group of Experiment 1 (G1 basic, G2 name change, G3 ambiguity, G4 add bowl), Environments B and
// C, the RoCo-style dialogue and the SMART-LLM-style decomposition and allocation; determinism and
// the seeded error channels.

#include "llm_backends/reference/reference_model.h"
#include "llm/token_counter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace lipbench::llm {
namespace {

const std::vector<std::string> kColours{"red", "blue", "yellow", "green"};

// --- Observation texts (docs/observation-format.md) -----------------------------------------

const std::string kLivingRoomTable =
    "- living room table (in the living room). Spots: top left corner, top right corner, bottom "
    "left corner, bottom right corner, middle, top side, bottom side, left side, right side, "
    "handover (handover).\n";

// An arm line; `colours` empty: any colour.
std::string arm(const std::string& name, const std::string& area, double x,
                const std::string& colours) {
  std::ostringstream line;
  line << "- " << name << ": robot arm at the " << area << ", base at (" << x
       << ", -0.55) m, reach 1.10 m. "
       << "It can grasp "
       << (colours.empty() ? "objects of any colour" : "only " + colours + " objects") << ".\n";
  return line.str();
}

// An object line reachable and graspable by the named arms.
std::string object(const std::string& name, const std::string& where, const std::string& arms) {
  return "- " + name + ": " + where + ". Reachable by " + arms + "; graspable by " + arms + ".\n";
}

// Environment A: two unconstrained arms and the given object lines.
std::string env_a(const std::string& objects, const std::string& robot1_colours = "",
                  const std::string& robot2_colours = "") {
  return "Environment A.\nAreas:\n" + kLivingRoomTable + "Robots:\n" +
         arm("robot1", "living room table", -0.35, robot1_colours) +
         arm("robot2", "living room table", 0.35, robot2_colours) + "Objects:\n" + objects;
}

// The four blocks of Environment A on the sides of the table: every corner and the middle free.
std::string blocks_on_sides() {
  return object("red block", "on living room table, left side", "robot1, robot2") +
         object("blue block", "on living room table, right side", "robot1, robot2") +
         object("yellow block", "on living room table, top side", "robot1, robot2") +
         object("green block", "on living room table, bottom side", "robot1, robot2");
}

// Environment B: A's table and arms, a shelf out of reach and a mobile robot; the green block is on
// the shelf.
std::string env_b() {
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
std::string env_c() {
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
std::string skill_list_prompt(const std::string& observation, const std::string& instruction,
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
std::string dependency_prompt(const std::string& observation, const std::string& instruction,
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
std::vector<std::string> skill_set(const std::vector<std::string>& objects,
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

const std::vector<std::string> kTableSpots{
    "top left corner", "top right corner", "bottom left corner", "bottom right corner", "middle",
    "top side",        "bottom side",      "left side",          "right side",          "handover"};

std::vector<std::string> four_blocks() {
  std::vector<std::string> out;
  for (const auto& c : kColours) out.push_back(c + " block");
  return out;
}

// Algorithm 1: scores the whole skill set each step and appends the best until done().
std::vector<std::string> skill_list(LanguageModel& model, const std::string& observation,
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

std::string generate(LanguageModel& model, const std::string& prompt, int sample = 0) {
  GenerateRequest r;
  r.prompt = prompt;
  r.max_tokens = 512;
  r.sample_index = sample;
  auto out = model.generate(r);
  EXPECT_TRUE(out.ok());
  return out ? out->texts.at(0) : "";
}

// The "i -> j" lines after "Dependencies:".
std::vector<std::string> dependency_lines(const std::string& answer) {
  std::vector<std::string> out;
  auto at = answer.find("Dependencies:\n");
  if (at == std::string::npos) return out;
  std::istringstream lines(answer.substr(at + 14));
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

class ReferenceModelTest : public ::testing::Test {
 protected:
  std::unique_ptr<LanguageModel> model = make_reference_model({});
};

using Skills = std::vector<std::string>;

// --- LiP-LLM: skill lists per instruction group ----------------------------------------------

TEST_F(ReferenceModelTest, G1BasicStackAndDifferentCorners) {
  const auto list = skill_list(
      *model, env_a(blocks_on_sides()),
      "Stack the blocks in the order of red, yellow on the middle, and put green block and "
      "blue block on the different corner of the table.",
      skill_set(four_blocks(), kTableSpots));
  ASSERT_EQ(list.size(), 4u) << ::testing::PrintToString(list);
  EXPECT_EQ(list[0], "pick_and_place(red block, middle)");
  EXPECT_EQ(list[1], "pick_and_place(yellow block, red block)");
  // Green and blue each on a corner, not the same one.
  std::set<std::string> corners;
  for (const std::string block : {"green block", "blue block"}) {
    const auto it = std::find_if(list.begin() + 2, list.end(), [&](const std::string& s) {
      return s.rfind("pick_and_place(" + block + ", ", 0) == 0;
    });
    ASSERT_NE(it, list.end()) << block;
    const std::string target = it->substr(17 + block.size(), it->size() - 18 - block.size());
    EXPECT_NE(target.find("corner"), std::string::npos) << *it;
    corners.insert(target);
  }
  EXPECT_EQ(corners.size(), 2u);
}

TEST_F(ReferenceModelTest, G1BasicTowerDescribedByLevels) {
  const auto list = skill_list(
      *model, env_a(blocks_on_sides()),
      "Build a tower in the middle of the table with the blue block at the bottom, then the "
      "red block, then the green block on top, and put the yellow block on the top right "
      "corner.",
      skill_set(four_blocks(), kTableSpots));
  EXPECT_EQ(list,
            (Skills{"pick_and_place(blue block, middle)", "pick_and_place(red block, blue block)",
                    "pick_and_place(green block, red block)",
                    "pick_and_place(yellow block, top right corner)"}));
}

TEST_F(ReferenceModelTest, G2NameChangeSynonyms) {
  const auto list = skill_list(
      *model, env_a(blocks_on_sides()),
      "Put green cube on the lower right edge, and stack cubes in order of red, blue on the "
      "upper right edge.",
      skill_set(four_blocks(), kTableSpots));
  EXPECT_EQ(list, (Skills{"pick_and_place(green block, bottom right corner)",
                          "pick_and_place(red block, top right corner)",
                          "pick_and_place(blue block, red block)"}));
}

TEST_F(ReferenceModelTest, G2NameChangeBoxesAndCentre) {
  const auto list = skill_list(
      *model, env_a(blocks_on_sides()),
      "Pile the yellow box onto the blue box, and set the red box at the centre of the table.",
      skill_set(four_blocks(), kTableSpots));
  EXPECT_EQ(list, (Skills{"pick_and_place(yellow block, blue block)",
                          "pick_and_place(red block, middle)"}));
}

TEST_F(ReferenceModelTest, G3AmbiguityColourDescriptionsAndOppositeCorner) {
  const auto list = skill_list(
      *model, env_a(blocks_on_sides()),
      "Put the block that is the color of the sky on the corner diagonally opposite the top "
      "left corner, and stack the block that is the color of a banana on it.",
      skill_set(four_blocks(), kTableSpots));
  EXPECT_EQ(list, (Skills{"pick_and_place(blue block, bottom right corner)",
                          "pick_and_place(yellow block, blue block)"}));
}

TEST_F(ReferenceModelTest, G3AmbiguityClockwiseAndCounterclockwise) {
  const auto candidates = skill_set(four_blocks(), kTableSpots);
  EXPECT_EQ(skill_list(*model, env_a(blocks_on_sides()),
                       "Put the blocks in the order of red, blue, yellow, and green clockwise "
                       "starting from the top "
                       "right corner.",
                       candidates),
            (Skills{"pick_and_place(red block, top right corner)",
                    "pick_and_place(blue block, bottom right corner)",
                    "pick_and_place(yellow block, bottom left corner)",
                    "pick_and_place(green block, top left corner)"}));
  EXPECT_EQ(skill_list(*model, env_a(blocks_on_sides()),
                       "Put the blocks in the order of green, yellow, blue, and red "
                       "counterclockwise starting from "
                       "the bottom left corner.",
                       candidates),
            (Skills{"pick_and_place(green block, bottom left corner)",
                    "pick_and_place(yellow block, bottom right corner)",
                    "pick_and_place(blue block, top right corner)",
                    "pick_and_place(red block, top left corner)"}));
}

TEST_F(ReferenceModelTest, G4AddBowlTwoBlocksInABowl) {
  const std::string objects =
      blocks_on_sides() + object("blue bowl", "on living room table, middle", "robot1, robot2");
  auto names = four_blocks();
  names.push_back("blue bowl");
  const auto list = skill_list(
      *model, env_a(objects),
      "Put the red block and the yellow block in the blue bowl, and put the green block on "
      "the top left corner.",
      skill_set(names, kTableSpots));
  EXPECT_EQ(list, (Skills{"pick_and_place(red block, blue bowl)",
                          "pick_and_place(yellow block, blue bowl)",
                          "pick_and_place(green block, top left corner)"}));
}

TEST_F(ReferenceModelTest, G4AddBowlMoveTheOnlyBowlThenFillIt) {
  const std::string objects =
      blocks_on_sides() +
      object("yellow bowl", "on living room table, top left corner", "robot1, robot2");
  auto names = four_blocks();
  names.push_back("yellow bowl");
  const auto list =
      skill_list(*model, env_a(objects),
                 "Put bowl to the middle, then put red, green, and blue block in the bowl.",
                 skill_set(names, kTableSpots));
  EXPECT_EQ(list,
            (Skills{"pick_and_place(yellow bowl, middle)", "pick_and_place(red block, yellow bowl)",
                    "pick_and_place(green block, yellow bowl)",
                    "pick_and_place(blue block, yellow bowl)"}));
}

TEST_F(ReferenceModelTest, BlockerIsMovedOutOfTheWayFirst) {
  // The middle is taken by the green block, which the instruction does not mention.
  const std::string objects =
      object("red block", "on living room table, left side", "robot1, robot2") +
      object("green block", "on living room table, middle", "robot1, robot2");
  const auto list = skill_list(*model, env_a(objects), "Put the red block on the middle.",
                               skill_set({"red block", "green block"}, kTableSpots));
  ASSERT_EQ(list.size(), 2u) << ::testing::PrintToString(list);
  EXPECT_EQ(list[0].rfind("pick_and_place(green block, ", 0), 0u) << list[0];
  EXPECT_EQ(list[1], "pick_and_place(red block, middle)");
}

TEST_F(ReferenceModelTest, EnvironmentBBringsTheShelfBlockFirst) {
  std::vector<std::string> spots = kTableSpots;
  for (const std::string s : {"shelf left", "shelf middle", "shelf right", "shelf bottom"})
    spots.push_back(s);
  const auto list =
      skill_list(*model, env_b(), "Put the green block on the middle.",
                 skill_set({"red block", "green block"}, spots, {"living room table", "shelf"}));
  EXPECT_EQ(list, (Skills{"transport(green block, living room table)",
                          "pick_and_place(green block, middle)"}));
}

TEST_F(ReferenceModelTest, EnvironmentCRoutesThroughHandoverAndMobileRobot) {
  const auto list = skill_list(
      *model, env_c(), "Put the green block on the top left corner of the living room table.",
      skill_set({"red block", "green block"}, kTableSpots,
                {"living room table", "kitchen counter"}));
  EXPECT_EQ(list, (Skills{"pick_and_place(green block, handover)",
                          "transport(green block, living room table)",
                          "pick_and_place(green block, top left corner)"}));
}

// --- LiP-LLM: scores ---------------------------------------------------------------------------

TEST_F(ReferenceModelTest, ScorePutsTheNextSkillFirstAndDoneAtTheEnd) {
  const std::string obs = env_a(blocks_on_sides());
  const std::string instruction =
      "Put the red block on the middle and the blue block on the top left corner.";
  const std::vector<std::string> candidates{"pick_and_place(blue block, top left corner)",
                                            "pick_and_place(red block, middle)",
                                            "pick_and_place(red block, top side)", "done()"};
  auto first = model->score({skill_list_prompt(obs, instruction, {}), candidates});
  ASSERT_TRUE(first.ok());
  ASSERT_EQ(first->logprobs.size(), 4u);
  EXPECT_GT(first->logprobs[1], first->logprobs[0]);
  EXPECT_GT(first->logprobs[1], first->logprobs[2]);
  EXPECT_GT(first->logprobs[1], first->logprobs[3]);
  // The near-miss (same object, other spot) is likelier than an unrelated skill.
  EXPECT_GT(first->logprobs[2], first->logprobs[3]);
  EXPECT_LT(first->logprobs[1], 0.0);
  EXPECT_EQ(first->candidate_tokens.size(), 4u);
  EXPECT_GT(first->stats.tokens_in, 0);
  EXPECT_EQ(first->stats.latency_source, LatencySource::modelled);
  // Made from a spec, the model takes the gpt-4 latency preset: t0 = 0.49 s plus the prompt.
  LanguageModelRegistry registry;
  register_reference_backend(registry);
  auto from_spec = registry.create(BackendSpec::parse("reference"));
  auto timed = from_spec->score({skill_list_prompt(obs, instruction, {}), candidates});
  ASSERT_TRUE(timed.ok());
  EXPECT_GT(timed->stats.latency_s, 0.49);
  EXPECT_EQ(timed->logprobs, first->logprobs);
  // Timed as the echo request a server receives: the prompt once per candidate, one t0.
  const std::int64_t prompt = count_tokens(skill_list_prompt(obs, instruction, {}));
  std::int64_t sent = 0;
  for (int tokens : timed->candidate_tokens) sent += prompt + tokens;
  EXPECT_EQ(timed->stats.tokens_in, sent);
  EXPECT_NEAR(timed->stats.latency_s, 0.49 + static_cast<double>(sent) / 10000.0, 1e-9);

  auto last = model->score({skill_list_prompt(obs, instruction,
                                              {"pick_and_place(red block, middle)",
                                               "pick_and_place(blue block, top left corner)"}),
                            candidates});
  ASSERT_TRUE(last.ok());
  EXPECT_EQ(std::max_element(last->logprobs.begin(), last->logprobs.end()) - last->logprobs.begin(),
            3);
}

TEST_F(ReferenceModelTest, ScoreReplansWhenTheListLeftItsPlan) {
  // The list so far put the blue block on the middle, where the instruction wants red: the model
  // goes on from the state that list leads to and first clears the middle again.
  const auto candidates = skill_set(four_blocks(), kTableSpots);
  const std::string obs = env_a(blocks_on_sides());
  auto scored = model->score({skill_list_prompt(obs, "Put the red block on the middle.",
                                                {"pick_and_place(blue block, middle)"}),
                              candidates});
  ASSERT_TRUE(scored.ok());
  const std::string best = candidates[static_cast<std::size_t>(
      std::max_element(scored->logprobs.begin(), scored->logprobs.end()) -
      scored->logprobs.begin())];
  EXPECT_EQ(best.rfind("pick_and_place(blue block, ", 0), 0u) << best;
  EXPECT_EQ(best.find("middle"), std::string::npos) << best;
  auto next = model->score({skill_list_prompt(obs, "Put the red block on the middle.",
                                              {"pick_and_place(blue block, middle)", best}),
                            candidates});
  ASSERT_TRUE(next.ok());
  EXPECT_EQ(
      candidates[static_cast<std::size_t>(
          std::max_element(next->logprobs.begin(), next->logprobs.end()) - next->logprobs.begin())],
      "pick_and_place(red block, middle)");
}

TEST_F(ReferenceModelTest, UnknownPromptGetsNoPreferredCandidate) {
  auto scored = model->score({"Tell me a story.\n", {"done()", "done()"}});
  ASSERT_TRUE(scored.ok());
  EXPECT_EQ(scored->logprobs[0], scored->logprobs[1]);
  EXPECT_LT(scored->logprobs[0], -4.0);
  EXPECT_EQ(generate(*model, "Tell me a story."),
            "I cannot tell from the prompt what it shows me (no environment description) or what "
            "form of answer it asks for.");
}

// --- Prompts by content: other wording, no built-in heading --------------------------------------

/// A prompt of a planner with its own wording and headings around the observation.
std::string own_wording(const std::string& observation, const std::string& form_example,
                        const std::string& instruction, const std::string& tail) {
  return "## Household robots\nYou coordinate the robots below.\n\n# What the robots see\n" +
         observation + "\n# How to answer\n" + form_example + "\n# Your job\nTask: " + instruction +
         "\n" + tail;
}

TEST_F(ReferenceModelTest, AScoredPromptOfOtherWordingGetsTheNextSkill) {
  const std::string prompt =
      own_wording(env_a(blocks_on_sides()),
                  "Answer with one skill, for example pick_and_place(red block, middle).",
                  "Put the green block on the top left corner and the red block on it.",
                  "Steps so far:\n1. pick_and_place(green block, top left corner)\n2. ");
  const std::vector<std::string> candidates{"pick_and_place(red block, green block)",
                                            "pick_and_place(red block, middle)", "done()"};
  auto scored = model->score({prompt, candidates});
  ASSERT_TRUE(scored.ok());
  EXPECT_GT(scored->logprobs[0], scored->logprobs[1]);
  EXPECT_GT(scored->logprobs[0], scored->logprobs[2]);
}

TEST_F(ReferenceModelTest, AGeneratedNumberedListOfOtherWordingIsTheWholePlan) {
  const std::string prompt =
      own_wording(env_a(blocks_on_sides()),
                  "Write the skills as a numbered list, for example\n1. "
                  "pick_and_place(red block, middle)\n2. done()",
                  "Stack the blue block on the red block in the middle.", "Plan:\n1. ");
  EXPECT_EQ(generate(*model, prompt),
            "pick_and_place(red block, middle)\n2. pick_and_place(blue block, red block)\n3. "
            "done()\n");
}

TEST_F(ReferenceModelTest, DependencyEdgesJointStepsAndPlansForPromptsOfOtherWording) {
  const std::string obs = env_a(blocks_on_sides());
  const std::string edges = generate(
      *model, own_wording(obs, "List edges such as\n1 -> 2\none per line.",
                          "Stack the blue block on the red block in the middle.",
                          "Skills:\n1. pick_and_place(red block, middle)\n2. pick_and_place(blue "
                          "block, red block)\n"));
  EXPECT_NE(edges.find("\n1 -> 2\n"), std::string::npos) << edges;
  const std::string step =
      generate(*model, own_wording(obs, "One line per robot, e.g.\nrobot1: stay()\nrobot2: stay()",
                                   "Put the red block on the middle.", ""));
  EXPECT_EQ(step, "robot1: pick_and_place(red block, middle)\nrobot2: stay()\n");
  const std::string plan =
      generate(*model, own_wording(obs, "Write\nplan:\n  parallel:\n    robot1: stay()\nend",
                                   "Put the red block on the middle.", ""));
  EXPECT_NE(plan.find("plan:\n  parallel:\n    robot1: pick_and_place(red block, middle)\nend"),
            std::string::npos)
      << plan;
  const std::string turn =
      generate(*model, own_wording(obs, "Finish with\nEXECUTE\nNAME robot1 ACTION stay()",
                                   "Put the red block on the middle.", ""));
  EXPECT_NE(turn.find("EXECUTE\nNAME robot1 ACTION pick_and_place(red block, middle)\nNAME "
                      "robot2 ACTION stay()"),
            std::string::npos)
      << turn;
}

TEST_F(ReferenceModelTest, AnUnreadInstructionInAPromptOfOtherWordingIsSaid) {
  const std::string step = generate(
      *model, own_wording(env_a(blocks_on_sides()), "One line per robot, e.g.\nrobot1: stay()",
                          "Put the purple block on the middle.", ""));
  EXPECT_EQ(step, "I do not understand 'purple block'\n");
}

// --- LiP-LLM: dependency graphs --------------------------------------------------------------

TEST_F(ReferenceModelTest, DependenciesOfAStackAChainOfBowlsAndIndependentSkills) {
  const std::string obs = env_a(blocks_on_sides());
  EXPECT_EQ(dependency_lines(generate(
                *model,
                dependency_prompt(
                    obs, "Stack the blocks in the order of red, yellow, green on the middle.",
                    {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)",
                     "pick_and_place(green block, yellow block)"}))),
            (Skills{"1 -> 2", "2 -> 3"}));
  EXPECT_EQ(dependency_lines(generate(
                *model, dependency_prompt(obs,
                                          "Put the red block on the middle and the blue block "
                                          "on the top left corner.",
                                          {"pick_and_place(red block, middle)",
                                           "pick_and_place(blue block, top left corner)"}))),
            (Skills{"none"}));
  const std::string bowl = env_a(
      blocks_on_sides() + object("green bowl", "on living room table, middle", "robot1, robot2"));
  EXPECT_EQ(dependency_lines(generate(
                *model, dependency_prompt(bowl, "Put the red and blue blocks in the green bowl.",
                                          {"pick_and_place(red block, green bowl)",
                                           "pick_and_place(blue block, green bowl)"}))),
            (Skills{"1 -> 2"}));
}

TEST_F(ReferenceModelTest, DependenciesOfATransportChain) {
  EXPECT_EQ(
      dependency_lines(generate(
          *model,
          dependency_prompt(
              env_c(), "Put the green block on the top left corner of the living room table.",
              {"pick_and_place(green block, handover)", "transport(green block, living room table)",
               "pick_and_place(green block, top left corner)"}))),
      (Skills{"1 -> 2", "2 -> 3"}));
}

// --- RoCo-style dialogue ------------------------------------------------------------------------

// One agent's turn: the system prompt with its private view and the user prompt with the dialogue
// (planners/roco/roco_planner.cpp), sent as chat messages.
// A dialogue turn in the structure of planners/roco/prompts/ (system message, then the turn).
GenerateRequest roco_turn(const std::string& agent, const std::string& view,
                          const std::string& instruction, const std::string& dialogue,
                          bool must_execute) {
  GenerateRequest r;
  r.messages = {
      {"system",
       "### RoCo dialogue\n[Action Options]\n1) pick_and_place(<object>, <target>)\n"
       "[Action Output Instruction]\nWrite EXECUTE and one line per robot.\n[Your Situation]\nYou "
       "are " +
           agent +
           ". You work with the others. You speak in the order robot1, robot2.\nInstruction: " +
           instruction + "\nAt the current round:\nEnvironment:\n" + view +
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

TEST_F(ReferenceModelTest, RocoFirstSpeakerIntroducesItselfAndProposes) {
  const std::string view = env_a(blocks_on_sides(), "red, blue, yellow");
  auto out =
      model->generate(roco_turn("robot1", view, "Put the red block on the middle.", "", false));
  ASSERT_TRUE(out.ok());
  const std::string& text = out->texts.at(0);
  EXPECT_EQ(text.rfind("I am robot1, a robot arm at the living room table; I can grasp only red, "
                       "blue, yellow objects.",
                       0),
            0u)
      << text;
  EXPECT_NE(text.find("pick_and_place(red block, middle)"), std::string::npos) << text;
  EXPECT_EQ(text.find("EXECUTE"), std::string::npos) << text;
}

TEST_F(ReferenceModelTest, RocoLastSpeakerExecutesWithinTheConstraints) {
  // C-style constraint: robot1 may not grasp green, so the green block goes to robot2.
  const std::string view = env_a(blocks_on_sides(), "red, blue, yellow", "red, green");
  const std::string dialogue =
      "[robot1]:\nI am robot1, a robot arm at the living room table; I can grasp only red, blue, "
      "yellow objects.\n";
  auto out = model->generate(
      roco_turn("robot2", view, "Put the green block on the middle.", dialogue, true));
  ASSERT_TRUE(out.ok());
  const std::string& text = out->texts.at(0);
  const auto at = text.find("\nEXECUTE\n");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_EQ(text.substr(at),
            "\nEXECUTE\nNAME robot1 ACTION stay()\nNAME robot2 ACTION pick_and_place(green block, "
            "middle)\n");
}

TEST_F(ReferenceModelTest, RocoSaysDoneWhenTheInstructionHoldsAlready) {
  const std::string view =
      env_a(object("red block", "on living room table, middle", "robot1, robot2"));
  auto out =
      model->generate(roco_turn("robot1", view, "Put the red block on the middle.", "", false));
  ASSERT_TRUE(out.ok());
  EXPECT_NE(out->texts.at(0).find("\nDONE"), std::string::npos) << out->texts.at(0);
}

TEST_F(ReferenceModelTest, RocoDialogueCarriesTheTaskAsFirstRead) {
  // "Swap" read in the first round's world; a later round, after the blue block moved away,
  // keeps that reading from the dialogue instead of swapping again in the new world.
  const std::string swap = "Swap the red block and the blue block.";
  auto first = model->generate(roco_turn("robot1", env_a(blocks_on_sides()), swap, "", false));
  ASSERT_TRUE(first.ok());
  const std::string stated =
      "Our task, as I read it: put the red block on the right side; put the blue block on the left "
      "side.";
  EXPECT_NE(first->texts.at(0).find("\n" + stated), std::string::npos) << first->texts.at(0);
  const std::string moved =
      env_a(object("red block", "on living room table, left side", "robot1, robot2") +
            object("blue block", "on living room table, top left corner", "robot1, robot2"));
  auto later = model->generate(
      roco_turn("robot1", moved, swap, "[robot2]:\nI am robot2.\n" + stated + "\n", false));
  ASSERT_TRUE(later.ok());
  EXPECT_NE(later->texts.at(0).find("pick_and_place(red block, right side)"), std::string::npos)
      << later->texts.at(0);
}

// --- SMART-LLM-style single shot --------------------------------------------------------------

std::string smart_prompt(const std::string& marker, const std::string& observation,
                         const std::string& instruction, const std::string& tail) {
  return marker +
         "\n[Purpose and description]\nYou work for a team of robots (robot1, "
         "robot2).\nEnvironment:\n" +
         observation +
         "[Rules]\n- Use the names exactly as written.\n[Task]\nInstruction: " + instruction +
         "\n" + tail;
}

TEST_F(ReferenceModelTest, SmartLlmDecompositionGroupsDependentSkills) {
  const std::string text =
      generate(*model, smart_prompt("### SMART-LLM task decomposition", env_a(blocks_on_sides()),
                                    "Stack the green block on the yellow block, and put the red "
                                    "block on the top left corner.",
                                    ""));
  EXPECT_EQ(text,
            "# SubTask 1: Stack the green block on the yellow block.\n"
            "Skills: pick_and_place(green block, yellow block)\n"
            "# SubTask 2: Put the red block on the top left corner.\n"
            "Skills: pick_and_place(red block, top left corner)\n");
  const std::string stack = generate(
      *model, smart_prompt("### SMART-LLM task decomposition", env_a(blocks_on_sides()),
                           "Stack the blocks in the order of red, yellow on the middle.", ""));
  EXPECT_EQ(stack,
            "# SubTask 1: Put the red block on the middle, then stack the yellow block on the red "
            "block.\n"
            "Skills: pick_and_place(red block, middle); pick_and_place(yellow block, red block)\n");
}

TEST_F(ReferenceModelTest, SmartLlmAllocationRespectsConstraintsAndDependencies) {
  const std::string obs = env_a(blocks_on_sides(), "red, blue, yellow", "red, green");
  const std::string text = generate(
      *model,
      smart_prompt("### SMART-LLM task allocation", obs, "Stack the green block on the red block.",
                   "Decomposition:\n# SubTask 1: Stack the green block on the red block.\n"
                   "Skills: pick_and_place(green block, red block)\nCoalition:\n"
                   "- pick_and_place(green block, red block): robot2\nPlan:"));
  EXPECT_EQ(text,
            "# 1 skill in 1 step.\nplan:\n  parallel:\n    robot2: pick_and_place(green block, red "
            "block)\nend\n");
  const std::string two = generate(
      *model,
      smart_prompt(
          "### SMART-LLM task allocation", obs, "Stack the yellow block on the red block.",
          "Decomposition:\n# SubTask 1: Put the red block on the middle, then stack the yellow "
          "block on the red block.\nSkills: pick_and_place(red block, middle); "
          "pick_and_place(yellow block, red block)\nCoalition:\nPlan:"));
  // The stack's levels run in consecutive steps; yellow only by robot1.
  EXPECT_EQ(
      two,
      "# 2 skills in 2 steps.\nplan:\n  parallel:\n    robot1: pick_and_place(red block, middle)\n"
      "  parallel:\n    robot1: pick_and_place(yellow block, red block)\nend\n");
}

// --- Determinism and error channels ------------------------------------------------------------

TEST_F(ReferenceModelTest, AnswersEndAtMaxTokensWithFinishReasonLengthLikeAServer) {
  const std::string prompt = dependency_prompt(
      env_a(blocks_on_sides()), "Stack the blocks in the order of red, yellow on the middle.",
      {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)"});
  GenerateRequest r;
  r.prompt = prompt;
  r.max_tokens = 512;
  auto full = model->generate(r);
  ASSERT_TRUE(full.ok());
  EXPECT_EQ(full->finish_reasons.at(0), "stop");
  ASSERT_GT(full->stats.tokens_out, 8);
  r.max_tokens = 8;
  auto cut = model->generate(r);
  ASSERT_TRUE(cut.ok());
  EXPECT_EQ(cut->finish_reasons.at(0), "length");
  EXPECT_EQ(cut->stats.tokens_out, 8);
  EXPECT_LE(count_tokens(cut->texts.at(0)), 8);
  EXPECT_EQ(full->texts.at(0).rfind(cut->texts.at(0), 0), 0u) << "the cut answer is a prefix";
}

TEST_F(ReferenceModelTest, SamePromptSameAnswerAcrossCallsAndInstances) {
  const std::string prompt = dependency_prompt(
      env_a(blocks_on_sides()), "Stack the blocks in the order of red, yellow on the middle.",
      {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)"});
  auto other = make_reference_model({});
  EXPECT_EQ(generate(*model, prompt), generate(*model, prompt));
  EXPECT_EQ(generate(*model, prompt), generate(*other, prompt));
  const ScoreRequest r{
      skill_list_prompt(env_a(blocks_on_sides()), "Put the red block on the middle.", {}),
      skill_set(four_blocks(), kTableSpots)};
  EXPECT_EQ(model->score(r)->logprobs, other->score(r)->logprobs);
}

TEST(ReferenceModelNoise, EdgeDropRemovesDependenciesDeterministically) {
  ReferenceOptions o;
  o.noise.edge_drop = 1.0;
  auto noisy = make_reference_model(o);
  const std::string prompt = dependency_prompt(
      env_a(blocks_on_sides()), "Stack the blocks in the order of red, yellow on the middle.",
      {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)"});
  EXPECT_EQ(dependency_lines(generate(*noisy, prompt)), (Skills{"none"}));
  EXPECT_EQ(noisy->identity().settings.at("edge_drop"), "1");
}

TEST(ReferenceModelNoise, NameNoiseCorruptsFreeTextReproducibly) {
  ReferenceOptions o;
  o.noise.name_noise = 1.0;
  o.noise.seed = 7;
  auto noisy = make_reference_model(o);
  auto again = make_reference_model(o);
  const GenerateRequest turn =
      roco_turn("robot1", env_a(blocks_on_sides()), "Put the red block on the middle.", "", false);
  auto a = noisy->generate(turn);
  auto b = again->generate(turn);
  ASSERT_TRUE(a.ok());
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->texts, b->texts);
  EXPECT_EQ(a->texts.at(0).find("red block"), std::string::npos) << a->texts.at(0);
  auto clean = make_reference_model({})->generate(turn);
  EXPECT_NE(clean->texts.at(0).find("red block"), std::string::npos);
}

TEST(ReferenceModelNoise, ContainmentMisreadingTakesTheBlockElsewhereThanIntoTheBowl) {
  ReferenceOptions o;
  o.noise.containment_misread = 1.0;
  auto noisy = make_reference_model(o);
  const std::string world = env_a(
      blocks_on_sides() + object("blue bowl", "on living room table, middle", "robot1, robot2"));
  const GenerateRequest turn =
      roco_turn("robot1", world, "Put the red block in the blue bowl.", "", false);
  auto clean = make_reference_model({})->generate(turn);
  auto misread = noisy->generate(turn);
  ASSERT_TRUE(clean.ok() && misread.ok());
  const std::string into_bowl = "pick_and_place(red block, blue bowl)";
  EXPECT_NE(clean->texts.at(0).find(into_bowl), std::string::npos) << clean->texts.at(0);
  EXPECT_EQ(misread->texts.at(0).find(into_bowl), std::string::npos) << misread->texts.at(0);
  EXPECT_NE(misread->texts.at(0).find("pick_and_place(red block, "), std::string::npos)
      << misread->texts.at(0);
}

TEST(ReferenceModelNoise, TransferSlipReachesEveryAnswerThatPlansATransfer) {
  ReferenceOptions o;
  o.noise.transfer_slip = 1.0;
  auto noisy = make_reference_model(o);
  auto clean = make_reference_model({});
  const std::string carry = "Put the green block on the top left corner of the living room table.";
  const auto candidates = skill_set({"red block", "green block"}, kTableSpots,
                                    {"living room table", "kitchen counter"});
  // The scored skill list: the model prefers the transfer slipped.
  const Skills route{"pick_and_place(green block, handover)",
                     "transport(green block, living room table)",
                     "pick_and_place(green block, top left corner)"};
  EXPECT_EQ(skill_list(*clean, env_c(), carry, candidates), route);
  EXPECT_NE(skill_list(*noisy, env_c(), carry, candidates), route);
  // A transfer without a loading step (from Environment B's shelf, where the mobile robot picks
  // the object up itself) slips too.
  std::vector<std::string> spots = kTableSpots;
  for (const std::string spot : {"shelf left", "shelf middle", "shelf right", "shelf bottom"})
    spots.push_back(spot);
  const auto shelf_candidates =
      skill_set({"red block", "green block"}, spots, {"living room table", "shelf"});
  const std::string bring = "Put the green block on the middle.";
  EXPECT_EQ(
      skill_list(*clean, env_b(), bring, shelf_candidates),
      (Skills{"transport(green block, living room table)", "pick_and_place(green block, middle)"}));
  EXPECT_NE(skill_list(*noisy, env_b(), bring, shelf_candidates),
            skill_list(*clean, env_b(), bring, shelf_candidates));
  // The dependency graph: the transfer's steps are left unordered.
  EXPECT_EQ(dependency_lines(generate(*noisy, dependency_prompt(env_c(), carry, route))),
            (Skills{"none"}));
  // A free-text plan (SMART-LLM's decomposition) writes the slipped transfer.
  const std::string decomposition =
      smart_prompt("### SMART-LLM task decomposition", env_c(), carry, "");
  EXPECT_NE(generate(*noisy, decomposition), generate(*clean, decomposition));
  // An answer that plans no transfer is the noiseless model's.
  const std::string local =
      smart_prompt("### SMART-LLM task decomposition", env_a(blocks_on_sides()),
                   "Put the red block on the middle.", "");
  EXPECT_EQ(generate(*noisy, local), generate(*clean, local));
}

TEST(ReferenceModelNoise, ScoreTemperatureDrawsAnewPerRepeatAndAlikeWithinOne) {
  ReferenceOptions o;
  o.noise.score_temperature = 2.0;
  o.noise.seed = 3;
  auto noisy = make_reference_model(o);
  ScoreRequest r{
      skill_list_prompt(env_a(blocks_on_sides()), "Put the red block on the middle.", {}),
      skill_set(four_blocks(), kTableSpots)};
  auto first = noisy->score(r);
  auto again = noisy->score(r);
  r.sample_index = kRepeatSampleStride;  // the next repeat of an experiment
  auto repeat = noisy->score(r);
  ASSERT_TRUE(first.ok() && again.ok() && repeat.ok());
  EXPECT_EQ(first->logprobs, again->logprobs);
  EXPECT_NE(first->logprobs, repeat->logprobs);
  // The noiseless model scores every repeat alike.
  auto clean = make_reference_model({});
  auto plain = clean->score(r);
  r.sample_index = 0;
  EXPECT_EQ(plain->logprobs, clean->score(r)->logprobs);
}

}  // namespace
}  // namespace lipbench::llm
