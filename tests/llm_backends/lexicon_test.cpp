// Tests of the reference model's WordNet lexicon (llm_backends/reference/lexicon.h): colour terms
// through the colour hierarchy, object kinds through hypernyms, domain verbs, thread safety.

#include "llm_backends/reference/lexicon.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

namespace lipbench::llm::reference {
namespace {

TEST(Lexicon, ColourNounsReachTheFourColoursThroughHypernyms) {
  Lexicon lexicon;
  EXPECT_EQ(lexicon.colour_of("crimson"), "red");
  EXPECT_EQ(lexicon.colour_of("Scarlet"), "red");
  EXPECT_EQ(lexicon.colour_of("navy"), "blue");
  EXPECT_EQ(lexicon.colour_of("cerulean"), "blue");
  EXPECT_EQ(lexicon.colour_of("emerald"), "green");
  EXPECT_EQ(lexicon.colour_of("amber"), "yellow");
  EXPECT_EQ(lexicon.colour_of("green"), "green");
}

TEST(Lexicon, ColourAdjectivesAndCompoundsTakeTheirHead) {
  Lexicon lexicon;
  EXPECT_EQ(lexicon.colour_of("golden"), "yellow");  // {gold, golden, ...} -> gold -> yellow
  EXPECT_EQ(lexicon.colour_of("reddish"), "red");
  EXPECT_EQ(lexicon.colour_of("sky-blue"), "blue");
  EXPECT_EQ(lexicon.colour_of("lime-green"), "green");
  EXPECT_EQ(lexicon.colour_of("grass-coloured"), "green");
}

TEST(Lexicon, WordsThatAreNotOneOfTheFourColoursHaveNone) {
  Lexicon lexicon;
  EXPECT_EQ(lexicon.colour_of("purple"), "");
  EXPECT_EQ(lexicon.colour_of("indigo"), "");  // WordNet: a kind of violet
  EXPECT_EQ(lexicon.colour_of("lower"), "");   // "low" shares a synset with "blue" (sad)
  EXPECT_EQ(lexicon.colour_of("table"), "");
  EXPECT_TRUE(lexicon.is_colour_term("purple"));
  EXPECT_FALSE(lexicon.is_colour_term("wooden"));
}

TEST(Lexicon, ThingsHaveTheColourTheirGlossesName) {
  Lexicon lexicon;
  EXPECT_EQ(lexicon.colour_of_thing("sky"), "blue");  // blue: "the color of the clear sky"
  EXPECT_EQ(lexicon.colour_of_thing("lemon"), "yellow");
  EXPECT_EQ(lexicon.colour_of_thing("banana"), "yellow");
  EXPECT_EQ(lexicon.colour_of_thing("grass"), "green");
  EXPECT_EQ(lexicon.colour_of_thing("strawberry"), "red");
  EXPECT_EQ(lexicon.colour_of_thing("sea"), "blue");  // hand addition
  EXPECT_EQ(lexicon.colour_of_thing("coal"), "");
}

TEST(Lexicon, ColourTemperatureAdjectivesNameTheirColours) {
  Lexicon lexicon;
  EXPECT_EQ(lexicon.colour_class("warm"), (std::vector<std::string>{"red", "yellow"}));
  EXPECT_EQ(lexicon.colour_class("cool"), (std::vector<std::string>{"blue", "green"}));
  EXPECT_TRUE(lexicon.colour_class("heavy").empty());
}

TEST(Lexicon, ObjectNounsAreBlocksOrBowlsByTheirHypernyms) {
  Lexicon lexicon;
  EXPECT_EQ(lexicon.kind_of("cube"), "block");
  EXPECT_EQ(lexicon.kind_of("cubes"), "block");
  EXPECT_EQ(lexicon.kind_of("brick"), "block");
  EXPECT_EQ(lexicon.kind_of("cuboid"), "block");
  EXPECT_EQ(lexicon.kind_of("box"), "block");  // hand addition
  EXPECT_EQ(lexicon.kind_of("dish"), "bowl");
  EXPECT_EQ(lexicon.kind_of("basin"), "bowl");
  EXPECT_EQ(lexicon.kind_of("pot"), "bowl");
  EXPECT_EQ(lexicon.kind_of("corner"), "");
  EXPECT_EQ(lexicon.kind_of("tower"), "");
  EXPECT_EQ(lexicon.kind_of("elephant"), "");
}

TEST(Lexicon, VerbsNameTheActionsOfTheDomain) {
  Lexicon lexicon;
  EXPECT_EQ(lexicon.action_of("relocate"), Action::place);
  EXPECT_EQ(lexicon.action_of("settled"), Action::place);
  EXPECT_EQ(lexicon.action_of("lay"), Action::place);
  EXPECT_EQ(lexicon.action_of("heap"), Action::stack);
  EXPECT_EQ(lexicon.action_of("stack"), Action::stack);
  EXPECT_EQ(lexicon.action_of("exchange"), Action::swap);
  EXPECT_EQ(lexicon.action_of("fill"), Action::fill);
  EXPECT_EQ(lexicon.action_of("collect"), Action::gather);
  EXPECT_EQ(lexicon.action_of("sing"), Action::none);
}

TEST(Lexicon, InflectedAndIrregularFormsReachTheirBaseForms) {
  Lexicon lexicon;
  EXPECT_EQ(lexicon.kind_of("dishes"), "bowl");             // rule -shes -> -sh
  EXPECT_EQ(lexicon.kind_of("bricks"), "block");            // rule -s
  EXPECT_EQ(lexicon.action_of("laid"), Action::place);      // exception list: laid -> lay
  EXPECT_EQ(lexicon.action_of("stacking"), Action::stack);  // rule -ing
  EXPECT_EQ(lexicon.action_of("heaped"), Action::stack);    // rule -ed
  EXPECT_EQ(lexicon.colour_of("redder"), "red");            // exception list: redder -> red
  EXPECT_EQ(lexicon.colour_of("greenest"), "green");        // rule -est
  EXPECT_FALSE(lexicon.known("blockz"));
}

TEST(Lexicon, ConcurrentLookupsAgree) {
  Lexicon first, second;
  const std::vector<std::string> words{"crimson",   "azure",       "jade",       "saffron",
                                       "vermilion", "ultramarine", "chartreuse", "canary"};
  std::vector<std::string> seen(words.size() * 4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      const Lexicon& lexicon = t % 2 ? first : second;
      for (std::size_t i = 0; i < words.size(); ++i)
        seen[static_cast<std::size_t>(t) * words.size() + i] = lexicon.colour_of(words[i]);
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < words.size(); ++i) {
    for (int t = 1; t < 4; ++t)
      EXPECT_EQ(seen[static_cast<std::size_t>(t) * words.size() + i], seen[i]);
    EXPECT_FALSE(seen[i].empty()) << words[i];
  }
}

}  // namespace
}  // namespace lipbench::llm::reference
