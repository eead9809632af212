// evaluate's request -> run -> report in the library (what the command and Python call):
// the same run whichever way the desired output and the params come, the request's own
// checks naming their fields, and the metrics document's numbers those of the run.
#include "cablelash/eval/evaluate_run.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/cancel.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {
namespace {

const std::string kParams = std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json";

EvaluateRequest sine_request() {
  EvaluateRequest r;
  r.loop.params_file = kParams;
  r.loop.scenario = "laprotek";
  r.loop.trajectory = "sine:amp=10,freq=0.1";
  r.loop.duration_s = 4.0;
  r.loop.settle_s = 1.0;
  r.options.zeta = 1.0;
  r.options.omega = 50.0;
  return r;
}

void expect_same_series(const EvaluationReport& a, const EvaluationReport& b) {
  ASSERT_EQ(a.t.size(), b.t.size());
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    ASSERT_EQ(a.t[i], b.t[i]) << i;
    ASSERT_EQ(a.u[i], b.u[i]) << i;
    ASSERT_EQ(a.v[i], b.v[i]) << i;
  }
  EXPECT_EQ(a.metrics.max_error_deg, b.metrics.max_error_deg);
}

TEST(EvaluateRun, DesiredSamplesAndAParamsDocumentRunAsTheTrajectoryAndTheFile) {
  const EvaluateReport by_spec = run_evaluate(sine_request());
  // The trajectory sampled here (1000 Hz, 4 s) and the params read here: the same run.
  EvaluateRequest by_samples = sine_request();
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, 4.0);
  by_samples.loop.trajectory.clear();
  by_samples.loop.duration_s.reset();
  by_samples.loop.desired_t = d.t;
  by_samples.loop.desired_u = d.value;
  by_samples.loop.params = read_model_file(kParams);
  const EvaluateReport r = run_evaluate(by_samples);
  expect_same_series(by_spec.run, r.run);
  EXPECT_EQ(r.metrics["desired"]["rows"].get<std::size_t>(), d.t.size());
}

TEST(EvaluateRun, TheMetricsDocumentHoldsTheRunsMetricsAndTheSeriesItsErrors) {
  const EvaluateReport r = run_evaluate(sine_request());
  const EvaluationReport& run = r.run;
  // max |u_d - u| over t >= settle, computed here from the series.
  double max_error = 0.0;
  for (std::size_t i = 0; i < run.t.size(); ++i) {
    EXPECT_EQ(run.error[i], run.u_d[i] - run.u[i]);
    if (run.t[i] >= 1.0) max_error = std::max(max_error, std::abs(run.u_d[i] - run.u[i]));
  }
  EXPECT_EQ(r.metrics["metrics"]["max_error_deg"].get<double>(), max_error);
  EXPECT_EQ(r.metrics["inverse"]["kind"], "smooth");
  EXPECT_EQ(r.metrics["series"], "");  // in memory: no file
}

TEST(EvaluateRun, TheRequestsOwnChecksNameTheirFields) {
  EvaluateRequest r = sine_request();
  r.loop.rate_hz = 0.0;
  try {
    (void)run_evaluate(r);
    FAIL() << "rate 0 ran";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.problem().field, "rate_hz");
  }
  r = sine_request();
  r.loop.integrator = "euler";
  EXPECT_EQ(r.loop.check()->field, "integrator");
  r = sine_request();
  r.loop.desired_t = std::vector<double>{0.0, 1.0, 1.0};
  r.loop.desired_u = std::vector<double>{0.0, 1.0, 2.0};
  r.loop.trajectory.clear();
  r.loop.duration_s.reset();
  EXPECT_THROW((void)run_evaluate(r), DataError);  // t not increasing
}

TEST(EvaluateRun, ARequestedStopEndsTheRunWithCancelledAndTheNextRunsWhole) {
  // Both plants' loops ask; the flag is the process's, so it is reset for the next call.
  for (const char* plant : {"backlash", "cable"}) {
    EvaluateRequest r = sine_request();
    r.loop.plant = plant;
    request_cancel();
    EXPECT_THROW((void)run_evaluate(r), Cancelled) << plant;
    reset_cancel();
    EXPECT_EQ(run_evaluate(r).run.t.size(), 4001u) << plant;
  }
}

}  // namespace
}  // namespace cablelash
