// Tests of the reference model's determinism, its answers' length limit like a server's, and
// the seeded error channels (docs/reference-model.md, "Error channels").

#include <memory>
#include <set>
#include <string_view>
#include <utility>

#include "llm_backends/reference/error_channels.h"
#include "tests/llm_backends/reference_model_prompts.h"

namespace lipbench::llm {
namespace {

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

TEST(ReferenceModelNoise, ATaskStatedInTheDialogueIsTakenAsWrittenNotMisreadAgain) {
  // Every containment of an instruction is misread; robot1's statement of its reading is the
  // model's own canonical wording, which the next speaker takes up as written.
  ReferenceOptions o;
  o.noise.containment_misread = 1.0;
  auto noisy = make_reference_model(o);
  const std::string world = env_a(
      blocks_on_sides() + object("blue bowl", "on living room table, middle", "robot1, robot2"));
  const std::string statement =
      "[robot1]:\nI am robot1, a robot arm at the living room table; I can grasp objects of any "
      "colour. I do not see how we can make progress in this round.\nOur task, as I read it: put "
      "the red block in the blue bowl.\n";
  auto reply = noisy->generate(
      roco_turn("robot2", world, "Put the red block in the blue bowl.", statement, true));
  ASSERT_TRUE(reply.ok());
  EXPECT_NE(reply->texts.at(0).find("ACTION pick_and_place(red block, blue bowl)"),
            std::string::npos)
      << reply->texts.at(0);
}

// Environment A with two arms that grasp only red objects, the blocks on the sides and a blue bowl
// in the middle; the instruction of the second-reading tests.
std::string red_arms_and_a_blue_bowl() {
  return env_a(
      blocks_on_sides() + object("blue bowl", "on living room table, middle", "robot1, robot2"),
      "red", "red");
}
constexpr char kIntoTheBowl[] = "Put the red block in the blue bowl.";

// robot2's turn after robot1 stated a task (moving the blue block, which neither arm may grasp)
// that led nowhere, told that the team cannot all stay: the turn that reads the instruction again.
GenerateRequest turn_after_a_reading_that_led_nowhere() {
  const std::string stated =
      "[robot1]:\nI am robot1, a robot arm at the living room table; I can grasp only red "
      "objects. I do not see how we can make progress in this round.\nOur task, as I read it: "
      "put the blue block on the top left corner.\n";
  GenerateRequest turn =
      roco_turn("robot2", red_arms_and_a_blue_bowl(), kIntoTheBowl, stated, true);
  add_feedback_before_chat(turn, all_stayed_feedback({"robot1", "robot2"}));
  return turn;
}

TEST(ReferenceModelNoise, ReadingTheInstructionAgainCanMisreadItAgain) {
  // The stated task led nowhere and the team stayed. Told so, the speaker reads the instruction
  // again; with every containment misread, the second reading misreads it too (its own draws),
  // for every seed: the red block goes elsewhere than into the bowl, and that reading is stated.
  const GenerateRequest turn = turn_after_a_reading_that_led_nowhere();
  const std::string into_bowl = "ACTION pick_and_place(red block, blue bowl)";
  const std::string clean = generate(*make_reference_model({}), turn);
  EXPECT_NE(clean.find(into_bowl), std::string::npos) << clean;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    ReferenceOptions o;
    o.noise.containment_misread = 1.0;
    o.noise.seed = seed;
    const std::string reply = generate(*make_reference_model(o), turn);
    EXPECT_EQ(reply.find(into_bowl), std::string::npos) << "seed " << seed << ":\n" << reply;
    EXPECT_NE(reply.find("ACTION pick_and_place(red block, "), std::string::npos)
        << "seed " << seed << ":\n"
        << reply;
    EXPECT_NE(reply.find("\nOur task, as I read it: put the red block "), std::string::npos)
        << "seed " << seed << ":\n"
        << reply;
  }
}

TEST(ReferenceModelNoise, TheSecondReadingDrawsApartFromTheFirst) {
  // At a containment-misread rate of one half, a speaker's first reading (no statement yet) and
  // a second reading (the stated task led nowhere and the team stayed) of the same instruction
  // misread for different seeds: the second reading's draws are its own, not the first's again.
  const GenerateRequest second = turn_after_a_reading_that_led_nowhere();
  const GenerateRequest first =
      roco_turn("robot2", red_arms_and_a_blue_bowl(), kIntoTheBowl, "", true);
  const std::string read_right = "\nOur task, as I read it: put the red block in the blue bowl.";
  int first_misread = 0, second_misread = 0, differ = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    ReferenceOptions o;
    o.noise.containment_misread = 0.5;
    o.noise.seed = seed;
    const auto model = make_reference_model(o);
    const bool first_wrong = generate(*model, first).find(read_right) == std::string::npos;
    const bool second_wrong = generate(*model, second).find(read_right) == std::string::npos;
    first_misread += first_wrong;
    second_misread += second_wrong;
    differ += first_wrong != second_wrong;
  }
  EXPECT_GT(first_misread, 0);
  EXPECT_GT(second_misread, 0);
  EXPECT_GT(differ, 0) << first_misread << " first and " << second_misread
                       << " second readings misread, always for the same seeds";
}

