#include "harness/event_queue.h"

#include <bit>
#include <stdexcept>

namespace lipbench {

double EventQueue::Entry::time() const {
  return std::bit_cast<double>(static_cast<std::uint64_t>(key >> 64));
}

EventId EventQueue::schedule(double time, std::uint64_t payload) {
  if (!(time >= now_)) throw std::logic_error("EventQueue::schedule: time is in the past or NaN");
  std::uint32_t slot;
  if (!free_slots_.empty()) {
    slot = free_slots_.back();
    free_slots_.pop_back();
  } else {
    if (slots_.size() > kSlotMask) throw std::length_error("EventQueue: too many pending events");
    slot = static_cast<std::uint32_t>(slots_.size());
    slots_.emplace_back();
  }
  Slot& s = slots_[slot];
  s.payload = payload;
  s.cancelled = false;
  if (next_sequence_ >> (64 - kSlotBits)) throw std::length_error("EventQueue: sequence exhausted");
  // time >= now_ >= 0, and adding +0.0 turns -0.0 into +0.0, so the bits order like the times.
  const auto time_bits = std::bit_cast<std::uint64_t>(time + 0.0);
  const Entry entry{(static_cast<unsigned __int128>(time_bits) << 64) |
                    ((next_sequence_++ << kSlotBits) | slot)};
  if (root_empty_) {
    root_empty_ = false;
    heap_[0] = entry;
    sift_down(0);
  } else {
    heap_.push_back(entry);
    sift_up(heap_.size() - 1);
  }
  ++live_;
  return {slot, s.generation};
}

bool EventQueue::cancel(EventId id) {
  if (id.slot >= slots_.size()) return false;
  Slot& s = slots_[id.slot];
  if (s.generation != id.generation || s.cancelled) return false;
  s.cancelled = true;
  --live_;
  return true;
}

void EventQueue::settle_root() {
  if (!root_empty_) return;
  root_empty_ = false;
  heap_.front() = heap_.back();
  heap_.pop_back();
  if (!heap_.empty()) sift_down(0);
}

void EventQueue::remove_top() {
  std::uint32_t slot = heap_.front().slot();
  ++slots_[slot].generation;
  free_slots_.push_back(slot);
  root_empty_ = true;
}

void EventQueue::drop_cancelled_top() {
  settle_root();
  while (!heap_.empty() && slots_[heap_.front().slot()].cancelled) {
    remove_top();
    settle_root();
  }
}

std::optional<FiredEvent> EventQueue::pop() {
  drop_cancelled_top();
  if (heap_.empty()) return std::nullopt;
  const Entry top = heap_.front();
  FiredEvent fired{top.time(), slots_[top.slot()].payload};
  remove_top();
  --live_;
  now_ = fired.time;
  return fired;
}

double EventQueue::next_time() {
  drop_cancelled_top();
  return heap_.empty() ? std::numeric_limits<double>::infinity() : heap_.front().time();
}

void EventQueue::sift_up(std::size_t index) {
  Entry moving = heap_[index];
  while (index > 0) {
    std::size_t parent = (index - 1) / 4;
    if (!earlier(moving, heap_[parent])) break;
    heap_[index] = heap_[parent];
    index = parent;
  }
  heap_[index] = moving;
}

void EventQueue::sift_down(std::size_t index) {
  // Bottom-up: move the hole to a leaf along the earliest children, then sift the displaced entry
  // up from there. The displaced entry usually belongs near the bottom, so this saves one
  // comparison per level over the classic top-down loop.
  const std::size_t n = heap_.size();
  const Entry moving = heap_[index];
  Entry* heap = heap_.data();
  while (true) {
    std::size_t first = 4 * index + 1;
    if (first + 3 < n) {
      // Index arithmetic on the comparison results, so that the compiler emits no branch.
      const std::size_t a = first + earlier(heap[first + 1], heap[first]);
      const std::size_t b = first + 2 + earlier(heap[first + 3], heap[first + 2]);
      const std::size_t mask = std::size_t{0} - static_cast<std::size_t>(earlier(heap[b], heap[a]));
      const std::size_t best = a ^ ((a ^ b) & mask);
      heap[index] = heap[best];
      index = best;
      continue;
    }
    if (first < n) {
      std::size_t best = first;
      for (std::size_t c = first + 1; c < n; ++c) {
        if (earlier(heap[c], heap[best])) best = c;
      }
      heap[index] = heap[best];
      index = best;
    }
    break;
  }
  heap[index] = moving;
  sift_up(index);
}

}  // namespace lipbench
