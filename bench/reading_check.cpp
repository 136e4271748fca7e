// Reading accuracy of the reference model (docs/reference-model.md, "Measuring generality"): for
// every trial of the named experiments it renders the observation a planner would put into its
// prompt, lets the model read the instruction in the part of the world a run's reading sees
// (reading_world, parse_instruction; resolve_goal) and plan for its
// reading (derive_skill_list), and checks the formal goal of the trial on the final state of that
// plan. One JSON line per trial on stdout:
//   {"trial", "reading": "right"|"wrong"|"not_understood"|"no_plan", "claims_done", "detail",
//    "read_us", "normalized"}  (normalized: the instruction in the model's canonical words)
// "claims_done" is true when the model's plan is empty (it would answer that the instruction is
// accomplished) although the goal does not hold. read_us is the time of the reading [µs]
// (normalization and parse, uncached; the first reading of a word also looks it up in WordNet).
//
// Usage: lipbench_reading_check [--scenarios DIR] [--clauses link-grammar] EXPERIMENT...
//        lipbench_reading_check [--scenarios DIR] --read TRIAL_ID < sentences
// --clauses link-grammar (when built with liblink-grammar) splits every sentence of the normalized
// instruction into clauses at the verb and sentence conjunctions of CMU Link Grammar's first
// linkage, each then read as a sentence of its own, instead of the clause grammar's own split: the
// measurement of docs/reference-model.md ("Link Grammar, measured"). Its lines add "split_us".
// The second form reads each line of stdin as an instruction in the world of the trial and prints
// its normalized text and the placements of the reading (for trying sentences by hand).

#include <chrono>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "harness/goal.h"
#include "harness/observation.h"
#include "llm_backends/reference/formats.h"
#include "llm_backends/reference/instruction.h"
#include "llm_backends/reference/lexicon.h"
#include "llm_backends/reference/symbolic_plan.h"
#include "llm_backends/reference/world_text.h"
#include "scenarios/scenario.h"

#ifdef LIPBENCH_HAVE_LINK_GRAMMAR
#include <link-grammar/link-includes.h>
#endif

namespace {

using namespace lipbench;
using namespace lipbench::llm::reference;

/// The harness state a text world describes (names are the same on both sides).
WorldState to_state(const TextWorld& world, const WorldState& initial) {
  WorldState state = initial;
  for (const auto& o : world.objects) {
    switch (o.location.kind) {
      case TextLocation::Kind::spot:
        state.objects[o.name] = OnSpot{o.location.area, o.location.name};
        break;
      case TextLocation::Kind::object:
        state.objects[o.name] = OnObject{o.location.name};
        break;
      case TextLocation::Kind::robot:
        state.objects[o.name] = OnRobot{o.location.name};
        break;
    }
  }
  return state;
}

#ifdef LIPBENCH_HAVE_LINK_GRAMMAR
/// Clause boundaries from CMU Link Grammar (the English dictionary of
/// link-grammar-dictionaries-en): the words its first linkage marks as conjunctions of verbs
/// ("and.j-v"), of sentences ("and.ij") or a comma joining verb phrases (",.j").
class LinkGrammarClauses {
 public:
  LinkGrammarClauses() : dict_(dictionary_create_lang("en")), options_(parse_options_create()) {
    if (!dict_) throw std::runtime_error("cannot open the Link Grammar English dictionary");
    parse_options_set_verbosity(options_, 0);
    parse_options_set_max_parse_time(options_, 10);
  }
  ~LinkGrammarClauses() {
    parse_options_delete(options_);
    dictionary_delete(dict_);
  }
  LinkGrammarClauses(const LinkGrammarClauses&) = delete;
  LinkGrammarClauses& operator=(const LinkGrammarClauses&) = delete;

  /// The normalized instruction with every sentence split into its clauses, one sentence each
  /// (". "); a sentence with a colon, or without a linkage, is kept whole.
  std::string split(const std::string& normalized) {
    std::string out, piece;
    for (std::size_t i = 0; i <= normalized.size(); ++i) {
      const char c = i < normalized.size() ? normalized[i] : '.';
      if (c != '.' && c != ';') {
        piece += c;
        continue;
      }
      for (const auto& clause : clauses(piece)) {
        const auto b = clause.find_first_not_of(" ,");
        if (b != std::string::npos) out += (out.empty() ? "" : ". ") + clause.substr(b);
      }
      piece.clear();
    }
    return out + ".";
  }

 private:
  std::vector<std::string> clauses(const std::string& sentence) {
    if (sentence.find(':') != std::string::npos ||
        sentence.find_first_not_of(' ') == std::string::npos)
      return {sentence};
    Sentence parsed = sentence_create(sentence.c_str(), dict_);
    int linkages = sentence_parse(parsed, options_);
    if (linkages <= 0) {
      parse_options_set_min_null_count(options_, 1);
      parse_options_set_max_null_count(options_, sentence_length(parsed));
      linkages = sentence_parse(parsed, options_);
      parse_options_set_min_null_count(options_, 0);
      parse_options_set_max_null_count(options_, 0);
    }
    std::vector<std::string> out;
    if (linkages > 0) {
      Linkage linkage = linkage_create(0, parsed, options_);
      std::size_t from = 0;
      for (WordIdx w = 0; w < linkage_get_num_words(linkage); ++w) {
        const std::string word = linkage_get_word(linkage, w);
        if (!(word.ends_with(".j-v") || word.ends_with(".ij") || word == ",.j")) continue;
        const auto start = static_cast<std::size_t>(linkage_get_word_byte_start(linkage, w));
        const auto end = static_cast<std::size_t>(linkage_get_word_byte_end(linkage, w));
        out.push_back(sentence.substr(from, start - from));
        from = end;
      }
      out.push_back(sentence.substr(from));
      linkage_delete(linkage);
    } else {
      out.push_back(sentence);
    }
    sentence_delete(parsed);
    return out;
  }

