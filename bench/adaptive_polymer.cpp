// The paper's polymer experiment (docs/adaptive.md): maximum error per 20 s cycle without
// compensation, with the inverse identified on the first cycle, and with online RLS.
//   adaptive_polymer backlash|cable [RATE_HZ = 1000] [FORGETTING = 0.9999]
// backlash: the relaxing backlash plant (B at 10 s from docs/plant.md); cable: CVODE (slow:
// minutes at 1 kHz, the loop stops the solver at every sample).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "cablelash/eval/adaptive.hpp"
#include "cablelash/identify/identify.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/plant/scenario.hpp"
#include "polymer_experiment.hpp"
using namespace cablelash;
int main(int argc, char** argv) {
  const bool cable = argc > 1 && std::string(argv[1]) == "cable";
  double rate = argc > 2 ? atof(argv[2]) : 1000;
  double lam = argc > 3 ? atof(argv[3]) : 0.9999;
  const EvaluationSetup s = bench::polymer_experiment(cable ? PlantKind::cable : PlantKind::backlash, rate, 250.0);
  BacklashDrift drift = cable ? BacklashDrift{} : BacklashDrift::relaxation_of(s.scenario.plant, 10.0);
  const InverseOptions inv = bench::papers_smooth();
  AdaptiveOptions none; none.rls = false; none.initial = {1.0, 0, 0};
  InverseOptions invnone; invnone.kind = InverseKind::none;
  auto t0 = std::chrono::steady_clock::now();
  auto rn = evaluate_adaptive(s, invnone, none, drift);
  auto t1 = std::chrono::steady_clock::now();
  const double ra_window = 0.3;
  // identify on first cycle of quantized log
  std::vector<double> tt, vv, uu;
  double q = 0.18;
  for (size_t k = 0; k < rn.run.t.size() && rn.run.t[k] < 20; ++k) { tt.push_back(rn.run.t[k]); vv.push_back(q*std::round(rn.run.motor[k]/q)); uu.push_back(q*std::round(rn.run.u[k]/q)); }
  BatchOptions bo; bo.moving.window_s = ra_window; auto id = identify_batch(tt, vv, uu, bo).params;
  printf("first cycle: m %.4f c_r %.3f c_l %.3f  (none run %.3f s)\n", id.m, id.c_r, id.c_l, std::chrono::duration<double>(t1-t0).count());
  AdaptiveOptions fixed; fixed.rls = false; fixed.initial = id;
  auto t2 = std::chrono::steady_clock::now();
  auto rf = evaluate_adaptive(s, inv, fixed, drift);
  auto t3 = std::chrono::steady_clock::now();
  AdaptiveOptions ad; ad.rls = true; ad.initial = {1.0, 0, 0}; ad.forgetting = lam;
  auto ra = evaluate_adaptive(s, inv, ad, drift);
  auto t4 = std::chrono::steady_clock::now();
  printf("fixed %.3f s, rls %.3f s\n", std::chrono::duration<double>(t3-t2).count(), std::chrono::duration<double>(t4-t3).count());
  auto cn = max_error_per_cycle(rn.run.t, rn.run.error, 20), cf = max_error_per_cycle(rf.run.t, rf.run.error, 20), ca = max_error_per_cycle(ra.run.t, ra.run.error, 20);
  for (size_t c = 0; c < cn.size(); ++c) printf("cycle %2zu  none %7.3f fixed %7.3f rls %7.3f\n", c+1, cn[c], cf[c], ca[c]);
  auto j = to_json(ra.stats); printf("%s\n", j.dump().c_str());
  for (size_t i = 0; i < ra.estimates.size(); i += 100) { auto& e = ra.estimates[i]; printf("t %.1f used %.3f %.3f %.3f rls %.3f %.3f %.3f ev %s 2s %.3f\n", e.t, e.used.m, e.used.c_r, e.used.c_l, e.rls.m, e.rls.c_r, e.rls.c_l, e.event.c_str(), e.c_r_2sigma); }
}
