// COBYLA refinement of the best grid point (see refine.hpp).
#include "cablelash/eval/refine.hpp"

#include <cmath>
#include <limits>

#include <nlopt.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

namespace {

struct RefineProblem {
  const SweepSettings* settings = nullptr;
  const SweepObjective* objective = nullptr;
  int evaluations = 0;
  bool have_best = false;
  SweepRow best;
  // The last evaluated point and its row: COBYLA asks for the objective and then for each
  // constraint at the same x, one closed-loop run serves them all.
  std::vector<double> last_x;
  SweepRow last;

  const SweepRow& at(const std::vector<double>& x) {
    if (x == last_x) return last;
    SweepPoint p;
    p.kind = InverseKind::smooth;
    p.zeta = x[0];
    p.omega = std::exp(x[1]);
    last = run_point(*settings, p);
    last_x = x;
    ++evaluations;
    if (last.ok() && objective->feasible(last.metrics) &&
        (!have_best || objective->value(last.metrics) < objective->value(best.metrics))) {
      best = last;
      have_best = true;
    }
    return last;
  }
};

constexpr double kFailed = 1e6;  // [deg] objective of a failed run: worse than any error

double objective_fn(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto& p = *static_cast<RefineProblem*>(data);
  const SweepRow& r = p.at(x);
  return r.ok() ? p.objective->value(r.metrics) : kFailed;
}

struct Constraint {
  RefineProblem* problem;
  int which;  // 0 saturation, 1 rate, 2 torque
};

double constraint_fn(const std::vector<double>& x, std::vector<double>&, void* data) {
  auto& c = *static_cast<Constraint*>(data);
  const SweepRow& r = c.problem->at(x);
  if (!r.ok()) return 1.0;  // infeasible
  const SweepObjective& o = *c.problem->objective;
  switch (c.which) {
    case 0: return r.metrics.saturation_fraction - *o.max_saturation_fraction;
    case 1: return (r.metrics.peak_rate_deg_s - *o.max_rate_deg_s) / std::max(*o.max_rate_deg_s, 1e-9);
    default: return (r.metrics.peak_torque_Nm - *o.max_torque_Nm) / std::max(*o.max_torque_Nm, 1e-9);
  }
}

std::string result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "SUCCESS";
    case nlopt::STOPVAL_REACHED: return "STOPVAL_REACHED";
    case nlopt::FTOL_REACHED: return "FTOL_REACHED";
    case nlopt::XTOL_REACHED: return "XTOL_REACHED";
    case nlopt::MAXEVAL_REACHED: return "MAXEVAL_REACHED";
    case nlopt::MAXTIME_REACHED: return "MAXTIME_REACHED";
    default: return "FAILURE(" + std::to_string(static_cast<int>(r)) + ")";
  }
}

}  // namespace

RefineReport refine_smooth(const SweepSettings& settings, const SweepObjective& objective,
                           const RefineRequest& request) {
  settings.validate();
  objective.validate();
  if (settings.adaptive)
    throw UsageError("refine: refines the fixed inverse's (zeta, omega); an adaptive sweep has lambda as well");
  if (request.max_evaluations < 1)
    throw FieldError(Problem{"max_evaluations", std::to_string(request.max_evaluations), "must be >= 1"});
  RefineProblem problem;
  problem.settings = &settings;
  problem.objective = &objective;
  nlopt::opt opt(nlopt::LN_COBYLA, 2);
  const std::vector<double> lower = {settings.zeta.lo, std::log(settings.omega.lo)};
  const std::vector<double> upper = {settings.zeta.hi, std::log(settings.omega.hi)};
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_min_objective(objective_fn, &problem);
  Constraint constraints[3] = {{&problem, 0}, {&problem, 1}, {&problem, 2}};
  if (objective.max_saturation_fraction) opt.add_inequality_constraint(constraint_fn, &constraints[0], 1e-9);
  if (objective.max_rate_deg_s) opt.add_inequality_constraint(constraint_fn, &constraints[1], 1e-9);
  if (objective.max_torque_Nm) opt.add_inequality_constraint(constraint_fn, &constraints[2], 1e-9);
  opt.set_maxeval(request.max_evaluations);
  opt.set_xtol_rel(request.xtol_rel);
  // First steps of about a grid cell (a tenth of the box when the axis has one value).
  auto cell = [](double lo, double hi, std::size_t n) { return n > 1 ? (hi - lo) / static_cast<double>(n - 1) : 0.1 * (hi - lo); };
  std::vector<double> step = {cell(lower[0], upper[0], settings.zeta.n), cell(lower[1], upper[1], settings.omega.n)};
  for (double& s : step) s = s > 0.0 ? s : 0.05;
  opt.set_initial_step(step);

  std::vector<double> x = {std::clamp(request.zeta, lower[0], upper[0]),
                           std::log(std::clamp(request.omega, settings.omega.lo, settings.omega.hi))};
  const SweepRow start = problem.at(x);
  RefineReport report;
  report.start_value = start.ok() ? objective.value(start.metrics) : kFailed;
  double value = 0.0;
  nlopt::result result = nlopt::FAILURE;
  try {
    result = opt.optimize(x, value);
    report.result = result_name(result);
  } catch (const nlopt::roundoff_limited&) {
    report.result = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    report.result = "FORCED_STOP";
  } catch (const std::exception& e) {
    report.result = std::string("FAILURE: ") + e.what();
  }
  report.evaluations = problem.evaluations;
  if (problem.have_best) {
    report.row = problem.best;
    report.zeta = problem.best.point.zeta;
    report.omega = problem.best.point.omega;
    report.improved = objective.value(problem.best.metrics) < report.start_value;
  } else {
    report.row = start;
    report.zeta = request.zeta;
    report.omega = request.omega;
  }
  return report;
}

nlohmann::json to_json(const RefineReport& r) {
  nlohmann::json j = {{"method", "NLopt COBYLA over (zeta, ln omega) in the grid's box"},
                      {"zeta", r.zeta},
                      {"omega_rad_s", r.omega},
                      {"status", r.row.status},
                      {"start_objective_deg", r.start_value},
                      {"evaluations", r.evaluations},
                      {"nlopt_result", r.result},
                      {"improved", r.improved}};
  if (r.row.ok()) j["metrics"] = to_json(r.row.metrics);
  return j;
}

}  // namespace cablelash
