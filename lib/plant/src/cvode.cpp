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

#include "cablelash/core/error.hpp"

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

/// Band LU with partial pivoting on CVODE's own band matrix (its storage already holds the
/// fill-in: smu = upper + lower super-diagonals). SUNDIALS' SUNLinSol_Band does the same
/// algorithm, but the distribution's libsundials is built without optimization and its
/// band solve was 30 % of the run time (docs/plant.md); this one is compiled with ours.
struct BandLuContent {
  std::vector<sunindextype> pivots;
  sunindextype last_flag = 0;
};

BandLuContent& band_lu(SUNLinearSolver s) { return *static_cast<BandLuContent*>(s->content); }

/// Factors A in place (multipliers stored negated below the diagonal). Returns 0, or k + 1
/// when the pivot of column k is zero.
sunindextype band_factor(SUNMatrix a, sunindextype* p) noexcept {
  const sunindextype n = SM_COLUMNS_B(a);
  const sunindextype ml = SM_LBAND_B(a);
  const sunindextype smu = SM_SUBAND_B(a);
  realtype** cols = SM_COLS_B(a);
  for (sunindextype k = 0; k < n; ++k) {
    realtype* dk = cols[k] + smu;  // dk[i - k] = A(i, k)
    const sunindextype last_row = std::min(n - 1, k + ml);
    sunindextype l = k;
    realtype big = std::abs(dk[0]);
    for (sunindextype i = k + 1; i <= last_row; ++i) {
      if (std::abs(dk[i - k]) > big) {
        big = std::abs(dk[i - k]);
        l = i;
      }
    }
    p[k] = l;
    if (dk[l - k] == 0.0) return k + 1;
    if (l != k) std::swap(dk[l - k], dk[0]);
    const realtype scale = -1.0 / dk[0];
    for (sunindextype i = k + 1; i <= last_row; ++i) dk[i - k] *= scale;
    const sunindextype last_col = std::min(n - 1, k + smu);
    for (sunindextype j = k + 1; j <= last_col; ++j) {
      realtype* dj = cols[j] + smu;  // dj[i - j] = A(i, j)
      const realtype a_lj = dj[l - j];
      if (l != k) {
        dj[l - j] = dj[k - j];
        dj[k - j] = a_lj;
      }
      if (a_lj != 0.0) {
        for (sunindextype i = k + 1; i <= last_row; ++i) dj[i - j] += a_lj * dk[i - k];
      }
    }
  }
  return 0;
}

void band_solve(SUNMatrix a, const sunindextype* p, realtype* b) noexcept {
  const sunindextype n = SM_COLUMNS_B(a);
  const sunindextype ml = SM_LBAND_B(a);
  const sunindextype smu = SM_SUBAND_B(a);
  realtype** cols = SM_COLS_B(a);
  for (sunindextype k = 0; k < n - 1; ++k) {  // L y = P b
    const sunindextype l = p[k];
    const realtype mult = b[l];
    if (l != k) {
      b[l] = b[k];
      b[k] = mult;
    }
    const realtype* dk = cols[k] + smu;
    const sunindextype last_row = std::min(n - 1, k + ml);
    for (sunindextype i = k + 1; i <= last_row; ++i) b[i] += mult * dk[i - k];
  }
  for (sunindextype k = n - 1; k >= 0; --k) {  // U x = y
    const realtype* dk = cols[k] + smu;
    b[k] /= dk[0];
    const realtype mult = -b[k];
    for (sunindextype i = std::max<sunindextype>(0, k - smu); i < k; ++i) b[i] += mult * dk[i - k];
  }
}

extern "C" {
SUNLinearSolver_Type band_lu_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID band_lu_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int band_lu_initialize(SUNLinearSolver s) {
  band_lu(s).last_flag = 0;
  return SUNLS_SUCCESS;
}
int band_lu_setup(SUNLinearSolver s, SUNMatrix a) {
  BandLuContent& c = band_lu(s);
  c.pivots.resize(static_cast<std::size_t>(SM_COLUMNS_B(a)));
  c.last_flag = band_factor(a, c.pivots.data());
  return c.last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}
int band_lu_solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype) {
  N_VScale(1.0, b, x);
  band_solve(a, band_lu(s).pivots.data(), N_VGetArrayPointer(x));
  band_lu(s).last_flag = 0;
  return SUNLS_SUCCESS;
}
sunindextype band_lu_last_flag(SUNLinearSolver s) { return band_lu(s).last_flag; }
int band_lu_free(SUNLinearSolver s) {
  if (s == nullptr) return SUNLS_SUCCESS;
  delete static_cast<BandLuContent*>(s->content);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}
}

