#pragma once
// A discrete-event queue: events ordered by (time, sequence number) so that simultaneous events
// run in the order they were scheduled; cancellation marks the event, which then never fires.

#include <bit>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace lipbench {

/// Identifies a scheduled event by its key: the bits of its time and its sequence number (from 1).
/// Stale after the event fired or was cancelled; a default-constructed id names no event.
struct EventId {
  std::uint64_t time_bits = 0;
  std::uint64_t sequence = 0;
};

/// An event taken off the queue: its time [s] and the payload given to schedule().
struct FiredEvent {
  double time;
  std::uint64_t payload;
};

/// Pending events in key order of (time, sequence); each entry holds its payload, so that nothing
/// outside the entries is touched per event. Up to kSmallLimit pending entries are kept in an
/// array sorted latest first (schedule moves the earlier entries one place back and puts the new
/// one before them; pop takes the last entry), inline in this header: the simulator rarely has
/// more than a few events pending. Beyond that, a 4-ary min-heap (the sorted array reversed is
/// one); back at half the limit, the heap's array is sorted again. Memory is O(pending events).
/// Events fire in key order and a new event's key is after every fired one, so an event has fired
/// exactly when its key is not after the last fired key; only the keys of cancelled events not yet
/// passed by a fired one are kept aside (a short sorted list, skipped entirely while empty). In the
/// heap, pop() leaves the root empty until the next operation: a schedule() right after it fills
/// the root and sifts down once, so the common "fire one event, schedule its follow-up" costs one
/// sift instead of two. Sifting down prefetches the next level in heaps larger than the cache. Not
/// thread-safe; one queue per simulator.
class EventQueue {
 public:
  /// Schedules `payload` at absolute time `time` [s]; time must not be earlier than now().
  EventId schedule(double time, std::uint64_t payload) {
    if (!(time >= now_)) reject_past();
    // time >= now_ >= 0, and adding +0.0 turns -0.0 into +0.0, so the bits order like the times.
    const Entry entry{std::bit_cast<std::uint64_t>(time + 0.0), next_sequence_++, payload};
    ++live_;
    if (small_ && entries_.size() < kSmallLimit) {
      // The entries earlier than the new one move one place towards the back.
      const Key key = entry.key();
      entries_.push_back(entry);
      Entry* sorted = entries_.data();
      std::size_t at = entries_.size() - 1;
      for (; at > 0 && sorted[at - 1].key() < key; --at) sorted[at] = sorted[at - 1];
      sorted[at] = entry;
    } else {
      schedule_beyond_small(entry);
    }
    return {entry.time_bits, entry.sequence};
  }
  /// Cancels a pending event; returns false when it already fired or was cancelled.
  bool cancel(EventId id);
  /// Removes and returns the earliest live event, advancing now(); nullopt when none is left.
  std::optional<FiredEvent> pop() {
    if (!small_ || !cancelled_.empty()) return pop_with_heap_or_cancels();
    if (entries_.empty()) return std::nullopt;
    const Entry top = entries_.back();
    entries_.pop_back();
    last_fired_ = top.key();
    --live_;
    now_ = top.time();
    return FiredEvent{now_, top.payload};
  }
  /// Time of the earliest live event, or +infinity when none.
  double next_time();
  /// Number of live (scheduled, not cancelled, not fired) events.
  std::size_t pending() const { return live_; }
  /// Time of the last event popped [s]; 0 before the first.
  double now() const { return now_; }

 private:
  using Key = unsigned __int128;
  /// A heap entry: 24 bytes. The key is (time bits, sequence): the bits of a non-negative double
  /// order like the times, so one unsigned 128-bit comparison orders (time, sequence).
  struct Entry {
    std::uint64_t time_bits;
    std::uint64_t sequence;
    std::uint64_t payload;
    Key key() const { return (static_cast<Key>(time_bits) << 64) | sequence; }
    double time() const { return std::bit_cast<double>(time_bits); }
  };
  static bool earlier(const Entry& a, const Entry& b) { return a.key() < b.key(); }
  static Key key_of(EventId id) { return (static_cast<Key>(id.time_bits) << 64) | id.sequence; }
  /// Pending entries up to which they are kept in a sorted array (the small-size path).
  static constexpr std::size_t kSmallLimit = 16;
  /// Throws std::logic_error for a time in the past or NaN.
  [[noreturn]] static void reject_past();
  /// schedule() of an entry into the heap, or into a full sorted array (which becomes a heap).
  void schedule_beyond_small(const Entry& entry);
  /// pop() from the heap, or with cancelled events to skip.
  std::optional<FiredEvent> pop_with_heap_or_cancels();
  void become_heap();
  void sift_up(std::size_t index);
  void sift_down(std::size_t index);
  /// Fills a root left empty by pop() with the last entry.
  void settle_root();
  /// True when the event with this key was cancelled and is still in the heap.
  bool is_cancelled(Key key) const;
  /// Drops cancelled entries from the front (and fills a root left empty by pop()).
  void drop_cancelled_top() {
    if (cancelled_.empty() && !root_empty_) return;  // the common case: nothing to do
    drop_cancelled_entries();
  }
  void drop_cancelled_entries();

  /// Sorted latest first while small_, else a heap.
  std::vector<Entry> entries_;
  bool small_ = true;
  /// Keys of cancelled events after last_fired_ (in the heap or dropped from it), ascending.
  std::vector<Key> cancelled_;
  Key last_fired_ = 0;  ///< key of the last event popped; 0 before the first
  std::uint64_t next_sequence_ = 1;
  std::size_t live_ = 0;
  double now_ = 0;
  bool root_empty_ = false;  ///< entries_[0] of the heap was popped and awaits the next entry
};

}  // namespace lipbench
