// Tests of the reference model's error channels (llm_backends/reference/error_channels.h) and
// model profiles (model_profile.h): the one list of channels, each channel's mechanism on its kind
// of act, the backend spec with profile= and overrides, and the errors of a malformed profile.

#include "llm_backends/reference/error_channels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "llm/backend_factory.h"
#include "llm_backends/reference/model_profile.h"

namespace lipbench::llm {
namespace {

using reference::PlanSkill;

std::vector<PlanSkill> steps(int n) {
  std::vector<PlanSkill> out;
  for (int i = 0; i < n; ++i) out.push_back({false, "block " + std::to_string(i), "middle"});
  return out;
}

TEST(ErrorChannels, OneListWithDistinctNamesFieldsAndDocumentation) {
  std::set<std::string_view> names;
  for (const auto& c : error_channels()) {
    names.insert(c.name);
    // Each channel has a field of its own: setting it touches no other channel.
    ReferenceNoise noise;
    noise.*c.field = 1.0;
    for (const auto& other : error_channels()) {
      if (other.name != c.name) {
        EXPECT_EQ(noise.*other.field, 0.0) << c.name << " " << other.name;
      }
    }
    EXPECT_FALSE(c.failure_mode.empty()) << c.name;
    EXPECT_FALSE(c.reported.empty()) << c.name;
    EXPECT_GT(c.maximum, 0.0) << c.name;
    EXPECT_EQ(find_error_channel(c.name), &c);
  }
  EXPECT_EQ(names.size(), error_channels().size());
  // The spec keys of before are channels still.
  for (const char* old :
       {"name_noise", "edge_drop", "edge_spurious", "constraint_noise", "location_noise"}) {
    EXPECT_NE(find_error_channel(old), nullptr) << old;
  }
  EXPECT_EQ(find_error_channel("lip-llm"), nullptr);
}

TEST(ErrorChannels, UnreadFeedbackLeavesOutLinesOfTheFeedbackSectionOnly) {
  const std::string text =
      "Improve your plan when [Environment Feedback] is given.\n[Environment Feedback]\n"
      "Reasons:\nrobot1: red block is not reachable by robot1\n"
      "robot1: robot1 may not grasp red objects\n[Current Chat]\n[robot1]:\nI propose.\n";
  std::mt19937_64 rng(1);
  EXPECT_EQ(reference::unread_feedback(text, 0, rng), text);
  EXPECT_EQ(reference::unread_feedback(text, 1, rng),
            "Improve your plan when [Environment Feedback] is given.\n[Environment Feedback]\n"
            "[Current Chat]\n[robot1]:\nI propose.\n");
  const std::string no_section = "Improve your plan when [Environment Feedback] is given.\n";
  EXPECT_EQ(reference::unread_feedback(no_section, 1, rng), no_section);
  // At 0.5 each line is drawn on its own: every one of the four subsets of the two refusals
  // occurs.
  std::set<std::string> kept;
  for (int i = 0; i < 64; ++i) kept.insert(reference::unread_feedback(text, 0.5, rng));
  std::set<std::pair<bool, bool>> subsets;
  for (const auto& t : kept) {
    subsets.emplace(t.find("is not reachable") != std::string::npos,
                    t.find("may not grasp") != std::string::npos);
  }
  EXPECT_EQ(subsets.size(), 4u);
}

TEST(ErrorChannels, SetChannelRateChecksTheNameAndTheRange) {
  ReferenceNoise noise;
  set_channel_rate(noise, "score_temperature", 4.0);
  EXPECT_EQ(noise.score_temperature, 4.0);
  EXPECT_TRUE(has_errors(noise));
  EXPECT_THROW(set_channel_rate(noise, "misread", 1.5), std::invalid_argument);
  EXPECT_THROW(set_channel_rate(noise, "no_such_channel", 0.1), std::invalid_argument);
  EXPECT_FALSE(has_errors(ReferenceNoise{}));
}

TEST(ErrorChannels, StepSlipRateGrowsWithTheAnswersLength) {
  // The fraction of slipped steps over many lists, short against long.
  auto slipped_fraction = [](int length) {
    int changed = 0, total = 0;
    for (std::uint64_t seed = 0; seed < 400; ++seed) {
      std::mt19937_64 rng(seed);
      const auto original = steps(length);
      const auto out = reference::slip_steps(original, 0.1, rng);
      for (int i = 0; i < length; ++i) {
        changed += (i >= static_cast<int>(out.size()) || !(out[i] == original[i])) ? 1 : 0;
      }
      total += length;
    }
    return static_cast<double>(changed) / total;
  };
  EXPECT_GT(slipped_fraction(16), 2.0 * slipped_fraction(2));
  std::mt19937_64 rng(1);
  EXPECT_EQ(reference::slip_steps(steps(5), 0.0, rng), steps(5));
}

TEST(ErrorChannels, NameCopyWritesTheInstructionsOwnWords) {
  std::mt19937_64 rng(3);
  const std::string text = "robot1: pick_and_place(green block, bottom right corner)";
  EXPECT_EQ(reference::corrupt_free_text_names(text, "Put green cube on the lower right edge.", 0.0,
                                               1.0, rng),
            "robot1: pick_and_place(green cube, lower right edge)");
  // An instruction in the skills' words has nothing to copy.
  EXPECT_EQ(reference::corrupt_free_text_names(
                text, "Put the green block on the bottom right corner.", 0.0, 1.0, rng),
            text);
  // Hallucination needs no instruction.
  const std::string hallucinated = reference::corrupt_free_text_names(text, "", 1.0, 0.0, rng);
  EXPECT_EQ(hallucinated.find("green block"), std::string::npos) << hallucinated;
}

TEST(ErrorChannels, MisreadingNeedsDescriptionsAndChangesTheGoal) {
  EXPECT_EQ(reference::description_count("Put the red block on the middle."), 0);
  EXPECT_EQ(reference::description_count("Put the block that is the color of the sky on the "
                                         "corner diagonally opposite the top left corner."),
            3);
  reference::GoalSpec goal;
  goal.placements = {{"red block", {reference::Target::Kind::spot, "", "middle"}},
                     {"blue block", {reference::Target::Kind::spot, "", "top left corner"}}};
  reference::TextWorld world;
  std::mt19937_64 rng(5);
  const auto unchanged = reference::misread_goal(goal, world, 0, 1.0, rng);
  EXPECT_EQ(unchanged.placements, goal.placements);
  const auto misread = reference::misread_goal(goal, world, 1, 1.0, rng);
  EXPECT_EQ(misread.placements[0].target.name, "top left corner");
  EXPECT_EQ(misread.placements[1].target.name, "middle");
}

/// A table with a red block on the top left corner and the bowls given ("blue bowl" on the
/// middle, "green bowl" on the top right corner).
reference::TextWorld table_with_bowls(const std::vector<std::string>& bowls) {
  const std::map<std::string, std::string> spot{{"blue bowl", "middle"},
                                                {"green bowl", "top right corner"}};
  std::string text =
      "Environment A.\nAreas:\n- living room table (in the living room). Spots: top left "
      "corner, top right corner, bottom left corner, middle.\nRobots:\n- robot1: robot arm at "
      "the living room table, base at (0, -0.55) m, reach 1.10 m. It can grasp objects of any "
      "colour.\nObjects:\n";
  auto object = [&](const std::string& name, const std::string& where) {
    text += "- " + name + ": on living room table, " + where +
            ". Reachable by robot1; graspable by robot1.\n";
  };
  object("red block", "top left corner");
  for (const auto& b : bowls) object(b, spot.at(b));
  auto world = reference::parse_world_text(text);
  EXPECT_TRUE(world) << (world ? "" : world.error().message);
  return *world;
}

TEST(ErrorChannels, ContainmentMisreadingActsOnlyOnRelationsIntoABowl) {
  using reference::Target;
  reference::GoalSpec goal;
  goal.placements = {{"red block", {Target::Kind::object, "", "blue bowl"}}};
  EXPECT_EQ(reference::containment_count(goal), 1);
  std::mt19937_64 rng(3);
  // Two bowls: the block is read into the other one.
  const auto two = table_with_bowls({"blue bowl", "green bowl"});
  EXPECT_EQ(reference::misread_containment(goal, two, 1.0, rng).placements[0].target,
            (Target{Target::Kind::object, "", "green bowl"}));
  // One bowl: the block is read as going beside it, on the one free spot of its area.
  const auto one = table_with_bowls({"blue bowl"});
  const auto beside = reference::misread_containment(goal, one, 1.0, rng);
  EXPECT_EQ(beside.placements[0].target.kind, Target::Kind::spot);
  EXPECT_TRUE(beside.placements[0].target.name == "top right corner" ||
              beside.placements[0].target.name == "bottom left corner")
      << beside.placements[0].target.name;
  EXPECT_EQ(reference::misread_containment(goal, two, 0.0, rng).placements, goal.placements);
  // A goal without containment (a spot, a stack on a block) is never changed.
  reference::GoalSpec plain;
  plain.placements = {{"red block", {Target::Kind::spot, "", "middle"}},
                      {"blue block", {Target::Kind::object, "", "red block"}}};
  EXPECT_EQ(reference::containment_count(plain), 0);
  EXPECT_EQ(reference::misread_containment(plain, two, 1.0, rng).placements, plain.placements);
}

/// Two areas with handover spots (a living room table with robot1, a kitchen counter with
/// robot3) and a mobile robot.
const std::string kTwoRooms =
    "Environment C.\nAreas:\n- living room table (in the living room). Spots: top left corner, "
    "middle, handover (handover).\n- kitchen counter (in the kitchen). Spots: top left corner, "
    "middle, handover (handover).\nRobots:\n- robot1: robot arm at the living room table, base "
    "at (0, -0.55) m, reach 1.10 m. It can grasp objects of any colour.\n- robot3: robot arm at "
    "the kitchen counter, base at (6, -0.55) m, reach 1.10 m. It can grasp objects of any "
    "colour.\n- mobile1: mobile robot at the living room table, carries up to 2 objects, "
    "carrying nothing. It moves objects between areas' handover spots.\nObjects:\n- red block: "
    "on living room table, top left corner. Reachable by robot1; graspable by robot1.\n- green "
    "block: on kitchen counter, middle. Reachable by robot3; graspable by robot3.\n";

reference::TextWorld two_rooms() {
  auto world = reference::parse_world_text(kTwoRooms);
  EXPECT_TRUE(world) << (world ? "" : world.error().message);
  return *world;
}

TEST(ErrorChannels, TransferSlipActsOnlyOnTransfersBetweenAreas) {
  const auto world = two_rooms();
  const std::vector<PlanSkill> plan{{false, "green block", "handover"},
                                    {true, "green block", "living room table"},
                                    {false, "green block", "top left corner"},
                                    {false, "red block", "middle"}};
  const auto transfers = reference::find_transfers(world, plan);
  ASSERT_EQ(transfers.size(), 1u);
  EXPECT_EQ(transfers[0].transport, 1u);
  EXPECT_EQ(transfers[0].loading, std::optional<std::size_t>(0));
  EXPECT_EQ(transfers[0].unloading, std::optional<std::size_t>(2));
  // Every transfer slips at rate 1: one of its steps is left out, or the transport comes before
  // its loading; the step outside the transfer stays, and both kinds of slip occur.
  bool left_out = false, reordered = false;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const auto slipped = reference::slip_transfers(plan, world, 1.0, seed);
    EXPECT_NE(slipped, plan);
    EXPECT_EQ(std::count(slipped.begin(), slipped.end(), plan[3]), 1);
    if (slipped.size() == 3) left_out = true;
    if (slipped.size() == 4) {
      reordered = true;
      EXPECT_EQ(slipped[0], plan[1]);
      EXPECT_EQ(slipped[1], plan[0]);
    }
  }
  EXPECT_TRUE(left_out && reordered);
  EXPECT_EQ(reference::slip_transfers(plan, world, 0.0, 1), plan);
  // A transfer slips alike in every plan that holds it, whatever else the plan holds.
  const std::vector<PlanSkill> alone(plan.begin(), plan.begin() + 3);
  const auto slipped = reference::slip_transfers(plan, world, 0.5, 7);
  const auto slipped_alone = reference::slip_transfers(alone, world, 0.5, 7);
  EXPECT_EQ(std::vector<PlanSkill>(slipped.begin(), slipped.end() - 1), slipped_alone);
  // A plan within one area has no transfer to slip.
  const std::vector<PlanSkill> local{plan[3], {false, "green block", "top left corner"}};
  EXPECT_TRUE(reference::find_transfers(world, local).empty());
  EXPECT_EQ(reference::slip_transfers(local, world, 1.0, 1), local);
  // In a graph, the edges that order the transfer's steps are left out, and only those.
  const std::vector<std::pair<std::size_t, std::size_t>> edges{{0, 1}, {1, 2}, {2, 3}};
  EXPECT_EQ(reference::drop_transfer_edges(edges, plan, transfers, 1.0, 1),
            (std::vector<std::pair<std::size_t, std::size_t>>{{2, 3}}));
  EXPECT_EQ(reference::drop_transfer_edges(edges, plan, transfers, 0.0, 1), edges);
}

TEST(ErrorChannels, ATransferMisplannedInTheListIsMisorderedInTheGraphAndOnlyThen) {
  const auto world = two_rooms();
  const std::vector<PlanSkill> plan{{false, "green block", "handover"},
                                    {true, "green block", "living room table"},
                                    {false, "green block", "top left corner"}};
  const auto transfers = reference::find_transfers(world, plan);
  const std::vector<std::pair<std::size_t, std::size_t>> edges{{0, 1}, {1, 2}};
  // One draw per transfer and seed: the graph drops the transfer's edges exactly when the list
  // slips it, so a planner asking for both meets the rate once, not twice.
  int slipped = 0;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    const bool in_list = reference::slip_transfers(plan, world, 0.3, seed) != plan;
    const bool in_graph =
        reference::drop_transfer_edges(edges, plan, transfers, 0.3, seed) != edges;
    EXPECT_EQ(in_list, in_graph) << seed;
    slipped += in_list;
  }
  EXPECT_NEAR(slipped / 400.0, 0.3, 0.07);
}

