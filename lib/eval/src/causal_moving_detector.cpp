// The causal moving detector of the adaptive loop (adaptive.hpp): moving.hpp's detection
// on past samples only.
#include "cablelash/eval/adaptive.hpp"

#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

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

}  // namespace cablelash
