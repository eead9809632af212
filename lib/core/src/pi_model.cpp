#include "cablelash/core/pi_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "cablelash/core/format.hpp"

namespace cablelash {

namespace {

// The apply loop: plays in pairs, one SSE2 register (two doubles, the baseline x86-64 and
// AArch64 vector) per pair, kPairs pairs per pass over a chunk of samples. A pair's
// states stay in a register across samples, so the only chain from one sample to the next
// is each play's own max/min; ten plays per pass keep enough independent chains to hide
// that latency (bench_pi, docs/models.md: 2.0x the scalar blocks of four).
using Pair = double __attribute__((vector_size(16)));
constexpr std::size_t kPairs = 5;
// Samples per chunk: the passes of one chunk reuse its v and u from L1.
constexpr std::size_t kChunk = 512;

std::string indexed(const char* key, std::size_t i) { return std::string(key) + "[" + std::to_string(i) + "]"; }

// u[k] += sum_j w_j z_j over 2P plays, z advanced over the chunk. Branch-free: the
// vector ternaries are maxpd / minpd (clamp(z, v - r, v + r) = min(max(z, v - r), v + r)).
template <std::size_t P>
void add_play_pairs(const double* r, const double* w, double* z, const double* v, double* u, std::size_t n) noexcept {
  Pair zz[P], rr[P], ww[P];
  for (std::size_t j = 0; j < P; ++j) {
    zz[j] = Pair{z[2 * j], z[2 * j + 1]};
    rr[j] = Pair{r[2 * j], r[2 * j + 1]};
    ww[j] = Pair{w[2 * j], w[2 * j + 1]};
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Pair vk = {v[k], v[k]};
    Pair acc = {0.0, 0.0};
    for (std::size_t j = 0; j < P; ++j) {
      const Pair lo = vk - rr[j], hi = vk + rr[j];
      Pair x = zz[j] < lo ? lo : zz[j];
      x = hi < x ? hi : x;
      zz[j] = x;
      acc += ww[j] * x;
    }
    u[k] += acc[0] + acc[1];
  }
  for (std::size_t j = 0; j < P; ++j) {
    z[2 * j] = zz[j][0];
    z[2 * j + 1] = zz[j][1];
  }
}

// One play alone (an odd count's last).
void add_play(double r, double w, double* z, const double* v, double* u, std::size_t n) noexcept {
  double zz = *z;
  for (std::size_t k = 0; k < n; ++k) {
    zz = std::min(std::max(zz, v[k] - r), v[k] + r);
    u[k] += w * zz;
  }
  *z = zz;
}

// Every play, chunk by chunk: kPairs pairs per pass, the remaining pairs in one pass, an
// odd last play alone.
void add_all_plays(const std::vector<double>& r, const std::vector<double>& w, double* z, const double* v, double* u,
                   std::size_t n) noexcept {
  const std::size_t plays = r.size();
  for (std::size_t c = 0; c < n; c += kChunk) {
    const std::size_t m = std::min(kChunk, n - c);
    const double* vc = v + c;
    double* uc = u + c;
    std::size_t i = 0;
    for (; i + 2 * kPairs <= plays; i += 2 * kPairs) add_play_pairs<kPairs>(&r[i], &w[i], z + i, vc, uc, m);
    switch ((plays - i) / 2) {
      case 4: add_play_pairs<4>(&r[i], &w[i], z + i, vc, uc, m); break;
      case 3: add_play_pairs<3>(&r[i], &w[i], z + i, vc, uc, m); break;
      case 2: add_play_pairs<2>(&r[i], &w[i], z + i, vc, uc, m); break;
      case 1: add_play_pairs<1>(&r[i], &w[i], z + i, vc, uc, m); break;
      default: break;
    }
    i += 2 * ((plays - i) / 2);
    if (i < plays) add_play(r[i], w[i], z + i, vc, uc, m);
  }
}

}  // namespace

namespace {
// [output unit / input unit] the slopes a model may have: the backlash's m range
// (BacklashParams::check), for every kind.
constexpr double kMinSlope = 1e-12, kMaxSlope = 1e12;
}  // namespace

CheckResult PiParams::check() const {
  if (thresholds.empty()) return Problem{"thresholds", "[]", "must have at least one operator"};
  if (weights.size() != thresholds.size())
    return Problem{"weights", std::to_string(weights.size()) + " values",
                   "must have one per threshold (" + std::to_string(thresholds.size()) + ")"};
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    const double r = thresholds[i];
    if (!std::isfinite(r)) return number_problem(indexed("thresholds", i), r, "must be finite");
    if (!(r >= 0.0)) return number_problem(indexed("thresholds", i), r, "must be >= 0");
    if (i > 0 && !(r > thresholds[i - 1]))
      return number_problem(indexed("thresholds", i), r,
                            "must be > " + indexed("thresholds", i - 1) + " (" + message_number(thresholds[i - 1]) +
                                "): thresholds increase strictly");
  }
  double total = linear_gain;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const double w = weights[i];
    if (!std::isfinite(w)) return number_problem(indexed("weights", i), w, "must be finite");
    if (!(w >= 0.0)) return number_problem(indexed("weights", i), w, "must be >= 0");
    // The backlash's bound on m: beyond it w v, or the inverse's 1/w, leaves the range where
    // double precision means anything (a weight of 1e308 made every command 0, inf or a hang).
    if (w > kMaxSlope) return number_problem(indexed("weights", i), w, "must be <= 1e12");
    total += w;
  }
  if (!std::isfinite(linear_gain)) return number_problem("linear_gain", linear_gain, "must be finite");
  if (!(linear_gain >= 0.0)) return number_problem("linear_gain", linear_gain, "must be >= 0");
  if (linear_gain > kMaxSlope) return number_problem("linear_gain", linear_gain, "must be <= 1e12");
  if (!std::isfinite(offset)) return number_problem("offset", offset, "must be finite");
  if (!(total > 0.0))
    return number_problem("weights", total, "linear_gain + sum of weights must be > 0 (the output never moves)");
  if (total < kMinSlope || total > kMaxSlope)
    return number_problem("weights", total, "linear_gain + sum of weights must be in [1e-12, 1e12]");
  return std::nullopt;
}

