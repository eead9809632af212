// The adaptive loop on the cable plant (docs/adaptive.md, "Cost on the cable plant"):
// polymer, the paper's trajectory, smooth inverse (1, 50), CPU time of
//   evaluate    evaluate() with the fixed inverse: CVODE over the whole command (the peer)
//   fixed       the same inverse through the adaptive loop (rls = false)
//   rls         online RLS in the loop, from no knowledge (--initial-guess 1,0,0)
// with each run's time as a ratio to the peer's, the CVODE counters, and the results'
// agreement: the maximum error per 20 s cycle of each, and max |u_fixed − u_evaluate|.
//   bench_adaptive_cable [DURATION_S = 60] [RATE_HZ = 1000] [FORGETTING = 0.9999]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/plant/scenario.hpp"
#include "polymer_experiment.hpp"

using namespace cablelash;

namespace {

double cpu_seconds(const std::function<void()>& f) {
  const std::clock_t start = std::clock();
  f();
  return static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
}

void print_solver(const char* name, const EvaluationMetrics& m) {
  const CvodeStats s = m.solver.value_or(CvodeStats{});
  std::printf("  %-9s steps %ld, rhs %ld, jac %ld, lin setups %ld, error-test failures %ld, Newton failures %ld\n", name,
              s.steps, s.rhs_evals, s.jac_evals, s.lin_setups, s.error_test_failures, s.nonlinear_conv_failures);
}

}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 60.0;
  const double rate = argc > 2 ? std::atof(argv[2]) : 1000.0;
  const double forgetting = argc > 3 ? std::atof(argv[3]) : 0.9999;
  const EvaluationSetup s = bench::polymer_experiment(PlantKind::cable, rate, duration);
  const InverseOptions inv = bench::papers_smooth();
  AdaptiveOptions fixed;
  fixed.rls = false;
  fixed.initial = s.backlash;
  AdaptiveOptions rls;
  rls.initial = {1.0, 0.0, 0.0};
  rls.forgetting = forgetting;

  EvaluationReport peer;
  AdaptiveReport loop_fixed, loop_rls;
  const double t_peer = cpu_seconds([&] { peer = evaluate(s, inv); });
  const double t_fixed = cpu_seconds([&] { loop_fixed = evaluate_adaptive(s, inv, fixed); });
  const double t_rls = cpu_seconds([&] { loop_rls = evaluate_adaptive(s, inv, rls); });
  std::printf("polymer, cable plant, %g s at %g Hz (%zu samples), smooth (1, 50), lambda %g; CPU time:\n", duration,
              rate, s.t.size(), forgetting);
  std::printf("  evaluate  %8.3f s (the peer)\n", t_peer);
  std::printf("  fixed     %8.3f s  %6.2fx the peer\n", t_fixed, t_fixed / t_peer);
  std::printf("  rls       %8.3f s  %6.2fx the peer, %.2fx fixed (%zu of %zu estimates accepted)\n", t_rls,
              t_rls / t_peer, t_rls / t_fixed, loop_rls.stats.accepted, loop_rls.stats.offered);
  print_solver("evaluate", peer.metrics);
  print_solver("fixed", loop_fixed.run.metrics);
  print_solver("rls", loop_rls.run.metrics);
  double du = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k) du = std::max(du, std::abs(loop_fixed.run.u[k] - peer.u[k]));
  std::printf("max |u_fixed - u_evaluate| = %.3g deg\n", du);
  const auto cp = max_error_per_cycle(peer.t, peer.error, 20.0);
  const auto cf = max_error_per_cycle(loop_fixed.run.t, loop_fixed.run.error, 20.0);
  const auto cr = max_error_per_cycle(loop_rls.run.t, loop_rls.run.error, 20.0);
  std::printf("max error per 20 s cycle [deg]:\ncycle  evaluate      fixed        rls\n");
  for (std::size_t c = 0; c < cp.size(); ++c)
    std::printf("%5zu %9.4f %10.4f %10.4f\n", c + 1, cp[c], cf[c], cr[c]);
  return 0;
}
