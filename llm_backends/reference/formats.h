#pragma once
// The prompt formats the reference model answers, and the machinery they share: reading prompt
// sections, the world as the model remembers it (with location noise), its plan for an
// instruction, and seeded corruption of names in free text. Each built-in planner's prompt format
// is one PromptFormat, recognised by a marker line at the top of the prompt.

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "llm_backends/reference/lexicon.h"
#include "llm_backends/reference/prompt_reading.h"
#include "llm_backends/reference/reference_model.h"
#include "llm_backends/reference/symbolic_plan.h"
#include "llm_backends/reference/world_text.h"
#include "util/bounded_memo.h"
#include "util/result.h"

namespace lipbench::llm::reference {

/// A deterministic 64-bit hash (FNV-1a) of text and a salt, for seeding the error channels.
std::uint64_t hash_text(std::string_view text, std::uint64_t salt);
/// hash_text continued over more text: hash_more(hash_text(a, salt), b) == hash_text(a + b, salt).
std::uint64_t hash_more(std::uint64_t hash, std::string_view text);

/// The first output of std::mt19937_64(seed), computed from the 157 seeded words it depends on
/// (the generator seeds 312 and twists them all before its first output).
std::uint64_t first_output(std::uint64_t seed);

/// A generator of std::mt19937_64's range that gives one value, the first output of
/// std::mt19937_64(seed): a distribution that takes one output of such an engine
/// (std::uniform_real_distribution<double>) draws from it what it draws from the engine. A second
/// call is a programmer error (std::logic_error).
class FirstOutputGenerator {
 public:
  using result_type = std::mt19937_64::result_type;
  explicit FirstOutputGenerator(std::uint64_t seed) : value_(first_output(seed)) {}
  static constexpr result_type min() { return std::mt19937_64::min(); }
  static constexpr result_type max() { return std::mt19937_64::max(); }
  result_type operator()();

 private:
  result_type value_;
  bool used_ = false;
};

/// std::uniform_real_distribution<double>(0, 1) drawn once from std::mt19937_64(seed), through
/// FirstOutputGenerator. Equal to the library's draw for every seed.
double first_uniform_draw(std::uint64_t seed);

/// hash_text of texts that share long prefixes with texts hashed before (the prompts of a
/// dialogue repeat its header, history and chat): a text resumes from the hash state recorded at
/// the last checkpoint (every kStride characters) within the longest prefix it shares with one of
/// the recent texts of its salt. hash() equals hash_text for every text and salt. Thread-safe;
/// it holds at most `capacity` recent texts (the oldest is replaced), each with its states.
class PrefixHashes {
 public:
  explicit PrefixHashes(std::size_t capacity = 64) : capacity_(capacity) {}

  /// hash_text(text, salt).
  std::uint64_t hash(std::string_view text, std::uint64_t salt) const;

  /// Characters between two recorded states.
  static constexpr std::size_t kStride = 64;
  /// Texts shorter than this are hashed directly and not recorded.
  static constexpr std::size_t kShortest = 512;

 private:
  /// A text hashed before; states[i] is the hash of its first i * kStride characters. Entries
  /// of one text under several salts share the text.
  struct Recent {
    std::uint64_t salt = 0;
    std::shared_ptr<const std::string> text;
    std::vector<std::uint64_t> states;
  };
  std::size_t capacity_;
  mutable std::mutex mutex_;
  mutable std::vector<std::shared_ptr<const Recent>> recent_;
  mutable std::size_t oldest_ = 0;  ///< the entry replaced next once recent_ is full
};

/// The text between a line equal to `header` and the next line that starts with '[' (or the end).
std::string section_after(const std::string& prompt, const std::string& header);
/// The rest of the line after the last line that starts with `key` (e.g. "Instruction: ").
std::string last_value(const std::string& prompt, const std::string& key);
/// The items of the numbered lines ("1. x") right after the last line equal to `header`.
std::vector<std::string> numbered_after(const std::string& prompt, const std::string& header);

/// Values computed once by pure functions, by text key (BoundedMemo, at most `capacity`
/// entries). Values are held shared, so a caller that only looks at one (shared()) copies
/// nothing.
template <typename Value>
class Memo {
 public:
  explicit Memo(std::size_t capacity = 4096) : values_(capacity) {}

