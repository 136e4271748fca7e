// Benchmarks of the allocator: every assignment solver on the same seeded weight matrices.
//
// Names are assign/<solver>/<kind>/<robots>x<skills>, for example assign/sap/uniform/1000x1000.
// Kinds: `uniform` (U[0, 1)), `ties` (integers 0..9: many tied optima), `forbidden50` (uniform,
// every other pair forbidden at random). The matrices come from SplitMix64 so that
// bench/compare_scipy.py can rebuild them bit for bit in NumPy; the counter `objective` lets it
// check that both sides solved the same problem. Each solver runs where it finishes in
// reasonable time (see kMaxCells).

#include <benchmark/benchmark.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "planners/allocation/baseline_solvers.h"
#include "planners/allocation/solvers.h"

namespace {

using lipbench::allocation::AssignmentProblem;
using lipbench::allocation::AssignmentSolver;
using lipbench::allocation::BruteForceSolver;

enum class Kind { uniform, ties, forbidden50 };

struct KindInfo {
  Kind kind;
  const char* name;
  std::uint64_t seed;
};

constexpr std::array<KindInfo, 3> kKinds = {{
    {Kind::uniform, "uniform", 0x5EED0001},
    {Kind::ties, "ties", 0x5EED0002},
    {Kind::forbidden50, "forbidden50", 0x5EED0003},
}};

// SplitMix64 of the counter i (1-based) from `seed`; compare_scipy.py computes the same.
std::uint64_t splitmix64(std::uint64_t seed, std::uint64_t i) {
  std::uint64_t z = seed + i * 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

AssignmentProblem make_problem(const KindInfo& kind, std::size_t robots, std::size_t skills) {
  std::vector<double> weights(robots * skills);
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const std::uint64_t z = splitmix64(kind.seed, i + 1);
    const double unit = static_cast<double>(z >> 11) * 0x1.0p-53;
    switch (kind.kind) {
      case Kind::uniform:
        weights[i] = unit;
        break;
      case Kind::ties:
        weights[i] = static_cast<double>((z >> 11) % 10);
        break;
      case Kind::forbidden50:
        weights[i] = (z & 1) ? 0.0 : unit;
        break;
    }
  }
  return AssignmentProblem(robots, skills, std::move(weights));
}

void run_solver(benchmark::State& state, const std::string& solver_name, const KindInfo& kind,
                std::size_t robots, std::size_t skills) {
  const AssignmentProblem problem = make_problem(kind, robots, skills);
  const std::unique_ptr<AssignmentSolver> solver = lipbench::allocation::make_solver(solver_name);
  double objective = 0.0;
  for (auto _ : state) {
    auto result = solver->solve(problem);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      break;
    }
    // Not DoNotOptimize(objective): with benchmark 1.7 and GCC 12 the reported objective came
    // back as garbage bits that way; the whole result goes through memory instead.
    benchmark::DoNotOptimize(result);
    objective = result->objective;
  }
  state.counters["objective"] = objective;
}

struct Shape {
  std::size_t robots;
  std::size_t skills;
};

constexpr std::array<Shape, 8> kShapes = {
    {{2, 4}, {5, 10}, {10, 10}, {100, 100}, {1000, 1000}, {5000, 5000}, {100, 1000}, {1000, 100}}};

// The largest robots * skills each solver is run at: beyond it, it takes minutes (the LP
// solvers: 1e6 variables) or cannot enumerate (brute).
double max_cells(std::string_view solver) {
  if (solver == "ipopt") return 1e4;
  if (solver == "simplex") return 1e5;
  return 1e300;
}

bool register_allocation_benchmarks() {
  for (const std::string_view solver : lipbench::allocation::solver_names()) {
    for (const KindInfo& kind : kKinds) {
      for (const Shape& shape : kShapes) {
        const double cells = double(shape.robots) * double(shape.skills);
        if (cells > max_cells(solver)) continue;
        if (solver == "brute" && BruteForceSolver::assignment_count(shape.robots, shape.skills) >
                                     BruteForceSolver::kMaxAssignments) {
          continue;
        }
        const std::string name = "assign/" + std::string(solver) + "/" + kind.name + "/" +
                                 std::to_string(shape.robots) + "x" + std::to_string(shape.skills);
        benchmark::RegisterBenchmark(name.c_str(), run_solver, std::string(solver), kind,
                                     shape.robots, shape.skills)
            ->Unit(cells >= 1e5 ? benchmark::kMillisecond : benchmark::kMicrosecond)
            ->UseRealTime();
      }
    }
  }
  return true;
}

// Registration runs before benchmark_main's main(), as with the BENCHMARK macro.
[[maybe_unused]] const bool registered = register_allocation_benchmarks();

}  // namespace
