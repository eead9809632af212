// The generated C's state, reset and step per model and inverse. Each line of C repeats a
// line of lib/core in the same operation order (named beside it), so that the double build
// rounds exactly as compensate does; constants that compensate computes once (the band's
// centre, the PI's inverse operator, the filter's transition) are computed here by the same
// expressions and baked in.
#include <cmath>
#include <cstdio>
#include <limits>

#include <Eigen/Core>

#include "cablelash/core/format.hpp"
#include "cablelash/core/pi_model.hpp"
#include "export_c_emit.hpp"

namespace cablelash::export_c {

std::string Literals::operator()(double x) const {
  char buf[64];
  if (single())
    std::snprintf(buf, sizeof buf, "%af", static_cast<double>(static_cast<float>(x)));
  else
    std::snprintf(buf, sizeof buf, "%a", x);
  std::string s(buf);
  return s[0] == '-' ? "(" + s + ")" : s;  // "a - -0x1p+0" would read as a decrement
}

std::string Literals::array(const std::vector<double>& xs) const {
  std::string s = "{";
  for (std::size_t i = 0; i < xs.size(); ++i) s += (i ? ", " : "") + (*this)(xs[i]);
  return s + "}";
}

std::string filter_advance(const std::string& input) {
  // SecondOrderFilter::advance: state = equilibrium + phi (state - equilibrium), the
  // equilibrium [input, 0]; Eigen's 2x2 product sums phi(i,0) e0 + phi(i,1) e1.
  return "  {\n"
         "    const real_t e0 = s->x0 - " + input + ";\n"
         "    const real_t e1 = s->x1 - ZERO;\n"
         "    s->x0 = " + input + " + (PHI00 * e0 + PHI01 * e1);\n"
         "    s->x1 = ZERO + (PHI10 * e0 + PHI11 * e1);\n"
         "  }\n";
}

std::string indented(std::string text) {  // four more spaces on every line
  for (std::size_t at = 0; at < text.size(); at = text.find('\n', at) + 1) {
    text.insert(at, "    ");
    if (text.find('\n', at) == std::string::npos) break;
  }
  return text;
}

std::string constant(const Literals& lit, const char* name, double x) {
  return std::string("static const real_t ") + name + " = " + lit(x) + ";\n";
}

std::string filter_constants(const InverseOptions& o, const Compensator& comp, const Literals& lit) {
  const Eigen::Matrix2d& t = comp.filter().transition();  // computed by its construction at the period
  const std::vector<double> phi{t(0, 0), t(0, 1), t(1, 0), t(1, 1)};
  return "/* The smooth filter w^2 / (s^2 + 2 zeta w s + w^2), zeta " + format_number(o.zeta) + ", omega " +
         format_number(o.omega) + " rad/s, discretized exactly for a zero-order-held input over the period:\n"
         "   x+ = [u, 0] + PHI (x - [u, 0]), x = [y, dy/dt], PHI = e^{A h}. */\n" +
         constant(lit, "PHI00", phi[0]) + constant(lit, "PHI01", phi[1]) + constant(lit, "PHI10", phi[2]) +
         constant(lit, "PHI11", phi[3]);
}

std::string pi_start_reset(bool with_before) {
  // pi_inverse_start and PiModel::start: v0 the constant-gain input, the plays spread by one
  // s in [-1, 1] so the output is u_d0 where it can be.
  std::string r =
      "  int i;\n"
      "  const real_t v0 = (u_d0 - OFFSET) / SLOPE;\n"
      "  const real_t target = u_d0 - LINEAR_GAIN * v0 - OFFSET;\n"
      "  real_t sc = ZERO;\n"
      "  (void)side;\n"
      "  if (SUM_WR > ZERO) {\n"
      "    sc = (target - SUM_W * v0) / SUM_WR;\n"
      "    sc = clamp_r(sc, -ONE, ONE);\n"
      "  }\n"
      "  for (i = 0; i < NPLAYS; ++i) s->z[i] = v0 + sc * R[i];\n"
      "  s->v = v0;\n";
  if (with_before)  // PiModel::inverse: the output before the first sample
    r += "  {\n"
         "    real_t before = LINEAR_GAIN * s->v + OFFSET;\n"
         "    for (i = 0; i < NPLAYS; ++i) before += W[i] * s->z[i];\n"
         "    s->prev = before;\n"
         "  }\n";
  return r;
}

std::string pi_smooth_tail(std::size_t first_play) {
  // pi_inverse.cpp smooth_first_play: u_s = v - y of the first play (the model's own play,
  // the same recursion), filtered at rest at u_s[0]; v - u_s + F u_s.
  return "  {\n"
         "    const real_t u_s = v - s->z[" + std::to_string(first_play) + "];\n"
         "    if (!s->started) {\n"
         "      s->x0 = u_s;\n"
         "      s->x1 = ZERO;\n"
         "      s->started = 1;\n"
         "    } else {\n" +
         indented(filter_advance("s->last_u_s")) +
         "    }\n"
         "    s->last_u_s = u_s;\n"
         "    return v - u_s + s->x0;\n"
         "  }\n";
}

const char* kPiSmoothFields =
    "  PREFIX_real x0;    /* [input unit] the filter's output F(s) u_s */\n"
    "  PREFIX_real x1;    /* [input unit / s] its rate */\n"
    "  PREFIX_real last_u_s; /* [input unit] the offset held over this period */\n"
    "  int started;       /* 0 until the first sample set the filter at rest */\n";
const char* kPiSmoothReset = "  s->x0 = ZERO;\n  s->x1 = ZERO;\n  s->last_u_s = ZERO;\n  s->started = 0;\n";

ModelCode backlash_code(const BacklashParams& b, const ModelFile& file, const InverseOptions& o, double h,
                        const Compensator& comp, const Literals& lit) {
  ModelCode c;
  c.description = "backlash m " + format_number(b.m) + " " + file.output_unit + "/" + file.input_unit + ", c_r " +
                  format_number(b.c_r) + " " + file.input_unit + ", c_l " + format_number(b.c_l) + " " +
                  file.input_unit;
  const double centre = 0.5 * (b.c_r + b.c_l);  // inverse.cpp: the band's centre, u_s before any motion
  c.constants = "/* The backlash [input unit], its slope [output unit / input unit]. */\n" + constant(lit, "M", b.m) +
                constant(lit, "C_R", b.c_r) + constant(lit, "C_L", b.c_l) + constant(lit, "CENTRE", centre) +
                "/* [output unit] |change of u_d| at or below this counts as still. */\n" +
                constant(lit, "DEAD_BAND", o.dead_band);
  c.state_fields =
      "  PREFIX_real prev;  /* [output unit] the last desired output */\n"
      "  PREFIX_real held;  /* [input unit] u_s: c_r after a motion up, c_l after one down */\n";
  c.reset_body =
      "  s->prev = u_d0;\n"
      "  s->held = side > 0 ? C_R : (side < 0 ? C_L : CENTRE);\n";
  // inverse.cpp: the direction of the backward difference against the dead band; u_s held.
  std::string step =
      "  const real_t d = u_d - s->prev;\n"
      "  real_t v = u_d / M;\n"
      "  s->prev = u_d;\n"
      "  if (d > DEAD_BAND) s->held = C_R;\n"
      "  else if (d < -DEAD_BAND) s->held = C_L;\n";
  switch (o.kind) {
    case InverseKind::none:
      step += "  v += CENTRE;\n";
      break;
    case InverseKind::exact:
      step += "  v += s->held;\n";
      break;
    case InverseKind::zhou: {
      c.needs_libm = true;
      c.constants += "/* zhou: the gain on the desired rate [s / output unit] and the period [s]. */\n" +
                     constant(lit, "K", o.k) + constant(lit, "PERIOD", h) + constant(lit, "HALF", 0.5) +
                     constant(lit, "ONE", 1.0);
      // inverse.cpp: rate = difference / step; chi_r = (1 + tanh(k rate)) / 2.
      step += std::string("  {\n") +
              "    const real_t rate = d / PERIOD;\n"
              "    const real_t chi_r = HALF * (ONE + " + (lit.single() ? "tanhf" : "tanh") + "(K * rate));\n"
              "    v += chi_r * C_R + (ONE - chi_r) * C_L;\n"
              "  }\n";
      break;
    }
    case InverseKind::smooth:
      c.constants += constant(lit, "ZERO", 0.0) + filter_constants(o, comp, lit);
      c.state_fields +=
          "  PREFIX_real x0;    /* [input unit] the filter's output F(s) u_s */\n"
          "  PREFIX_real x1;    /* [input unit / s] its rate */\n";
      c.reset_body += "  s->x0 = s->held;\n  s->x1 = ZERO;\n";
      // The output before this sample's u_s is applied (y_k), then the filter advanced
      // over the period with it held.
      step += "  v += s->x0;\n" + filter_advance("s->held");
      break;
  }
  c.step_body = step + "  return v;\n";
  return c;
}

ModelCode pi_code(const PiParams& p, const ModelFile& file, const InverseOptions& o, double h, const Compensator& comp,
                  const Literals& lit) {
  const PiModel& model = *comp.pi_model();
  const PiModel::InverseOperator& inv = model.inverse_operator();
  ModelCode c;
  const std::size_t n = p.thresholds.size(), m = inv.weights.size();
  c.description = "pi " + std::to_string(n) + " operators, linear gain " + format_number(p.linear_gain) + " " +
                  file.output_unit + "/" + file.input_unit + ", offset " + format_number(p.offset) + " " +
                  file.output_unit;
  c.constants = "/* The PI: offset d [output unit], slope g + sum w_i [output unit / input unit]. */\n" +
                constant(lit, "OFFSET", p.offset) + constant(lit, "SLOPE", model.slope());
  c.state_fields = "  PREFIX_real prev;  /* [output unit] the last desired output (the output before the first) */\n";
  if (o.kind == InverseKind::none) {
    c.reset_body = "  (void)side;\n  s->prev = u_d0;\n";
    c.step_body = "  s->prev = u_d;\n  return (u_d - OFFSET) / SLOPE;\n";  // pi_inverse.cpp: none
    return c;
  }
  // PiModel::start's sums, in its order.
  double sum_w = 0.0, sum_wr = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sum_w += p.weights[i];
    sum_wr += p.weights[i] * p.thresholds[i];
  }
  std::vector<double> op(m), c_j(m);
  for (std::size_t j = 0; j < m; ++j) {
    op[j] = inv.operators[j] < n ? static_cast<double>(inv.operators[j]) : -1.0;
    c_j[j] = j == 0 ? inv.slopes[0] : inv.slopes[j] - inv.slopes[j - 1];
  }
  std::string ops = "{";
  for (std::size_t j = 0; j < m; ++j) ops += (j ? ", " : "") + std::to_string(static_cast<int>(op[j]));
  ops += "}";
  const std::string N = std::to_string(n), Mi = std::to_string(m);
  c.constants += constant(lit, "ZERO", 0.0) + constant(lit, "LINEAR_GAIN", p.linear_gain) + constant(lit, "SUM_W", sum_w) +
                 constant(lit, "SUM_WR", sum_wr) +
                 (inv.play != 0.0 ? constant(lit, "PLAY", inv.play) : std::string()) + constant(lit, "ONE", 1.0) +
                 "#define NPLAYS " + N + "\n#define NINV " + Mi + "\n" +
                 "/* The plays: thresholds r_i [input unit], weights w_i [output unit / input unit]. */\n"
                 "static const real_t R[NPLAYS] = " + lit.array(p.thresholds) + ";\n" +
                 "static const real_t W[NPLAYS] = " + lit.array(p.weights) + ";\n" +
                 "/* The inverse operator (pi_model.hpp): per term j the play it reads (-1: the linear\n"
                 "   term, the last input), a_j, c_j, r'_j [output unit], w'_j [input unit / output unit]. */\n"
                 "static const int INV_OP[NINV] = " + ops + ";\n" +
                 "static const real_t INV_SLOPE[NINV] = " + lit.array(inv.slopes) + ";\n" +
                 "static const real_t INV_C[NINV] = " + lit.array(c_j) + ";\n" +
                 "static const real_t INV_R[NINV] = " + lit.array(inv.thresholds) + ";\n" +
                 "static const real_t INV_W[NINV] = " + lit.array(inv.weights) + ";\n" +
                 "/* std::clamp: lo below it, hi above it. */\n"
                 "static real_t clamp_r(real_t x, real_t lo, real_t hi) { return x < lo ? lo : (hi < x ? hi : x); }\n";
  c.state_fields += "  PREFIX_real z[" + N + "];  /* [input unit] the model's plays */\n"
                    "  PREFIX_real v;     /* [input unit] the last command */\n";
  c.reset_body = pi_start_reset(true);
  // PiModel::inverse, one sample; then PiModel::step's plays (max, then min).
  std::string step =
      "  int i, j;\n"
      "  real_t zl[NINV], zi[NINV], tail = ZERO, y = ZERO, v, target;\n"
      "  for (j = 0; j < NINV; ++j) zl[j] = INV_OP[j] >= 0 ? s->z[INV_OP[j]] : s->v;\n"
      "  for (j = NINV; j-- > 0;) {\n"
      "    zi[j] = INV_SLOPE[j] * zl[j] + tail;\n"
      "    tail += INV_C[j] * zl[j];\n"
      "  }\n"
      "  target = u_d - OFFSET;\n"
      "  for (j = 0; j < NINV; ++j) y += INV_W[j] * clamp_r(zi[j], target - INV_R[j], target + INV_R[j]);\n";
  if (inv.play == 0.0)
    step += "  v = y;\n";
  else
    step +=
        "  if (u_d > s->prev) v = y + PLAY;\n"
        "  else if (u_d < s->prev) v = y - PLAY;\n"
        "  else v = clamp_r(s->v, y - PLAY, y + PLAY);\n";
  step +=
      "  s->prev = u_d;\n"
      "  for (i = 0; i < NPLAYS; ++i) {\n"
      "    const real_t lo = v - R[i], hi = v + R[i];\n"
      "    real_t x = s->z[i] < lo ? lo : s->z[i];\n"
      "    s->z[i] = hi < x ? hi : x;\n"
      "  }\n"
      "  s->v = v;\n";
  (void)h;
  if (o.kind == InverseKind::smooth && inv.play != 0.0) {
    c.constants += filter_constants(o, comp, lit);
    c.state_fields += kPiSmoothFields;
    c.reset_body += kPiSmoothReset;
    step += pi_smooth_tail(inv.operators.front());
  } else {
    step += "  return v;\n";
  }
  c.step_body = step;
  return c;
}

}  // namespace cablelash::export_c
