#pragma once
// The min-steps cache (scenarios/min_steps.json): reading its records, the fingerprint that marks
// a record stale, and attaching a current record to its trial. Internal to the scenarios target;
// scenarios/scenario.h has check_cached_min_steps and update_min_steps_text.

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "scenarios/scenario.h"

namespace lipbench::scenario_detail {

/// The records of one min_steps.json, by trial id, and the file they came from.
struct MinStepsCache {
  std::string file;
  std::map<std::string, MinStepsRecord> records;
};

/// Reads `file` (none when it does not exist); malformed records are errors added to `errors`.
/// Only the records whose trial id's experiment `wanted` takes are kept (and checked past their
/// id); every record when it is empty.
MinStepsCache read_min_steps_cache(
    const std::string& file, std::vector<std::string>& errors,
    const std::function<bool(std::string_view experiment)>& wanted = {});

/// The documents a fingerprint hashes, each serialised once for the many trials that share it:
/// the environment document without its "constraints" (fingerprint_environment), and the
/// instruction document (its dump()).
struct FingerprintDocuments {
  std::string environment;
  std::string instruction;
};
/// The environment's part of FingerprintDocuments.
std::string fingerprint_environment(const EnvironmentData& data);

/// The hash of everything l_i of one trial depends on (16 hex digits): the search model's
/// version, the environment document without its "constraints", the instruction document, the
/// level, and the name and "grasp" of the trial's constraint. The environment's other constraints
/// are left out, so defining a new one leaves the records of the others current.
std::string min_steps_fingerprint(const FingerprintDocuments& documents, const std::string& level,
                                  const RobotConstraint& constraint);

/// Sets trial.min_steps from the cache when a record of its id has its fingerprint; a cached
/// plan that does not parse against the trial's environment is an error.
void attach_cached_min_steps(Trial& trial, MinStepsCache& cache, std::vector<std::string>& errors);

}  // namespace lipbench::scenario_detail
