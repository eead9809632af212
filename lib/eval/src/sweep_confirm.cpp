#include "cablelash/eval/sweep_confirm.hpp"

#include <algorithm>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

void ConfirmRequest::validate(const SweepSettings& settings) const {
  if (k == 0) throw UsageError("--confirm: must be a count > 0, got 0");
  if (settings.adaptive) throw UsageError("--confirm: confirms a fixed inverse's (zeta, omega); not with --adaptive rls");
  if (plant == settings.setup.plant)
    throw UsageError("--confirm-plant: " + to_string(plant) + " is the sweep's own plant; confirm on the other one");
  if (plant == PlantKind::cable && settings.setup.actuator_model)
    throw UsageError("--confirm-plant cable: the cable plant has the scenario's motor, not --actuator's");
}

ConfirmReport confirm_sweep(const SweepSettings& settings, const std::vector<SweepRow>& rows,
                            const SweepObjective& objective, const ConfirmRequest& request) {
  request.validate(settings);
  ConfirmReport report;
  report.screening_plant = settings.setup.plant;
  report.plant = request.plant;
  std::vector<const SweepRow*> ranked;
  for (const SweepRow& r : rows)
    if (r.ok() && r.point.kind == InverseKind::smooth && objective.feasible(r.metrics)) ranked.push_back(&r);
  // Ties broken by run number: the ranking is the table's, whatever the order of the rows.
  std::stable_sort(ranked.begin(), ranked.end(), [&](const SweepRow* a, const SweepRow* b) {
    const double va = objective.value(a->metrics), vb = objective.value(b->metrics);
    return va != vb ? va < vb : a->point.run < b->point.run;
  });
  if (ranked.size() > request.k) ranked.resize(request.k);
  SweepSettings on = settings;
  on.setup.plant = request.plant;
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    ConfirmedPoint p;
    p.screening = *ranked[i];
    p.screening_rank = i + 1;
    p.confirmed = run_point(on, ranked[i]->point);
    report.points.push_back(std::move(p));
  }
  for (const SweepRow& r : rows)
    if (r.point.kind == InverseKind::none || r.point.kind == InverseKind::exact) {
      ConfirmedPoint b;
      b.screening = r;
      b.confirmed = run_point(on, r.point);
      report.baselines.push_back(std::move(b));
    }
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < report.points.size(); ++i)
    if (report.points[i].confirmed.ok() && objective.feasible(report.points[i].confirmed.metrics)) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return objective.value(report.points[a].confirmed.metrics) < objective.value(report.points[b].confirmed.metrics);
  });
  for (std::size_t r = 0; r < order.size(); ++r) report.points[order[r]].confirmed_rank = r + 1;
  if (!order.empty()) report.best = order.front();
  return report;
}

nlohmann::json to_json(const ConfirmReport& report, const SweepObjective& objective) {
  nlohmann::json points = nlohmann::json::array();
  for (const ConfirmedPoint& p : report.points) {
    nlohmann::json j = {{"zeta", p.screening.point.zeta},
                        {"omega_rad_s", p.screening.point.omega},
                        {"run", p.screening.point.run},
                        {"screening_rank", p.screening_rank},
                        {"screening", to_json(p.screening)},
                        {"confirmed", to_json(p.confirmed)},
                        {"confirmed_rank", p.confirmed_rank ? nlohmann::json(*p.confirmed_rank) : nlohmann::json(nullptr)}};
    j["confirmed"]["feasible"] = p.confirmed.ok() && objective.feasible(p.confirmed.metrics);
    points.push_back(std::move(j));
  }
  nlohmann::json baselines = nlohmann::json::array();
  const double best_value =
      report.best ? objective.value(report.points[*report.best].confirmed.metrics) : 0.0;
  for (const ConfirmedPoint& b : report.baselines) {
    nlohmann::json j = to_json(b.confirmed);
    if (b.confirmed.ok())
      j["ratio_to_best"] = report.best && best_value > 0.0 ? nlohmann::json(objective.value(b.confirmed.metrics) / best_value)
                                                           : nlohmann::json(nullptr);
    baselines.push_back(std::move(j));
  }
  return {{"screening_plant", to_string(report.screening_plant)},
          {"plant", to_string(report.plant)},
          {"k", report.points.size()},
          {"points", points},
          {"baselines", baselines},
          {"best", report.best ? to_json(report.points[*report.best].confirmed) : nlohmann::json(nullptr)},
          {"best_screening_rank",
           report.best ? nlohmann::json(report.points[*report.best].screening_rank) : nlohmann::json(nullptr)}};
}

}  // namespace cablelash