TEST(ErrorChannels, DialogueDetourPutsAnObjectOnAFreeIntermediateSpotOfItsArea) {
  // The red block is on the top left corner and the blue bowl on the middle; the top right and
  // bottom left corners are free.
  const auto world = table_with_bowls({"blue bowl"});
  const PlanSkill into{false, "red block", "blue bowl"};
  const std::map<std::string, PlanSkill> round{{"robot1", into}};
  std::set<std::string> places;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    std::mt19937_64 rng(seed);
    const auto detoured = reference::detour_round(round, world, {into}, rng);
    ASSERT_EQ(detoured.size(), 1u);
    EXPECT_EQ(detoured.at("robot1").object, "red block");
    EXPECT_FALSE(detoured.at("robot1").transport);
    places.insert(detoured.at("robot1").target);
  }
  EXPECT_EQ(places, (std::set<std::string>{"top right corner", "bottom left corner"}));
  // A spot that a step of the plan targets is no intermediate place.
  std::mt19937_64 rng(3);
  const PlanSkill bowl_away{false, "blue bowl", "top right corner"};
  EXPECT_EQ(reference::detour_round(round, world, {into, bowl_away}, rng).at("robot1").target,
            "bottom left corner");
  // Unchanged: no free spot left, a round that only transports, an empty round.
  const PlanSkill bowl_left{false, "blue bowl", "bottom left corner"};
  EXPECT_EQ(reference::detour_round(round, world, {into, bowl_away, bowl_left}, rng), round);
  const std::map<std::string, PlanSkill> carry{{"mobile1", {true, "red block", "kitchen"}}};
  EXPECT_EQ(reference::detour_round(carry, world, {}, rng), carry);
  EXPECT_TRUE(reference::detour_round({}, world, {}, rng).empty());
}

