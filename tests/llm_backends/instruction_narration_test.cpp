// Tests of the reference model's reading of past narration, "both", the shelf's sides, names of
// rooms and areas said as whole words, discourse openers and corrections, an area carried from an
// earlier sentence and handover conditions (docs/reference-model.md, "Eighteenth round: silent
// misreadings and discourse around the task"). The sentences are written for the tests; none is
// one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::environment_a;
using test_worlds::on_table;
using test_worlds::reading;
using test_worlds::reading_in_areas;
using test_worlds::refused;

/// True when the reading fails with an error that holds `words`.
::testing::AssertionResult refused_naming(const std::string& reading, const std::string& words) {
  if (reading.starts_with("error:") && reading.find(words) != std::string::npos)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "reading: " << reading;
}

// Past narration asks nothing: with a time of the past it is context (dropped when another
// sentence asks something), without one it tells how things stand now (checked against the
// world); alone it is not understood.
TEST(InstructionNarration, PastNarrationAsksNothing) {
  // table_world: red left side, blue right side, yellow top side, green bottom side.
  EXPECT_EQ(reading("Yesterday we put the red block on the middle. Now put the blue block on the "
                    "top side."),
            "blue block -> top side\n");
  EXPECT_EQ(reading("Last week somebody stacked everything in the top left corner. Move the "
                    "green block to the middle."),
            "green block -> middle\n");
  EXPECT_EQ(reading("I moved the yellow block to the bottom right corner earlier. Put the red "
                    "block on the middle."),
            "red block -> middle\n");
  EXPECT_EQ(reading("We were going to stack the blue block on the green one this morning, but the "
                    "arm jammed. Put the blue block in the top right corner."),
            "blue block -> top right corner\n");
  EXPECT_EQ(reading("The green block was carried to the middle a few minutes ago. Put the red "
                    "block on the top side."),
            "red block -> top side\n");
  // What follows ", but" is kept, "it" the one object the narration names.
  EXPECT_EQ(reading("Last time we left the yellow block on the left side, but this time put it on "
                    "the bottom right corner."),
            "yellow block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the red block on the middle. I had the green block there last time, but "
                    "this time it stays where it is."),
            "red block -> middle\n");
  // Without a time: how things stand now, true (dropped) or false (not understood).
  EXPECT_EQ(reading("Someone left the green block on the bottom side. Put the blue block on the "
                    "middle."),
            "blue block -> middle\n");
  EXPECT_EQ(reading("Robot2 placed the yellow block on the top side. Move the red block to the "
                    "top left corner."),
            "red block -> top left corner\n");
  EXPECT_TRUE(
      refused("The robots moved the red block to the middle. Put the blue block on the "
              "top side."));
  EXPECT_TRUE(
      refused("We stacked the blue block on the red block. Put the green block on the "
              "middle."));
  EXPECT_EQ(reading("The yellow block was moved to the top side. Put the green block on the "
                    "middle."),
            "green block -> middle\n");
  EXPECT_TRUE(
      refused("The blue block got pushed to the middle. Put the red block on the top "
              "side."));
  EXPECT_EQ(reading("We left the blue block where it is. Put the red block on the middle."),
            "red block -> middle\n");
  // "it" of the sentence after a narration dropped is the narration's one object.
  EXPECT_EQ(reading("Earlier I moved the yellow block to the left side. Now move it to the "
                    "bottom right corner."),
            "yellow block -> bottom right corner\n");
  EXPECT_EQ(reading("Last week we moved the green block to the middle. It should go on the top "
                    "side now."),
            "green block -> top side\n");
  EXPECT_TRUE(
      refused("Yesterday we stacked the blue block on the red block. Put the green block "
              "on it."));
  // Alone, nothing is asked.
  EXPECT_TRUE(refused_naming(reading("Yesterday we put the red block on the middle."),
                             "yesterday we put the red block on the middle"));
  EXPECT_TRUE(refused("Earlier, robot1 set the blue block in the top left corner."));
  // Not narration: "we put" with no time of the past is a plan, "after you have moved" a clause.
  EXPECT_EQ(reading("We put the red block on the middle and then the blue block on top of it."),
            "red block -> middle\nblue block -> red block\n");
}

/// Environment A with two blocks only: red on the left side, blue on the right side.
TextWorld two_blocks() {
  return environment_a(on_table("red block", "left side") + on_table("blue block", "right side"));
}

