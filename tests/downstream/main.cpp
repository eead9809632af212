// Uses the installed library: exact inverse then backlash must give back the desired output.
#include <cmath>
#include <cstdio>

#include <cablelash/backlash.hpp>
#include <cablelash/inverse.hpp>
#include <cablelash/trajectory.hpp>
#include <cablelash/version.hpp>

int main() {
  const cablelash::BacklashParams p{1.0, 2.0, -2.0};
  const auto s = cablelash::sample_trajectory(cablelash::parse_trajectory("sine:amp=10,freq=0.1"), 100.0, 20.0);
  cablelash::InverseOptions o;
  o.kind = cablelash::InverseKind::exact;
  const auto inv = cablelash::compute_inverse(p, s.t, s.value, o);
  const auto u = cablelash::apply_backlash(p, inv.v, 0.0);
  double worst = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) worst = std::fmax(worst, std::fabs(u[k] - s.value[k]));
  std::printf("cablelash %s downstream: max error %g\n", cablelash::kVersion, worst);
  return worst < 1e-9 ? 0 : 1;
}
