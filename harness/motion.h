#pragma once
// Robot motion: rest-to-rest straight-line moves under a speed and an acceleration bound
// (trapezoidal speed profiles), integrated with SUNDIALS CVODE while proximity watches are set:
// CVODE's root-finding detects the profile's switching points, arrival, and two points coming
// closer than a safety distance. Without watches the movers do not interact and advance() takes
// each profile in closed form (the same motion to about 1e-9, without integration steps). The
// closed-form profile also serves as a cross-check and for planning-time estimates.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <vector>

namespace lipbench {

/// Speed [m/s] and acceleration [m/s^2] bounds of a moving point; both positive.
struct MotionLimits {
  double max_speed = 0.5;
  double max_acceleration = 1.0;
};

/// Duration [s] of a rest-to-rest move over `distance` [m] (closed form).
double trapezoid_duration(double distance, MotionLimits limits);
/// Distance covered [m] at time t [s] after the start of such a move (closed form), clamped.
double trapezoid_progress(double distance, MotionLimits limits, double t);

/// One point moving in a straight line from `from` to `to`, starting and ending at rest.
/// `progress` and `speed` are the integrated state along the segment.
struct Mover {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
  MotionLimits limits;
  double progress = 0;  ///< distance covered along the segment [m]
  double speed = 0;     ///< current speed [m/s]
  enum class Phase { accelerating, cruising, braking } phase = Phase::accelerating;

  double length() const { return (to - from).norm(); }
  Eigen::Vector3d position() const;
};

/// A proximity watch: fires when the distance between two points drops below `distance` [m].
/// Each point is a mover (index into the mover list) or a fixed position.
struct ProximityWatch {
  int mover_a = -1;  ///< -1: use fixed_a
  int mover_b = -1;  ///< -1: use fixed_b
  Eigen::Vector3d fixed_a = Eigen::Vector3d::Zero();
  Eigen::Vector3d fixed_b = Eigen::Vector3d::Zero();
  double distance = 0;
};

/// Why MotionIntegrator::advance returned.
struct MotionStop {
  double time = 0;               ///< [s]
  std::vector<int> arrived;      ///< movers that arrived at `time`
  std::optional<int> too_close;  ///< index of a watch whose points came too close at `time`
};

/// Integrates movers with CVODE (Adams, fixed-point iteration) between discrete events.
/// Reusable across calls; one per simulator (not thread-safe).
class MotionIntegrator {
 public:
  MotionIntegrator();
  ~MotionIntegrator();
  MotionIntegrator(const MotionIntegrator&) = delete;
  MotionIntegrator& operator=(const MotionIntegrator&) = delete;

  /// Advances every mover from time t0 until t_stop, the first arrival, or the first watch that
  /// fires, whichever is earliest; movers' state is updated to the returned time. With watches
  /// the motion is integrated with CVODE; without, it is taken in closed form. Movers that are
  /// already at their destination are reported as arrived at t0. Throws std::runtime_error on a
  /// CVODE failure.
  MotionStop advance(double t0, double t_stop, std::vector<Mover>& movers,
                     const std::vector<ProximityWatch>& watches);

  /// Number of CVODE integration steps taken so far (for benchmarks and diagnostics).
  long steps_taken() const { return steps_; }

 private:
  /// advance() without watches: each mover's rest-to-rest profile in closed form (no CVODE
  /// steps).
  MotionStop advance_in_closed_form(double t0, double t_stop, std::vector<Mover>& movers);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  long steps_ = 0;
};

}  // namespace lipbench
