#pragma once
// The reference model's vocabulary, looked up in WordNet (the installed database, Debian
// `wordnet-base`, through the C library of `wordnet-dev`) with a few documented hand additions:
// colour terms to the four colours, object nouns to block or bowl, verbs to the actions of the
// domain. Documented in docs/reference-model.md ("The lexicon").

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace lipbench::llm::reference {

/// What a verb asks for in the blocks domain.
enum class Action {
  none,     ///< not an action of the domain
  place,    ///< put, place, set, move, carry, drop, ... (moves an object somewhere)
  stack,    ///< stack, pile, heap (puts objects on each other)
  swap,     ///< swap, exchange, switch (objects trade places)
  fill,     ///< fill (puts objects into a container)
  empty,    ///< empty (takes objects out of a container)
  gather,   ///< gather, collect (brings objects together)
  arrange,  ///< arrange, line up, order (places several objects in a pattern)
};

/// Word classes from WordNet. Every lookup is cached per word; the lexicon is thread-safe (the
/// WordNet C library keeps global state: every call into it holds one process-wide lock, the
/// only piece of shared state, which guards the library and nothing of ours).
class Lexicon {
 public:
  /// Opens the WordNet database; throws std::runtime_error when it cannot be opened.
  Lexicon();
  ~Lexicon();
  Lexicon(const Lexicon&) = delete;
  Lexicon& operator=(const Lexicon&) = delete;

  /// "red", "blue", "yellow" or "green" for a colour term: a colour noun whose hypernym chain
  /// reaches one of the four (crimson, navy, emerald, amber), an adjective whose WordNet synset
  /// holds such a noun (golden -> gold -> yellow), or a compound whose head is one (sky-blue,
  /// blood-red, "X-coloured" with X a thing of that colour). Empty for anything else.
  std::string colour_of(const std::string& word) const;

  /// The colour a thing is known for ("the colour of a lemon"): its own colour when it is a
  /// colour term, else the colour whose WordNet gloss names the thing (blue: "the color of the
  /// clear sky"), else the first of the four named in the gloss of the thing's earliest noun sense
  /// that names one (lemon: "yellow oval fruit"). Empty when WordNet does not say.
  std::string colour_of_thing(const std::string& noun) const;

  /// The colour of a noun used as a modifier of an object noun ("the lime cube", "the tomato
  /// block"): colour_of_thing, but only from a definition that describes the thing by its colour
  /// in its first five words (lime, "the green acidic fruit ..."; banana, "elongated
  /// crescent-shaped yellow fruit"), and only for a noun WordNet knows. Empty otherwise.
  std::string colour_of_modifier(const std::string& noun) const;

  /// The colours an adjective of colour temperature stands for, from the gloss of its colour
  /// sense ("warm": "(color) inducing the impression of warmth; used especially of reds and
  /// oranges and yellows" -> red, yellow; "cool" -> green, blue); in the order red, blue, yellow,
  /// green. Empty for other words.
  std::vector<std::string> colour_class(const std::string& adjective) const;

  /// "block" or "bowl" for a noun (singular or plural) whose most frequent sense is a kind of
  /// vessel or dish (bowl, basin, cup, pot) or a kind of solid shape, block or building material
  /// (cube, cuboid, brick); empty otherwise. Domain place words are never kinds.
  std::string kind_of(const std::string& noun) const;

  /// The action a verb (any inflection) names: its WordNet senses are troponyms of put/place or of
  /// move/displace (place), share a synset with stack/pile (stack), and so on.
  Action action_of(const std::string& verb) const;

  /// The colour of a word WordNet does not know at all, by its stem: the colour of the word below
  /// one of the four colours (hyponym closure) that shares the longest prefix with it, at least
  /// five letters and half the word ("viridian" -> viridity, a word of green#n1 -> green). Empty
  /// when WordNet knows the word, or no stem matches, or two colours match equally well.
  std::string colour_by_stem(const std::string& word) const;

  /// The spatial relation a word names: "opposite", "below", "above", "left", "right" or
  /// "adjacent". The relation words themselves, the words of their synsets (beneath -> below),
  /// else the first relation word a gloss of the word's adjective or adverb senses names
  /// (kitty-corner: "slanted across a polygon on a diagonal line" -> opposite). Empty for others.
  std::string relation_of(const std::string& word) const;

  /// True for any colour term, also of colours other than the four (purple, white, orange): a noun
  /// whose hypernym chain reaches WordNet's color (the visual property), or an adjective whose
  /// synset holds one.
  bool is_colour_term(const std::string& word) const;

  /// True when WordNet knows the word in some part of speech (or it is a word of the domain).
  bool known(const std::string& word) const;

  /// True when the most frequent noun sense of `noun` is `ancestor`'s most frequent noun sense or
  /// below it (hypernym closure): "kitchenette" is a kind of "kitchen". False for words WordNet
  /// does not know as nouns.
  bool is_kind_of(const std::string& noun, const std::string& ancestor) const;

 private:
  /// colour_of_thing, or (modifier) colour_of_modifier: a colour named early in a definition.
  std::string thing_colour(const std::string& noun, bool earliest_sense) const;

  struct Caches;
  std::unique_ptr<Caches> caches_;
};

}  // namespace lipbench::llm::reference
