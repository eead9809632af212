// The CVODE wrapper against closed-form solutions, and its failures as named errors.
#include "cablelash/plant/cvode.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"

namespace cablelash {
namespace {

/// A lightly damped oscillator x'' + 2 ζ w x' + w² x = 0 with a known solution.
class Oscillator final : public OdeSystem {
 public:
  Oscillator(double w, double zeta) : w_(w), zeta_(zeta) {}
  std::size_t size() const override { return 2; }
  void rhs(double, const double* y, double* ydot) const override {
    if (throw_at_ >= 0.0 && y[0] < throw_at_) throw std::runtime_error("model refused");
    ydot[0] = y[1];
    ydot[1] = -w_ * w_ * y[0] - 2.0 * zeta_ * w_ * y[1];
  }
  void jacobian(double, const double*, JacobianSink& sink) const override {
    sink.add(0, 1, 1.0);
    sink.add(1, 0, -w_ * w_);
    sink.add(1, 1, -2.0 * zeta_ * w_);
  }
  Bandwidth bandwidth() const override { return {1, 1}; }
  std::vector<double> state_scales() const override { return {1.0, w_}; }
  double throw_at_ = -1.0;

 private:
  double w_, zeta_;
};

TEST(Cvode, FollowsTheClosedFormOfADampedOscillator) {
  const double w = 10.0, zeta = 0.1;
  Oscillator model(w, zeta);
  CvodeSettings s;
  s.rtol = 1e-9;
  s.atol = 1e-11;
  s.max_order = 5;
  const std::vector<double> y0 = {1.0, 0.0};
  CvodeIntegrator integrator(model, 0.0, y0, s);
  const double wd = w * std::sqrt(1.0 - zeta * zeta);
  for (double t = 0.1; t <= 2.0 + 1e-12; t += 0.1) {
    integrator.advance_to(t);
    // x(t) = e^{-ζwt} (cos wd t + ζ w / wd sin wd t)
    const double exact = std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta * w / wd * std::sin(wd * t));
    EXPECT_NEAR(integrator.state()[0], exact, 1e-7) << "t = " << t;
  }
  const CvodeStats stats = integrator.stats();
  EXPECT_GT(stats.steps, 0);
  EXPECT_GT(stats.jac_evals, 0);  // the analytic Jacobian was used
  EXPECT_GE(stats.rhs_evals, stats.steps);
}

TEST(Cvode, ATooSmallStepLimitIsANamedErrorWithTimeAndStep) {
  Oscillator model(100.0, 0.01);
  CvodeSettings s;
  s.max_steps = 10;
  const std::vector<double> y0 = {1.0, 0.0};
  CvodeIntegrator integrator(model, 0.0, y0, s);
  try {
    integrator.advance_to(100.0);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("CV_TOO_MUCH_WORK"), std::string::npos) << m;
    EXPECT_NE(m.find("at t = "), std::string::npos) << m;
    EXPECT_NE(m.find("last step size"), std::string::npos) << m;
    EXPECT_EQ(e.code(), ExitCode::internal);
  }
}

TEST(Cvode, AModelExceptionStopsTheSolverWithItsMessage) {
  Oscillator model(10.0, 0.0);
  model.throw_at_ = 0.5;  // throws once x drops below 0.5
  const std::vector<double> y0 = {1.0, 0.0};
  CvodeIntegrator integrator(model, 0.0, y0, CvodeSettings{});
  try {
    integrator.advance_to(1.0);
    FAIL() << "expected a SolverError";
  } catch (const SolverError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("CV_RHSFUNC_FAIL"), std::string::npos) << m;
    EXPECT_NE(m.find("model refused"), std::string::npos) << m;
  }
}

TEST(Cvode, SettingsAreValidatedByName) {
  CvodeSettings s;
  s.max_order = 7;
  try {
    s.validate();
    FAIL();
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("solver.max_order"), std::string::npos);
  }
  s = CvodeSettings{};
  s.rtol = -1.0;
  EXPECT_THROW(s.validate(), DataError);
  EXPECT_EQ(cvode_flag_name(-1), "CV_TOO_MUCH_WORK");
}

TEST(Cvode, TimeMustIncrease) {
  Oscillator model(1.0, 0.0);
  const std::vector<double> y0 = {1.0, 0.0};
  CvodeIntegrator integrator(model, 0.0, y0, CvodeSettings{});
  integrator.advance_to(0.5);
  EXPECT_THROW(integrator.advance_to(0.5), SolverError);
}

}  // namespace
}  // namespace cablelash