TEST(ReferenceModelNoise, FeedbackThatNobodyActedMakesTheSpeakerPlanItsTransfersRight) {
  // Every transfer slips: the green block's transport from the shelf or its unloading is left
  // out. Without its transport, nobody can do the plan's first step. Told that the team cannot
  // all stay, the speaker plans the transfer right and the mobile robot brings the block.
  const std::string feedback = all_stayed_feedback({"robot1", "robot2", "mobile1"});
  const std::string carried = "mobile1 does transport(green block, living room table)";
  int stuck = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    ReferenceOptions o;
    o.noise.transfer_slip = 1.0;
    o.noise.seed = seed;
    auto model = make_reference_model(o);
    GenerateRequest turn = roco_turn("robot1", env_b(), "Put the green block on the middle.", "",
                                     false, "robot1, robot2, mobile1");
    auto& system = turn.messages.at(0).content;
    auto before = model->generate(turn);
    system += feedback;
    auto after = model->generate(turn);
    ASSERT_TRUE(before.ok() && after.ok());
    if (before->texts.at(0).find(carried) == std::string::npos) ++stuck;
    EXPECT_NE(after->texts.at(0).find(carried), std::string::npos) << "seed " << seed << ":\n"
                                                                   << after->texts.at(0);
  }
  EXPECT_GT(stuck, 0) << "no seed left the transport out";
}

TEST(ReferenceModelNoise, ANameTheEnvironmentDoesNotKnowIsNotCopiedFromTheInstructionAgain) {
  // Every name is written in the instruction's words ("red cube") until the feedback says the
  // environment has no such object; then the speaker writes the world's names.
  ReferenceOptions o;
  o.noise.name_copy = 1.0;
  auto noisy = make_reference_model(o);
  GenerateRequest turn =
      roco_turn("robot2", env_a(blocks_on_sides()), "Put the red cube on the middle.", "", true);
  auto before = noisy->generate(turn);
  turn.messages.at(0).content +=
      "[Environment Feedback]\nThis previous response from [robot2] failed to parse: 'EXECUTE'\n"
      "Action of robot1: Object red cube does not exist\nRe-format it to follow [Action Output "
      "Instruction] strictly.\n";
  auto after = noisy->generate(turn);
  ASSERT_TRUE(before.ok() && after.ok());
  EXPECT_NE(before->texts.at(0).find("ACTION pick_and_place(red cube, middle)"), std::string::npos)
      << before->texts.at(0);
  EXPECT_EQ(after->texts.at(0).find("cube"), std::string::npos) << after->texts.at(0);
  EXPECT_NE(after->texts.at(0).find("ACTION pick_and_place(red block, middle)"), std::string::npos)
      << after->texts.at(0);
}

