// The cable-conduit plant: right-hand side and analytic Jacobian (see cable_plant.hpp).
#include "cablelash/plant/cable_plant.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "cablelash/core/error.hpp"

namespace cablelash {

namespace {

/// softplus(x; e) = e ln(1 + exp(x / e)), written so neither branch overflows.
double softplus(double x, double e) noexcept {
  const double u = x / e;
  return u > 0.0 ? x + e * std::log1p(std::exp(-u)) : e * std::log1p(std::exp(u));
}

/// d softplus / dx: the logistic function of x / e.
double logistic(double x, double e) noexcept {
  const double u = x / e;
  if (u >= 0.0) return 1.0 / (1.0 + std::exp(-u));
  const double w = std::exp(u);
  return w / (1.0 + w);
}

/// Records the widest band the Jacobian writes: the bandwidth is measured, not derived by
/// hand, so a change to the equations cannot silently break the band solver.
class BandRecorder final : public JacobianSink {
 public:
  void add(std::size_t row, std::size_t col, double /*value*/) override {
    if (col > row) bw.upper = std::max(bw.upper, col - row);
    if (row > col) bw.lower = std::max(bw.lower, row - col);
  }
  Bandwidth bw;
};

constexpr double kSign[2] = {1.0, -1.0};  // cable A moves with the motor, B against it

}  // namespace

FrictionLaw parse_friction_law(const std::string& name, const std::string& where) {
  if (name == "smooth_coulomb") return FrictionLaw::smooth_coulomb;
  if (name == "lugre") return FrictionLaw::lugre;
  throw FieldError(Problem{where, "\"" + name + "\"", "must be \"smooth_coulomb\" or \"lugre\""});
}

std::string to_string(FrictionLaw law) {
  return law == FrictionLaw::lugre ? "lugre" : "smooth_coulomb";
}

const FieldTable<CablePlantParams>& cable_plant_fields() {
  using P = CablePlantParams;
  const Rule pos = Rule::above(0), nonneg = Rule::at_least(0);
  static const FieldTable<P> table{
      "plant",
      {
          {"J_m", &P::J_m, "kg m^2", pos, "motor (gearhead shaft) inertia"},
          {"b_m", &P::b_m, "N m s/rad", nonneg, "motor viscous damping"},
          {"r_m", &P::r_m, "m", pos, "motor pulley radius"},
          {"tau_max", &P::tau_max, "N m", pos, "motor torque limit"},
          {"Kp", &P::Kp, "N m/rad", nonneg, "PID proportional gain"},
          {"Ki", &P::Ki, "N m/(rad s)", nonneg, "PID integral gain"},
          {"Kd", &P::Kd, "N m s/rad", nonneg, "PID derivative gain"},
          {"J_o", &P::J_o, "kg m^2", pos, "output pulley inertia"},
          {"b_o", &P::b_o, "N m s/rad", nonneg, "output viscous damping"},
          {"r_o", &P::r_o, "m", pos, "output pulley radius"},
          {"k_L", &P::k_L, "N m/rad", nonneg, "torsional load spring on the output"},
          {"L", &P::L, "m", pos, "cable length"},
          {"EA", &P::EA, "N", pos, "axial rigidity of one cable"},
          {"rho", &P::rho, "kg/m", pos, "cable linear density"},
          {"zeta_c", &P::zeta_c, "-", nonneg, "damping ratio of one element"},
          {"T0", &P::T0, "N", nonneg, "pretension"},
          {"N", &P::N, "-", Rule::integers(2, 10000), "elements per cable"},
          {"Phi", &P::Phi, "rad", nonneg, "total wrap angle of the conduit"},
          {"mu", &P::mu, "-", nonneg, "cable/conduit friction coefficient"},
          {"v_s", &P::v_s, "m/s", pos, "velocity scale of the smoothed Coulomb law (and LuGre's smoothing of |v|)"},
          {"eps_T", &P::eps_T, "N", pos, "softplus width of the tension floor"},
          {"visco_alpha", &P::visco_alpha, "-", nonneg, "Maxwell-arm stiffness / k_e (0: elastic)"},
          {"visco_tau", &P::visco_tau, "s", nonneg, "Maxwell-arm time constant (0: elastic)"},
          {"friction", TextMember<P>{[](const P& p) { return to_string(p.friction); },
                                     [](P& p, const std::string& text) -> CheckResult {
                                       if (text == "smooth_coulomb") p.friction = FrictionLaw::smooth_coulomb;
                                       else if (text == "lugre") p.friction = FrictionLaw::lugre;
                                       else return Problem{"friction", "\"" + text + "\"",
                                                           "must be \"smooth_coulomb\" or \"lugre\""};
                                       return std::nullopt;
                                     },
                                     "smooth_coulomb, lugre"},
           "-", Rule::any(), "friction law of the cable in the conduit"},
          {"lugre_z0", &P::lugre_z0, "m", pos, "LuGre bristle deflection at steady sliding"},
          {"lugre_tau", &P::lugre_tau, "s", nonneg, "LuGre bristle damping time (sigma1 = sigma0 lugre_tau)"},
      }};
  return table;
}

CheckResult CablePlantParams::check(const std::string& prefix) const {
  if (auto p = check_fields(*this, cable_plant_fields(), prefix)) return p;
  if ((visco_alpha > 0.0) != (visco_tau > 0.0))
    return number_problem(prefix + (visco_alpha > 0.0 ? "visco_tau" : "visco_alpha"),
                          visco_alpha > 0.0 ? visco_tau : visco_alpha,
                          "must be > 0 when the other viscoelastic parameter is (both 0: elastic)");
  return std::nullopt;
}

void CablePlantParams::validate(const std::string& prefix) const { throw_if(check(prefix)); }

CablePlant::CablePlant(const CablePlantParams& params, MotorCommandFn command)
    : p_(params), command_(std::move(command)) {
  p_.validate();
  if (!command_.value) command_.value = [](double) { return 0.0; };
  if (!command_.rate) command_.rate = [](double) { return 0.0; };
  lugre_ = p_.friction == FrictionLaw::lugre;
  visco_ = p_.viscoelastic();
  N_ = static_cast<std::size_t>(p_.N);
  block_ = 4 + (lugre_ ? 2 : 0) + (visco_ ? 2 : 0);
  // Motor block, N-1 node blocks, the output block (with element N's Maxwell forces).
  size_ = 3 + (N_ - 1) * block_ + (visco_ ? 2 : 0) + 2;
  const double n = static_cast<double>(p_.N);
  k_e_ = p_.EA * n / p_.L;
  m_n_ = p_.rho * p_.L / (n - 1.0);
  c_e_ = 2.0 * p_.zeta_c * std::sqrt(k_e_ * m_n_);
  dphi_ = p_.Phi / (n - 1.0);
  T0_inf_ = visco_ ? p_.T0 / (1.0 + p_.visco_alpha) : p_.T0;
  T_.assign(2 * N_, 0.0);
  dT_.assign(2 * N_, 0.0);
  stretch_rate_.assign(2 * N_, 0.0);

  BandRecorder recorder;
  const std::vector<double> y0 = initial_state();
  jacobian(0.0, y0.data(), recorder);
  bandwidth_ = recorder.bw;
}

std::vector<double> CablePlant::initial_state() const {
  std::vector<double> y(size_, 0.0);
  if (visco_) {
    for (std::size_t j = 1; j <= N_; ++j) {
      for (int c = 0; c < 2; ++c) y[maxwell_index(j, c)] = p_.T0 - T0_inf_;
    }
  }
  return y;
}

std::vector<double> CablePlant::state_scales() const {
  // Angles and rates on 1 rad, cable positions on the pulley radius (1 rad of pulley),
  // cable velocities on 1 m/s, forces on the pretension, bristles on their sliding
  // deflection. With atol = 1e-7 the velocity tolerance is v_s / 100 at v_s = 1e-5 m/s:
  // tighter (r_m per second) tripled the steps for no change in the angles; looser (v_s /
  // 10) lets Newton wander across the tanh and costs 50x more.
  std::vector<double> s(size_, 1.0);
  for (std::size_t i = 1; i < N_; ++i) {
    for (int c = 0; c < 2; ++c) {
      s[node_index(i, c, 0)] = p_.r_m;
      s[node_index(i, c, 1)] = 1.0;
      if (lugre_) s[bristle_index(i, c)] = p_.lugre_z0;
    }
  }
  if (visco_) {
    for (std::size_t j = 1; j <= N_; ++j) {
      for (int c = 0; c < 2; ++c) s[maxwell_index(j, c)] = std::max(p_.T0, 1.0);
    }
  }
  return s;
}

CablePlant::Endpoint CablePlant::endpoint(std::size_t node, int cable) const noexcept {
  const double sign = kSign[cable];
  if (node == 0) return {kMotorAngle, kMotorRate, sign * p_.r_m};
  if (node == N_) return {output_angle_index(), output_rate_index(), sign * p_.r_o};
  return {node_index(node, cable, 0), node_index(node, cable, 1), 1.0};
}

void CablePlant::tensions(const double* y) const {
  for (std::size_t j = 1; j <= N_; ++j) {
    for (int c = 0; c < 2; ++c) {
      const Endpoint a = endpoint(j - 1, c);
      const Endpoint b = endpoint(j, c);
      const double stretch = a.gain * y[a.ix] - b.gain * y[b.ix];
      const double rate = a.gain * y[a.iv] - b.gain * y[b.iv];
      double pre = T0_inf_ + k_e_ * stretch + c_e_ * rate;
      if (visco_) pre += y[maxwell_index(j, c)];
      const std::size_t k = 2 * (j - 1) + static_cast<std::size_t>(c);
      T_[k] = softplus(pre, p_.eps_T);
      dT_[k] = logistic(pre, p_.eps_T);
      stretch_rate_[k] = rate;
    }
  }
}

double CablePlant::motor_torque(double t, const double* y, double* d_theta, double* d_omega,
                                double* d_integral) const {
  const double e = command_.value(t) - y[kMotorAngle];
  const double u = p_.Kp * e + p_.Ki * y[kIntegral] + p_.Kd * (command_.rate(t) - y[kMotorRate]);
  const bool saturated = std::abs(u) >= p_.tau_max;
  if (d_theta != nullptr) {
    *d_theta = saturated ? 0.0 : -p_.Kp;
    *d_omega = saturated ? 0.0 : -p_.Kd;
    *d_integral = saturated ? 0.0 : p_.Ki;
  }
  return std::clamp(u, -p_.tau_max, p_.tau_max);
}

void CablePlant::rhs(double t, const double* y, double* ydot) const {
  tensions(y);
  auto T = [&](std::size_t j, int c) { return T_[2 * (j - 1) + static_cast<std::size_t>(c)]; };

  // Motor and its PID integrator.
  const double tau = motor_torque(t, y, nullptr, nullptr, nullptr);
  ydot[kMotorAngle] = y[kMotorRate];
  ydot[kIntegral] = command_.value(t) - y[kMotorAngle];
  ydot[kMotorRate] =
      (tau - p_.b_m * y[kMotorRate] - p_.r_m * (T(1, 0) - T(1, 1))) / p_.J_m;

  // Interior nodes: tension difference against capstan friction.
  for (std::size_t i = 1; i < N_; ++i) {
    for (int c = 0; c < 2; ++c) {
      const std::size_t ix = node_index(i, c, 0);
      const std::size_t iv = ix + 1;
      const double v = y[iv];
      const double normal = 0.5 * (T(i, c) + T(i + 1, c)) * dphi_;
      double friction = 0.0;
      if (lugre_) {
        const std::size_t iz = bristle_index(i, c);
        const double z = y[iz];
        const double a = std::sqrt(v * v + p_.v_s * p_.v_s) - p_.v_s;  // smooth |v|
        const double zdot = v - a * z / p_.lugre_z0;
        friction = p_.mu * normal / p_.lugre_z0 * (z + p_.lugre_tau * zdot);
        ydot[iz] = zdot;
      } else {
        friction = p_.mu * normal * std::tanh(v / p_.v_s);
      }
      ydot[ix] = v;
      ydot[iv] = (T(i, c) - T(i + 1, c) - friction) / m_n_;
    }
  }

  // Maxwell arms of the standard linear solid.
  if (visco_) {
    for (std::size_t j = 1; j <= N_; ++j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t is = maxwell_index(j, c);
        ydot[is] = p_.visco_alpha * k_e_ * stretch_rate_[2 * (j - 1) + static_cast<std::size_t>(c)] -
                   y[is] / p_.visco_tau;
      }
    }
  }

