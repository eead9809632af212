#pragma once
// The pull-pull cable-conduit plant of docs/plant.md (design note "cable-plant"): two
// lumped cables of N elements in a curved conduit with capstan friction, a PID motor with
// a torque limit, and an output pulley with an optional spring load. SI units throughout.
//
// State ordering (so the Jacobian is banded with a bandwidth independent of N):
//   [θm, ωm, I]                                    motor block (the PID uses only these)
//   node i = 1..N-1: [xA, vA, xB, vB, (zA, zB), (σA_i, σB_i)]   (z: LuGre, σ: visco)
//   end: [(σA_N, σB_N), θo, ωo]                    output block
// Element j joins node j-1 and node j; its Maxwell force σ_j sits in node j's block, so
// each row touches only its own block and its neighbours'.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "cablelash/core/fields.hpp"
#include "cablelash/plant/cvode.hpp"

namespace cablelash {

/// The friction law of the cable in the conduit.
enum class FrictionLaw {
  smooth_coulomb,  ///< F = μ N tanh(v / v_s): sticks only as well as v_s is small (creeps)
  lugre,           ///< bristle state z per node: sticks without creeping
};

/// "smooth_coulomb" / "lugre" <-> FrictionLaw. Parsing throws DataError.
[[nodiscard]] FrictionLaw parse_friction_law(const std::string& name, const std::string& where);
[[nodiscard]] std::string to_string(FrictionLaw law);

/// Plant parameters; the keys of a scenario's "plant" object (names of the design note).
struct CablePlantParams {
  double J_m = 2e-5;      //!< [kg m^2] motor (gearhead shaft) inertia, > 0
  double b_m = 1e-4;      //!< [N m s/rad] motor viscous damping, >= 0
  double r_m = 0.01;      //!< [m] motor pulley radius, > 0
  double tau_max = 0.4;   //!< [N m] motor torque limit, > 0
  double Kp = 30.0;       //!< [N m/rad] PID proportional gain, >= 0
  double Ki = 300.0;      //!< [N m/(rad s)] PID integral gain, >= 0
  double Kd = 0.05;       //!< [N m s/rad] PID derivative gain, >= 0
  double J_o = 5e-5;      //!< [kg m^2] output pulley inertia, > 0
  double b_o = 2e-4;      //!< [N m s/rad] output viscous damping, >= 0
  double r_o = 0.01;      //!< [m] output pulley radius, > 0
  double k_L = 0.0;       //!< [N m/rad] torsional load spring on the output, >= 0
  double L = 1.25;        //!< [m] cable length, > 0
  double EA = 2.6e4;      //!< [N] axial rigidity of one cable, > 0
  double rho = 2.1e-3;    //!< [kg/m] cable linear density, > 0
  double zeta_c = 0.05;   //!< [-] damping ratio of one element, >= 0
  double T0 = 20.0;       //!< [N] pretension, >= 0
  int N = 10;             //!< [-] elements per cable, 2..10000
  double Phi = 3.0 * 3.14159265358979323846;  //!< [rad] total wrap angle of the conduit, >= 0
  double mu = 0.1;        //!< [-] cable/conduit friction coefficient, >= 0
  double v_s = 1e-5;      //!< [m/s] velocity scale of the smoothed Coulomb law (and LuGre's
                          //!<       smoothing of |v|), > 0
  double eps_T = 0.05;    //!< [N] softplus width of the tension floor, > 0
  double visco_alpha = 0.0;  //!< [-] Maxwell-arm stiffness / k_e, >= 0 (0: elastic)
  double visco_tau = 0.0;    //!< [s] Maxwell-arm time constant, >= 0 (0: elastic)
  FrictionLaw friction = FrictionLaw::smooth_coulomb;  //!< [-] friction law
  double lugre_z0 = 2e-5;    //!< [m] LuGre bristle deflection at steady sliding, > 0 (calibrated: docs/plant.md)
  double lugre_tau = 2e-4;   //!< [s] LuGre bristle damping time (σ1 = σ0 lugre_tau), >= 0 (overdamped bristles)

  /// The first bad field, named "<prefix>mu" (rules: cable_plant_fields()), or nothing.
  [[nodiscard]] CheckResult check(const std::string& prefix = "plant.") const;
  /// Throws check()'s problem as a FieldError: "plant.mu: must be >= 0, got -0.1".
  void validate(const std::string& prefix = "plant.") const;

