#include "scenarios/min_steps_heuristic.h"

#include <algorithm>
#include <array>
#include <bitset>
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

namespace lipbench::min_steps_detail {

Heuristic::Heuristic(const Model& model, const Goal& goal) : m_(model) {
  const int n = m_.objects();
  domains_.resize(static_cast<std::size_t>(n));
  all_areas_ = m_.areas() >= 32 ? 0xffffffffu : ((1u << m_.areas()) - 1u);
  for (const auto& a : goal.atoms) compile_atom(a);
  for (int i = 0; i < n; ++i) {
    Domain& d = dom(i);
    d.final_areas = all_areas_;
  }
  // Final areas, following supports (acyclic in a consistent goal; bounded by n anyway).
  for (int pass = 0; pass <= n; ++pass) {
    for (int i = 0; i < n; ++i) {
      Domain& d = dom(i);
      std::uint32_t areas = all_areas_;
      if (d.has_direct) {
        areas = 0;
        for (int code = 0; code < m_.spot_count(); ++code) {
          if (d.direct[static_cast<std::size_t>(code)]) areas |= 1u << m_.spot(code).area;
        }
        for (int p = 0; p < n; ++p) {
          if (d.direct[static_cast<std::size_t>(kOnObject + p)]) areas |= dom(p).final_areas;
        }
      }
      if (d.has_room) areas &= d.room_areas;
      d.final_areas = areas;
    }
  }
  for (int i = 0; i < n; ++i) compute_distances(i);
  area_arms_.assign(static_cast<std::size_t>(m_.areas()), 0);
  for (int r = 0; r < m_.arms(); ++r)
    area_arms_[static_cast<std::size_t>(m_.arm_area(r))] |= 1ull << r;
  if (m_.areas() > 8) {
    throw std::invalid_argument("the minimal-step search handles at most 8 areas");
  }
  // Which arms may grasp each object, per area.
  grasp_.assign(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < m_.arms(); ++r) {
      const auto& allowed = m_.arm(r).allowed_colours;
      if (std::find(allowed.begin(), allowed.end(), m_.spec(i).colour) != allowed.end()) {
        grasp_[static_cast<std::size_t>(i)] |= 1ull << r;
      }
    }
  }
}

bool Heuristic::satisfied(const Code& c) const {
  for (const auto& a : atoms_) {
    switch (a.kind) {
      case GoalKind::on_spot:
      case GoalKind::clockwise:
      case GoalKind::counterclockwise:
        for (std::size_t i = 0; i < a.objects.size(); ++i) {
          if (c[static_cast<std::size_t>(a.objects[i])] != a.spots[i]) return false;
        }
        break;
      case GoalKind::on_object:
      case GoalKind::in_bowl:
        if (c[static_cast<std::size_t>(a.objects[0])] != kOnObject + a.support) return false;
        break;
      case GoalKind::stack: {
        const int bottom = c[static_cast<std::size_t>(a.objects[0])];
        if (!a.spots.empty() ? bottom != a.spots[0] : !is_spot(bottom)) return false;
        for (std::size_t i = 1; i < a.objects.size(); ++i) {
          if (c[static_cast<std::size_t>(a.objects[i])] != kOnObject + a.objects[i - 1]) {
            return false;
          }
        }
        const int top = kOnObject + a.objects.back();
        for (int i = 0; i < m_.objects(); ++i) {
          if (c[static_cast<std::size_t>(i)] == top) return false;
        }
        break;
      }
      case GoalKind::distinct_spots: {
        std::uint64_t used = 0;
        for (int o : a.objects) {
          const int code = c[static_cast<std::size_t>(o)];
          if (!is_spot(code) || std::find(a.spots.begin(), a.spots.end(), code) == a.spots.end()) {
            return false;
          }
          if (used & (1ull << code)) return false;
          used |= 1ull << code;
        }
        break;
      }
      case GoalKind::in_room: {
        const int base = m_.base_spot(c, a.objects[0]);
        if (base < 0 || !(a.room_areas & (1u << m_.spot(base).area))) return false;
        break;
      }
    }
  }
  return true;
}

