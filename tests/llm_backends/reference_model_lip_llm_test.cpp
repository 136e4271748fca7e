// Tests of the reference model's answers to LiP-LLM's prompts: skill lists by scoring for each
// instruction group of Experiment 1 (G1 basic, G2 name change, G3 ambiguity, G4 add bowl) and
// Environments B and C, the scores themselves, and the dependency graph.

#include "tests/llm_backends/reference_model_prompts.h"

#include <set>

namespace lipbench::llm {
namespace {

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

}  // namespace
}  // namespace lipbench::llm
