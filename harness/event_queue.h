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
/// unordered array with the position of the earliest remembered (schedule appends and compares
/// with it; pop takes it, fills its place with the last entry and finds the next earliest by one
/// branch-free scan when it is asked for): the simulator rarely has more than a few events
/// pending. Beyond that, a 4-ary min-heap, built in place; back below half the limit, the heap
/// array is used as the unordered one. Memory is O(pending events). Events fire in key order and
/// a new event's key is after every fired one, so an event has fired exactly when its key is not
/// after the last fired key; only the keys of cancelled events not yet passed by a fired one are
/// kept aside (a short sorted list, skipped entirely while empty). In the heap, pop() leaves the
/// root empty until the next operation: a schedule() right after it fills the root and sifts down
/// once, so the common "fire one event, schedule its follow-up" costs one sift instead of two.
/// Sifting down prefetches the next level in heaps larger than the cache. Not thread-safe; one
/// queue per simulator.
class EventQueue {
 public:
  /// Schedules `payload` at absolute time `time` [s]; time must not be earlier than now().
  EventId schedule(double time, std::uint64_t payload);
  /// Cancels a pending event; returns false when it already fired or was cancelled.
  bool cancel(EventId id);
  /// Removes and returns the earliest live event, advancing now(); nullopt when none is left.
  std::optional<FiredEvent> pop();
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
  /// Pending entries up to which they are kept unordered (the small-size path).
  static constexpr std::size_t kSmallLimit = 16;
  /// The index of the earliest entry of the unordered array (found when not known); at least
  /// one entry.
  std::size_t earliest();
  /// Removes the entry at `index` of the unordered array.
  void remove_unordered(std::size_t index);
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

  /// Unordered while small_, else a heap.
  std::vector<Entry> entries_;
  bool small_ = true;
  bool earliest_known_ = false;  ///< earliest_ is the earliest entry (small_ only)
  std::size_t earliest_ = 0;
  /// Keys of cancelled events after last_fired_ (in the heap or dropped from it), ascending.
  std::vector<Key> cancelled_;
  Key last_fired_ = 0;  ///< key of the last event popped; 0 before the first
  std::uint64_t next_sequence_ = 1;
  std::size_t live_ = 0;
  double now_ = 0;
  bool root_empty_ = false;  ///< entries_[0] of the heap was popped and awaits the next entry
};

}  // namespace lipbench
