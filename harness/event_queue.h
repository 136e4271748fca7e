#pragma once
// A discrete-event queue: events ordered by (time, sequence number) so that simultaneous events
// run in the order they were scheduled; cancellation marks the event, which then never fires.

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

namespace lipbench {

/// Identifies a scheduled event; stale after the event fired or was cancelled.
struct EventId {
  std::uint32_t slot = 0;
  std::uint32_t generation = 0;
};

/// An event taken off the queue: its time [s] and the payload given to schedule().
struct FiredEvent {
  double time;
  std::uint64_t payload;
};

/// Pending events in a 4-ary min-heap keyed by (time, sequence). Memory is O(pending events):
/// slots of fired or cancelled events are reused. pop() leaves the root empty until the next
/// operation: a schedule() right after it fills the root and sifts down once, so the common
/// "fire one event, schedule its follow-up" costs one sift instead of two. At most 2^24 events
/// pending and 2^40 scheduled over the queue's life (std::length_error beyond). Not thread-safe;
/// one queue per simulator.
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
  /// A heap entry: 16 bytes, so that the four children of a node share one cache line. The key
  /// is one unsigned 128-bit number: the bits of the (non-negative) time in the high half, which
  /// order like the times, and in the low half the sequence number (high 40 bits) and the slot
  /// (low 24 bits). Comparing keys compares (time, sequence) without branches.
  struct Entry {
    unsigned __int128 key;
    double time() const;
    std::uint32_t slot() const { return static_cast<std::uint32_t>(key & kSlotMask); }
  };
  static constexpr std::uint64_t kSlotBits = 24;
  static constexpr std::uint64_t kSlotMask = (std::uint64_t{1} << kSlotBits) - 1;
  struct Slot {
    std::uint64_t payload = 0;
    std::uint32_t generation = 0;
    bool cancelled = false;
  };
  static bool earlier(const Entry& a, const Entry& b) { return a.key < b.key; }
  void sift_up(std::size_t index);
  void sift_down(std::size_t index);
  /// Fills a root left empty by pop() with the last entry.
  void settle_root();
  void remove_top();
  void drop_cancelled_top();

  std::vector<Entry> heap_;
  std::vector<Slot> slots_;
  std::vector<std::uint32_t> free_slots_;
  std::uint64_t next_sequence_ = 0;
  std::size_t live_ = 0;
  double now_ = 0;
  bool root_empty_ = false;  ///< heap_[0] was popped and awaits the next entry or settle_root()
};

}  // namespace lipbench
