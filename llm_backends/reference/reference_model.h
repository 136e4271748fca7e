#pragma once
// The embedded reference language model: offline and deterministic. It reads only the prompt: it
// recognises the prompt formats of the built-in planners, parses the environment description and
// the instruction with its own lexicon and grammar, derives a plan, and answers from it. Seeded
// error channels (all zero by default) let users study how planners tolerate LLM mistakes.

#include <cstdint>
#include <memory>
#include <string>

#include "llm/backend_factory.h"
#include "llm/language_model.h"
#include "llm/latency_model.h"

namespace lipbench::llm {

/// The rates of the error channels and the seed that draws them. Each rate lies in [0, maximum]
/// of its channel (error_channels.h, which lists and documents every channel; see also
/// docs/reference-model.md). All zero: the noiseless model.
struct ReferenceNoise {
  double misread = 0;                 ///< a description of the instruction is resolved wrongly
  double containment_misread = 0;     ///< an "in the bowl" relation is grounded wrongly
  double location_noise = 0;          ///< a place is bound wrongly (remembered, or a shared name)
  double name_noise = 0;              ///< an object name in free text is hallucinated
  double name_copy = 0;               ///< a name in free text copies the instruction's wording
  double step_slip = 0;               ///< a step of a written plan is dropped or reordered
  double transfer_slip = 0;           ///< a transfer between areas is planned wrongly
  double constraint_noise = 0;        ///< robot constraints ignored in free-text allocation
  double misallocation = 0;           ///< a skill allocated in free text goes to the wrong robot
  double edge_drop = 0;               ///< a dependency edge is left out
  double edge_spurious = 0;           ///< wrong dependency edges added per skill
  double dialogue_contradiction = 0;  ///< a dialogue turn contradicts the agreement so far
  double dialogue_detour = 0;         ///< a dialogue turn sends an object to an intermediate place
  double feedback_unread = 0;         ///< a refusal in the feedback is not taken in on re-planning
  double score_temperature = 0;       ///< temperature on scoring log-probabilities (nats)
  double context_load = 0;  ///< exponent: every other rate grows with the world description's size
  std::uint64_t seed = 0;
};

/// Options of the reference backend (spec keys of the same names, plus `latency`).
struct ReferenceOptions {
  ReferenceNoise noise;
  std::string profile;  ///< the model profile the rates came from (model_profile.h); empty: none
  LatencyParameters latency;  ///< default: the "gpt-4" preset
  std::string latency_name = "gpt-4";
};

/// Makes the reference model.
std::unique_ptr<LanguageModel> make_reference_model(const ReferenceOptions& options);

/// Registers the `reference` backend: `reference[:profile=NAME|PATH,CHANNEL=RATE,...,seed=N,
/// latency=PRESET|t0=../prefill=../decode=..]`: the profile's rates, seed and latency preset,
/// each overridden by its key; CHANNEL is any name of error_channels().
void register_reference_backend(LanguageModelRegistry& registry);

}  // namespace lipbench::llm
