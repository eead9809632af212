#pragma once
// Internal to cablelash::identify: the output-error cost, exposed so its hand-written
// Jacobian can be checked against numeric differentiation (tests/identify).
#include <algorithm>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Dense>

namespace cablelash::detail {

/// B simulated over the whole input, and its sensitivities to (m, c_r, c_l): the
/// output-error residuals. The recursion x_k = clamp(x_{k-1}, m(v_k - c_r), m(v_k - c_l))
/// carries dx/dtheta forward: unchanged while x is inside the band, the derivative of
/// the side that holds it otherwise.
class OutputErrorCost final : public ceres::CostFunction {
 public:
  OutputErrorCost(const std::vector<double>& v, const std::vector<double>& u) : v_(v), u_(u) {
    set_num_residuals(static_cast<int>(v.size()));
    mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double m = parameters[0][0], cr = parameters[0][1], cl = parameters[0][2];
    if (!(m > 0.0) || !(cl <= cr)) return false;  // outside the model: Ceres shortens the step
    double* J = jacobians && jacobians[0] ? jacobians[0] : nullptr;
    double x = u_[0];
    double dx[3] = {0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < v_.size(); ++k) {
      const double lower = m * (v_[k] - cr), upper = m * (v_[k] - cl);
      if (x < lower) {
        x = lower;
        dx[0] = v_[k] - cr;
        dx[1] = -m;
        dx[2] = 0.0;
      } else if (x > upper) {
        x = upper;
        dx[0] = v_[k] - cl;
        dx[1] = 0.0;
        dx[2] = -m;
      }
      residuals[k] = x - u_[k];
      if (J) std::copy(dx, dx + 3, J + 3 * k);
    }
    return true;
  }

  Eigen::Matrix3d normal_matrix(const double* th) const {
    std::vector<double> r(v_.size()), J(3 * v_.size());
    double* jac[1] = {J.data()};
    const double* par[1] = {th};
    Evaluate(par, r.data(), jac);
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < v_.size(); ++k) {
      const Eigen::Vector3d j(J[3 * k], J[3 * k + 1], J[3 * k + 2]);
      M.noalias() += j * j.transpose();
    }
    return M;
  }

 private:
  const std::vector<double>& v_;
  const std::vector<double>& u_;
};

}  // namespace cablelash::detail
