#include "util/bounded_memo.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace lipbench {
namespace {

TEST(BoundedMemo, ComputesAKeyOnceAndStartsAfreshWhenFull) {
  const BoundedMemo<int> memo(2);
  int computed = 0;
  auto length = [&](const std::string& key) {
    return memo.get(key, [&] {
      ++computed;
      return static_cast<int>(key.size());
    });
  };
  EXPECT_EQ(length("ab"), 2);
  EXPECT_EQ(length("ab"), 2);
  EXPECT_EQ(computed, 1);
  EXPECT_EQ(length("abc"), 3);
  EXPECT_EQ(memo.size(), 2u);
  EXPECT_EQ(length("abcd"), 4);  // a third key: the memo starts afresh
  EXPECT_EQ(memo.size(), 1u);
  EXPECT_EQ(length("ab"), 2);
  EXPECT_EQ(computed, 4);
}

TEST(BoundedMemo, FindsAndInsertsManyKeysAtOnce) {
  const BoundedMemo<long> memo(3);
  memo.insert_each({{"one", 1}, {"two", 2}});
  std::vector<long> found(3, -1);
  memo.find_each({"two", "three", "one"}, [&](std::size_t i, long v) { found[i] = v; });
  EXPECT_EQ(found, (std::vector<long>{2, -1, 1}));
  memo.insert_each({{"three", 3}, {"four", 4}});  // would exceed 3: afresh, then both
  EXPECT_EQ(memo.size(), 2u);
  EXPECT_EQ(memo.get("four", [] { return 0L; }), 4);
}

TEST(BoundedMemo, AComputationThatThrowsStoresNothingAndItsKeyCanBeComputedAgain) {
  const BoundedMemo<int> memo(8);
  EXPECT_THROW(memo.get("k", []() -> int { throw std::runtime_error("no"); }), std::runtime_error);
  EXPECT_EQ(memo.size(), 0u);
  EXPECT_EQ(memo.get("k", [] { return 7; }), 7);
}

TEST(BoundedMemo, AComputationMayAskForItsOwnKeyAndOtherKeys) {
  const BoundedMemo<int> memo(8);
  const int value = memo.get("outer", [&] {
    return memo.get("inner", [] { return 1; }) + memo.get("outer", [] { return 10; });
  });
  EXPECT_EQ(value, 11);
  EXPECT_EQ(memo.get("outer", [] { return 0; }), 11);
}

TEST(BoundedMemo, ThreadsAskingForOneKeyGetOneComputedValue) {
  const BoundedMemo<int> memo(64);
  std::atomic<int> computed{0};
  std::atomic<bool> second_started{false};
  int first_value = 0, second_value = 0;
  // The first computation lasts until the second thread has started asking.
  std::thread first([&] {
    first_value = memo.get("shared", [&] {
      ++computed;
      while (!second_started) std::this_thread::yield();
      return 42;
    });
  });
  std::thread second([&] {
    while (computed == 0) std::this_thread::yield();
    second_started = true;
    second_value = memo.get("shared", [&] {
      ++computed;
      return 43;
    });
  });
  first.join();
  second.join();
  EXPECT_EQ(first_value, 42);
  EXPECT_EQ(second_value, 42);
  EXPECT_EQ(computed, 1);
}

}  // namespace
}  // namespace lipbench
