// CVODE behind RAII: see cvode.hpp.
#include "cablelash/plant/cvode.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "band_lu.hpp"
#include "cablelash/core/error.hpp"
#include "fast_vector.hpp"

namespace cablelash {

namespace {

/// Writes Jacobian entries into a CVODE band matrix (zeroed before the call).
class BandSink final : public JacobianSink {
 public:
  BandSink(SUNMatrix matrix, Bandwidth bw) : m_(matrix), bw_(bw) {}
  void add(std::size_t row, std::size_t col, double value) override {
    // An entry outside the declared band is a bug in the model's bandwidth(): fail loudly
    // rather than corrupt memory.
    if (col > row + bw_.upper || row > col + bw_.lower) {
      throw SolverError("Jacobian entry (" + std::to_string(row) + ", " + std::to_string(col) +
                        ") lies outside the declared band");
    }
    const auto r = static_cast<sunindextype>(row);
    const auto c = static_cast<sunindextype>(col);
    SM_ELEMENT_B(m_, r, c) += value;
  }

 private:
  SUNMatrix m_;
  Bandwidth bw_;
};


}  // namespace

const FieldTable<CvodeSettings>& cvode_settings_fields() {
  using C = CvodeSettings;
  const std::string by_default = " (0: default)";
  static const FieldTable<C> table{
      "solver",
      {
          {"rtol", &C::rtol, "-", Rule::interval(0, true, 1, true, "in (0, 1)"), "relative tolerance"},
          {"atol", &C::atol, "-", Rule::above(0), "absolute tolerance relative to each state's scale"},
          {"max_order", &C::max_order, "-", Rule::integers(1, 5), "maximum BDF order (2: A-stable)"},
          {"max_step", &C::max_step, "s", Rule::at_least(0, " (0: unlimited)"), "largest step, 0: unlimited"},
          {"max_steps", &C::max_steps, "-", Rule::at_least(1), "steps allowed between two output times"},
          {"stability_limit_detection", &C::stability_limit_detection, "-", Rule::any(),
           "CVodeSetStabLimDet (BDF order >= 3)"},
          {"nonlin_conv_coef", &C::nonlin_conv_coef, "-", Rule::at_least(0, by_default),
           "CVodeSetNonlinConvCoef (SUNDIALS' default 0.1)"},
          {"lsetup_frequency", &C::lsetup_frequency, "-", Rule::at_least(0, by_default),
           "CVodeSetLSetupFrequency: steps between linear-solver setups (default 20)"},
          {"jac_eval_frequency", &C::jac_eval_frequency, "-", Rule::at_least(0, by_default),
           "CVodeSetJacEvalFrequency: steps between Jacobians (default 51)"},
          {"max_nonlin_iters", &C::max_nonlin_iters, "-", Rule::integers(0, 1000),
           "CVodeSetMaxNonlinIters, 0: default (3)"},
      }};
  return table;
}

CheckResult CvodeSettings::check(const std::string& prefix) const {
  return check_fields(*this, cvode_settings_fields(), prefix);
}

void CvodeSettings::validate(const std::string& prefix) const { throw_if(check(prefix)); }

std::string cvode_flag_name(int flag) {
  char* name = CVodeGetReturnFlagName(flag);  // malloc'd by SUNDIALS
  std::string result = name != nullptr ? name : ("CVODE flag " + std::to_string(flag));
  std::free(name);
  return result;
}

struct CvodeIntegrator::Impl {
  const OdeSystem* system = nullptr;
  Bandwidth bw;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  void* mem = nullptr;
  std::exception_ptr callback_error;  // what a callback threw, rethrown after CVode returns
  std::string last_message;           // CVODE's own error message

