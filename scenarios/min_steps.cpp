#include "scenarios/min_steps.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bitset>
#include <chrono>
#include <cmath>
#include <cstring>
#include <deque>
#include <functional>
#include <limits>
#include <set>
#include <span>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "harness/simulator.h"
#include "scenarios/min_steps_heuristic.h"
#include "scenarios/min_steps_round.h"
#include "util/durations.h"

namespace lipbench {

using namespace min_steps_detail;

namespace {

/// The per-robot move lists a joint action is drawn from, and the objects every joint action must
/// move (see Search::filter).
struct JointChoices {
  std::vector<std::vector<int>> choices;  ///< per robot: move indices (stay is implicit)
  std::uint32_t must = 0;                 ///< objects that every enumerated action moves
  std::vector<std::uint32_t> movable;     ///< per robot r: objects robots r.. can move
};

/// Calls f(action) for every joint action with at least one acting robot: one move or stay per
/// robot, in robot order, that moves every object of `j.must`. Combinations that move one object
/// twice (interference) are skipped.
template <typename F>
void for_each_joint(const Expansion& e, const JointChoices& j, F&& f) {
  std::vector<int> action;
  action.reserve(j.choices.size());
  auto rec = [&](auto&& self, std::size_t r, std::uint32_t moved) -> void {
    if (j.must & ~moved & ~j.movable[r]) return;  // a must-move object no later robot can move
    if (r == j.choices.size()) {
      if (!action.empty()) f(action);
      return;
    }
    self(self, r + 1, moved);  // stay
    for (int index : j.choices[r]) {
      const std::uint32_t bit = 1u << e.moves[static_cast<std::size_t>(index)].object;
      if (moved & bit) continue;
      action.push_back(index);
      self(self, r + 1, moved | bit);
      action.pop_back();
    }
  };
  rec(rec, 0, 0);
}

std::map<std::string, Skill> to_step(const Model& m, const Expansion& e,
                                     const std::vector<int>& action) {
  std::map<std::string, Skill> step;
  for (int index : action) {
    const Move& mv = e.moves[static_cast<std::size_t>(index)];
    step[m.robot_name(mv.robot)] = mv.skill;
  }
  return step;
}

/// A step as canonical text, for the forbidden set.
std::string step_key(const std::map<std::string, Skill>& step) {
  std::string key;
  for (const auto& [robot, skill] : step) key += robot + "=" + to_string(skill) + ";";
  return key;
}

struct PathStep {
  Code state;                           ///< before the step
  std::map<std::string, Skill> skills;  ///< the step
};

/// The search proper: iterative-deepening A* with a transposition table, or breadth-first.
class Search {
 public:
  Search(const Environment& env, const WorldState& initial, const Goal& goal,
         const MinStepsOptions& options)
      : env_(env),
        initial_(initial),
        goal_(goal),
        options_(options),
        model_(env),
        rounds_(model_),
        h_(model_, goal) {
    // Two mobile robots with the same capacity and motion limits are interchangeable: the goal
    // never names robots, so renaming them maps plans to plans of the same length.
    const auto& mobiles = env.mobiles;
    swap_mobiles_ = options.use_heuristic && mobiles.size() == 2 &&
                    mobiles[0].capacity == mobiles[1].capacity &&
                    mobiles[0].max_speed == mobiles[1].max_speed &&
                    mobiles[0].max_acceleration == mobiles[1].max_acceleration;
  }

