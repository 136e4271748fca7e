#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "planners/allocation/lp_relaxation.h"
#include "planners/allocation/lp_solvers.h"

namespace lipbench::allocation {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// The relaxation as an Ipopt NLP: minimize -w.x subject to the robot and skill rows (g <= 1)
// and 0 <= x <= 1. Everything is linear: constant Jacobian, zero Hessian.
class AssignmentTnlp final : public Ipopt::TNLP {
 public:
  explicit AssignmentTnlp(const AssignmentLp& lp) : lp_(lp) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(lp_.variables.size());
    m = static_cast<Index>(lp_.robot_rows + lp_.skill_rows);
    nnz_jac_g = 2 * n;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    std::fill_n(x_l, n, 0.0);
    std::fill_n(x_u, n, 1.0);
    std::fill_n(g_l, m, -2e19);  // below Ipopt's nlp_lower_bound_inf: no lower bound
    std::fill_n(g_u, m, 1.0);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda) return false;
    if (init_x) {
      // Strictly inside the polytope: every row sum is at most a half.
      std::vector<std::size_t> row_degree(lp_.robot_rows + lp_.skill_rows, 0);
      for (std::size_t v = 0; v < lp_.variables.size(); ++v) {
        ++row_degree[lp_.robot_row[v]];
        ++row_degree[lp_.skill_row[v]];
      }
      const std::size_t max_degree = *std::max_element(row_degree.begin(), row_degree.end());
      std::fill_n(x, n, 0.5 / static_cast<double>(max_degree));
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& objective) override {
    objective = 0.0;
    for (Index v = 0; v < n; ++v) objective -= lp_.objective[std::size_t(v)] * x[v];
    return true;
  }

  bool eval_grad_f(Index n, const Number*, bool, Number* gradient) override {
    for (Index v = 0; v < n; ++v) gradient[v] = -lp_.objective[std::size_t(v)];
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    std::fill_n(g, m, 0.0);
    for (Index v = 0; v < n; ++v) {
      g[lp_.robot_row[std::size_t(v)]] += x[v];
      g[lp_.skill_row[std::size_t(v)]] += x[v];
    }
    return true;
  }

  bool eval_jac_g(Index n, const Number*, bool, Index, Index, Index* rows, Index* columns,
                  Number* values) override {
    if (values == nullptr) {
      for (Index v = 0; v < n; ++v) {
        rows[2 * v] = static_cast<Index>(lp_.robot_row[std::size_t(v)]);
        columns[2 * v] = v;
        rows[2 * v + 1] = static_cast<Index>(lp_.skill_row[std::size_t(v)]);
        columns[2 * v + 1] = v;
      }
    } else {
      std::fill_n(values, 2 * n, 1.0);
    }
    return true;
  }

  bool eval_h(Index, const Number*, bool, Number, Index, const Number*, bool, Index, Index*, Index*,
              Number*) override {
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index m, const Number*, const Number* lambda, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    solution_.assign(x, x + n);
    multipliers_.assign(lambda, lambda + m);
  }

  const std::vector<double>& solution() const { return solution_; }

  // A certified upper bound on the LP optimum from Ipopt's constraint multipliers: the
  // multipliers, clipped at 0, are the row prices y of the dual LP (min sum y + sum z subject to
  // y_robot + y_skill + z >= w, y, z >= 0), and z is the least that makes them feasible. By
  // weak duality any feasible dual point bounds the primal optimum from above.
  double dual_bound() const {
    std::vector<double> prices(multipliers_.size());
    double bound = 0.0;
    for (std::size_t row = 0; row < prices.size(); ++row) {
      prices[row] = std::max(0.0, multipliers_[row]);
      bound += prices[row];
    }
    for (std::size_t v = 0; v < lp_.variables.size(); ++v) {
      bound +=
          std::max(0.0, lp_.objective[v] - prices[lp_.robot_row[v]] - prices[lp_.skill_row[v]]);
    }
    return bound;
  }

 private:
  const AssignmentLp& lp_;
  std::vector<double> solution_;
  std::vector<double> multipliers_;
};

}  // namespace

