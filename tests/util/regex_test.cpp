#include "util/regex.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace lipbench {
namespace {

/// Every match of the pattern in the text (position, length, text) with the given traits.
template <typename Pattern, typename Iterator>
std::vector<std::string> matches_of(const std::string& pattern, const std::string& text,
                                    std::regex_constants::syntax_option_type flags) {
  const Pattern compiled(pattern, flags);
  std::vector<std::string> found;
  for (Iterator it(text.begin(), text.end(), compiled), end; it != end; ++it) {
    found.push_back(std::to_string(it->position()) + ":" + it->str());
  }
  return found;
}

TEST(Regex, MatchesWhatStdRegexMatchesAtWordBoundariesClassesAndIgnoringCase) {
  const std::vector<std::string> patterns{R"(\bblock\b)",
                                          R"(\Bloc)",
                                          R"(\w+)",
                                          R"([[:alpha:]_]+)",
                                          R"([[:w:]]+)",
                                          R"(\d+\b)",
                                          R"([^[:space:]]+)",
                                          R"(\bRED\b)",
                                          R"([A-Z]+)",
                                          R"(\s\S)",
                                          R"([[:upper:]][[:lower:]]*)",
                                          R"(\bthe_\w*)",
                                          R"([[:punct:]]+)"};
  const std::vector<std::string> texts{"put the red block on the blue_block, then blocks 12 and 3.",
                                       "Red BLOCK red\tblock_2 \xc3\xa9t\xc3\xa9 block\xe2\x80\x94"
                                       "block the_end",
                                       "",
                                       "_",
                                       "a",
                                       "!!?"};
  for (const auto flags : {std::regex::ECMAScript, std::regex::ECMAScript | std::regex::icase}) {
    for (const auto& pattern : patterns) {
      for (const auto& text : texts) {
        EXPECT_EQ((matches_of<Regex, RegexIterator>(pattern, text, flags)),
                  (matches_of<std::regex, std::sregex_iterator>(pattern, text, flags)))
            << pattern << " in '" << text << "'";
      }
    }
  }
}

TEST(Regex, ReplacesAndSearchesAsStdRegex) {
  const Regex far(R"(\b(?:far|very) (left|right)\b)", Regex::icase);
  EXPECT_EQ(std::regex_replace(std::string("the Far left and very right sides"), far, "$1"),
            "the left and right sides");
  std::smatch match;
  const std::string text = "stack the green block";
  ASSERT_TRUE(std::regex_search(text, match, Regex(R"(\b(\w+) block\b)")));
  EXPECT_EQ(match[1].str(), "green");
  EXPECT_FALSE(std::regex_search(std::string("greenblock"), Regex(R"(\bblock\b)")));
}

TEST(Regex, ImbueKeepsTheClassesOfTheNewLocale) {
  Regex pattern;
  pattern.imbue(std::locale::classic());
  pattern.assign(R"(\b\w+\b)");
  std::smatch match;
  const std::string text = "  word_1 ";
  ASSERT_TRUE(std::regex_search(text, match, pattern));
  EXPECT_EQ(match.str(), "word_1");
}

}  // namespace
}  // namespace lipbench