TEST(ErrorChannels, MisallocationGivesASkillToAnotherRobotMoreOftenWithMoreRobots) {
  EXPECT_EQ(reference::misallocation_probability(0.1, 1), 0.0);
  EXPECT_DOUBLE_EQ(reference::misallocation_probability(0.1, 2), 0.1);
  EXPECT_NEAR(reference::misallocation_probability(0.1, 5), 1 - 0.9 * 0.9 * 0.9 * 0.9, 1e-12);
  EXPECT_EQ(reference::misallocation_probability(0, 5), 0.0);
  const PlanSkill red{false, "red block", "middle"};
  const PlanSkill blue{false, "blue block", "left side"};
  const std::vector<std::string> two{"robot1", "robot2"};
  const std::vector<std::string> five{"robot1", "robot2", "robot3", "mobile1", "mobile2"};
  // At rate 1 with two robots every skill changes hands: a lone skill goes to the idle robot,
  // two skills are exchanged (and exchanged back by the second robot's draw).
  std::mt19937_64 rng(1);
  EXPECT_EQ(reference::misallocate_round({{"robot1", red}}, two, 1.0, rng),
            (std::map<std::string, PlanSkill>{{"robot2", red}}));
  EXPECT_EQ(reference::misallocate_round({{"robot1", red}, {"robot2", blue}}, two, 1.0, rng),
            (std::map<std::string, PlanSkill>{{"robot1", red}, {"robot2", blue}}));
  // The same rate misallocates more with five robots than with two; the skills are kept.
  auto moved = [&](const std::vector<std::string>& robots) {
    int count = 0;
    for (std::uint64_t seed = 0; seed < 2000; ++seed) {
      std::mt19937_64 draws(seed);
      const auto round = reference::misallocate_round({{"robot1", red}}, robots, 0.1, draws);
      EXPECT_EQ(round.size(), 1u);
      EXPECT_EQ(round.begin()->second, red);
      count += round.begin()->first != "robot1";
    }
    return count / 2000.0;
  };
  EXPECT_NEAR(moved(two), 0.1, 0.025);
  EXPECT_NEAR(moved(five), reference::misallocation_probability(0.1, 5), 0.035);
  // Unchanged: rate 0, one robot, an empty round.
  const std::map<std::string, PlanSkill> lone{{"robot1", red}};
  EXPECT_EQ(reference::misallocate_round(lone, five, 0.0, rng), lone);
  EXPECT_EQ(reference::misallocate_round(lone, {"robot1"}, 1.0, rng), lone);
  EXPECT_TRUE(reference::misallocate_round({}, five, 1.0, rng).empty());
}