  /// The value of `key`, computed by `compute()` on its first use (BoundedMemo::get: a key that
  /// another thread is computing is waited for).
  template <typename Compute>
  Value get(const std::string& key, Compute&& compute) const {
    return *shared(key, std::forward<Compute>(compute));
  }

  /// get() without the copy: the held value (which stays valid while the caller holds it).
  template <typename Compute>
  std::shared_ptr<const Value> shared(const std::string& key, Compute&& compute) const {
    return values_.get(key, [&] { return std::make_shared<const Value>(compute()); });
  }

 private:
  BoundedMemo<std::shared_ptr<const Value>> values_;
};

/// A text that identifies a world completely (every area, robot and object field), for memo keys.
std::string world_key(const TextWorld& world);
/// The part of a world that reading an instruction looks at: areas (names, rooms, spots and
/// handover marks), robots (names, kinds and areas: where a held object is; an arm's base and
/// reach: where it stands) and objects (names and locations). Goals are read
/// from it (ReferenceContext::goal_for) and memoised by its world_key, so a reading that looked
/// at another field would see it empty.
TextWorld reading_world(const TextWorld& world);

/// What reference models may share, as it depends on neither the world nor the noise: the lexicon
/// and the instructions' texts in the model's canonical words. Every model one backend registry
/// makes shares one, so that a process making many models (a reproduction's runs, a
/// calibration's evaluations, the repeats of a run) reads each instruction's words once.
class InstructionWords {
 public:
  /// Opens the lexicon (throws std::runtime_error without the WordNet database).
  InstructionWords() = default;
  /// The instruction in the model's canonical words (normalize_instruction), memoised by text.
  std::string normalized(const std::string& instruction) const;

 private:
  Lexicon lexicon_;
  Memo<std::string> normalized_;  ///< by instruction text
};

/// What a task text is to the model. An instruction is a user's wording, which the reading
/// channels may misread. A statement is a reading already made, written in the model's canonical
/// words ("Our task, as I read it: put the red block in the blue bowl; ..."; stated_goal): a
/// speaker that takes it up takes it as written, since its errors were made when it was first
/// read. A second reading is the instruction read again (after feedback that the first reading
/// led nowhere): the reading channels act on it as on the first, with draws of their own, so a
/// second reading misreads at the same rates, independently of the first.
enum class TaskText { instruction, statement, second_reading };

/// The transfers between areas a plan makes right whatever the transfer_slip channel draws: the
/// environment's feedback has shown the model that they went wrong.
struct RightTransfers {
  bool all = false;               ///< every transfer of the plan
  std::set<std::string> objects;  ///< the transfers of these objects
  bool none() const { return !all && objects.empty(); }
};

/// What the formats share: the noise settings and the model's reasoning on the prompt's world.
/// Worlds, goals and plans are memoised by their texts: the prompts of a trial repeat the same
/// observation and instruction many times.
class ReferenceContext {
 public:
  /// A context with these error-channel rates and seed, reading instructions' words with
  /// `words` (which must outlive it; contexts of one model, and models, share it).
  ReferenceContext(const ReferenceNoise& noise, const InstructionWords& words)
      : noise_(noise), words_(words) {}

