// Solver-setting experiments on the laprotek plant, all variants in one process run so the
// ratios survive a noisy, shared machine. Not a benchmark of record (bench_plant is).
//   plant_tune N DURATION [variant...]   variants: see the table below
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"

using namespace cablelash;

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20;
  const double duration = argc > 2 ? std::atof(argv[2]) : 10.0;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 1;
  struct Variant {
    std::string name;
    std::function<void(Scenario&)> apply;
  };
  std::vector<Variant> variants = {
      {"default", [](Scenario&) {}},
      {"tight", [](Scenario& s) { s.solver.rtol = 1e-9; s.solver.atol = 1e-10; }},
      {"lsetup5", [](Scenario& s) { s.solver.lsetup_frequency = 5; }},
      {"lsetup50", [](Scenario& s) { s.solver.lsetup_frequency = 50; }},
      {"jac200", [](Scenario& s) { s.solver.jac_eval_frequency = 200; }},
      {"jac10", [](Scenario& s) { s.solver.jac_eval_frequency = 10; }},
      {"conv0.3", [](Scenario& s) { s.solver.nonlin_conv_coef = 0.3; }},
      {"conv0.03", [](Scenario& s) { s.solver.nonlin_conv_coef = 0.03; }},
      {"conv0.01", [](Scenario& s) { s.solver.nonlin_conv_coef = 0.01; }},
      {"conv0.03+jac10", [](Scenario& s) { s.solver.nonlin_conv_coef = 0.03; s.solver.jac_eval_frequency = 10; }},
      {"conv0.03+ls50", [](Scenario& s) { s.solver.nonlin_conv_coef = 0.03; s.solver.lsetup_frequency = 50; }},
      {"zeta0.6", [](Scenario& s) { s.plant.zeta_c = 0.6; }},
      {"conv0.003", [](Scenario& s) { s.solver.nonlin_conv_coef = 0.003; }},
      {"conv0.01+jac10", [](Scenario& s) { s.solver.nonlin_conv_coef = 0.01; s.solver.jac_eval_frequency = 10; }},
      {"conv0.01+it5", [](Scenario& s) { s.solver.nonlin_conv_coef = 0.01; s.solver.max_nonlin_iters = 5; }},
      {"iters5", [](Scenario& s) { s.solver.max_nonlin_iters = 5; }},
      {"rate1000", [](Scenario&) {}},
      {"rate1", [](Scenario&) {}},
      {"order1", [](Scenario& s) { s.solver.max_order = 1; }},
  };
  std::vector<std::string> only(argv + (argc > 4 ? 4 : argc), argv + argc);
  std::vector<double> ref;
  for (int rep = 0; rep < repeats; ++rep) {
    for (const Variant& v : variants) {
      if (!only.empty() && v.name != "default" && v.name != "tight" &&
          std::find(only.begin(), only.end(), v.name) == only.end()) continue;
      Scenario s = load_scenario("laprotek", {"plant.N=" + std::to_string(n)});
      v.apply(s);
      const MotorCommand c = MotorCommand::from_trajectory(parse_trajectory(s.command));
      const double rate = v.name == "rate1000" ? 1000.0 : v.name == "rate1" ? 1.0 : 100.0;
      const SimulationLog log = simulate(s, c, {duration, rate, true});
      double dev = 0.0;
      if (v.name == "tight") ref = log.output_true;
      if (!ref.empty() && rate == 100.0) {
        for (std::size_t k = 0; k < ref.size(); ++k) dev = std::max(dev, std::abs(log.output_true[k] - ref[k]));
      }
      const CvodeStats& st = log.stats;
      std::printf("%-10s N=%3d wall %7.3f s  steps %7ld rhs %7ld jac %6ld setups %6ld nli %7ld etf %6ld ncf %6ld  dev %.2e deg\n",
                  v.name.c_str(), n, log.wall_time_s, st.steps, st.rhs_evals, st.jac_evals, st.lin_setups,
                  st.nonlinear_iterations, st.error_test_failures, st.nonlinear_conv_failures,
                  dev * 180.0 / std::numbers::pi);
      std::fflush(stdout);
    }
  }
  return 0;
}
