#pragma once
// The adaptive loop's estimators (internal to lib/eval): the encoders as simulate reads
// them, RLS on a backlash's (m, c_r, c_l) or a PI's (w, g, d), and the guard on what is
// offered to the inverse.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "cablelash/eval/adaptive.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/identify/rls.hpp"
#include "adaptive_parts.hpp"

namespace cablelash::adaptive_detail {

/// θ = (w_1..w_K, g, d) of a PI.
inline std::vector<double> theta_of_pi(const PiParams& p) {
  std::vector<double> th = p.weights;
  th.push_back(p.linear_gain);
  th.push_back(p.offset);
  return th;
}

/// The encoder model of simulate.cpp: noise, then the nearest step of the resolution [deg].
class Encoders {
 public:
  explicit Encoders(const SensorSettings& s) : s_(s), rng_(s.seed) {}
  double read(double angle_rad, double resolution_deg) {
    double deg = angle_rad * kDeg;
    if (s_.noise_std_deg > 0.0) {
      std::normal_distribution<double> noise(0.0, s_.noise_std_deg);
      deg += noise(rng_);
    }
    if (resolution_deg > 0.0) deg = resolution_deg * std::round(deg / resolution_deg);
    return deg;
  }

 private:
  SensorSettings s_;
  std::mt19937_64 rng_;
};

inline double quantile(std::vector<double> x, double q) {
  if (x.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(x.size() - 1));
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
  return x[k];
}

/// The estimator and its guard.
class Estimator {
 public:
  Estimator(const AdaptiveOptions& o, const EvaluationSetup& s, AdaptiveStats& stats)
      : o_(o), stats_(stats), used_(o.initial),
        rls_(theta_of(o.initial).data(), o.initial_covariance, o.forgetting, 3.0 * o.initial_covariance),
        window_s_(window(s)), detector_(window_s_, threshold(s, window_s_), 0.5 * window_s_) {
    if (o.initial_pi) {
      pi_used_.emplace(*o.initial_pi);
      const std::vector<double> th0 = theta_of_pi(*o.initial_pi);
      pi_rls_.emplace(th0, o.initial_covariance, o.forgetting, static_cast<double>(th0.size()) * o.initial_covariance);
      pi_phi_.reserve(s.t.size() * th0.size());
      pi_accepted_theta_ = th0;
      // A rate PI: its plays' thresholds grow with the measured position's rate (its rate
      // numbers kept); the output stays linear in (w, g, d) given the plays.
      if (s.inverse_rate_pi) {
        RatePiParams r = *s.inverse_rate_pi;
        r.pi = *o.initial_pi;
        rate_plays_.emplace(r, sample_period_s(s));
      }
    }
    stats_.window_s = window_s_;
    stats_.threshold = threshold(s, window_s_);
    stats_.delay_s = detector_.delay();
    motor_.reserve(s.t.size());
    output_.reserve(s.t.size());
    detector_.reserve(s.t.size());
  }

  /// Feeds the encoder readings of one sample [deg].
  void push(double t, double motor_deg, double output_deg) {
    motor_.push_back(motor_deg);
    output_.push_back(output_deg);
    if (pi_used_) {
      // The PI's regression holds at every sample (the plays carry the memory), and its
      // weights show only where the plays differ: in the slow stretch after a reversal,
      // which the moving detector calls still. So every sample updates; the labels only
      // count the motion each way (the warm-up).
      push_plays(motor_deg, output_deg);
      update_pi(motor_.size() - 1);
    }
    const std::size_t fresh = detector_.push(t, output_deg);
    const std::vector<Motion>& labels = detector_.labels();
    for (std::size_t j = labels.size() - fresh; j < labels.size(); ++j) {
      if (labels[j] == Motion::still) continue;
      const bool up = labels[j] == Motion::up;
      if (pi_used_) {
        ++(up ? stats_.moving_up : stats_.moving_down);
        continue;
      }
      const double phi[3] = {motor_[j], up ? 1.0 : 0.0, up ? 0.0 : 1.0};
      const double* th = rls_.theta();
      const double e = output_[j] - (th[0] * phi[0] + th[1] * phi[1] + th[2] * phi[2]);
      rls_.update(phi, output_[j]);
      // Residual variance with the same fading memory (for the ±2σ only).
      weight_ = o_.forgetting * weight_ + (1.0 - o_.forgetting);
      residual2_ = o_.forgetting * residual2_ + (1.0 - o_.forgetting) * e * e;
      ++stats_.rls_updates;
      ++(up ? stats_.moving_up : stats_.moving_down);
    }
  }

