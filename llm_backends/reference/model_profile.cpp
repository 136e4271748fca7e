#include "llm_backends/reference/model_profile.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "llm_backends/reference/error_channels.h"
#include "util/install_paths.h"
#include "util/text_file.h"

#ifndef LIPBENCH_DEFAULT_PROFILES_DIR
#define LIPBENCH_DEFAULT_PROFILES_DIR "llm_backends/reference/profiles"
#endif

namespace lipbench::llm {

std::filesystem::path default_profiles_dir() {
  if (const auto share = installed_data_dir(); !share.empty()) return share / "profiles";
  return LIPBENCH_DEFAULT_PROFILES_DIR;
}

std::filesystem::path profile_path(const std::string& name_or_path) {
  const bool path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".json") == 0);
  if (path) return name_or_path;
  return default_profiles_dir() / (name_or_path + ".json");
}

Result<ModelProfile> read_profile(const std::filesystem::path& file) {
  const std::string where = file.string();
  std::ifstream in(file);
  if (!in) {
    return fail(where + ": cannot open the model profile (shipped profiles are in " +
                default_profiles_dir().string() + ")");
  }
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::parse_error& e) {
    return fail(where + ": not JSON: " + e.what());
  }
  auto bad = [&](const std::string& field, const std::string& expected) {
    return fail(where + ": " + field + ": " + expected);
  };
  if (!doc.is_object()) return bad("(top level)", "must be an object");
  if (doc.value("format", std::string()) != kProfileFormat) {
    return bad("format", std::string("must be \"") + kProfileFormat + "\"");
  }
  if (!doc.contains("format_version") || !doc["format_version"].is_number_integer() ||
      doc["format_version"].get<int>() != kProfileFormatVersion) {
    return bad("format_version", "must be " + std::to_string(kProfileFormatVersion));
  }
  ModelProfile profile;
  if (!doc.contains("model") || !doc["model"].is_string() ||
      doc["model"].get<std::string>().empty()) {
    return bad("model", "must be a non-empty string");
  }
  profile.model = doc["model"];
  if (!doc.contains("profile_version") || !doc["profile_version"].is_number_integer() ||
      doc["profile_version"].get<int>() < 1) {
    return bad("profile_version", "must be an integer >= 1");
  }
  profile.profile_version = doc["profile_version"];
  if (doc.contains("description")) {
    if (!doc["description"].is_string()) return bad("description", "must be a string");
    profile.description = doc["description"];
  }
  if (doc.contains("latency")) {
    if (!doc["latency"].is_string()) return bad("latency", "must be a latency preset name");
    profile.latency = doc["latency"];
  }
  if (doc.contains("seed")) {
    if (!doc["seed"].is_number_unsigned()) return bad("seed", "must be an integer >= 0");
    profile.noise.seed = doc["seed"];
  }
  if (!doc.contains("rates") || !doc["rates"].is_object()) {
    return bad("rates", "must be an object of channel rates");
  }
  for (const auto& [name, value] : doc["rates"].items()) {
    const ErrorChannelInfo* channel = find_error_channel(name);
    if (!channel) {
      std::string known;
      for (const auto& c : error_channels())
        known += (known.empty() ? "" : ", ") + std::string(c.name);
      return bad("rates." + name, "not an error channel (channels: " + known + ")");
    }
    if (!value.is_number() || !(value.get<double>() >= 0.0) ||
        value.get<double>() > channel->maximum) {
      std::ostringstream range;
      range << "must be a number in [0, " << channel->maximum << "]";
      return bad("rates." + name, range.str());
    }
    profile.noise.*channel->field = value.get<double>();
  }
  if (doc.contains("calibration")) profile.calibration = doc["calibration"];
  return profile;
}

nlohmann::json profile_json(const ModelProfile& profile) {
  nlohmann::json rates = nlohmann::json::object();
  nlohmann::json doc = {{"format", kProfileFormat},
                        {"format_version", kProfileFormatVersion},
                        {"model", profile.model},
                        {"profile_version", profile.profile_version},
                        {"description", profile.description},
                        {"latency", profile.latency},
                        {"seed", profile.noise.seed}};
  for (const auto& c : error_channels()) rates[std::string(c.name)] = profile.noise.*c.field;
  doc["rates"] = rates;
  doc["calibration"] = profile.calibration;
  return doc;
}

void write_profile(const std::filesystem::path& file, const ModelProfile& profile) {
  // Through a temporary file and a rename: a failed write keeps an earlier profile of that name.
  replace_file_or_throw(file, profile_json(profile).dump(2) + "\n");
}

}  // namespace lipbench::llm
