// `cablelash export --float` against compensate's double: within docs/export.md's bound,
// computed here from its formula with the critically damped filter's transition in closed
// form (e^{A t} = e^{-w t} [[1 + w t, t], [-w^2 t, 1 - w t]]), not from the generator's.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "cablelash/io/compensate.hpp"
#include "cablelash/io/export_c.hpp"
#include "export_c_driver.hpp"

using namespace cablelash;
using cablelash::testing::first_motion;
using cablelash::testing::run_generated;

namespace {

constexpr double kU = 0x1p-24;  // float's unit roundoff

struct Filter {  // docs/export.md's constants of the scaled transition T PHI T^-1, T = diag(1, 1/w)
  double norm = 0.0;        // || |PHI~| ||_inf
  double sum_e1 = 0.0;      // S1 = sum_n || PHI~^n e1 ||_inf
  double sum = 0.0;         // S = sum_n || PHI~^n ||_inf
  std::vector<double> g;    // g(n) = e1' PHI^(n-1) (I - PHI) e1, n >= 1 (g[0] = 0)
  double g_sum = 0.0;       // G = sum_n |g(n)|
};

Filter critically_damped(double omega, double h) {
  Filter f;
  auto phi = [&](double n, double (&p)[2][2]) {  // PHI~^n = PHI~(n h), scaled
    const double t = n * h, e = std::exp(-omega * t);
    p[0][0] = e * (1 + omega * t);
    p[0][1] = e * t * omega;  // t scaled by T: (1/w)^-1
    p[1][0] = -e * omega * omega * t / omega;
    p[1][1] = e * (1 - omega * t);
  };
  double p1[2][2];
  phi(1, p1);
  f.norm = std::max(std::abs(p1[0][0]) + std::abs(p1[0][1]), std::abs(p1[1][0]) + std::abs(p1[1][1]));
  f.g.push_back(0.0);
  for (double n = 0;; ++n) {
    double p[2][2];
    phi(n, p);
    const double row0 = std::abs(p[0][0]) + std::abs(p[0][1]), row1 = std::abs(p[1][0]) + std::abs(p[1][1]);
    f.sum += std::max(row0, row1);
    f.sum_e1 += std::max(std::abs(p[0][0]), std::abs(p[1][0]));
    // y after a unit input held over one period from rest, n + 1 periods on: s(n+1) - s(n),
    // s the step response 1 - (1 + w t) e^{-w t}.
    const auto step = [&](double m) { return 1.0 - (1.0 + omega * m * h) * std::exp(-omega * m * h); };
    const double g = step(n + 1) - step(n);
    f.g.push_back(g);
    f.g_sum += std::abs(g);
    if (n > 10 && std::max(row0, row1) < 1e-18) break;
  }
  return f;
}

/// The samples whose held offset the float build may take otherwise than the double one:
/// from a sample whose difference is within float's rounding of the dead band (or of 0)
/// until the next one that moves clearly (docs/export.md).
std::vector<char> maybe_other_side(const std::vector<double>& u_d, double dead_band) {
  std::vector<char> d(u_d.size(), 0);
  bool open = false;
  for (std::size_t k = 1; k < u_d.size(); ++k) {
    const double diff = u_d[k] - u_d[k - 1];
    const double slack = 4 * kU * (std::max(std::abs(u_d[k]), std::abs(u_d[k - 1])) + std::abs(diff) + dead_band);
    const bool ambiguous = std::abs(std::abs(diff) - dead_band) <= slack;
    if (ambiguous) open = true;
    else if (std::abs(diff) > dead_band) open = false;
    d[k] = open ? 1 : 0;
  }
  return d;
}

}  // namespace

TEST(ExportCFloat, BacklashWithinTheDerivedBound) {
  const ModelFile file = read_model_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json");
  const BacklashParams& b = *file.backlash();
  const double mc = std::max(std::abs(b.c_r), std::abs(b.c_l)), dc = b.c_r - b.c_l;
  for (const char* trajectory : {"sine:amp=10,freq=0.1", "sine:amp=45,freq=0.05+trapezoid:amp=135,start=80,end=190,ramp=5"})
    for (double rate : {100.0, 1000.0})
      for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
        InverseOptions o;
        o.kind = kind;
        o.zeta = 1.0;
        o.omega = 50.0;
        o.dead_band = 0.01;
        CompensateRequest r;
        r.params_file = "laprotek.json";
        r.params_model = file;
        r.inverse = o;
        r.output = "";
        r.trajectory = trajectory;
        r.rate_hz = rate;
        r.duration_s = 100.0;
        const CompensateReport ref = compensate_in_memory(r);
        const std::vector<double>& u_d = ref.columns[1].values;
        ExportRequest e;
        e.params_file = "laprotek.json";
        e.inverse = o;
        e.rate_hz = rate;
        e.precision = ExportPrecision::float32;
        e.prefix = "gen";
        e.output = "gen.c";
        const std::vector<double> v =
            run_generated(generate_c(file, e), u_d, first_motion(u_d, o.dead_band), "float");
        ASSERT_EQ(v.size(), u_d.size());
        double umax = 0.0;
        for (double x : u_d) umax = std::max(umax, std::abs(x));
        const std::vector<char> other = maybe_other_side(u_d, o.dead_band);
        // docs/export.md: B0 = 5u (U/m + M) for none and exact; smooth adds the filter's
        // accumulated rounding, S (5u ||PHI~|| dc S1 + u (M + dc S1)) + u M G + u dc S1.
        double bound = 5 * kU * (umax / b.m + mc);
        std::vector<double> side_term(u_d.size(), 0.0);
        if (kind == InverseKind::smooth) {
          const Filter f = critically_damped(o.omega, 1.0 / rate);
          bound += f.sum * (5 * kU * f.norm * dc * f.sum_e1 + kU * (mc + dc * f.sum_e1)) + kU * mc * f.g_sum +
                   kU * dc * f.sum_e1;
          bound *= 1.01;  // second-order terms (u^2) of the first-order bound
          for (std::size_t j = 0; j < u_d.size(); ++j)
            if (other[j])
              for (std::size_t n = 1; n < f.g.size() && j + n < u_d.size(); ++n) side_term[j + n] += dc * std::abs(f.g[n]);
        } else if (kind == InverseKind::exact) {
          for (std::size_t j = 0; j < u_d.size(); ++j) side_term[j] = other[j] ? dc : 0.0;
        }
        double worst = 0.0, worst_ratio = 0.0;
        std::size_t other_count = 0;
        for (std::size_t k = 0; k < u_d.size(); ++k) {
          const double err = std::abs(v[k] - ref.inverse.v[k]);
          other_count += other[k];
          worst = std::max(worst, err);
          worst_ratio = std::max(worst_ratio, err / (bound + side_term[k]));
          ASSERT_LE(err, bound + side_term[k]) << trajectory << " " << rate << " Hz " << to_string(kind) << " k " << k;
        }
        // The bound means something: well below the command's resolution that matters.
        EXPECT_LT(bound, 1e-2) << to_string(kind);
        std::printf("float %s %g Hz %s: max |v_f - v| %.3g, bound %.3g (worst err/bound %.3g), %zu samples of "
                    "the other side possible\n",
                    trajectory, rate, to_string(kind).c_str(), worst, bound, worst_ratio, other_count);
      }
}