  ~Impl() {
    // Reverse order of creation.
    if (mem != nullptr) CVodeFree(&mem);
    if (solver != nullptr) SUNLinSolFree(solver);
    if (matrix != nullptr) SUNMatDestroy(matrix);
    if (abstol != nullptr) N_VDestroy(abstol);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
};

/// The C callbacks: noexcept, they call the model, catch everything and tell CVODE
/// whether to retry with a smaller step (1) or to stop (-1).
struct CvodeCallbacks {
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) noexcept {
    auto* impl = static_cast<CvodeIntegrator::Impl*>(data);
    try {
      impl->system->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      const double* d = N_VGetArrayPointer(ydot);
      const auto n = static_cast<std::size_t>(N_VGetLength(ydot));
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(d[i])) return 1;  // recoverable: CVODE retries a smaller step
      }
      return 0;
    } catch (...) {
      impl->callback_error = std::current_exception();
      return -1;
    }
  }

  static int jac(sunrealtype t, N_Vector y, N_Vector /*fy*/, SUNMatrix J, void* data, N_Vector,
                 N_Vector, N_Vector) noexcept {
    auto* impl = static_cast<CvodeIntegrator::Impl*>(data);
    try {
      SUNMatZero(J);
      BandSink sink(J, impl->bw);
      impl->system->jacobian(t, N_VGetArrayPointer(y), sink);
      return 0;
    } catch (...) {
      impl->callback_error = std::current_exception();
      return -1;
    }
  }

  static void error_handler(int error_code, const char* module, const char* function, char* msg,
                            void* data) noexcept {
    if (error_code == CV_WARNING) return;  // warnings (t + h = t) are not failures
    auto* impl = static_cast<CvodeIntegrator::Impl*>(data);
    try {
      impl->last_message = std::string(module != nullptr ? module : "") + "::" +
                           (function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
    } catch (...) {
    }
  }
};

namespace {

void check(int flag, const char* call) {
  if (flag < 0) {
    throw SolverError(std::string(call) + " failed with " + cvode_flag_name(flag));
  }
}

template <class T>
T* check_ptr(T* p, const char* call) {
  if (p == nullptr) throw SolverError(std::string(call) + " failed (out of memory?)");
  return p;
}

}  // namespace

CvodeIntegrator::CvodeIntegrator(const OdeSystem& system, double t0, std::span<const double> y0,
                                 const CvodeSettings& settings)
    : impl_(std::make_unique<Impl>()), t_(t0) {
  settings.validate();
  const std::size_t n = system.size();
  if (y0.size() != n) {
    throw SolverError("initial state has " + std::to_string(y0.size()) + " values, the system " +
                      std::to_string(n));
  }
  const std::vector<double> scales = system.state_scales();
  if (scales.size() != n) throw SolverError("state_scales() has the wrong size");
  Impl& m = *impl_;
  m.system = &system;
  m.bw = system.bandwidth();
  const auto len = static_cast<sunindextype>(n);

  check(SUNContext_Create(nullptr, &m.ctx), "SUNContext_Create");
  m.y = check_ptr(N_VNew_Serial(len, m.ctx), "N_VNew_Serial");
  detail::fastvec::install(m.y);
  m.abstol = check_ptr(N_VClone(m.y), "N_VClone");
  double* y = N_VGetArrayPointer(m.y);
  double* a = N_VGetArrayPointer(m.abstol);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] = y0[i];
    a[i] = settings.atol * scales[i];
  }
  m.matrix = check_ptr(SUNBandMatrix(len, static_cast<sunindextype>(m.bw.upper),
                                     static_cast<sunindextype>(m.bw.lower), m.ctx),
                       "SUNBandMatrix");
  m.solver = check_ptr(detail::make_band_lu(m.ctx), "band LU solver");
  m.mem = check_ptr(CVodeCreate(CV_BDF, m.ctx), "CVodeCreate");
  check(CVodeSetErrHandlerFn(m.mem, &CvodeCallbacks::error_handler, &m), "CVodeSetErrHandlerFn");
  check(CVodeInit(m.mem, &CvodeCallbacks::rhs, t0, m.y), "CVodeInit");
  check(CVodeSetUserData(m.mem, &m), "CVodeSetUserData");
  check(CVodeSVtolerances(m.mem, settings.rtol, m.abstol), "CVodeSVtolerances");
  check(CVodeSetLinearSolver(m.mem, m.solver, m.matrix), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(m.mem, &CvodeCallbacks::jac), "CVodeSetJacFn");
  check(CVodeSetMaxOrd(m.mem, settings.max_order), "CVodeSetMaxOrd");
  check(CVodeSetMaxNumSteps(m.mem, settings.max_steps), "CVodeSetMaxNumSteps");
  if (settings.max_step > 0.0) check(CVodeSetMaxStep(m.mem, settings.max_step), "CVodeSetMaxStep");
  check(CVodeSetStabLimDet(m.mem, settings.stability_limit_detection ? SUNTRUE : SUNFALSE),
        "CVodeSetStabLimDet");
  // Stick-slip transitions need more retries than the defaults (docs/plant.md, "Solver tuning notes").
  check(CVodeSetMaxErrTestFails(m.mem, 30), "CVodeSetMaxErrTestFails");
  check(CVodeSetMaxConvFails(m.mem, 30), "CVodeSetMaxConvFails");
  check(CVodeSetMaxHnilWarns(m.mem, -1), "CVodeSetMaxHnilWarns");  // no stderr chatter
  if (settings.lsetup_frequency > 0) {
    check(CVodeSetLSetupFrequency(m.mem, settings.lsetup_frequency), "CVodeSetLSetupFrequency");
  }
  if (settings.jac_eval_frequency > 0) {
    check(CVodeSetJacEvalFrequency(m.mem, settings.jac_eval_frequency), "CVodeSetJacEvalFrequency");
  }
  if (settings.nonlin_conv_coef > 0.0) {
    check(CVodeSetNonlinConvCoef(m.mem, settings.nonlin_conv_coef), "CVodeSetNonlinConvCoef");
  }
  if (settings.max_nonlin_iters > 0) {
    check(CVodeSetMaxNonlinIters(m.mem, settings.max_nonlin_iters), "CVodeSetMaxNonlinIters");
  }
}

