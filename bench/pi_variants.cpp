// Issue 16, item 2: an asymmetric and a rate-dependent PI against the classical PI, each
// fitted on the first half of each catheter log and scored on the second half (the same
// split as the numbers). Not a benchmark of speed: a measurement, printed as the
// table in docs/models.md. Usage: pi_variants DIR (the folder with data_1_1.csv ... data_1_5.csv).
//
// Every model is a non-negative sum of operators plus a free offset, fitted by the
// project's NNLS (solve_nnls) on the centred normal equations, every operator starting
// relaxed at the log's first input (the classical fit_pi's convention), and simulated over
// the whole log from there; the rms is over the second half.
//   classical:  plays F_r, r on K = 10 thresholds evenly over half the input range (r_0 = 0:
//               the linear term).
//   asymmetric: plays with separate thresholds below and above, z = clamp(z, v - a, v + b),
//               (a, b) every pair of the same 10 thresholds (100 operators; a = b: the
//               classical ones).
//   rate:       the classical plays with thresholds r (1 + beta |dv/dt| / s), s the median
//               |dv/dt| of the fit part, dv/dt causal: the slope over the last 24 samples
//               (the input before the sample only: an inverse can have it); beta from
//               {0, 0.05, 0.1, 0.2, 0.4, 0.8} chosen on the fit part alone (fitted on its
//               first 70 %, scored on its last 30 %), then refitted on the whole fit part.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cablelash/identify/nnls.hpp"
#include "cablelash/identify/pi_fit.hpp"
#include "cablelash/io/csv_reader.hpp"

using namespace cablelash;

