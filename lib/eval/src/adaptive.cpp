// The adaptive closed loop: online RLS feeding the inverse (see adaptive.hpp).
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/core/cancel.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/compensator.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/core/second_order_filter.hpp"
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/identify/rls.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/plant/cable_plant.hpp"
#include "cablelash/plant/cvode.hpp"

namespace cablelash {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;  // [deg/rad]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

// ---------------------------------------------------------------- causal moving detection

CausalMovingDetector::CausalMovingDetector(double window_s, double threshold, double trim_s)
    : window_(window_s), threshold_(threshold), trim_(trim_s) {
  if (!(std::isfinite(window_s) && window_s > 0.0))
    throw UsageError("moving detection: window_s: must be > 0, got " + message_number(window_s));
  if (!(std::isfinite(threshold) && threshold > 0.0))
    throw UsageError("moving detection: threshold: must be > 0, got " + message_number(threshold));
  if (!(std::isfinite(trim_s) && trim_s >= 0.0))
    throw UsageError("moving detection: trim_s: must be >= 0, got " + message_number(trim_s));
}

double CausalMovingDetector::slope(std::size_t c) const noexcept {
  return direct_slope(t_.data(), u_.data(), c, lo_, hi_);
}

void CausalMovingDetector::rebase(std::size_t c) noexcept {
  t0_ = t_[c];
  u0_ = u_[c];
  s1_ = s2_ = su_ = stu_ = 0.0;
  for (std::size_t j = lo_; j < hi_; ++j) add(j, 1.0);
  rebased_at_ = c;
}

void CausalMovingDetector::add(std::size_t j, double sign) noexcept {
  const double x = t_[j] - t0_, y = u_[j] - u0_;
  s1_ += sign * x;
  s2_ += sign * (x * x);
  su_ += sign * y;
  stu_ += sign * (x * y);
}

void CausalMovingDetector::reserve(std::size_t samples) {
  for (auto* v : {&t_, &u_}) v->reserve(samples);
  raw_.reserve(samples);
  final_.reserve(samples);
  run_start_.reserve(samples);
}

std::size_t CausalMovingDetector::push(double t, double u) {
  t_.push_back(t);
  u_.push_back(u);
  const double h = 0.5 * window_;
  const std::size_t n = t_.size();
  // Raw labels: sample c's window [t_c − h, t_c + h] is complete once a sample at or
  // beyond its end has arrived. The window's sums slide (one sample in, one out) relative
  // to an origin moved every kRebase samples; a slope within rounding of ±threshold is
  // recomputed as moving.cpp's direct slope, so the labels are that slope's.
  constexpr std::size_t kRebase = 4096;
  while (raw_.size() < n && t_[raw_.size()] + h <= t) {
    const std::size_t c = raw_.size();
    while (hi_ < n && t_[hi_] <= t_[c] + h) add(hi_++, 1.0);
    while (t_[lo_] < t_[c] - h) add(lo_++, -1.0);
    if (c == 0 || c - rebased_at_ >= kRebase) rebase(c);
    const double cnt = static_cast<double>(hi_ - lo_);
    const double den = cnt * s2_ - s1_ * s1_;
    double r = den > 0.0 ? (cnt * stu_ - s1_ * su_) / den : 0.0;
    const double tol = 1e-9 * (std::abs(r) + threshold_);
    if (std::abs(std::abs(r) - threshold_) <= tol || !(den > 0.0)) r = slope(c);
    const Motion m = r > threshold_ ? Motion::up : (r < -threshold_ ? Motion::down : Motion::still);
    run_start_.push_back(c > 0 && raw_.back() == m ? run_start_.back() : c);
    raw_.push_back(m);
  }
  // Final labels: a moving sample j keeps its label when t_j >= t_start + trim and
  // t_j <= t_last − trim for its run of equal raw labels (moving.cpp's trimming).
  const std::size_t before = final_.size();
  while (final_.size() < raw_.size()) {
    const std::size_t j = final_.size();
    const Motion m = raw_[j];
    if (m == Motion::still || trim_ <= 0.0) {
      final_.push_back(m);
      continue;
    }
    if (end_ < j) end_ = j;
    while (end_ < raw_.size() && t_[end_] - trim_ < t_[j]) ++end_;
    bool keep;
    if (end_ < raw_.size()) keep = run_start_[end_] == run_start_[j];  // a run sample far enough on
    else if (run_start_.back() != run_start_[j]) keep = false;       // the run ended too soon
    else break;                                                      // not known yet
    keep = keep && t_[j] >= t_[run_start_[j]] + trim_;
    final_.push_back(keep ? m : Motion::still);
  }
  return final_.size() - before;
}

// ---------------------------------------------------------------- drift

BacklashDrift BacklashDrift::relaxation_of(const CablePlantParams& plant, double reference_s) {
  BacklashDrift d;
  d.kind = plant.visco_alpha > 0.0 && plant.visco_tau > 0.0 ? Kind::relaxation : Kind::none;
  d.alpha = plant.visco_alpha;
  d.tau_s = plant.visco_tau;
  d.reference_s = reference_s;
  return d;
}

void BacklashDrift::validate() const {
  if (kind == Kind::none) return;
  if (!(std::isfinite(alpha) && alpha >= 0.0)) throw DataError("drift: alpha: must be >= 0, got " + message_number(alpha));
  if (!(std::isfinite(tau_s) && tau_s > 0.0)) throw DataError("drift: tau_s: must be > 0, got " + message_number(tau_s));
  if (!(std::isfinite(reference_s) && reference_s >= 0.0))
    throw DataError("drift: reference_s: must be >= 0, got " + message_number(reference_s));
  if (!(std::isfinite(step_s) && step_s > 0.0)) throw DataError("drift: step_s: must be > 0, got " + message_number(step_s));
}

BacklashParams BacklashDrift::at(const BacklashParams& reference, double t) const {
  if (kind == Kind::none) return reference;
  auto tension = [this](double time) { return (1.0 + alpha * std::exp(-time / tau_s)) / (1.0 + alpha); };
  const double scale = tension(t) / tension(reference_s);
  const double mid = 0.5 * (reference.c_r + reference.c_l);
  return {reference.m, mid + (reference.c_r - mid) * scale, mid + (reference.c_l - mid) * scale};
}

// ---------------------------------------------------------------- options

void AdaptiveOptions::validate() const {
  auto bad = [](const char* field, double x, const char* rule) {
    throw UsageError(std::string("adaptive: ") + field + ": " + rule + ", got " + message_number(x));
  };
  initial.validate("adaptive: initial estimate: ");
  if (!(std::isfinite(forgetting) && forgetting > 0.0 && forgetting <= 1.0)) bad("forgetting", forgetting, "must be in (0, 1]");
  if (!(std::isfinite(initial_covariance) && initial_covariance > 0.0))
    bad("initial_covariance", initial_covariance, "must be > 0");
  if (!(std::isfinite(update_rate_hz) && update_rate_hz > 0.0)) bad("update_rate_hz", update_rate_hz, "must be > 0");
  if (!(std::isfinite(window_s) && window_s >= 0.0)) bad("window_s", window_s, "must be >= 0 (0 = auto)");
  if (!(std::isfinite(threshold) && threshold >= 0.0)) bad("threshold", threshold, "must be >= 0 (0 = auto)");
  if (!(std::isfinite(relative_threshold) && relative_threshold >= 0.0 && relative_threshold < 1.0))
    bad("relative_threshold", relative_threshold, "must be in [0, 1)");
  if (!(std::isfinite(max_offset_rate_deg_s) && max_offset_rate_deg_s > 0.0))
    bad("max_offset_rate_deg_s", max_offset_rate_deg_s, "must be > 0");
  if (!(std::isfinite(max_slope_rate_per_s) && max_slope_rate_per_s > 0.0))
    bad("max_slope_rate_per_s", max_slope_rate_per_s, "must be > 0");
  if (!(std::isfinite(max_condition) && max_condition > 1.0)) bad("max_condition", max_condition, "must be > 1");
}

// ---------------------------------------------------------------- the loop's parts

namespace {

/// The inverse of compute_inverse, one sample at a time, with the estimate of each sample:
/// the Compensator (core/compensator.hpp) compute_inverse loops over, started as it starts
/// and given each sample's estimate (set_backlash), so a constant estimate gives the same bits.
class OnlineInverse {
 public:
  OnlineInverse(const InverseOptions& o, const std::vector<double>& t, const std::vector<double>& u_d)
      : t_(t), u_d_(u_d), compensator_(BacklashParams{1.0, 0.0, 0.0}, o, 0.0) {
    compensator_.reset(batch_start(u_d, o.dead_band));
  }