std::string describe_ipopt_status(int status) {
  using S = Ipopt::ApplicationReturnStatus;
  const char* words = "an unknown status";
  switch (static_cast<S>(status)) {
    case S::Solve_Succeeded:
      words = "solved";
      break;
    case S::Solved_To_Acceptable_Level:
      words = "solved to an acceptable level";
      break;
    case S::Infeasible_Problem_Detected:
      words = "the problem looked infeasible";
      break;
    case S::Search_Direction_Becomes_Too_Small:
      words = "the search direction became too small to make progress";
      break;
    case S::Diverging_Iterates:
      words = "the iterates diverged";
      break;
    case S::User_Requested_Stop:
      words = "stopped on request";
      break;
    case S::Feasible_Point_Found:
      words = "a feasible point was found";
      break;
    case S::Maximum_Iterations_Exceeded:
      words = "the iteration limit was reached";
      break;
    case S::Restoration_Failed:
      words = "the feasibility restoration phase failed";
      break;
    case S::Error_In_Step_Computation:
      words = "a step could not be computed";
      break;
    case S::Maximum_CpuTime_Exceeded:
      words = "the CPU time limit was reached";
      break;
    case S::Not_Enough_Degrees_Of_Freedom:
      words = "there are too few degrees of freedom";
      break;
    case S::Invalid_Problem_Definition:
      words = "the problem definition is invalid";
      break;
    case S::Invalid_Option:
      words = "an option is invalid";
      break;
    case S::Invalid_Number_Detected:
      words = "a NaN or infinite number appeared in the objective or constraints";
      break;
    case S::Unrecoverable_Exception:
      words = "an unrecoverable exception occurred";
      break;
    case S::NonIpopt_Exception_Thrown:
      words = "a non-Ipopt exception was thrown";
      break;
    case S::Insufficient_Memory:
      words = "there was not enough memory";
      break;
    case S::Internal_Error:
      words = "an internal error occurred";
      break;
  }
  return fmt::format("{} (Ipopt status {})", words, status);
}

struct IpoptSolver::Application {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> ipopt;
};

IpoptSolver::IpoptSolver(IpoptSettings settings)
    : settings_(settings), application_(std::make_unique<Application>()) {
  application_->ipopt = IpoptApplicationFactory();
  Ipopt::SmartPtr<Ipopt::OptionsList> options = application_->ipopt->Options();
  options->SetIntegerValue("print_level", 0);
  options->SetStringValue("sb", "yes");
  options->SetNumericValue("tol", settings_.tolerance);
  options->SetIntegerValue("max_iter", settings_.max_iterations);
  options->SetStringValue("jac_c_constant", "yes");
  options->SetStringValue("jac_d_constant", "yes");
  options->SetStringValue("hessian_constant", "yes");
  // MUMPS's automatic ordering picks METIS, about 4x slower than AMD on these KKT systems.
  options->SetIntegerValue("mumps_pivot_order", 0);
  std::istringstream no_option_file;
  if (application_->ipopt->Initialize(no_option_file) != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("ipopt: initialisation failed");
  }
}

IpoptSolver::~IpoptSolver() = default;

Result<Assignment> IpoptSolver::solve(const AssignmentProblem& problem) {
  const AssignmentLp lp = build_assignment_lp(problem);
  if (lp.variables.empty()) return Assignment{};
  if (lp.variables.size() > kMaxVariables) {
    return fail(fmt::format(
        "ipopt: the problem has {} executable pairs, more than the {} this solver accepts (its "
        "sparse factorisation needs too much memory and time beyond); use --solver sap",
        lp.variables.size(), kMaxVariables));
  }
  Ipopt::SmartPtr<AssignmentTnlp> tnlp = new AssignmentTnlp(lp);
  const Ipopt::ApplicationReturnStatus status = application_->ipopt->OptimizeTNLP(tnlp);
  if (status != Ipopt::Solve_Succeeded && status != Ipopt::Solved_To_Acceptable_Level) {
    return fail(fmt::format("ipopt: the LP solve did not converge: {}",
                            describe_ipopt_status(static_cast<int>(status))));
  }
  // Ipopt's own objective is not used: its x may violate the rows by up to about 1e-6 each
  // (relaxed bounds), so its objective can exceed the optimum; the dual bound cannot.
  return round_lp_solution(
      problem, lp, tnlp->solution(), std::ldexp(tnlp->dual_bound(), -lp.scale_exponent),
      settings_.support_threshold, settings_.check_tolerance, name(), rounding_);
}

}  // namespace lipbench::allocation
