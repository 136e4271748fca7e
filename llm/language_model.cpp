#include "llm/language_model.h"

#include <cmath>
#include <stdexcept>

namespace lipbench::llm {

std::string_view to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::http:
      return "http";
    case ErrorKind::timeout:
      return "timeout";
    case ErrorKind::connection:
      return "connection";
    case ErrorKind::unsupported:
      return "unsupported";
    case ErrorKind::cache_miss:
      return "cache_miss";
    case ErrorKind::parse:
      return "parse";
    case ErrorKind::cache:
      return "cache";
    case ErrorKind::invalid_request:
      return "invalid_request";
  }
  return "unknown";
}

std::string_view to_string(LatencySource source) {
  switch (source) {
    case LatencySource::live:
      return "live";
    case LatencySource::replayed:
      return "replayed";
    case LatencySource::modelled:
      return "modelled";
  }
  return "unknown";
}

std::optional<LatencySource> parse_latency_source(std::string_view name) {
  if (name == "live") return LatencySource::live;
  if (name == "replayed") return LatencySource::replayed;
  if (name == "modelled") return LatencySource::modelled;
  return std::nullopt;
}

void validate(const GenerateRequest& request) {
  for (const auto& m : request.messages) {
    if (m.role.empty()) throw std::invalid_argument("generate request: a chat message has no role");
  }
  if (!(request.temperature >= 0) || !std::isfinite(request.temperature)) {
    throw std::invalid_argument("generate request: temperature must be a finite number >= 0");
  }
  if (request.max_tokens < 1) {
    throw std::invalid_argument("generate request: max_tokens must be >= 1");
  }
  if (request.n < 1) throw std::invalid_argument("generate request: n must be >= 1");
  if (request.sample_index < 0) {
    throw std::invalid_argument("generate request: sample_index must be >= 0");
  }
}

void validate(const ScoreRequest& request) {
  if (request.candidates.empty()) {
    throw std::invalid_argument("score request: no candidates");
  }
}

}  // namespace lipbench::llm
