#include "harness/event_queue.h"

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace lipbench {

void EventQueue::reject_past() {
  throw std::logic_error("EventQueue::schedule: time is in the past or NaN");
}

void EventQueue::schedule_beyond_small(const Entry& entry) {
  if (small_) {
    // The sorted array is full: it becomes a heap, which takes the new entry.
    become_heap();
    entries_.push_back(entry);
    sift_up(entries_.size() - 1);
  } else if (root_empty_) {
    root_empty_ = false;
    entries_[0] = entry;
    sift_down(0);
  } else {
    entries_.push_back(entry);
    sift_up(entries_.size() - 1);
  }
}

void EventQueue::become_heap() {
  // Sorted earliest first, the array is a heap as it is.
  small_ = false;
  root_empty_ = false;
  std::reverse(entries_.begin(), entries_.end());
}

bool EventQueue::is_cancelled(Key key) const {
  return !cancelled_.empty() && std::binary_search(cancelled_.begin(), cancelled_.end(), key);
}

bool EventQueue::cancel(EventId id) {
  // Events fire in key order: a key at or before the last fired one is gone. Sequence 0 is none.
  const Key key = key_of(id);
  if (id.sequence == 0 || id.sequence >= next_sequence_ || key <= last_fired_) return false;
  auto at = std::lower_bound(cancelled_.begin(), cancelled_.end(), key);
  if (at != cancelled_.end() && *at == key) return false;
  cancelled_.insert(at, key);
  --live_;
  return true;
}

void EventQueue::settle_root() {
  if (!root_empty_) return;
  root_empty_ = false;
  entries_.front() = entries_.back();
  entries_.pop_back();
  if (!entries_.empty()) sift_down(0);
}

void EventQueue::drop_cancelled_entries() {
  // A dropped key stays in cancelled_ (so that cancelling it again is refused) until a fired key
  // passes it; last_fired_ only moves with fired events, whose time is now().
  if (small_) {
    while (!entries_.empty() && is_cancelled(entries_.back().key())) entries_.pop_back();
    return;
  }
  settle_root();
  while (!entries_.empty() && is_cancelled(entries_.front().key())) {
    root_empty_ = true;
    settle_root();
  }
}

std::optional<FiredEvent> EventQueue::pop_with_heap_or_cancels() {
  drop_cancelled_top();
  if (entries_.empty()) return std::nullopt;
  const Entry& top = small_ ? entries_.back() : entries_.front();
  FiredEvent fired{top.time(), top.payload};
  last_fired_ = top.key();
  if (small_) {
    entries_.pop_back();
  } else {
    root_empty_ = true;
    if (entries_.size() <= kSmallLimit / 2) {
      // Few enough for the sorted array.
      settle_root();
      std::sort(entries_.begin(), entries_.end(),
                [](const Entry& a, const Entry& b) { return earlier(b, a); });
      small_ = true;
    }
  }
  if (!cancelled_.empty()) {
    // Cancelled keys before a fired one are out of the queue and can no longer be cancelled.
    cancelled_.erase(cancelled_.begin(),
                     std::upper_bound(cancelled_.begin(), cancelled_.end(), last_fired_));
  }
  --live_;
  now_ = fired.time;
  return fired;
}

double EventQueue::next_time() {
  drop_cancelled_top();
  if (entries_.empty()) return std::numeric_limits<double>::infinity();
  return (small_ ? entries_.back() : entries_.front()).time();
}

void EventQueue::sift_up(std::size_t index) {
  Entry moving = entries_[index];
  const Key key = moving.key();
  while (index > 0) {
    std::size_t parent = (index - 1) / 4;
    if (!(key < entries_[parent].key())) break;
    entries_[index] = entries_[parent];
    index = parent;
  }
  entries_[index] = moving;
}

void EventQueue::sift_down(std::size_t index) {
  // Top-down with an early exit: the earliest of (up to) four children is found without branches,
  // and the entry stops where no child is earlier. In a heap larger than the cache the next
  // level's loads would wait on memory (the branchless choice gives the processor nothing to
  // speculate on), so the 16 grandchildren, which are contiguous, are prefetched while the
  // children are compared.
  const std::size_t n = entries_.size();
  const Entry moving = entries_[index];
  const Key key = moving.key();
  Entry* heap = entries_.data();
  constexpr std::size_t kPrefetchAbove = 16384;  // entries; smaller heaps stay in the cache
  while (true) {
    const std::size_t first = 4 * index + 1;
    if (first >= n) break;
    if (n > kPrefetchAbove && 4 * first + 16 < n) {
      const char* block = reinterpret_cast<const char*>(heap + 4 * first + 1);
      for (std::size_t at = 0; at < 16 * sizeof(Entry); at += 64) __builtin_prefetch(block + at);
    }
    std::size_t best = first;
    Key best_key = heap[first].key();
    const std::size_t end = std::min(first + 4, n);
    for (std::size_t c = first + 1; c < end; ++c) {
      const Key k = heap[c].key();
      const bool earlier_child = k < best_key;
      best = earlier_child ? c : best;
      best_key = earlier_child ? k : best_key;
    }
    if (!(best_key < key)) break;
    heap[index] = heap[best];
    index = best;
  }
  heap[index] = moving;
}

}  // namespace lipbench