  Dictionary dict_;
  Parse_Options options_;
};
#else
/// Without liblink-grammar the clause split of Link Grammar is not available.
class LinkGrammarClauses {
 public:
  LinkGrammarClauses() { throw std::runtime_error("built without liblink-grammar"); }
  std::string split(const std::string& normalized) { return normalized; }
};
#endif

nlohmann::json check(const Trial& trial, const Lexicon& lexicon, LinkGrammarClauses* link_grammar) {
  nlohmann::json line{{"trial", trial.id}, {"claims_done", false}};
  auto world = parse_world_text(render_observation(trial.env, trial.initial));
  if (!world) {
    line["reading"] = "not_understood";
    line["detail"] = "observation: " + world.error().message;
    return line;
  }
  const auto start = std::chrono::steady_clock::now();
  std::string normalized = normalize_instruction(trial.text, lexicon);
  if (link_grammar) {
    const auto split_start = std::chrono::steady_clock::now();
    normalized = link_grammar->split(normalized);
    line["split_us"] = std::chrono::duration_cast<std::chrono::microseconds>(
                           std::chrono::steady_clock::now() - split_start)
                           .count();
  }
  // The part of the world a planner run's reading sees (ReferenceContext::goal_for).
  auto goal = parse_normalized_instruction(normalized, reading_world(*world));
  line["read_us"] = std::chrono::duration_cast<std::chrono::microseconds>(
                        std::chrono::steady_clock::now() - start)
                        .count();
  line["normalized"] = normalized;
  if (!goal) {
    line["reading"] = "not_understood";
    line["detail"] = goal.error().message;
    return line;
  }
  auto plan = derive_skill_list(*world, resolve_goal(*world, *goal));
  if (!plan) {
    line["reading"] = "no_plan";
    line["detail"] = "the model finds no plan for its reading";
    return line;
  }
  TextWorld final_world = *world;
  for (const auto& skill : *plan) apply_skill(final_world, skill);
  GoalCheck result = evaluate(trial.goal, trial.env, to_state(final_world, trial.initial));
  line["reading"] = result.satisfied ? "right" : "wrong";
  line["claims_done"] = plan->empty() && !result.satisfied;
  std::string detail;
  for (const auto& u : result.unsatisfied) detail += (detail.empty() ? "" : "; ") + u;
  line["detail"] = detail;
  return line;
}

/// One line per placement of the reading of `text` in `world` ("object -> target"), or the error.
std::string describe_reading(const std::string& text, const TextWorld& world,
                             const Lexicon& lexicon) {
  const std::string normalized = normalize_instruction(text, lexicon);
  std::string out = "  normalized: " + normalized + "\n";
  auto goal = parse_normalized_instruction(normalized, reading_world(world));
  if (!goal) return out + "  error: " + goal.error().message + "\n";
  for (const auto& p : goal->placements) {
    out += "  " + p.object + " -> " + (p.target.area.empty() ? "" : p.target.area + ", ") +
           p.target.name + "\n";
  }
  for (const auto& c : goal->choices) {
    out += "  distinct:";
    for (const auto& o : c.objects) out += " " + o + ";";
    out += " among";
    for (const auto& spot : c.spots) out += " " + spot + ";";
    if (!c.area.empty()) out += " of " + c.area;
    out += "\n";
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = default_scenarios_dir();
  std::vector<std::string> experiments;
  std::string read_in, clauses = "own";
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--scenarios" && i + 1 < argc) {
      dir = argv[++i];
    } else if (arg == "--clauses" && i + 1 < argc) {
      clauses = argv[++i];
      if (clauses != "link-grammar" && clauses != "own") {
        std::cerr << "--clauses: expected link-grammar or own, got '" << clauses << "'\n";
        return 1;
      }
    } else if (arg == "--read" && i + 1 < argc) {
      read_in = argv[++i];
    } else {
      experiments.push_back(arg);
    }
  }
  auto catalog = ScenarioCatalog::load(dir);
  if (!catalog) {
    std::cerr << catalog.error().message << "\n";
    return 1;
  }
  const Lexicon lexicon;
  std::unique_ptr<LinkGrammarClauses> link_grammar;
  if (clauses == "link-grammar") link_grammar = std::make_unique<LinkGrammarClauses>();
  if (!read_in.empty()) {
    const std::string experiment = read_in.substr(0, read_in.find(':'));
    for (const Trial* t : catalog->trials_of(experiment)) {
      if (t->id != read_in) continue;
      auto world = parse_world_text(render_observation(t->env, t->initial));
      if (!world) {
        std::cerr << world.error().message << "\n";
        return 1;
      }
      for (std::string line; std::getline(std::cin, line);) {
        if (!line.empty()) std::cout << line << "\n" << describe_reading(line, *world, lexicon);
      }
      return 0;
    }
    std::cerr << "no trial '" << read_in << "'\n";
    return 1;
  }
  for (const auto& e : experiments) {
    auto trials = catalog->trials_of(e);
    if (trials.empty()) {
      std::cerr << "no trial in experiment '" << e << "'\n";
      return 1;
    }
    for (const Trial* t : trials)
      std::cout << check(*t, lexicon, link_grammar.get()).dump() << "\n";
  }
  return 0;
}