TEST(ReferenceModelNoise, FeedbackThatAnObjectIsNotLoadableCorrectsItsRememberedPlace) {
  // With location_noise 1 the green block is remembered on another free spot of the kitchen
  // counter, for some seeds its handover spot: the speaker then has mobile1 carry it at once.
  // Told that it is not on a handover spot, the speaker believes the observation and has robot3
  // load it first.
  const std::string feedback =
      "[Environment Feedback]\nThe plan below is not feasible:\nNAME mobile1 ACTION "
      "transport(green block, living room table)\nReasons:\nmobile1: green block is not on a "
      "handover spot or on mobile1's tray\n";
  const std::string carried = "mobile1 does transport(green block, living room table)";
  const std::string loaded = "robot3 does pick_and_place(green block, handover)";
  int misremembered = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    ReferenceOptions o;
    o.noise.location_noise = 1.0;
    o.noise.seed = seed;
    auto model = make_reference_model(o);
    GenerateRequest turn = roco_turn(
        "robot3", env_c(), "Put the green block on the right side of the living room table.", "",
        false, "robot1, robot2, robot3, mobile1, mobile2");
    auto& system = turn.messages.at(0).content;
    auto before = model->generate(turn);
    ASSERT_TRUE(before.ok());
    if (before->texts.at(0).find(carried) == std::string::npos) continue;
    ++misremembered;
    system += feedback;
    auto after = model->generate(turn);
    ASSERT_TRUE(after.ok());
    EXPECT_EQ(after->texts.at(0).find(carried), std::string::npos) << "seed " << seed << ":\n"
                                                                   << after->texts.at(0);
    EXPECT_NE(after->texts.at(0).find(loaded), std::string::npos) << "seed " << seed << ":\n"
                                                                  << after->texts.at(0);
  }
  EXPECT_GT(misremembered, 0) << "no seed remembered the block on the handover spot";
}

TEST(ReferenceModelNoise, FeedbackThatAnObjectIsNotLoadableLeavesNoSpotBelievedToHoldTwo) {
  // The kitchen counter has three spots, and robot3 grasps only yellow objects. With
  // location_noise 1 the speaker remembers the green block on the handover spot and the yellow
  // block on the middle, where the green block stands. Told that the green block is not
  // loadable, it believes the green block on the middle and looks the yellow block up too: it
  // stands on the sink side already, so robot3 is given no step that moves it there.
  std::string view = env_c();
  const std::string any_colour = arm("robot3", "kitchen counter", 6.0, "");
  view.replace(view.find(any_colour), any_colour.size(),
               arm("robot3", "kitchen counter", 6.0, "yellow"));
  view.replace(view.find("- kitchen counter"),
               view.find("Robots:") - view.find("- kitchen counter"),
               "- kitchen counter (in the kitchen). Spots: middle, sink side, handover "
               "(handover).\n");
  view += object("yellow block", "on kitchen counter, sink side", "robot3");
  const std::string instruction =
      "Put the green block on the right side of the living room table and the yellow block on "
      "the sink side of the kitchen counter.";
  const std::string feedback =
      "[Environment Feedback]\nThe plan below is not feasible:\nNAME mobile2 ACTION "
      "transport(green block, living room table)\nReasons:\nmobile2: green block is not on a "
      "handover spot or on mobile2's tray\n";
  const std::string moved = "pick_and_place(yellow block, sink side)";
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    ReferenceOptions o;
    o.noise.location_noise = 1.0;
    o.noise.seed = seed;
    auto model = make_reference_model(o);
    GenerateRequest turn = roco_turn("robot3", view, instruction, "", false,
                                     "robot1, robot2, robot3, mobile1, mobile2");
    auto& system = turn.messages.at(0).content;
    const std::string before = generate(*model, turn);
    EXPECT_NE(before.find("transport(green block, living room table)"), std::string::npos)
        << "seed " << seed << ":\n"
        << before;
    system += feedback;
    const std::string after = generate(*model, turn);
    EXPECT_EQ(after.find("transport(green block"), std::string::npos) << "seed " << seed << ":\n"
                                                                      << after;
    EXPECT_EQ(after.find(moved), std::string::npos) << "seed " << seed << ":\n" << after;
  }
}

