// Tests of the reference model's reading of writers' surface forms (llm_backends/reference/
// instruction_surface.cpp; docs/reference-model.md, "Sixteenth round: writers' surface forms"):
// quotes, greetings and thanks, spellings of places, a contrast said as an
// aside, "object: place" pairs, a bare colour before "on top" and the object a second verb
// drops. The sentences are written for the tests; none is one of the scenario suites'.

#include <gtest/gtest.h>

#include <string>

#include "llm_backends/reference/instruction.h"
#include "tests/llm_backends/instruction_worlds.h"

namespace lipbench::llm::reference {
namespace {

using test_worlds::reading;
using test_worlds::two_rooms;

bool not_understood(const std::string& r) { return r.rfind("error:", 0) == 0; }

TEST(InstructionSurface, QuotesAndMarksOfEmphasisAroundWords) {
  EXPECT_EQ(reading("Move the \"blue\" block to the 'bottom right' corner."),
            "blue block -> bottom right corner\n");
  EXPECT_EQ(reading("Set the \xe2\x80\x9cyellow\xe2\x80\x9d block on the \xe2\x80\x98top "
                    "left\xe2\x80\x99 corner."),
            "yellow block -> top left corner\n");
}

TEST(InstructionSurface, GreetingsAndThanksAskForNothing) {
  EXPECT_EQ(reading("Hey team! Put the yellow block on the middle. Thanks so much for your help."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Good morning, stack the blue block on the red one, much appreciated"),
            "blue block -> red block\n");
  EXPECT_EQ(reading("Put the green block on the top right corner (thank you!)"),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("Okay, so, move the red block to the bottom side :-) Have a nice day!"),
            "red block -> bottom side\n");
  EXPECT_EQ(reading("Hello robots, set the blue block down on the bottom left corner. Many "
                    "thanks in advance."),
            "blue block -> bottom left corner\n");
  // Thanks alone ask for nothing, and are not understood as an order.
  EXPECT_TRUE(not_understood(reading("Thanks a lot, robots!")));
  EXPECT_TRUE(not_understood(reading("Hi there.")));
}

TEST(InstructionSurface, OpenersAndAbbreviationsOfPoliteness) {
  EXPECT_EQ(reading("Pls, move the green block to the top side."), "green block -> top side\n");
  EXPECT_EQ(reading("Please, stack the blue block on the red one."), "blue block -> red block\n");
  EXPECT_EQ(reading("Alright, so, put the yellow block on the bottom right corner."),
            "yellow block -> bottom right corner\n");
}

TEST(InstructionSurface, HandsAndHyphensInThePlaces) {
  EXPECT_EQ(reading("Put the blue block in the bottom left hand corner."),
            "blue block -> bottom left corner\n");
  EXPECT_EQ(reading("Set the green block on the right-hand top corner."),
            "green block -> top right corner\n");
  EXPECT_EQ(reading("Move the red block to the right hand side and the yellow block to the "
                    "far-left side."),
            "red block -> right side\nyellow block -> left side\n");
}

TEST(InstructionSurface, AContrastSaidAsAnAside) {
  EXPECT_EQ(reading("Move the blue block, not the yellow one, to the top left corner."),
            "blue block -> top left corner\n");
  EXPECT_EQ(reading("Put the red block (not the green block) on the middle."),
            "red block -> middle\n");
  EXPECT_EQ(reading("Put the yellow block on the bottom right corner, not the red one."),
            "yellow block -> bottom right corner\n");
  EXPECT_EQ(reading("Carry the green block -- not the blue block -- to the top side of the "
                    "living room table.",
                    two_rooms()),
            "green block -> living room table, top side\n");
  // After a set of objects the contrast is an exception, left to the grammar: never the set with
  // the contrasted block in it.
  const std::string set = reading("Move the blocks to the left side, not the blue one.");
  EXPECT_EQ(set.find("blue block ->"), std::string::npos) << set;
}

TEST(InstructionSurface, PairsOfAnObjectAndItsPlace) {
  EXPECT_EQ(reading("yellow block: middle; blue block: top left corner"),
            "yellow block -> middle\nblue block -> top left corner\n");
  EXPECT_EQ(reading("green block: top side, red block: bottom side"),
            "green block -> top side\nred block -> bottom side\n");
  // A pair with its preposition, and a heading of the final picture before the pairs (the first
  // pair was dropped, silently).
  EXPECT_EQ(reading("green block: bottom side, yellow block: on top of the green block"),
            "green block -> bottom side\nyellow block -> green block\n");
  EXPECT_EQ(reading("Intended end layout - red block: top right corner; blue block: on it."),
            "red block -> top right corner\nblue block -> red block\n");
  EXPECT_EQ(reading("The required final arrangement: yellow block: middle, green block: left side"),
            "yellow block -> middle\ngreen block -> left side\n");
  // Place first.
  EXPECT_EQ(reading("top right corner: yellow block; bottom side: red block"),
            "yellow block -> top right corner\nred block -> bottom side\n");
  EXPECT_EQ(reading("On the left side - the green one. In the centre - the blue one."),
            "green block -> left side\nblue block -> middle\n");
  // A pair whose place is a quantifier or a negation is left to the grammar.
  EXPECT_TRUE(not_understood(reading("blue block: any corner")));
  EXPECT_TRUE(not_understood(reading("green block: not the middle")));
  EXPECT_EQ(reading("The green block: the bottom right corner. The red block: the top side."),
            "green block -> bottom right corner\nred block -> top side\n");
  EXPECT_EQ(reading("red block: kitchen counter, right side; blue block: living room table, "
                    "bottom side",
                    two_rooms()),
            "red block -> kitchen counter, right side\nblue block -> living room table, bottom "
            "side\n");
}

TEST(InstructionSurface, AFrontedPlaceWithAColon) {
  // The place was dropped, silently: the stack stood where its base stood.
  EXPECT_EQ(reading("On the bottom right corner: stack the green block on the blue block."),
            "blue block -> bottom right corner\ngreen block -> blue block\n");
  EXPECT_EQ(reading("top side: the yellow block on the red block"),
            "red block -> top side\nyellow block -> red block\n");
}

TEST(InstructionSurface, ListMarkersOfLettersAndArrowsBetweenOrders) {
  EXPECT_EQ(reading("A. Set the green block on the bottom left corner. B. Stack the red block on "
                    "it."),
            "green block -> bottom left corner\nred block -> green block\n");
  EXPECT_EQ(reading("i. move the yellow block to the middle ii. move the blue block to the top "
                    "side"),
            "yellow block -> middle\nblue block -> top side\n");
  EXPECT_EQ(reading("Move the blue block to the top side \xe2\x86\x92 then put the red one on it."),
            "blue block -> top side\nred block -> blue block\n");
  EXPECT_EQ(reading("put the yellow block on the middle -> the green block on the left side"),
            "yellow block -> middle\ngreen block -> left side\n");
}

TEST(InstructionSurface, TheObjectSaidAfterItsPlace) {
  EXPECT_EQ(reading("Set onto the bottom right corner the yellow block."),
            "yellow block -> bottom right corner\n");
  EXPECT_EQ(reading("Move to top side green block, then put on the top left corner the blue one."),
            "green block -> top side\nblue block -> top left corner\n");
  // A place, then a list of objects: not understood (was, and is).
  EXPECT_TRUE(not_understood(reading("Place on the middle the red block and the green block.")));
  // With a second place after the object: not understood (was that place alone, silently).
  EXPECT_TRUE(not_understood(reading("Set on the top side the green block on the yellow block.")));
  // A place said by an arrow pointing at it.
  EXPECT_EQ(reading("bottom left corner <- yellow block; right side <- red block"),
            "yellow block -> bottom left corner\nred block -> right side\n");
}

TEST(InstructionSurface, ABareColourBeforeOnTop) {
  EXPECT_EQ(reading("Put the green block on the top left corner, and then yellow on top."),
            "green block -> top left corner\nyellow block -> green block\n");
  EXPECT_EQ(reading("Place the red block in the middle; next, put blue on top."),
            "red block -> middle\nblue block -> red block\n");
  // After an elliptical "on top" the next bare colour is read too, on the block placed just
  // before (InstructionChains.EachEllipticalOnTopIsOnTheBlockPlacedJustBefore).
  EXPECT_EQ(reading("Set the blue block on the bottom side, then red on top, then yellow on top."),
            "blue block -> bottom side\nred block -> blue block\nyellow block -> red block\n");
  // Nor after a clause whose last order says no place.
  EXPECT_TRUE(not_understood(
      reading("Put the yellow block on the top side and then the red one, then green on top.")));
}

TEST(InstructionSurface, ASpotOfAnAreaSaidWithoutTheArticle) {
  // Was the spot of no area, silently (the table's in C where the block stands there).
  EXPECT_EQ(reading("Put the yellow block on the bottom right corner of counter.", two_rooms()),
            "yellow block -> kitchen counter, bottom right corner\n");
  EXPECT_EQ(reading("move green block to left side of table", two_rooms()),
            "green block -> living room table, left side\n");
  // A name the world lacks stays not understood.
  EXPECT_TRUE(not_understood(reading("Put the red block on the top side of shelf.", two_rooms())));
}

TEST(InstructionSurface, TheObjectASecondVerbDrops) {
  EXPECT_EQ(reading("Pick up the blue block and place on the bottom left corner."),
            "blue block -> bottom left corner\n");
  EXPECT_EQ(reading("Grab the yellow block, then set on the middle."), "yellow block -> middle\n");
  EXPECT_EQ(reading("Take the red block to the kitchen and put on the top right corner of the "
                    "counter.",
                    two_rooms()),
            "red block -> kitchen counter, top right corner\n");
  EXPECT_EQ(reading("Lift the green block and put on top of the red one."),
            "green block -> red block\n");
  // A clause before that gives its object a spot: the second place is no place of that object.
  EXPECT_TRUE(
      not_understood(reading("Put the yellow block on the middle and set on the green block.")));
  // More than one object before: not understood (was read as a stack of them by "it").
  EXPECT_TRUE(not_understood(reading("Take both blocks and put on the middle.")));
  EXPECT_TRUE(
      not_understood(reading("Grab the green and yellow blocks, then set on the top side.")));
  // A clause that names its own object keeps it.
  const std::string own = reading("Take the red block and put the green block on the middle.");
  EXPECT_EQ(own.find("red block -> middle"), std::string::npos) << own;
}

// What stays, what must not move, and remarks that urge (docs/reference-model.md, "What stays,
// what must not move, and trailing remarks").
TEST(InstructionSurface, ABareColourThatStays) {
  EXPECT_EQ(reading("Put the red block on the middle. Blue remains where it is."),
            "red block -> middle\n");
  EXPECT_EQ(reading("Keep yellow in place and move the green block to the top left corner."),
            "green block -> top left corner\n");
  EXPECT_EQ(reading("Put the yellow block on the middle; don't move blue."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Never touch green, and put the red block on the top side."),
            "red block -> top side\n");
  // A colour that stays and is placed too: not understood.
  EXPECT_TRUE(
      not_understood(reading("Leave red where it is and put the red block on the middle.")));
}

TEST(InstructionSurface, ANegatedMoveOfWhatStays) {
  EXPECT_EQ(reading("The yellow block must not be moved; put the blue block on the middle."),
            "blue block -> middle\n");
  EXPECT_EQ(reading("Put the red block in the top right corner. The green and blue blocks "
                    "shouldn't move."),
            "red block -> top right corner\n");
  // The object is placed too, or the negation says where it must not go: not understood.
  EXPECT_TRUE(
      not_understood(reading("The red block should not move. Put the red block on the middle.")));
  EXPECT_TRUE(not_understood(reading("The red block should not be moved onto the blue block.")));
}

TEST(InstructionSurface, TheOthersMustNotMove) {
  EXPECT_EQ(reading("Put the green block on the top left corner. No other block may be moved."),
            "green block -> top left corner\n");
  EXPECT_EQ(reading("Move the red block to the middle, and don't move anything else."),
            "red block -> middle\n");
  EXPECT_EQ(reading("Set the blue block on the bottom left corner. The rest should not be "
                    "touched."),
            "blue block -> bottom left corner\n");
  EXPECT_EQ(reading("Move the blue block to the middle and keep the others precisely where they "
                    "are."),
            "blue block -> middle\n");
  EXPECT_EQ(reading("Put the yellow block on the middle and leave the red block just as it is."),
            "yellow block -> middle\n");
}

TEST(InstructionSurface, RemarksThatOnlyUrge) {
  EXPECT_EQ(reading("Put the yellow block on the middle, quickly please."),
            "yellow block -> middle\n");
  EXPECT_EQ(reading("Stack the red block on the blue one. As soon as possible!"),
            "red block -> blue block\n");
  EXPECT_EQ(reading("green -> top right corner. Urgent."), "green block -> top right corner\n");
  // Urging alone asks for nothing.
  EXPECT_TRUE(not_understood(reading("ASAP please!")));
}

TEST(InstructionSurface, AStackHeadingWithAColon) {
  // Not a fronted place ("on the tower at S, ..."): the levels after it are the stack's.
  EXPECT_EQ(reading("A pile in the bottom left corner: yellow at the bottom, then red, blue on "
                    "top."),
            "yellow block -> bottom left corner\nred block -> yellow block\nblue block -> red "
            "block\n");
  EXPECT_EQ(reading("Stack at the middle: green bottom, red top."),
            "green block -> middle\nred block -> green block\n");
  // A fronted place with a colon is still one.
  EXPECT_EQ(reading("In the middle: stack the blue block on the red block."),
            "red block -> middle\nblue block -> red block\n");
}

TEST(InstructionSurface, AHandOfAnObjectsSideIsNotTheAreasSide) {
  // "hand" is dropped before a side or corner of the area, not before one of an object: there the
  // reading stays as it was without the rule (was on the block, or the area's side, silently).
  EXPECT_EQ(reading("Set the yellow block on the bottom right hand corner."),
            reading("Set the yellow block on the bottom right corner."));
  EXPECT_EQ(reading("Put the red block on the blue block's left hand side.").substr(0, 6),
            "error:");
  EXPECT_EQ(reading("Move the green block to the yellow block's right-hand side.").substr(0, 6),
            "error:");
  EXPECT_NE(reading("Put the red block on the right hand side of the blue block."),
            reading("Put the red block on the right side."));
}

}  // namespace
}  // namespace lipbench::llm::reference