  /// The command at sample k (k = 0, 1, ... in order) with the estimate `p`.
  double command(std::size_t k, const BacklashParams& p) {
    compensator_.set_backlash(p);
    return compensator_.step(u_d_[k], k == 0 ? t_[1] - t_[0] : t_[k] - t_[k - 1]);
  }

 private:
  const std::vector<double>& t_;
  const std::vector<double>& u_d_;
  Compensator compensator_;
};

/// compute_pi_inverse one sample at a time, with the PI of each sample: the inverse PI
/// operator of lib/core (PiModel::inverse_operator, rebuilt with each accepted θ) applied
/// to the forward plays' state z_i over the commands so far (the thresholds are fixed, so
/// that state stays valid when the weights change). The direction of the first play's
/// exact inverse is the desired output's (a new θ moves the model's output, not u_d's
/// direction); smooth filters that play's offset u_s as compute_pi_inverse does.
class OnlinePiInverse {
 public:
  OnlinePiInverse(const InverseOptions& o, const std::vector<double>& t, const std::vector<double>& u_d)
      : o_(o), t_(t), u_d_(u_d) {
    if (o.kind == InverseKind::zhou)
      throw FieldError(Problem{"inverse", "\"zhou\"", "is a backlash inverse; a PI model takes none, exact or smooth"});
  }