TEST(ReferenceModelNoise, AContradictingTurnGivesNoRobotAnObjectTheFeedbackSaysAnotherCarries) {
  // Each mobile robot carries one block to the other's area. A contradiction exchanges the two
  // transports; once the feedback said each block is on the other robot, it keeps the round.
  std::string view = env_c();
  view.replace(view.find("- red block"), std::string::npos,
               "- red block: on mobile1.\n- green block: on mobile2.\n");
  const std::string instruction =
      "Put the red block on the middle of the kitchen counter and the green block on the top "
      "left corner of the living room table.";
  const std::string proposal =
      "[robot1]: I am robot1. I propose for this round: robot1 stays; robot2 stays; robot3 stays; "
      "mobile1 does transport(red block, kitchen counter); mobile2 does transport(green block, "
      "living room table).\n";
  const std::string feedback =
      "[Environment Feedback]\nThe plan below is not feasible:\nNAME mobile1 ACTION "
      "transport(green block, living room table)\nNAME mobile2 ACTION transport(red block, "
      "kitchen counter)\nReasons:\nmobile1: green block is on mobile2\nmobile2: red block is on "
      "mobile1\n";
  const std::string exchanged = "NAME mobile1 ACTION transport(green block, living room table)";
  const std::string kept = "NAME mobile1 ACTION transport(red block, kitchen counter)";
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    ReferenceOptions o;
    o.noise.dialogue_contradiction = 1.0;
    o.noise.seed = seed;
    auto model = make_reference_model(o);
    GenerateRequest turn = roco_turn("mobile2", view, instruction, proposal, true,
                                     "robot1, robot2, robot3, mobile1, mobile2");
    auto before = model->generate(turn);
    add_feedback_before_chat(turn, feedback);
    auto after = model->generate(turn);
    ASSERT_TRUE(before.ok() && after.ok());
    EXPECT_NE(before->texts.at(0).find(exchanged), std::string::npos) << "seed " << seed << ":\n"
                                                                      << before->texts.at(0);
    EXPECT_NE(after->texts.at(0).find(kept), std::string::npos) << "seed " << seed << ":\n"
                                                                << after->texts.at(0);
  }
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

TEST(ReferenceModelNoise, DialogueDetourProposesAnExecutableRoundThatMakesNoProgress) {
  ReferenceOptions o;
  o.noise.dialogue_detour = 1.0;
  auto detouring = make_reference_model(o);
  auto clean = make_reference_model({});
  const GenerateRequest turn =
      roco_turn("robot2", env_a(blocks_on_sides()), "Put the red block on the middle.", "", true);
  auto speak = [&](LanguageModel& model) {
    auto out = model.generate(turn);
    EXPECT_TRUE(out.ok());
    return out ? out->texts.at(0) : std::string();
  };
  const std::string plain = speak(*clean);
  const std::string detour = speak(*detouring);
  EXPECT_NE(plain.find("ACTION pick_and_place(red block, middle)"), std::string::npos) << plain;
  // The round moves the red block, but onto a free spot that is not its target.
  EXPECT_EQ(detour.find("pick_and_place(red block, middle)"), std::string::npos) << detour;
  EXPECT_NE(detour.find("ACTION pick_and_place(red block, "), std::string::npos) << detour;
  EXPECT_EQ(detour, speak(*detouring)) << "the detour is drawn from the prompt";
  // Other acts are the noiseless model's: a LiP-LLM dependency answer holds no dialogue turn.
  const std::string graph = dependency_prompt(
      env_a(blocks_on_sides()), "Stack the blocks in the order of red, yellow on the middle.",
      {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)"});
  EXPECT_EQ(generate(*detouring, graph), generate(*clean, graph));
}

TEST(ReferenceModelNoise, FeedbackOnAnOccupiedSpotCorrectsAMisrememberedObject) {
  // The red block stands on the middle; with location_noise 1 every speaker remembers it on
  // another spot and proposes the blue block for the middle. The environment answers that the
  // spot is occupied; the next turn, from the same observation (the same memory), believes the
  // feedback and moves the red block away first instead of proposing the refused round again.
  const std::string view =
      env_a(object("red block", "on living room table, middle", "robot1, robot2") +
            object("blue block", "on living room table, right side", "robot1, robot2"));
  const std::string instruction = "Put the blue block on the middle.";
  const std::string feedback =
      occupied_feedback("pick_and_place(blue block, middle)",
                        "robot1: target spot 'middle' is occupied by red block");
  int refused_rounds = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    ReferenceOptions o;
    o.noise.location_noise = 1.0;
    o.noise.seed = seed;
    auto model = make_reference_model(o);
    GenerateRequest turn = roco_turn("robot2", view, instruction, "", true);
    auto before = model->generate(turn);
    turn.messages.at(0).content += feedback;
    auto after = model->generate(turn);
    ASSERT_TRUE(before.ok() && after.ok());
    const std::string& first = before->texts.at(0);
    const std::string& next = after->texts.at(0);
    if (first.find("ACTION pick_and_place(blue block, middle)") != std::string::npos)
      ++refused_rounds;
    EXPECT_EQ(next.find("pick_and_place(blue block, middle)"), std::string::npos)
        << "seed " << seed << ":\n"
        << next;
    EXPECT_NE(next.find("ACTION pick_and_place(red block, "), std::string::npos)
        << "seed " << seed << ":\n"
        << next;
  }
  EXPECT_GT(refused_rounds, 0) << "no seed misremembered the red block";
}