// "both X" is the X, which must be exactly two; refused in the writer's words.
TEST(InstructionNarration, BothIsTheTwoOfThem) {
  EXPECT_EQ(reading("Put both blocks in the top right corner.", two_blocks()),
            "red block -> top right corner\nblue block -> red block\n");
  EXPECT_EQ(reading("Stack both of the blocks on the top side.", two_blocks()),
            "red block -> top side\nblue block -> red block\n");
  EXPECT_TRUE(refused_naming(reading("Stack both blocks on the middle."), "both blocks"));
  EXPECT_TRUE(
      refused_naming(reading("Move both of the blocks to the top side."), "both of the blocks"));
  // In Environment C: the blocks on the table (red and yellow) or on the counter (blue, green).
  EXPECT_EQ(
      reading_in_areas("Move both blocks on the table to the kitchen counter, the red one to "
                       "its left side and the yellow one to its right side."),
      "red block -> kitchen counter, left side\nyellow block -> kitchen counter, right side\n");
  EXPECT_EQ(reading_in_areas("Stack both blocks on the counter on the middle of the table."),
            "blue block -> living room table, middle\ngreen block -> blue block\n");
  // Three blocks there: not understood, in the writer's words.
  const auto three_on_the_table = test_worlds::parsed_world(
      "Environment C.\nAreas:\n" + test_worlds::kTable + test_worlds::kKitchenAndRobots +
      on_table("red block", "left side") + on_table("yellow block", "top side") +
      on_table("blue block", "middle") + test_worlds::on_counter("green block", "bottom side"));
  EXPECT_TRUE(
      refused_naming(reading("Move both blocks on the table to the counter.", three_on_the_table),
                     "'both blocks on the table'"));
}

/// Environment B: the living room table with its two arms, the shelf and mobile1; red on the
/// table's left side, blue on the shelf's right, yellow on the table's top side.
TextWorld environment_b() {
  const std::string arm =
      " arm at the living room table, base at (ARM, -0.55) m, reach 1.10 m. It can grasp objects "
      "of any colour.\n";
  std::string robots = "- robot1: robot" + arm + "- robot2: robot" + arm;
  robots.replace(robots.find("ARM"), 3, "-0.35");
  robots.replace(robots.find("ARM"), 3, "0.35");
  return test_worlds::parsed_world(
      "Environment B.\nAreas:\n" + test_worlds::kTable +
      "- shelf (in the living room). Spots: shelf left (handover), shelf middle (handover), "
      "shelf right (handover), shelf bottom (handover).\nRobots:\n" +
      robots +
      "- mobile1: mobile robot at the living room table, carries up to 2 objects, carrying "
      "nothing. It moves objects between areas' handover spots.\nObjects:\n" +
      on_table("red block", "left side") +
      "- blue block: on shelf, shelf right. Reachable by mobile1.\n" +
      on_table("yellow block", "top side"));
}

// "on the shelf, on its right side": the shelf's side, as "on the shelf, on the right side" (was
// the spot right of the block, which the shelf does not have: its middle, silently).
TEST(InstructionNarration, TheShelfsOwnSide) {
  const TextWorld b = environment_b();
  EXPECT_EQ(reading("Put the red block on the shelf, on its left side.", b),
            reading("Put the red block on the shelf, on the left side.", b));
  EXPECT_EQ(reading("Put the red block on the shelf, on its left side.", b),
            "red block -> shelf, left side\n");
  EXPECT_EQ(reading("Move the yellow block onto the shelf at its right end.", b),
            "yellow block -> shelf, right side\n");
  EXPECT_EQ(reading("Take the yellow block to the shelf, to its right.", b),
            "yellow block -> shelf, right side\n");
}

// A name of a room or area matches as a whole word or a lexicon synonym: "the kitchenette" is
// the kitchen (WordNet: a kind of kitchen); "the kitchenfoo", "the tablexyz" are not understood
// (were the kitchen and the table, silently).
TEST(InstructionNarration, NamesMatchAsWholeWords) {
  EXPECT_TRUE(
      refused_naming(reading_in_areas("Put the red block in the kitchenfoo."), "'kitchenfoo'"));
  EXPECT_TRUE(refused_naming(reading_in_areas("Move the yellow block to the middle of the "
                                              "countertopx."),
                             "'countertopx'"));
  EXPECT_TRUE(refused_naming(reading_in_areas("Put the blue block on the tablexyz top side."),
                             "'tablexyz'"));
  EXPECT_TRUE(
      refused_naming(reading("Put the red block on the middle of the tablezz."), "'tablezz'"));
  EXPECT_EQ(reading_in_areas("Move the red block to the kitchenette."), "red block -> kitchen\n");
  EXPECT_EQ(reading_in_areas("Put the yellow block on the top side of the counter in the "
                             "kitchenette."),
            "yellow block -> kitchen counter, top side\n");
  // Words WordNet knows that start with a name are left to the reading, not read as it.
  EXPECT_TRUE(refused("Put the red block on the tablecloth.", test_worlds::two_rooms()));
}

