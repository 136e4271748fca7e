#include "harness/event_queue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace lipbench {
namespace {

TEST(EventQueue, PopsInTimeOrder) {
  EventQueue q;
  q.schedule(3.0, 3);
  q.schedule(1.0, 1);
  q.schedule(2.0, 2);
  EXPECT_EQ(q.pop()->payload, 1u);
  EXPECT_EQ(q.pop()->payload, 2u);
  EXPECT_EQ(q.pop()->payload, 3u);
  EXPECT_FALSE(q.pop());
}

TEST(EventQueue, SimultaneousEventsFireInSchedulingOrder) {
  EventQueue q;
  for (std::uint64_t i = 0; i < 100; ++i) q.schedule(5.0, i);
  for (std::uint64_t i = 0; i < 100; ++i) {
    auto e = q.pop();
    ASSERT_TRUE(e);
    EXPECT_EQ(e->payload, i);
    EXPECT_EQ(e->time, 5.0);
  }
}

TEST(EventQueue, CancelledEventsNeverFire) {
  EventQueue q;
  std::vector<EventId> ids;
  for (std::uint64_t i = 0; i < 50; ++i) ids.push_back(q.schedule(static_cast<double>(i % 7), i));
  for (std::size_t i = 0; i < ids.size(); i += 3) EXPECT_TRUE(q.cancel(ids[i]));
  EXPECT_EQ(q.pending(), 50u - 17u);
  std::vector<std::uint64_t> fired;
  while (auto e = q.pop()) fired.push_back(e->payload);
  EXPECT_EQ(fired.size(), 33u);
  for (auto p : fired) EXPECT_NE(p % 3, 0u) << "cancelled event " << p << " fired";
}

TEST(EventQueue, CancellingTwiceOrAfterFiringReturnsFalse) {
  EventQueue q;
  EventId a = q.schedule(1.0, 1);
  EventId b = q.schedule(2.0, 2);
  EXPECT_TRUE(q.cancel(a));
  EXPECT_FALSE(q.cancel(a));
  EXPECT_EQ(q.pop()->payload, 2u);
  EXPECT_FALSE(q.cancel(b));
}

TEST(EventQueue, StaleIdDoesNotCancelTheEventReusingItsSlot) {
  EventQueue q;
  EventId first = q.schedule(1.0, 1);
  q.pop();
  q.schedule(2.0, 2);  // reuses the slot of the fired event
  EXPECT_FALSE(q.cancel(first));
  EXPECT_EQ(q.pop()->payload, 2u);
}

TEST(EventQueue, EventBeforeADroppedCancelledOneCanStillBeCancelled) {
  EventQueue q;
  EventId late = q.schedule(5.0, 5);
  EXPECT_TRUE(q.cancel(late));
  EXPECT_EQ(q.next_time(), std::numeric_limits<double>::infinity());  // drops the cancelled event
  EventId early = q.schedule(1.0, 1);
  EXPECT_FALSE(q.cancel(late));
  EXPECT_EQ(q.pending(), 1u);
  EXPECT_TRUE(q.cancel(early));
  EXPECT_EQ(q.pending(), 0u);
  EXPECT_FALSE(q.pop());
}

TEST(EventQueue, DefaultIdNamesNoEvent) {
  EventQueue q;
  q.schedule(0.0, 0);
  EXPECT_FALSE(q.cancel(EventId{}));
  EXPECT_EQ(q.pending(), 1u);
}

TEST(EventQueue, RejectsEventsInThePast) {
  EventQueue q;
  q.schedule(2.0, 0);
  q.pop();
  EXPECT_THROW(q.schedule(1.0, 0), std::logic_error);
}

TEST(EventQueue, MatchesASortedReferenceUnderRandomHoldOperations) {
  EventQueue q;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> delay(0.0, 10.0);
  std::vector<std::pair<double, std::uint64_t>> reference;  // (time, sequence)
  std::uint64_t seq = 0;
  for (int i = 0; i < 200; ++i) {
    double t = std::floor(delay(rng));  // many ties
    q.schedule(t, seq);
    reference.push_back({t, seq++});
  }
  for (int i = 0; i < 2000; ++i) {
    auto e = q.pop();
    ASSERT_TRUE(e);
    auto best = std::min_element(reference.begin(), reference.end());
    EXPECT_EQ(e->time, best->first);
    EXPECT_EQ(e->payload, best->second);
    reference.erase(best);
    double t = e->time + std::floor(delay(rng));
    q.schedule(t, seq);
    reference.push_back({t, seq++});
  }
}

/// A queue beside a plain list of what it should hold: every schedule, cancel and pop goes to
/// both, and each pop is checked against the list's earliest live event.
class ReferencedQueue {
 public:
  EventQueue& queue() { return queue_; }