int Heuristic::placement_bound(int i, int code) const {
  const Domain& d = dom(i);
  if (!d.constrained) return 0;
  bool ok = d.allows_direct(code);
  if (ok && d.has_room) {
    ok = is_spot(code) && (d.room_areas & (1u << m_.spot(code).area));
  }
  if (ok) return 0;
  const int pos =
      is_robot(code) ? 2 * m_.areas() : 2 * m_.spot(code).area + (m_.spot(code).handover ? 1 : 0);
  return d.dist[static_cast<std::size_t>(pos)];
}

int Heuristic::evaluate(const Code& c, int* work) const {
  const int n = m_.objects();
  std::array<int, kSlots> above{};
  std::array<int, kSlots> on_top{};  // a block's single occupant, or -1
  std::array<int, kMaxSpots> at_spot{};
  on_top.fill(-1);
  at_spot.fill(-1);
  for (int i = 0; i < n; ++i) {
    const int code = c[static_cast<std::size_t>(i)];
    if (is_spot(code)) at_spot[static_cast<std::size_t>(code)] = i;
    if (is_object(code)) on_top[static_cast<std::size_t>(code - kOnObject)] = i;
    int cur = code;
    for (int guard = 0; guard < n && is_object(cur); ++guard) {
      ++above[static_cast<std::size_t>(cur - kOnObject)];
      cur = c[static_cast<std::size_t>(cur - kOnObject)];
    }
  }
  std::array<bool, kSlots> need{};
  std::array<int, kSlots> earliest{};  // extra lower bounds on the final placement round
  for (int i = 0; i < n; ++i) need[static_cast<std::size_t>(i)] = !sat(c, i);
  for (int i = 0; i < n; ++i) {
    const Domain& d = dom(i);
    const int code = c[static_cast<std::size_t>(i)];
    if (d.fixed_spot >= 0 && code != d.fixed_spot) {
      const int w = at_spot[static_cast<std::size_t>(d.fixed_spot)];
      if (w >= 0 && w != i) {
        need[static_cast<std::size_t>(w)] = true;
        earliest[static_cast<std::size_t>(i)] =
            std::max(earliest[static_cast<std::size_t>(i)],
                     occupied_spot_round(c, i, d.fixed_spot, above[static_cast<std::size_t>(w)],
                                         above[static_cast<std::size_t>(i)]));
      }
    }
    if (d.fixed_support >= 0 && code != kOnObject + d.fixed_support &&
        m_.spec(d.fixed_support).kind == ObjectKind::block) {
      const int w = on_top[static_cast<std::size_t>(d.fixed_support)];
      if (w >= 0 && w != i) {
        need[static_cast<std::size_t>(w)] = true;
        earliest[static_cast<std::size_t>(i)] =
            std::max(earliest[static_cast<std::size_t>(i)], above[static_cast<std::size_t>(w)] + 2);
      }
    }
  }
  for (int top : clear_tops_) {
    const int w = on_top[static_cast<std::size_t>(top)];
    if (w >= 0) need[static_cast<std::size_t>(w)] = true;
  }
  // Everything above an object that must move must move too.
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 0; i < n; ++i) {
      const int code = c[static_cast<std::size_t>(i)];
      if (!need[static_cast<std::size_t>(i)] && is_object(code) &&
          need[static_cast<std::size_t>(code - kOnObject)]) {
        need[static_cast<std::size_t>(i)] = true;
        changed = true;
      }
    }
  }

  // Critical path over per-object chains and support dependencies (supports are acyclic in a
  // consistent goal; n passes settle every chain).
  std::array<int, kSlots> final_round{};
  for (int i = 0; i < n; ++i) {
    if (!need[static_cast<std::size_t>(i)]) continue;
    int chain = 1;
    if (!sat(c, i)) {
      chain = dom(i).dist[static_cast<std::size_t>(abstract_position(c, i))];
      if (chain >= kInfinity) return kInfinity;
    }
    final_round[static_cast<std::size_t>(i)] =
        std::max(above[static_cast<std::size_t>(i)] + chain, earliest[static_cast<std::size_t>(i)]);
  }
  for (int pass = 0; pass < n; ++pass) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const int support = dom(i).fixed_support;
      if (!need[static_cast<std::size_t>(i)] || support < 0 ||
          !need[static_cast<std::size_t>(support)]) {
        continue;
      }
      const int value = final_round[static_cast<std::size_t>(support)] + 1;
      if (value > final_round[static_cast<std::size_t>(i)]) {
        final_round[static_cast<std::size_t>(i)] = value;
        changed = true;
      }
    }
    if (!changed) break;
  }
  int bound = 0;
  int total = 0;
  for (int i = 0; i < n; ++i) {
    bound = std::max(bound, final_round[static_cast<std::size_t>(i)]);
    total += final_round[static_cast<std::size_t>(i)];
  }
  if (work) *work = total;

  // Arm work per area and transports.
  constexpr int kMaxAreas = 8;
  std::array<std::array<std::uint64_t, kSlots * 2>, kMaxAreas> arm_jobs;
  std::array<int, kMaxAreas> job_count{};
  auto add_job = [&](int area, std::uint64_t allowed) {
    arm_jobs[static_cast<std::size_t>(area)]
            [static_cast<std::size_t>(job_count[static_cast<std::size_t>(area)]++)] = allowed;
  };
  int transports = 0, min_pre = kInfinity, min_post = kInfinity;
  for (int i = 0; i < n; ++i) {
    if (!need[static_cast<std::size_t>(i)]) continue;
    const Domain& d = dom(i);
    const int code = c[static_cast<std::size_t>(i)];
    const bool tray = is_robot(code);
    const bool on_handover = is_spot(code) && m_.spot(code).handover;
    const int cur = m_.area_of(c, i);
    const bool stays = !tray && (d.final_areas & (1u << cur));
    const bool only_here = stays && d.final_areas == (1u << cur);
    if (!tray && (!on_handover || only_here)) {
      add_job(cur, grasp_[static_cast<std::size_t>(i)]);
    }
    if (!stays && d.constrained) {
      ++transports;
      min_pre = std::min(min_pre, (tray || on_handover) ? 0 : 1);
      int post = 0;
      if (__builtin_popcount(d.final_areas) == 1) {
        const int dest = __builtin_ctz(d.final_areas);
        if (!d.handover_final_in[dest]) {
          post = 1;
          add_job(dest, grasp_[static_cast<std::size_t>(i)]);
        }
      }
      min_post = std::min(min_post, post);
    }
  }
  if (transports > 0) {
    if (m_.mobiles() == 0) return kInfinity;
    bound = std::max(bound, min_pre + (transports + m_.mobiles() - 1) / m_.mobiles() + min_post);
  }
  bound = std::max(bound, handover_bound(c, need, above));
  for (int a = 0; a < m_.areas(); ++a) {
    const int jobs = job_count[static_cast<std::size_t>(a)];
    if (jobs == 0) continue;
    const std::uint64_t arms = area_arms_[static_cast<std::size_t>(a)];
    const int k = __builtin_popcountll(arms);
    if (k == 0) return kInfinity;
    std::array<int, 64> exclusive{};
    for (int j = 0; j < jobs; ++j) {
      const std::uint64_t here =
          arm_jobs[static_cast<std::size_t>(a)][static_cast<std::size_t>(j)] & arms;
      if (here == 0) return kInfinity;
      if (__builtin_popcountll(here) == 1) {
        bound = std::max(bound, ++exclusive[static_cast<std::size_t>(__builtin_ctzll(here))]);
      }
    }
    bound = std::max(bound, (jobs + k - 1) / k);
  }
  return bound;
}

