// The output-error cost's hand-written Jacobian (the sensitivities carried through the
// backlash recursion) against Ceres' numeric differentiation.
#include "output_error_cost.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

using cablelash::detail::OutputErrorCost;

namespace {

/// A sine input through a backlash of the given parameters plus a deterministic ripple:
/// the residuals are not zero, and every sample is held by one side or inside the band.
struct Log {
  std::vector<double> v, u;
};
Log make_log() {
  Log log;
  double x = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double t = 0.01 * k;
    const double v = 10.0 * std::sin(2.0 * std::numbers::pi * 0.5 * t) + 0.3 * std::sin(17.0 * t);
    x = std::clamp(x, 0.9 * (v - 1.7), 0.9 * (v + 1.2));
    log.v.push_back(v);
    log.u.push_back(x + 0.05 * std::cos(23.0 * t));
  }
  return log;
}

/// The same cost with its Jacobian's c_r column scaled: a wrong derivative to catch.
class WrongJacobian final : public ceres::CostFunction {
 public:
  explicit WrongJacobian(const OutputErrorCost& inner) : inner_(inner) {
    set_num_residuals(inner.num_residuals());
    mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    if (!inner_.Evaluate(p, r, j)) return false;
    if (j && j[0])
      for (int k = 0; k < num_residuals(); ++k) j[0][3 * k + 1] *= 1.1;
    return true;
  }

 private:
  const OutputErrorCost& inner_;
};

}  // namespace

// Under AddressSanitizer, Ceres' GradientChecker (from Debian's libceres, built without
// the sanitizer) frees Eigen storage of its result with an alignment our instrumented
// build does not share, which ASan reports inside Eigen's handmade_aligned_free; the
// Release suite runs these checks.
#if defined(__SANITIZE_ADDRESS__)
#define CABLELASH_SKIP_UNDER_ASAN() GTEST_SKIP() << "GradientChecker: Eigen alignment of Debian's libceres vs ASan"
#else
#define CABLELASH_SKIP_UNDER_ASAN() (void)0
#endif

TEST(OutputErrorCost, JacobianMatchesNumericDifferentiation) {
  CABLELASH_SKIP_UNDER_ASAN();
  const Log log = make_log();
  const OutputErrorCost cost(log.v, log.u);
  ceres::NumericDiffOptions nd;
  const ceres::GradientChecker checker(&cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
  for (const auto& theta : {std::vector<double>{0.9, 1.7, -1.2}, std::vector<double>{1.05, 1.4, -0.8},
                            std::vector<double>{0.8, 2.1, -1.5}}) {
    const double* parameters[1] = {theta.data()};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(parameters, 1e-6, &results))
        << "theta = " << theta[0] << ", " << theta[1] << ", " << theta[2] << ": " << results.error_log;
  }
}

TEST(OutputErrorCost, TheCheckCatchesAWrongDerivative) {
  CABLELASH_SKIP_UNDER_ASAN();
  const Log log = make_log();
  const OutputErrorCost cost(log.v, log.u);
  const WrongJacobian wrong(cost);
  ceres::NumericDiffOptions nd;
  const ceres::GradientChecker checker(&wrong, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
  const std::vector<double> theta{0.9, 1.7, -1.2};
  const double* parameters[1] = {theta.data()};
  ceres::GradientChecker::ProbeResults results;
  EXPECT_FALSE(checker.Probe(parameters, 1e-6, &results));
}
