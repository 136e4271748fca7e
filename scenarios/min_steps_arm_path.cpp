#include "scenarios/min_steps_arm_path.h"

#include <functional>
#include <limits>

namespace lipbench::min_steps_detail {

Eigen::Vector3d ArmPath::at(double t) const {
  for (const Piece& piece : pieces) {
    if (t < piece.move) return piece.position(t);
    t -= piece.move;
    if (t < piece.dwell) return piece.to;
    t -= piece.dwell;
  }
  return home;
}

ArmPath make_arm_path(const Environment& env, const ArmSpec& arm, const ArmWaypoints& points) {
  ArmPath p;
  p.home = arm.home;
  p.grasp = points.grasp;
  p.place = points.place;
  p.limits = {arm.max_speed, arm.max_acceleration};
  Eigen::Vector3d from = arm.home;
  double t = 0;
  for (const ArmLeg& leg : arm_route(env, arm, points)) {
    ArmPath::Piece piece(from, leg.to, p.limits, leg.dwell);
    t += piece.move + piece.dwell;
    if (leg.action == ArmLeg::Action::grasp) p.t_grasp_done = t;
    if (leg.action == ArmLeg::Action::release) p.t_release_done = t;
    p.pieces.push_back(piece);
    from = leg.to;
  }
  p.t_end = t;
  return p;
}

/// True when the two end effectors come closer than `safety` [m] while both skills run: sampled
/// every 2 ms, with every local minimum near the threshold refined by golden-section search.
bool paths_collide(const ArmPath& a, const ArmPath& b, double safety) {
  const double horizon = std::min(a.end(), b.end());
  auto dist = [&](double t) { return (a.at(t) - b.at(t)).norm(); };
  constexpr double dt = 0.002;
  const int n = static_cast<int>(std::ceil(horizon / dt));
  double prev2 = std::numeric_limits<double>::infinity();
  double prev = dist(0);
  if (prev < safety) return true;
  for (int i = 1; i <= n; ++i) {
    const double t = std::min(horizon, i * dt);
    const double d = dist(t);
    if (d < safety) return true;
    // prev at t - dt is a local minimum: refine on [t - 2 dt, t].
    if (prev <= prev2 && prev <= d && prev < safety + 0.05) {
      double lo = std::max(0.0, t - 2 * dt), hi = t;
      const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
      double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
      double f1 = dist(x1), f2 = dist(x2);
      for (int k = 0; k < 40; ++k) {
        if (f1 < f2) {
          hi = x2;
          x2 = x1;
          f2 = f1;
          x1 = hi - phi * (hi - lo);
          f1 = dist(x1);
        } else {
          lo = x1;
          x1 = x2;
          f1 = f2;
          x2 = lo + phi * (hi - lo);
          f2 = dist(x2);
        }
      }
      if (std::min(f1, f2) < safety) return true;
    }
    prev2 = prev;
    prev = d;
  }
  return false;
}

}  // namespace lipbench::min_steps_detail
