// Uses the installed library: exact inverse then backlash must give back the desired
// output, and batch identification on that backlash must find its parameters.
#include <cmath>
#include <cstdio>

#include <cablelash/core/backlash.hpp>
#include <cablelash/core/inverse.hpp>
#include <cablelash/core/trajectory.hpp>
#include <cablelash/core/version.hpp>
#include <cablelash/identify/identify.hpp>

int main() {
  const cablelash::BacklashParams p{1.0, 2.0, -2.0};
  const auto s = cablelash::sample_trajectory(cablelash::parse_trajectory("sine:amp=10,freq=0.1"), 100.0, 20.0);
  cablelash::InverseOptions o;
  o.kind = cablelash::InverseKind::exact;
  const auto inv = cablelash::compute_inverse(p, s.t, s.value, o);
  const auto u = cablelash::apply_backlash(p, inv.v, 0.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) worst = std::fmax(worst, std::fabs(u[k] - s.value[k]));
  // The log of that run (v in, u out, at 100 Hz) holds the backlash it went through.
  const auto fit = cablelash::identify_batch(s.t, inv.v, u);
  const double fit_error = std::fmax(std::fabs(fit.params.m - p.m),
                                     std::fmax(std::fabs(fit.params.c_r - p.c_r), std::fabs(fit.params.c_l - p.c_l)));
  std::printf("cablelash %s downstream: inverse max error %g, fit max error %g\n", cablelash::kVersion, worst,
              fit_error);
  return worst < 1e-9 && fit_error < 1e-6 ? 0 : 1;
}
