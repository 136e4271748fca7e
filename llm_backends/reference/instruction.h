#pragma once
// The reference model's understanding of an instruction: a lexicon (synonyms for objects, spots,
// areas and rooms) and a small grammar of placement requests, resolved against the world it read
// from the prompt. Documented in docs/reference-model.md.

#include <string>

#include "llm_backends/reference/symbolic_plan.h"
#include "llm_backends/reference/world_text.h"
#include "util/result.h"

namespace lipbench::llm::reference {

/// Lower-cases the text and rewrites synonyms to canonical words: cube/box/brick/piece -> block,
/// dish/basin/container -> bowl, upper/far -> top, lower/near -> bottom, edge -> corner after a
/// side pair, centre/center -> middle, and similar (the full table is in the implementation).
std::string normalize_instruction(const std::string& text);

/// Parses an instruction into a goal specification for the world. The error says which part of
/// the instruction the model did not understand.
Result<GoalSpec> parse_instruction(const std::string& text, const TextWorld& world);

}  // namespace lipbench::llm::reference
