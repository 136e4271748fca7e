#include "harness/motion.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lipbench {

double trapezoid_duration(double distance, MotionLimits limits) {
  const double v = limits.max_speed, a = limits.max_acceleration;
  if (distance <= 0) return 0;
  if (distance >= v * v / a) return distance / v + v / a;
  return 2.0 * std::sqrt(distance / a);
}

double trapezoid_progress(double distance, MotionLimits limits, double t) {
  const double a = limits.max_acceleration;
  const double total = trapezoid_duration(distance, limits);
  if (t <= 0) return 0;
  if (t >= total) return distance;
  const double peak = std::min(limits.max_speed, std::sqrt(distance * a));
  const double ramp = peak / a;  // duration of the acceleration and of the braking phase
  if (t <= ramp) return 0.5 * a * t * t;
  const double ramp_distance = 0.5 * a * ramp * ramp;
  const double cruise_end = total - ramp;
  if (t <= cruise_end) return ramp_distance + peak * (t - ramp);
  const double left = total - t;
  return distance - 0.5 * a * left * left;
}

Eigen::Vector3d Mover::position() const {
  const double len = length();
  if (len <= 0) return to;
  return from + (to - from) * (progress / len);
}

namespace {

struct SystemData {
  std::vector<Mover>* movers;
  const std::vector<ProximityWatch>* watches;
};

void write_positions(const SystemData& data, const double* y, std::size_t index,
                     Eigen::Vector3d& out, bool use_a) {
  const ProximityWatch& w = (*data.watches)[index];
  int mover = use_a ? w.mover_a : w.mover_b;
  if (mover < 0) {
    out = use_a ? w.fixed_a : w.fixed_b;
    return;
  }
  const Mover& m = (*data.movers)[static_cast<std::size_t>(mover)];
  const double len = m.length();
  out = len <= 0 ? m.to : Eigen::Vector3d(m.from + (m.to - m.from) * (y[2 * mover] / len));
}

int right_hand_side(realtype, N_Vector y, N_Vector ydot, void* user) {
  auto* data = static_cast<SystemData*>(user);
  const double* state = N_VGetArrayPointer(y);
  double* rate = N_VGetArrayPointer(ydot);
  for (std::size_t i = 0; i < data->movers->size(); ++i) {
    const Mover& m = (*data->movers)[i];
    rate[2 * i] = state[2 * i + 1];
    switch (m.phase) {
      case Mover::Phase::accelerating:
        rate[2 * i + 1] = m.limits.max_acceleration;
        break;
      case Mover::Phase::cruising:
        rate[2 * i + 1] = 0;
        break;
      case Mover::Phase::braking:
        rate[2 * i + 1] = -m.limits.max_acceleration;
        break;
    }
  }
  return 0;
}

int root_functions(realtype, N_Vector y, realtype* g, void* user) {
  auto* data = static_cast<SystemData*>(user);
  const double* state = N_VGetArrayPointer(y);
  const std::size_t n = data->movers->size();
  for (std::size_t i = 0; i < n; ++i) {
    const Mover& m = (*data->movers)[i];
    const double s = state[2 * i], v = state[2 * i + 1];
    const double braking_room = (m.length() - s) - v * v / (2 * m.limits.max_acceleration);
    switch (m.phase) {
      case Mover::Phase::accelerating:
        g[2 * i] = m.limits.max_speed - v;  // cruise speed reached
        g[2 * i + 1] = braking_room;        // must start braking
        break;
      case Mover::Phase::cruising:
        g[2 * i] = 1.0;
        g[2 * i + 1] = braking_room;
        break;
      case Mover::Phase::braking:
        g[2 * i] = 1.0;
        g[2 * i + 1] = v;  // at rest: arrived
        break;
    }
  }
  for (std::size_t k = 0; k < data->watches->size(); ++k) {
    Eigen::Vector3d a, b;
    write_positions(*data, state, k, a, true);
    write_positions(*data, state, k, b, false);
    const double d = (*data->watches)[k].distance;
    g[2 * n + k] = (a - b).squaredNorm() - d * d;
  }
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODE failed in ") + what + " (flag " +
                             std::to_string(flag) + ")");
}

double watch_distance_sq(const ProximityWatch& w, const std::vector<Mover>& movers) {
  Eigen::Vector3d a =
      w.mover_a < 0 ? w.fixed_a : movers[static_cast<std::size_t>(w.mover_a)].position();
  Eigen::Vector3d b =
      w.mover_b < 0 ? w.fixed_b : movers[static_cast<std::size_t>(w.mover_b)].position();
  return (a - b).squaredNorm();
}

/// Seconds: the longest step while two watched points may come within the safety distance
/// before the step ends (a brief close pass must not fall between two steps).
constexpr double kCloseStep = 0.01;

/// The distance [m] mover `m` has left to its destination.
double distance_left(const Mover& m) { return std::max(0.0, m.length() - m.progress); }

/// The longest step [s] over which no watch can fire: every watch's distance exceeds the safety
/// distance by more than the two points can close in that time (each at its speed bound, and no
/// farther than the rest of its segment); at least kCloseStep. Infinite without watches (the
/// phase-switch root functions are monotone within a phase, so no sign change can be stepped
/// over) and for a watch whose points cannot close the margin before both arrive.
double safe_step(const std::vector<Mover>& movers, const std::vector<ProximityWatch>& watches) {
  double step = std::numeric_limits<double>::infinity();
  for (const auto& w : watches) {
    const Mover* a = w.mover_a >= 0 ? &movers[static_cast<std::size_t>(w.mover_a)] : nullptr;
    const Mover* b = w.mover_b >= 0 ? &movers[static_cast<std::size_t>(w.mover_b)] : nullptr;
    if (!a && !b) continue;
    const double margin = std::sqrt(watch_distance_sq(w, movers)) - w.distance;
    const double rest_a = a ? distance_left(*a) : 0.0, rest_b = b ? distance_left(*b) : 0.0;
    if (rest_a + rest_b < margin) continue;  // both arrive before they could come too close
    // The first time the two could have closed the margin: at the sum of their speed bounds
    // until one of them arrives, then at the other's alone.
    const double speed_a = a ? a->limits.max_speed : 0.0, speed_b = b ? b->limits.max_speed : 0.0;
    double h = margin / (speed_a + speed_b);
    if (speed_a * h > rest_a)
      h = (margin - rest_a) / speed_b;
    else if (speed_b * h > rest_b)
      h = (margin - rest_b) / speed_a;
    step = std::min(step, std::max(kCloseStep, h));
  }
  return step;
}

/// The rest of a mover's move from its state, in closed form: the phases it has left, each with
/// its duration [s] and constant acceleration [m/s^2], as the integrated system would switch
/// them (cruise speed reached, braking room used up, at rest).
struct Segment {
  Mover::Phase phase;
  double duration;
  double acceleration;
};

std::vector<Segment> remaining_segments(const Mover& m) {
  const double a = m.limits.max_acceleration, vmax = m.limits.max_speed;
  const double left = std::max(0.0, m.length() - m.progress), v = m.speed;
  std::vector<Segment> segments;
  double cruise_speed = v;
  if (m.phase == Mover::Phase::accelerating) {
    // Accelerate to the cruise speed, or to the peak from which braking ends at the destination.
    const double peak = std::min(vmax, std::sqrt(a * left + 0.5 * v * v));
    segments.push_back({Mover::Phase::accelerating, std::max(0.0, (peak - v) / a), a});
    cruise_speed = peak;
    const double covered = (peak * peak - v * v) / (2 * a);
    const double cruise = std::max(0.0, left - covered - peak * peak / (2 * a));
    if (peak >= vmax)
      segments.push_back({Mover::Phase::cruising, cruise_speed > 0 ? cruise / cruise_speed : 0, 0});
  } else if (m.phase == Mover::Phase::cruising) {
    const double cruise = std::max(0.0, left - v * v / (2 * a));
    segments.push_back({Mover::Phase::cruising, v > 0 ? cruise / v : 0, 0});
  }
  segments.push_back({Mover::Phase::braking, cruise_speed / a, -a});
  return segments;
}

}  // namespace