  /// Offers the RLS estimate to the inverse at time t; returns the row.
  EstimateRow offer(double t) {
    if (pi_used_) return offer_pi(t);
    ++stats_.offered;
    EstimateRow row;
    row.t = t;
    const double* th = rls_.theta();
    row.rls = {th[0], th[0] != 0.0 ? -th[1] / th[0] : kNaN, th[0] != 0.0 ? -th[2] / th[0] : kNaN};
    row.covariance_trace = rls_.trace();
    row.m_2sigma = row.c_r_2sigma = row.c_l_2sigma = kNaN;
    if (weight_ > 0.0 && th[0] != 0.0) {
      const double variance = residual2_ / weight_;
      double C[9];
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) C[3 * i + j] = variance * rls_.covariance(i, j);
      const ParamErrors e = param_errors_from_theta_covariance(th, C);
      row.m_2sigma = 2.0 * e.m;
      row.c_r_2sigma = 2.0 * e.c_r;
      row.c_l_2sigma = 2.0 * e.c_l;
    }
    row.event = judge(t, row.rls);
    if (row.event == "accepted") {
      used_ = row.rls;
      accepted_at_ = t;
      ++stats_.accepted;
    }
    resets_seen_ = rls_.resets();
    row.used = used_;
    return row;
  }

  [[nodiscard]] const BacklashParams& used() const noexcept { return used_; }
  [[nodiscard]] const PiModel& used_pi() const noexcept { return *pi_used_; }
  [[nodiscard]] std::size_t forced_resets() const noexcept { return pi_rls_ ? pi_rls_->resets() : rls_.resets(); }

 private:
  // ---- the PI's estimate (o_.initial_pi)

  /// The plays F_{r_i} over the measured drive position, from the initial PI's state for
  /// the first sample (PiModel::start), and this sample's regressor φ stored.
  void push_plays(double motor_deg, double output_deg) {
    const PiParams& p0 = *o_.initial_pi;
    if (rate_plays_) {
      if (!rate_started_) rate_state_ = rate_plays_->start(motor_deg, output_deg), rate_started_ = true;
      (void)rate_plays_->step(rate_state_, motor_deg);  // the plays z_i: memory[0..K)
      for (std::size_t i = 0; i < p0.thresholds.size(); ++i) pi_phi_.push_back(rate_state_.memory[i]);
      pi_phi_.push_back(motor_deg);
      pi_phi_.push_back(1.0);
      return;
    }
    if (plays_.empty()) plays_ = PiModel(p0).start(motor_deg, output_deg).memory;
    for (std::size_t i = 0; i < plays_.size(); ++i) {
      const double r = p0.thresholds[i];
      plays_[i] = std::clamp(plays_[i], motor_deg - r, motor_deg + r);
      pi_phi_.push_back(plays_[i]);
    }
    pi_phi_.push_back(motor_deg);
    pi_phi_.push_back(1.0);
  }

  void update_pi(std::size_t j) {
    const auto n = static_cast<Eigen::Index>(pi_rls_->size());
    const Eigen::Map<const Eigen::VectorXd> phi(pi_phi_.data() + j * static_cast<std::size_t>(n), n);
    phi_now_ = phi;
    const double e = output_[j] - pi_rls_->theta().dot(phi_now_);
    pi_rls_->update(phi_now_, output_[j]);
    weight_ = o_.forgetting * weight_ + (1.0 - o_.forgetting);
    residual2_ = o_.forgetting * residual2_ + (1.0 - o_.forgetting) * e * e;
    ++stats_.rls_updates;
  }

  /// θ with its weights and gain projected to >= 0 (the PI's constraints), the offset then
  /// taking what the clamped terms gave at the current regressor φ (the plays and the
  /// position now), so the model's output there is RLS's: a play that barely moves is
  /// nearly collinear with the offset, and RLS may put part of an offset change into its
  /// weight, below 0 (the catheter's ten-play PI behind a servo: w_9 = -0.51 at a play of
  /// about 2.3 mm; clamped alone, the model's output moved by about 1.2 deg).
  static PiParams projected(const PiParams& like, const Eigen::VectorXd& th, const Eigen::VectorXd& phi) {
    PiParams p = like;
    const std::size_t k = like.thresholds.size();
    const bool have_phi = phi.size() == th.size();
    double kept = 0.0;  // [output unit] what the clamped terms contributed at φ
    auto clamp = [&](std::size_t i) {
      const auto j = static_cast<Eigen::Index>(i);
      if (th(j) >= 0.0) return th(j);
      if (have_phi) kept += th(j) * phi(j);
      return 0.0;
    };
    for (std::size_t i = 0; i < k; ++i) p.weights[i] = clamp(i);
    p.linear_gain = clamp(k);
    p.offset = th(static_cast<Eigen::Index>(k + 1)) + kept;
    return p;
  }