  /// The command at sample k (k = 0, 1, ... in order) with the PI `model` [input unit].
  double command(std::size_t k, const PiModel& model) {
    const PiParams& p = model.params();
    if (o_.kind == InverseKind::none) return (u_d_[k] - p.offset) / model.slope();
    const PiModel::InverseOperator& inv = model.inverse_operator();
    if (k == 0) {
      state_ = pi_inverse_start(model, u_d_[0]);
      before_ = p.linear_gain * state_.v + p.offset;
      for (std::size_t i = 0; i < p.thresholds.size(); ++i) before_ += p.weights[i] * state_.memory[i];
    }
    const std::size_t m = inv.weights.size();
    z_.resize(m);
    zi_.resize(m);
    for (std::size_t j = 0; j < m; ++j)
      z_[j] = inv.operators[j] < p.thresholds.size() ? state_.memory[inv.operators[j]] : state_.v;
    double tail = 0.0;  // z'_j = a_j z_j + sum_{i>j} c_i z_i, from the back (pi_model.hpp)
    for (std::size_t j = m; j-- > 0;) {
      zi_[j] = inv.slopes[j] * z_[j] + tail;
      tail += (j == 0 ? inv.slopes[0] : inv.slopes[j] - inv.slopes[j - 1]) * z_[j];
    }
    const double target = u_d_[k] - p.offset;
    double y = 0.0;
    for (std::size_t j = 0; j < m; ++j)
      y += inv.weights[j] * std::clamp(zi_[j], target - inv.thresholds[j], target + inv.thresholds[j]);
    double v = y;
    if (inv.play > 0.0) {
      const double previous = k == 0 ? before_ : u_d_[k - 1];
      if (u_d_[k] > previous) v = y + inv.play;
      else if (u_d_[k] < previous) v = y - inv.play;
      else v = std::clamp(state_.v, y - inv.play, y + inv.play);
    }
    (void)model.step(state_, v);
    if (o_.kind != InverseKind::smooth || inv.play == 0.0) return v;
    const double u_s = v - state_.memory[inv.operators.front()];  // the first play's offset, ±play moving
    double filtered;
    if (!filter_) {  // the first sample (or the first with a play: a θ made g = 0)
      filter_.emplace(o_.zeta, o_.omega, u_s);
      filtered = filter_->output();
    } else {
      filtered = filter_->advance(t_[k] - t_[k - 1], last_u_s_);
    }
    last_u_s_ = u_s;
    return v - u_s + filtered;
  }

