#pragma once
// Internal to cablelash::report: the report's sections, each from its inputs (one file
// each: model_sections.cpp, evaluation_section.cpp, sweep_section.cpp, answer_section.cpp).
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/report/inputs.hpp"
#if CABLELASH_REPORT_SWEEP
#include "cablelash/report/sweep_input.hpp"
#endif
#include "report_markdown.hpp"

namespace cablelash::report::detail {

/// A parameter file (backlash or PI): its parameters, fit, model comparison and figures.
void params_section(Markdown& md, Figures& figs, const ParamsInput& p, const LogInput* log,
                    const std::vector<EvaluationInput>& runs);
/// An RLS or windowed re-fit trace beside the parameters it started from.
void trace_section(Markdown& md, Figures& figs, const TraceInput& tr, const ParamsInput* params);
/// The runs of evaluate side by side: metrics, solver statistics, figures, commands.
void evaluation_section(Markdown& md, Figures& figs, const std::vector<EvaluationInput>& runs, double settle_s,
                        const std::optional<EstimatesInput>& estimates, bool mixed, std::optional<double> from_s);
#if CABLELASH_REPORT_SWEEP
/// A sweep's table and summary: best, baselines, plants, confirmation, heatmap.
void sweep_section(Markdown& md, Figures& figs, const SweepInput& s, bool mixed, const std::string& colour_scale);
#endif
/// The answer first: which inverse to use, how well it tracks, on which plant, and what
/// the report does not know.
void answer_section(Markdown& md, const std::optional<ParamsInput>& params, const std::vector<EvaluationInput>& runs,
                    const nlohmann::json* summary, const nlohmann::json* sweep_settings);
/// The model a run's model plant ran, from its metrics: "backlash", "pi", "pi:rate"; or
/// "" (no metrics, or another plant). A PI file's "backlash" plant is its own PI.
std::string plant_model_of(const nlohmann::json& meta);

}  // namespace cablelash::report::detail
