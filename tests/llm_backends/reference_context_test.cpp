// Tests of what the reference model's prompt formats share (llm_backends/reference/formats.h,
// ReferenceContext): an instruction's reading is memoised on the part of the world the reading
// looks at, and with the misreading channels on, each instruction is misread by its own words
// whatever was read before it.

#include "llm_backends/reference/formats.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "llm_backends/reference/error_channels.h"
#include "llm_backends/reference/instruction.h"

namespace lipbench::llm::reference {
namespace {

/// Environment A: one table, two arms, a red block on the top left corner and the objects given
/// ("NAME: SPOT" each) elsewhere; `colours` is what robot2 may grasp ("any colour" or a list).
TextWorld table(const std::vector<std::pair<std::string, std::string>>& objects,
                const std::string& robot2_grasps = "objects of any colour",
                const std::string& reachable = "robot1, robot2") {
  std::string text =
      "Environment A.\nAreas:\n- living room table (in the living room). Spots: top left "
      "corner, top right corner, bottom left corner, bottom right corner, middle, top side, bottom "
      "side, left side, right side.\nRobots:\n"
      "- robot1: robot arm at the living room table, base at (-0.35, -0.55) m, reach 1.10 m. It "
      "can grasp objects of any colour.\n- robot2: robot arm at the living room table, base at "
      "(0.35, -0.55) m, reach 1.10 m. It can grasp " +
      robot2_grasps + ".\nObjects:\n";
  auto object = [&](const std::string& name, const std::string& spot) {
    text += "- " + name + ": on living room table, " + spot + ". Reachable by " + reachable +
            "; graspable by " + reachable + ".\n";
  };
  object("red block", "top left corner");
  for (const auto& [name, spot] : objects) object(name, spot);
  auto world = parse_world_text(text);
  EXPECT_TRUE(world) << (world ? "" : world.error().message);
  return *world;
}

/// The placements of a reading as "object -> target" text, or the error.
std::string placements(const Result<GoalSpec>& goal) {
  if (!goal) return "error: " + goal.error().message;
  std::string out;
  for (const auto& p : goal->placements) out += p.object + " -> " + p.target.name + "; ";
  return out;
}

TEST(ReferenceContext, AReadingLooksOnlyAtAreasRobotsAreasAndWhereObjectsAre) {
  const TextWorld world = table({{"blue block", "right side"}});
  // Another robot's constraints and reachability: the same reading part, the same reading.
  const TextWorld constrained =
      table({{"blue block", "right side"}}, "only red, blue objects", "robot1");
  EXPECT_NE(world_key(world), world_key(constrained));
  EXPECT_EQ(world_key(reading_world(world)), world_key(reading_world(constrained)));
  const TextWorld read = reading_world(world);
  ASSERT_EQ(read.objects.size(), 2u);
  EXPECT_EQ(read.objects[1].location, world.objects[1].location);
  EXPECT_TRUE(read.objects[1].reachable_by.empty());
  EXPECT_EQ(read.robots[1].area, "living room table");
  EXPECT_EQ(read.areas[0].spots, world.areas[0].spots);
  // An object elsewhere is another reading part: "the opposite side" is another side.
  const TextWorld moved = table({{"blue block", "top side"}});
  EXPECT_NE(world_key(reading_world(world)), world_key(reading_world(moved)));

  const InstructionWords words;
  ReferenceContext context(ReferenceNoise{}, words);
  Lexicon lexicon;
  const std::string instruction = "Move the blue block to the opposite side.";
  const std::string alone = placements(parse_instruction(instruction, world, lexicon));
  EXPECT_EQ(alone, "blue block -> left side; ");
  EXPECT_EQ(placements(context.goal_for(world, instruction)), alone);
  EXPECT_EQ(placements(context.goal_for(constrained, instruction)), alone);
  EXPECT_EQ(placements(context.goal_for(moved, instruction)),
            placements(parse_instruction(instruction, moved, lexicon)));
}

TEST(ReferenceContext, InstructionsOfOneNormalisedTextAreEachMisreadByTheirOwnWords) {
  const TextWorld world = table({{"blue bowl", "middle"},
                                 {"green bowl", "top right corner"},
                                 {"yellow bowl", "bottom left corner"}});
  ReferenceNoise noise;
  noise.containment_misread = 1.0;
  const InstructionWords words;
  const std::vector<std::string> instructions = {
      "Put the red block in the blue bowl.", "Put the crimson block in the blue bowl.",
      "Put the red cube in the blue bowl.", "Put the scarlet brick in the navy bowl."};
  std::vector<std::string> alone;
  for (const auto& instruction : instructions) {
    ReferenceContext fresh(noise, words);
    EXPECT_EQ(fresh.normalized(instruction), fresh.normalized(instructions[0]));
    alone.push_back(placements(fresh.goal_for(world, instruction)));
  }
  // The channel draws from the instruction's words: the wordings are misread differently.
  EXPECT_NE(std::find_if(alone.begin(), alone.end(), [&](const auto& a) { return a != alone[0]; }),
            alone.end());
  // One context reading them in turn reads each as a context of its own does.
  ReferenceContext shared(noise, words);
  for (std::size_t i = 0; i < instructions.size(); ++i)
    EXPECT_EQ(placements(shared.goal_for(world, instructions[i])), alone[i]) << instructions[i];
}

TEST(FirstUniformDraw, EqualsTheLibrarysFirstDrawFromTheSeededGenerator) {
  std::vector<std::uint64_t> seeds{0, 1, 2, 5489, ~0ull, 1ull << 63, 0x9E3779B97F4A7C15ull};
  std::uint64_t s = 0x243F6A8885A308D3ull;
  for (int i = 0; i < 20000; ++i)
    seeds.push_back(s = s * 6364136223846793005ull + 1442695040888963407ull);
  for (const auto seed : seeds) {
    std::mt19937_64 rng(seed);
    const double expected = std::uniform_real_distribution<double>(0, 1)(rng);
    ASSERT_EQ(first_uniform_draw(seed), expected) << seed;
  }
}

TEST(FirstOutputGenerator, GivesTheSeededGeneratorsFirstOutputOnceAndItsGumbelDraw) {
  std::uint64_t s = 0x13198A2E03707344ull;
  for (int i = 0; i < 5000; ++i) {
    const std::uint64_t seed = s = s * 6364136223846793005ull + 1442695040888963407ull;
    std::mt19937_64 engine(seed);
    std::mt19937_64 same(seed);
    FirstOutputGenerator first(seed);
    FirstOutputGenerator again(seed);
    ASSERT_EQ(first(), engine()) << seed;
    EXPECT_THROW(first(), std::logic_error);
    // The scoring noise takes one output: the same draw from either generator.
    ASSERT_EQ(noisy_logprob(-1.25, 0.7, again), noisy_logprob(-1.25, 0.7, same)) << seed;
  }
}

TEST(ReferenceContext, OneDrawAfterAPrefixIsTheGeneratorOfTheWholeText) {
  ReferenceNoise noise;
  noise.seed = 11;
  const InstructionWords words;
  const ReferenceContext context(noise, words);
  const std::string prefix(700, 'p');
  for (const std::string& tail :
       std::vector<std::string>{"", "a", "candidate answer", std::string(90, 'x')}) {
    std::mt19937_64 whole = context.rng(prefix + tail, 0x5C0BEull);
    FirstOutputGenerator after =
        context.one_draw_after(context.rng_prefix(prefix, 0x5C0BEull), tail);
    EXPECT_EQ(after(), whole()) << tail;
  }
}

TEST(HashText, IsFnv1aOfTheSaltedOffsetBasisOverEveryByteWhateverTheLength) {
  // Lengths around the eight-byte passes, bytes above 127 included, and hash_more's split.
  std::string text;
  for (int i = 0; i < 300; ++i) text += static_cast<char>((i * 151 + 7) % 256);
  for (std::size_t length = 0; length <= text.size(); ++length) {
    const std::string_view part(text.data(), length);
    for (std::uint64_t salt : {0ull, 0x5EA7ull, ~0ull}) {
      std::uint64_t expected = 1469598103934665603ull ^ (salt * 0x9E3779B97F4A7C15ull);
      for (unsigned char c : part) expected = (expected ^ c) * 1099511628211ull;
      ASSERT_EQ(hash_text(part, salt), expected) << length << " " << salt;
      ASSERT_EQ(hash_more(hash_text(part.substr(0, length / 3), salt), part.substr(length / 3)),
                expected)
          << length << " " << salt;
    }
  }
}

TEST(PrefixHashes, HashesEveryTextAsHashTextWhateverItSharesWithTextsBefore) {
  // Texts that share prefixes of every length around the checkpoints with the texts hashed
  // before them, under two salts, and texts shorter than the recorded ones.
  std::string base;
  for (int i = 0; base.size() < 3000; ++i)
    base += "line " + std::to_string(i * 7919 % 1000) + ";\n";
  std::vector<std::string> texts;
  for (std::size_t cut : {0ul, 1ul, 63ul, 64ul, 65ul, 511ul, 512ul, 700ul, 1024ul, 2999ul}) {
    texts.push_back(base.substr(0, cut) + "[Current Chat]\n" + base.substr(cut / 2));
    texts.push_back(base.substr(0, cut));
  }
  texts.push_back(base);
  texts.push_back(base + base);
  // Fewer entries than the texts (old ones are replaced, newest looked at first), none, more.
  for (std::size_t capacity : {4ul, 0ul, 1ul, 64ul}) {
    const PrefixHashes hashes(capacity);
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& text : texts) {
        for (std::uint64_t salt : {0x5119ull, 0xC047ull + 3}) {
          EXPECT_EQ(hashes.hash(text, salt), hash_text(text, salt))
              << capacity << " " << text.size() << " " << salt;
        }
      }
    }
  }
}

}  // namespace
}  // namespace lipbench::llm::reference