  /// Whether the Maxwell arms are on (visco_alpha > 0 and visco_tau > 0).
  [[nodiscard]] bool viscoelastic() const noexcept { return visco_alpha > 0.0 && visco_tau > 0.0; }
};

/// The field table of CablePlantParams (section "plant"): JSON keys, units, rules, docs.
[[nodiscard]] const FieldTable<CablePlantParams>& cable_plant_fields();

/// The motor's position command θc(t) [rad] and its rate [rad/s].
struct MotorCommandFn {
  std::function<double(double)> value;  //!< [rad] of t [s]
  std::function<double(double)> rate;   //!< [rad/s] of t [s]
};

/// Outputs that are not states: tensions at the cable ends and the motor torque.
struct PlantOutputs {
  double tension_A_motor = 0.0;   //!< [N] element 1 of cable A
  double tension_A_output = 0.0;  //!< [N] element N of cable A
  double tension_B_motor = 0.0;   //!< [N]
  double tension_B_output = 0.0;  //!< [N]
  double motor_torque = 0.0;      //!< [N m] after the torque limit
};

/// The plant as an OdeSystem for CVODE. Holds scratch buffers: one object per concurrent
/// integration (they are cheap to build).
class CablePlant final : public OdeSystem {
 public:
  /// Validates `params`. `command` may be empty functions (zero command).
  CablePlant(const CablePlantParams& params, MotorCommandFn command);

  [[nodiscard]] std::size_t size() const override { return size_; }
  void rhs(double t, const double* y, double* ydot) const override;
  void jacobian(double t, const double* y, JacobianSink& sink) const override;
  [[nodiscard]] Bandwidth bandwidth() const override { return bandwidth_; }
  [[nodiscard]] std::vector<double> state_scales() const override;

  /// The design note's initial state: everything at rest, cables at pretension.
  [[nodiscard]] std::vector<double> initial_state() const;

  // Indices of the named states in y.
  static constexpr std::size_t kMotorAngle = 0;
  static constexpr std::size_t kMotorRate = 1;
  static constexpr std::size_t kIntegral = 2;
  [[nodiscard]] std::size_t output_angle_index() const noexcept { return size_ - 2; }
  [[nodiscard]] std::size_t output_rate_index() const noexcept { return size_ - 1; }
  /// Index of x (field 0), v (1) of cable c (0: A, 1: B) at interior node i (1..N-1).
  [[nodiscard]] std::size_t node_index(std::size_t i, int cable, int field) const noexcept {
    return 3 + (i - 1) * block_ + static_cast<std::size_t>(2 * cable + field);
  }
  /// Index of LuGre's z of cable c at node i (only with FrictionLaw::lugre).
  [[nodiscard]] std::size_t bristle_index(std::size_t i, int cable) const noexcept {
    return 3 + (i - 1) * block_ + 4 + static_cast<std::size_t>(cable);
  }
  /// Index of the Maxwell force of cable c in element j (1..N) (only when viscoelastic).
  [[nodiscard]] std::size_t maxwell_index(std::size_t j, int cable) const noexcept {
    const auto c = static_cast<std::size_t>(cable);
    return j < N_ ? 3 + (j - 1) * block_ + block_ - 2 + c : 3 + (N_ - 1) * block_ + c;
  }

  /// Tensions at the cable ends and motor torque at (t, y).
  [[nodiscard]] PlantOutputs outputs(double t, const double* y) const;

  /// Mechanical energy (kinetic + elastic energy of the tension law with eps_T -> 0 and
  /// no Maxwell arms + load spring) [J]; conserved when μ = 0 and nothing damps or drives.
  [[nodiscard]] double mechanical_energy(const double* y) const;

  [[nodiscard]] const CablePlantParams& params() const noexcept { return p_; }

 private:
  struct Endpoint {
    std::size_t ix, iv;  // indices of position and velocity in y
    double gain;         // x = gain * y[ix]
  };
  [[nodiscard]] Endpoint endpoint(std::size_t node, int cable) const noexcept;
  void tensions(const double* y) const;  // fills T_, dT_ (and stretch rates)
  [[nodiscard]] double motor_torque(double t, const double* y, double* d_theta, double* d_omega,
                                    double* d_integral) const;

  CablePlantParams p_;
  MotorCommandFn command_;
  bool lugre_ = false;
  bool visco_ = false;
  std::size_t N_ = 0;
  std::size_t block_ = 0;
  std::size_t size_ = 0;
  Bandwidth bandwidth_;
  double k_e_ = 0.0, m_n_ = 0.0, c_e_ = 0.0, dphi_ = 0.0, T0_inf_ = 0.0;
  // Scratch, per element j = 1..N (index j-1) and cable c (index 2(j-1)+c).
  mutable std::vector<double> T_, dT_, stretch_rate_;
};

}  // namespace cablelash
