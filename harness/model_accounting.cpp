#include "harness/model_accounting.h"

namespace lipbench {

std::string LlmUsage::time_source() const {
  int sources = (live > 0) + (replayed > 0) + (modelled > 0);
  if (sources == 0) return "none";
  if (sources > 1) return "mixed";
  return live > 0 ? "live" : replayed > 0 ? "replayed" : "modelled";
}

bool is_infrastructure_error(const llm::LlmError& error) {
  using llm::ErrorKind;
  return error.kind == ErrorKind::http || error.kind == ErrorKind::timeout ||
         error.kind == ErrorKind::connection || error.kind == ErrorKind::unsupported ||
         error.kind == ErrorKind::cache || error.kind == ErrorKind::cache_miss;
}

bool fails_every_call(const llm::LlmError& error) {
  return error.kind == llm::ErrorKind::unsupported ||
         (error.kind == llm::ErrorKind::http &&
          (error.http_status == 401 || error.http_status == 403));
}

namespace {
double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}
}  // namespace

void AccountingModel::record(const llm::CallStats& stats, double wall_s) {
  usage_.tokens_in += stats.tokens_in;
  usage_.tokens_out += stats.tokens_out;
  usage_.cache_hits += stats.cache_hit ? 1 : 0;
  usage_.llm_time_s += stats.latency_s;
  usage_.wall_in_calls_s += wall_s;
  if (!stats.cache_hit) {
    usage_.attempts += stats.attempts;
    usage_.retry_wait_s += stats.retry_wait_s;
  }
  switch (stats.latency_source) {
    case llm::LatencySource::live:
      ++usage_.live;
      break;
    case llm::LatencySource::replayed:
      ++usage_.replayed;
      break;
    case llm::LatencySource::modelled:
      ++usage_.modelled;
      break;
  }
}

template <typename Call>
auto AccountingModel::counted(int LlmUsage::*kind_calls, Call&& call) -> decltype(call()) {
  auto start = std::chrono::steady_clock::now();
  auto result = call();
  double wall = seconds_since(start);
  std::lock_guard lock(mutex_);
  ++usage_.calls;
  ++(usage_.*kind_calls);
  if (result) {
    record(result->stats, wall);
  } else {
    ++usage_.failed_calls;
    usage_.wall_in_calls_s += wall;
    usage_.attempts += result.error().attempts;
    usage_.retry_wait_s += result.error().retry_wait_s;
    if (!infrastructure_error_ && is_infrastructure_error(result.error())) {
      infrastructure_error_ = result.error();
    }
  }
  return result;
}

llm::LlmResult<llm::GenerateResponse> AccountingModel::generate(
    const llm::GenerateRequest& request) {
  return counted(&LlmUsage::generate_calls, [&] { return inner_.generate(request); });
}

llm::LlmResult<llm::ScoreResponse> AccountingModel::score(const llm::ScoreRequest& request) {
  return counted(&LlmUsage::score_calls, [&] { return inner_.score(request); });
}

std::optional<llm::LlmError> AccountingModel::infrastructure_error() const {
  std::lock_guard lock(mutex_);
  return infrastructure_error_;
}

LlmUsage AccountingModel::usage() const {
  std::lock_guard lock(mutex_);
  return usage_;
}

}  // namespace lipbench
