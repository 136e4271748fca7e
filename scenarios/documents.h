#pragma once
// The parsers of the scenario documents (environment, instruction_suite, experiment) and of
// placements. Internal to the scenarios target; scenarios/scenario.h has the public readers.

#include <optional>
#include <string>
#include <vector>

#include "scenarios/json_reader.h"
#include "scenarios/scenario.h"

namespace lipbench::scenario_detail {

/// "red block" -> its spec; std::nullopt for a name that is no colour + block/bowl.
std::optional<ObjectSpec> parse_object_name(const std::string& name);

/// Parses {"objects": {name: location}, "mobiles": {name: area}} for `env`, which must declare
/// exactly the objects to place (all of them are placed).
std::optional<WorldState> parse_placement(Reader& r, const json& j, const std::string& path,
                                          const Environment& env);

/// An environment document read from `file`; std::nullopt after adding its errors to `errors`.
std::optional<EnvironmentData> parse_environment(const json& doc, const std::string& file,
                                                 std::vector<std::string>& errors);

/// An instruction_suite document read from `file`; std::nullopt after adding its errors.
std::optional<Suite> parse_suite(const json& doc, const std::string& file,
                                 std::vector<std::string>& errors);

/// An experiment document read from `file`; std::nullopt after adding its errors.
std::optional<Experiment> parse_experiment(const json& doc, const std::string& file,
                                           std::vector<std::string>& errors);

}  // namespace lipbench::scenario_detail