int Heuristic::occupied_spot_round(const Code& c, int i, int spot, int occupant_above,
                                   int object_above) const {
  // An arm places only onto a spot free at the round's start: the occupant left in an earlier
  // round, at the earliest in round occupant_above + 1.
  const int by_arm = occupant_above + 2;
  if (!m_.spot(spot).handover || m_.mobiles() == 0) return by_arm;
  // A transport's unload takes a handover spot free at its time: the occupant may leave in the
  // same round. The object must stand on a tray, or on a handover spot of another area, when that
  // round starts (one round for an arm to put it there at the earliest otherwise).
  const int code = c[static_cast<std::size_t>(i)];
  const bool ready = is_robot(code) || (is_spot(code) && m_.spot(code).handover &&
                                        m_.spot(code).area != m_.spot(spot).area);
  const int by_transport = std::max(occupant_above + 1, object_above + (ready ? 1 : 2));
  return std::min(by_arm, by_transport);
}

int Heuristic::handover_bound(const Code& c, const std::array<bool, kSlots>& need,
                              const std::array<int, kSlots>& above) const {
  struct Use {
    int release;  ///< earliest round start with the object on the spot
    bool free_first;
    int tail;
  };
  int bound = 0;
  for (int x = 0; x < m_.areas() && x < 32; ++x) {
    const int spots = static_cast<int>(m_.handovers(x).size());
    if (spots == 0) continue;
    std::array<Use, kSlots> uses_storage;
    int used = 0;
    for (int i = 0; i < m_.objects(); ++i) {
      if (!need[static_cast<std::size_t>(i)]) continue;
      const Domain& d = dom(i);
      if (!d.constrained) continue;
      const int code = c[static_cast<std::size_t>(i)];
      const bool tray = is_robot(code);
      const bool on_handover = is_spot(code) && m_.spot(code).handover;
      const int cur = m_.area_of(c, i);
      const std::uint32_t bit = 1u << x;
      if (!tray && cur == x && !(d.final_areas & bit)) {
        int tail = 0;
        if (__builtin_popcount(d.final_areas) == 1) {
          const int dest = __builtin_ctz(d.final_areas);
          if (dest < 32 && !d.handover_final_in[dest]) tail = 1;
        }
        if (on_handover) {
          uses_storage[static_cast<std::size_t>(used++)] = {1, false, tail};
        } else {
          uses_storage[static_cast<std::size_t>(used++)] = {above[static_cast<std::size_t>(i)] + 2,
                                                            true, tail};
        }
      } else if (d.final_areas == bit && (tray || cur != x) && !d.handover_final_in[x]) {
        const int release = (tray || on_handover) ? 2 : above[static_cast<std::size_t>(i)] + 3;
        uses_storage[static_cast<std::size_t>(used++)] = {release, false, 0};
      }
    }
    if (used == 0) continue;
    const auto uses = std::span<Use>(uses_storage.data(), static_cast<std::size_t>(used));
    std::sort(uses.begin(), uses.end(),
              [](const Use& a, const Use& b) { return a.release < b.release; });
    // Every subset of uses gives a bound; take those released at or after each round start,
    // once over all uses and once over the uses that must be followed by more work.
    for (int only_tails = 0; only_tails < 2; ++only_tails) {
      int tail = kInfinity, count = 0;
      bool free_first = false;
      for (std::size_t k = uses.size(); k-- > 0;) {
        if (only_tails && uses[k].tail == 0) continue;
        tail = std::min(tail, uses[k].tail);
        count += uses[k].free_first ? 2 : 1;
        free_first = free_first || uses[k].free_first;
        const int start = uses[k].release - (free_first ? 1 : 0);
        bound = std::max(bound, start - 1 + (count + spots - 1) / spots + tail);
      }
    }
  }
  return bound;
}