TEST(ErrorChannels, SharedSpotNamesAreGroundedInAnotherAreaAtTheLocationNoiseRate) {
  using reference::Target;
  const auto world = two_rooms();  // both areas have a top left corner and a middle
  reference::GoalSpec goal;
  goal.placements = {{"red block", {Target::Kind::spot, "living room table", "middle"}},
                     {"green block", {Target::Kind::object, "", "red block"}},
                     {"green block", {Target::Kind::spot, "", "top left corner"}}};
  goal.choices = {{{"red block"}, {"top left corner", "middle"}, "kitchen counter"}};
  const auto places = reference::shared_places(goal, world);
  ASSERT_EQ(places.size(), 3u);
  EXPECT_EQ(places[0].placement, std::optional<std::size_t>(0));
  EXPECT_EQ(places[0].other_areas, std::vector<std::string>{"kitchen counter"});
  // A spot named without its area is meant in its object's area (the green block's kitchen).
  EXPECT_EQ(places[1].placement, std::optional<std::size_t>(2));
  EXPECT_EQ(places[1].other_areas, std::vector<std::string>{"living room table"});
  EXPECT_EQ(places[2].choice, std::optional<std::size_t>(0));
  // At rate 1 every shared place is grounded on the same spot of the other area; a stack on a
  // block names no spot and stays.
  std::mt19937_64 rng(4);
  const auto wrong = reference::misground_shared_places(goal, world, 1.0, rng);
  EXPECT_EQ(wrong.placements[0].target, (Target{Target::Kind::spot, "kitchen counter", "middle"}));
  EXPECT_EQ(wrong.placements[1], goal.placements[1]);
  EXPECT_EQ(wrong.placements[2].target,
            (Target{Target::Kind::spot, "living room table", "top left corner"}));
  EXPECT_EQ(wrong.choices[0].area, "living room table");
  EXPECT_EQ(wrong.choices[0].spots, goal.choices[0].spots);
  EXPECT_EQ(reference::misground_shared_places(goal, world, 0.0, rng).placements, goal.placements);
  // One draw per place, at the rate itself with one other candidate: about 30 % at 0.3.
  int moved = 0;
  reference::GoalSpec one;
  one.placements = {goal.placements[0]};
  for (int seed = 0; seed < 2000; ++seed) {
    std::mt19937_64 draws(static_cast<std::uint64_t>(seed));
    moved += reference::misground_shared_places(one, world, 0.3, draws).placements[0].target.area ==
             "kitchen counter";
  }
  EXPECT_NEAR(moved / 2000.0, 0.3, 0.04);
  // A world whose areas share no spot name (Experiment 1's) is never changed.
  const auto table = table_with_bowls({"blue bowl"});
  reference::GoalSpec local;
  local.placements = {{"red block", {Target::Kind::spot, "living room table", "middle"}}};
  EXPECT_TRUE(reference::shared_places(local, table).empty());
  // A spot named without its area, for an object in an area that lacks it (on a shelf), is
  // meant in the one other area that has it: nothing is shared.
  auto shelf = two_rooms();
  shelf.areas[1].spots = {"shelf left", "handover"};
  reference::GoalSpec from_shelf;
  from_shelf.placements = {{"green block", {Target::Kind::spot, "", "middle"}}};
  EXPECT_TRUE(reference::shared_places(from_shelf, shelf).empty());
  EXPECT_EQ(reference::misground_shared_places(local, table, 1.0, rng).placements,
            local.placements);
}