TEST(ReferenceModelNoise, AContradictingTurnAvoidsTheAssignmentsTheFeedbackRefused) {
  // Each arm reaches one block only. With dialogue_contradiction 1, robot2 contradicts robot1's
  // proposal by exchanging the two skills, each arm then picking the block it cannot reach. After
  // the environment refused exactly that round, the contradicting turn reads the feedback and
  // proposes no assignment it refused: with two skills there is no other exchange, so it keeps
  // the proposal.
  const std::string view =
      env_a(object("red block", "on living room table, left side", "robot1") +
            object("blue block", "on living room table, right side", "robot2"));
  const std::string instruction =
      "Put the red block on the top left corner and the blue block on the top right corner.";
  const std::string proposal =
      "[robot1]: I am robot1. I propose for this round: robot1 does pick_and_place(red block, top "
      "left corner); robot2 does pick_and_place(blue block, top right corner).\n";
  const std::string feedback =
      "[Environment Feedback]\nThe plan below is not feasible:\nNAME robot1 ACTION "
      "pick_and_place(blue block, top right corner)\nNAME robot2 ACTION pick_and_place(red "
      "block, top left corner)\nReasons:\nrobot1: blue block is not reachable by robot1\n"
      "robot2: red block is not reachable by robot2\n";
  const std::string swapped = "NAME robot1 ACTION pick_and_place(blue block, top right corner)";
  const std::string kept = "NAME robot1 ACTION pick_and_place(red block, top left corner)";
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    ReferenceOptions o;
    o.noise.dialogue_contradiction = 1.0;
    o.noise.seed = seed;
    auto model = make_reference_model(o);
    GenerateRequest turn = roco_turn("robot2", view, instruction, proposal, true);
    auto before = model->generate(turn);
    turn.messages.at(0).content.insert(turn.messages.at(0).content.find("[Current Chat]"),
                                       feedback);
    auto after = model->generate(turn);
    ASSERT_TRUE(before.ok() && after.ok());
    EXPECT_NE(before->texts.at(0).find(swapped), std::string::npos) << "seed " << seed << ":\n"
                                                                    << before->texts.at(0);
    EXPECT_EQ(after->texts.at(0).find(swapped), std::string::npos) << "seed " << seed << ":\n"
                                                                   << after->texts.at(0);
    EXPECT_NE(after->texts.at(0).find(kept), std::string::npos) << "seed " << seed << ":\n"
                                                                << after->texts.at(0);
  }
}

TEST(ReferenceModelNoise, AContradictingTurnGivesALoneSkillOnlyToARobotTheFeedbackDidNotRefuse) {
  // Environment B: robot1 alone acts; a contradiction gives its skill to robot2 or mobile1. The
  // feedback refused the mobile robot's pick_and_place, so every contradicting turn gives the
  // skill to robot2.
  const std::string instruction = "Put the red block on the middle.";
  const std::string proposal =
      "[robot1]: I am robot1. I propose for this round: robot1 does pick_and_place(red block, "
      "middle); robot2 stays; mobile1 stays.\n";
  const std::string feedback =
      "[Environment Feedback]\nThe plan below is not feasible:\nNAME robot1 ACTION stay()\n"
      "NAME robot2 ACTION stay()\nNAME mobile1 ACTION pick_and_place(red block, middle)\n"
      "Reasons:\nmobile1: mobile1 is a mobile robot and cannot pick_and_place\n";
  int to_mobile = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    ReferenceOptions o;
    o.noise.dialogue_contradiction = 1.0;
    o.noise.seed = seed;
    auto model = make_reference_model(o);
    GenerateRequest turn =
        roco_turn("robot2", env_b(), instruction, proposal, true, "robot1, robot2, mobile1");
    auto before = model->generate(turn);
    add_feedback_before_chat(turn, feedback);
    auto after = model->generate(turn);
    ASSERT_TRUE(before.ok() && after.ok());
    if (before->texts.at(0).find("NAME mobile1 ACTION pick_and_place") != std::string::npos)
      ++to_mobile;
    EXPECT_EQ(after->texts.at(0).find("NAME mobile1 ACTION pick_and_place"), std::string::npos)
        << "seed " << seed << ":\n"
        << after->texts.at(0);
    EXPECT_NE(after->texts.at(0).find("NAME robot2 ACTION pick_and_place(red block, middle)"),
              std::string::npos)
        << "seed " << seed << ":\n"
        << after->texts.at(0);
  }
  EXPECT_GT(to_mobile, 0) << "no seed gave the skill to the mobile robot";
}