// An order opening with a marker of a correction or an opener ("Actually, ...", "No, ..."): at
// the start of the text the marker is dropped; after an order, the order said again stands as a
// sentence of its own where it names no object the text did not name (the later placement is
// the last word); one naming another object is not understood.
TEST(InstructionNarration, OrdersOpeningWithActuallyOrNo) {
  EXPECT_EQ(reading("Actually, move the green block to the top right corner."),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("No, put the yellow block on the middle."), "yellow block -> middle\n");
  EXPECT_EQ(reading("Sorry, could you stack the blue block on the red block?"),
            "blue block -> red block\n");
  EXPECT_EQ(reading("Move the yellow block to the bottom right corner. Actually, move it to the "
                    "middle."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Set the green block on the top left corner. No, put it in the top right "
                    "corner."),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("Put the red block on the middle and the blue block on the top side, "
                    "actually, put the blue block on the bottom right corner."),
            "red block -> middle\nblue block -> bottom right corner\n");
  EXPECT_EQ(reading("Put the green block on the middle - sorry, put it on the top side."),
            "green block -> top side\n");
  // Another object: instead of the one before, or beside it, is not said.
  EXPECT_TRUE(refused_naming(
      reading("Put the red block on the top side. Actually, put the blue block on the middle."),
      "actually"));
  EXPECT_TRUE(refused("Move the green block to the middle, no, move the yellow block there."));
  // "no" that is no marker stays as it was.
  EXPECT_EQ(reading("Put the red block on the middle with no block on top."),
            reading("Put the red block on the middle."));
}

// A corner corrected without its noun ("- sorry, top right", ", sorry, the bottom left one"),
// and a side by its direction alone after a side ("- sorry, the right one").
TEST(InstructionNarration, CorrectionsWithoutTheirNoun) {
  EXPECT_EQ(reading("Put the red block on the top left corner - sorry, top right."),
            "red block -> top right corner\n");
  EXPECT_EQ(reading("Move the blue block to the bottom right corner, sorry, the bottom left one, "
                    "and put the red block on it."),
            "blue block -> bottom left corner\nred block -> blue block\n");
  EXPECT_EQ(reading("Set the yellow block on the left side - oops, the right one."),
            "yellow block -> right side\n");
  EXPECT_EQ(reading("Put the green block on the top side of the table, no, bottom."),
            "green block -> living room table, bottom side\n");
  // A direction alone after a corner is not a corner: not understood.
  EXPECT_TRUE(refused("Put the red block on the top left corner - sorry, right."));
}

// In a world of two areas, a sentence that names no area or room takes the area of the sentences
// before it when their spots were all of one area; refused where none was named or several were.
TEST(InstructionNarration, AnAreaCarriedFromTheSentenceBefore) {
  // two_rooms: red and yellow on the table (left, top side), blue and green on the counter.
  EXPECT_EQ(reading_in_areas("Put the red block on the left side of the table. Then move the "
                             "green block to the middle."),
            "red block -> living room table, left side\ngreen block -> living room table, "
            "middle\n");
  EXPECT_EQ(reading_in_areas("Set the blue block in the top right corner of the kitchen counter. "
                             "Stack the green block on the red block. After that, put the yellow "
                             "block on the bottom side."),
            "blue block -> kitchen counter, top right corner\ngreen block -> red block\nyellow "
            "block -> kitchen counter, bottom side\n");
  // No area named, or two: which area is not said.
  EXPECT_TRUE(refused_naming(reading_in_areas("Put the red block on the middle. Then move the "
                                              "green block to the left side."),
                             "cannot tell which area"));
  EXPECT_TRUE(refused_naming(
      reading_in_areas("Put the red block on the left side of the table and the blue block on "
                       "the middle of the counter. Then move the green block to the right side."),
      "cannot tell which area"));
  // In Environment B the shelf's spots are its own: "the middle" after one is the table's.
  EXPECT_EQ(reading("Put the red block on the shelf, on its right side. Then move the yellow block "
                    "to the middle.",
                    environment_b()),
            "red block -> shelf, right side\nyellow block -> middle\n");
  // A sentence naming a room sets the area anew.
  EXPECT_EQ(reading_in_areas("Put the red block on the left side of the table. Move the yellow "
                             "block to the kitchen. Put it on the middle."),
            "red block -> living room table, left side\nyellow block -> kitchen counter, "
            "middle\n");
}