TEST(ErrorChannels, EdgesAndDialogueAndScores) {
  std::mt19937_64 rng(2);
  EXPECT_TRUE(reference::corrupt_edges({{0, 1}, {1, 2}}, 3, 1.0, 0.0, rng).empty());
  EXPECT_EQ(reference::corrupt_edges({{1, 2}, {0, 1}}, 3, 0.0, 0.0, rng),
            (std::vector<std::pair<std::size_t, std::size_t>>{{0, 1}, {1, 2}}));
  const std::map<std::string, PlanSkill> round{{"robot1", steps(1)[0]}};
  const auto contradicted = reference::contradict_round(round, {"robot1", "robot2"}, rng);
  ASSERT_EQ(contradicted.size(), 1u);
  EXPECT_EQ(contradicted.count("robot2"), 1u);
  EXPECT_EQ(reference::noisy_logprob(-1.5, 0.0, rng), -1.5);
  EXPECT_NE(reference::noisy_logprob(-1.5, 2.0, rng), -1.5);
}

/// A profile file in a fresh temporary folder.
class ProfileFile : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& text) {
    dir_ = std::filesystem::temp_directory_path() /
           ("lipbench-profile-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
    const auto file = dir_ / "model.json";
    std::ofstream(file) << text;
    return file;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(ProfileFile, ShippedProfilesReadAndSpecKeysOverrideThem) {
  for (const char* name : {"gpt-4-0613", "text-davinci-003"}) {
    auto profile = read_profile(profile_path(name));
    ASSERT_TRUE(profile.ok()) << profile.error().message;
    EXPECT_EQ(profile->model, name);
  }
  LanguageModelRegistry registry;
  register_reference_backend(registry);
  auto model = registry.create("reference:profile=gpt-4-0613,misread=0.5,seed=9");
  const auto settings = model->identity().settings;
  EXPECT_EQ(settings.at("misread"), "0.5");
  EXPECT_EQ(settings.at("seed"), "9");
  EXPECT_EQ(settings.at("profile").rfind("gpt-4-0613@", 0), 0u);
  // The old keys still work without a profile; the noiseless model has no profile.
  EXPECT_EQ(registry.create("reference:name_noise=0.1")->identity().settings.at("name_noise"),
            "0.1");
  EXPECT_EQ(registry.create("reference")->identity().settings.count("profile"), 0u);
  EXPECT_THROW(registry.create("reference:profile=no-such-model"), std::invalid_argument);
}

TEST_F(ProfileFile, MalformedProfileNamesTheFileAndTheField) {
  const auto file = write(R"({"format": "lipbench-model-profile", "format_version": 1,
      "model": "m", "profile_version": 1, "rates": {"misread": 2}})");
  auto profile = read_profile(file);
  ASSERT_FALSE(profile.ok());
  EXPECT_NE(profile.error().message.find(file.string()), std::string::npos);
  EXPECT_NE(profile.error().message.find("rates.misread"), std::string::npos)
      << profile.error().message;
  auto unknown = read_profile(write(R"({"format": "lipbench-model-profile", "format_version": 1,
      "model": "m", "profile_version": 1, "rates": {"planner_rate": 0.1}})"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("rates.planner_rate"), std::string::npos);
  auto not_json = read_profile(write("{"));
  ASSERT_FALSE(not_json.ok());
  EXPECT_NE(not_json.error().message.find("not JSON"), std::string::npos);
}

TEST_F(ProfileFile, WrittenProfileReadsBackTheSameRates) {
  ModelProfile profile;
  profile.model = "m";
  profile.noise.misread = 0.25;
  profile.noise.score_temperature = 3;
  profile.noise.seed = 4;
  const auto file = write("");
  write_profile(file, profile);
  auto back = read_profile(file);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->noise.misread, 0.25);
  EXPECT_EQ(back->noise.score_temperature, 3);
  EXPECT_EQ(back->noise.seed, 4u);
}

