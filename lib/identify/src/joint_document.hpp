#pragma once
// Internal: the joint PI of identify LOG... --joint (joint_document.cpp).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/identify/identify_logs.hpp"
#include "cablelash/identify/joint_fit.hpp"
#include "cablelash/identify/model_choice.hpp"

namespace cablelash::detail {

/// The joint PI (pi, pi:rate; auto: the one of the two with the lower mean leave-one-log-out
/// rms, the offset tracked) of `logs` (each log's fitted part), into j.pi, j.model and
/// j.selection; returns joint.params.json's document (without inputs.files, samples_hashes
/// and fit.per_log, which identify_logs adds for every kind).
[[nodiscard]] nlohmann::json joint_pi_fit(const IdentifyLogsRequest& r, const ModelSpec& spec,
                                          const std::vector<JointLog>& logs, const IdentifySource& src,
                                          const std::vector<std::string>& hashes, JointSummary& j);

}  // namespace cablelash::detail
