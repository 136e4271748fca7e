#include "harness/event_queue.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace lipbench