TEST(ReferenceModelNoise, MisallocationGivesAFreeTextSkillToAnotherRobotAndLeavesScoringAlone) {
  ReferenceOptions o;
  o.noise.misallocation = 1.0;
  auto misallocating = make_reference_model(o);
  auto clean = make_reference_model({});
  const std::string obs = env_a(blocks_on_sides(), "red, blue, yellow", "red, green");
  const std::string allocation =
      smart_prompt("### SMART-LLM task allocation", obs, "Stack the green block on the red block.",
                   "Decomposition:\n# SubTask 1: Stack the green block on the red block.\n"
                   "Skills: pick_and_place(green block, red block)\nCoalition:\n"
                   "- pick_and_place(green block, red block): robot2\nPlan:");
  EXPECT_NE(generate(*clean, allocation).find("robot2: pick_and_place(green block, red block)"),
            std::string::npos);
  // With two robots and rate 1 the lone skill goes to the other arm, which may not grasp green:
  // the answer does not check (SMART-LLM's plan then fails where it runs).
  EXPECT_NE(
      generate(*misallocating, allocation).find("robot1: pick_and_place(green block, red block)"),
      std::string::npos)
      << generate(*misallocating, allocation);
  const GenerateRequest turn =
      roco_turn("robot2", env_a(blocks_on_sides()), "Put the red block on the middle.", "", true);
  auto plain = clean->generate(turn), moved = misallocating->generate(turn);
  ASSERT_TRUE(plain.ok() && moved.ok());
  EXPECT_NE(plain->texts.at(0).find("NAME robot1 ACTION pick_and_place(red block, middle)"),
            std::string::npos)
      << plain->texts.at(0);
  EXPECT_NE(moved->texts.at(0).find("NAME robot2 ACTION pick_and_place(red block, middle)"),
            std::string::npos)
      << moved->texts.at(0);
  // LiP-LLM's acts hold no free-text allocation: its dependency answer is the noiseless one.
  const std::string graph = dependency_prompt(
      env_a(blocks_on_sides()), "Stack the blocks in the order of red, yellow on the middle.",
      {"pick_and_place(red block, middle)", "pick_and_place(yellow block, red block)"});
  EXPECT_EQ(generate(*misallocating, graph), generate(*clean, graph));
}

TEST(ReferenceModelNoise, TransferSlipMisordersTheGraphOfATransferTheListSlipsAndOnlyThat) {
  auto clean = make_reference_model({});
  const std::string carry = "Put the green block on the top left corner of the living room table.";
  const auto candidates = skill_set({"red block", "green block"}, kTableSpots,
                                    {"living room table", "kitchen counter"});
  const Skills route{"pick_and_place(green block, handover)",
                     "transport(green block, living room table)",
                     "pick_and_place(green block, top left corner)"};
  const auto ordered = dependency_lines(generate(*clean, dependency_prompt(env_c(), carry, route)));
  ASSERT_NE(ordered, (Skills{"none"}));
  int slipped = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    ReferenceOptions o;
    o.noise.transfer_slip = 0.5;
    o.noise.seed = seed;
    auto noisy = make_reference_model(o);
    const bool in_list = skill_list(*noisy, env_c(), carry, candidates) != route;
    const bool in_graph =
        dependency_lines(generate(*noisy, dependency_prompt(env_c(), carry, route))) != ordered;
    EXPECT_EQ(in_list, in_graph) << "seed " << seed;
    slipped += in_list;
  }
  EXPECT_GT(slipped, 0);
  EXPECT_LT(slipped, 24);
}