CvodeIntegrator::~CvodeIntegrator() = default;

std::span<const double> CvodeIntegrator::state() const noexcept {
  return {N_VGetArrayPointer(impl_->y), static_cast<std::size_t>(N_VGetLength(impl_->y))};
}

void CvodeIntegrator::advance_exactly_to(double t_out) {
  if (t_out > t_) {
    const int flag = CVodeSetStopTime(impl_->mem, t_out);
    if (flag < 0) throw SolverError("CVodeSetStopTime failed with " + cvode_flag_name(flag));
  }
  advance_to(t_out);
}

void CvodeIntegrator::set_stop_time(double t_stop) {
  if (!(t_stop > t_)) throw SolverError("set_stop_time(" + message_number(t_stop) + "): must be beyond " + message_number(t_));
  const int flag = CVodeSetStopTime(impl_->mem, t_stop);
  if (flag < 0) throw SolverError("CVodeSetStopTime failed with " + cvode_flag_name(flag));
}

void CvodeIntegrator::advance_to(double t_out) {
  Impl& m = *impl_;
  if (!(t_out > t_)) {
    throw SolverError("advance_to(" + message_number(t_out) + "): time must increase beyond " + message_number(t_));
  }
  sunrealtype t_reached = t_;
  const int flag = CVode(m.mem, t_out, m.y, &t_reached, CV_NORMAL);
  if (flag >= 0) {
    t_ = t_reached;
    return;
  }
  sunrealtype t_cur = t_reached;
  sunrealtype h_last = 0.0;
  CVodeGetCurrentTime(m.mem, &t_cur);
  CVodeGetLastStep(m.mem, &h_last);
  std::string message = "CVode failed with " + cvode_flag_name(flag) + " at t = " + message_number(t_cur) +
                        " s (last step size " + message_number(h_last) + " s)";
  if (m.callback_error) {
    try {
      std::rethrow_exception(m.callback_error);
    } catch (const std::exception& e) {
      message += ": the model failed: " + std::string(e.what());
    } catch (...) {
      message += ": the model failed";
    }
  } else if (!m.last_message.empty()) {
    message += ": " + m.last_message;
  }
  throw SolverError(message);
}

CvodeStats CvodeIntegrator::stats() const {
  void* mem = impl_->mem;
  CvodeStats s;
  check(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps");
  check(CVodeGetNumRhsEvals(mem, &s.rhs_evals), "CVodeGetNumRhsEvals");
  check(CVodeGetNumJacEvals(mem, &s.jac_evals), "CVodeGetNumJacEvals");
  check(CVodeGetNumLinSolvSetups(mem, &s.lin_setups), "CVodeGetNumLinSolvSetups");
  check(CVodeGetNumErrTestFails(mem, &s.error_test_failures), "CVodeGetNumErrTestFails");
  check(CVodeGetNumNonlinSolvIters(mem, &s.nonlinear_iterations), "CVodeGetNumNonlinSolvIters");
  check(CVodeGetNumNonlinSolvConvFails(mem, &s.nonlinear_conv_failures),
        "CVodeGetNumNonlinSolvConvFails");
  check(CVodeGetLastOrder(mem, &s.last_order), "CVodeGetLastOrder");
  sunrealtype h = 0.0;
  check(CVodeGetLastStep(mem, &h), "CVodeGetLastStep");
  s.last_step = h;
  return s;
}

}  // namespace cablelash