  // Output pulley with its load spring.
  const std::size_t io = output_angle_index();
  ydot[io] = y[io + 1];
  ydot[io + 1] = (p_.r_o * (T(N_, 0) - T(N_, 1)) - p_.b_o * y[io + 1] - p_.k_L * y[io]) / p_.J_o;
}

void CablePlant::jacobian(double t, const double* y, JacobianSink& sink) const {
  tensions(y);
  auto T = [&](std::size_t j, int c) { return T_[2 * (j - 1) + static_cast<std::size_t>(c)]; };
  // Adds factor * dT(j, c)/dy to `row`.
  auto add_tension = [&](std::size_t row, std::size_t j, int c, double factor) {
    const Endpoint a = endpoint(j - 1, c);
    const Endpoint b = endpoint(j, c);
    const double d = factor * dT_[2 * (j - 1) + static_cast<std::size_t>(c)];
    sink.add(row, a.ix, d * k_e_ * a.gain);
    sink.add(row, a.iv, d * c_e_ * a.gain);
    sink.add(row, b.ix, -d * k_e_ * b.gain);
    sink.add(row, b.iv, -d * c_e_ * b.gain);
    if (visco_) sink.add(row, maxwell_index(j, c), d);
  };

  // Motor.
  double dtau_theta = 0.0, dtau_omega = 0.0, dtau_integral = 0.0;
  (void)motor_torque(t, y, &dtau_theta, &dtau_omega, &dtau_integral);
  sink.add(kMotorAngle, kMotorRate, 1.0);
  sink.add(kIntegral, kMotorAngle, -1.0);
  sink.add(kMotorRate, kMotorAngle, dtau_theta / p_.J_m);
  sink.add(kMotorRate, kMotorRate, (dtau_omega - p_.b_m) / p_.J_m);
  sink.add(kMotorRate, kIntegral, dtau_integral / p_.J_m);
  add_tension(kMotorRate, 1, 0, -p_.r_m / p_.J_m);
  add_tension(kMotorRate, 1, 1, p_.r_m / p_.J_m);

  // Interior nodes.
  for (std::size_t i = 1; i < N_; ++i) {
    for (int c = 0; c < 2; ++c) {
      const std::size_t ix = node_index(i, c, 0);
      const std::size_t iv = ix + 1;
      const double v = y[iv];
      const double normal = 0.5 * (T(i, c) + T(i + 1, c)) * dphi_;
      double dF_dnormal = 0.0, dF_dv = 0.0;
      if (lugre_) {
        const std::size_t iz = bristle_index(i, c);
        const double z = y[iz];
        const double root = std::sqrt(v * v + p_.v_s * p_.v_s);
        const double a = root - p_.v_s;
        const double da = v / root;
        const double zdot = v - a * z / p_.lugre_z0;
        const double dzdot_dv = 1.0 - da * z / p_.lugre_z0;
        const double dzdot_dz = -a / p_.lugre_z0;
        const double s0 = p_.mu * normal / p_.lugre_z0;
        dF_dnormal = p_.mu / p_.lugre_z0 * (z + p_.lugre_tau * zdot);
        dF_dv = s0 * p_.lugre_tau * dzdot_dv;
        const double dF_dz = s0 * (1.0 + p_.lugre_tau * dzdot_dz);
        sink.add(iz, iv, dzdot_dv);
        sink.add(iz, iz, dzdot_dz);
        sink.add(iv, iz, -dF_dz / m_n_);
      } else {
        const double th = std::tanh(v / p_.v_s);
        dF_dnormal = p_.mu * th;
        dF_dv = p_.mu * normal * (1.0 - th * th) / p_.v_s;
      }
      const double dF_dT = 0.5 * dphi_ * dF_dnormal;  // N = (T_i + T_i+1) dphi / 2
      sink.add(ix, iv, 1.0);
      add_tension(iv, i, c, (1.0 - dF_dT) / m_n_);
      add_tension(iv, i + 1, c, (-1.0 - dF_dT) / m_n_);
      sink.add(iv, iv, -dF_dv / m_n_);
    }
  }

  // Maxwell arms: d/dt σ = α k_e δ' - σ / τ, δ' = a.gain v_a - b.gain v_b.
  if (visco_) {
    for (std::size_t j = 1; j <= N_; ++j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t is = maxwell_index(j, c);
        const Endpoint a = endpoint(j - 1, c);
        const Endpoint b = endpoint(j, c);
        const double g = p_.visco_alpha * k_e_;
        sink.add(is, a.iv, g * a.gain);
        sink.add(is, b.iv, -g * b.gain);
        sink.add(is, is, -1.0 / p_.visco_tau);
      }
    }
  }

  // Output.
  const std::size_t io = output_angle_index();
  sink.add(io, io + 1, 1.0);
  sink.add(io + 1, io, -p_.k_L / p_.J_o);
  sink.add(io + 1, io + 1, -p_.b_o / p_.J_o);
  add_tension(io + 1, N_, 0, p_.r_o / p_.J_o);
  add_tension(io + 1, N_, 1, -p_.r_o / p_.J_o);
}

