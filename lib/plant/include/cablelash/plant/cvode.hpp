#pragma once
// SUNDIALS CVODE (BDF, Newton, banded direct linear solver) behind one RAII class.
//
// The integrator owns everything CVODE needs (context, state vector, band matrix, linear
// solver, solver memory) and frees it in reverse order. The model is an OdeSystem: a
// right-hand side and an analytic Jacobian written into a JacobianSink, so the same code
// fills CVODE's band matrix, a dense matrix for the finite-difference test, and the
// recorder that measures the bandwidth. Every CVODE flag is checked; a failure becomes a
// SolverError naming the call, the flag (CV_TOO_MUCH_WORK, CV_CONV_FAILURE, ...), the time
// reached and the last step size.
#include <cstddef>
#include <exception>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cablelash/core/fields.hpp"

namespace cablelash {

/// Receives Jacobian entries d f_row / d y_col. Entries for the same (row, col) add up;
/// an entry may be added with value 0 (it still marks the structure).
class JacobianSink {
 public:
  virtual ~JacobianSink() = default;
  virtual void add(std::size_t row, std::size_t col, double value) = 0;
};

/// Half-bandwidths of a banded Jacobian: entry (i, j) may be non-zero only for
/// -lower <= j - i <= upper.
struct Bandwidth {
  std::size_t upper = 0;  //!< [-] super-diagonals
  std::size_t lower = 0;  //!< [-] sub-diagonals
};

/// dy/dt = f(t, y) with an analytic Jacobian. Implementations may keep scratch buffers:
/// one object per concurrent integration.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  [[nodiscard]] virtual std::size_t size() const = 0;
  /// f(t, y) into ydot (both of size()). May throw; CVODE then stops with the message.
  virtual void rhs(double t, const double* y, double* ydot) const = 0;
  /// All entries of df/dy at (t, y), structural zeros included.
  virtual void jacobian(double t, const double* y, JacobianSink& sink) const = 0;
  /// The structural bandwidth of the Jacobian.
  [[nodiscard]] virtual Bandwidth bandwidth() const = 0;
  /// Typical magnitude of each state [state unit]: absolute tolerance = atol * scale.
  [[nodiscard]] virtual std::vector<double> state_scales() const = 0;
};

/// Solver settings; the keys of a scenario's "solver" object.
struct CvodeSettings {
  double rtol = 1e-6;           //!< [-] relative tolerance
  double atol = 1e-7;           //!< [-] absolute tolerance relative to each state's scale
  int max_order = 2;            //!< [-] maximum BDF order, 1..5 (2: A-stable)
  double max_step = 0.0;        //!< [s] largest step, 0: unlimited
  long max_steps = 1000000;     //!< [-] steps allowed between two output times, > 0
  bool stability_limit_detection = false;  //!< [-] CVodeSetStabLimDet (BDF order >= 3)
  // Newton / linear-solver tuning (0: SUNDIALS' default); why: docs/plant.md, "Solver tuning notes".
  long lsetup_frequency = 0;    //!< [-] CVodeSetLSetupFrequency: steps between setups (default 20)
  long jac_eval_frequency = 0;  //!< [-] CVodeSetJacEvalFrequency: steps between Jacobians (default 51)
  double nonlin_conv_coef = 0.01; //!< [-] CVodeSetNonlinConvCoef (SUNDIALS' default: 0.1)
  int max_nonlin_iters = 0;     //!< [-] CVodeSetMaxNonlinIters (default 3)

  /// The first bad field, named "<prefix>rtol" (rules: cvode_settings_fields()), or nothing.
  [[nodiscard]] CheckResult check(const std::string& prefix = "solver.") const;
  /// Throws check()'s problem as a FieldError naming the field and the value.
  void validate(const std::string& prefix = "solver.") const;
};

/// The field table of CvodeSettings (section "solver").
[[nodiscard]] const FieldTable<CvodeSettings>& cvode_settings_fields();

/// CVODE's counters at the end of (or during) a run.
struct CvodeStats {
  long steps = 0;                    //!< [-] internal steps taken
  long rhs_evals = 0;                //!< [-] right-hand-side evaluations (solver)
  long jac_evals = 0;                //!< [-] Jacobian evaluations
  long lin_setups = 0;               //!< [-] linear solver setups (factorizations)
  long error_test_failures = 0;      //!< [-] local error test failures
  long nonlinear_iterations = 0;     //!< [-] Newton iterations
  long nonlinear_conv_failures = 0;  //!< [-] Newton convergence failures
  int last_order = 0;                //!< [-] BDF order of the last step
  double last_step = 0.0;            //!< [s] size of the last step
};

/// Returns CVODE's name for a return flag ("CV_TOO_MUCH_WORK").
[[nodiscard]] std::string cvode_flag_name(int flag);

/// One CVODE integration of one OdeSystem. Not copyable, not movable (CVODE keeps a
/// pointer to it as user data). The system must outlive the integrator.
class CvodeIntegrator {
 public:
  CvodeIntegrator(const OdeSystem& system, double t0, std::span<const double> y0,
                  const CvodeSettings& settings);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;
  CvodeIntegrator(CvodeIntegrator&&) = delete;
  CvodeIntegrator& operator=(CvodeIntegrator&&) = delete;

  /// Integrates to `t_out` (> time()) and interpolates the state there. Throws SolverError
  /// naming the flag, the time reached and the last step size.
  void advance_to(double t_out);
  /// Same, but CVODE stops at `t_out` instead of stepping past it and interpolating: for
  /// a right-hand side whose input beyond t_out is not known yet (a loop that decides
  /// its next command from this state).
  void advance_exactly_to(double t_out);
  /// CVODE will not step past `t_stop` (> time()) until it has returned there: advance_to
  /// any time up to it interpolates as usual. (SUNDIALS keeps a stop time once reached:
  /// call again before integrating beyond it.)
  void set_stop_time(double t_stop);

  [[nodiscard]] double time() const noexcept { return t_; }
  /// The state at time().
  [[nodiscard]] std::span<const double> state() const noexcept;
  [[nodiscard]] CvodeStats stats() const;

 private:
  struct Impl;
  friend struct CvodeCallbacks;
  std::unique_ptr<Impl> impl_;
  double t_ = 0.0;
};

}  // namespace cablelash