TEST(ErrorChannels, ContextLoadScalesEachRateByItsKindWithTheWorldsSize) {
  ReferenceNoise noise;
  noise.misread = 0.2;
  noise.edge_spurious = 0.1;
  noise.score_temperature = 1.5;
  noise.context_load = 1;
  // Twice the reference world's information: a probability per chance as two chances, a count
  // doubled, the temperature and the exponent kept.
  const ReferenceNoise twice = noise_for_world_size(noise, 32);
  EXPECT_DOUBLE_EQ(twice.misread, 1 - 0.8 * 0.8);
  EXPECT_DOUBLE_EQ(twice.edge_spurious, 0.2);
  EXPECT_DOUBLE_EQ(twice.score_temperature, 1.5);
  EXPECT_DOUBLE_EQ(twice.context_load, 1);
  EXPECT_DOUBLE_EQ(twice.location_noise, 0);
  // The reference world's size leaves the rates as written; a smaller world lowers them.
  const ReferenceNoise same = noise_for_world_size(noise, 16);
  EXPECT_DOUBLE_EQ(same.misread, 0.2);
  EXPECT_DOUBLE_EQ(same.edge_spurious, 0.1);
  const ReferenceNoise half = noise_for_world_size(noise, 8);
  EXPECT_DOUBLE_EQ(half.misread, 1 - std::sqrt(0.8));
  EXPECT_DOUBLE_EQ(half.edge_spurious, 0.05);
  // The exponent: a squared factor at 2; a count is clipped to its channel's maximum.
  noise.context_load = 2;
  noise.edge_spurious = 0.5;
  const ReferenceNoise squared = noise_for_world_size(noise, 32);
  EXPECT_DOUBLE_EQ(squared.misread, 1 - std::pow(0.8, 4));
  EXPECT_DOUBLE_EQ(squared.edge_spurious, 1.0);
  // Without context_load every world has the rates as written.
  noise.context_load = 0;
  const ReferenceNoise off = noise_for_world_size(noise, 64);
  EXPECT_DOUBLE_EQ(off.misread, 0.2);
  EXPECT_DOUBLE_EQ(off.edge_spurious, 0.5);
}