void Heuristic::restrict_direct(int object, const std::bitset<kOnRobot>& allowed) {
  Domain& d = dom(object);
  d.constrained = true;
  d.direct = d.has_direct ? (d.direct & allowed) : allowed;
  d.has_direct = true;
}

std::bitset<kOnRobot> Heuristic::one(int code) const {
  std::bitset<kOnRobot> b;
  b.set(static_cast<std::size_t>(code));
  return b;
}

void Heuristic::compile_atom(const GoalAtom& a) {
  CompiledAtom c;
  c.kind = a.kind;
  for (const auto& o : a.objects) c.objects.push_back(m_.object_index(o));
  for (const auto& s : a.spots) c.spots.push_back(m_.spot_code(a.area, s));
  if (!a.support.empty()) c.support = m_.object_index(a.support);
  if (!a.room.empty()) {
    for (int i = 0; i < m_.areas(); ++i) {
      if (m_.env().areas[static_cast<std::size_t>(i)].room == a.room) c.room_areas |= 1u << i;
    }
  }
  switch (a.kind) {
    case GoalKind::on_spot:
    case GoalKind::clockwise:
    case GoalKind::counterclockwise:
      for (std::size_t i = 0; i < c.objects.size(); ++i) {
        restrict_direct(c.objects[i], one(c.spots[i]));
        dom(c.objects[i]).fixed_spot = c.spots[i];
      }
      break;
    case GoalKind::on_object:
    case GoalKind::in_bowl:
      restrict_direct(c.objects[0], one(kOnObject + c.support));
      dom(c.objects[0]).fixed_support = c.support;
      break;
    case GoalKind::stack: {
      if (!c.spots.empty()) {
        restrict_direct(c.objects[0], one(c.spots[0]));
        dom(c.objects[0]).fixed_spot = c.spots[0];
      } else {
        std::bitset<kOnRobot> spots;
        for (int s = 0; s < m_.spot_count(); ++s) spots.set(static_cast<std::size_t>(s));
        restrict_direct(c.objects[0], spots);
      }
      for (std::size_t i = 1; i < c.objects.size(); ++i) {
        restrict_direct(c.objects[i], one(kOnObject + c.objects[i - 1]));
        dom(c.objects[i]).fixed_support = c.objects[i - 1];
      }
      clear_tops_.push_back(c.objects.back());
      break;
    }
    case GoalKind::distinct_spots: {
      std::bitset<kOnRobot> spots;
      for (int s : c.spots) spots.set(static_cast<std::size_t>(s));
      for (int o : c.objects) restrict_direct(o, spots);
      break;
    }
    case GoalKind::in_room: {
      Domain& d = dom(c.objects[0]);
      d.constrained = true;
      d.room_areas = d.has_room ? (d.room_areas & c.room_areas) : c.room_areas;
      d.has_room = true;
      break;
    }
  }
  atoms_.push_back(std::move(c));
}