void PiParams::validate(const std::string& where) const { throw_if(check(), where); }

PiParams PiParams::from_backlash(const BacklashParams& b) {
  PiParams p;
  p.thresholds = {(b.c_r - b.c_l) / 2.0};
  p.weights = {b.m};
  p.linear_gain = 0.0;
  p.offset = -b.m * (b.c_r + b.c_l) / 2.0;
  return p;
}

PiModel::PiModel(PiParams params) : p_(std::move(params)) {
  p_.validate();
  const std::size_t n = p_.thresholds.size();

  // The inverse operator (see the header): positive-weight operators relative to the first.
  std::vector<double> rho, c;
  std::vector<std::size_t> idx;
  if (p_.linear_gain > 0.0) {
    inv_.play = 0.0;
    rho.push_back(0.0);
    c.push_back(p_.linear_gain);
    idx.push_back(std::numeric_limits<std::size_t>::max());
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(p_.weights[i] > 0.0)) continue;
    if (idx.empty()) inv_.play = p_.thresholds[i];
    rho.push_back(p_.thresholds[i] - inv_.play);
    c.push_back(p_.weights[i]);
    idx.push_back(i);
  }
  double a = 0.0, sum_c_rho = 0.0;
  for (std::size_t j = 0; j < rho.size(); ++j) {
    const double a_prev = a;
    a += c[j];
    sum_c_rho += c[j] * rho[j];
    inv_.slopes.push_back(a);
    inv_.thresholds.push_back(j == 0 ? 0.0 : a * rho[j] - sum_c_rho);
    inv_.weights.push_back(j == 0 ? 1.0 / a : 1.0 / a - 1.0 / a_prev);
  }
  inv_.operators = idx;
}

HysteresisState PiModel::start(double v0, double u0) const {
  HysteresisState state;
  state.memory.resize(p_.thresholds.size());
  start_into(state, v0, u0);
  return state;
}

void PiModel::start_into(HysteresisState& state, double v0, double u0) const noexcept {
  const std::size_t n = p_.thresholds.size();
  double sum_w = 0.0, sum_wr = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum_w += p_.weights[i];
    sum_wr += p_.weights[i] * p_.thresholds[i];
  }
  const double target = u0 - p_.linear_gain * v0 - p_.offset;  // sum_i w_i z_i wanted
  const double s = sum_wr > 0.0 ? std::clamp((target - sum_w * v0) / sum_wr, -1.0, 1.0) : 0.0;
  for (std::size_t i = 0; i < n; ++i) state.memory[i] = v0 + s * p_.thresholds[i];
  state.v = v0;
}