/// The largest factor by which CVODE may lengthen its step from one step to the next.
constexpr double kStepGrowth = 100;

/// One CVODE integrator for a fixed number of movers, re-initialised for every call.
struct CvodeSolver {
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver solver = nullptr;

  CvodeSolver(std::size_t n, SUNContext context) {
    y = N_VNew_Serial(static_cast<sunindextype>(2 * n), context);
    if (!y) throw std::runtime_error("CVODE failed in N_VNew_Serial");
    N_VConst(0.0, y);
    mem = CVodeCreate(CV_ADAMS, context);
    if (!mem) throw std::runtime_error("CVODE failed in CVodeCreate");
    check(CVodeInit(mem, right_hand_side, 0.0, y), "CVodeInit");
    check(CVodeSStolerances(mem, 1e-10, 1e-10), "CVodeSStolerances");
    solver = SUNNonlinSol_FixedPoint(y, 0, context);
    check(CVodeSetNonlinearSolver(mem, solver), "CVodeSetNonlinearSolver");
    check(CVodeSetMaxNumSteps(mem, 1000000), "CVodeSetMaxNumSteps");
    check(CVodeSetNoInactiveRootWarn(mem), "CVodeSetNoInactiveRootWarn");
    // The motion within a phase is quadratic in time, which the second-order Adams method
    // integrates exactly: higher orders would only cost work per step.
    check(CVodeSetMaxOrd(mem, 2), "CVodeSetMaxOrd");
    // The order-2 steps are exact for this motion, so their error estimates are rounding noise:
    // let the step grow up to 100-fold per step (CVODE's default is 10) after a restart at a
    // phase switch, where the first order-1 steps are short. Far larger factors (10^4) make CVODE
    // oscillate between huge and tiny steps.
    check(CVodeSetEtaMax(mem, kStepGrowth), "CVodeSetEtaMax");
    check(CVodeSetEtaMaxEarlyStep(mem, kStepGrowth), "CVodeSetEtaMaxEarlyStep");
    // Fused vector operations: one loop per linear combination instead of one per term.
    check(N_VEnableFusedOps_Serial(y, SUNTRUE), "N_VEnableFusedOps_Serial");
  }
  ~CvodeSolver() {
    if (solver) SUNNonlinSolFree(solver);
    if (mem) CVodeFree(&mem);
    if (y) N_VDestroy(y);
  }
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  /// Copies the movers' progress and speed into `y`.
  void load(const std::vector<Mover>& movers) {
    double* state = N_VGetArrayPointer(y);
    for (std::size_t i = 0; i < movers.size(); ++i) {
      state[2 * i] = movers[i].progress;
      state[2 * i + 1] = movers[i].speed;
    }
  }
};