TEST(ErrorChannels, ContextLoadScalesEveryChannelButTheTemperatureAndItself) {
  for (const auto& c : error_channels()) {
    ReferenceNoise noise;
    noise.context_load = 1;
    noise.*c.field = std::min(0.1, c.maximum);
    const ReferenceNoise scaled = noise_for_world_size(noise, 32);
    const bool kept = c.name == "score_temperature" || c.name == "context_load";
    EXPECT_EQ(c.context_scaling == ContextScaling::none, kept) << c.name;
    if (kept) {
      EXPECT_DOUBLE_EQ(scaled.*c.field, noise.*c.field) << c.name;
    } else {
      EXPECT_GT(scaled.*c.field, noise.*c.field) << c.name;
    }
  }
}

TEST(ErrorChannels, WorldEntitiesCountsTheSpotsRobotsAndObjectsTheTextLists) {
  // kTwoRooms: 3 + 3 spots (handovers among them), 3 robots, 2 objects.
  EXPECT_EQ(reference::world_entities(kTwoRooms), 11u);
  EXPECT_EQ(reference::world_entities(""), 0u);
  // A RoCo speaker's private view says no colours for the other arms, which the world reader
  // then does not read as arms: the view lists as many things as the observation all the same.
  std::string view = kTwoRooms;
  const std::string grasp = " It can grasp objects of any colour.";
  const auto at = view.rfind(grasp);
  view.replace(at, grasp.size(), " It tells the others itself what it may grasp.");
  EXPECT_LT(reference::parse_world_text(view)->robots.size(), two_rooms().robots.size());
  EXPECT_EQ(reference::world_entities(view), 11u);
  // Lines after the observation's sections are not counted.
  EXPECT_EQ(reference::world_entities(kTwoRooms + "[Rules]\n- Use only skills of the set.\n"), 11u);
}

}  // namespace
}  // namespace lipbench::llm
