#include "harness/motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace lipbench {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A watch on movers a and b (-1: the fixed point, at the origin) at `distance` [m]. Built by
// assignment, so its fixed points keep their zero initialisers (braces `{}` would leave an Eigen
// vector uninitialised).
ProximityWatch watch_between(int a, int b, double distance) {
  ProximityWatch watch;
  watch.mover_a = a;
  watch.mover_b = b;
  watch.distance = distance;
  return watch;
}

double integrated_duration(double distance, MotionLimits limits) {
  MotionIntegrator integrator;
  std::vector<Mover> movers{{Eigen::Vector3d::Zero(), Eigen::Vector3d(distance, 0, 0), limits}};
  MotionStop stop = integrator.advance(0.0, kInf, movers, {});
  EXPECT_EQ(stop.arrived.size(), 1u);
  EXPECT_NEAR(movers[0].progress, distance, 1e-9);
  return stop.time;
}

TEST(TrapezoidProfile, ClosedFormHandlesTriangularAndTrapezoidalMoves) {
  MotionLimits limits{0.5, 1.0};
  EXPECT_DOUBLE_EQ(trapezoid_duration(1.0, limits), 1.0 / 0.5 + 0.5 / 1.0);  // cruises
  EXPECT_DOUBLE_EQ(trapezoid_duration(0.1, limits), 2.0 * std::sqrt(0.1));   // never cruises
  EXPECT_DOUBLE_EQ(trapezoid_duration(0.0, limits), 0.0);
  EXPECT_NEAR(trapezoid_progress(1.0, limits, 1.25), 0.5, 1e-12);  // symmetric midpoint
  EXPECT_DOUBLE_EQ(trapezoid_progress(1.0, limits, 10.0), 1.0);
}

TEST(MotionIntegrator, CvodeDurationsAgreeWithClosedFormWithinOnePercent) {
  for (MotionLimits limits :
       {MotionLimits{0.5, 1.0}, MotionLimits{0.8, 0.5}, MotionLimits{2.0, 0.3}}) {
    for (double d : {0.05, 0.2, 0.7, 1.5, 6.0}) {
      double expected = trapezoid_duration(d, limits);
      double got = integrated_duration(d, limits);
      EXPECT_NEAR(got, expected, 0.01 * expected) << "distance " << d;
    }
  }
}

TEST(MotionIntegrator, IntermediateStateFollowsTheClosedFormProfile) {
  MotionLimits limits{0.5, 1.0};
  MotionIntegrator integrator;
  std::vector<Mover> movers{{Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 2.0, 0), limits}};
  double t = 0;
  for (double next : {0.3, 1.0, 2.0, 3.9}) {
    MotionStop stop = integrator.advance(t, next, movers, {});
    EXPECT_TRUE(stop.arrived.empty());
    EXPECT_DOUBLE_EQ(stop.time, next);
    EXPECT_NEAR(movers[0].progress, trapezoid_progress(2.0, limits, next), 1e-6) << "t=" << next;
    t = next;
  }
  EXPECT_NEAR(movers[0].position().y(), trapezoid_progress(2.0, limits, 3.9), 1e-6);
}

TEST(MotionIntegrator, ProximityWatchFiresWhenTwoMoversMeet) {
  MotionLimits limits{0.5, 1.0};
  MotionIntegrator integrator;
  // Head-on along x from -1 and +1 to the origin: they meet near 0.1 m apart when each has
  // 0.05 m left, i.e. shortly before both arrive.
  std::vector<Mover> movers{{Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, 0, 0), limits},
                            {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 0), limits}};
  std::vector<ProximityWatch> watches{watch_between(0, 1, 0.1)};
  MotionStop stop = integrator.advance(0.0, kInf, movers, watches);
  ASSERT_TRUE(stop.too_close);
  EXPECT_NEAR((movers[0].position() - movers[1].position()).norm(), 0.1, 1e-4);
  double left = 1.0 - movers[0].progress;
  EXPECT_NEAR(left, 0.05, 1e-4);
  double braking = trapezoid_duration(1.0, limits) - std::sqrt(2 * left / limits.max_acceleration);
  EXPECT_NEAR(stop.time, braking, 1e-3);
}