namespace {

struct Op {
  double a, b;  // [mm] below and above the input
};

/// Columns for samples [0, n): each operator's output, thresholds scaled by scale[k].
template <typename F>
void simulate_columns(const std::vector<double>& v, std::size_t n, const std::vector<Op>& ops,
                      const std::vector<double>& scale, F&& row) {
  std::vector<double> z(ops.size(), v.front());
  for (std::size_t k = 0; k < n; ++k) {
    const double s = scale.empty() ? 1.0 : scale[k];
    for (std::size_t i = 0; i < ops.size(); ++i) z[i] = std::min(std::max(z[i], v[k] - s * ops[i].a), v[k] + s * ops[i].b);
    row(k, z);
  }
}

struct Fit {
  Eigen::VectorXd w;
  double d = 0.0;
};

Fit fit(const std::vector<double>& v, const std::vector<double>& u, std::size_t n, const std::vector<Op>& ops,
        const std::vector<double>& scale) {
  const auto p = static_cast<Eigen::Index>(ops.size());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(p, p);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(p), g = Eigen::VectorXd::Zero(p);
  double sy = 0.0;
  Eigen::VectorXd x(p);
  simulate_columns(v, n, ops, scale, [&](std::size_t k, const std::vector<double>& z) {
    for (Eigen::Index i = 0; i < p; ++i) x(i) = z[static_cast<std::size_t>(i)] - v.front();
    G.selfadjointView<Eigen::Lower>().rankUpdate(x);
    b += x * (u[k] - u.front());
    g += x;
    sy += u[k] - u.front();
  });
  G = G.selfadjointView<Eigen::Lower>();
  const double nn = static_cast<double>(n);
  const Eigen::MatrixXd Gc = G - g * g.transpose() / nn;
  const Eigen::VectorXd bc = b - g * (sy / nn);
  Fit f;
  f.w = solve_nnls(Gc, bc).x;
  f.d = (sy - g.dot(f.w)) / nn + u.front() - v.front() * f.w.sum();
  return f;
}

double rms(const std::vector<double>& v, const std::vector<double>& u, std::size_t from, std::size_t to,
           const std::vector<Op>& ops, const std::vector<double>& scale, const Fit& f) {
  double ss = 0.0;
  simulate_columns(v, to, ops, scale, [&](std::size_t k, const std::vector<double>& z) {
    if (k < from) return;
    double y = f.d;
    for (std::size_t i = 0; i < ops.size(); ++i) y += f.w(static_cast<Eigen::Index>(i)) * z[i];
    ss += (y - u[k]) * (y - u[k]);
  });
  return std::sqrt(ss / static_cast<double>(to - from));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: pi_variants DIR (with data_1_1.csv ... data_1_5.csv)\n");
    return 2;
  }
  std::printf("| log | classical PI (10) | asymmetric PI (100) | rate-dependent PI (10, beta) | library fit_pi |\n");
  std::printf("|---|---:|---:|---:|---:|\n");
  for (int i = 1; i <= 5; ++i) {
    const std::string path = std::string(argv[1]) + "/data_1_" + std::to_string(i) + ".csv";
    const CsvTable t = read_csv(path, {ColumnSelector::by_name("Time"), ColumnSelector::by_name("Tendon Disp."),
                                       ColumnSelector::by_name("Angle x")});
    const std::vector<double>&time = t.columns[0], &v = t.columns[1], &u = t.columns[2];
    const std::size_t n = v.size();
    std::size_t half = 0;
    while (half < n && time[half] < time.front() + 0.5 * (time.back() - time.front())) ++half;
    const std::vector<double> vf(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(half));
    const std::vector<double> r = even_thresholds(vf, 10);
    std::vector<Op> classical, asymmetric;
    for (double x : r) classical.push_back({x, x});
    for (double a : r)
      for (double b : r) asymmetric.push_back({a, b});
    const double c = rms(v, u, half, n, classical, {}, fit(v, u, half, classical, {}));
    const double as = rms(v, u, half, n, asymmetric, {}, fit(v, u, half, asymmetric, {}));
    // The rate: |dv/dt| over the last 24 samples, in units of the fit part's median.
    std::vector<double> rate(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      const std::size_t a = k >= 24 ? k - 24 : 0;
      rate[k] = std::abs((v[k] - v[a]) / (time[k] - time[a]));
    }
    std::vector<double> sorted(rate.begin(), rate.begin() + static_cast<std::ptrdiff_t>(half));
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(half / 2), sorted.end());
    const double s = std::max(1e-12, sorted[half / 2]);
    const std::size_t inner = static_cast<std::size_t>(0.7 * static_cast<double>(half));
    double best_beta = 0.0, best_inner = INFINITY;
    for (double beta : {0.0, 0.05, 0.1, 0.2, 0.4, 0.8}) {
      std::vector<double> scale(n);
      for (std::size_t k = 0; k < n; ++k) scale[k] = 1.0 + beta * rate[k] / s;
      const double e = rms(v, u, inner, half, classical, scale, fit(v, u, inner, classical, scale));
      if (e < best_inner) best_inner = e, best_beta = beta;
    }
    std::vector<double> scale(n);
    for (std::size_t k = 0; k < n; ++k) scale[k] = 1.0 + best_beta * rate[k] / s;
    const double rd = rms(v, u, half, n, classical, scale, fit(v, u, half, classical, scale));
    // The library's classical fit, simulated the same way, as a check of this program.
    PiFitOptions o;
    o.thresholds = r;
    const PiFitResult lib = fit_pi(vf, std::vector<double>(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(half)), o);
    Fit lf;
    lf.w = Eigen::Map<const Eigen::VectorXd>(lib.params.weights.data(), static_cast<Eigen::Index>(r.size()));
    lf.w(0) += lib.params.linear_gain;
    lf.d = lib.params.offset;
    const double l = rms(v, u, half, n, classical, {}, lf);
    std::printf("| data_1_%d | %.3f | %.3f | %.3f (beta %.2f) | %.3f |\n", i, c, as, rd, best_beta, l);
  }
  // Across frequencies: fitted on data_1_1's first half (0.1 Hz; its thresholds, rate scale
  // and beta), scored on the second half of every log.
  struct Log {
    std::vector<double> t, v, u, rate;
    std::size_t half = 0;
  };
  std::vector<Log> logs;
  for (int i = 1; i <= 5; ++i) {
    const std::string path = std::string(argv[1]) + "/data_1_" + std::to_string(i) + ".csv";
    const CsvTable t = read_csv(path, {ColumnSelector::by_name("Time"), ColumnSelector::by_name("Tendon Disp."),
                                       ColumnSelector::by_name("Angle x")});
    Log l{t.columns[0], t.columns[1], t.columns[2], {}, 0};
    const std::size_t n = l.v.size();
    while (l.half < n && l.t[l.half] < l.t.front() + 0.5 * (l.t.back() - l.t.front())) ++l.half;
    l.rate.assign(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
      const std::size_t a = k >= 24 ? k - 24 : 0;
      l.rate[k] = std::abs((l.v[k] - l.v[a]) / (l.t[k] - l.t[a]));
    }
    logs.push_back(std::move(l));
  }
  const Log& f = logs[0];
  const std::vector<double> r = even_thresholds(std::vector<double>(f.v.begin(), f.v.begin() + static_cast<std::ptrdiff_t>(f.half)), 10);
  std::vector<Op> classical;
  for (double x : r) classical.push_back({x, x});
  std::vector<double> sorted(f.rate.begin(), f.rate.begin() + static_cast<std::ptrdiff_t>(f.half));
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(f.half / 2), sorted.end());
  const double s1 = std::max(1e-12, sorted[f.half / 2]);
  const double beta = 0.2;  // data_1_1's own choice above
  auto scale_of = [&](const Log& l) {
    std::vector<double> sc(l.v.size());
    for (std::size_t k = 0; k < sc.size(); ++k) sc[k] = 1.0 + beta * l.rate[k] / s1;
    return sc;
  };
  const Fit fc = fit(f.v, f.u, f.half, classical, {});
  const Fit fr = fit(f.v, f.u, f.half, classical, scale_of(f));
  std::printf("\nfitted on data_1_1's first half, scored on each log's second half (rms, deg):\n\n");
  std::printf("| scored on | classical PI | rate-dependent PI (beta 0.2) |\n|---|---:|---:|\n");
  for (std::size_t i = 0; i < logs.size(); ++i) {
    const Log& l = logs[i];
    // Each log simulated from its own first input with data_1_1's fit; its own first output
    // enters through the offset: the fit's d is kept, as validate keeps the params.
    std::printf("| data_1_%zu | %.3f | %.3f |\n", i + 1, rms(l.v, l.u, l.half, l.v.size(), classical, {}, fc),
                rms(l.v, l.u, l.half, l.v.size(), classical, scale_of(l), fr));
  }
  return 0;
}