SUNLinearSolver make_band_lu(SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (s == nullptr) return nullptr;
  s->content = new BandLuContent;
  s->ops->gettype = band_lu_type;
  s->ops->getid = band_lu_id;
  s->ops->initialize = band_lu_initialize;
  s->ops->setup = band_lu_setup;
  s->ops->solve = band_lu_solve;
  s->ops->lastflag = band_lu_last_flag;
  s->ops->free = band_lu_free;
  return s;
}

// Optimized replacements for the serial N_Vector's arithmetic (same results up to the
// order of floating-point sums). Set on the state vector before CVodeInit; CVODE's
// clones copy the operation table, so every work vector uses them.
namespace fastvec {
inline realtype* d(N_Vector v) noexcept { return NV_DATA_S(v); }
inline sunindextype len(N_Vector v) noexcept { return NV_LENGTH_S(v); }

extern "C" {
void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const realtype* xd = d(x);
  const realtype* yd = d(y);
  realtype* zd = d(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
}
void constant(realtype c, N_Vector z) {
  realtype* zd = d(z);
  std::fill(zd, zd + len(z), c);
}
void prod(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = d(x)[i] * d(y)[i];
}
void divide(N_Vector x, N_Vector y, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = d(x)[i] / d(y)[i];
}
void scale(realtype c, N_Vector x, N_Vector z) {
  const realtype* xd = d(x);
  realtype* zd = d(z);
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}
void absolute(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = std::abs(d(x)[i]);
}
void inverse(N_Vector x, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = 1.0 / d(x)[i];
}
void add_const(N_Vector x, realtype b, N_Vector z) {
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) d(z)[i] = d(x)[i] + b;
}
realtype wsqrsum(N_Vector x, N_Vector w) {
  const realtype* xd = d(x);
  const realtype* wd = d(w);
  const sunindextype n = len(x);
  realtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const realtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}
realtype wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(wsqrsum(x, w) / static_cast<realtype>(len(x)));
}
realtype max_norm(N_Vector x) {
  realtype m = 0.0;
  const sunindextype n = len(x);
  for (sunindextype i = 0; i < n; ++i) m = std::max(m, std::abs(d(x)[i]));
  return m;
}
int linear_combination(int nv, realtype* c, N_Vector* x, N_Vector z) {
  realtype* zd = d(z);
  const sunindextype n = len(z);
  // z may alias x[0] (CVODE does z = z + sum c_i x_i that way).
  const realtype* x0 = d(x[0]);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
  for (int k = 1; k < nv; ++k) {
    const realtype* xk = d(x[k]);
    const realtype ck = c[k];
    for (sunindextype i = 0; i < n; ++i) zd[i] += ck * xk[i];
  }
  return 0;
}
int scale_add_multi(int nv, realtype* a, N_Vector x, N_Vector* y, N_Vector* z) {
  const realtype* xd = d(x);
  const sunindextype n = len(x);
  for (int k = 0; k < nv; ++k) {
    const realtype* yk = d(y[k]);
    realtype* zk = d(z[k]);
    const realtype ak = a[k];
    for (sunindextype i = 0; i < n; ++i) zk[i] = ak * xd[i] + yk[i];
  }
  return 0;
}
}

void install(N_Vector v) noexcept {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = constant;
  o->nvprod = prod;
  o->nvdiv = divide;
  o->nvscale = scale;
  o->nvabs = absolute;
  o->nvinv = inverse;
  o->nvaddconst = add_const;
  o->nvwsqrsumlocal = wsqrsum;
  o->nvwrmsnorm = wrms_norm;
  o->nvmaxnorm = max_norm;
  o->nvlinearcombination = linear_combination;
  o->nvscaleaddmulti = scale_add_multi;
}
}  // namespace fastvec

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
  fastvec::install(m.y);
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
  m.solver = check_ptr(make_band_lu(m.ctx), "band LU solver");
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
  // Stick-slip transitions of the friction law make CVODE retry steps more often than its
  // defaults (7 error-test, 10 convergence failures per step) allow; measured on laprotek.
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