/// The CVODE context and one integrator per number of movers, kept between calls (a trial moves
/// one, two or three robots at a time, over and over).
struct MotionIntegrator::Impl {
  SUNContext context = nullptr;
  std::vector<std::unique_ptr<CvodeSolver>> solvers;  ///< by number of movers

  Impl() { check(SUNContext_Create(nullptr, &context), "SUNContext_Create"); }
  ~Impl() {
    solvers.clear();
    SUNContext_Free(&context);
  }
  /// The integrator for n movers, holding their state at t0.
  CvodeSolver& prepare(std::size_t n, double t0, const std::vector<Mover>& movers) {
    if (solvers.size() <= n) solvers.resize(n + 1);
    if (!solvers[n]) solvers[n] = std::make_unique<CvodeSolver>(n, context);
    CvodeSolver& solver = *solvers[n];
    solver.load(movers);
    check(CVodeReInit(solver.mem, t0, solver.y), "CVodeReInit");
    return solver;
  }
};

MotionIntegrator::MotionIntegrator() : impl_(std::make_unique<Impl>()) {}

MotionStop MotionIntegrator::advance_in_closed_form(double t0, double t_stop,
                                                    std::vector<Mover>& movers) {
  MotionStop stop;
  const double horizon = std::isfinite(t_stop) ? t_stop : t0 + 1e6;
  std::vector<std::vector<Segment>> plans;
  std::vector<double> arrivals;
  double first = std::numeric_limits<double>::infinity();
  for (const Mover& m : movers) {
    plans.push_back(remaining_segments(m));
    double at = t0;
    for (const Segment& segment : plans.back()) at += segment.duration;
    arrivals.push_back(at);
    first = std::min(first, at);
  }
  stop.time = first <= horizon ? first : horizon;
  for (std::size_t i = 0; i < movers.size(); ++i) {
    Mover& m = movers[i];
    if (first <= horizon && arrivals[i] == first) {
      m.progress = m.length();
      m.speed = 0;
      m.phase = Mover::Phase::braking;
      stop.arrived.push_back(static_cast<int>(i));
      continue;
    }
    double elapsed = stop.time - t0, s = m.progress, v = m.speed;
    for (std::size_t k = 0; k < plans[i].size(); ++k) {
      const Segment& segment = plans[i][k];
      const bool last = k + 1 == plans[i].size();
      const double d = last ? elapsed : std::min(elapsed, segment.duration);
      s += v * d + 0.5 * segment.acceleration * d * d;
      v += segment.acceleration * d;
      elapsed -= d;
      m.phase = segment.phase;
      if (elapsed <= 0) break;
    }
    m.progress = std::clamp(s, 0.0, m.length());
    m.speed = std::max(0.0, v);
  }
  return stop;
}
MotionIntegrator::~MotionIntegrator() = default;

