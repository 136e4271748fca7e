#pragma once
// One work-sharing loop for independent items: the calling thread and up to threads - 1
// helpers each take the next index not taken yet.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace lipbench {

/// Calls `work(i)` once for every i in [0, count), on min(threads, count) threads (the caller
/// among them; threads 0 counts as 1). The calls of one thread run in increasing order of i; which
/// thread takes an index is unspecified, so `work` must not depend on it. After an exception no
/// further index is taken; once every thread has stopped, the exception of the lowest thread slot
/// (the caller's first) is rethrown.
template <typename Work>
void for_each_index_in_parallel(std::size_t count, unsigned threads, Work&& work) {
  if (count == 0) return;
  std::atomic<std::size_t> next{0};
  const std::size_t slots = std::min<std::size_t>(std::max(threads, 1u), count);
  std::vector<std::exception_ptr> errors(slots);
  auto take_indices = [&](std::size_t slot) {
    try {
      for (std::size_t i = next++; i < count; i = next++) work(i);
    } catch (...) {
      errors[slot] = std::current_exception();
      next = count;
    }
  };
  {
    std::vector<std::jthread> helpers;
    for (std::size_t slot = 1; slot < slots; ++slot) helpers.emplace_back(take_indices, slot);
    take_indices(0);
  }
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace lipbench
