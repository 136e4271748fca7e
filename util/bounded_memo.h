#pragma once
// A thread-safe, bounded map from text keys to values computed once: the memo behind the reference
// model's worlds, readings and plans (llm_backends/reference/formats.h) and behind the token
// counts of prompt parts (llm/token_counter.h).

#include <cstddef>
#include <exception>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

namespace lipbench {

/// Values by text key, at most `capacity` of them: an insertion that would exceed the capacity
/// starts the map afresh, so a long-lived owner stays bounded. Look-ups take the key as a view
/// (no copy). Values are returned by copy: hold large values through a std::shared_ptr.
template <typename Value>
class BoundedMemo {
 public:
  explicit BoundedMemo(std::size_t capacity) : capacity_(capacity) {}

  /// The value of `key`, computed by `compute()` (outside the lock) on its first use. While one
  /// thread computes a key, another that asks for it waits for that value instead of computing
  /// it again (two threads often start on one instruction at once); an exception of compute()
  /// reaches every caller waiting for it and nothing is stored. compute() may look up other keys
  /// (the same thread asking again for the key it computes computes it itself), but two threads
  /// must not compute keys that wait for each other.
  template <typename Compute>
  Value get(std::string_view key, Compute&& compute) const {
    std::optional<std::promise<Value>> promise;  // made on a miss only (it allocates)
    Entry* entry = nullptr;
    std::size_t generation = 0;
    {
      std::unique_lock lock(mutex_);
      if (auto it = values_.find(key); it != values_.end()) {
        const Entry& held = it->second;
        if (held.value) return *held.value;
        if (held.computing == std::this_thread::get_id()) {
          lock.unlock();
          return compute();  // the key's own computation asks for it again
        }
        const std::shared_future<Value> pending = held.pending;
        lock.unlock();
        return pending.get();
      }
      if (values_.size() >= capacity_) clear_locked();
      promise.emplace();
      entry = &values_
                   .emplace(std::string(key), Entry{std::nullopt, promise->get_future().share(),
                                                    std::this_thread::get_id()})
                   .first->second;
      generation = generation_;
    }
    try {
      Value value = compute();
      {
        std::lock_guard lock(mutex_);
        if (generation == generation_) {  // else the map started afresh and dropped the entry
          entry->value = value;
          entry->pending = {};
        }
      }
      promise->set_value(value);
      return value;
    } catch (...) {
      {
        std::lock_guard lock(mutex_);
        if (generation == generation_) values_.erase(values_.find(key));
      }
      promise->set_exception(std::current_exception());
      throw;
    }
  }

  /// Calls found(i, value) for every keys[i] that is held, under one lock (found must be short
  /// and must not use this memo).
  template <typename Found>
  void find_each(const std::vector<std::string_view>& keys, Found&& found) const {
    std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (auto it = values_.find(keys[i]); it != values_.end() && it->second.value)
        found(i, *it->second.value);
    }
  }

  /// Stores the values of the keys under one lock (starting afresh first when they would exceed
  /// the capacity); a key already held keeps its value.
  void insert_each(const std::vector<std::pair<std::string_view, Value>>& entries) const {
    std::lock_guard lock(mutex_);
    if (values_.size() + entries.size() > capacity_) clear_locked();
    for (const auto& [key, value] : entries)
      values_.emplace(std::string(key), Entry{value, {}, {}});
  }

  /// Entries held (for tests).
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return values_.size();
  }

 private:
  struct Hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view text) const {
      return std::hash<std::string_view>{}(text);
    }
  };
  /// A key's value, or while it is computed, the thread computing it and its coming value.
  struct Entry {
    std::optional<Value> value;
    std::shared_future<Value> pending;
    std::thread::id computing;
  };

  /// Empties the map (with the mutex held); an entry being computed is then not filled in.
  void clear_locked() const {
    values_.clear();
    ++generation_;
  }

  std::size_t capacity_;
  mutable std::mutex mutex_;
  mutable std::unordered_map<std::string, Entry, Hash, std::equal_to<>> values_;
  mutable std::size_t generation_ = 0;  ///< how many times the map started afresh
};

}  // namespace lipbench
