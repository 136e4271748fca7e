#pragma once
// Model profiles: the error-channel rates of one modelled language model (`text-davinci-003`,
// `gpt-4-0613`), as a versioned JSON data file (llm_backends/reference/profiles/NAME.json,
// installed under PREFIX/share/lipbench/profiles/). `reference:profile=NAME|PATH` reads one;
// `lipbench calibrate` writes one. docs/reference-model.md documents the format.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "llm_backends/reference/reference_model.h"
#include "util/result.h"

namespace lipbench::llm {

/// The "format" field of every profile file.
inline constexpr const char* kProfileFormat = "lipbench-model-profile";
/// The profile format this program reads and writes ("format_version").
inline constexpr int kProfileFormatVersion = 1;

/// One modelled model's rates and where they came from.
struct ModelProfile {
  std::string model;              ///< the modelled model, e.g. "gpt-4-0613"
  int profile_version = 1;        ///< raised with every change of the rates (>= 1)
  std::string description;        ///< what the profile models, one paragraph
  std::string latency = "gpt-4";  ///< latency preset of the modelled model
  ReferenceNoise noise;           ///< the rates (every channel of error_channels()) and the seed
  /// What `lipbench calibrate` recorded (command, seeds, fitted cells and residuals, trace);
  /// null for a profile written by hand.
  nlohmann::json calibration;
};

/// The folder of the shipped profiles: PREFIX/share/lipbench/profiles when installed, else the
/// source tree's llm_backends/reference/profiles.
std::filesystem::path default_profiles_dir();

/// The file of a profile reference: a path (it has a '/' or ends in .json) as given, else
/// default_profiles_dir()/NAME.json.
std::filesystem::path profile_path(const std::string& name_or_path);

/// Reads a profile; the error names the file and the field ("gpt-4-0613.json: rates.misread:
/// must be a number in [0, 1]").
Result<ModelProfile> read_profile(const std::filesystem::path& file);

/// The profile as its JSON document (every channel's rate, in the order of error_channels()).
nlohmann::json profile_json(const ModelProfile& profile);

/// Writes the profile to `file` (pretty-printed, a newline at the end) through a temporary file
/// and a rename (replace_file), so a failed write keeps the file as it was; throws
/// std::runtime_error naming the file when it cannot be written.
void write_profile(const std::filesystem::path& file, const ModelProfile& profile);

}  // namespace lipbench::llm
