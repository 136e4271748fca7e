#pragma once
// std::regex with the regex's ctype facet looked up once instead of on every character test.
//
// libstdc++'s std::regex_traits<char> calls std::use_facet (a locale lookup and a dynamic_cast)
// inside isctype, lookup_classname and translate_nocase, and its matcher calls
// lookup_classname("w") and isctype on both sides of every `\b` it tests. FacetCachingRegexTraits
// answers the same questions from the same facet of the same locale, found once per imbue: every
// pattern matches exactly what it matches with std::regex.

#include <iterator>
#include <locale>
#include <regex>
#include <string>

namespace lipbench {

/// std::regex_traits<char> whose character classification, word class and case folding use a
/// ctype facet cached at construction and at every imbue (the results are the base class's).
class FacetCachingRegexTraits : public std::regex_traits<char> {
 public:
  /// Traits for the global locale, as std::regex_traits<char>.
  FacetCachingRegexTraits() { cache(); }

  /// Switches to `locale` and re-caches its facet; returns the previous locale.
  locale_type imbue(locale_type locale) {
    locale_type previous = std::regex_traits<char>::imbue(locale);
    cache();
    return previous;
  }

  /// True when `c` belongs to the class `mask` (as std::regex_traits<char>::isctype).
  bool isctype(char c, char_class_type mask) const {
    return ctype_->is(mask._M_base, c) ||
           ((mask._M_extended & char_class_type::_S_under) != 0 && c == underscore_);
  }

  /// The class named by [first, last) (as std::regex_traits<char>::lookup_classname); the word
  /// class "w", which every `\b` asks for, without a lookup.
  template <typename ForwardIterator>
  char_class_type lookup_classname(ForwardIterator first, ForwardIterator last,
                                   bool icase = false) const {
    if (first != last && std::next(first) == last && *first == 'w') return word_class_;
    return std::regex_traits<char>::lookup_classname(first, last, icase);
  }

  /// `c` in lower case (as std::regex_traits<char>::translate_nocase).
  char translate_nocase(char c) const { return ctype_->tolower(c); }

 private:
  void cache() {
    ctype_ = &std::use_facet<std::ctype<char>>(_M_locale);
    underscore_ = ctype_->widen('_');
    static constexpr char kWord[] = "w";
    word_class_ = std::regex_traits<char>::lookup_classname(kWord, kWord + 1);
  }

  const std::ctype<char>* ctype_ = nullptr;  // owned by _M_locale, which this object holds
  char underscore_ = '_';
  char_class_type word_class_{};
};

/// A compiled regular expression (ECMAScript by default) matching as std::regex does.
using Regex = std::basic_regex<char, FacetCachingRegexTraits>;
/// The matches of a Regex in a std::string, in order (as std::sregex_iterator).
using RegexIterator =
    std::regex_iterator<std::string::const_iterator, char, FacetCachingRegexTraits>;

}  // namespace lipbench