TEST(ReferenceModelNoise, LocationNoiseGroundsASharedSpotNameInTheOtherRoom) {
  ReferenceOptions o;
  o.noise.location_noise = 1.0;
  auto noisy = make_reference_model(o);
  auto clean = make_reference_model({});
  const auto candidates = skill_set({"red block", "green block"}, kTableSpots,
                                    {"living room table", "kitchen counter"});
  // Environment C's two areas both have a middle: the model puts the red block on the kitchen
  // counter's, so its plan carries the block there.
  const std::string here = "Put the red block on the middle of the living room table.";
  EXPECT_EQ(skill_list(*clean, env_c(), here, candidates),
            (Skills{"pick_and_place(red block, middle)"}));
  const auto grounded = skill_list(*noisy, env_c(), here, candidates);
  EXPECT_NE(std::find(grounded.begin(), grounded.end(), "transport(red block, kitchen counter)"),
            grounded.end())
      << ::testing::PrintToString(grounded);
}

/// Two reference models with location_noise `rate` and seed `seed`: without context_load and
/// with context_load `load`.
std::pair<std::unique_ptr<LanguageModel>, std::unique_ptr<LanguageModel>> without_and_with_load(
    double rate, std::uint64_t seed, double load) {
  ReferenceOptions o;
  o.noise.location_noise = rate;
  o.noise.seed = seed;
  auto plain = make_reference_model(o);
  o.noise.context_load = load;
  return {std::move(plain), make_reference_model(o)};
}

TEST(ReferenceModelNoise, ContextLoadErrsOnEveryDrawThatErredWithoutItAndOnMore) {
  // Environment C's prompt lists more than the reference world's 16 things, so with context_load
  // the shared "middle" is misgrounded more often. The seeds are the same, and the one shared
  // place is the first chance its generator decides, so every seed that misgrounds without
  // context_load misgrounds with it.
  const auto candidates = skill_set({"red block", "green block"}, kTableSpots,
                                    {"living room table", "kitchen counter"});
  const std::string here = "Put the red block on the middle of the living room table.";
  const std::string elsewhere = "transport(red block, kitchen counter)";
  int without = 0, with = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const auto [plain, loaded] = without_and_with_load(0.3, seed, 2);
    const auto a = skill_list(*plain, env_c(), here, candidates);
    const auto b = skill_list(*loaded, env_c(), here, candidates);
    const bool erred = std::find(a.begin(), a.end(), elsewhere) != a.end();
    const bool erred_loaded = std::find(b.begin(), b.end(), elsewhere) != b.end();
    if (erred) EXPECT_TRUE(erred_loaded) << "seed " << seed;
    without += erred;
    with += erred_loaded;
  }
  EXPECT_GT(without, 0);
  EXPECT_GT(with, without);
}

TEST(ReferenceModelNoise, ContextLoadActsOnGeneratedAnswersOfALargerWorld) {
  // A RoCo turn in Environment C (more than the reference world's 16 things): with context_load
  // more seeds misremember or misground the red block, so more turns differ from the noiseless
  // model's; in a world of the reference size nothing would change.
  const std::string instruction = "Put the red block on the middle of the living room table.";
  const auto turn = roco_turn("robot1", env_c(), instruction, "", true,
                              "robot1, robot2, robot3, mobile1, mobile2");
  auto clean = make_reference_model({});
  auto reference = clean->generate(turn);
  ASSERT_TRUE(reference.ok());
  int differ_without = 0, differ_with = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const auto [plain, loaded] = without_and_with_load(0.15, seed, 3);
    auto a = plain->generate(turn);
    auto b = loaded->generate(turn);
    ASSERT_TRUE(a.ok() && b.ok());
    differ_without += a->texts.at(0) != reference->texts.at(0);
    differ_with += b->texts.at(0) != reference->texts.at(0);
  }
  EXPECT_GT(differ_with, differ_without);
}

// robot2's last turn in Environment A with the blocks on the sides ("Put the red block on the
// blue block."), with the refusals `reasons` of a round that gave robot1 the placement as its
// environment feedback (none: no feedback), in repeat `repeat` of an experiment.
GenerateRequest refused_turn(const std::vector<std::string>& reasons, int repeat = 0) {
  GenerateRequest turn = roco_turn("robot2", env_a(blocks_on_sides()),
                                   "Put the red block on the blue block.", "", true);
  if (!reasons.empty()) {
    std::string lines;
    for (const auto& reason : reasons) lines += (lines.empty() ? "" : "\n") + reason;
    turn.messages.at(0).content +=
        occupied_feedback("pick_and_place(red block, blue block)", lines);
  }
  turn.sample_index = repeat * kRepeatSampleStride;
  return turn;
}

