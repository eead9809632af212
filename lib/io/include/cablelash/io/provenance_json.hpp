#pragma once
// The "provenance" object every command records in the documents it writes:
//   {"argv": [...], "cwd": "...", "params_hash": "...", "scenario_hash": "...",
//    "bundled_scenario": "laprotek"}
// argv and cwd are the process's (core/provenance.hpp; absent in a library user's program
// that never set them); the hashes are of the parameters' and the scenario's values
// (params_hash, plant's scenario_hash), "" where the command used none.
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/io/params_io.hpp"

namespace cablelash {

struct Provenance {
  std::string params_hash;       //!< params_hash() of the parameters used ("" if none)
  std::string scenario_hash;     //!< scenario_hash() of the scenario used ("" if none)
  std::string bundled_scenario;  //!< the bundled scenario it is, unmodified ("" if none)
};

/// The hash of a parameter file's values (model, m, c_r, c_l, units): the same for the
/// file identify wrote and for every command that read it, wherever it lies.
[[nodiscard]] std::string params_hash(const ParamsFile& file);
/// The same for a file of any model kind (a backlash's is the one above; a PI's hashes
/// its thresholds, weights, linear gain, offset and units).
[[nodiscard]] std::string params_hash(const ModelFile& file);

/// `p` with the process's argv and working folder (where recorded). A sweep table's head
/// leaves them out (`with_invocation` false): shards, a resumed run and their merge must be
/// the same bytes as the whole sweep, and only the hashes are the same for all of them.
[[nodiscard]] nlohmann::json provenance_to_json(const Provenance& p, bool with_invocation = true);

/// The provenance a document records (its "provenance" object), or an empty one.
[[nodiscard]] Provenance provenance_from_json(const nlohmann::json& doc);

/// The scenario a simulated log came from, as its metadata `LOG.meta.json` (simulate
/// --meta) beside it records it; empty for a log without one (a rig's), stdin, or
/// unreadable metadata (then it is not this log's).
[[nodiscard]] Provenance log_provenance(const std::string& log);

/// The comment line "provenance: {...}" (compact JSON) of a CSV a command writes;
/// format_csv adds the "# ". A CSV records what its JSON sibling records.
[[nodiscard]] std::string provenance_comment(const nlohmann::json& provenance);

}  // namespace cablelash