TEST(MotionIntegrator, WatchOnAFixedPointFiresAtOnceWhenAlreadyTooClose) {
  MotionIntegrator integrator;
  std::vector<Mover> movers{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), {0.5, 1.0}}};
  ProximityWatch watch = watch_between(0, -1, 0.1);
  watch.fixed_b = Eigen::Vector3d(0.05, 0, 0);
  std::vector<ProximityWatch> watches{watch};
  MotionStop stop = integrator.advance(2.0, kInf, movers, watches);
  ASSERT_TRUE(stop.too_close);
  EXPECT_EQ(stop.time, 2.0);
}

TEST(MotionIntegrator, MoversMovingApartNeverTriggerTheWatch) {
  MotionIntegrator integrator;
  std::vector<Mover> movers{{Eigen::Vector3d(-0.2, 0, 0), Eigen::Vector3d(-1, 0, 0), {0.5, 1.0}},
                            {Eigen::Vector3d(0.2, 0, 0), Eigen::Vector3d(1, 0, 0), {0.5, 1.0}}};
  std::vector<ProximityWatch> watches{watch_between(0, 1, 0.1)};
  MotionStop stop = integrator.advance(0.0, kInf, movers, watches);
  EXPECT_FALSE(stop.too_close);
  EXPECT_FALSE(stop.arrived.empty());
}

TEST(MotionIntegrator, AWatchThatCannotFireBeforeBothArriveDoesNotShortenTheSteps) {
  // Two points brake slowly towards each other and stop 0.15 m apart (safety distance 0.1 m):
  // their segments are too short to close the margin, so the watch may not cost steps (a bound
  // from their speed limits alone would take ever shorter steps as the gap closes).
  const MotionLimits limits{0.5, 0.05};
  auto steps_for = [&](bool watched) {
    MotionIntegrator integrator;
    std::vector<Mover> movers{{Eigen::Vector3d(-3, 0, 0), Eigen::Vector3d(-0.075, 0, 0), limits},
                              {Eigen::Vector3d(3, 0, 0), Eigen::Vector3d(0.075, 0, 0), limits}};
    std::vector<ProximityWatch> watches;
    if (watched) watches.push_back(watch_between(0, 1, 0.1));
    MotionStop stop = integrator.advance(0, kInf, movers, watches);
    EXPECT_FALSE(stop.too_close);
    EXPECT_EQ(stop.arrived.size(), 2u);  // the moves are mirror images
    EXPECT_NEAR(stop.time, trapezoid_duration(2.925, limits), 1e-9);
    return integrator.steps_taken();
  };
  EXPECT_EQ(steps_for(true), steps_for(false));
}

TEST(MotionIntegrator, AWatchFiresOnAPointThatCameWithinItsRangeAfterTheOtherStopped) {
  // The first mover stops after 0.1 m, short of the second; the second comes on towards the
  // point where the first stopped and must be caught there (the first's distance left no longer
  // counts once it has arrived).
  MotionIntegrator integrator;
  std::vector<Mover> movers{{Eigen::Vector3d(-0.1, 0, 0), Eigen::Vector3d(0, 0, 0), {0.5, 1.0}},
                            {Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d(0.05, 0, 0), {0.5, 1.0}}};
  MotionStop stop = integrator.advance(0, kInf, movers, {watch_between(0, 1, 0.1)});
  ASSERT_EQ(stop.arrived, std::vector<int>{0});
  EXPECT_FALSE(stop.too_close);
  std::vector<Mover> still_moving{movers[1]};
  ProximityWatch on_stop = watch_between(-1, 0, 0.1);
  on_stop.fixed_a = movers[0].to;
  stop = integrator.advance(stop.time, kInf, still_moving, {on_stop});
  ASSERT_TRUE(stop.too_close);
  EXPECT_NEAR((still_moving[0].position() - movers[0].to).norm(), 0.1, 1e-6);
}

}  // namespace
}  // namespace lipbench
