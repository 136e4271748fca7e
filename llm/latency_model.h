#pragma once
// The latency model t = t0 + n_in / r_prefill + n_out / r_decode: the time a language-model call
// is taken to last when it is not measured (the reference backend). Named presets carry figures
// published for hosted and local models; their sources are in docs/llm-backends.md.

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "util/result.h"

namespace lipbench::llm {

/// The parameters of the latency model. Rates are tokens per second and may be +infinity (that
/// phase costs nothing); t0 is seconds and >= 0.
struct LatencyParameters {
  double t0_s = 0.0;  ///< fixed cost of a call: network round trip, queueing
  double prefill_tokens_per_s = std::numeric_limits<double>::infinity();  ///< prompt rate
  double decode_tokens_per_s = std::numeric_limits<double>::infinity();   ///< per sequence
  bool operator==(const LatencyParameters&) const = default;
};

/// A named set of latency parameters with the source of its figures.
struct LatencyPreset {
  std::string_view name;
  LatencyParameters parameters;
  std::string_view source;  ///< where the figures come from, one line
};

/// The built-in presets: "gpt-4", "gpt-4o", "llama-7b-local", "instant".
std::span<const LatencyPreset> latency_presets();

/// Computes modelled call durations. Immutable, so safe to share between threads.
class LatencyModel {
 public:
  /// Throws std::invalid_argument when t0 is negative or a rate is not positive.
  explicit LatencyModel(LatencyParameters parameters);

  /// Seconds a call with these token counts takes: t0 + n_in / r_prefill + n_out / r_decode.
  double seconds(std::int64_t tokens_in, std::int64_t tokens_out) const;

  /// The parameters.
  const LatencyParameters& parameters() const { return parameters_; }

 private:
  LatencyParameters parameters_;
};

/// Parses a latency specification: a preset name ("gpt-4"), or explicit parameters
/// "t0=0.5/prefill=2000/decode=30" (seconds, tokens per second; any omitted parameter is 0 for t0
/// and infinite for a rate), separated by '/' so that the specification can be an option value in
/// a backend spec. An error names the specification and lists the presets.
Result<LatencyParameters> parse_latency_spec(std::string_view spec);

}  // namespace lipbench::llm
