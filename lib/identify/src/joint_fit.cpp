#include "cablelash/identify/joint_fit.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/identify/rate_pi_fit.hpp"
#include "cablelash/identify/validate.hpp"

namespace cablelash {

namespace {

double mean_period(const JointLog& l) {
  const double dt = (l.t.back() - l.t.front()) / static_cast<double>(l.t.size() - 1);
  if (!std::isfinite(dt) || !(dt > 0.0)) throw DataError(l.name + ": the time column does not increase: no sample period");
  return dt;
}

/// The logs' first `share` of samples each (all with share 1), concatenated, and where each starts.
struct Stacked {
  std::vector<double> v, u, factors;
  std::vector<std::size_t> segments;
};

Stacked stack(const std::vector<const JointLog*>& logs, const std::vector<std::size_t>& counts,
              const std::vector<std::vector<double>>* rates, double beta, double scale) {
  Stacked s;
  for (std::size_t j = 0; j < logs.size(); ++j) {
    s.segments.push_back(s.v.size());
    s.v.insert(s.v.end(), logs[j]->v.begin(), logs[j]->v.begin() + static_cast<std::ptrdiff_t>(counts[j]));
    s.u.insert(s.u.end(), logs[j]->u.begin(), logs[j]->u.begin() + static_cast<std::ptrdiff_t>(counts[j]));
    if (rates != nullptr)
      for (std::size_t k = 0; k < counts[j]; ++k) s.factors.push_back(1.0 + beta * (*rates)[j][k] / scale);
  }
  return s;
}

std::shared_ptr<const HysteresisModel> model_of(const ModelFile& f, double offset, double dt) {
  ModelFile g = f;
  if (auto* p = std::get_if<PiParams>(&g.params)) p->offset = offset;
  if (auto* p = std::get_if<RatePiParams>(&g.params)) p->pi.offset = offset;
  return g.model_at(dt);
}

}  // namespace

std::shared_ptr<const HysteresisModel> JointFit::model_at(double offset, double sample_period_s) const {
  return model_of(file, offset, sample_period_s);
}

JointFit fit_joint_pi(const std::vector<const JointLog*>& logs, const JointFitOptions& o) {
  if (logs.empty()) throw FieldError(Problem{"logs", "", "give at least one log"});
  if (o.spec.kind != "pi") throw FieldError(Problem{"model", o.spec.describe(), "a joint PI fit takes pi or pi:rate"});
  JointFit out;
  out.model = o.spec.rate ? "pi:rate" : "pi";
  std::vector<std::size_t> all;
  for (const JointLog* l : logs) {
    if (l->t.size() < 20 || l->v.size() != l->t.size() || l->u.size() != l->t.size())
      throw DataError(l->name + ": a joint fit needs at least 20 samples of time, input and output per log");
    all.push_back(l->t.size());
    out.sample_periods.push_back(mean_period(*l));
  }
  PiFitOptions base;
  base.operators = o.spec.operators;
  base.loss = o.loss;
  base.shared_offset = o.shared_offset;
  {
    const Stacked s = stack(logs, all, nullptr, 0.0, 1.0);
    base.thresholds = o.thresholds.empty() ? even_thresholds(s.v, o.spec.operators) : o.thresholds;
  }
  if (!o.spec.rate) {
    Stacked s = stack(logs, all, nullptr, 0.0, 1.0);
    PiFitOptions f = base;
    f.segments = s.segments;
    out.fit = fit_pi(s.v, s.u, f);
    out.file = ModelFile{out.fit.params, o.input_unit, o.output_unit};
  } else {
    // Each log's causal rate at its own period; one rate scale for all (the median |dv/dt| > 0).
    std::vector<std::vector<double>> rates;
    std::vector<double> moving;
    for (std::size_t j = 0; j < logs.size(); ++j) {
      const std::size_t w = rate_window_samples(o.spec.rate_window_s, out.sample_periods[j]);
      rates.push_back(causal_rates(logs[j]->v, out.sample_periods[j], w));
      for (double x : rates.back())
        if (x > 0.0) moving.push_back(x);
    }
    if (moving.empty()) throw DataError("the logs' input never moves: a rate-dependent PI has no rate scale");
    std::nth_element(moving.begin(), moving.begin() + static_cast<std::ptrdiff_t>(moving.size() / 2), moving.end());
    const double scale = moving[moving.size() / 2];
    RatePiParams rp;
    rp.rate_scale = scale;
    rp.rate_window_s = o.spec.rate_window_s;
    const RatePiFitOptions defaults;
    // The weights at a rate gain, fitted on the first `counts[j]` samples of each of the logs
    // `ids` (the thresholds evenly over those logs' range unless given; the rate scale held
    // at all the logs' one, so a gain means the same in every fit).
    auto fit_at = [&](const std::vector<std::size_t>& ids, const std::vector<std::size_t>& counts, double beta) {
      std::vector<const JointLog*> sub;
      std::vector<std::vector<double>> sub_rates;
      for (std::size_t j : ids) sub.push_back(logs[j]), sub_rates.push_back(rates[j]);
      Stacked s = stack(sub, counts, &sub_rates, beta, scale);
      PiFitOptions f = base;
      if (o.thresholds.empty() && ids.size() != logs.size()) f.thresholds = even_thresholds(s.v, o.spec.operators);
      f.segments = s.segments;
      f.threshold_factors = std::move(s.factors);
      return fit_pi(s.v, s.u, f);
    };
    auto simulate = [&](const PiParams& pi, double offset, double beta, std::size_t j, std::size_t count) {
      RatePiParams q = rp;
      q.pi = pi;
      q.pi.offset = offset;
      q.rate_gain = beta;
      const std::vector<double> vj(logs[j]->v.begin(), logs[j]->v.begin() + static_cast<std::ptrdiff_t>(count));
      return RatePiModel(q, out.sample_periods[j]).apply_from(vj, logs[j]->u.front());
    };
    // The leave-one-log-out's tracked offset needs each log's input period (two cycles or
    // more, shorter than the log); logs without one keep the rolling origin.
    std::vector<double> frequency;
    bool periodic = logs.size() >= 2;
    for (const JointLog* l : logs) {
      frequency.push_back(periodic ? input_cycles(l->t, l->v).frequency_hz : 0.0);
      periodic = periodic && frequency.back() > 0.0 && 1.0 / frequency.back() < l->t.back() - l->t.front();
    }
    std::function<double(double)> score;
    if (periodic) {
      // beta's score: a leave-one-log-out within the logs given, as validate --leave-one-out
      // scores (each log fitted on the others, simulated from its own first output at their
      // mean offset, the offset tracked over one input period); the mean of the logs' rms.
      // A rolling origin within each log rewards the gain that follows the log's own later
      // cycles; across the catheter's 0.1-0.5 Hz logs a smaller gain generalises
      // (docs/models.md: the leave-one-log-out mean 0.378 against 0.451 deg).
      out.rate_gain_rule = "leave-one-log-out";
      const OffsetMode track = OffsetMode::parse("track");
      score = [&, track](double beta) {
        std::vector<double> e(logs.size());
        tbb::parallel_for(std::size_t{0}, logs.size(), [&](std::size_t i) {
          std::vector<std::size_t> ids, counts;
          for (std::size_t j = 0; j < logs.size(); ++j)
            if (j != i) ids.push_back(j), counts.push_back(logs[j]->t.size());
          const PiFitResult r = fit_at(ids, counts, beta);
          const std::vector<double> y = simulate(r.params, r.params.offset, beta, i, logs[i]->t.size());
          e[i] = score_offset(logs[i]->t, y, logs[i]->u, track, frequency[i]).rms;
        });
        double sum = 0.0;
        for (double x : e) sum += x;  // in the logs' order: the same on any thread count
        const double mean = sum / static_cast<double>(e.size());
        out.search.emplace_back(beta, mean);
        return mean;
      };
    } else {
      // One log (or one without an input period): beta's score by a rolling origin within
      // each log, for each split fitted on every log's share before it and simulated (each
      // at its own offset) and scored up to the next split.
      out.rate_gain_rule = "rolling-origin";
      const std::vector<double>& splits = defaults.selection_splits;
      score = [&](double beta) {
        double ss = 0.0, m = 0.0;
        for (std::size_t si = 0; si < splits.size(); ++si) {
          std::vector<std::size_t> ids, cut, next;
          for (std::size_t j = 0; j < logs.size(); ++j) {
            const auto n = static_cast<double>(logs[j]->t.size());
            ids.push_back(j);
            cut.push_back(static_cast<std::size_t>(splits[si] * n));
            next.push_back(si + 1 < splits.size() ? static_cast<std::size_t>(splits[si + 1] * n) : logs[j]->t.size());
          }
          const PiFitResult r = fit_at(ids, cut, beta);
          for (std::size_t j = 0; j < logs.size(); ++j) {
            const std::vector<double> y = simulate(r.params, r.offsets[j], beta, j, next[j]);
            for (std::size_t k = cut[j]; k < next[j]; ++k) ss += (y[k] - logs[j]->u[k]) * (y[k] - logs[j]->u[k]);
            m += static_cast<double>(next[j] - cut[j]);
          }
        }
        const double e = std::sqrt(ss / m);
        out.search.emplace_back(beta, e);
        return e;
      };
    }
    const std::vector<double>& grid = defaults.rate_gains;
    std::size_t best = 0;
    std::vector<double> e(grid.size());
    for (std::size_t i = 0; i < grid.size(); ++i) {
      e[i] = score(grid[i]);
      if (e[i] < e[best]) best = i;
    }
    double beta = grid[best], beta_e = e[best];
    // Golden section between the best grid point's neighbours, as fit_rate_pi.
    double a = grid[best > 0 ? best - 1 : best], b = grid[best + 1 < grid.size() ? best + 1 : best];
    const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
    double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
    double f1 = score(x1), f2 = score(x2);
    for (int it = 0; it < defaults.golden_iterations && b - a > 1e-4; ++it) {
      if (f1 < f2) {
        b = x2, x2 = x1, f2 = f1;
        x1 = b - ratio * (b - a);
        f1 = score(x1);
      } else {
        a = x1, x1 = x2, f1 = f2;
        x2 = a + ratio * (b - a);
        f2 = score(x2);
      }
    }
    for (const auto& [x, f] : {std::pair{x1, f1}, std::pair{x2, f2}})
      if (f < beta_e) beta = x, beta_e = f;
    out.selection_rms = beta_e;
    Stacked s = stack(logs, all, &rates, beta, scale);
    PiFitOptions f = base;
    f.segments = s.segments;
    f.threshold_factors = std::move(s.factors);
    out.fit = fit_pi(s.v, s.u, f);
    rp.pi = out.fit.params;
    rp.rate_gain = beta;
    out.file = ModelFile{rp, o.input_unit, o.output_unit};
  }
  // Each log from its own first output at its own offset: sums of squares add.
  double ss = 0.0, n = 0.0;
  for (std::size_t j = 0; j < logs.size(); ++j) {
    const auto m = out.model_at(out.fit.offsets[j], out.sample_periods[j]);
    const std::vector<double> y = m->apply_from(logs[j]->v, logs[j]->u.front());
    double sj = 0.0;
    for (std::size_t k = 0; k < y.size(); ++k) sj += (y[k] - logs[j]->u[k]) * (y[k] - logs[j]->u[k]);
    out.log_rms.push_back(std::sqrt(sj / static_cast<double>(y.size())));
    ss += sj;
    n += static_cast<double>(y.size());
  }
  out.rms = std::sqrt(ss / n);
  return out;
}

std::vector<LeftOut> leave_one_out(const std::vector<JointLog>& logs, const JointFitOptions& options,
                                   const OffsetMode& mode, unsigned threads) {
  if (logs.size() < 2) throw UsageError("--leave-one-out: give at least two logs");
  const std::size_t n = logs.size();
  std::vector<LeftOut> out(n);
  std::vector<std::exception_ptr> failures(n);
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : static_cast<int>(threads));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      try {
        std::vector<const JointLog*> others;
        for (std::size_t j = 0; j < n; ++j)
          if (j != i) others.push_back(&logs[j]);
        const JointFit fit = fit_joint_pi(others, options);
        const JointLog& l = logs[i];
        const double dt = (l.t.back() - l.t.front()) / static_cast<double>(l.t.size() - 1);
        const std::vector<double> y = fit.model_at(fit.fit.params.offset, dt)->apply_from(l.v, l.u.front());
        out[i].log = l.name;
        out[i].fit_offset = fit.fit.params.offset;
        out[i].score = score_offset(l.t, y, l.u, mode, input_cycles(l.t, l.v).frequency_hz);
      } catch (...) {
        failures[i] = std::current_exception();
      }
    });
  });
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);
  return out;
}

std::pair<double, double> mean_and_worst(const std::vector<LeftOut>& scores) {
  double sum = 0.0, worst = 0.0;
  for (const LeftOut& s : scores) {
    sum += s.score.rms;
    worst = std::max(worst, s.score.rms);
  }
  return {scores.empty() ? 0.0 : sum / static_cast<double>(scores.size()), worst};
}

}  // namespace cablelash
