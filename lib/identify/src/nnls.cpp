#include "cablelash/identify/nnls.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cablelash {

namespace {

// Solves G_PP s_P = b_P on the passive set; entries outside it are 0.
Eigen::VectorXd solve_passive(const Eigen::MatrixXd& G, const Eigen::VectorXd& b, const std::vector<bool>& passive) {
  std::vector<Eigen::Index> idx;
  for (Eigen::Index i = 0; i < b.size(); ++i)
    if (passive[static_cast<std::size_t>(i)]) idx.push_back(i);
  Eigen::VectorXd s = Eigen::VectorXd::Zero(b.size());
  if (idx.empty()) return s;
  const auto n = static_cast<Eigen::Index>(idx.size());
  Eigen::MatrixXd Gp(n, n);
  Eigen::VectorXd bp(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    bp(i) = b(idx[static_cast<std::size_t>(i)]);
    for (Eigen::Index j = 0; j < n; ++j) Gp(i, j) = G(idx[static_cast<std::size_t>(i)], idx[static_cast<std::size_t>(j)]);
  }
  const Eigen::VectorXd sp = Gp.ldlt().solve(bp);
  for (Eigen::Index i = 0; i < n; ++i) s(idx[static_cast<std::size_t>(i)]) = sp(i);
  return s;
}

}  // namespace

NnlsResult solve_nnls(const Eigen::MatrixXd& G_in, const Eigen::VectorXd& b_in, int max_iterations) {
  const Eigen::Index p = b_in.size();
  if (max_iterations <= 0) max_iterations = static_cast<int>(3 * p + 10);
  // Unit diagonal: x = D^-1 x'.
  Eigen::VectorXd d(p);
  for (Eigen::Index i = 0; i < p; ++i) d(i) = G_in(i, i) > 0.0 ? 1.0 / std::sqrt(G_in(i, i)) : 0.0;
  const Eigen::MatrixXd G = d.asDiagonal() * G_in * d.asDiagonal();
  const Eigen::VectorXd b = d.asDiagonal() * b_in;
  const double tol = 1e-12 * std::max(1.0, b.cwiseAbs().maxCoeff());

  NnlsResult r;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
  std::vector<bool> passive(static_cast<std::size_t>(p), false);
  Eigen::VectorXd w = b - G * x;
  while (r.iterations < max_iterations) {
    Eigen::Index j = -1;
    double best = tol;
    for (Eigen::Index i = 0; i < p; ++i)
      if (!passive[static_cast<std::size_t>(i)] && d(i) > 0.0 && w(i) > best) best = w(i), j = i;
    if (j < 0) {
      r.converged = true;
      break;
    }
    passive[static_cast<std::size_t>(j)] = true;
    ++r.iterations;
    Eigen::VectorXd s = solve_passive(G, b, passive);
    // Inner loop: step back to the orthant's boundary while the passive solution leaves it.
    while (true) {
      double alpha = 1.0;
      bool outside = false;
      for (Eigen::Index i = 0; i < p; ++i)
        if (passive[static_cast<std::size_t>(i)] && s(i) <= 0.0) {
          outside = true;
          alpha = std::min(alpha, x(i) / (x(i) - s(i)));
        }
      if (!outside) break;
      x += alpha * (s - x);
      for (Eigen::Index i = 0; i < p; ++i)
        if (passive[static_cast<std::size_t>(i)] && x(i) <= 1e-15 * std::max(1.0, x.cwiseAbs().maxCoeff())) {
          passive[static_cast<std::size_t>(i)] = false;
          x(i) = 0.0;
        }
      s = solve_passive(G, b, passive);
      if (++r.iterations >= max_iterations) break;
    }
    x = s;
    w = b - G * x;
  }
  r.x = d.asDiagonal() * x;
  r.gradient = b_in - G_in * r.x;
  return r;
}

}  // namespace cablelash