 private:
  InverseOptions o_;
  const std::vector<double>& t_;
  const std::vector<double>& u_d_;
  HysteresisState state_;
  double before_ = 0.0;
  std::vector<double> z_, zi_;
  std::optional<SecondOrderFilter> filter_;
  double last_u_s_ = 0.0;
};

/// θ = (w_1..w_K, g, d) of a PI.
std::vector<double> theta_of_pi(const PiParams& p) {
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

double quantile(std::vector<double> x, double q) {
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

  /// θ with its weights and gain projected to >= 0 (the PI's constraints).
  static PiParams projected(const PiParams& like, const Eigen::VectorXd& th) {
    PiParams p = like;
    const std::size_t k = like.thresholds.size();
    for (std::size_t i = 0; i < k; ++i) p.weights[i] = std::max(0.0, th(static_cast<Eigen::Index>(i)));
    p.linear_gain = std::max(0.0, th(static_cast<Eigen::Index>(k)));
    p.offset = th(static_cast<Eigen::Index>(k + 1));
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
    const PiParams candidate = projected(*o_.initial_pi, th);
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
  std::vector<double> plays_;              // [input unit] F_{r_i} over the measured position now
  std::vector<double> pi_phi_;             // φ of every sample pushed, row after row
  Eigen::VectorXd phi_now_;                // φ of the last update
  std::vector<double> pi_accepted_theta_;  // θ in use
};

/// The plant a block of samples at a time, behind one interface for all kinds. The loop
/// decides the commands of a block (the estimate is constant between two offers), the
/// plant runs through it, the encoders read what it did.
class SteppedPlant {
 public:
  virtual ~SteppedPlant() = default;
  /// True motor and output angles at sample `k`, the last one the plant has reached [rad].
  virtual void angles(std::size_t k, double& motor_rad, double& output_rad) = 0;
  /// The plant is at sample a (samples before a recorded) and v_rad[0..b] is decided:
  /// records samples a..b−1 (sample j under the segment v_j → v_{j+1}) and reaches b.
  virtual void advance(std::size_t a, std::size_t b, const std::vector<double>& v_rad, PlantSeries& out) = 0;
  /// Records the last sample k (the command held from there) and the solver's statistics.
  virtual void record_last(std::size_t k, const std::vector<double>& v_rad, PlantSeries& out) = 0;
};

class SteppedBacklashPlant final : public SteppedPlant {
 public:
  SteppedBacklashPlant(const EvaluationSetup& s, const BacklashDrift& drift)
      : s_(s), drift_(drift), plant_(loaded_actuator(s), radians(drift.at(s.backlash, s.t.front())), s.integrator),
        next_drift_(s.t.front() + drift.step_s) {}

  void angles(std::size_t, double& motor_rad, double& output_rad) override {
    const BacklashPlantSample x = plant_.sample(0.0, 0.0);
    motor_rad = x.motor_rad;
    output_rad = x.output_rad;
  }

  void advance(std::size_t a, std::size_t b, const std::vector<double>& v, PlantSeries& out) override {
    for (std::size_t k = a; k < b; ++k) {
      throw_if_cancelled_every(k);
      const double span = s_.t[k + 1] - s_.t[k];
      const double rate = (v[k + 1] - v[k]) / span;
      record(k, plant_.sample(v[k], rate), out);
      plant_.advance(v[k], rate, span);
      if (drift_.kind != BacklashDrift::Kind::none && s_.t[k + 1] >= next_drift_) {
        plant_.set_backlash(radians(drift_.at(s_.backlash, s_.t[k + 1])));
        while (next_drift_ <= s_.t[k + 1]) next_drift_ += drift_.step_s;
      }
      if (!plant_.finite())
        throw SolverError("backlash plant: the state diverged (not finite at t = " + message_number(s_.t[k + 1]) + " s)");
    }
  }

  void record_last(std::size_t k, const std::vector<double>& v, PlantSeries& out) override {
    record(k, plant_.sample(v[k], 0.0), out);
  }

 private:
  static BacklashParams radians(const BacklashParams& b) { return {b.m, b.c_r / kDeg, b.c_l / kDeg}; }
  static void record(std::size_t k, const BacklashPlantSample& x, PlantSeries& out) {
    out.motor_rad[k] = x.motor_rad;
    out.rate[k] = x.motor_rate;
    out.torque[k] = x.torque;
    out.output_rad[k] = x.output_rad;
    out.saturated[k] = x.saturated ? 1 : 0;
  }

  const EvaluationSetup& s_;
  BacklashDrift drift_;
  BacklashPlantStepper plant_;
  double next_drift_;
};

/// An identified actuator (actuator.hpp) followed by B, as evaluate's backlash plant with
/// --actuator. The model steps from where the last block left it (ActuatorStepper: causal,
/// the same arithmetic as simulate_actuator), so the loop's run is evaluate's of its own
/// command to the bit; with one block (no RLS) it is evaluate's run exactly.
class SteppedActuatorModelPlant final : public SteppedPlant {
 public:
  SteppedActuatorModelPlant(const EvaluationSetup& s, const std::vector<double>& v_rad, const BacklashDrift& drift)
      : s_(s), v_(v_rad), drift_(drift), backlash_(drift.at(s.backlash, s.t.front()), 0.0),
        next_drift_(s.t.front() + drift.step_s), model_(*s.actuator_model, s.t) {}

  void angles(std::size_t k, double& motor_rad, double& output_rad) override {
    reach(k, v_);
    motor_rad = motor_deg(k) * kRad;
    output_rad = u_[k] * kRad;
  }

  void advance(std::size_t a, std::size_t b, const std::vector<double>& v, PlantSeries& out) override {
    reach(b, v);
    for (std::size_t k = a; k < b; ++k) record(k, out);
  }

  void record_last(std::size_t k, const std::vector<double>& v, PlantSeries& out) override {
    reach(k, v);
    record(k, out);
  }

 private:
  /// Samples 0..b under the commands decided (v_rad[0..b]).
  void reach(std::size_t b, const std::vector<double>& v_rad) {
    for (std::size_t k = c_.size(); k <= b; ++k) c_.push_back(v_rad[k] * kDeg);  // as evaluate's (v_rad → deg)
    model_.advance_to(b, c_);
    // B sample by sample from where the last block left it (apply_backlash's steps).
    for (std::size_t k = u_.size(); k <= b; ++k) {
      if (drift_.kind != BacklashDrift::Kind::none && s_.t[k] >= next_drift_) {
        backlash_ = Backlash(drift_.at(s_.backlash, s_.t[k]), backlash_.output());
        while (next_drift_ <= s_.t[k]) next_drift_ += drift_.step_s;
      }
      u_.push_back(backlash_.step(motor_deg(k)));
    }
  }
  /// [deg] at sample k (one passed or the current one).
  double motor_deg(std::size_t k) const {
    return k < model_.sample() ? model_.passed().motor[k] : model_.motor_deg();
  }
  void record(std::size_t k, PlantSeries& out) const {
    const bool passed = k < model_.sample();
    const ActuatorSimulation& p = model_.passed();
    out.motor_rad[k] = motor_deg(k) * kRad;
    out.rate[k] = (passed ? p.rate[k] : model_.rate_deg_s()) * kRad;
    out.torque[k] = 0.0;  // not modelled (evaluation.hpp)
    out.output_rad[k] = u_[k] * kRad;
    out.saturated[k] = passed ? p.saturated[k] : (model_.saturated(c_) ? 1 : 0);  // the last: the command held
    if (!std::isfinite(out.motor_rad[k]) || !std::isfinite(out.output_rad[k]))
      throw SolverError("identified actuator: the state diverged (not finite at t = " + message_number(s_.t[k]) + " s)");
  }

  static constexpr double kRad = 1.0 / kDeg;  // [rad/deg] as evaluate's conversion, to the bit

  const EvaluationSetup& s_;
  const std::vector<double>& v_;
  BacklashDrift drift_;
  Backlash backlash_;
  double next_drift_;
  ActuatorStepper model_;
  std::vector<double> c_, u_;  // [deg] the commands decided, B's output
};

/// The model plant with a PI: the scenario's motor under its inertia load (a B of no
/// play, as evaluate's PI plant), then the PI on its angle [deg], from the state whose
/// output is the desired output's first (evaluate's model_output).
class SteppedPiPlant final : public SteppedPlant {
 public:
  SteppedPiPlant(const EvaluationSetup& s, const PiParams& pi)
      : motor_setup_(motor_only(s)), motor_(motor_setup_, {}), model_(pi), u_d0_(s.u_d.front()) {}

  void angles(std::size_t k, double& motor_rad, double& output_rad) override {
    motor_.angles(k, motor_rad, output_rad);
    output_rad = output_at(k, motor_rad);
  }
  void advance(std::size_t a, std::size_t b, const std::vector<double>& v, PlantSeries& out) override {
    motor_.advance(a, b, v, out);
    for (std::size_t k = a; k < b; ++k) out.output_rad[k] = output_at(k, out.motor_rad[k]);
  }
  void record_last(std::size_t k, const std::vector<double>& v, PlantSeries& out) override {
    motor_.record_last(k, v, out);
    out.output_rad[k] = output_at(k, out.motor_rad[k]);
  }

 private:
  static EvaluationSetup motor_only(const EvaluationSetup& s) {
    EvaluationSetup m = s;
    m.backlash = BacklashParams{1.0, 0.0, 0.0};
    return m;
  }
  /// The PI's output at sample k [rad], each sample stepped once, in order.
  double output_at(std::size_t k, double motor_rad) {
    if (k < u_rad_.size()) return u_rad_[k];
    const double motor_deg = motor_rad * kDeg;
    if (u_rad_.empty()) state_ = model_.start(motor_deg, u_d0_);
    u_rad_.push_back(model_.step(state_, motor_deg) / kDeg);
    return u_rad_.back();
  }

  EvaluationSetup motor_setup_;
  SteppedBacklashPlant motor_;
  PiModel model_;
  double u_d0_;
  HysteresisState state_;
  std::vector<double> u_rad_;
};

/// The cable plant on CVODE. The command is the decided samples interpolated linearly
/// (evaluate's MotorCommand::from_samples, the same arithmetic); CVODE may not step past
/// the last decided sample, so it stops there (CVodeSetStopTime) and carries on from it
/// without a restart (its step size, order, Jacobian and factorization are kept).
class SteppedCablePlant final : public SteppedPlant {
 public:
  SteppedCablePlant(const EvaluationSetup& s, const std::vector<double>& v_rad)
      : s_(s), v_(v_rad), plant_(s.scenario.plant, command()),
        integrator_(plant_, s.t.front(), plant_.initial_state(), s.scenario.solver) {}

  void angles(std::size_t, double& motor_rad, double& output_rad) override {
    const std::span<const double> y = integrator_.state();
    motor_rad = y[CablePlant::kMotorAngle];
    output_rad = y[plant_.output_angle_index()];
  }

  void advance(std::size_t a, std::size_t b, const std::vector<double>&, PlantSeries& out) override {
    // One block (no RLS): evaluate's integration, bit for bit.
    const bool whole = a == 0 && b + 1 == s_.t.size();
    for (std::size_t k = a; k < b; ++k) {
      throw_if_cancelled_every(k, 64);
      record(k, out);
      if (k == a) {
        limit_ = b;
        // The next command is not known beyond t_b: CVODE stops there (a block between
        // two offers, 100 samples at 1 kHz and 10 Hz), and interpolates at the samples
        // before it, as evaluate's. (Stopping at every sample instead cost 15-40 % more.)
        if (!whole) integrator_.set_stop_time(s_.t[b]);
      }
      integrator_.advance_to(s_.t[k + 1]);
    }
  }

  void record_last(std::size_t k, const std::vector<double>&, PlantSeries& out) override {
    record(k, out);
    out.stats = integrator_.stats();
  }

 private:
  void record(std::size_t k, PlantSeries& out) const {
    const std::span<const double> y = integrator_.state();
    out.motor_rad[k] = y[CablePlant::kMotorAngle];
    out.rate[k] = y[CablePlant::kMotorRate];
    out.output_rad[k] = y[plant_.output_angle_index()];
    out.torque[k] = plant_.outputs(s_.t[k], y.data()).motor_torque;
    out.saturated[k] = std::abs(out.torque[k]) >= s_.scenario.plant.tau_max * (1.0 - 1e-12) ? 1 : 0;
  }
  /// MotorCommand::value / rate over the samples 0..limit_ (held beyond the last of the
  /// run; at a stop t_{limit_} before it the rate is the segment's that ends there, the
  /// one CVODE is integrating).
  double value(double t) const {
    const std::vector<double>& ts = s_.t;
    if (t <= ts.front()) return v_.front();
    if (t >= ts[limit_]) return v_[limit_];
    const std::size_t k = upper(t);
    const double w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
    return v_[k - 1] + w * (v_[k] - v_[k - 1]);
  }
  double rate(double t) const {
    const std::vector<double>& ts = s_.t;
    if (t < ts.front()) return 0.0;
    if (t >= ts[limit_]) {
      if (limit_ + 1 == ts.size() || limit_ == 0) return 0.0;
      return (v_[limit_] - v_[limit_ - 1]) / (ts[limit_] - ts[limit_ - 1]);
    }
    const std::size_t k = upper(t);
    return (v_[k] - v_[k - 1]) / (ts[k] - ts[k - 1]);
  }
  std::size_t upper(double t) const {
    const auto end = s_.t.begin() + static_cast<std::ptrdiff_t>(limit_ + 1);
    return static_cast<std::size_t>(std::upper_bound(s_.t.begin(), end, t) - s_.t.begin());
  }
  MotorCommandFn command() {
    return {[this](double t) { return value(t); }, [this](double t) { return rate(t); }};
  }

  const EvaluationSetup& s_;
  const std::vector<double>& v_;
  std::size_t limit_ = 0;
  CablePlant plant_;
  CvodeIntegrator integrator_;
};

}  // namespace

// ---------------------------------------------------------------- the loop

AdaptiveReport evaluate_adaptive(const EvaluationSetup& setup, const InverseOptions& inverse,
                                 const AdaptiveOptions& adaptive, const BacklashDrift& drift) {
  // RLS estimates a backlash's (m, c_r, c_l), linear in them given the direction, or a
  // PI's θ = (w, g, d), linear given the plays' outputs (adaptive.hpp).
  if (setup.plant_model) {
    if (const auto* b = std::get_if<BacklashParams>(&setup.plant_model->params)) {
      EvaluationSetup on = setup;  // the plant's B, the inverse's from adaptive.initial as always
      on.backlash = *b;
      on.plant_model.reset();
      return evaluate_adaptive(on, inverse, adaptive, drift);
    }
  }
  if (setup.inverse_rate_pi)
    throw UsageError("adaptive: the online RLS estimates a backlash or a classical PI; the inverse is a rate-dependent "
                     "PI (\"variant\": \"rate\"): run it without --adaptive rls");
  if (setup.plant == PlantKind::backlash && std::holds_alternative<RatePiParams>(plant_model_params(setup)))
    throw UsageError("adaptive: the adaptive loop steps a backlash or a classical PI plant; the plant model is a "
                     "rate-dependent PI: run it without --adaptive rls");
  // The loop steps the scenario's motor, an identified actuator or the cable plant; a
  // position servo is not built into it (it was ignored before: say so instead).
  if (setup.servo)
    throw UsageError("adaptive: --servo is not built into the adaptive loop (its motor is the scenario's, --actuator "
                     "or the cable plant): run it without --servo");
  const bool pi_inverse = setup.inverse_pi.has_value();
  std::optional<PiParams> pi_plant;  // the model plant's model when it is a PI
  if (setup.plant == PlantKind::backlash)
    if (const ModelParams model = plant_model_params(setup); const auto* p = std::get_if<PiParams>(&model)) pi_plant = *p;
  if (pi_plant && setup.actuator_model)
    throw UsageError("adaptive: the identified actuator drives a backlash in the adaptive loop; the plant model is a PI: "
                     "run it without --actuator");
  if (pi_plant && drift.kind != BacklashDrift::Kind::none)
    throw UsageError("drift: only a backlash plant drifts by a model; the plant model is a PI");
  AdaptiveOptions options = adaptive;
  if (pi_inverse && !options.initial_pi) options.initial_pi = *setup.inverse_pi;
  if (!pi_inverse && options.initial_pi)
    throw UsageError("adaptive: an initial PI estimate needs a PI inverse (--params of a PI model)");
  if (options.initial_pi) {
    options.initial_pi->validate("adaptive: initial PI estimate: ");
    if (options.initial_pi->thresholds != setup.inverse_pi->thresholds)
      throw UsageError("adaptive: the initial PI estimate's thresholds differ from the inverse's: RLS keeps them");
  }
  setup.validate();
  inverse.validate();
  require_filter_within_sampling(setup, inverse);
  options.validate();
  drift.validate();
  if (drift.kind != BacklashDrift::Kind::none && setup.plant != PlantKind::backlash)
    throw UsageError("drift: only the backlash plant drifts by a model; the cable plant relaxes by its own physics");
  const std::size_t n = setup.t.size();
  AdaptiveReport report;
  AdaptiveStats& stats = report.stats;
  std::optional<Estimator> estimator;
  if (options.rls) estimator.emplace(options, setup, stats);
  BacklashParams fixed = options.initial;
  auto estimate = [&]() -> const BacklashParams& { return estimator ? estimator->used() : fixed; };
  std::optional<PiModel> fixed_pi;
  if (options.initial_pi) fixed_pi.emplace(*options.initial_pi);
  auto estimate_pi = [&]() -> const PiModel& { return estimator ? estimator->used_pi() : *fixed_pi; };

  std::vector<double> v_deg(n), v_rad(n);
  std::unique_ptr<SteppedPlant> plant;
  if (setup.plant == PlantKind::cable) plant = std::make_unique<SteppedCablePlant>(setup, v_rad);
  else if (pi_plant) plant = std::make_unique<SteppedPiPlant>(setup, *pi_plant);
  else if (setup.actuator_model) plant = std::make_unique<SteppedActuatorModelPlant>(setup, v_rad, drift);
  else plant = std::make_unique<SteppedBacklashPlant>(setup, drift);
  Encoders encoders(setup.scenario.sensors);
  OnlineInverse inv(inverse, setup.t, setup.u_d);
  std::optional<OnlinePiInverse> pi_inv;
  if (pi_inverse) pi_inv.emplace(inverse, setup.t, setup.u_d);

  PlantSeries series;
  for (auto* v : {&series.motor_rad, &series.rate, &series.torque, &series.output_rad}) v->resize(n);
  series.saturated.resize(n);
  // The samples at which an estimate is offered (the update ticks): the estimate, and so
  // the commands, change only there.
  std::vector<std::uint8_t> tick(n, 0);
  if (estimator) {
    const double period = 1.0 / options.update_rate_hz;
    double next_tick = setup.t.front() + period;
    for (std::size_t k = 0; k < n; ++k)
      if (setup.t[k] >= next_tick) {
        tick[k] = 1;
        while (next_tick <= setup.t[k]) next_tick += period;
      }
  }
  // Sample k read by the encoders, fed to RLS, and the estimate offered at a tick.
  auto observe = [&](std::size_t k, double motor, double output) {
    const double motor_deg = encoders.read(motor, setup.scenario.sensors.motor_resolution_deg);
    const double output_deg = encoders.read(output, setup.scenario.sensors.output_resolution_deg);
    estimator->push(setup.t[k], motor_deg, output_deg);
    if (tick[k]) report.estimates.push_back(estimator->offer(setup.t[k]));
  };
  auto decide = [&](std::size_t k) {
    v_deg[k] = pi_inv ? pi_inv->command(k, estimate_pi()) : inv.command(k, estimate());
    v_rad[k] = v_deg[k] / kDeg;
  };
  decide(0);
  std::size_t a = 0;
  if (estimator) {
    double motor = 0.0, output = 0.0;
    plant->angles(0, motor, output);
    observe(0, motor, output);
  }
  while (a + 1 < n) {
    std::size_t b = a + 1;
    while (b + 1 < n && !tick[b]) ++b;
    for (std::size_t k = a + 1; k <= b; ++k) decide(k);
    throw_if_cancelled();  // between the estimator's blocks
    plant->advance(a, b, v_rad, series);
    if (estimator) {
      for (std::size_t k = a + 1; k < b; ++k) observe(k, series.motor_rad[k], series.output_rad[k]);
      double motor = 0.0, output = 0.0;
      plant->angles(b, motor, output);
      observe(b, motor, output);
    }
    a = b;
  }
  plant->record_last(n - 1, v_rad, series);
  if (estimator) stats.covariance_resets = estimator->forced_resets();
  stats.final_estimate = estimate();
  if (pi_inverse) stats.final_pi = estimate_pi().params();
  report.run = report_of(setup, v_deg, v_rad, series);
  return report;
}

std::vector<double> max_error_per_cycle(const std::vector<double>& t, const std::vector<double>& error,
                                        double period_s) {
  if (t.size() != error.size()) throw DataError("per-cycle error: time and error differ in length");
  if (!(std::isfinite(period_s) && period_s > 0.0))
    throw UsageError("cycle period: must be > 0, got " + message_number(period_s));
  std::vector<double> out;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 0.0) continue;
    const auto c = static_cast<std::size_t>(std::floor(t[k] / period_s));
    if (out.size() <= c) out.resize(c + 1, 0.0);
    out[c] = std::max(out[c], std::abs(error[k]));
  }
  return out;
}

nlohmann::json to_json(const AdaptiveStats& s) {
  nlohmann::json j = {{"rls_updates", s.rls_updates},
          {"moving_up", s.moving_up},
          {"moving_down", s.moving_down},
          {"offered", s.offered},
          {"accepted", s.accepted},
          {"held", {{"warmup", s.held_warmup}, {"covariance", s.held_covariance}, {"invalid", s.held_invalid},
                    {"change", s.held_change}}},
          {"covariance_resets", s.covariance_resets},
          {"moving_threshold_deg_s", s.threshold},
          {"moving_window_s", s.window_s},
          {"detection_delay_s", s.delay_s},
          {"final_estimate_deg", {{"m", s.final_estimate.m}, {"c_r", s.final_estimate.c_r}, {"c_l", s.final_estimate.c_l}}}};
  if (s.final_pi) {
    j.erase("final_estimate_deg");  // the inverse is the PI: m, c_r, c_l were never estimated
    j["final_pi"] = {{"thresholds", s.final_pi->thresholds},
                     {"weights", s.final_pi->weights},
                     {"linear_gain", s.final_pi->linear_gain},
                     {"offset", s.final_pi->offset}};
  }
  return j;
}

namespace {

std::vector<CsvColumn> pi_estimate_columns(const std::vector<EstimateRow>& rows, const std::vector<double>& thresholds) {
  const std::size_t k = thresholds.size(), n = k + 2;
  std::vector<std::string> names;
  for (std::size_t i = 0; i < k; ++i) names.push_back("w_" + std::to_string(i + 1));
  names.push_back("g");
  names.push_back("d");
  std::vector<CsvColumn> c = {{"t", {}}};
  for (const auto& nm : names) c.push_back({nm, {}});
  for (const auto& nm : names) c.push_back({nm + "_2sigma", {}});
  for (const auto& nm : names) c.push_back({"rls_" + nm, {}});
  c.push_back({"covariance_trace", {}});
  c.push_back({"accepted", {}});
  for (auto& col : c) col.values.reserve(rows.size());
  auto finite = [](double x) { return std::isfinite(x) ? x : 0.0; };
  for (const EstimateRow& r : rows) {
    if (r.pi_used.size() != n || r.pi_rls.size() != n || r.pi_2sigma.size() != n)
      throw DataError("estimates: the rows' PI parameter counts differ");
    std::size_t col = 0;
    c[col++].values.push_back(r.t);
    for (double x : r.pi_used) c[col++].values.push_back(x);
    for (double x : r.pi_2sigma) c[col++].values.push_back(finite(x));
    for (double x : r.pi_rls) c[col++].values.push_back(finite(x));
    c[col++].values.push_back(finite(r.covariance_trace));
    c[col++].values.push_back(r.event == "accepted" ? 1.0 : 0.0);
  }
  return c;
}

std::string format_pi_estimates_csv(const std::vector<EstimateRow>& rows, const std::vector<std::string>& comments,
                                    const std::vector<double>& thresholds) {
  const std::size_t k = thresholds.size();
  const std::vector<CsvColumn> c = pi_estimate_columns(rows, thresholds);
  std::vector<std::string> lines = comments;
  std::string r = "thresholds r_1..r_" + std::to_string(k) + " [deg] (kept):";
  for (double x : thresholds) r += " " + format_number(x);
  lines.push_back(r);
  lines.push_back("units: t [s], w_i and g [deg/deg], d [deg] (the inverse PI's parameters after the tick, weights "
                  "and g projected to >= 0), *_2sigma: two standard deviations of the RLS estimate (sigma^2 P, "
                  "fading residual variance), rls_*: the RLS estimate offered (before the projection), accepted: 1 if "
                  "it became the inverse's");
  return format_csv(c, lines);
}

}  // namespace

std::vector<CsvColumn> estimate_columns(const std::vector<EstimateRow>& rows, const std::vector<double>& pi_thresholds) {
  if (!pi_thresholds.empty()) return pi_estimate_columns(rows, pi_thresholds);
  if (!rows.empty() && !rows.front().pi_used.empty())
    throw UsageError("estimates: the rows are a PI's: give its thresholds");
  std::vector<CsvColumn> c = {{"t", {}}, {"m", {}}, {"c_r", {}}, {"c_l", {}}, {"m_2sigma", {}}, {"c_r_2sigma", {}},
                              {"c_l_2sigma", {}}, {"rls_m", {}}, {"rls_c_r", {}}, {"rls_c_l", {}},
                              {"covariance_trace", {}}, {"accepted", {}}};
  for (auto& col : c) col.values.reserve(rows.size());
  // ±2σ unknown (no residuals yet) and an RLS estimate with m = 0 are written as 0, the
  // `accepted` column saying whether the row's estimate was used.
  auto finite = [](double x) { return std::isfinite(x) ? x : 0.0; };
  for (const EstimateRow& r : rows) {
    const double values[] = {r.t, r.used.m, r.used.c_r, r.used.c_l, finite(r.m_2sigma), finite(r.c_r_2sigma),
                             finite(r.c_l_2sigma), finite(r.rls.m), finite(r.rls.c_r), finite(r.rls.c_l),
                             finite(r.covariance_trace), r.event == "accepted" ? 1.0 : 0.0};
    for (std::size_t i = 0; i < c.size(); ++i) c[i].values.push_back(values[i]);
  }
  return c;
}

std::string format_estimates_csv(const std::vector<EstimateRow>& rows, const std::vector<std::string>& comments,
                                 const std::vector<double>& pi_thresholds) {
  if (!pi_thresholds.empty()) return format_pi_estimates_csv(rows, comments, pi_thresholds);
  const std::vector<CsvColumn> c = estimate_columns(rows);
  std::vector<std::string> lines = comments;
  lines.push_back("units: t [s], m [deg/deg], c_r [deg], c_l [deg] (the inverse's estimate after the tick), *_2sigma: "
                  "two standard deviations of the RLS estimate (sigma^2 P, fading residual variance), rls_*: the RLS "
                  "estimate offered, accepted: 1 if it became the inverse's estimate");
  return format_csv(c, lines);
}

}  // namespace cablelash