bool Heuristic::sat(const Code& c, int i) const {
  const Domain& d = dom(i);
  if (!d.constrained) return true;
  const int code = c[static_cast<std::size_t>(i)];
  if (!d.allows_direct(code)) return false;
  if (d.has_room) {
    const int base = m_.base_spot(c, i);
    if (base < 0 || !(d.room_areas & (1u << m_.spot(base).area))) return false;
  }
  return true;
}

int Heuristic::abstract_position(const Code& c, int i) const {
  const int code = c[static_cast<std::size_t>(i)];
  if (is_robot(code)) return 2 * m_.areas();
  const int area = m_.area_of(c, i);
  const bool handover = is_spot(code) && m_.spot(code).handover;
  return 2 * area + (handover ? 1 : 0);
}

void Heuristic::compute_distances(int i) {
  Domain& d = dom(i);
  const int areas = m_.areas();
  const int nodes = 2 * areas + 1;
  std::vector<bool> arm_can(static_cast<std::size_t>(areas), false);
  for (int r = 0; r < m_.arms(); ++r) {
    const auto& allowed = m_.arm(r).allowed_colours;
    if (std::find(allowed.begin(), allowed.end(), m_.spec(i).colour) != allowed.end()) {
      arm_can[static_cast<std::size_t>(m_.arm_area(r))] = true;
    }
  }
  // Arriving on area a's handover spot by transport satisfies the object.
  for (int a = 0; a < areas && a < 32; ++a) {
    bool ok = false;
    if (d.has_direct) {
      for (int h : m_.handovers(a)) ok = ok || d.direct[static_cast<std::size_t>(h)];
    } else {
      ok = !m_.handovers(a).empty();
    }
    if (d.has_room && !(d.room_areas & (1u << a))) ok = false;
    if (!d.constrained) ok = !m_.handovers(a).empty();
    d.handover_final_in[a] = ok;
  }
  std::vector<int> dist(static_cast<std::size_t>(nodes), kInfinity);
  bool transports = m_.mobiles() > 0;
  for (int iter = 0; iter <= nodes + 1; ++iter) {
    for (int node = 0; node < nodes; ++node) {
      int best = dist[static_cast<std::size_t>(node)];
      const bool tray = node == 2 * areas;
      const int a = node / 2;
      const bool handover = !tray && (node % 2 == 1);
      if (!tray && arm_can[static_cast<std::size_t>(a)]) {
        if (d.final_areas & (1u << a)) best = std::min(best, 1);
        best = std::min(best, 1 + dist[static_cast<std::size_t>(2 * a)]);
        if (!m_.handovers(a).empty()) {
          best = std::min(best, 1 + dist[static_cast<std::size_t>(2 * a + 1)]);
        }
      }
      if (transports && (tray || handover)) {
        for (int b = 0; b < areas; ++b) {
          if (!tray && b == a) continue;
          if (m_.handovers(b).empty()) continue;
          if (!tray && !m_.env().travel_distance(m_.area_name(a), m_.area_name(b))) continue;
          if (b < 32 && d.handover_final_in[b]) best = std::min(best, 1);
          best = std::min(best, 1 + dist[static_cast<std::size_t>(2 * b + 1)]);
        }
      }
      dist[static_cast<std::size_t>(node)] = best;
    }
  }
  d.dist = dist;
}

}  // namespace lipbench::min_steps_detail