  void schedule(double time) {
    known_.push_back({queue_.schedule(time, next_payload_), time, next_payload_, true});
    ++next_payload_;
  }

  /// Cancels a random known event (live, fired or cancelled already).
  void cancel_any(std::mt19937_64& rng) {
    if (known_.empty()) return;
    Known& k = known_[std::uniform_int_distribution<std::size_t>(0, known_.size() - 1)(rng)];
    EXPECT_EQ(queue_.cancel(k.id), k.live);
    k.live = false;
  }

  /// Pops and checks the event against the earliest live known one (the first scheduled among
  /// ties) and the pending count against the live ones.
  void pop_and_check() {
    const Known* best = nullptr;
    for (const auto& k : known_) {
      if (k.live && (!best || k.time < best->time)) best = &k;
    }
    auto e = queue_.pop();
    ASSERT_EQ(e.has_value(), best != nullptr);
    if (best) {
      EXPECT_EQ(e->time, best->time);
      EXPECT_EQ(e->payload, best->payload);
      for (auto& k : known_) {
        if (k.payload == e->payload) k.live = false;
      }
    }
    std::size_t live = 0;
    for (const auto& k : known_) live += k.live ? 1 : 0;
    ASSERT_EQ(queue_.pending(), live);
  }

 private:
  struct Known {
    EventId id;
    double time;
    std::uint64_t payload;
    bool live;
  };
  EventQueue queue_;
  std::vector<Known> known_;
  std::uint64_t next_payload_ = 0;
};

TEST(EventQueue, MatchesAReferenceUnderRandomSchedulesCancelsAndPops) {
  ReferencedQueue q;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> delay(0.0, 4.0);
  std::uniform_int_distribution<int> op(0, 9);
  for (int i = 0; i < 5000; ++i) {
    const int what = op(rng);
    if (what < 5) {
      q.schedule(q.queue().now() + std::floor(delay(rng)));  // many ties
    } else if (what < 7) {
      q.cancel_any(rng);
    } else {
      q.pop_and_check();
    }
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(EventQueue, MatchesAReferenceWhileGrowingAndShrinkingAcrossTheSmallSizePath) {
  // Pending counts swing between 0 and 120 several times, through the sorted small-size path
  // (up to 16 pending), the heap, and back, with cancels along the way.
  ReferencedQueue q;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> delay(0.0, 6.0);
  std::uint64_t scheduled = 0;
  for (std::size_t top : {20u, 120u, 40u, 3u, 120u}) {
    while (q.queue().pending() < top) {
      q.schedule(q.queue().now() + std::floor(delay(rng)));  // many ties
      if (++scheduled % 7 == 0) q.cancel_any(rng);  // cancel a random known event now and then
    }
    while (q.queue().pending() > 0) {
      q.pop_and_check();
      // Now and then a follow-up, as a simulator schedules one after firing.
      if (q.queue().pending() % 3 == 0 && q.queue().pending() > 0) {
        q.schedule(q.queue().now() + std::floor(delay(rng)));
        ++scheduled;
        q.pop_and_check();
      }
      if (::testing::Test::HasFatalFailure()) return;
    }
    EXPECT_FALSE(q.queue().pop());
    EXPECT_EQ(q.queue().next_time(), std::numeric_limits<double>::infinity());
  }
}

}  // namespace
}  // namespace lipbench
