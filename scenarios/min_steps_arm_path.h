#pragma once
// Arm motion in closed form for the minimal-step search: the legs of arm_route
// (harness/rules.h), as the simulator moves, and the arm-arm proximity check.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "harness/motion.h"
#include "harness/rules.h"
#include "harness/world.h"

namespace lipbench::min_steps_detail {

struct ArmPath {
  Eigen::Vector3d home, grasp, place;
  MotionLimits limits;
  /// One leg: a straight trapezoid move, then a dwell. The constants of trapezoid_progress
  /// (harness/motion.cpp) are computed once, by the same expressions, so position() returns
  /// exactly what from + (to - from) * (trapezoid_progress(len, limits, t) / len) returns.
  struct Piece {
    Eigen::Vector3d from, to;
    double move = 0;   ///< [s] trapezoid duration of from -> to
    double dwell = 0;  ///< [s] at `to` afterwards
    double len = 0, total = 0, a = 0, peak = 0, ramp = 0, ramp_distance = 0, cruise_end = 0;

    Piece(const Eigen::Vector3d& from_, const Eigen::Vector3d& to_, MotionLimits limits,
          double dwell_)
        : from(from_), to(to_), dwell(dwell_) {
      len = (to - from).norm();
      move = trapezoid_duration(len, limits);
      total = move;
      a = limits.max_acceleration;
      peak = std::min(limits.max_speed, std::sqrt(len * a));
      ramp = peak / a;
      ramp_distance = 0.5 * a * ramp * ramp;
      cruise_end = total - ramp;
    }
    double progress(double t) const {
      if (t <= 0) return 0;
      if (t >= total) return len;
      if (t <= ramp) return 0.5 * a * t * t;
      if (t <= cruise_end) return ramp_distance + peak * (t - ramp);
      const double left = total - t;
      return len - 0.5 * a * left * left;
    }
    Eigen::Vector3d position(double t) const {
      if (len <= 0) return to;
      return from + (to - from) * (progress(t) / len);
    }
  };
  std::vector<Piece> pieces;  ///< the legs of arm_route (harness/rules.h)
  double t_grasp_done = 0, t_release_done = 0, t_end = 0;

  double grasp_done() const { return t_grasp_done; }
  double release_done() const { return t_release_done; }
  double end() const { return t_end; }

  Eigen::Vector3d at(double t) const;
};

/// The closed-form path of `arm` doing the skill whose waypoints are `points`.
ArmPath make_arm_path(const Environment& env, const ArmSpec& arm, const ArmWaypoints& points);

/// True when the two end effectors come closer than `safety` [m] while both skills run: sampled
/// every 2 ms, with every local minimum near the threshold refined by golden-section search.
bool paths_collide(const ArmPath& a, const ArmPath& b, double safety);

}  // namespace lipbench::min_steps_detail