  EstimateRow offer_pi(double t) {
    ++stats_.offered;
    EstimateRow row;
    row.t = t;
    const Eigen::VectorXd& th = pi_rls_->theta();
    row.pi_rls.assign(th.data(), th.data() + th.size());
    row.covariance_trace = pi_rls_->trace();
    row.pi_2sigma.assign(row.pi_rls.size(), kNaN);
    if (weight_ > 0.0) {
      const double variance = residual2_ / weight_;
      for (Eigen::Index i = 0; i < th.size(); ++i)
        row.pi_2sigma[static_cast<std::size_t>(i)] = 2.0 * std::sqrt(variance * pi_rls_->covariance()(i, i));
    }
    const PiParams candidate = projected(*o_.initial_pi, th, phi_now_);
    row.event = judge_pi(t, th, candidate);
    if (row.event == "accepted") {
      pi_used_.emplace(candidate);
      pi_accepted_theta_ = theta_of_pi(candidate);
      accepted_at_ = t;
      ++stats_.accepted;
    }
    resets_seen_ = pi_rls_->resets();
    row.pi_used = theta_of_pi(pi_used_->params());
    row.used = used_;
    row.rls = used_;
    return row;
  }

  std::string judge_pi(double t, const Eigen::VectorXd& th, const PiParams& p) {
    if (stats_.moving_up < o_.min_updates || stats_.moving_down < o_.min_updates) {
      ++stats_.held_warmup;
      return "warmup";
    }
    bool healthy = pi_rls_->positive_definite() && pi_rls_->resets() == resets_seen_;
    if (healthy) {
      const Eigen::VectorXd ev =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(pi_rls_->covariance(), Eigen::EigenvaluesOnly).eigenvalues();
      healthy = ev(0) > 0.0 && ev(ev.size() - 1) / ev(0) <= o_.max_condition;
    }
    if (!healthy) {
      ++stats_.held_covariance;
      return "covariance";
    }
    if (!th.allFinite() || p.check()) {  // g + Σw <= 0 after the projection, or not finite
      ++stats_.held_invalid;
      return "invalid";
    }
    const double dt = t - accepted_at_;
    double slope = p.linear_gain, used_slope = pi_used_->slope();
    for (double w : p.weights) slope += w;
    // The model's output at the plays now, under the new θ against the one in use.
    const Eigen::Map<const Eigen::VectorXd> used_theta(pi_accepted_theta_.data(),
                                                       static_cast<Eigen::Index>(pi_accepted_theta_.size()));
    const std::vector<double> cand = theta_of_pi(p);
    const Eigen::Map<const Eigen::VectorXd> cand_theta(cand.data(), static_cast<Eigen::Index>(cand.size()));
    const double output_change = phi_now_.size() == cand_theta.size() ? std::abs((cand_theta - used_theta).dot(phi_now_)) : 0.0;
    if (output_change > o_.max_offset_rate_deg_s * dt || std::abs(slope - used_slope) > o_.max_slope_rate_per_s * dt * used_slope) {
      ++stats_.held_change;
      return "change";
    }
    return "accepted";
  }

  static std::array<double, 3> theta_of(const BacklashParams& p) { return {p.m, -p.m * p.c_r, -p.m * p.c_l}; }

