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

/// Error-channel probabilities in [0, 1] and the seed that draws them; see docs/reference-model.md.
struct ReferenceNoise {
  double name_noise = 0;        ///< an object name in free text is replaced by a wrong one
  double edge_drop = 0;         ///< a dependency edge is left out
  double edge_spurious = 0;     ///< a wrong dependency edge is added (possibly making a cycle)
  double constraint_noise = 0;  ///< a robot's colour constraint is ignored in free-text allocation
  double location_noise = 0;    ///< an object's location is misremembered when planning
  std::uint64_t seed = 0;
};

/// Options of the reference backend (spec keys of the same names, plus `latency`).
struct ReferenceOptions {
  ReferenceNoise noise;
  LatencyParameters latency;  ///< default: the "gpt-4" preset
  std::string latency_name = "gpt-4";
};

/// Makes the reference model.
std::unique_ptr<LanguageModel> make_reference_model(const ReferenceOptions& options);

/// Registers the `reference` backend: `reference[:name_noise=P,edge_drop=P,edge_spurious=P,
/// constraint_noise=P,location_noise=P,seed=N,latency=PRESET|t0=../prefill=../decode=..]`.
void register_reference_backend(LanguageModelRegistry& registry);

}  // namespace lipbench::llm