TEST(InstructionNarration, NoAreaIsCarriedAfterSentencesOfTwoAreas) {
  // The sentences before named the table and the counter: which one a later spot is of is not
  // said (was the latest one's, silently).
  EXPECT_TRUE(refused_naming(
      reading_in_areas("Set the yellow block on the top side of the table. Put the blue block on "
                       "the left side of the counter. Then put the green block on the middle."),
      "cannot tell which area"));
  // Sentences of one area carry it, however many.
  EXPECT_EQ(reading_in_areas("Put the blue block on the bottom side of the counter. Put the green "
                             "block on the top side of the counter. Then put the yellow block "
                             "on the middle."),
            "blue block -> kitchen counter, bottom side\ngreen block -> kitchen counter, top "
            "side\nyellow block -> kitchen counter, middle\n");
}

TEST(InstructionNarration, ACorrectionThatCollidesWithTheRestIsNotUnderstood) {
  // The corrected place is another object's ("... and blue on the top right corner. Actually,
  // put red on the top right corner." was red stacked on blue), or the object was placed as one of
  // a group ("red and blue on the top corners. Actually, red on the middle" placed red twice).
  EXPECT_TRUE(
      refused("Put yellow on the bottom left corner and green on the middle. Actually, "
              "put yellow on the middle."));
  EXPECT_TRUE(
      refused("Move the yellow and green blocks to the two bottom corners. No, put the "
              "green block on the top side."));
  // A correction of the object's own place stands.
  EXPECT_EQ(reading("Put yellow on the bottom left corner. Actually, put yellow on the top side."),
            "yellow block -> top side\n");
}

// A handover condition with "you", "we" or "the robots" as its subject, or said with a verb of
// carrying ("brought", "carried", "taken to robot3"), is checked as the named robots' are: kept
// where the block starts off the recipient's area and the reading puts it there, else not
// understood (was dropped unchecked). "it" after the clause it ends is that clause's one object.
TEST(InstructionNarration, HandoverConditionsOfAnySubject) {
  // two_rooms: red and yellow on the table (robot1), blue and green on the counter (robot3).
  EXPECT_EQ(reading_in_areas("Once you have handed the red block to robot3, put it on the "
                             "middle of the counter."),
            "red block -> kitchen counter, middle\n");
  EXPECT_TRUE(refused_naming(reading_in_areas("Once you have handed the red block to robot1, put "
                                              "it on the middle of the counter."),
                             "once you have handed the red block to robot1"));
  EXPECT_EQ(reading_in_areas("After mobile1 has brought the yellow block to robot3, set it on the "
                             "top side of the kitchen counter."),
            "yellow block -> kitchen counter, top side\n");
  EXPECT_TRUE(
      refused("Once the green block has been carried to robot3, put it on the left side "
              "of the counter.",
              test_worlds::two_rooms()));
  EXPECT_TRUE(
      refused("When we have taken the yellow block to the kitchen, put it on the bottom "
              "side of the table.",
              test_worlds::two_rooms()));
  EXPECT_EQ(reading_in_areas("Put the red block on the bottom side of the counter once mobile1 "
                             "has handed it to robot3."),
            "red block -> kitchen counter, bottom side\n");
  EXPECT_TRUE(
      refused("Put the red block and the yellow block on the counter once you have "
              "carried it to robot3.",
              test_worlds::two_rooms()));
  // A verb of carrying to a spot is no handover: read as before.
  EXPECT_EQ(reading_in_areas("Once the red block has been moved to the middle of the table, put "
                             "the yellow block on the top right corner of the table."),
            "red block -> living room table, middle\nyellow block -> living room table, top "
            "right corner\n");
}

}  // namespace
}  // namespace lipbench::llm::reference