  /// identify's default window (25 median intervals), or longer where the encoder is
  /// coarse against the planned speed: the threshold's quantum term 2.25 q / W is kept at
  /// a tenth of the desired output's 95th-percentile speed (a 0.18 deg encoder on the
  /// paper's 14 deg/s polymer sine needs 0.29 s, not 25 ms).
  double window(const EvaluationSetup& s) const {
    if (o_.window_s > 0.0) return o_.window_s;
    std::vector<double> dt(s.t.size() - 1), speed(s.t.size() - 1);
    for (std::size_t k = 1; k < s.t.size(); ++k) {
      dt[k - 1] = s.t[k] - s.t[k - 1];
      speed[k - 1] = std::abs(s.u_d[k] - s.u_d[k - 1]) / dt[k - 1];
    }
    const double base = 25.0 * quantile(std::move(dt), 0.5);
    const double p95 = quantile(std::move(speed), 0.95);
    const double q = s.scenario.sensors.output_resolution_deg;
    return p95 > 0.0 ? std::max(base, 22.5 * q / p95) : base;
  }

  /// moving.hpp's automatic threshold, with what the loop knows in advance: the output
  /// encoder's quantum q and noise σ (not estimated from a log: they are the scenario's),
  /// and the desired output's speed instead of the logged one's.
  double threshold(const EvaluationSetup& s, double w) const {
    if (o_.threshold > 0.0) return o_.threshold;
    std::vector<double> dt(s.t.size() - 1), speed(s.t.size() - 1);
    for (std::size_t k = 1; k < s.t.size(); ++k) {
      dt[k - 1] = s.t[k] - s.t[k - 1];
      speed[k - 1] = std::abs(s.u_d[k] - s.u_d[k - 1]) / dt[k - 1];
    }
    const double samples = std::max(3.0, w / quantile(std::move(dt), 0.5) + 1.0);
    const double q = s.scenario.sensors.output_resolution_deg, sigma = s.scenario.sensors.noise_std_deg;
    const double still = std::hypot(1.5 * q / w, 3.0 * sigma * std::sqrt(12.0 / samples) / w);
    const double thr = std::max(1.5 * still, o_.relative_threshold * quantile(std::move(speed), 0.95));
    return thr > 0.0 ? thr : 1e-9;  // an output that is exact and a desired that never moves
  }

  std::string judge(double t, const BacklashParams& p) {
    if (stats_.moving_up < o_.min_updates || stats_.moving_down < o_.min_updates) {
      ++stats_.held_warmup;
      return "warmup";
    }
    bool healthy = rls_.positive_definite() && rls_.resets() == resets_seen_;
    if (healthy) {
      Eigen::Matrix3d P;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) P(i, j) = rls_.covariance(i, j);
      const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P, Eigen::EigenvaluesOnly).eigenvalues();
      healthy = ev(0) > 0.0 && ev(2) / ev(0) <= o_.max_condition;
    }
    if (!healthy) {
      ++stats_.held_covariance;
      return "covariance";
    }
    if (!(std::isfinite(p.m) && std::isfinite(p.c_r) && std::isfinite(p.c_l) && p.m > 0.0 && p.c_l <= p.c_r)) {
      ++stats_.held_invalid;
      return "invalid";
    }
    const double dt = t - accepted_at_;
    const double offset_allowed = o_.max_offset_rate_deg_s * dt;
    if (std::abs(p.c_r - used_.c_r) > offset_allowed || std::abs(p.c_l - used_.c_l) > offset_allowed ||
        std::abs(p.m - used_.m) > o_.max_slope_rate_per_s * dt * used_.m) {
      ++stats_.held_change;
      return "change";
    }
    return "accepted";
  }

  const AdaptiveOptions& o_;
  AdaptiveStats& stats_;
  BacklashParams used_;
  Rls3 rls_;
  double window_s_;  // [s] the moving window (its quantiles once: they sort the whole run)
  CausalMovingDetector detector_;
  std::vector<double> motor_, output_;
  double weight_ = 0.0, residual2_ = 0.0;
  double accepted_at_ = 0.0;
  std::size_t resets_seen_ = 0;
  // A PI inverse's estimate.
  std::optional<PiModel> pi_used_;
  std::optional<RlsN> pi_rls_;
  std::optional<RatePiModel> rate_plays_;  // a rate PI: its plays over the measured position
  HysteresisState rate_state_;
  bool rate_started_ = false;
  std::vector<double> plays_;              // [input unit] F_{r_i} over the measured position now
  std::vector<double> pi_phi_;             // φ of every sample pushed, row after row
  Eigen::VectorXd phi_now_;                // φ of the last update
  std::vector<double> pi_accepted_theta_;  // θ in use
};

/// The plant a block of samples at a time, behind one interface for all kinds. The loop
/// decides the commands of a block (the estimate is constant between two offers), the

}  // namespace cablelash::adaptive_detail