PlantOutputs CablePlant::outputs(double t, const double* y) const {
  tensions(y);
  PlantOutputs out;
  out.tension_A_motor = T_[0];
  out.tension_B_motor = T_[1];
  out.tension_A_output = T_[2 * (N_ - 1)];
  out.tension_B_output = T_[2 * (N_ - 1) + 1];
  out.motor_torque = motor_torque(t, y, nullptr, nullptr, nullptr);
  return out;
}

double CablePlant::mechanical_energy(const double* y) const {
  const std::size_t io = output_angle_index();
  double e = 0.5 * p_.J_m * y[kMotorRate] * y[kMotorRate] +
             0.5 * p_.J_o * y[io + 1] * y[io + 1] + 0.5 * p_.k_L * y[io] * y[io];
  for (std::size_t i = 1; i < N_; ++i) {
    for (int c = 0; c < 2; ++c) {
      const double v = y[node_index(i, c, 1)];
      e += 0.5 * m_n_ * v * v;
    }
  }
  // Far above the tension floor T = T0 + k_e δ, whose potential is T0 δ + k_e δ² / 2.
  for (std::size_t j = 1; j <= N_; ++j) {
    for (int c = 0; c < 2; ++c) {
      const Endpoint a = endpoint(j - 1, c);
      const Endpoint b = endpoint(j, c);
      const double stretch = a.gain * y[a.ix] - b.gain * y[b.ix];
      e += T0_inf_ * stretch + 0.5 * k_e_ * stretch * stretch;
    }
  }
  return e;
}

}  // namespace cablelash