MotionStop MotionIntegrator::advance(double t0, double t_stop, std::vector<Mover>& movers,
                                     const std::vector<ProximityWatch>& watches) {
  MotionStop stop;
  stop.time = t0;
  for (std::size_t k = 0; k < watches.size(); ++k) {
    if (watch_distance_sq(watches[k], movers) < watches[k].distance * watches[k].distance) {
      stop.too_close = static_cast<int>(k);
      return stop;
    }
  }
  for (std::size_t i = 0; i < movers.size(); ++i) {
    if (movers[i].length() - movers[i].progress <= 1e-12 && movers[i].speed <= 1e-12) {
      stop.arrived.push_back(static_cast<int>(i));
    }
  }
  if (!stop.arrived.empty() || movers.empty()) {
    if (movers.empty()) stop.time = t_stop;
    return stop;
  }
  constexpr double kTimeResolution = 1e-12;  // [s] steps shorter than this are not integrated
  if (t_stop <= t0 + kTimeResolution) return stop;

  // Without watches the movers do not interact and each one's motion has a closed form.
  if (watches.empty()) return advance_in_closed_form(t0, t_stop, movers);

  const std::size_t n = movers.size();
  const int nroots = static_cast<int>(2 * n + watches.size());
  SystemData data{&movers, &watches};
  CvodeSolver& solver = impl_->prepare(n, t0, movers);
  void* mem = solver.mem;
  N_Vector y = solver.y;
  check(CVodeSetUserData(mem, &data), "CVodeSetUserData");
  check(CVodeRootInit(mem, nroots, root_functions), "CVodeRootInit");
  std::vector<int> directions(static_cast<std::size_t>(nroots), -1);
  check(CVodeSetRootDirection(mem, directions.data()), "CVodeSetRootDirection");

  const bool bounded = std::isfinite(t_stop);
  const double horizon = bounded ? t_stop : t0 + 1e6;
  check(CVodeSetStopTime(mem, horizon), "CVodeSetStopTime");
  std::vector<int> found(static_cast<std::size_t>(nroots));
  double t = t0;
  long counted = 0;  // steps of this CVODE history already added to steps_
  auto count_steps = [&] {
    long nsteps = 0;
    CVodeGetNumSteps(mem, &nsteps);
    steps_ += nsteps - counted;
    counted = nsteps;
  };
  while (true) {
    if (t >= horizon - kTimeResolution) {
      stop.time = horizon;
      count_steps();
      return stop;
    }
    // One step at a time, each bounded by how soon a watch could fire (safe_step).
    const double max_step = safe_step(movers, watches);
    check(CVodeSetMaxStep(mem, std::isfinite(max_step) ? max_step : 0.0), "CVodeSetMaxStep");
    int flag = CVode(mem, horizon, y, &t, CV_ONE_STEP);
    check(flag, "CVode");
    const double* state = N_VGetArrayPointer(y);
    for (std::size_t i = 0; i < n; ++i) {
      movers[i].progress = std::clamp(state[2 * i], 0.0, movers[i].length());
      movers[i].speed = std::max(0.0, state[2 * i + 1]);
    }
    stop.time = t;
    if (flag == CV_TSTOP_RETURN) {
      count_steps();
      return stop;  // reached t_stop
    }
    if (flag != CV_ROOT_RETURN) continue;
    check(CVodeGetRootInfo(mem, found.data()), "CVodeGetRootInfo");
    for (std::size_t i = 0; i < n; ++i) {
      Mover& m = movers[i];
      if (found[2 * i] != 0 && m.phase == Mover::Phase::accelerating) {
        m.phase = Mover::Phase::cruising;
        m.speed = m.limits.max_speed;
      }
      if (found[2 * i + 1] != 0) {
        if (m.phase == Mover::Phase::braking) {
          m.progress = m.length();
          m.speed = 0;
          stop.arrived.push_back(static_cast<int>(i));
        } else {
          m.phase = Mover::Phase::braking;
        }
      }
    }
    for (std::size_t k = 0; k < watches.size(); ++k) {
      if (found[2 * n + k] != 0) {
        stop.too_close = static_cast<int>(k);
        break;
      }
    }
    count_steps();
    if (!stop.arrived.empty() || stop.too_close) return stop;
    solver.load(movers);
    check(CVodeReInit(mem, t, y), "CVodeReInit");
    counted = 0;
  }
}

}  // namespace lipbench