  const ReferenceNoise& noise() const { return noise_; }
  /// The observation as the model remembers it: with location noise, some objects are believed to
  /// be on another free spot of their area. std::nullopt when the text is not an observation.
  std::optional<TextWorld> remembered_world(const std::string& observation) const;
  /// The prompt's observation (prompt_reading.h's scene_of), its reading memoised with the
  /// remembered worlds.
  std::string scene_of(const std::string& prompt) const;
  /// The model's skill list for the task text from the world; std::nullopt when it does not
  /// understand the text or finds no plan.
  /// Its transfers slip as as_planned says, except those in `right`.
  std::optional<std::vector<PlanSkill>> plan_for(const TextWorld& world, const std::string& task,
                                                 TaskText kind = TaskText::instruction,
                                                 const RightTransfers& right = {}) const;
  /// The goal the task text asks for in the world (parse_instruction). An instruction is read as
  /// misread by the misread and containment_misread channels and as location_noise grounds spot
  /// names that several areas share (misground_shared_places), a second reading likewise with
  /// draws of its own; a statement is taken as written.
  /// The error says what the model did not understand ("I do not understand '...'").
  Result<GoalSpec> goal_for(const TextWorld& world, const std::string& task,
                            TaskText kind = TaskText::instruction) const;
  /// A skill list the model derived from `world` for the instruction, as it plans transfers
  /// between areas: with the transfer_slip channel some transfers slip (slip_transfers). A
  /// transfer slips alike in every plan of the instruction that holds it (its draws depend on
  /// the instruction, the object, the destination and the seed).
  /// The transfers in `right` are planned right.
  std::vector<PlanSkill> as_planned(std::vector<PlanSkill> skills, const TextWorld& world,
                                    const std::string& instruction,
                                    const RightTransfers& right = {}) const;
  /// The seed of the instruction's transfer draws (slip_transfers, drop_transfer_edges): the
  /// skill list and the dependency graph of one instruction misplan the same transfers.
  std::uint64_t transfer_seed(const std::string& instruction) const;
  /// The instruction in the model's canonical words (InstructionWords::normalized).
  std::string normalized(const std::string& instruction) const {
    return words_.normalized(instruction);
  }
  /// Why the model has no plan for the instruction in the world: what it did not understand, or
  /// that it finds no plan; empty when it has one.
  std::string no_plan_reason(const TextWorld& world, const std::string& instruction) const;
  /// Free text as the model writes its names: hallucinated with probability name_noise each, in
  /// the instruction's wording with probability name_copy (corrupt_free_text_names;
  /// deterministic in the text, the salt and the seed); never in the instruction's words that
  /// `refused_words` holds.
  std::string corrupt_names(const std::string& text, const std::string& instruction,
                            std::uint64_t salt,
                            const std::set<std::string>& refused_words = {}) const;
  /// A generator determined by the text, the salt and the seed, for the error channels.
  std::mt19937_64 rng(std::string_view text, std::uint64_t salt) const;
  /// For many texts with one long prefix: one_draw_after(rng_prefix(prefix, salt), text) is
  /// rng(prefix + text, salt) for a distribution that takes one output (FirstOutputGenerator),
  /// with the prefix hashed once.
  std::uint64_t rng_prefix(std::string_view prefix, std::uint64_t salt) const;
  FirstOutputGenerator one_draw_after(std::uint64_t prefix, std::string_view text) const;
  /// A uniform draw in [0, 1) determined by the text, the salt and the seed.
  double draw(std::string_view text, std::uint64_t salt) const;

 private:
  ReferenceNoise noise_;
  const InstructionWords& words_;
  /// The remembered world of an observation text (remembered_world), std::nullopt for a text
  /// that is not an observation.
  std::shared_ptr<const std::optional<TextWorld>> world_of(const std::string& observation) const;

  Memo<std::optional<TextWorld>> worlds_;  ///< by observation text
  /// by task text (and its kind) and world_key of its reading_world
  Memo<Result<GoalSpec>> goals_;
  Memo<std::optional<std::vector<PlanSkill>>> plans_;  ///< by task text, its kind and world_key
  PrefixHashes text_hashes_;  ///< the hashes that seed rng, rng_prefix and draw
};

/// One prompt format: its marker, its answer to generate, (for scoring formats) the candidate it
/// prefers, and the answer form it writes. A format with a marker answers the built-in planner's
/// prompt that carries the marker; a format without one answers any prompt whose content asks for
/// its form (prompt_reading.h).
struct PromptFormat {
  std::string_view marker;
  std::function<std::string(const ReferenceContext&, const std::string& prompt, int sample)>
      generate;
  std::function<std::string(const ReferenceContext&, const std::string& prompt)> best_candidate;
  AnswerForm form = AnswerForm::none;
};

/// LiP-LLM's skill-list (scoring) and dependency-graph formats.
std::vector<PromptFormat> lip_llm_formats();
/// The RoCo-style dialogue format.
std::vector<PromptFormat> roco_formats();
/// The SMART-LLM-style decomposition, coalition and allocation formats.
std::vector<PromptFormat> smart_llm_formats();
/// The forms of no built-in planner's prompt, for prompts read by content: a whole numbered skill
/// list, and one step's joint allocation ("robotX: skill" per robot).
std::vector<PromptFormat> content_formats();

}  // namespace lipbench::llm::reference