  Result<MinStepsResult> run() {
    const Code root = model_.encode(initial_);
    if (h_.satisfied(root)) return fail("the goal already holds at step 0");
    const int h0 = options_.use_heuristic ? h_(root) : 0;
    if (h0 >= kInfinity)
      return fail("unsolvable: an object cannot be brought where the goal needs it");
    MinStepsResult result;
    result.lower_bound = h0;
    const auto started = std::chrono::steady_clock::now();
    while (true) {
      std::optional<std::vector<PathStep>> found;
      if (options_.use_heuristic) {
        found = ida(root, h0);
      } else {
        found = bfs(root);
      }
      if (!found) {
        if (limit_hit_) return fail(limit_hit_message_);
        return fail("unsolvable: no plan of at most " + std::to_string(options_.max_steps) +
                    " rounds reaches the goal");
      }
      Plan plan;
      for (const auto& step : *found) plan.steps.push_back(step.skills);
      auto rejected_at = verify(plan, *found);
      if (!rejected_at) {
        result.steps = static_cast<int>(plan.steps.size());
        result.plan = std::move(plan);
        break;
      }
      ++rejections_;
      if (rejections_ > options_.max_simulator_rejections) {
        return fail("the simulator rejected " + std::to_string(rejections_) +
                    " plans of the search; giving up");
      }
      const PathStep& bad = (*found)[static_cast<std::size_t>(*rejected_at)];
      forbidden_.insert({bad.state, step_key(bad.skills)});
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    result.expanded = expanded_;
    result.joint_actions = evaluated_;
    result.simulator_rejections = rejections_;
    result.method = fmt::format(
        "{}: {} rounds{}; {} states expanded, {} joint actions evaluated, {} arm-pair proximity "
        "checks; {} plan{} rejected by the simulator; reference plan verified with execute_plan "
        "(sync); {:.3f} s",
        options_.use_heuristic ? "ida*" : "bfs", result.steps,
        options_.use_heuristic ? fmt::format(" (lower bound at step 0: {})", h0) : "", expanded_,
        evaluated_, rounds_.collision_checks(), rejections_, rejections_ == 1 ? "" : "s", seconds);
    return result;
  }

 private:
  static constexpr std::size_t kDropped = static_cast<std::size_t>(-1);

  /// The key of a state for the transposition table and for merging children: the state itself,
  /// or the smaller of it and its image with the two mobile robots swapped.
  Code key(const Code& c) const {
    if (!swap_mobiles_) return c;
    Code swapped = c;
    const int n = model_.objects();
    std::swap(swapped[static_cast<std::size_t>(n)], swapped[static_cast<std::size_t>(n + 1)]);
    const int a = kOnRobot + model_.mobile_robot(0), b = kOnRobot + model_.mobile_robot(1);
    for (int i = 0; i < n; ++i) {
      auto& slot = swapped[static_cast<std::size_t>(i)];
      if (slot == a) {
        slot = static_cast<std::uint8_t>(b);
      } else if (slot == b) {
        slot = static_cast<std::uint8_t>(a);
      }
    }
    return std::min(c, swapped);
  }

  struct Child {
    Code code;
    int h = 0;
    int work = 0;                           ///< tie-breaker: remaining per-object work
    std::vector<std::vector<int>> actions;  ///< joint actions that lead here
  };

  /// The joint actions worth enumerating for children(c, e, max_h): exactly those whose child
  /// can have a lower bound of at most max_h (the others' children are dropped by children()
  /// anyway). An object that stands directly on a spot or a tray keeps its location when no skill
  /// moves it, so when its placement_bound there exceeds max_h, every action that leaves it
  /// unmoved is dropped: it must move. An arm move that puts it onto a spot, or a transport that
  /// unloads it onto any handover spot of the destination, with a placement_bound above max_h
  /// there, makes every child that contains it dropped: the move is left out. The enumeration
  /// order of the remaining actions is unchanged, so the search is the same one.
  JointChoices filter(const Code& c, const Expansion& e, int max_h) const {
    JointChoices j;
    j.choices = e.choices;
    j.movable.assign(j.choices.size() + 1, 0);
    if (!options_.use_heuristic || !options_.prune_joint_actions || max_h >= kInfinity) return j;
    for (int i = 0; i < model_.objects(); ++i) {
      const int code = c[static_cast<std::size_t>(i)];
      if (!is_object(code) && h_.placement_bound(i, code) > max_h) j.must |= 1u << i;
    }
    for (auto& list : j.choices) {
      std::erase_if(list, [&](int index) {
        const Move& mv = e.moves[static_cast<std::size_t>(index)];
        if (!mv.transport)
          return is_spot(mv.dest) && h_.placement_bound(mv.object, mv.dest) > max_h;
        for (int h : model_.handovers(mv.dest_area)) {
          if (h_.placement_bound(mv.object, h) <= max_h) return false;
        }
        return true;
      });
    }
    for (std::size_t r = j.choices.size(); r-- > 0;) {
      j.movable[r] = j.movable[r + 1];
      for (int index : j.choices[r])
        j.movable[r] |= 1u << e.moves[static_cast<std::size_t>(index)].object;
    }
    return j;
  }

  /// Children of a state (deduplicated), each with its lower bound and the joint actions.
  std::vector<Child> children(const Code& c, const Expansion& e, int max_h) {
    std::vector<Child> out;
    std::unordered_map<Code, std::size_t, CodeHash> index;
    Code child;
    for_each_joint(e, filter(c, e, max_h), [&](const std::vector<int>& action) {
      ++evaluated_;
      if (rounds_.compose(c, e, action, child) != Reject::none) return;
      if (child == c) return;
      const Code k = key(child);
      auto it = index.find(k);
      if (it != index.end()) {
        if (it->second != kDropped) out[it->second].actions.push_back(action);
        return;
      }
      int work = 0;
      const int h = options_.use_heuristic ? h_.evaluate(child, &work) : 0;
      if (h > max_h) {
        index.emplace(k, kDropped);
        return;
      }
      index.emplace(k, out.size());
      out.push_back({child, h, work, {action}});
    });
    return out;
  }

  /// The first joint action to `child` that is allowed and collision-free, if any.
  std::optional<std::vector<int>> usable_action(const Code& from, const Expansion& e,
                                                const Child& child) {
    for (const auto& action : child.actions) {
      if (!forbidden_.empty() && forbidden_.count({from, step_key(to_step(model_, e, action))})) {
        continue;
      }
      if (rounds_.collides(e, action)) continue;
      return action;
    }
    return std::nullopt;
  }

  bool over_limit() {
    // The clock is read every 4096 expansions: cheap, and a few milliseconds late at most.
    const bool out_of_states = expanded_ >= options_.max_expansions;
    const bool out_of_time =
        (expanded_ & 4095) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count() >
            options_.max_seconds;
    if (!out_of_states && !out_of_time) return false;
    limit_hit_ = true;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
    limit_hit_message_ = fmt::format(
        "search gave up after {} / {} states expanded without a verified plan (budget: "
        "{} states, {} per trial)",
        format_seconds(seconds, 1), expanded_, options_.max_expansions,
        format_seconds(options_.max_seconds));
    return true;
  }

  std::optional<std::vector<PathStep>> ida(const Code& root, int h0) {
    for (int bound = h0; bound <= options_.max_steps; ++bound) {
      std::vector<PathStep> path;
      if (dfs(root, 0, bound, path)) return path;
      if (limit_hit_) return std::nullopt;
    }
    return std::nullopt;
  }

  bool dfs(const Code& c, int g, int bound, std::vector<PathStep>& path) {
    if (h_.satisfied(c)) return true;
    const int budget = bound - g;
    const Code k = key(c);
    auto known = tt_.find(k);
    if (known != tt_.end() && known->second >= budget) return false;
    if (budget <= 0 || over_limit()) return false;
    ++expanded_;
    const Expansion e = rounds_.expand(c);
    std::vector<Child> kids = children(c, e, budget - 1);
    std::stable_sort(kids.begin(), kids.end(), [](const Child& a, const Child& b) {
      return a.h != b.h ? a.h < b.h : a.work < b.work;
    });
    for (const Child& kid : kids) {
      auto action = usable_action(c, e, kid);
      if (!action) continue;
      path.push_back({c, to_step(model_, e, *action)});
      if (dfs(kid.code, g + 1, bound, path)) return true;
      path.pop_back();
      if (limit_hit_) return false;
    }
    tt_[k] = std::max(known != tt_.end() ? known->second : 0, budget);
    return false;
  }

  std::optional<std::vector<PathStep>> bfs(const Code& root) {
    struct Parent {
      Code from;
      std::map<std::string, Skill> step;
    };
    std::unordered_map<Code, Parent, CodeHash> parent;
    parent.emplace(root, Parent{root, {}});
    std::vector<Code> frontier{root};
    for (int depth = 0; depth < options_.max_steps && !frontier.empty(); ++depth) {
      std::vector<Code> next;
      for (const Code& c : frontier) {
        if (over_limit()) return std::nullopt;
        ++expanded_;
        const Expansion e = rounds_.expand(c);
        for (const Child& kid : children(c, e, kInfinity)) {
          if (parent.count(kid.code)) continue;
          auto action = usable_action(c, e, kid);
          if (!action) continue;
          parent.emplace(kid.code, Parent{c, to_step(model_, e, *action)});
          if (h_.satisfied(kid.code)) {
            std::vector<PathStep> path;
            for (Code at = kid.code; !(at == root);) {
              const Parent& p = parent.at(at);
              path.push_back({p.from, p.step});
              at = p.from;
            }
            std::reverse(path.begin(), path.end());
            return path;
          }
          next.push_back(kid.code);
        }
      }
      frontier.swap(next);
    }
    return std::nullopt;
  }

  /// Executes the plan in the simulator; the index of the first step where the simulator and the
  /// model disagree, or std::nullopt when the plan succeeds with the goal in exactly its length.
  std::optional<int> verify(const Plan& plan, const std::vector<PathStep>& path) {
    ExecutionResult run = execute_plan(env_, initial_, plan, ExecutionMode::sync);
    if (run.success && evaluate(goal_, env_, run.final_state).satisfied &&
        run.steps == static_cast<int>(plan.steps.size())) {
      return std::nullopt;
    }
    if (run.failure) {
      for (const auto& entry : run.timeline) {
        if (!entry.succeeded) return entry.step - 1;
      }
    }
    // Replay round by round to find where the states part.
    Simulator sim(env_, initial_);
    for (std::size_t i = 0; i < plan.steps.size(); ++i) {
      sim.run_round(plan.steps[i], static_cast<int>(i) + 1);
      const Code expected = i + 1 < path.size() ? path[i + 1].state : Code{};
      if (i + 1 < path.size() && !(model_.encode(sim.state()) == expected)) {
        return static_cast<int>(i);
      }
    }
    return static_cast<int>(plan.steps.size()) - 1;
  }

  struct ForbiddenHash {
    std::size_t operator()(const std::pair<Code, std::string>& k) const {
      return CodeHash{}(k.first) ^ std::hash<std::string>{}(k.second);
    }
  };

  const Environment& env_;
  const WorldState& initial_;
  const Goal& goal_;
  MinStepsOptions options_;
  Model model_;
  RoundModel rounds_;
  Heuristic h_;
  bool swap_mobiles_ = false;
  std::unordered_map<Code, int, CodeHash> tt_;
  std::unordered_set<std::pair<Code, std::string>, ForbiddenHash> forbidden_;
  long expanded_ = 0;
  long evaluated_ = 0;
  int rejections_ = 0;
  bool limit_hit_ = false;
  std::string limit_hit_message_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace

Result<WorldState> predict_sync_round(const Environment& env, const WorldState& state,
                                      const std::map<std::string, Skill>& skills) {
  Model model(env);
  RoundModel rounds(model);
  const Code c = model.encode(state);
  const Expansion e = rounds.expand(c);
  std::vector<int> action;
  for (const auto& [robot, skill] : skills) {
    if (skill.is_idle()) continue;
    const int r = model.robot_index(robot);
    int found = -1;
    for (int index : e.choices[static_cast<std::size_t>(r)]) {
      if (e.moves[static_cast<std::size_t>(index)].skill == skill) found = index;
    }
    if (found < 0) {
      auto why = check_skill_preconditions(env, state, robot, skill);
      return fail(robot + " " + to_string(skill) + ": " +
                  (why ? std::string("not applicable") : why.error().message));
    }
    action.push_back(found);
  }
  std::sort(action.begin(), action.end(), [&](int a, int b) {
    return e.moves[static_cast<std::size_t>(a)].robot < e.moves[static_cast<std::size_t>(b)].robot;
  });
  Code child;
  switch (rounds.compose(c, e, action, child)) {
    case Reject::none:
      break;
    case Reject::interference:
      return fail("two skills of the round interfere (same object, or one's target is moved)");
    case Reject::handover:
      return fail("a handover spot is not free when needed");
    case Reject::tie:
      return fail("two handover events coincide; their order is undefined");
    case Reject::collision:
      return fail("two arms come within the safety distance");
  }
  if (rounds.collides(e, action)) return fail("two arms come within the safety distance");
  return model.decode(child);
}

std::optional<int> min_steps_lower_bound(const Environment& env, const WorldState& state,
                                         const Goal& goal) {
  Model model(env);
  Heuristic h(model, goal);
  const int value = h(model.encode(state));
  if (value >= kInfinity) return std::nullopt;
  return value;
}

Result<MinStepsResult> compute_min_steps(const Environment& env, const WorldState& initial,
                                         const Goal& goal, const MinStepsOptions& options) {
  Search search(env, initial, goal, options);
  return search.run();
}

}  // namespace lipbench
