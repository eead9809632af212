// The rate-dependent PI's generated step: RatePiModel::inverse_step (rate_pi_model.cpp)
// line for line, its breakpoints sorted (insertion sort: the same order of distinct
// values as std::sort) and searched with libstdc++'s lower_bound / upper_bound loops, the
// rate window as a ring of the last W + 1 inputs (command) or desired outputs (desired).
#include <string>

#include "cablelash/core/format.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "export_c_emit.hpp"

namespace cablelash::export_c {

ModelCode rate_pi_code(const RatePiParams& p, const ModelFile& file, const InverseOptions& o, double h,
                       RateSource rate_from, const Compensator& comp, const Literals& lit) {
  const RatePiModel& model = *comp.rate_pi_model();  // at h, the Compensator's fixed period
  const PiModel& classical = *comp.pi_model();
  const PiModel::InverseOperator& inv = classical.inverse_operator();
  const std::size_t n = p.pi.thresholds.size(), window = model.window_samples();
  ModelCode c;
  c.description = "rate-dependent pi " + std::to_string(n) + " operators, linear gain " +
                  format_number(p.pi.linear_gain) + " " + file.output_unit + "/" + file.input_unit + ", offset " +
                  format_number(p.pi.offset) + " " + file.output_unit + ", rate gain " + format_number(p.rate_gain) +
                  ", rate scale " + format_number(p.rate_scale) + " " + file.input_unit + "/s, window " +
                  format_number(p.rate_window_s) + " s = " + std::to_string(window) + " samples of " +
                  format_number(h) + " s";
  c.constants = "/* The PI: offset d [output unit], slope g + sum w_i [output unit / input unit]. */\n" +
                constant(lit, "OFFSET", p.pi.offset) + constant(lit, "SLOPE", model.slope());
  c.state_fields = "  PREFIX_real prev;  /* [output unit] the last desired output */\n";
  if (o.kind == InverseKind::none) {
    c.reset_body = "  (void)side;\n  s->prev = u_d0;\n";
    c.step_body = "  s->prev = u_d;\n  return (u_d - OFFSET) / SLOPE;\n";  // pi_inverse.cpp: none
    return c;
  }
  if (window + 1 > 65536)
    throw FieldError(Problem{"rate_window_s", format_number(p.rate_window_s),
                             "is " + std::to_string(window) + " samples at " + format_number(1.0 / h) +
                                 " Hz: the generated state would hold more than 65536 of them; lower the rate"});
  double sum_w = 0.0, sum_wr = 0.0;  // PiModel::start's sums, in its order
  for (std::size_t i = 0; i < n; ++i) {
    sum_w += p.pi.weights[i];
    sum_wr += p.pi.weights[i] * p.pi.thresholds[i];
  }
  std::string pos = "{";
  std::size_t positive = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (p.pi.weights[i] > 0.0) pos += (positive++ ? ", " : "") + std::to_string(i);
  pos += "}";
  const std::size_t nb = positive > 0 ? 2 * positive : 1;
  // The thresholds' factor's constants, by the model's own expressions.
  const double window_dt = static_cast<double>(window) * h;  // threshold_factor's W dt
  const double rate_per_output =
      p.rate_gain / (static_cast<double>(window) * h * model.slope() * p.rate_scale);  // inverse_from_desired_rate's
  c.constants += constant(lit, "ZERO", 0.0) + constant(lit, "ONE", 1.0) + constant(lit, "HALF", 0.5) +
                 constant(lit, "LINEAR_GAIN", p.pi.linear_gain) + constant(lit, "SUM_W", sum_w) +
                 constant(lit, "SUM_WR", sum_wr) +
                 (rate_from == RateSource::command
                      ? constant(lit, "RATE_GAIN", p.rate_gain) + constant(lit, "RATE_SCALE", p.rate_scale) +
                            constant(lit, "WINDOW_DT", window_dt)
                      : constant(lit, "RATE_PER_OUTPUT", rate_per_output)) +
                 "#define NPLAYS " + std::to_string(n) + "\n#define NPOS " + std::to_string(positive) +
                 "\n#define NB " + std::to_string(nb) + "\n#define NHIST " + std::to_string(window + 1) + "\n" +
                 "/* The plays: thresholds r_i at zero rate [input unit], weights w_i; the plays of positive\n"
                 "   weight (their z_i -+ f r_i are the breakpoints). */\n"
                 "static const real_t R[NPLAYS] = " + lit.array(p.pi.thresholds) + ";\n" +
                 "static const real_t W[NPLAYS] = " + lit.array(p.pi.weights) + ";\n" +
                 (positive > 0 ? "static const int POS[NPOS] = " + pos + ";\n" : std::string()) +
                 "/* std::clamp: lo below it, hi above it. */\n"
                 "static real_t clamp_r(real_t x, real_t lo, real_t hi) { return x < lo ? lo : (hi < x ? hi : x); }\n"
                 "static real_t abs_r(real_t x) { return x < ZERO ? -x : x; }\n"
                 "/* u(x) with the plays at this sample's thresholds f r_i. */\n"
                 "static real_t output_at(const PREFIX_state *s, real_t x, real_t f) {\n"
                 "  int i;\n"
                 "  real_t u = LINEAR_GAIN * x + OFFSET;\n"
                 "  for (i = 0; i < NPLAYS; ++i) u += W[i] * clamp_r(s->z[i], x - f * R[i], x + f * R[i]);\n"
                 "  return u;\n"
                 "}\n"
                 "/* libstdc++'s std::lower_bound and std::upper_bound, the same halvings. */\n"
                 "static int lower_bound_r(const real_t *a, int len, real_t x) {\n"
                 "  int first = 0;\n"
                 "  while (len > 0) {\n"
                 "    const int half = len >> 1, mid = first + half;\n"
                 "    if (a[mid] < x) {\n"
                 "      first = mid + 1;\n"
                 "      len = len - half - 1;\n"
                 "    } else {\n"
                 "      len = half;\n"
                 "    }\n"
                 "  }\n"
                 "  return first;\n"
                 "}\n"
                 "static int upper_bound_r(const real_t *a, int len, real_t x) {\n"
                 "  int first = 0;\n"
                 "  while (len > 0) {\n"
                 "    const int half = len >> 1, mid = first + half;\n"
                 "    if (x < a[mid]) {\n"
                 "      len = half;\n"
                 "    } else {\n"
                 "      first = mid + 1;\n"
                 "      len = len - half - 1;\n"
                 "    }\n"
                 "  }\n"
                 "  return first;\n"
                 "}\n"
                 "/* The input where u = u_d on the curve through (b, ub), outside with the slope. */\n"
                 "static real_t solve(const real_t *b, const real_t *ub, int index, real_t u_d) {\n"
                 "  if (index == 0) return b[0] - (ub[0] - u_d) / SLOPE;\n"
                 "  if (index == NB) return b[NB - 1] + (u_d - ub[NB - 1]) / SLOPE;\n"
                 "  return b[index - 1] + (u_d - ub[index - 1]) / (ub[index] - ub[index - 1]) * (b[index] - b[index - 1]);\n"
                 "}\n";
  const bool by_command = rate_from == RateSource::command;
  c.state_fields +=
      "  PREFIX_real z[" + std::to_string(n) + "];  /* [input unit] the model's plays */\n"
      "  PREFIX_real v;     /* [input unit] the last command */\n"
      "  PREFIX_real hist[" + std::to_string(window + 1) + "];  /* the last W + 1 " +
      (by_command ? "commands [input unit]" : "desired outputs [output unit]") + ", a ring */\n"
      "  int newest;        /* hist's index of the last one */\n";
  // pi_inverse_start(RatePiModel): the classical start, the window filled with v0 (the
  // command's rate) or, for the desired rate, with u_d0 (the samples before the first).
  c.reset_body = pi_start_reset(false) + "  for (i = 0; i < NHIST; ++i) s->hist[i] = " + (by_command ? "v0" : "u_d0") +
                 ";\n  s->newest = NHIST - 1;\n  s->prev = u_d0;\n";
  std::string step =
      "  int i, j, m = 0;\n"
      "  real_t b[NB], ub[NB], f, lo, hi, v;\n"
      "  const int oldest = s->newest + 1 == NHIST ? 0 : s->newest + 1;\n";
  if (by_command)  // RatePiModel::threshold_factor
    step += "  {\n"
            "    const real_t rate = abs_r(s->hist[s->newest] - s->hist[oldest]) / WINDOW_DT;\n"
            "    f = ONE + RATE_GAIN * rate / RATE_SCALE;\n"
            "  }\n";
  else  // RatePiModel::inverse_from_desired_rate
    step += "  f = ONE + RATE_PER_OUTPUT * abs_r(s->hist[s->newest] - s->hist[oldest]);\n";
  // RatePiModel::inverse_step.
  if (positive > 0)
    step += "  for (j = 0; j < NPOS; ++j) {\n"
            "    b[m++] = s->z[POS[j]] - f * R[POS[j]];\n"
            "    b[m++] = s->z[POS[j]] + f * R[POS[j]];\n"
            "  }\n";
  else
    step += "  b[m++] = s->v;\n";
  step +=
      "  for (i = 1; i < m; ++i) {  /* sorted */\n"
      "    const real_t x = b[i];\n"
      "    for (j = i; j > 0 && x < b[j - 1]; --j) b[j] = b[j - 1];\n"
      "    b[j] = x;\n"
      "  }\n"
      "  for (j = 0; j < NB; ++j) ub[j] = output_at(s, b[j], f);\n"
      "  lo = solve(b, ub, lower_bound_r(ub, NB, u_d), u_d);\n"
      "  hi = solve(b, ub, upper_bound_r(ub, NB, u_d), u_d);\n"
      "  v = lo < hi ? clamp_r(s->v, lo, hi) : HALF * (lo + hi);\n"
      "  for (i = 0; i < NPLAYS; ++i) s->z[i] = clamp_r(s->z[i], v - f * R[i], v + f * R[i]);\n"
      "  s->v = v;\n"
      "  s->newest = oldest;\n"
      "  s->hist[oldest] = " + std::string(by_command ? "v" : "u_d") + ";\n"
      "  s->prev = u_d;\n";
  if (o.kind == InverseKind::smooth && inv.play != 0.0) {
    // pi_inverse.cpp: the first play at its widened threshold f r_1 along the command is the
    // model's own play inv.operators[0] (the same clamp, the same f * r).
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