// Refusals of robot1's placement of the red block on the blue block; each alone makes a speaker
// that takes it in give the placement to robot2.
const std::vector<std::string> kRobot1Refusals{
    "robot1: target blue block is not reachable by robot1",
    "robot1: red block is not reachable by robot1", "robot1: robot1 may not grasp red objects"};

constexpr std::string_view kRobot1Places =
    "NAME robot1 ACTION pick_and_place(red block, blue block)";
constexpr std::string_view kRobot2Places =
    "NAME robot2 ACTION pick_and_place(red block, blue block)";

ReferenceOptions feedback_unread(double rate) {
  ReferenceOptions o;
  set_channel_rate(o.noise, "feedback_unread", rate);
  o.noise.seed = 5;
  return o;
}

TEST(ReferenceModelNoise, FeedbackUnreadAtRateZeroTakesInEveryRefusal) {
  auto model = make_reference_model(feedback_unread(0));
  EXPECT_NE(generate(*model, refused_turn({})).find(kRobot1Places), std::string::npos);
  for (const auto& reason : kRobot1Refusals) {
    for (int repeat = 0; repeat < 10; ++repeat) {
      const std::string reply = generate(*model, refused_turn({reason}, repeat));
      EXPECT_NE(reply.find(kRobot2Places), std::string::npos)
          << reason << ", repeat " << repeat << ":\n"
          << reply;
    }
  }
}

TEST(ReferenceModelNoise, FeedbackUnreadAtRateOneAnswersAsIfTheFeedbackWereNotThere) {
  // Every refusal is left out: the answer is the one to the prompt without feedback, in every
  // repeat, whatever the refusals say.
  auto model = make_reference_model(feedback_unread(1));
  const std::string plain = generate(*make_reference_model({}), refused_turn({}));
  ASSERT_NE(plain.find(kRobot1Places), std::string::npos) << plain;
  for (int repeat = 0; repeat < 10; ++repeat) {
    for (const auto& reason : kRobot1Refusals)
      EXPECT_EQ(generate(*model, refused_turn({reason}, repeat)), plain) << reason;
    EXPECT_EQ(generate(*model, refused_turn(kRobot1Refusals, repeat)), plain);
  }
  // A turn without feedback (and so every prompt of LiP-LLM and SMART-LLM) meets no draw.
  EXPECT_EQ(generate(*model, refused_turn({})), plain);
}

TEST(ReferenceModelNoise, FeedbackUnreadDrawsAnewPerRepeatAndReplanAndPerRefusal) {
  auto model = make_reference_model(feedback_unread(0.5));
  int read = 0, unread = 0;
  std::set<std::vector<bool>> patterns;  // which repeats took the refusal in, per re-plan
  std::vector<std::vector<bool>> by_replan(3);
  for (int repeat = 0; repeat < 40; ++repeat) {
    for (int replan = 0; replan < 3; ++replan) {
      GenerateRequest turn = refused_turn({kRobot1Refusals[0]}, repeat);
      turn.sample_index += replan;  // RoCo's planner: a re-plan's attempt index
      const std::string reply = generate(*model, turn);
      EXPECT_EQ(generate(*model, turn), reply) << "one repeat's draws are reproducible";
      const bool took_in = reply.find(kRobot2Places) != std::string::npos;
      EXPECT_TRUE(took_in || reply.find(kRobot1Places) != std::string::npos) << reply;
      (took_in ? read : unread) += 1;
      by_replan[static_cast<std::size_t>(replan)].push_back(took_in);
    }
  }
  EXPECT_GT(read, 30) << "of 120";
  EXPECT_GT(unread, 30) << "of 120";
  // The re-plans of a repeat draw apart from each other, not as one draw per repeat.
  EXPECT_NE(by_replan[0], by_replan[1]);
  EXPECT_NE(by_replan[1], by_replan[2]);
  // Two refusals that each give the placement to robot2: it stays with robot1 only when both
  // are left out, about a quarter of the repeats at rate 0.5 (a half with one draw for both).
  int neither = 0;
  for (int repeat = 0; repeat < 80; ++repeat) {
    const std::string reply =
        generate(*model, refused_turn({kRobot1Refusals[0], kRobot1Refusals[1]}, repeat));
    if (reply.find(kRobot1Places) != std::string::npos) ++neither;
  }
  EXPECT_GT(neither, 8) << "of 80";
  EXPECT_LT(neither, 32) << "of 80";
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