double PiModel::step(HysteresisState& state, double v) const {
  const std::vector<double> u = apply({v}, state);
  return u.front();
}

std::vector<double> PiModel::apply(const std::vector<double>& v, HysteresisState& state) const {
  std::vector<double> u(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) u[k] = p_.linear_gain * v[k] + p_.offset;
  add_all_plays(p_.thresholds, p_.weights, state.memory.data(), v.data(), u.data(), v.size());
  if (!v.empty()) state.v = v.back();
  return u;
}

double PiModel::output_of(const HysteresisState& state) const noexcept {
  double u = p_.linear_gain * state.v + p_.offset;
  for (std::size_t i = 0; i < p_.thresholds.size(); ++i) u += p_.weights[i] * state.memory[i];
  return u;
}

double PiModel::inverse_step(HysteresisState& state, double u_d, double before, double* z, double* zi) const noexcept {
  const std::size_t m = inv_.weights.size();
  // The model's plays in the inverse's order; the linear term's "play" is the last input.
  for (std::size_t j = 0; j < m; ++j)
    z[j] = inv_.operators[j] < p_.thresholds.size() ? state.memory[inv_.operators[j]] : state.v;
  // z'_j = a_j z_j + sum_{i>j} c_i z_i, from the back.
  double tail = 0.0;
  for (std::size_t j = m; j-- > 0;) {
    zi[j] = inv_.slopes[j] * z[j] + tail;
    const double c = j == 0 ? inv_.slopes[0] : inv_.slopes[j] - inv_.slopes[j - 1];
    tail += c * z[j];
  }
  const double target = u_d - p_.offset;
  double y = 0.0;
  for (std::size_t j = 0; j < m; ++j)
    y += inv_.weights[j] * std::clamp(zi[j], target - inv_.thresholds[j], target + inv_.thresholds[j]);
  double v = y;
  if (inv_.play != 0.0) {
    // The play's exact inverse; the direction from the desired series (y rises with it,
    // and the model's state matches it only to rounding), held inside the band when still.
    if (u_d > before)
      v = y + inv_.play;
    else if (u_d < before)
      v = y - inv_.play;
    else
      v = std::clamp(state.v, y - inv_.play, y + inv_.play);
  }
  // step(state, v) without its output: the plays (as add_play moves them) and the input.
  for (std::size_t i = 0; i < p_.thresholds.size(); ++i)
    state.memory[i] = std::min(std::max(state.memory[i], v - p_.thresholds[i]), v + p_.thresholds[i]);
  state.v = v;
  return v;
}

std::vector<double> PiModel::inverse(const std::vector<double>& u_d, HysteresisState& state) const {
  std::vector<double> z(inv_.weights.size()), zi(inv_.weights.size());
  std::vector<double> v(u_d.size());
  // The output before the first sample: the direction at k = 0 is taken against it.
  const double u_before = output_of(state);
  for (std::size_t k = 0; k < u_d.size(); ++k)
    v[k] = inverse_step(state, u_d[k], k == 0 ? u_before : u_d[k - 1], z.data(), zi.data());
  return v;
}

double PiModel::width_at(double amplitude) const {
  const double a = std::abs(amplitude);
  // Rising from -A after a full stroke down: z_i = max(-A + r_i, v - r_i) (plays wider than
  // A never move and, centred, contribute 0). h = sup{v : u'(v) <= 0}; width 2h.
  auto rising = [&](double v) {
    double u = p_.linear_gain * v;
    for (std::size_t i = 0; i < p_.thresholds.size(); ++i)
      if (p_.thresholds[i] < a) u += p_.weights[i] * std::max(-a + p_.thresholds[i], v - p_.thresholds[i]);
    return u;
  };
  std::vector<double> points{-a, a};
  for (double r : p_.thresholds)
    if (r < a) points.push_back(2.0 * r - a);
  std::sort(points.begin(), points.end());
  for (std::size_t j = 1; j < points.size(); ++j) {
    const double f0 = rising(points[j - 1]), f1 = rising(points[j]);
    if (f1 > 0.0) {
      const double h = f0 >= 0.0 ? points[j - 1] : points[j - 1] + (0.0 - f0) / (f1 - f0) * (points[j] - points[j - 1]);
      return 2.0 * h;
    }
  }
  return 2.0 * a;
}

double PiModel::slope() const noexcept {
  double s = p_.linear_gain;
  for (double w : p_.weights) s += w;
  return s;
}

}  // namespace cablelash
